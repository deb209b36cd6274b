//! A friction interface's describing function over relative tilt amplitudes (theory manual
//! §4.5, §4.8): on a circular relative whirl of amplitude a, the in-phase stiffness
//! `K_eq = M_rad/a`, the tangential (dissipating) moment M_tan — `C_eq = M_tan/(a ν)` at the
//! rotating-frame slip rate ν — and the energy per cycle `W = 2π a M_tan`, with what the joint's
//! slipping is made of (slip moment, stuck stiffness, first and full slip, slices).

use serde::Serialize;

use crate::Model;
use crate::model::law::SlipSummary;

/// The describing function of one friction interface at one speed, SI, arrays over the
/// amplitudes.
#[derive(Clone, Debug, Serialize)]
pub struct FrictionCurve {
    /// the interface's name
    pub interface: String,
    /// its law's name
    pub law: String,
    /// the speed, rpm
    pub rpm: f64,
    /// the joint's slipping in numbers at that speed
    pub summary: SlipSummary,
    /// relative tilt amplitudes, rad
    pub amplitude: Vec<f64>,
    /// in-phase stiffness K_eq, N·m/rad
    pub stiffness: Vec<f64>,
    /// tangential moment M_tan, N·m
    pub tangential_moment: Vec<f64>,
    /// energy per cycle 2π a M_tan, J
    pub energy_per_cycle: Vec<f64>,
}

/// `n` amplitudes spaced logarithmically from `lo` to `hi` (rad); around the joint's slip range
/// when not given.
pub fn default_amplitudes(summary: &SlipSummary, n: usize) -> (f64, f64, usize) {
    let (first, full) = (summary.first_slip, summary.full_slip);
    if first > 0.0 && full.is_finite() { (0.3 * first, 10.0 * full, n) } else { (1e-7, 1e-2, n) }
}

/// The describing function of the interface called `name` (its name or `i-j`) at `rpm` over
/// `amplitudes` (rad, positive), or the error naming the connection when its law is not a
/// friction law.
pub fn friction_curve(model: &Model, name: &str, rpm: f64, amplitudes: Option<(f64, f64, usize)>) -> crate::Result<FrictionCurve> {
    let c = &model.connections[model.connection_index(name)?];
    let spin = crate::units::rpm_to_rad(rpm) * model.shafts[model.shaft_of_station(c.i)].spin_ratio;
    let wrong = |problem: String| crate::Error::WrongConnection { connection: c.name.clone(), problem };
    let summary = c.law.slip_summary(spin).ok_or_else(|| wrong(format!("its {} law is not a friction law (coulomb, stick-slip, micro-slip)", c.law.name())))?;
    let (lo, hi, n) = amplitudes.unwrap_or_else(|| default_amplitudes(&summary, 61));
    if !(lo > 0.0 && hi > lo && hi.is_finite() && n >= 2) {
        return Err(crate::Error::invalid("--amplitudes", format!("{lo:e}:{hi:e}:{n}"), "LO:HI:N with 0 < LO < HI (rad) and N ≥ 2 points"));
    }
    let amplitude = crate::analysis::limit_cycle::amplitude_grid(lo, hi, n);
    let (mut stiffness, mut tangential_moment, mut energy_per_cycle) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for &a in &amplitude {
        let (r, t) = c.law.circle_moments(a, spin).unwrap_or_default();
        stiffness.push(r / a);
        tangential_moment.push(t);
        energy_per_cycle.push(std::f64::consts::TAU * a * t);
    }
    Ok(FrictionCurve { interface: c.name.clone(), law: c.law.name().to_string(), rpm, summary, amplitude, stiffness, tangential_moment, energy_per_cycle })
}
