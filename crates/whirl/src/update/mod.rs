//! Model updating: parameters of a model fitted to measured values by weighted least squares
//! (Friswell & Mottershead, *Finite Element Model Updating in Structural Dynamics*, 1995,
//! ch. 6–7), with discrete choices searched over — what the dissertation did by trial and
//! error until the simulation matched the test (Jafri 2007, ch. VIII).
//!
//! An updating file (TOML), read by [`crate::io::update_file`]:
//! ```toml
//! [update]
//! starts = 4                  # Levenberg–Marquardt runs: the model's own values, then Halton points
//!
//! [[parameter]]
//! path = "interface.0.moment_damping"   # a dotted path, as in study files, in the model file's units
//! min = 10.0
//! max = 1e6                   # scale = "log" (the default when max/min ≥ 100) or "linear"
//!
//! [[choice]]
//! path = "shaft.0.beam"
//! values = ["timoshenko", "euler-bernoulli"]
//!
//! [[choice]]                  # or named options, each a set of changes as a study case's
//! name = "bearing span"
//! options = [{ name = "42 in" }, { name = "40 in", set = { "shaft.0.element.0.length" = 6.25 } }]
//!
//! [[target]]
//! kind = "damping_ratio"      # frequency, damping_ratio, log_dec, critical_speed, threshold, threshold_frequency
//! value = 0.016
//! uncertainty = 0.002
//! near_hz = 128.0             # the mode nearest this frequency (Hz)
//! free_free = true            # or speed_rpm = 3000
//! ```
//! Targets: `frequency` (a mode's damped frequency, Hz), `damping_ratio` and `log_dec` (its ζ
//! and δ), each of the mode nearest `near_hz` at `speed_rpm` (default 0) or free-free;
//! `critical_speed` (the `n`-th damped critical speed of forward whirl, rpm, on the Campbell
//! grid `speeds`, default "0:15000:100"); `threshold` (rpm) and `threshold_frequency` (the
//! unstable mode's, Hz), searched over `range` (default "0:15000") with scan `step` (100);
//! `response_peak` (rpm) and `response_peak_amplitude` (the major axis there, zero to peak, in
//! the model's length unit) of the `n`-th peak at station `probe` of the response to
//! `unbalance = [station, magnitude, degrees]` (magnitude in the model's units) on `speeds`.
//! A target measured on a variant of the rig (the rap test with the disk moved) carries the
//! changes that make it, `set = { … }` as a study case's, applied after the parameters.
//!
//! **The fit.** Each parameter is mapped to u ∈ [0, 1] over its bounds (linearly, or in
//! log₁₀ for `scale = "log"`); the weighted residuals `r_i = (y_i(u) − y_i*)/σ_i` are
//! minimized by Levenberg–Marquardt (Marquardt 1963, with the diagonal of JᵀJ as the damping's
//! scale) on a Jacobian of forward differences (10⁻⁴ in u), each step projected onto the bounds;
//! it stops when the cost ½Σr² changes by less than 1e-10 (1 + cost), the step is below 1e-9,
//! after `max_iterations`, or, with as many targets as parameters, when every |r_i| is within
//! 10⁻³ (the targets met to a thousandth of their uncertainties). One parameter and one target make a root instead: from the start,
//! steps of 0.05, 0.1, 0.2, … in u alternately up and down until r changes sign (a threshold
//! above its range counting as +∞, each threshold searched only to the scan speed past its
//! measured value), then regula falsi (Illinois' variant; bisection while an end is infinite)
//! until |r| ≤ 10⁻³; with no change of sign within the bounds, the point of smallest |r| (what
//! [`crate::calibrate`] uses, where a threshold is undefined over part of the range and
//! Levenberg–Marquardt could not start). The first start is each parameter's `start`, else the model's own
//! value (clamped into the bounds; a parameter the model lacks starts mid-range), the others the
//! Halton sequence (bases 2, 3, 5, …). Every combination of the choices is fitted so; the best χ² = Σr² wins, and every
//! combination's χ² is reported, so that choices the data cannot tell apart show as χ² within
//! a few units of each other.
//!
//! **What the data determine.** At the solution, the parameters' covariance in u is
//! `(JᵀJ)⁻¹` (σ_i are the targets' standard uncertainties), mapped to each parameter's own
//! scale, with the correlations; the singular values of the weighted Jacobian J, and for each
//! small one (below 1e-3 of the largest, or a standard deviation wider than the bounds) its
//! right singular vector: the combination of parameters the data leave undetermined.
//! A point where a target cannot be computed (a threshold outside its range, a lost mode) is a
//! rejected step (a difference of the Jacobian is then taken the other way; with neither, the
//! run ends at its last point); at the start it is an error naming the target.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::path::PathBuf;

use serde::Serialize;
use toml::Value;

