//! Parametric studies: named cases, each a set of changes to a base model file, run through
//! the first forward critical speed and the threshold speed in parallel (seed App. C).
//!
//! A study file (TOML):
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

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::Value;

use crate::assembly::System;
use crate::campbell;
use crate::error::{InputError, SourceMap};
use crate::modes::{ModalOptions, Whirl};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyIn {
    study: Option<toml::Spanned<SettingsIn>>,
    #[serde(default)]
    case: Vec<toml::Spanned<CaseIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SettingsIn {
    /// "stability" (default): first critical and threshold; "free-free": the first free-free mode
    analysis: Option<String>,
    speeds: Option<String>,
    range: Option<String>,
    step: Option<f64>,
    #[serde(default)]
    set: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseIn {
    name: String,
    note: Option<String>,
    #[serde(default)]
    set: toml::Table,
}

/// A case ready to run: its name and the full model text after the changes.
pub struct Case {
    pub name: String,
    pub note: String,
    pub model: crate::Model,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Analysis {
    Stability,
    FreeFree,
}

pub struct Study {
    pub analysis: Analysis,
    pub speeds: Vec<f64>,
    pub range: (f64, f64),
    pub step: f64,
    pub cases: Vec<Case>,
}

#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    pub name: String,
    pub note: String,
    /// first forward damped critical speed on the grid, rpm
    pub first_critical_rpm: Option<f64>,
    pub threshold_rpm: Option<f64>,
    pub frequency_cpm: Option<f64>,
    pub whirl: Option<Whirl>,
    /// first free-free mode (free-free studies)
    pub free_free_hz: Option<f64>,
    pub free_free_damping_ratio: Option<f64>,
    /// threshold relative to the first case: "more stable", "less stable", "same", "stable"
    pub trend: String,
    pub error: Option<String>,
}

/// Put `value` at the dotted `path` of `doc`.
fn set_path(doc: &mut Value, path: &str, value: Value) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = doc;
    for (n, p) in parts.iter().enumerate() {
        let last = n + 1 == parts.len();
        cur = match cur {
            Value::Table(t) => {
                if last {
                    t.insert(p.to_string(), value);
                    return Ok(());
                }
                t.get_mut(*p).ok_or_else(|| format!("'{}' has no key '{p}'", parts[..n].join(".")))?
            }
            Value::Array(a) => {
                let i: usize = p.parse().map_err(|_| format!("'{}' is an array; '{p}' is not an index", parts[..n].join(".")))?;
                if last {
                    if i < a.len() {
                        a[i] = value;
                    } else if i == a.len() {
                        a.push(value);
                    } else {
                        return Err(format!("'{}' has {} entries; index {i} would leave a gap", parts[..n].join("."), a.len()));
                    }
                    return Ok(());
                }
                let len = a.len();
                a.get_mut(i).ok_or_else(|| format!("'{}' has {len} entries, no index {i}", parts[..n].join(".")))?
            }
            _ => return Err(format!("'{}' is a value, not a table or array", parts[..n].join("."))),
        };
    }
    Err("empty path".into())
}

/// Read a study file against its base model.
pub fn load(base: &Path, study: &Path) -> Result<Study, InputError> {
    let base_text = std::fs::read_to_string(base).map_err(|e| InputError { file: base.to_path_buf(), line: 0, col: 0, message: format!("cannot read the base model: {e}") })?;
    // the base must be a valid model on its own
    crate::input::parse(base, &base_text)?;
    let text = std::fs::read_to_string(study).map_err(|e| InputError { file: study.to_path_buf(), line: 0, col: 0, message: format!("cannot read the study file: {e}") })?;
    let map = SourceMap::new(study, &text);
    let raw: StudyIn = toml::from_str(&text).map_err(|e| map.error(e.span().map(|s| s.start).unwrap_or(0), e.message().trim().to_string()))?;
    let base_doc: Value = toml::from_str(&base_text).map_err(|e| InputError { file: base.to_path_buf(), line: 0, col: 0, message: e.to_string() })?;
    let analysis = match raw.study.as_ref().and_then(|s| s.get_ref().analysis.clone()).as_deref() {
        None | Some("stability") => Analysis::Stability,
        Some("free-free") => Analysis::FreeFree,
        Some(o) => return Err(map.error(raw.study.as_ref().unwrap().span().start, format!("analysis = \"{o}\": valid values are \"stability\" (default) and \"free-free\""))),
    };
    let (speeds, range, step, common, sspan) = match &raw.study {
        Some(s) => {
            let span = s.span().start;
            let s = s.get_ref();
            let sp = campbell::parse_range(s.speeds.as_deref().unwrap_or("0:15000:250")).map_err(|e| map.error(span, e))?;
            let range = campbell::parse_span(s.range.as_deref().unwrap_or("0:15000")).map_err(|e| map.error(span, e))?;
            (sp, range, s.step.unwrap_or(100.0), s.set.clone(), span)
        }
        None => (campbell::parse_range("0:15000:250").expect("a valid default grid"), (0.0, 15000.0), 100.0, toml::Table::new(), 0),
    };
    if raw.case.is_empty() {
        return Err(map.whole("the study has no [[case]]; the first case is the reference for the trends"));
    }
    let mut cases = Vec::new();
    for c in &raw.case {
        let span = c.span().start;
        let c = c.get_ref();
        let mut doc = base_doc.clone();
        for (k, v) in common.iter() {
            set_path(&mut doc, k, v.clone()).map_err(|e| map.error(sspan, format!("[study] set \"{k}\": {e}")))?;
        }
        for (k, v) in c.set.iter() {
            set_path(&mut doc, k, v.clone()).map_err(|e| map.error(span, format!("case '{}': set \"{k}\": {e}", c.name)))?;
        }
        let t = toml::to_string(&doc).map_err(|e| map.error(span, format!("case '{}': {e}", c.name)))?;
        let name = PathBuf::from(format!("{} (case '{}')", study.display(), c.name));
        let model = crate::input::parse(&name, &t).map_err(|e| map.error(span, format!("case '{}' makes an invalid model: {}", c.name, e.message)))?;
        cases.push(Case { name: c.name.clone(), note: c.note.clone().unwrap_or_default(), model });
    }
    Ok(Study { analysis, speeds, range, step, cases })
}

struct Outcome {
    first_critical: Option<f64>,
    threshold: Option<crate::threshold::Threshold>,
    free_free: Option<(f64, f64)>,
}

fn run_case(study: &Study, c: &Case) -> crate::Result<Outcome> {
    match study.analysis {
        Analysis::FreeFree => {
            let sys = System::new(&c.model.free_free())?;
            let r = crate::modes::analyze(&sys, 0.0, ModalOptions::default())?;
            let m = r.modes.first().ok_or_else(|| crate::Error::Model("no elastic free-free mode".into()))?;
            Ok(Outcome { first_critical: None, threshold: None, free_free: Some((m.frequency_hz, m.damping_ratio)) })
        }
        Analysis::Stability => {
            let sys = System::new(&c.model)?;
            let cb = campbell::campbell(&sys, &study.speeds, 6, ModalOptions::default())?;
            let t = crate::threshold::threshold(&sys, study.range.0, study.range.1, study.step, ModalOptions::default())?;
            Ok(Outcome { first_critical: cb.critical_speeds_rpm.first().copied(), threshold: Some(t), free_free: None })
        }
    }
}

/// Run every case, `workers` at a time; `progress(done, total, name)` after each case.
pub fn run(study: &Study, workers: usize, progress: &(dyn Fn(usize, usize, &str) + Sync)) -> Vec<CaseResult> {
    let n = study.cases.len();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let slots: Vec<std::sync::Mutex<Option<CaseResult>>> = (0..n).map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|s| {
        for _ in 0..workers.max(1).min(n) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if i >= n {
                    break;
                }
                let c = &study.cases[i];
                let r = match run_case(study, c) {
                    Ok(o) => CaseResult {
                        name: c.name.clone(),
                        note: c.note.clone(),
                        first_critical_rpm: o.first_critical,
                        threshold_rpm: o.threshold.as_ref().and_then(|t| t.threshold_rpm),
                        frequency_cpm: o.threshold.as_ref().and_then(|t| t.frequency_cpm),
                        whirl: o.threshold.as_ref().and_then(|t| t.whirl),
                        free_free_hz: o.free_free.map(|f| f.0),
                        free_free_damping_ratio: o.free_free.map(|f| f.1),
                        trend: String::new(),
                        error: None,
                    },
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
                *slots[i].lock().unwrap() = Some(r);
                let d = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                progress(d, n, &c.name);
            });
        }
    });
    let mut out: Vec<CaseResult> = slots.into_iter().map(|m| m.into_inner().unwrap().expect("every case ran")).collect();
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

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_else(|| "-".into())
}

