//! Parametric studies: named cases, each a set of changes to a base model file, run through
//! the first forward critical speed and the threshold speed in parallel (Jafri 2007, App. C).
//!
//! A study file (TOML), read by [`crate::io::study_file`]:
//! ```toml
//! [study]
//! speeds = "0:15000:250"      # Campbell grid for the first critical speed
//! range = "0:15000"           # threshold search range
//! step = 100                  # threshold scan step
//! set = { "interface.0.moment_damping" = 149455.1 }   # applied to every case first
//!
//! [[case]]
//! name = "baseline"
//!
//! [[case]]
//! name = "aluminum disk"
//! set = { "material.2" = { name = "aluminum", weight_density = 0.1, e = 10e6, nu = 0.28 },
//!         "shaft.1.element.0.material" = "aluminum" }
//! ```
//! A change is a dotted path into the base model's TOML (`shaft.1.element.0.od`: table keys
//! and 0-based array indices) and the value to put there. The path must exist, except that an
//! array may grow by one entry (index = its length) and a table may gain a key. Every changed
//! model is validated as a model file is, and an error names the study file, the case and the
//! change.
//!
//! **Monte Carlo.** Instead of named cases, a study may sample uncertain parameters:
//! ```toml
//! [monte_carlo]
//! samples = 64
//! seed = 1                    # the same seed, the same samples on any machine
//!
//! [[uncertain]]
//! path = "interface.0.moment_damping"
//! distribution = "loguniform" # or "uniform" (low, high), "normal" (mean, std), "lognormal" (median, sigma)
//! low = 2e2
//! high = 2e5
//! ```
//! The cases are then the baseline (the base model with `[study] set`) and one per sample; a
//! sample that makes an invalid model is reported in its row and the others run. The summary
//! ([`monte_carlo_summary`]): the threshold's 5th, 50th and 95th percentiles (a stable sample
//! counted above every speed), the fraction of samples unstable within the range, and each
//! parameter's Spearman rank correlation with the threshold.

use serde::Serialize;

use crate::analysis::campbell;
use crate::analysis::modes::{ModalOptions, Whirl};
use crate::analysis::sweep::par_map_with;
use crate::analysis::threshold::{Threshold, ThresholdSettings, threshold};
use crate::assembly::System;

pub mod sampling;

/// A case ready to run: its name and the full model text after the changes.
pub struct Case {
    /// the case's name
    pub name: String,
    /// its note from the study file
    pub note: String,
    /// the changed model
    pub model: crate::Model,
    /// why the changes make no valid model, for a Monte Carlo sample (which is then reported in
    /// its row instead of stopping the study); `model` is the base model then
    pub invalid: Option<String>,
}

/// A study's Monte Carlo samples: the uncertain parameters' paths and, per sample, their values
/// (in the model file's units).
#[derive(Clone, Debug)]
pub struct Samples {
    /// the dotted paths
    pub paths: Vec<String>,
    /// per sample, a value for each path
    pub values: Vec<Vec<f64>>,
    /// the seed they were drawn from
    pub seed: u64,
}

/// What a study computes for each case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Analysis {
    /// first forward critical speed and threshold
    Stability,
    /// the first free-free mode
    FreeFree,
}

/// A study ready to run.
pub struct Study {
    /// what is computed
    pub analysis: Analysis,
    /// Campbell grid for the first critical speed, rpm
    pub speeds: Vec<f64>,
    /// threshold search range, rpm
    pub range: (f64, f64),
    /// threshold scan step, rpm
    pub step: f64,
    /// the cases; the first is the reference for the trends
    pub cases: Vec<Case>,
    /// the Monte Carlo samples, the cases after the first (the baseline) in order
    pub samples: Option<Samples>,
}

/// The result of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    /// the case's name
    pub name: String,
    /// its note
    pub note: String,
    /// first forward damped critical speed on the grid, rpm
    pub first_critical_rpm: Option<f64>,
    /// threshold speed, rpm (null: stable over the range)
    pub threshold_rpm: Option<f64>,
    /// unstable mode frequency, cpm
    pub frequency_cpm: Option<f64>,
    /// unstable mode whirl
    pub whirl: Option<Whirl>,
    /// first free-free mode (free-free studies)
    pub free_free_hz: Option<f64>,
    /// damping ratio of the first free-free mode (free-free studies)
    pub free_free_damping_ratio: Option<f64>,
    /// threshold relative to the first case: "more stable", "less stable", "same", "stable"
    pub trend: String,
    /// why the case failed, when it did
    pub error: Option<String>,
}

struct Outcome {
    first_critical: Option<f64>,
    threshold: Option<Threshold>,
    free_free: Option<(f64, f64)>,
}

fn run_case(study: &Study, c: &Case) -> crate::Result<Outcome> {
    if let Some(why) = &c.invalid {
        return Err(crate::Error::NoResult { analysis: "study case", why: why.clone() });
    }
    match study.analysis {
        Analysis::FreeFree => {
            let r = crate::analysis::free_free::free_free(&c.model, 0.0, ModalOptions::default())?;
            let m = r.modes.first().ok_or_else(|| crate::Error::NoResult { analysis: "free-free", why: "no elastic free-free mode".into() })?;
            Ok(Outcome { first_critical: None, threshold: None, free_free: Some((m.frequency_hz, m.damping_ratio)) })
        }
        Analysis::Stability => {
            let sys = System::new(&c.model)?;
            let cb = campbell::campbell(&sys, &study.speeds, 6, ModalOptions::default())?;
            let t = threshold(&sys, &ThresholdSettings { step: study.step, ..ThresholdSettings::new(study.range.0, study.range.1) })?;
            Ok(Outcome { first_critical: cb.critical_speeds_rpm.first().copied(), threshold: Some(t), free_free: None })
        }
    }
}