use crate::analysis::modes::{self, ModalOptions};
use crate::analysis::threshold::{ThresholdSettings, threshold};
use crate::assembly::System;
use crate::model::Model;

/// How a parameter is mapped onto [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// linearly between the bounds
    Linear,
    /// in log₁₀ between the bounds
    Log,
}

/// A continuous parameter.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// the dotted path into the model file
    pub path: String,
    /// its name in reports
    pub name: String,
    /// bounds, in the model file's units
    pub min: f64,
    /// upper bound
    pub max: f64,
    /// the mapping onto [0, 1]
    pub scale: Scale,
    /// where the fit starts: the file's `start`, else the model's own value, where it has one
    pub start: Option<f64>,
}

impl Parameter {
    fn to_u(&self, x: f64) -> f64 {
        match self.scale {
            Scale::Linear => (x - self.min) / (self.max - self.min),
            Scale::Log => (x / self.min).log10() / (self.max / self.min).log10(),
        }
    }
    fn at_u(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.min + u * (self.max - self.min),
            Scale::Log => self.min * (self.max / self.min).powf(u),
        }
    }
    /// dx/du at u
    fn dx_du(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.max - self.min,
            Scale::Log => self.at_u(u) * (self.max / self.min).ln(),
        }
    }
}

/// A discrete choice: options, each a name and the changes (dotted path, value) it makes.
#[derive(Clone, Debug)]
pub struct Choice {
    /// its name in reports
    pub name: String,
    /// the options to choose between
    pub options: Vec<(String, Vec<(String, Value)>)>,
}

/// Which mode a modal target reads: the one nearest `near_hz` at `speed_rpm`, free-free or not.
#[derive(Clone, Copy, Debug)]
pub struct ModeOf {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// the mode's frequency, roughly, Hz
    pub near_hz: f64,
    /// the rotor hung free-free ([`Model::free_free`])
    pub free_free: bool,
}

/// Where a threshold is searched.
#[derive(Clone, Copy, Debug)]
pub struct Search {
    /// the range, rpm
    pub range: (f64, f64),
    /// the scan step, rpm
    pub step: f64,
}

/// What a target measures.
#[derive(Clone, Debug)]
pub enum TargetKind {
    /// a mode's damped frequency, Hz
    Frequency(ModeOf),
    /// a mode's damping ratio
    DampingRatio(ModeOf),
    /// a mode's logarithmic decrement
    LogDec(ModeOf),
    /// the `n`-th (from 1) damped critical speed of forward whirl on a Campbell grid (rpm), rpm
    CriticalSpeed(usize, Vec<f64>),
    /// the threshold speed, rpm
    Threshold(Search),
    /// the unstable mode's frequency at the threshold, Hz
    ThresholdFrequency(Search),
    /// the speed of a peak of the unbalance response, rpm
    ResponsePeak(Peak),
    /// the amplitude at that peak (the orbit's major axis, zero to peak, in the model's length unit)
    ResponsePeakAmplitude(Peak),
}

/// Which peak of which unbalance response a target reads.
#[derive(Clone, Debug)]
pub struct Peak {
    /// the unbalance: station, kg·m (or the model's unit), phase in degrees as in the command line
    pub unbalance: crate::analysis::response::Unbalance,
    /// the station whose response peaks
    pub probe: usize,
    /// the speed grid, rpm
    pub speeds: Vec<f64>,
    /// which peak at that station, from 1 (lowest speed first)
    pub n: usize,
}

/// A measured value.
#[derive(Clone, Debug)]
pub struct Target {
    /// its name in reports
    pub name: String,
    /// the changes that make the rig it was measured on from the model (dotted path, value),
    /// applied after the parameters and choices: a test on a variant of the rig (the disk moved,
    /// a bearing removed); empty for the model itself
    pub set: Vec<(String, Value)>,
    /// what it is
    pub kind: TargetKind,
    /// the measured value
    pub value: f64,
    /// its standard uncertainty
    pub uncertainty: f64,
}

/// The model an update changes.
#[derive(Clone, Debug)]
pub enum Base {
    /// a model file and its text: parameters, choices and the targets' `set` are dotted paths
    /// into it, as a study case's changes, in the file's units
    File {
        /// the file
        path: PathBuf,
        /// its text
        text: String,
    },
    /// a built model: the parameters are an interface law's moment coefficients,
    /// `connection.KEY.moment_damping` and `connection.KEY.moment_stiffness` (KEY a connection's
    /// name or stations `i-j`, several separated by commas sharing the one value), SI; no
    /// choices, no targets' `set` (what [`crate::calibrate`] fits)
    Built(Model),
}

