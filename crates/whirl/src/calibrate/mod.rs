//! Calibration of an interface's coefficients to a measured threshold speed (and unstable-mode
//! frequency), the workflow the dissertation did "by trial and error until the simulated results match
//! the experimental values" (ch. VIII).
//!
//! A calibration is model updating ([`crate::update`]) with one or two targets. For a target
//! threshold Ω*, the interface's moment damping C (a log scale over `[c_min, c_max]`) is the
//! root of `Ω_th(C) − Ω*`, where Ω_th is [`crate::analysis::threshold::threshold`]: bracketed from
//! the model's C and closed by regula falsi (the update's one-parameter root; a stable model
//! counts as Ω_th = +∞, and each search stops at the scan speed past Ω*), within `tol_rpm`.
//! More friction lowers the threshold, down to a floor near the first forward critical speed:
//! as C grows, the interface locks and the rotor whirls without slipping, so a target below
//! that floor is unreachable and is reported as such. With a target frequency as well, C is
//! first found so at the model's moment stiffness K (10³ N·m/rad where it has none), then C and
//! K together by the update's Levenberg–Marquardt on the threshold (±1 rpm) and the unstable
//! mode's frequency (±1 cpm); a frequency left more than 1 % off is reported as out of reach,
//! with the frequencies the stiffnesses tried gave. The threshold's sensitivity dΩ/dC is the
//! update's, at the solution.
//!
//! [`modal_damping`] calibrates C to a measured modal damping instead (a rap test's ζ, App. B).

use crate::error::CalibrationFailure;
use serde::Serialize;

pub mod modal_damping;

use crate::analysis::modes::Whirl;
use crate::analysis::threshold::ThresholdSettings;
use crate::assembly::System;
use crate::model::{ConnectionKind, Model};
use crate::units::UnitSystem;
use crate::update::{Base, Parameter, Problem, Scale, Search, Target, TargetKind, update};

/// A calibrated interface.
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// the interface(s), comma separated
    pub connection: String,
    /// calibrated moment damping, N·m·s/rad
    pub moment_damping: f64,
    /// moment stiffness used (calibrated when a frequency target was given), N·m/rad
    pub moment_stiffness: f64,
    /// the threshold of the calibrated model, rpm
    pub threshold_rpm: Option<f64>,
    /// its unstable mode's frequency, cpm
    pub frequency_cpm: Option<f64>,
    /// its unstable mode's whirl
    pub whirl: Option<Whirl>,
    /// the target threshold, rpm
    pub target_threshold_rpm: f64,
    /// the target frequency, cpm
    pub target_frequency_cpm: Option<f64>,
    /// dΩ_th/dC (rpm per N·m·s/rad) and the elasticity d ln Ω_th / d ln C at the solution
    pub threshold_sensitivity: Option<f64>,
    /// d ln Ω_th / d ln C at the solution
    pub threshold_elasticity: Option<f64>,
    /// (C, threshold) pairs evaluated, N·m·s/rad and rpm (null: stable over the range)
    pub history: Vec<(f64, Option<f64>)>,
    /// threshold searches used
    pub threshold_evaluations: usize,
    /// why a target was not met, when it was not
    pub notes: Vec<String>,
}

/// Search settings.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// threshold search range and scan step, rpm
    pub range: (f64, f64),
    /// threshold scan step, rpm
    pub step: f64,
    /// bounds of C, N·m·s/rad (0 < c_min < c_max)
    pub c_min: f64,
    /// upper bound of C, N·m·s/rad
    pub c_max: f64,
    /// stop when |Ω_th − Ω*| is below this (rpm)
    pub tol_rpm: f64,
}

/// The calibratable moment damping and stiffness `(C, K)` of a connection, if its law has them
/// ([`crate::model::law::ConnectionLaw::moment_coefficients`]).
fn moments(model: &Model, i: usize) -> Option<(f64, f64)> {
    model.connections[i].law.moment_coefficients()
}

/// The model with moment damping `c_si` (and stiffness `k_si`, else each law's own) on the
/// interfaces `idx`.
fn set_interface(model: &Model, idx: &[usize], c_si: f64, k_si: Option<f64>) -> Model {
    let mut m = model.clone();
    for &i in idx {
        let Some((_, k)) = moments(model, i) else { continue };
        if let Some(law) = model.connections[i].law.with_moment_coefficients(c_si, k_si.unwrap_or(k)) {
            m.connections[i].law = law;
        }
    }
    m
}

