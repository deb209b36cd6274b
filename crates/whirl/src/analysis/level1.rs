//! API Level I stability screening (API 617, 7th ed. 2002, §2.6.5 "Level I stability analysis";
//! API 684, 2nd ed. 2005, §1.8 and its Level I tutorial).
//!
//! **Anticipated cross-coupling** of the aerodynamic stages at the maximum continuous speed N
//! (API 617 §2.6.5.5, the "modified Alford" estimate), per stage, in SI units
//!
//! `q_A = (P B C / (D H N)) (ρ_d/ρ_s)`
//!
//! with P the stage's rated power (kW), D its impeller (or blade pitch) diameter (mm), H the
//! smaller of the diffuser and impeller discharge width (or the effective blade height) (mm),
//! ρ_d/ρ_s the discharge-to-suction density ratio (1 for axial stages), C = 9.55 (kN/mm; 63 in
//! US units: hp, in, lbf/in — the same constant converted), `B = 3` for centrifugal and 1.5 for
//! axial stages; q_A in kN/mm, converted here to N/m. `Q_A` is the sum over the stages.
//!
//! **The screen** (§2.6.5.6–2.6.5.8): a cross-coupled stiffness `k_xy = Q`, `k_yx = −Q`
//! (whirl's convention `f = K Δ`: it drives forward whirl) is applied at each stage's station,
//! each stage taking its share q_A/Q_A of the total Q, and the log decrement δ of the first
//! forward mode at N is computed for Q from 0 up to where δ reaches zero: that Q is `Q_0`. The
//! rotor passes Level I when `δ_A = δ(Q_A) ≥ 0.1` and `Q_0/Q_A ≥ 2`; otherwise API asks for a
//! Level II analysis. The plot is δ versus Q with Q_A and the 0.1 line marked.

use serde::Serialize;

use crate::analysis::modes::{self, ModalOptions, Whirl};
use crate::model::law::Tabulated;
use crate::model::table::SpeedTable;
use crate::model::{Connection, ConnectionKind};

/// The stage kind of the anticipated cross-coupling formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StageKind {
    /// centrifugal compressor impeller, B = 3
    Centrifugal,
    /// axial compressor or turbine stage, B = 1.5
    Axial,
}

/// One aerodynamic stage, SI.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Stage {
    /// the station it acts at
    pub station: usize,
    /// rated power, W
    pub power: f64,
    /// impeller or blade pitch diameter, m
    pub diameter: f64,
    /// the smaller of diffuser and impeller discharge width, or the effective blade height, m
    pub height: f64,
    /// discharge-to-suction density ratio (1 for an axial stage)
    pub density_ratio: f64,
    /// centrifugal or axial
    pub kind: StageKind,
}

impl Stage {
    /// The stage's anticipated cross-coupling q_A at `rpm`, N/m (module docs).
    pub fn anticipated(&self, rpm: f64) -> f64 {
        let b = match self.kind {
            StageKind::Centrifugal => 3.0,
            StageKind::Axial => 1.5,
        };
        // kN/mm with kW, mm, rpm, then × 1e6 to N/m
        1e6 * (self.power / 1e3) * b * 9.55 / ((self.diameter * 1e3) * (self.height * 1e3) * rpm) * self.density_ratio
    }
}

/// The Level I result.
#[derive(Clone, Debug, Serialize)]
pub struct Level1 {
    /// maximum continuous speed, rpm
    pub speed_rpm: f64,
    /// each stage's anticipated cross-coupling, N/m
    pub stage_q_a: Vec<f64>,
    /// the total anticipated cross-coupling Q_A, N/m
    pub q_a: f64,
    /// applied Q (N/m) and the first forward mode's log decrement at each
    pub curve: Vec<[f64; 2]>,
    /// the log decrement at Q = 0 and at Q_A
    pub log_dec_0: f64,
    /// the log decrement at Q_A
    pub log_dec_a: f64,
    /// the first forward mode's frequency at Q_A, cpm
    pub frequency_cpm: f64,
    /// Q where the log decrement reaches zero, N/m (`None` beyond the searched range)
    pub q_0: Option<f64>,
    /// Q_0 / Q_A
    pub ratio: Option<f64>,
    /// δ_A ≥ 0.1
    pub log_dec_passes: bool,
    /// Q_0/Q_A ≥ 2
    pub ratio_passes: bool,
    /// both: the rotor passes Level I
    pub passes: bool,
}

