//! The threshold as the rotor's own unbalance sets the friction's amplitude (theory manual
//! §4.9): the lowest speed at which a whirl of the size the unbalance response already puts
//! across the friction joint would grow.
//!
//! A friction joint's describing function makes the threshold a function of the relative tilt
//! amplitude a (§4.5, `threshold --amplitude`); which amplitude a running rotor has is set by
//! its disturbance. Here the disturbance is the steady unbalance response: at each speed Ω the
//! relative tilt across the joint is an ellipse, a forward circle of radius f and a backward one
//! of radius b. In the frame of a joint turning with the unbalance's forcing the forward circle
//! stands still — a synchronous forward whirl deflects the joint but never slips it, the reason
//! internal friction does not damp synchronous whirl — and the backward one turns at −2Ω: the
//! joint slips on a circle of radius b. The rotor is taken to be unstable at Ω when, with the
//! joint linearized at that slip amplitude, some mode's damping is negative; the threshold is
//! the first such speed, bracketed on a scan and bisected to 0.1 rpm. (A joint turning at
//! another rate than the forcing sees both circles move; it is linearized at the orbit's major
//! semi-axis f + b.)
//!
//! **The response.** With the joint stuck (its small-amplitude linearization) the response is
//! linear, and exact while the joint does not slip. Where its slip amplitude passes the joint's
//! first slip — and always for a Coulomb joint, which has no stuck linearization — the joint
//! slips in the response, which is then the periodic steady state with the joint's own law, by
//! harmonic balance ([`crate::analysis::harmonic_balance`], [`RESPONSE_HARMONICS`] harmonics):
//! the friction the slip dissipates bounds the slip. The orbit is that of its first harmonic,
//! and a small whirl on top of it sees the joint's tangent averaged over the period
//! (`mean_stiffness`, `mean_damping` of [`crate::analysis::harmonic_balance::HarmonicJoint`]):
//! the rotor with the joint that linear 4 × 4 joint is the stability test. Harmonic balance
//! needs the unbalance on shafts turning at the speed; elsewhere, and where it does not converge
//! ([`RESPONSE_ITERATIONS`], [`RESPONSE_TOLERANCE`]), a slipping response stays the stuck one,
//! with a warning.
//!
//! Assumptions, beyond those of the describing function: one amplitude-dependent interface; the
//! slip amplitude taken as the free whirl's.

use serde::Serialize;

use crate::analysis::harmonic_balance::{HarmonicSettings, harmonic_balance};
use crate::analysis::modes::{ModalOptions, Orbit};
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
    /// whether the joint slips in the response there, which is then harmonic balance's with the
    /// joint's own law (module docs) rather than the stuck linear one
    pub slipping: Vec<bool>,
    /// `u = −min ζ` of the rotor so linearized (> 0: unstable)
    pub instability: Vec<f64>,
    /// notes on the range and the model
    pub warnings: Vec<String>,
}

/// A linear joint of constant 4 × 4 stiffness and damping (SI).
fn averaged(k: &[[f64; 4]; 4], c: &[[f64; 4]; 4]) -> crate::model::law::Tabulated {
    let entry = |v: f64| (v != 0.0).then_some(crate::model::table::SpeedTable::Constant(v));
    crate::model::law::Tabulated {
        k: std::array::from_fn(|a| std::array::from_fn(|b| entry(k[a][b]))),
        c: std::array::from_fn(|a| std::array::from_fn(|b| entry(c[a][b]))),
        ..Default::default()
    }
}

/// The harmonics of the speed the slipping response keeps (module docs).
pub const RESPONSE_HARMONICS: usize = 5;

/// The slipping response's Newton iterations at most, and the residual `‖R‖/‖Δ‖` it must reach
/// to count (else the stuck response stands in, with a warning).
pub const RESPONSE_ITERATIONS: usize = 25;
/// (see [`RESPONSE_ITERATIONS`])
pub const RESPONSE_TOLERANCE: f64 = 1e-6;