/// The updating problem of a calibration: `parameters` of the built `model`, the `targets`, a
/// root accepted within `tol` of the target's 1 rpm uncertainty.
fn problem(model: Model, parameters: Vec<Parameter>, targets: Vec<Target>, tol: f64) -> Problem {
    Problem { base: Base::Built(model), units: UnitSystem::Si, parameters, choices: Vec::new(), targets, starts: 1, max_iterations: 40, root_tolerance: tol }
}

/// Calibrate the interface(s) `key` — a name or `i-j`, or several separated by commas, which
/// then share one C (and K) — to the target threshold (and frequency).
pub fn calibrate(model: &Model, key: &str, target_rpm: f64, target_cpm: Option<f64>, s: Settings) -> crate::Result<Calibration> {
    let idx = calibrated_interfaces(model, key)?;
    check_settings(target_rpm, target_cpm, &s)?;
    let (c_given, k_given) = moments(model, idx[0]).unwrap_or_default();
    let c0 = if c_given > 0.0 { c_given } else { s.c_min.max(1.0).min(s.c_max) };
    let names: Vec<String> = idx.iter().map(|&i| model.connections[i].name.clone()).collect();
    let key = key.split(',').map(str::trim).collect::<Vec<_>>().join(",");
    let path = |what: &str| format!("connection.{key}.{what}");
    let search = Search { range: s.range, step: s.step };
    let threshold = Target { name: "threshold (rpm)".into(), set: Vec::new(), kind: TargetKind::Threshold(search), value: target_rpm, uncertainty: 1.0 };
    let damping = |start: f64| Parameter {
        path: path("moment_damping"),
        name: "moment damping (N·m·s/rad)".into(),
        min: s.c_min,
        max: s.c_max,
        scale: Scale::Log,
        start: Some(start),
    };
    // with a frequency target, C is first found at the starting K
    let k0 = match target_cpm {
        Some(_) if k_given <= 0.0 => 1e3,
        _ => k_given,
    };
    let base = if k0 != k_given { set_interface(model, &idx, c0, Some(k0)) } else { model.clone() };
    let first = match update(&problem(base.clone(), vec![damping(c0)], vec![threshold.clone()], s.tol_rpm)) {
        Ok(u) => u,
        Err(e) => return Err(unreached(&base, &idx, target_rpm, &s, c0).unwrap_or(e)),
    };
    let r = first.targets[0].normalized_residual;
    if r.abs() > s.tol_rpm {
        let at = first.targets[0].model;
        return Err(crate::Error::Calibration {
            target_rpm,
            failure: match r > 0.0 {
                true => CalibrationFailure::FloorAboveTarget { lowest_rpm: at, max_damping: s.c_max },
                false => CalibrationFailure::BelowTargetAtMinimum { threshold_rpm: at, min_damping: s.c_min },
            },
        });
    }
    let mut fitted = first;
    if let Some(fstar) = target_cpm {
        let stiffness = Parameter {
            path: path("moment_stiffness"),
            name: "moment stiffness (N·m/rad)".into(),
            min: k0 * 1e-6,
            max: k0 * 1e6,
            scale: Scale::Log,
            start: Some(k0),
        };
        let frequency = Target {
            name: "unstable mode's frequency (Hz)".into(),
            kind: TargetKind::ThresholdFrequency(search),
            value: fstar / 60.0,
            uncertainty: 1.0 / 60.0,
            ..threshold.clone()
        };
        let c1 = fitted.parameters[0].value;
        let second = update(&problem(model.clone(), vec![damping(c1), stiffness], vec![threshold.clone(), frequency], s.tol_rpm))?;
        let reached = second.targets[1].model * 60.0;
        if !((reached - fstar).abs() <= 0.01 * fstar) {
            let tried: Vec<(f64, f64)> = second.history.iter().filter_map(|(x, y)| Some((x[1], y.as_ref()?[1] * 60.0))).collect();
            let span = |f: fn(&(f64, f64)) -> f64| tried.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| (a.0.min(v), a.1.max(v)));
            return Err(crate::Error::Calibration {
                target_rpm,
                failure: CalibrationFailure::FrequencyOutOfReach {
                    target_cpm: fstar,
                    stiffness_range: span(|p| p.0),
                    frequency_range_cpm: span(|p| p.1),
                    closest_cpm: reached,
                },
            });
        }
        fitted.history.extend(second.history);
        fitted.evaluations += second.evaluations;
        fitted.parameters = second.parameters;
        fitted.sensitivity = second.sensitivity;
    }
    let c = fitted.parameters[0].value;
    let k = fitted.parameters.get(1).map_or(k0, |p| p.value);
    // the calibrated model's own threshold over the whole range, with its unstable mode
    let m = set_interface(model, &idx, c, Some(k));
    let t = crate::analysis::threshold::threshold(&System::new(&m)?, &ThresholdSettings { step: s.step, ..ThresholdSettings::new(s.range.0, s.range.1) })?;
    let um = t.unstable_mode.as_ref();
    let sens = fitted.sensitivity[0][0];
    Ok(Calibration {
        connection: names.join(","),
        moment_damping: c,
        moment_stiffness: k,
        threshold_rpm: t.threshold_rpm,
        frequency_cpm: um.map(|m| m.frequency_cpm),
        whirl: um.map(|m| m.whirl),
        target_threshold_rpm: target_rpm,
        target_frequency_cpm: target_cpm,
        threshold_sensitivity: sens.is_finite().then_some(sens),
        threshold_elasticity: t.threshold_rpm.map(|t| sens * c / t).filter(|e| e.is_finite()),
        history: fitted.history.iter().map(|(x, y)| (x[0], y.as_ref().map(|y| y[0]).filter(|t| t.is_finite()))).collect(),
        threshold_evaluations: fitted.evaluations + 1,
        notes: Vec::new(),
    })
}

