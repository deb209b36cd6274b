//! The threshold as the rotor's own unbalance sets the friction's amplitude (theory manual
//! §4.9): the lowest speed at which a whirl of the size the unbalance response already puts
//! across the friction joint would grow.
//!
//! A friction joint's describing function makes the threshold a function of the relative tilt
//! amplitude a (§4.5, `threshold --amplitude`); which amplitude a running rotor has is set by
//! its disturbance. Here the disturbance is the steady unbalance response: at each speed Ω the
//! relative tilt across the joint (with the joint stuck, its small-amplitude linearization) is
//! an ellipse, a forward circle of radius f and a backward one of radius b. In the frame of a
//! joint turning with the unbalance's forcing the forward circle stands still — a synchronous
//! forward whirl deflects the joint but never slips it, the reason internal friction does not
//! damp synchronous whirl — and the backward one turns at −2Ω: the joint slips on a circle of
//! radius b. The rotor is taken to be unstable at Ω when, with the joint linearized at that
//! slip amplitude, some mode's damping is negative; the threshold is the first such speed,
//! bracketed on a scan and bisected to 0.1 rpm. (A joint turning at another rate than the
//! forcing sees both circles move; it is linearized at the orbit's major semi-axis f + b.)
//!
//! Assumptions, beyond those of the describing function: one amplitude-dependent interface, with
//! a stuck linearization (stick–slip or micro-slip: a Coulomb joint has none); the response
//! computed with the joint stuck, so that the amplitude is exact until the joint starts to slip
//! and approximate past it; the slip amplitude taken as the free whirl's.

use serde::Serialize;

use crate::analysis::modes::ModalOptions;
use crate::analysis::response::{Unbalance, relative_tilt, unbalance_spin_ratio};
use crate::analysis::sweep::par_map;
use crate::analysis::threshold::{ThresholdSettings, instability, scan_grid};
use crate::assembly::System;

/// The threshold set by the unbalance response, SI (speeds in rpm), arrays over the scan.
#[derive(Clone, Debug, Serialize)]
pub struct DisturbanceThreshold {
    /// the friction interface
    pub interface: String,
    /// the lowest speed at which the rotor with the joint linearized at the unbalance response's
    /// slip amplitude is unstable, `None` (null) when stable over the range
    pub threshold_rpm: Option<f64>,
    /// the slip amplitude there, rad
    pub slip_amplitude_at_threshold: Option<f64>,
    /// the scan's speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// radius of the relative tilt's forward circle, rad
    pub forward_tilt: Vec<f64>,
    /// radius of its backward circle, rad
    pub backward_tilt: Vec<f64>,
    /// the amplitude the joint is linearized at, rad (module docs)
    pub slip_amplitude: Vec<f64>,
    /// the joint's first-slip amplitude at each speed, rad
    pub first_slip: Vec<f64>,
    /// `u = −min ζ` of the rotor so linearized (> 0: unstable)
    pub instability: Vec<f64>,
    /// notes on the range and the model
    pub warnings: Vec<String>,
}

/// The threshold over `set`'s range and scan step with the friction joint's amplitude set by
/// the response to `unbalance` (module docs).
pub fn versus_unbalance(sys: &System, set: &ThresholdSettings, unbalance: &[Unbalance]) -> crate::Result<DisturbanceThreshold> {
    let model = sys.model();
    let joints: Vec<&crate::model::Connection> = model.connections.iter().filter(|c| c.law.amplitude_dependent()).collect();
    let [joint] = joints[..] else {
        return Err(crate::Error::invalid(
            "unbalance",
            format!("{} friction interfaces", joints.len()),
            "a model with one amplitude-dependent (friction) interface, whose amplitude the unbalance response sets",
        ));
    };
    if !joint.law.linear_at_small_amplitude() {
        return Err(crate::Error::WrongConnection {
            connection: joint.name.clone(),
            problem: format!("its {} law has no stuck linearization for the unbalance response; a stick-slip or micro-slip law has", joint.law.name()),
        });
    }
    let forcing = unbalance_spin_ratio(model, unbalance)?;
    let speeds = scan_grid(set)?;
    let warnings = model.check_range(set.lo, set.hi)?;
    let joint_spin = model.shafts[model.shaft_of_station(joint.i)].spin_ratio;
    // the slip amplitude, the first slip and u at one speed
    let at = |rpm: f64| -> crate::Result<(f64, f64, f64, f64, f64)> {
        let o = relative_tilt(sys, rpm, forcing, unbalance, joint.i, joint.j)?;
        let a = if joint_spin == forcing { o.backward } else { o.forward + o.backward };
        let first = joint.law.slip_summary(crate::units::rpm_to_rad(rpm) * joint_spin).map_or(0.0, |s| s.first_slip);
        let opt = ModalOptions { assembly: crate::assembly::AssemblyOptions { amplitude: (a > 0.0).then_some(a), ..set.modal.assembly }, ..set.modal };
        let (u, _) = instability(sys, rpm, opt)?;
        Ok((o.forward, o.backward, a, first, u))
    };
    let task = crate::progress::Task::start("unbalance threshold", speeds.len());
    let scan: Vec<(f64, f64, f64, f64, f64)> = par_map(&speeds, |&r| {
        let v = at(r);
        task.tick();
        v
    })
    .into_iter()
    .collect::<crate::Result<_>>()?;
    // u is the margin beyond each root's round-off allowance: positive is unstable
    let unstable = |u: f64| u > 0.0;
    let mut threshold_rpm = None;
    let mut slip_amplitude_at_threshold = None;
    if let Some(k) = scan.iter().position(|s| unstable(s.4)) {
        let (mut lo, mut hi) = (if k == 0 { speeds[0] } else { speeds[k - 1] }, speeds[k]);
        let mut a_hi = scan[k].2;
        if k > 0 {
            while hi - lo > 0.1 {
                let mid = 0.5 * (lo + hi);
                let s = at(mid)?;
                if unstable(s.4) {
                    (hi, a_hi) = (mid, s.2);
                } else {
                    lo = mid;
                }
            }
        }
        threshold_rpm = Some(hi);
        slip_amplitude_at_threshold = Some(a_hi);
    }
    Ok(DisturbanceThreshold {
        interface: joint.name.clone(),
        threshold_rpm,
        slip_amplitude_at_threshold,
        speeds_rpm: speeds,
        forward_tilt: scan.iter().map(|s| s.0).collect(),
        backward_tilt: scan.iter().map(|s| s.1).collect(),
        slip_amplitude: scan.iter().map(|s| s.2).collect(),
        first_slip: scan.iter().map(|s| s.3).collect(),
        instability: scan.iter().map(|s| s.4).collect(),
        warnings,
    })
}