/// Run every case, `workers` at a time; `progress(done, total, name)` after each case. A case
/// that fails (or hits a bug in whirl) is reported in its own `error` and the others run on.
pub fn run(study: &Study, workers: usize, progress: &(dyn Fn(usize, usize, &str) + Sync)) -> Vec<CaseResult> {
    let n = study.cases.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<CaseResult> = par_map_with(&study.cases, workers, |c| {
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(study, c))).unwrap_or_else(|_| {
            Err(crate::Error::NoResult { analysis: "study case", why: "internal error (a bug in whirl; please report it with the model)".into() })
        });
        let r = match outcome {
            Ok(o) => {
                let um = o.threshold.as_ref().and_then(|t| t.unstable_mode.as_ref());
                CaseResult {
                    name: c.name.clone(),
                    note: c.note.clone(),
                    first_critical_rpm: o.first_critical,
                    threshold_rpm: o.threshold.as_ref().and_then(|t| t.threshold_rpm),
                    frequency_cpm: um.map(|m| m.frequency_cpm),
                    whirl: um.map(|m| m.whirl),
                    free_free_hz: o.free_free.map(|f| f.0),
                    free_free_damping_ratio: o.free_free.map(|f| f.1),
                    trend: String::new(),
                    error: None,
                }
            }
            Err(e) => CaseResult {
                name: c.name.clone(),
                note: c.note.clone(),
                first_critical_rpm: None,
                threshold_rpm: None,
                frequency_cpm: None,
                whirl: None,
                free_free_hz: None,
                free_free_damping_ratio: None,
                trend: "error".into(),
                error: Some(e.to_string()),
            },
        };
        let d = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
        progress(d, n, &c.name);
        r
    });
    let base = out[0].threshold_rpm;
    let hi = study.range.1;
    for r in out.iter_mut() {
        if r.error.is_some() || study.analysis == Analysis::FreeFree {
            continue;
        }
        r.trend = match (base, r.threshold_rpm) {
            (_, None) => format!("stable to {hi:.0} rpm"),
            (None, Some(_)) => "less stable".into(),
            (Some(b), Some(t)) if (t - b).abs() <= 0.005 * b => "same".into(),
            (Some(b), Some(t)) if t > b => "more stable".into(),
            _ => "less stable".into(),
        };
    }
    out[0].trend = "baseline".into();
    out
}

/// The Monte Carlo summary of a study's results (module docs), SI speeds in rpm.
#[derive(Clone, Debug, Serialize)]
pub struct MonteCarloSummary {
    /// samples drawn
    pub samples: usize,
    /// their seed
    pub seed: u64,
    /// samples whose case failed
    pub failed: usize,
    /// the threshold's 5th, 50th and 95th percentiles over the samples that did not fail (null:
    /// above the range, i.e. a stable sample), rpm
    pub threshold_percentiles_rpm: [(f64, Option<f64>); 3],
    /// the fraction of those samples with a threshold in the range
    pub probability_unstable: f64,
    /// each parameter's Spearman rank correlation with the threshold (a stable sample ranked
    /// above every threshold; null where undefined)
    pub influence: Vec<(String, Option<f64>)>,
}

/// The summary of `results` (from [`run`]) for a Monte Carlo study, `None` for a study of named
/// cases.
pub fn monte_carlo_summary(study: &Study, results: &[CaseResult]) -> Option<MonteCarloSummary> {
    let s = study.samples.as_ref()?;
    let rows: Vec<(usize, &CaseResult)> = results.iter().skip(1).enumerate().filter(|(_, r)| r.error.is_none()).collect();
    let t: Vec<f64> = rows.iter().map(|(_, r)| r.threshold_rpm.unwrap_or(f64::INFINITY)).collect();
    let mut sorted = t.clone();
    sorted.sort_by(f64::total_cmp);
    // no interpolation between samples (a percentile among the stable ones is above the range)
    let pct = |p: f64| -> (f64, Option<f64>) {
        let v = if sorted.is_empty() { f64::NAN } else { sorted[((p / 100.0 * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1] };
        (p, v.is_finite().then_some(v))
    };
    let unstable = t.iter().filter(|v| v.is_finite()).count();
    let influence = s
        .paths
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let x: Vec<f64> = rows.iter().map(|(k, _)| s.values[*k][j]).collect();
            (p.clone(), sampling::spearman(&x, &t))
        })
        .collect();
    Some(MonteCarloSummary {
        samples: s.values.len(),
        seed: s.seed,
        failed: s.values.len() - rows.len(),
        threshold_percentiles_rpm: [pct(5.0), pct(50.0), pct(95.0)],
        probability_unstable: if t.is_empty() { f64::NAN } else { unstable as f64 / t.len() as f64 },
        influence,
    })
}