/// Why no moment damping could be found, when it is that the target is out of reach: over a
/// grid of C a decade apart across the bounds (and C's own start), each threshold searched over
/// the whole range, the model is stable at every C, or its lowest threshold (the floor) is
/// above the target. (The floor is not at the largest C: a locked interface feeds no whirl.)
fn unreached(base: &Model, idx: &[usize], target_rpm: f64, s: &Settings, c0: f64) -> Option<crate::Error> {
    let decades = (s.c_max / s.c_min).log10().ceil() as i32;
    let grid = (0..=decades).map(|k| (s.c_min * 10f64.powi(k)).min(s.c_max)).chain([c0]);
    let mut lowest: Option<f64> = None;
    for c in grid {
        let m = set_interface(base, idx, c, None);
        let t =
            crate::analysis::threshold::threshold(&System::new(&m).ok()?, &ThresholdSettings { step: s.step, ..ThresholdSettings::new(s.range.0, s.range.1) })
                .ok()?;
        lowest = match (lowest, t.threshold_rpm) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
    }
    let failure = match lowest {
        None => CalibrationFailure::StableThroughout { range_rpm: s.range, max_damping: s.c_max },
        Some(lowest) if lowest > target_rpm => CalibrationFailure::FloorAboveTarget { lowest_rpm: lowest, max_damping: s.c_max },
        Some(_) => return None,
    };
    Some(crate::Error::Calibration { target_rpm, failure })
}

/// The interfaces named by `key` (comma-separated names or `i-j`), each an `[[interface]]`
/// whose law has a moment damping and stiffness to calibrate.
fn calibrated_interfaces(model: &Model, key: &str) -> crate::Result<Vec<usize>> {
    let mut idx = Vec::new();
    for k in key.split(',').map(str::trim) {
        let i = model.connection_index(k)?;
        let con = &model.connections[i];
        if con.kind != ConnectionKind::Interface || moments(model, i).is_none() {
            return Err(crate::Error::WrongConnection {
                connection: k.to_string(),
                problem: format!(
                    "it is a {} with the {} law; calibrate works on the moment damping of a viscous [[interface]]",
                    con.kind.as_str(),
                    con.law.name()
                ),
            });
        }
        idx.push(i);
    }
    Ok(idx)
}

/// The targets and settings a calibration accepts.
fn check_settings(target_rpm: f64, target_cpm: Option<f64>, s: &Settings) -> crate::Result<()> {
    let bad = |name: &str, value: f64, expected: &str| crate::Error::InvalidArgument {
        name: name.into(),
        value: crate::error::num(value),
        expected: expected.into(),
    };
    if !(target_rpm > s.range.0 && target_rpm < s.range.1) {
        return Err(bad("target threshold", target_rpm, &format!("must lie inside the search range {}..{} rpm", s.range.0, s.range.1)));
    }
    if !(s.step > 0.0 && s.step.is_finite() && (s.range.1 - s.range.0) / s.step <= 100_000.0) {
        return Err(bad("step", s.step, "the threshold scan step must be a positive, finite number of rpm, at most 100000 steps over the range"));
    }
    if let Some(f) = target_cpm.filter(|f| !(*f > 0.0 && f.is_finite())) {
        return Err(bad("target frequency", f, "must be a positive number of cpm"));
    }
    if !(s.c_min > 0.0 && s.c_min.is_finite()) {
        return Err(bad("c_min", s.c_min, "the lower bound of the moment damping must be a positive number"));
    }
    if !(s.c_max > s.c_min && s.c_max.is_finite()) {
        return Err(bad("c_max", s.c_max, &format!("the upper bound of the moment damping must be finite and above c_min = {}", s.c_min)));
    }
    Ok(())
}