/// An updating problem (module docs).
#[derive(Clone, Debug)]
pub struct Problem {
    /// the model it changes
    pub base: Base,
    /// its units (the parameters', targets' and report's)
    pub units: crate::units::UnitSystem,
    /// the continuous parameters
    pub parameters: Vec<Parameter>,
    /// the discrete choices
    pub choices: Vec<Choice>,
    /// the measured values
    pub targets: Vec<Target>,
    /// Levenberg–Marquardt runs per combination of choices
    pub starts: usize,
    /// iterations per run
    pub max_iterations: usize,
    /// a problem of one parameter and one target is a root, found when |r| is below this
    /// ([`ROOT_TOLERANCE`] by default)
    pub root_tolerance: f64,
}

/// Where the root of a one-parameter, one-target problem is accepted: |r| = |y − y*|/σ below
/// a thousandth of the target's uncertainty.
pub const ROOT_TOLERANCE: f64 = 1e-3;

/// A fitted parameter.
#[derive(Clone, Debug, Serialize)]
pub struct FittedParameter {
    /// its name and path
    pub name: String,
    /// the dotted path
    pub path: String,
    /// the fitted value, in the model file's units
    pub value: f64,
    /// its standard deviation from the targets' uncertainties (first order)
    pub std: f64,
    /// its bounds
    pub bounds: [f64; 2],
    /// the fitted value is at a bound
    pub at_bound: bool,
}

/// A target at the solution.
#[derive(Clone, Debug, Serialize)]
pub struct FittedTarget {
    /// its name
    pub name: String,
    /// the measured value and its uncertainty
    pub measured: f64,
    /// its standard uncertainty
    pub uncertainty: f64,
    /// the updated model's value
    pub model: f64,
    /// (model − measured) / uncertainty
    pub normalized_residual: f64,
}

/// A direction in parameter space the data leave undetermined.
#[derive(Clone, Debug, Serialize)]
pub struct Undetermined {
    /// the singular value of the weighted Jacobian (in u)
    pub singular_value: f64,
    /// its right singular vector: each parameter's share
    pub combination: Vec<(String, f64)>,
}

/// One combination of the choices and its best fit.
#[derive(Clone, Debug, Serialize)]
pub struct Combination {
    /// the chosen value of each choice, as TOML text
    pub choices: Vec<(String, String)>,
    /// its best χ² (`None`: no start could be evaluated)
    pub chi2: Option<f64>,
    /// why it failed, when it did
    pub error: Option<String>,
}

/// The result of an update (module docs).
#[derive(Clone, Debug, Serialize)]
pub struct Update {
    /// the best combination's choices
    pub choices: Vec<(String, String)>,
    /// the fitted parameters
    pub parameters: Vec<FittedParameter>,
    /// every target at the solution
    pub targets: Vec<FittedTarget>,
    /// Σ r² at the solution
    pub chi2: f64,
    /// targets − parameters
    pub degrees_of_freedom: i64,
    /// the parameters' correlation matrix
    pub correlation: Vec<Vec<f64>>,
    /// the singular values of the weighted Jacobian, descending
    pub singular_values: Vec<f64>,
    /// the undetermined directions
    pub undetermined: Vec<Undetermined>,
    /// every combination of the choices tried
    pub combinations: Vec<Combination>,
    /// each target's sensitivity to each parameter at the solution, `∂y_i/∂x_k` in the targets'
    /// and the parameters' own units (rows the targets, columns the parameters)
    pub sensitivity: Vec<Vec<f64>>,
    /// model evaluations used
    pub evaluations: usize,
    /// the changes that make the updated model, as (path, TOML value)
    #[serde(skip)]
    pub changes: Vec<(String, Value)>,
    /// every point evaluated, in order: the parameters (their own units) and the targets' values
    /// there (`None`: one could not be computed; +∞: a threshold above the range searched)
    #[serde(skip)]
    pub history: Vec<(Vec<f64>, Option<Vec<f64>>)>,
}

/// The value of one target on a model; the analyses of a point shared between its targets.
struct Evaluator<'a> {
    problem: &'a Problem,
    evaluations: usize,
    history: Vec<(Vec<f64>, Option<Vec<f64>>)>,
    /// solving a root ([`Evaluator::root`]): a threshold target above its range is +∞, and is
    /// searched only to the scan speed past its measured value
    root_mode: bool,
    /// progress, counted in evaluations
    task: crate::progress::Task,
}

/// The index in `cache` of the value for `key`, made by `make` the first time it is asked for.
fn cached<K: PartialEq, V>(cache: &mut Vec<(K, V)>, key: K, make: impl FnOnce() -> crate::Result<V>) -> crate::Result<usize> {
    if let Some(i) = cache.iter().position(|(k, _)| *k == key) {
        return Ok(i);
    }
    cache.push((key, make()?));
    Ok(cache.len() - 1)
}

fn no(what: &str, why: String) -> crate::Error {
    crate::Error::NoResult { analysis: "update", why: format!("target \"{what}\": {why}") }
}

