//! Reading a model-updating file against its base model (the format is in [`crate::update`]).

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::path::Path;

use serde::Deserialize;
use toml::{Spanned, Value};

use super::source::SourceMap;
use super::speeds::{parse_range, parse_span};
use crate::error::InputError;
use crate::update::{Choice, ModeOf, Parameter, Problem, Scale, Search, Target, TargetKind};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct UpdateIn {
    update: Option<Spanned<SettingsIn>>,
    #[serde(default)]
    parameter: Vec<Spanned<ParameterIn>>,
    #[serde(default)]
    choice: Vec<Spanned<ChoiceIn>>,
    #[serde(default)]
    target: Vec<Spanned<TargetIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SettingsIn {
    starts: Option<usize>,
    max_iterations: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterIn {
    path: String,
    name: Option<String>,
    min: f64,
    max: f64,
    scale: Option<String>,
    start: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChoiceIn {
    name: Option<String>,
    /// one path and the values it may take
    path: Option<String>,
    #[serde(default)]
    values: Vec<Value>,
    /// or named options, each a set of changes as a study case's
    #[serde(default)]
    options: Vec<OptionIn>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OptionIn {
    name: String,
    #[serde(default)]
    set: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetIn {
    kind: String,
    name: Option<String>,
    value: f64,
    uncertainty: f64,
    speed_rpm: Option<f64>,
    near_hz: Option<f64>,
    free_free: Option<bool>,
    n: Option<usize>,
    speeds: Option<String>,
    range: Option<String>,
    step: Option<f64>,
    unbalance: Option<(usize, f64, f64)>,
    probe: Option<usize>,
    #[serde(default)]
    set: toml::Table,
}

/// The value at the dotted `path` of `doc`, if there is one.
pub fn value_at<'a>(doc: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(doc, |cur, p| match cur {
        Value::Table(t) => t.get(p),
        Value::Array(a) => a.get(p.parse::<usize>().ok()?),
        _ => None,
    })
}

/// Read an updating file against its base model.
pub fn load(base: &Path, file: &Path) -> Result<Problem, InputError> {
    let base_text = super::read_text(base, "base model")?;
    let text = super::read_text(file, "updating file")?;
    parse(base, &base_text, file, &text)
}

/// Parse an updating file's text against the base model's.
pub fn parse(base: &Path, base_text: &str, file: &Path, text: &str) -> Result<Problem, InputError> {
    let map = SourceMap::new(file, text);
    let raw: UpdateIn = toml::from_str(text).map_err(|e| map.error(e.span().map(|s| s.start).unwrap_or(0), e.message().trim().to_string()))?;
    let doc: Value = toml::from_str(base_text).map_err(|e| InputError { file: base.to_path_buf(), line: 0, col: 0, message: e.to_string() })?;
    let model = super::model_file::parse(base, base_text)?;
    let mut parameters = Vec::new();
    for p in &raw.parameter {
        let at = p.span().start;
        let p = p.get_ref();
        let err = |m: String| map.error(at, format!("parameter \"{}\": {m}", p.path));
        if !(p.min.is_finite() && p.max.is_finite() && p.max > p.min) {
            return Err(err(format!("min = {}, max = {}: the bounds must be finite with min < max", p.min, p.max)));
        }
        let scale = match p.scale.as_deref() {
            Some("log") if p.min > 0.0 => Scale::Log,
            Some("log") => return Err(err("scale = \"log\" needs min > 0".into())),
            Some("linear") => Scale::Linear,
            None if p.min > 0.0 && p.max / p.min >= 100.0 => Scale::Log,
            None => Scale::Linear,
            Some(o) => return Err(err(format!("scale = \"{o}\": valid scales are \"log\" and \"linear\""))),
        };
        let own = match value_at(&doc, &p.path) {
            Some(Value::Float(v)) => Some(*v),
            Some(Value::Integer(v)) => Some(*v as f64),
            Some(other) => return Err(err(format!("the base model has {other} there, not a number"))),
            None => None,
        };
        if let Some(s0) = p.start
            && !(s0 >= p.min && s0 <= p.max)
        {
            return Err(err(format!("start = {s0}: must lie within the bounds {}..{}", p.min, p.max)));
        }
        let start = p.start.or(own);
        parameters.push(Parameter { path: p.path.clone(), name: p.name.clone().unwrap_or_else(|| p.path.clone()), min: p.min, max: p.max, scale, start });
    }
    let mut choices = Vec::new();
    for c in &raw.choice {
        let at = c.span().start;
        let c = c.get_ref();
        let options: Vec<(String, Vec<(String, Value)>)> = match (&c.path, c.options.is_empty()) {
            (Some(path), true) => c.values.iter().map(|v| (v.to_string(), vec![(path.clone(), v.clone())])).collect(),
            (None, false) if c.values.is_empty() => {
                c.options.iter().map(|o| (o.name.clone(), o.set.iter().map(|(k, v)| (k.clone(), v.clone())).collect())).collect()
            }
            _ => return Err(map.error(at, "a [[choice]] is path = \"…\" with values = […], or options = [{ name = \"…\", set = { … } }, …]")),
        };
        let name = c.name.clone().or_else(|| c.path.clone()).unwrap_or_else(|| format!("choice {}", choices.len() + 1));
        if options.len() < 2 {
            return Err(map.error(at, format!("choice \"{name}\": give at least two values or options to choose between")));
        }
        choices.push(Choice { name, options });
    }
    let combos = choices.iter().try_fold(1usize, |acc, c| acc.checked_mul(c.options.len()).filter(|&n| n <= 256));
    if combos.is_none() {
        return Err(map.whole("the choices make more than 256 combinations; at most 256 are searched"));
    }
    // every parameter's path and every option's changes must make a valid model
    for (p, raw_p) in parameters.iter().zip(&raw.parameter) {
        let probe = vec![(p.path.clone(), Value::Float(p.start.unwrap_or(p.min)))];
        crate::io::study_file::changed(base, base_text, &probe)
            .map_err(|e| map.error(raw_p.span().start, format!("parameter \"{}\": setting it makes an invalid model: {}", p.path, e.message)))?;
    }
    for (c, raw_c) in choices.iter().zip(&raw.choice) {
        for (name, set) in &c.options {
            crate::io::study_file::changed(base, base_text, set)
                .map_err(|e| map.error(raw_c.span().start, format!("choice \"{}\", option {name}: it makes an invalid model: {}", c.name, e.message)))?;
        }
    }
    let mut targets = Vec::new();
    for t in &raw.target {
        let at = t.span().start;
        let t = t.get_ref();
        let err = |m: String| map.error(at, format!("target \"{}\": {m}", t.kind));
        if !(t.value.is_finite() && t.uncertainty > 0.0 && t.uncertainty.is_finite()) {
            return Err(err(format!("value = {}, uncertainty = {}: a finite value and an uncertainty > 0 are needed", t.value, t.uncertainty)));
        }
        let speed = t.speed_rpm.unwrap_or(0.0);
        if !(speed >= 0.0 && speed.is_finite()) {
            return Err(err(format!("speed_rpm = {speed}: must be ≥ 0")));
        }
        if t.n == Some(0) {
            return Err(err("n = 0: the peaks and critical speeds count from 1 (the lowest)".into()));
        }
        let near = t.near_hz.unwrap_or(t.value);
        let modal = |what: &str| -> Result<ModeOf, InputError> {
            if !(near > 0.0 && near.is_finite()) {
                return Err(err(format!("near_hz = {near}: the {what} target needs the frequency of its mode (near_hz, Hz)")));
            }
            Ok(ModeOf { speed_rpm: speed, near_hz: near, free_free: t.free_free.unwrap_or(false) })
        };
        let range = || -> Result<((f64, f64), f64), InputError> {
            let r = parse_span(t.range.as_deref().unwrap_or("0:15000")).map_err(&err)?;
            let step = t.step.unwrap_or(100.0);
            if !(step > 0.0 && step.is_finite()) || (r.1 - r.0) / step > 100_000.0 {
                return Err(err(format!("step = {step}: the scan step must be > 0, at most 100000 steps over the range")));
            }
            Ok((r, step))
        };
        let kind = match t.kind.as_str() {
            "frequency" => TargetKind::Frequency(modal("frequency")?),
            "damping_ratio" | "log_dec" => {
                if t.near_hz.is_none() {
                    return Err(err("a damping target needs the frequency of its mode (near_hz, Hz)".into()));
                }
                let of = modal("damping")?;
                if t.kind == "log_dec" { TargetKind::LogDec(of) } else { TargetKind::DampingRatio(of) }
            }
            "critical_speed" => {
                let speeds = parse_range(t.speeds.as_deref().unwrap_or("0:15000:100")).map_err(&err)?;
                TargetKind::CriticalSpeed(t.n.unwrap_or(1), speeds)
            }
            "threshold" | "threshold_frequency" => {
                let (range, step) = range()?;
                if t.kind == "threshold" { TargetKind::Threshold(Search { range, step }) } else { TargetKind::ThresholdFrequency(Search { range, step }) }
            }
            "response_peak" | "response_peak_amplitude" => {
                let Some((station, magnitude, deg)) = t.unbalance else {
                    return Err(err("a response target needs unbalance = [station, magnitude, degrees] (magnitude in the model's units)".into()));
                };
                let Some(probe) = t.probe else { return Err(err("a response target needs probe = STATION, whose response peaks".into())) };
                if probe == 0 || probe > model.n_stations() {
                    return Err(err(format!("probe {probe}: the model has stations 1..{}", model.n_stations())));
                }
                if !(magnitude > 0.0) {
                    return Err(err(format!("unbalance magnitude {magnitude}: must be > 0")));
                }
                let unbalance = crate::analysis::response::Unbalance {
                    station,
                    magnitude: magnitude * model.units.to_si(crate::units::Quantity::Unbalance),
                    phase: deg.to_radians(),
                };
                unbalance.check(model.n_stations()).map_err(|e| err(e.to_string()))?;
                let speeds = parse_range(t.speeds.as_deref().unwrap_or("0:15000:50")).map_err(&err)?;
                let pk = crate::update::Peak { unbalance, probe, speeds, n: t.n.unwrap_or(1) };
                if t.kind == "response_peak" { TargetKind::ResponsePeak(pk) } else { TargetKind::ResponsePeakAmplitude(pk) }
            }
            o => {
                return Err(err(format!(
                    "kind = \"{o}\": valid kinds are frequency, damping_ratio, log_dec (a mode's, at speed_rpm or free_free), critical_speed, threshold, threshold_frequency, response_peak and response_peak_amplitude"
                )));
            }
        };
        let name = t.name.clone().unwrap_or_else(|| t.kind.clone());
        let set: Vec<(String, Value)> = t.set.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        if !set.is_empty() {
            crate::io::study_file::changed(base, base_text, &set).map_err(|e| err(format!("its set makes an invalid model: {}", e.message)))?;
        }
        targets.push(Target { name, set, kind, value: t.value, uncertainty: t.uncertainty });
    }
    if targets.is_empty() {
        return Err(map.whole("the file has no [[target]]; give at least one measured value to update the model to"));
    }
    // a target's own changes would silently undo a parameter's or a choice's
    for (t, raw_t) in targets.iter().zip(&raw.target) {
        for (path, _) in &t.set {
            let clash =
                parameters.iter().find(|p| &p.path == path).map(|p| format!("parameter \"{}\"", p.name)).or_else(|| {
                    choices.iter().find(|c| c.options.iter().any(|o| o.1.iter().any(|(q, _)| q == path))).map(|c| format!("choice \"{}\"", c.name))
                });
            if let Some(what) = clash {
                return Err(map.error(
                    raw_t.span().start,
                    format!(
                        "target \"{}\": its set changes \"{path}\", which the {what} also changes; a target's rig variant must leave the updated paths alone",
                        t.name
                    ),
                ));
            }
        }
    }
    if parameters.is_empty() && choices.is_empty() {
        return Err(map.whole("the file has no [[parameter]] and no [[choice]]: nothing to update"));
    }
    let settings = raw.update.as_ref().map(|s| s.get_ref());
    if let Some(s) = &raw.update {
        let (at, v) = (s.span().start, s.get_ref());
        if v.starts.is_some_and(|n| !(1..=64).contains(&n)) {
            return Err(map.error(at, format!("starts = {}: between 1 and 64 starts", v.starts.unwrap_or(0))));
        }
        if v.max_iterations.is_some_and(|n| !(1..=1000).contains(&n)) {
            return Err(map.error(at, format!("max_iterations = {}: between 1 and 1000", v.max_iterations.unwrap_or(0))));
        }
    }
    Ok(Problem {
        base: crate::update::Base::File { path: base.to_path_buf(), text: base_text.to_string() },
        units: model.units,
        parameters,
        choices,
        targets,
        starts: settings.and_then(|s| s.starts).unwrap_or(1),
        max_iterations: settings.and_then(|s| s.max_iterations).unwrap_or(40),
        root_tolerance: crate::update::ROOT_TOLERANCE,
    })
}