/// One speed of the scan: the response's forward and backward circles, the amplitude the joint
/// is linearized at, its first slip, whether it slips in the response, and `u = −min ζ`.
#[derive(Clone, Copy, Debug)]
struct Point {
    forward: f64,
    backward: f64,
    amplitude: f64,
    first_slip: f64,
    slipping: bool,
    instability: f64,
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
    let forcing = unbalance_spin_ratio(model, unbalance)?;
    let joint_spin = model.shafts[model.shaft_of_station(joint.i)].spin_ratio;
    // harmonic balance holds a response periodic with one revolution
    let balanced = forcing == 1.0 && joint_spin.fract() == 0.0;
    let stuck = joint.law.linear_at_small_amplitude();
    if !stuck && !balanced {
        return Err(crate::Error::WrongConnection {
            connection: joint.name.clone(),
            problem: format!(
                "its {} law has no stuck linearization, and its slipping response by harmonic balance needs the unbalance and the joint on shafts turning at whole multiples of the speed (the unbalance's at 1); a stick-slip or micro-slip law has one",
                joint.law.name()
            ),
        });
    }
    let speeds = scan_grid(set)?;
    let mut warnings = model.check_range(set.lo, set.hi)?;
    let (notes, balance_notes) = (std::sync::Mutex::new(Vec::new()), std::sync::Mutex::new(Vec::<(f64, String)>::new()));
    let unresolved = std::sync::Mutex::new(Vec::<(f64, f64)>::new());
    let at = |rpm: f64| -> crate::Result<Point> {
        let first_slip = joint.law.slip_summary(crate::units::rpm_to_rad(rpm) * joint_spin).map_or(0.0, |s| s.first_slip);
        let slip_of = |o: &Orbit| if joint_spin == forcing { o.backward } else { o.forward + o.backward };
        let linear = if stuck { Some(relative_tilt(sys, rpm, forcing, unbalance, joint.i, joint.j)?) } else { None };
        let slipping = rpm > 0.0 && linear.as_ref().is_none_or(|o| slip_of(o) > first_slip);
        let amplitude_options =
            |a: f64| ModalOptions { assembly: crate::assembly::AssemblyOptions { amplitude: (a > 0.0).then_some(a), ..set.modal.assembly }, ..set.modal };
        let (o, u) = match linear {
            Some(o) if !slipping || !balanced => {
                if slipping {
                    notes.lock().unwrap_or_else(|e| e.into_inner()).push(rpm);
                }
                (o, instability(sys, rpm, amplitude_options(slip_of(&o)))?.0)
            }
            _ if rpm == 0.0 => (Orbit { ratio: 0.0, forward: 0.0, backward: 0.0 }, instability(sys, rpm, amplitude_options(0.0))?.0),
            _ => {
                let hb = harmonic_balance(
                    sys,
                    &HarmonicSettings { unbalance: unbalance.to_vec(), max_iterations: RESPONSE_ITERATIONS, ..HarmonicSettings::new(rpm, RESPONSE_HARMONICS) },
                )?;
                // (the model's own notes on the speed are the range's, reported once)
                let model_notes = model.check_speed(rpm)?;
                let news: Vec<(f64, String)> =
                    hb.warnings.iter().filter(|w| !model_notes.contains(w)).map(|w| (rpm, format!("the slipping response at {rpm:.1} rpm: {w}"))).collect();
                balance_notes.lock().unwrap_or_else(|e| e.into_inner()).extend(news);
                match (hb.residual <= RESPONSE_TOLERANCE, linear) {
                    (true, _) => {
                        let hj = &hb.joints[0];
                        let r = &hj.relative[1];
                        // the rotor with the joint its averaged tangent
                        let mut held = model.clone();
                        let c = held.connections.iter_mut().find(|c| c.name == joint.name).expect("the joint");
                        c.law = std::sync::Arc::new(averaged(&hj.mean_stiffness, &hj.mean_damping));
                        (Orbit::of(r[2], r[3]), instability(&System::new(&held)?, rpm, amplitude_options(0.0))?.0)
                    }
                    (false, Some(o)) => {
                        unresolved.lock().unwrap_or_else(|e| e.into_inner()).push((rpm, hb.residual));
                        (o, instability(sys, rpm, amplitude_options(slip_of(&o)))?.0)
                    }
                    (false, None) => {
                        return Err(crate::Error::NoResult {
                            analysis: "unbalance threshold",
                            why: format!(
                                "the slipping response at {rpm:.1} rpm did not converge (harmonic balance's residual {:.1e}), and the {} law has no stuck response to fall back on",
                                hb.residual,
                                joint.law.name()
                            ),
                        });
                    }
                }
            }
        };
        Ok(Point { forward: o.forward, backward: o.backward, amplitude: slip_of(&o), first_slip, slipping, instability: u })
    };
    let task = crate::progress::Task::start("unbalance threshold", speeds.len());
    let scan: Vec<Point> = par_map(&speeds, |&r| {
        let v = at(r);
        task.tick();
        v
    })
    .into_iter()
    .collect::<crate::Result<_>>()?;
    // u is the margin beyond each root's round-off allowance: positive is unstable
    let unstable = |p: &Point| p.instability > 0.0;
    let mut threshold_rpm = None;
    let mut slip_amplitude_at_threshold = None;
    if let Some(k) = scan.iter().position(unstable) {
        let (mut lo, mut hi) = (if k == 0 { speeds[0] } else { speeds[k - 1] }, speeds[k]);
        let mut a_hi = scan[k].amplitude;
        if k > 0 {
            while hi - lo > 0.1 {
                let mid = 0.5 * (lo + hi);
                let p = at(mid)?;
                if unstable(&p) {
                    (hi, a_hi) = (mid, p.amplitude);
                } else {
                    lo = mid;
                }
            }
        }
        threshold_rpm = Some(hi);
        slip_amplitude_at_threshold = Some(a_hi);
    }
    let mut approximate = notes.into_inner().unwrap_or_else(|e| e.into_inner());
    if !approximate.is_empty() {
        approximate.sort_by(f64::total_cmp);
        warnings.push(format!(
            "the joint slips in the stuck response from {:.1} rpm, but the unbalance turns at {forcing} × the speed: the response there is the stuck one, not harmonic balance's (which needs a period of one revolution)",
            approximate[0]
        ));
    }
    let mut unresolved = unresolved.into_inner().unwrap_or_else(|e| e.into_inner());
    if !unresolved.is_empty() {
        unresolved.sort_by(|a, b| a.0.total_cmp(&b.0));
        warnings.push(format!(
            "harmonic balance did not converge for the slipping response at {} (residuals up to {:.1e}): the stuck response, with the joint linearized at its slip, is used there",
            unresolved.iter().map(|(r, _)| format!("{r:.1}")).collect::<Vec<_>>().join(", ") + " rpm",
            unresolved.iter().map(|u| u.1).fold(0.0, f64::max)
        ));
    }
    // by speed, whichever core ran them (Newton's own notes are in the summary above)
    let mut balance_notes = balance_notes.into_inner().unwrap_or_else(|e| e.into_inner());
    balance_notes.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    warnings.extend(balance_notes.into_iter().map(|(_, w)| w).filter(|w| !w.contains("Newton's method")));
    Ok(DisturbanceThreshold {
        interface: joint.name.clone(),
        threshold_rpm,
        slip_amplitude_at_threshold,
        speeds_rpm: speeds,
        forward_tilt: scan.iter().map(|p| p.forward).collect(),
        backward_tilt: scan.iter().map(|p| p.backward).collect(),
        slip_amplitude: scan.iter().map(|p| p.amplitude).collect(),
        first_slip: scan.iter().map(|p| p.first_slip).collect(),
        slipping: scan.iter().map(|p| p.slipping).collect(),
        instability: scan.iter().map(|p| p.instability).collect(),
        warnings,
    })
}