/// Set an interface law's moment damping or stiffness on a built model: `path` is
/// `connection.KEY.moment_damping` or `connection.KEY.moment_stiffness` ([`Base::Built`]), SI.
fn set_moment(model: &mut Model, path: &str, v: &Value) -> crate::Result<()> {
    let bad = |why: String| crate::Error::invalid("parameter", path, why);
    let value = v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).ok_or_else(|| bad(format!("a number, not {v}")))?;
    let form = || bad("connection.KEY.moment_damping or connection.KEY.moment_stiffness".into());
    let (keys, which) = path.strip_prefix("connection.").and_then(|r| r.rsplit_once('.')).ok_or_else(form)?;
    if !matches!(which, "moment_damping" | "moment_stiffness") {
        return Err(form());
    }
    for key in keys.split(',').map(str::trim) {
        let i = model.connection_index(key)?;
        let law = &model.connections[i].law;
        let changed = law.moment_coefficients().and_then(|(c, k)| match which {
            "moment_damping" => law.with_moment_coefficients(value, k),
            _ => law.with_moment_coefficients(c, value),
        });
        model.connections[i].law =
            changed.ok_or_else(|| bad(format!("connection '{key}' has the {} law, without a moment damping and stiffness of its own", law.name())))?;
    }
    Ok(())
}

