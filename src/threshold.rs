//! Threshold speed of instability (physics.md §5): the lowest speed in a range at which some
//! mode's damping ratio crosses zero.
//!
//! The instability measure `u(Ω) = max_k Re λ_k / |λ_k| = −min_k ζ_k` over every finite
//! eigenvalue (oscillatory or real) is continuous in speed, and the threshold is its first zero
//! crossing. The range is scanned on a grid (eigenvalues only), the first interval where
//! `u` passes `STABILITY_TOL` is bracketed, and the crossing is found by the Illinois
//! (modified regula falsi) method to 10⁻³ rpm. The unstable mode — frequency, whirl, shape —
//! is then reported just above the threshold. Taking the max over all modes at each speed
//! gives the same first crossing as following the least-stable mode by tracking, without the
//! risk of a tracking swap.

use serde::Serialize;

use crate::assembly::System;
use crate::modes::{self, ModalOptions, Mode, STABILITY_TOL};

#[derive(Clone, Debug, Serialize)]
pub struct Threshold {
    /// threshold speed of instability, `None` (JSON null) when stable over the range
    pub threshold_rpm: Option<f64>,
    /// unstable mode just above the threshold (or the least-stable mode at the end of the range)
    pub frequency_cpm: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub whirl: Option<modes::Whirl>,
    pub mode_shape: Option<Vec<modes::StationShape>>,
    /// `dζ/dΩ` of the unstable mode at the threshold, per 1000 rpm
    pub damping_slope_per_krpm: Option<f64>,
    /// true when the model is already unstable at the start of the range
    pub unstable_at_start: bool,
    pub range_rpm: [f64; 2],
    pub scan_step_rpm: f64,
    /// least damping ratio at each scan speed (for the stability map)
    pub scan_speeds_rpm: Vec<f64>,
    pub scan_min_damping_ratio: Vec<f64>,
    /// least-stable mode at the end of the range when no threshold was found
    pub least_stable_at_end: Option<Mode>,
    /// the slip (relative rotation Δθ = θ_i − θ_j) of every interface in the unstable mode:
    /// internal friction feeds a mode through the forward-whirling part of its slip
    /// (physics.md §4, seed eq. 21), which can differ from the rotor's own orbit
    pub interface_slip: Vec<InterfaceSlip>,
    pub evaluations: usize,
    pub warnings: Vec<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct InterfaceSlip {
    pub id: String,
    /// signed orbit ratio of Δθ: +1 circular forward … −1 circular backward
    pub whirl_ratio: f64,
    /// |forward component| / (|forward| + |backward|) of Δθ
    pub forward_fraction: f64,
    /// |Δθ| relative to the mode's normalisation (largest translation 1), rad per length unit
    pub magnitude: f64,
}

/// Slip of each interface in a mode (see [`Threshold::interface_slip`]).
pub fn interface_slip(model: &crate::Model, m: &Mode) -> Vec<InterfaceSlip> {
    let th = |s: usize| -> ((f64, f64), (f64, f64)) {
        if s == 0 {
            return ((0.0, 0.0), (0.0, 0.0));
        }
        let sh = &m.shape[s - 1];
        ((sh.theta_x[0], sh.theta_x[1]), (sh.theta_y[0], sh.theta_y[1]))
    };
    model
        .connections
        .iter()
        .filter(|c| c.kind == crate::model::ConnectionKind::Interface)
        .map(|c| {
            let (xi, yi) = th(c.i);
            let (xj, yj) = th(c.j);
            let x = (xi.0 - xj.0, xi.1 - xj.1);
            let y = (yi.0 - yj.0, yi.1 - yj.1);
            // Im(X Ȳ) and the forward/backward parts of z = X + iY e^{...}: f = |X + iY|/2, b = |X − iY|/2
            let im = x.1 * y.0 - x.0 * y.1;
            let den = x.0 * x.0 + x.1 * x.1 + y.0 * y.0 + y.1 * y.1;
            let f = ((x.0 - y.1).powi(2) + (x.1 + y.0).powi(2)).sqrt() / 2.0;
            let b = ((x.0 + y.1).powi(2) + (x.1 - y.0).powi(2)).sqrt() / 2.0;
            InterfaceSlip {
                id: c.id.clone(),
                whirl_ratio: if den > 0.0 { 2.0 * im / den } else { 0.0 },
                forward_fraction: if f + b > 0.0 { f / (f + b) } else { 0.0 },
                magnitude: den.sqrt(),
            }
        })
        .collect()
}

/// `u(Ω)` of the module docs.
pub fn instability(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<f64> {
    let ev = modes::eigenvalues(sys, rpm, opt)?;
    let lmax = ev.iter().map(|(s, w)| s.hypot(*w)).fold(0.0, f64::max);
    Ok(ev
        .iter()
        .filter(|(s, w)| s.hypot(*w) > 1e-7 * lmax)
        .map(|(s, w)| s / s.hypot(*w))
        .fold(f64::NEG_INFINITY, f64::max))
}

/// Find the threshold in `[lo, hi]` with scan step `step` (rpm).
pub fn threshold(sys: &System, lo: f64, hi: f64, step: f64, opt: ModalOptions) -> crate::Result<Threshold> {
    if !(hi > lo) || !(step > 0.0) || lo < 0.0 {
        return Err(crate::Error::Model(format!("invalid range {lo}:{hi} with step {step}; need 0 ≤ START < STOP, STEP > 0")));
    }
    let warnings = sys.model().check_range(lo, hi)?;
    let n = ((hi - lo) / step).ceil() as usize;
    let speeds: Vec<f64> = (0..=n).map(|k| (lo + k as f64 * step).min(hi)).collect();
    let u: Vec<f64> = crate::campbell::par_map(&speeds, |&r| instability(sys, r, opt)).into_iter().collect::<crate::Result<_>>()?;
    let mut evaluations = speeds.len();
    let mut out = Threshold {
        threshold_rpm: None,
        frequency_cpm: None,
        frequency_hz: None,
        whirl: None,
        mode_shape: None,
        damping_slope_per_krpm: None,
        unstable_at_start: false,
        range_rpm: [lo, hi],
        scan_step_rpm: step,
        scan_speeds_rpm: speeds.clone(),
        scan_min_damping_ratio: u.iter().map(|x| -x).collect(),
        least_stable_at_end: None,
        interface_slip: Vec::new(),
        evaluations: 0,
        warnings,
    };
    let Some(kb) = u.iter().position(|&x| x > STABILITY_TOL) else {
        let r = modes::analyze(sys, hi, opt)?;
        out.least_stable_at_end = r.modes.iter().min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio)).cloned();
        out.evaluations = evaluations + 1;
        return Ok(out);
    };
    let root = if kb == 0 {
        out.unstable_at_start = true;
        lo
    } else {
        let (a, b) = (speeds[kb - 1], speeds[kb]);
        let (fa, fb) = (u[kb - 1], u[kb]);
        if fa >= 0.0 {
            a
        } else {
            let ((a, b), n) = crate::root::illinois(|x| instability(sys, x, opt), (a, fa), (b, fb), |a, b| (b - a).abs() < 1e-3, 200)?;
            evaluations += n;
            0.5 * (a + b)
        }
    };
    // the unstable mode just above the threshold
    let h = (1e-4 * step).max(1e-3);
    let above = modes::analyze(sys, (root + h).min(hi), opt)?;
    let below = modes::analyze(sys, (root - h).max(lo), opt)?;
    evaluations += 2;
    let m = above.modes.iter().min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio)).cloned();
    if let Some(m) = &m {
        // the same mode below, by MAC
        let mb = below.modes.iter().max_by(|a, b| modes::mac(&a.vector, &m.vector).total_cmp(&modes::mac(&b.vector, &m.vector)));
        if let Some(mb) = mb {
            let dz = (m.damping_ratio - mb.damping_ratio) / ((root + h).min(hi) - (root - h).max(lo));
            out.damping_slope_per_krpm = Some(dz * 1000.0);
        }
        out.frequency_cpm = Some(m.frequency_cpm);
        out.frequency_hz = Some(m.frequency_hz);
        out.whirl = Some(m.whirl);
        out.mode_shape = Some(m.shape.clone());
        out.interface_slip = interface_slip(sys.model(), m);
    }
    out.threshold_rpm = Some(root);
    out.evaluations = evaluations;
    Ok(out)
}