pub fn markdown(rs: &[CaseResult]) -> String {
    if rs.iter().any(|r| r.free_free_hz.is_some()) {
        let mut o = String::from("| case | first free-free mode (Hz) | ζ | log dec |\n|---|---|---|---|\n");
        for r in rs {
            let ld = r.free_free_damping_ratio.map(crate::modes::log_dec);
            o += &format!("| {} | {} | {} | {} |\n", r.name, opt(r.free_free_hz, 1), opt(r.free_free_damping_ratio, 4), opt(ld, 4));
        }
        return o;
    }
    let mut o = String::from("| case | first critical (rpm) | threshold (rpm) | unstable mode (cpm) | whirl | vs baseline |\n|---|---|---|---|---|---|\n");
    for r in rs {
        o += &format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            r.name,
            opt(r.first_critical_rpm, 0),
            opt(r.threshold_rpm, 0),
            opt(r.frequency_cpm, 0),
            r.whirl.map(|w| w.as_str()).unwrap_or("-"),
            r.error.as_deref().map(|e| format!("error: {e}")).unwrap_or_else(|| r.trend.clone())
        );
    }
    o
}

pub fn csv(rs: &[CaseResult]) -> String {
    let q = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut o = String::from("case,first_critical_rpm,threshold_rpm,frequency_cpm,free_free_hz,free_free_damping_ratio,whirl,trend,error\n");
    let num = |v: Option<f64>, d: usize| v.map(|x| format!("{x:.d$}")).unwrap_or_default();
    for r in rs {
        o += &format!(
            "{},{},{},{},{},{},{},{},{}\n",
            q(&r.name),
            num(r.first_critical_rpm, 1),
            num(r.threshold_rpm, 1),
            num(r.frequency_cpm, 1),
            num(r.free_free_hz, 2),
            num(r.free_free_damping_ratio, 5),
            r.whirl.map(|w| w.as_str()).unwrap_or(""),
            q(&r.trend),
            q(r.error.as_deref().unwrap_or(""))
        );
    }
    o
}