impl Evaluator<'_> {
    /// The model with `choice` values and parameters `x` (file units) put in place.
    fn changes(&self, choice: &[usize], x: &[f64]) -> Vec<(String, Value)> {
        let p = self.problem;
        let mut ch: Vec<(String, Value)> = p.choices.iter().zip(choice).flat_map(|(c, &k)| c.options[k].1.iter().cloned()).collect();
        ch.extend(p.parameters.iter().zip(x).map(|(q, &v)| (q.path.clone(), Value::Float(v))));
        ch
    }

    /// The model the changes make.
    fn model(&self, changes: &[(String, Value)]) -> crate::Result<Model> {
        match &self.problem.base {
            Base::File { path, text } => Ok(crate::io::study_file::changed(path, text, changes)?.1),
            Base::Built(model) => {
                let mut m = model.clone();
                for (path, v) in changes {
                    set_moment(&mut m, path, v)?;
                }
                Ok(m)
            }
        }
    }

    /// Every target's value at (choice, x), or the first that cannot be computed; recorded in
    /// the history.
    fn values(&mut self, choice: &[usize], x: &[f64]) -> crate::Result<Vec<f64>> {
        let y = self.compute(choice, x);
        self.history.push((x.to_vec(), y.as_ref().ok().cloned()));
        y
    }

    fn compute(&mut self, choice: &[usize], x: &[f64]) -> crate::Result<Vec<f64>> {
        self.task.set(self.evaluations);
        self.evaluations += 1;
        let p = self.problem;
        let common = self.changes(choice, x);
        // one model per rig variant (the targets' own changes), built once
        let mut variants: Vec<(&[(String, Value)], Model)> = Vec::new();
        let mut modal: Vec<((usize, u64, bool), modes::ModalResult)> = Vec::new();
        let mut thresholds: Vec<((usize, u64, u64, u64), crate::analysis::threshold::Threshold)> = Vec::new();
        let mut out = Vec::with_capacity(p.targets.len());
        for t in &p.targets {
            let vi = cached(&mut variants, t.set.as_slice(), || {
                let all: Vec<(String, Value)> = common.iter().chain(&t.set).cloned().collect();
                self.model(&all)
            })?;
            let model = &variants[vi].1;
            let v = match &t.kind {
                TargetKind::Frequency(of) | TargetKind::DampingRatio(of) | TargetKind::LogDec(of) => {
                    let i = cached(&mut modal, (vi, of.speed_rpm.to_bits(), of.free_free), || {
                        let m: Model = if of.free_free { model.free_free() } else { model.clone() };
                        modes::analyze(&System::new(&m)?, of.speed_rpm, ModalOptions::default())
                    })?;
                    let res = &modal[i].1;
                    let mode = res
                        .modes
                        .iter()
                        .min_by(|a, b| (a.frequency_hz - of.near_hz).abs().total_cmp(&(b.frequency_hz - of.near_hz).abs()))
                        .ok_or_else(|| no(&t.name, "the model has no oscillatory mode".into()))?;
                    match t.kind {
                        TargetKind::Frequency(_) => mode.frequency_hz,
                        TargetKind::DampingRatio(_) => mode.damping_ratio,
                        _ => mode.log_dec,
                    }
                }
                TargetKind::CriticalSpeed(n, speeds) => {
                    let cb = crate::analysis::campbell::campbell(&System::new(model)?, speeds, 2 * n + 4, ModalOptions::default())?;
                    *cb.critical_speeds_rpm
                        .get(n - 1)
                        .ok_or_else(|| no(&t.name, format!("the model has {} critical speeds of forward whirl on the grid", cb.critical_speeds_rpm.len())))?
                }
                TargetKind::ResponsePeak(pk) | TargetKind::ResponsePeakAmplitude(pk) => {
                    let r = crate::analysis::response::response(&System::new(model)?, &[pk.unbalance], &pk.speeds, &[pk.probe], None)?;
                    let mut peaks: Vec<&crate::analysis::response::Peak> = r.peaks.iter().filter(|p| p.station == pk.probe).collect();
                    peaks.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
                    let p = peaks
                        .get(pk.n - 1)
                        .ok_or_else(|| no(&t.name, format!("the response at station {} has {} peaks on the grid", pk.probe, peaks.len())))?;
                    if matches!(t.kind, TargetKind::ResponsePeak(_)) { p.speed_rpm } else { model.units.from_si(crate::units::Quantity::Length, p.major_axis) }
                }
                TargetKind::Threshold(sr) | TargetKind::ThresholdFrequency(sr) => {
                    let root = self.root_mode && matches!(t.kind, TargetKind::Threshold(_));
                    // a root asks only whether the threshold is above its value beyond the scan
                    // speed past it (the scan grid is the full range's, so a threshold below is
                    // found exactly as the full search finds it)
                    let (lo, top) = sr.range;
                    let hi = match root {
                        true => (lo + sr.step * (((t.value - lo) / sr.step).floor() + 1.0)).max(lo + sr.step).min(top),
                        false => sr.range.1,
                    };
                    let i = cached(&mut thresholds, (vi, lo.to_bits(), hi.to_bits(), sr.step.to_bits()), || {
                        threshold(&System::new(model)?, &ThresholdSettings { step: sr.step, ..ThresholdSettings::new(lo, hi) })
                    })?;
                    let th = &thresholds[i].1;
                    match (&t.kind, th.threshold_rpm, &th.unstable_mode) {
                        (TargetKind::Threshold(_), Some(r), _) => r,
                        (TargetKind::Threshold(_), None, _) if root => f64::INFINITY,
                        (TargetKind::ThresholdFrequency(_), Some(_), Some(m)) => m.frequency_hz,
                        _ => return Err(no(&t.name, format!("the model is stable over {}..{} rpm", sr.range.0, sr.range.1))),
                    }
                }
            };
            out.push(v);
        }
        Ok(out)
    }

    /// The weighted residuals at u, or why not.
    fn residuals(&mut self, choice: &[usize], u: &[f64]) -> crate::Result<Vec<f64>> {
        let x: Vec<f64> = self.problem.parameters.iter().zip(u).map(|(p, &u)| p.at_u(u)).collect();
        let y = self.values(choice, &x)?;
        Ok(self.problem.targets.iter().zip(y).map(|(t, y)| (y - t.value) / t.uncertainty).collect())
    }

    /// The Jacobian of the residuals at u by forward differences (backward at the upper bound).
    fn jacobian(&mut self, choice: &[usize], u: &[f64], r: &[f64]) -> crate::Result<faer::Mat<f64>> {
        const H: f64 = 1e-4;
        let (m, n) = (r.len(), u.len());
        let mut j = faer::Mat::<f64>::zeros(m, n);
        for k in 0..n {
            // forward, or backward at the upper bound or where the forward point cannot be computed
            let first = if u[k] + H <= 1.0 { H } else { -H };
            let mut column = None;
            let mut failure = None;
            for h in [first, -first] {
                if !(0.0..=1.0).contains(&(u[k] + h)) {
                    continue;
                }
                let mut v = u.to_vec();
                v[k] += h;
                match self.residuals(choice, &v) {
                    Ok(rk) => {
                        column = Some((rk, h));
                        break;
                    }
                    Err(e) => failure = Some(e),
                }
            }
            let Some((rk, h)) = column else {
                return Err(
                    failure.unwrap_or_else(|| crate::Error::NoResult { analysis: "update", why: "a parameter's bounds leave no room for a difference".into() })
                );
            };
            for i in 0..m {
                j[(i, k)] = (rk[i] - r[i]) / h;
            }
        }
        Ok(j)
    }

    /// Levenberg–Marquardt from u0 (module docs): (u, residuals, Jacobian there).
    fn fit(&mut self, choice: &[usize], u0: Vec<f64>) -> crate::Result<Fit> {
        use faer::linalg::solvers::Solve;
        if u0.len() == 1 && self.problem.targets.len() == 1 {
            return self.root(choice, u0[0]);
        }
        let cost = |r: &[f64]| 0.5 * r.iter().map(|v| v * v).sum::<f64>();
        let mut u = u0;
        let mut r = self.residuals(choice, &u)?;
        let mut j = self.jacobian(choice, &u, &r)?;
        let n = u.len();
        let mut lambda = 1e-3;
        for _ in 0..self.problem.max_iterations {
            // no parameter, or a square problem's targets all met to within the root tolerance
            if n == 0 || (r.len() == n && r.iter().all(|v| v.abs() <= self.problem.root_tolerance)) {
                break;
            }
            let jtj = j.transpose() * &j;
            let g = j.transpose() * faer::Mat::<f64>::from_fn(r.len(), 1, |i, _| r[i]);
            let mut moved = false;
            let mut small_step = false;
            for _ in 0..12 {
                let a = faer::Mat::<f64>::from_fn(n, n, |p, q| jtj[(p, q)] + if p == q { lambda * jtj[(p, p)].max(1e-12) } else { 0.0 });
                let Ok(chol) = a.llt(faer::Side::Lower) else {
                    lambda *= 10.0;
                    continue;
                };
                let d = chol.solve(&g);
                let trial: Vec<f64> = (0..n).map(|k| (u[k] - d[(k, 0)]).clamp(0.0, 1.0)).collect();
                let step = trial.iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                if step < 1e-9 {
                    small_step = true;
                    break;
                }
                match self.residuals(choice, &trial) {
                    Ok(rt) if cost(&rt) < cost(&r) => {
                        let improvement = (cost(&r) - cost(&rt)) / (1.0 + cost(&r));
                        u = trial;
                        r = rt;
                        lambda = (lambda / 3.0).max(1e-12);
                        moved = true;
                        if improvement < 1e-10 {
                            small_step = true;
                        }
                        break;
                    }
                    _ => lambda *= 4.0,
                }
            }
            if !moved || small_step {
                if moved {
                    j = self.jacobian(choice, &u, &r)?;
                }
                break;
            }
            // a point whose neighbours cannot be computed ends the run there, with the last Jacobian
            match self.jacobian(choice, &u, &r) {
                Ok(jn) => j = jn,
                Err(_) => break,
            }
        }
        let chi2 = r.iter().map(|v| v * v).sum();
        Ok(Fit { u, r, j, chi2 })
    }
}

