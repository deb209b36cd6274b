//! Calibration of an interface's coefficients to a measured threshold speed (and unstable-mode
//! frequency), the workflow the dissertation did "by trial and error until the simulated results match
//! the experimental values" (ch. VIII).
//!
//! For a target threshold Ω*, the interface's moment damping C is found by bracketing and
//! bisection in log C of `Ω_th(C) − Ω*`, where Ω_th is [`crate::analysis::threshold::threshold`] (a
//! stable model counts as Ω_th = +∞). More friction lowers the threshold, down to a floor near
//! the first forward critical speed: as C grows, the interface locks and the rotor whirls
//! without slipping, so a target below that floor is unreachable and is reported as such.
//! With a target frequency as well, the moment stiffness K is found by the secant method in
//! log K on the unstable mode's frequency, calibrating C at every K.
//!
//! [`modal_damping`] calibrates C to a measured modal damping instead (a rap test's ζ, App. B).

use crate::error::CalibrationFailure;
use serde::Serialize;

pub mod modal_damping;

use crate::analysis::modes::Whirl;
use crate::analysis::threshold::{ThresholdSettings, threshold};
use crate::assembly::System;
use crate::model::{ConnectionKind, Model};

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

/// Threshold (rpm), unstable-mode frequency (cpm) and whirl of one evaluation.
type Outcome = (Option<f64>, Option<f64>, Option<Whirl>);

/// A calibration's C and K (SI) with the [`Outcome`] they give.
type Calibrated = (f64, f64, Option<f64>, Option<f64>, Option<Whirl>);

struct Evaluator<'a> {
    model: &'a Model,
    idx: Vec<usize>,
    s: Settings,
    history: Vec<(f64, Option<f64>)>,
    evals: usize,
    /// progress, counted in threshold evaluations (a typical calibration takes 20 to 40)
    task: crate::progress::Task,
}

impl Evaluator<'_> {
    /// Threshold (rpm) and unstable-mode frequency for C, K in SI, searched up to the first scan
    /// speed past `target` (rpm) when one is given: whether the threshold is above or below the
    /// target is all the bisection asks, the scan grid is the full range's (same start and
    /// step, so a threshold at or below the target is found exactly as the full search finds
    /// it), and a threshold beyond is reported as none, i.e. above.
    fn eval_upto(&mut self, c: f64, k: Option<f64>, target: Option<f64>) -> crate::Result<Outcome> {
        self.task.set(self.evals);
        let m = set_interface(self.model, &self.idx, c, k);
        let sys = System::new(&m)?;
        let (lo, step) = (self.s.range.0, self.s.step);
        let hi = target.map_or(self.s.range.1, |t| (lo + step * (((t - lo) / step).floor() + 1.0)).min(self.s.range.1));
        let t = threshold(&sys, &ThresholdSettings { step, ..ThresholdSettings::new(lo, hi) })?;
        self.evals += 1;
        self.history.push((c, t.threshold_rpm));
        let um = t.unstable_mode.as_ref();
        Ok((t.threshold_rpm, um.map(|m| m.frequency_cpm), um.map(|m| m.whirl)))
    }

    /// C (SI) giving the target threshold at stiffness k, with its result.
    fn calibrate_c(&mut self, target: f64, k: Option<f64>, c_start: f64) -> crate::Result<(f64, Outcome)> {
        let (c_min, c_max) = (self.s.c_min, self.s.c_max);
        let above = |t: Option<f64>| t.is_none_or(|t| t > target);
        let mut c = c_start.clamp(c_min, c_max);
        let upto = Some(target);
        let mut r = self.eval_upto(c, k, upto)?;
        let (mut lo, mut hi);
        if above(r.0) {
            // too little friction: grow C
            lo = c;
            loop {
                if c >= c_max {
                    // the searches stopped at the target: the full range tells the lowest threshold
                    self.eval_upto(c, k, None)?;
                    let best = self.history.iter().filter_map(|h| h.1).fold(f64::INFINITY, f64::min);
                    return Err(crate::Error::Calibration {
                        target_rpm: target,
                        failure: match best.is_finite() {
                            true => CalibrationFailure::FloorAboveTarget { lowest_rpm: best, max_damping: c_max },
                            false => CalibrationFailure::StableThroughout { range_rpm: self.s.range, max_damping: c_max },
                        },
                    });
                }
                c = (c * 4.0).min(c_max);
                r = self.eval_upto(c, k, upto)?;
                if !above(r.0) {
                    hi = c;
                    break;
                }
                lo = c;
            }
        } else {
            hi = c;
            loop {
                if c <= c_min {
                    return Err(crate::Error::Calibration {
                        target_rpm: target,
                        failure: CalibrationFailure::BelowTargetAtMinimum { threshold_rpm: r.0.unwrap_or(f64::NAN), min_damping: c_min },
                    });
                }
                c = (c / 4.0).max(c_min);
                r = self.eval_upto(c, k, upto)?;
                if above(r.0) {
                    lo = c;
                    break;
                }
                hi = c;
            }
        }
        // bisection in log C: lo is above the target (or stable), hi below
        let mut best = (hi, self.eval_upto(hi, k, upto)?);
        for _ in 0..60 {
            if best.1.0.is_some_and(|t| (t - target).abs() <= self.s.tol_rpm) {
                break;
            }
            let mid = (lo * hi).sqrt();
            let rm = self.eval_upto(mid, k, upto)?;
            if above(rm.0) {
                lo = mid;
            } else {
                hi = mid;
            }
            if rm.0.is_some_and(|t| (t - target).abs() < best.1.0.map_or(f64::INFINITY, |b| (b - target).abs())) {
                best = (mid, rm);
            }
            if hi / lo < 1.0 + 1e-12 {
                break;
            }
        }
        Ok(best)
    }
}