/// The first forward mode's log decrement (and frequency, cpm) with the cross-coupling `q`
/// (N/m) shared among the stages: the lowest mode that does not whirl backward (an isotropic
/// rotor's pair at Q = 0 is degenerate and may read planar; ROSS's `run_level1` takes the same).
fn first_forward(model: &crate::Model, stages: &[Stage], shares: &[f64], rpm: f64, q: f64) -> crate::Result<(f64, f64)> {
    let mut m = model.clone();
    for (s, share) in stages.iter().zip(shares) {
        let mut t = Tabulated::default();
        t.k[0][1] = Some(SpeedTable::Constant(q * share));
        t.k[1][0] = Some(SpeedTable::Constant(-q * share));
        m.connections.push(Connection::new("level-1 cross-coupling", ConnectionKind::Connection, s.station, 0, t));
    }
    let sys = crate::assembly::System::new(&m)?;
    let r = modes::analyze(&sys, rpm, ModalOptions::default())?;
    let f = r
        .modes
        .iter()
        .filter(|m| m.whirl != Whirl::Backward)
        .min_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz))
        .ok_or_else(|| crate::Error::NoResult { analysis: "level1", why: format!("no forward mode at {rpm} rpm") })?;
    Ok((f.log_dec, f.frequency_cpm))
}

/// Run the Level I screen at `rpm` (the maximum continuous speed) for `stages`.
pub fn level1(model: &crate::Model, rpm: f64, stages: &[Stage]) -> crate::Result<Level1> {
    let bad = crate::Error::invalid;
    if !(rpm > 0.0 && rpm <= crate::units::MAX_RPM) {
        return Err(bad("speed", crate::error::num(rpm), "the maximum continuous speed, > 0 rpm"));
    }
    if stages.is_empty() {
        return Err(bad("stage", "none".into(), "at least one stage STATION:POWER:DIAMETER:HEIGHT[:DENSITY_RATIO]"));
    }
    model.check_stations("stage", &stages.iter().map(|s| s.station).collect::<Vec<_>>())?;
    for s in stages {
        for (name, v) in [("power", s.power), ("diameter", s.diameter), ("height", s.height), ("density ratio", s.density_ratio)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(bad(&format!("stage {name}"), crate::error::num(v), "a positive number"));
            }
        }
    }
    let stage_q_a: Vec<f64> = stages.iter().map(|s| s.anticipated(rpm)).collect();
    let q_a: f64 = stage_q_a.iter().sum();
    let shares: Vec<f64> = stage_q_a.iter().map(|q| q / q_a).collect();
    let delta = |q: f64| first_forward(model, stages, &shares, rpm, q);
    // the curve: 0 … 10 Q_A in 41 steps, extended by doubling until δ < 0 (at most 2^20 Q_A)
    let mut curve = Vec::new();
    for k in 0..=40 {
        let q = q_a * 10.0 * k as f64 / 40.0;
        curve.push([q, delta(q)?.0]);
    }
    let mut top = 10.0 * q_a;
    while curve.last().is_some_and(|p| p[1] > 0.0) && top < q_a * f64::from(1u32 << 20) {
        top *= 2.0;
        curve.push([top, delta(top)?.0]);
    }
    let (log_dec_a, frequency_cpm) = delta(q_a)?;
    let q_0 = match curve.windows(2).find(|w| w[0][1] > 0.0 && w[1][1] <= 0.0) {
        Some(w) => {
            let f = |q: f64| delta(q).map(|d| -d.0);
            let ((neg, pos), _) = crate::root::illinois(f, (w[0][0], -w[0][1]), (w[1][0], -w[1][1]), |a, b| (a - b).abs() <= 1e-9 * a.abs().max(1.0), 200)?;
            Some(0.5 * (neg + pos))
        }
        None if curve[0][1] <= 0.0 => Some(0.0),
        None => None,
    };
    let ratio = q_0.map(|q| q / q_a);
    let log_dec_passes = log_dec_a >= 0.1;
    let ratio_passes = ratio.is_none_or(|r| r >= 2.0);
    Ok(Level1 {
        speed_rpm: rpm,
        stage_q_a,
        q_a,
        log_dec_0: curve[0][1],
        log_dec_a,
        frequency_cpm,
        q_0,
        ratio,
        log_dec_passes,
        ratio_passes,
        passes: log_dec_passes && ratio_passes,
        curve,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SI constant 9.55 is the US 63 converted (hp, in, lbf/in): one stage in both.
    #[test]
    fn anticipated_cross_coupling_in_si_equals_the_us_formula() {
        let s = Stage { station: 1, power: 1.0e6, diameter: 0.3, height: 0.02, density_ratio: 1.4, kind: StageKind::Centrifugal };
        let hp = 1.0e6 / 745.699_871_582_270_2;
        let (d, h) = (0.3 / 0.0254, 0.02 / 0.0254);
        let us = hp * 3.0 * 63.0 / (d * h * 9000.0) * 1.4; // lbf/in
        let si = s.anticipated(9000.0) / (4.448_221_615_260_5 / 0.0254);
        assert!((si / us - 1.0).abs() < 2e-3, "{si} vs {us}");
    }
}