/// A point of a root search: u and the residual there.
type Point = (f64, f64);

impl Evaluator<'_> {
    /// The root in u of a problem of one parameter and one target (module docs), with the
    /// Jacobian there (of a full-range threshold search).
    fn root(&mut self, choice: &[usize], u0: f64) -> crate::Result<Fit> {
        self.root_mode = true;
        let mut search = RootSearch { tol: self.problem.root_tolerance, ev: &mut *self, choice, seen: Vec::new(), failure: None };
        let found = search.run(u0);
        let seen = std::mem::take(&mut search.seen);
        self.root_mode = false;
        let (u, r) = found?;
        let j = match self.jacobian(choice, &[u], &[r]) {
            Ok(j) if j[(0, 0)].is_finite() => j,
            // the neighbour cannot be computed: the secant to the nearest point evaluated
            _ => {
                let near = seen.iter().filter(|p| p.0 != u && p.1.is_finite()).min_by(|a, b| (a.0 - u).abs().total_cmp(&(b.0 - u).abs()));
                let Some(&(v, rv)) = near else {
                    return Err(no(&self.problem.targets[0].name, "its sensitivity to the parameter cannot be computed next to the solution".into()));
                };
                faer::Mat::from_fn(1, 1, |_, _| (rv - r) / (v - u))
            }
        };
        Ok(Fit { u: vec![u], r: vec![r], j, chi2: r * r })
    }
}

/// The search of [`Evaluator::root`] (module docs): a bracket, then regula falsi.
struct RootSearch<'e, 'a> {
    ev: &'e mut Evaluator<'a>,
    choice: &'e [usize],
    tol: f64,
    /// every point computed
    seen: Vec<Point>,
    /// the last point that could not be
    failure: Option<crate::Error>,
}

impl RootSearch<'_, '_> {
    /// The residual at u (`None`: it cannot be computed).
    fn eval(&mut self, u: f64) -> Option<f64> {
        match self.ev.residuals(self.choice, &[u]) {
            Ok(r) if !r[0].is_nan() => {
                self.seen.push((u, r[0]));
                Some(r[0])
            }
            Ok(_) => None,
            Err(e) => {
                self.failure = Some(e);
                None
            }
        }
    }

    fn met(&self, r: Option<f64>) -> bool {
        r.is_some_and(|r| r.abs() <= self.tol)
    }

