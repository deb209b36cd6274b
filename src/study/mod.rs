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

use serde::Serialize;

use crate::analysis::campbell;
use crate::analysis::modes::{ModalOptions, Whirl};
use crate::analysis::sweep::par_map_with;
use crate::analysis::threshold::{Threshold, ThresholdSettings, threshold};
use crate::assembly::System;

/// A case ready to run: its name and the full model text after the changes.
pub struct Case {
    /// the case's name
    pub name: String,
    /// its note from the study file
    pub note: String,
    /// the changed model
    pub model: crate::Model,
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