/// Calibrate the interface(s) `key` — a name or `i-j`, or several separated by commas, which
/// then share one C (and K) — to the target threshold (and frequency).
pub fn calibrate(model: &Model, key: &str, target_rpm: f64, target_cpm: Option<f64>, s: Settings) -> crate::Result<Calibration> {
    let idx = calibrated_interfaces(model, key)?;
    check_settings(target_rpm, target_cpm, &s)?;
    let (c_given, k0) = moments(model, idx[0]).unwrap_or_default();
    let c0 = if c_given > 0.0 { c_given } else { s.c_min.max(1.0).min(s.c_max) };
    let names: Vec<String> = idx.iter().map(|&i| model.connections[i].name.clone()).collect();
    let mut ev = Evaluator { model, idx, s, history: Vec::new(), evals: 0, task: crate::progress::Task::start("calibrate", 40) };
    let (c, k, t, f, w) = match target_cpm {
        None => {
            let (c, (t, f, w)) = ev.calibrate_c(target_rpm, None, c0)?;
            (c, k0, t, f, w)
        }
        Some(fstar) => ev.calibrate_ck(target_rpm, fstar, k0, c0)?,
    };
    let (sens, elas) = ev.sensitivity(c, target_cpm.map(|_| k), t, target_rpm)?;
    Ok(Calibration {
        connection: names.join(","),
        moment_damping: c,
        moment_stiffness: k,
        threshold_rpm: t,
        frequency_cpm: f,
        whirl: w,
        target_threshold_rpm: target_rpm,
        target_frequency_cpm: target_cpm,
        threshold_sensitivity: sens,
        threshold_elasticity: elas,
        history: ev.history,
        threshold_evaluations: ev.evals,
        notes: Vec::new(),
    })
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

impl Evaluator<'_> {
    /// C and K for a threshold and an unstable-mode frequency `fstar` (cpm): for each K the C
    /// that gives the threshold ([`Evaluator::calibrate_c`]), K by the secant in log K on the
    /// frequency error, until within 1 cpm (an error when 1 % is not reached, saying what range
    /// the frequency moves over).
    fn calibrate_ck(&mut self, target_rpm: f64, fstar: f64, k0: f64, c0: f64) -> crate::Result<Calibrated> {
        let mut k_a = if k0 > 0.0 { k0 } else { 1e3 };
        let (mut c, (mut t, mut f, mut w)) = self.calibrate_c(target_rpm, Some(k_a), c0)?;
        let mut e_a = f.unwrap_or(f64::NAN) - fstar;
        let mut k_b = k_a * 2.0;
        let mut out = (c, k_a, t, f, w);
        let mut seen: Vec<(f64, f64)> = f.map(|x| vec![(k_a, x)]).unwrap_or_default();
        for _ in 0..12 {
            if e_a.abs() <= 1.0 {
                break;
            }
            (c, (t, f, w)) = self.calibrate_c(target_rpm, Some(k_b), c)?;
            if let Some(x) = f {
                seen.push((k_b, x));
            }
            let e_b = f.unwrap_or(f64::NAN) - fstar;
            if e_b.abs() < (out.3.unwrap_or(f64::NAN) - fstar).abs() {
                out = (c, k_b, t, f, w);
            }
            if e_b.abs() <= 1.0 || !(e_b.is_finite() && e_a.is_finite()) || e_b == e_a {
                break;
            }
            let (la, lb) = (k_a.ln(), k_b.ln());
            let ln = (lb - e_b * (lb - la) / (e_b - e_a)).clamp(lb - 4.6, lb + 4.6);
            (k_a, e_a) = (k_b, e_b);
            k_b = ln.exp();
        }
        if out.3.is_none_or(|fr| (fr - fstar).abs() > 0.01 * fstar) {
            let (lo, hi) = seen.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| (a.0.min(p.1), a.1.max(p.1)));
            let (klo, khi) = seen.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| (a.0.min(p.0), a.1.max(p.0)));
            return Err(crate::Error::Calibration {
                target_rpm,
                failure: CalibrationFailure::FrequencyOutOfReach {
                    target_cpm: fstar,
                    stiffness_range: (klo, khi),
                    frequency_range_cpm: (lo, hi),
                    closest_cpm: out.3.unwrap_or(f64::NAN),
                },
            });
        }
        Ok(out)
    }

    /// The threshold's sensitivity dΩ/dC and elasticity d ln Ω / d ln C at C (with K when
    /// given), by central differences of ±2 % in C, each threshold searched to 25 % past the
    /// target first and over the whole range if it lies beyond.
    fn sensitivity(&mut self, c: f64, k: Option<f64>, t: Option<f64>, target_rpm: f64) -> crate::Result<(Option<f64>, Option<f64>)> {
        let mut near = |c: f64| -> crate::Result<Option<f64>> {
            match self.eval_upto(c, k, Some(target_rpm * 1.25))?.0 {
                Some(t) => Ok(Some(t)),
                None => Ok(self.eval_upto(c, k, None)?.0),
            }
        };
        let tp = near(c * 1.02)?;
        let tm = near(c / 1.02)?;
        Ok(match (tp, tm, t) {
            (Some(a), Some(b), Some(t0)) => {
                let d = (a - b) / (c * 1.02 - c / 1.02);
                (Some(d), Some(d * c / t0))
            }
            _ => (None, None),
        })
    }
}