    /// The root from u0, or with no change of sign within the bounds the point of smallest |r|.
    fn run(&mut self, u0: f64) -> crate::Result<Point> {
        let r0 = self.eval(u0);
        if !self.met(r0)
            && let Some((a, b)) = self.bracket(u0, r0)
        {
            self.refine(a, b);
        }
        let best = self.seen.iter().filter(|p| p.1.is_finite()).min_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).copied();
        let target = &self.ev.problem.targets[0].name;
        match best {
            Some(p) => Ok(p),
            None if self.seen.is_empty() => Err(self.failure.take().unwrap_or_else(|| no(target, "it cannot be computed".into()))),
            None => {
                Err(no(target, format!("the model is stable up to the target's value at every {} tried over its bounds", self.ev.problem.parameters[0].name)))
            }
        }
    }

    /// Steps of 0.05, 0.1, 0.2, … in u from u0 alternately up and down, until the residual
    /// changes sign between two points of one way (`None`: the target met on the way, or no
    /// change of sign within the bounds).
    fn bracket(&mut self, u0: f64, r0: Option<f64>) -> Option<(Point, Point)> {
        // the last point each way, and whether that way has reached its bound
        let mut last = [(u0, r0), (u0, r0)];
        let mut ended = [u0 >= 1.0, u0 <= 0.0];
        let mut d = 0.05;
        while !(ended[0] && ended[1]) {
            for (w, dir) in [(0, 1.0), (1, -1.0)] {
                if ended[w] {
                    continue;
                }
                let u = (u0 + dir * d).clamp(0.0, 1.0);
                ended[w] = u <= 0.0 || u >= 1.0;
                let r = self.eval(u);
                if self.met(r) {
                    return None;
                }
                if let (Some(a), Some(b)) = (last[w].1, r)
                    && a.signum() != b.signum()
                {
                    return Some(((last[w].0, a), (u, b)));
                }
                last[w] = (u, r);
            }
            d *= 2.0;
        }
        None
    }

    /// Regula falsi in Illinois' variant on a bracket ([`crate::root::illinois`]; bisection
    /// while an end is infinite), until |r| is within the tolerance, the bracket below 1e-12 or
    /// a point cannot be computed.
    fn refine(&mut self, a: Point, b: Point) {
        let (neg, pos) = if a.1 > 0.0 { (b, a) } else { (a, b) };
        let (tol, last) = (self.tol, std::cell::Cell::new(f64::INFINITY));
        let step = |u: f64| {
            let r = self.eval(u).ok_or(())?;
            last.set(r.abs());
            Ok::<f64, ()>(r)
        };
        // a point that cannot be computed ends the search: the best point seen is the answer
        let _ = crate::root::illinois(step, neg, pos, |a, b| last.get() <= tol || (b - a).abs() < 1e-12, 100);
    }
}

/// A fit: the point in u, the weighted residuals and the Jacobian there, and Σ r².
struct Fit {
    u: Vec<f64>,
    r: Vec<f64>,
    j: faer::Mat<f64>,
    chi2: f64,
}

/// The k-th point of the Halton sequence in `n` dimensions (bases the first primes).
fn halton(k: usize, n: usize) -> Vec<f64> {
    const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    (0..n)
        .map(|d| {
            let b = PRIMES[d % PRIMES.len()];
            let (mut f, mut r, mut i) = (1.0, 0.0, k);
            while i > 0 {
                f /= b as f64;
                r += f * (i % b) as f64;
                i /= b;
            }
            r
        })
        .collect()
}

/// Fit the problem (module docs).
pub fn update(problem: &Problem) -> crate::Result<Update> {
    let p = problem;
    if matches!(p.base, Base::Built(_)) && (!p.choices.is_empty() || p.targets.iter().any(|t| !t.set.is_empty())) {
        return Err(crate::Error::invalid(
            "update",
            "choices or a target's set on a built model",
            "a model file for them (their dotted paths are the file's); a built model takes moment-coefficient parameters only",
        ));
    }
    // every combination of the choices, the first index varying fastest
    let combos: usize = p.choices.iter().map(|c| c.options.len()).product();
    // progress: a typical fit takes about 20 evaluations a start
    let task = crate::progress::Task::start("update", 20 * p.starts * combos);
    let mut ev = Evaluator { problem, evaluations: 0, history: Vec::new(), root_mode: false, task };
    let n = p.parameters.len();
    // the start, clamped into the bounds; a value the map cannot take (≤ 0 on a log scale) or
    // none at all starts mid-range
    let u_own: Vec<f64> = p.parameters.iter().map(|q| q.start.map(|x| q.to_u(x)).filter(|u| u.is_finite()).map_or(0.5, |u| u.clamp(0.0, 1.0))).collect();
    // the best fit: its combination's index and choices, and the fit
    let mut best: Option<(usize, Vec<usize>, Fit)> = None;
    let mut combinations = Vec::new();
    let mut first_error = None;
    for k in 0..combos {
        let mut rest = k;
        let choice: Vec<usize> = p
            .choices
            .iter()
            .map(|c| {
                let i = rest % c.options.len();
                rest /= c.options.len();
                i
            })
            .collect();
        let mut combo_best: Option<Fit> = None;
        let mut error = None;
        for s in 0..p.starts {
            let u0 = if s == 0 { u_own.clone() } else { halton(s, n) };
            match ev.fit(&choice, u0) {
                Ok(fit) if combo_best.as_ref().is_none_or(|b| fit.chi2 < b.chi2) => combo_best = Some(fit),
                Ok(_) => {}
                Err(e) => error = Some(e.to_string()),
            }
        }
        let label: Vec<(String, String)> = p.choices.iter().zip(&choice).map(|(c, &i)| (c.name.clone(), c.options[i].0.clone())).collect();
        let chi2 = combo_best.as_ref().map(|b| b.chi2);
        if chi2.is_none() && first_error.is_none() {
            first_error = error.clone();
        }
        combinations.push(Combination { choices: label, chi2, error: if chi2.is_none() { error } else { None } });
        if let Some(fit) = combo_best
            && best.as_ref().is_none_or(|b| fit.chi2 < b.2.chi2)
        {
            best = Some((k, choice, fit));
        }
    }
    let Some((best_k, choice, Fit { u, r, j, chi2 })) = best else {
        return Err(first_error.map_or_else(
            || crate::Error::NoResult { analysis: "update", why: "no start could be evaluated".into() },
            |e| crate::Error::NoResult { analysis: "update", why: e },
        ));
    };
    let x: Vec<f64> = p.parameters.iter().zip(&u).map(|(q, &u)| q.at_u(u)).collect();
    let (cov, singular_values, undetermined) = determination(p, &j);
    let parameters = p
        .parameters
        .iter()
        .enumerate()
        .map(|(k, q)| FittedParameter {
            name: q.name.clone(),
            path: q.path.clone(),
            value: x[k],
            std: cov.as_ref().map_or(f64::INFINITY, |c| c[k][k].sqrt() * q.dx_du(u[k]).abs()),
            bounds: [q.min, q.max],
            at_bound: u[k] <= 1e-9 || u[k] >= 1.0 - 1e-9,
        })
        .collect();
    let correlation = match &cov {
        Some(c) => (0..n).map(|a| (0..n).map(|b| c[a][b] / (c[a][a] * c[b][b]).sqrt()).collect()).collect(),
        None => vec![vec![f64::NAN; n]; n],
    };
    // the model's values are the residuals' own: r = (y − y*)/σ
    let targets = p
        .targets
        .iter()
        .zip(&r)
        .map(|(t, &r)| FittedTarget {
            name: t.name.clone(),
            measured: t.value,
            uncertainty: t.uncertainty,
            model: t.value + r * t.uncertainty,
            normalized_residual: r,
        })
        .collect();
    let changes = ev.changes(&choice, &x);
    let sensitivity = (0..p.targets.len()).map(|i| (0..n).map(|k| j[(i, k)] * p.targets[i].uncertainty / p.parameters[k].dx_du(u[k])).collect()).collect();
    Ok(Update {
        choices: combinations[best_k].choices.clone(),
        parameters,
        targets,
        chi2,
        degrees_of_freedom: p.targets.len() as i64 - n as i64,
        correlation,
        singular_values,
        undetermined,
        combinations,
        sensitivity,
        evaluations: ev.evaluations,
        changes,
        history: ev.history,
    })
}

/// The covariance in u (`None` when JᵀJ is singular), the singular values of J and the
/// undetermined directions (module docs).
type Determination = (Option<Vec<Vec<f64>>>, Vec<f64>, Vec<Undetermined>);

fn determination(p: &Problem, j: &faer::Mat<f64>) -> Determination {
    let n = j.ncols();
    if n == 0 {
        return (Some(Vec::new()), Vec::new(), Vec::new());
    }
    use faer::linalg::solvers::DenseSolveCore;
    let jtj = j.transpose() * j;
    let cov = jtj.llt(faer::Side::Lower).ok().map(|c| {
        let inv = c.inverse();
        (0..n).map(|a| (0..n).map(|b| inv[(a, b)]).collect()).collect::<Vec<Vec<f64>>>()
    });
    let Ok(svd) = j.svd() else { return (cov, Vec::new(), Vec::new()) };
    let s: Vec<f64> = (0..n.min(j.nrows())).map(|k| svd.S()[k]).collect();
    let smax = s.first().copied().unwrap_or(0.0);
    let v = svd.V();
    let mut undetermined = Vec::new();
    for k in 0..n {
        let sk = s.get(k).copied().unwrap_or(0.0);
        // a direction is undetermined when its singular value is tiny against the largest, or so
        // small that one standard deviation along it spans more than the bounds
        if sk < 1e-3 * smax || sk < 1.0 {
            let combination = (0..n).filter(|&a| v[(a, k)].abs() > 0.3).map(|a| (p.parameters[a].name.clone(), v[(a, k)])).collect();
            undetermined.push(Undetermined { singular_value: sk, combination });
        }
    }
    (cov, s, undetermined)
}
