//! Reading a study file against its base model (the format is in [`crate::study`]).

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Value;

use super::source::SourceMap;
use super::speeds::{parse_range, parse_span};
use crate::error::InputError;
use crate::study::{Analysis, Case, Study};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyIn {
    study: Option<toml::Spanned<SettingsIn>>,
    #[serde(default)]
    case: Vec<toml::Spanned<CaseIn>>,
    monte_carlo: Option<toml::Spanned<MonteCarloIn>>,
    #[serde(default)]
    uncertain: Vec<toml::Spanned<UncertainIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MonteCarloIn {
    samples: i64,
    seed: Option<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct UncertainIn {
    path: String,
    distribution: String,
    low: Option<f64>,
    high: Option<f64>,
    mean: Option<f64>,
    std: Option<f64>,
    median: Option<f64>,
    sigma: Option<f64>,
}

/// The most samples a Monte Carlo study takes.
pub const MAX_SAMPLES: i64 = 100_000;

impl UncertainIn {
    /// The distribution it names, or what is wrong with it.
    fn distribution(&self) -> Result<crate::study::sampling::Distribution, String> {
        use crate::study::sampling::Distribution as D;
        let need = |v: Option<f64>, k: &str| v.filter(|x| x.is_finite()).ok_or_else(|| format!("distribution = \"{}\" needs a finite {k}", self.distribution));
        let keys: &[&str] = match self.distribution.as_str() {
            "uniform" | "loguniform" => &["low", "high"],
            "normal" => &["mean", "std"],
            "lognormal" => &["median", "sigma"],
            o => {
                return Err(format!(
                    "distribution = \"{o}\": valid values are \"uniform\", \"loguniform\" (low, high), \"normal\" (mean, std) and \"lognormal\" (median, sigma)"
                ));
            }
        };
        let given = [("low", self.low), ("high", self.high), ("mean", self.mean), ("std", self.std), ("median", self.median), ("sigma", self.sigma)];
        if let Some((k, _)) = given.iter().find(|(k, v)| v.is_some() && !keys.contains(k)) {
            return Err(format!("{k} does not belong to distribution = \"{}\" (it takes {})", self.distribution, keys.join(" and ")));
        }
        let d = match self.distribution.as_str() {
            "uniform" => D::Uniform { low: need(self.low, "low")?, high: need(self.high, "high")? },
            "loguniform" => D::LogUniform { low: need(self.low, "low")?, high: need(self.high, "high")? },
            "normal" => D::Normal { mean: need(self.mean, "mean")?, std: need(self.std, "std")? },
            _ => D::LogNormal { median: need(self.median, "median")?, sigma: need(self.sigma, "sigma")? },
        };
        match d {
            D::Uniform { low, high } if !(high > low) => Err(format!("high = {} must be above low = {}", super::num(high), super::num(low))),
            D::LogUniform { low, high } if !(low > 0.0 && high > low) => {
                Err(format!("a log-uniform distribution needs 0 < low < high, not {}..{}", super::num(low), super::num(high)))
            }
            D::Normal { std, .. } if !(std > 0.0) => Err(format!("std = {}: must be positive", super::num(std))),
            D::LogNormal { median, sigma } if !(median > 0.0 && sigma > 0.0) => {
                Err(format!("a log-normal distribution needs a positive median and sigma, not {} and {}", super::num(median), super::num(sigma)))
            }
            d => Ok(d),
        }
    }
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

/// The model text `text` (named `path` in errors) with each `(dotted path, value)` of `changes`
/// put in place, in order, as a study case's `set` does ([`crate::study`]: values in the model
/// file's own units), and the model it makes. An error names the change, or the place in the
/// changed model that is invalid.
pub fn changed(path: &Path, text: &str, changes: &[(String, Value)]) -> Result<(String, crate::Model), InputError> {
    let whole = |message: String| InputError { file: path.to_path_buf(), line: 0, col: 0, message };
    let mut doc: Value = toml::from_str(text).map_err(|e| whole(e.to_string()))?;
    for (k, v) in changes {
        set_path(&mut doc, k, v.clone()).map_err(|e| whole(format!("set \"{k}\": {e}")))?;
    }
    let t = toml::to_string(&doc).map_err(|e| whole(e.to_string()))?;
    let model = super::model_file::parse(&PathBuf::from(format!("{} (changed)", path.display())), &t)?;
    Ok((t, model))
}

/// `text` with the value at each dotted path of `changes` replaced where it stands, so that the
/// file's comments and layout are kept; `None` when a path is not a value already in the text
/// (a new key or array entry), or two changes overlap — then [`changed`]'s re-written text is the
/// one to use.
pub fn edited(text: &str, changes: &[(String, Value)]) -> Option<String> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut edits: Vec<(std::ops::Range<usize>, String)> = Vec::new();
    for (path, value) in changes {
        let mut parts = path.split('.');
        let first = parts.next()?;
        let mut cur = doc.get_ref().iter().find(|(k, _)| k.get_ref().as_ref() == first)?.1;
        for p in parts {
            cur = match cur.get_ref() {
                DeValue::Table(t) => t.iter().find(|(k, _)| k.get_ref().as_ref() == p)?.1,
                DeValue::Array(a) => a.get(p.parse::<usize>().ok()?)?,
                _ => return None,
            };
        }
        if matches!(cur.get_ref(), DeValue::Table(_) | DeValue::Array(_)) && !matches!(value, Value::Table(_) | Value::Array(_)) {
            return None;
        }
        edits.push((cur.span(), value.to_string()));
    }
    edits.sort_by_key(|e| std::cmp::Reverse(e.0.start));
    if edits.windows(2).any(|w| w[1].0.end > w[0].0.start) {
        return None;
    }
    let mut out = text.to_string();
    for (span, v) in edits {
        out.replace_range(span, &v);
    }
    Some(out)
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
    let base_text = super::read_text(base, "base model")?;
    // the base must be a valid model on its own
    super::model_file::parse(base, &base_text)?;
    let text = super::read_text(study, "study file")?;
    let map = SourceMap::new(study, &text);
    let raw: StudyIn = toml::from_str(&text).map_err(|e| map.error(e.span().map(|s| s.start).unwrap_or(0), e.message().trim().to_string()))?;
    let base_doc: Value = toml::from_str(&base_text).map_err(|e| InputError { file: base.to_path_buf(), line: 0, col: 0, message: e.to_string() })?;
    let analysis = match raw.study.as_ref().and_then(|s| s.get_ref().analysis.clone()).as_deref() {
        None | Some("stability") => Analysis::Stability,
        Some("free-free") => Analysis::FreeFree,
        Some(o) => {
            return Err(
                map.error(raw.study.as_ref().unwrap().span().start, format!("analysis = \"{o}\": valid values are \"stability\" (default) and \"free-free\""))
            );
        }
    };
    let (speeds, range, step, common, sspan) = match &raw.study {
        Some(s) => {
            let span = s.span().start;
            let s = s.get_ref();
            let sp = parse_range(s.speeds.as_deref().unwrap_or("0:15000:250")).map_err(|e| map.error(span, e))?;
            let range = parse_span(s.range.as_deref().unwrap_or("0:15000")).map_err(|e| map.error(span, e))?;
            let step = s.step.unwrap_or(100.0);
            if !(step > 0.0 && step.is_finite()) || (range.1 - range.0) / step > 100_000.0 {
                return Err(map.error(
                    span,
                    format!("step = {}: the threshold scan step must be positive and finite, with at most 100000 steps over the range", super::num(step)),
                ));
            }
            (sp, range, step, s.set.clone(), span)
        }
        None => ((0..=60).map(|k| 250.0 * k as f64).collect(), (0.0, 15000.0), 100.0, toml::Table::new(), 0),
    };
    if let Some(mc) = &raw.monte_carlo {
        return monte_carlo(
            study,
            &map,
            &raw,
            mc,
            (|| with_common(&base_doc, &common, &map, sspan), sspan),
            Study { analysis, speeds, range, step, cases: Vec::new(), samples: None },
        );
    }
    if let Some(u) = raw.uncertain.first() {
        return Err(map.error(u.span().start, "[[uncertain]] parameters go with a [monte_carlo] table (samples, seed)"));
    }
    if raw.case.is_empty() {
        return Err(map.whole("the study has no [[case]]; the first case is the reference for the trends"));
    }
    let common_doc = with_common(&base_doc, &common, &map, sspan)?;
    let mut cases = Vec::new();
    for c in &raw.case {
        let span = c.span().start;
        let c = c.get_ref();
        let mut doc = common_doc.clone();
        for (k, v) in c.set.iter() {
            set_path(&mut doc, k, v.clone()).map_err(|e| map.error(span, format!("case '{}': set \"{k}\": {e}", c.name)))?;
        }
        let model =
            model_of(study, &format!("case '{}'", c.name), &doc).map_err(|e| map.error(span, format!("case '{}' makes an invalid model: {e}", c.name)))?;
        cases.push(Case { name: c.name.clone(), note: c.note.clone().unwrap_or_default(), model, invalid: None });
    }
    Ok(Study { analysis, speeds, range, step, cases, samples: None })
}

/// The base model's document with `[study] set` (`common`, at `sspan`) applied.
fn with_common(base_doc: &Value, common: &toml::Table, map: &SourceMap, sspan: usize) -> Result<Value, InputError> {
    let mut doc = base_doc.clone();
    for (k, v) in common.iter() {
        set_path(&mut doc, k, v.clone()).map_err(|e| map.error(sspan, format!("[study] set \"{k}\": {e}")))?;
    }
    Ok(doc)
}

/// The model a changed document makes (named `study (label)` in its own errors), or why it
/// makes none.
fn model_of(study: &Path, label: &str, doc: &Value) -> Result<crate::Model, String> {
    let t = toml::to_string(doc).map_err(|e| e.to_string())?;
    super::model_file::parse(&PathBuf::from(format!("{} ({label})", study.display())), &t).map_err(|e| e.message)
}

/// A Monte Carlo study (format in [`crate::study`]): the baseline (the base with `[study] set`,
/// `common_doc`) and one case per sample, drawn from the seed before anything runs.
fn monte_carlo(
    study: &Path,
    map: &SourceMap,
    raw: &StudyIn,
    mc: &toml::Spanned<MonteCarloIn>,
    (common_doc, sspan): (impl FnOnce() -> Result<Value, InputError>, usize),
    mut out: Study,
) -> Result<Study, InputError> {
    if let Some(c) = raw.case.first() {
        return Err(map.error(c.span().start, "a [monte_carlo] study makes its own cases from the samples; leave out [[case]]"));
    }
    let n = mc.get_ref().samples;
    if !(1..=MAX_SAMPLES).contains(&n) {
        return Err(map.error(mc.span().start, format!("samples = {n}: give 1 to {MAX_SAMPLES}")));
    }
    let seed = mc.get_ref().seed.unwrap_or(0);
    if seed < 0 {
        return Err(map.error(mc.span().start, format!("seed = {seed}: a seed is a whole number, 0 or more")));
    }
    if raw.uncertain.is_empty() {
        return Err(map.error(mc.span().start, "a [monte_carlo] study needs at least one [[uncertain]] parameter (path, distribution and its values)"));
    }
    let doc = common_doc()?;
    let mut dists = Vec::new();
    for u in &raw.uncertain {
        let d = u.get_ref().distribution().map_err(|e| map.error(u.span().start, format!("uncertain \"{}\": {e}", u.get_ref().path)))?;
        // the path must hold a value already (a sample changes a parameter; it adds none)
        let mut probe = doc.clone();
        set_path(&mut probe, &u.get_ref().path, Value::Float(0.0))
            .map_err(|e| map.error(u.span().start, format!("uncertain \"{}\": {e}", u.get_ref().path)))?;
        dists.push(d);
    }
    let paths: Vec<String> = raw.uncertain.iter().map(|u| u.get_ref().path.clone()).collect();
    let mut g = crate::study::sampling::Generator::new(seed as u64);
    let values: Vec<Vec<f64>> = (0..n).map(|_| dists.iter().map(|d| g.sample(d)).collect()).collect();
    let baseline = model_of(study, "baseline", &doc).map_err(|e| map.error(sspan, format!("the baseline makes an invalid model: {e}")))?;
    out.cases.push(Case { name: "baseline".into(), note: String::new(), model: baseline.clone(), invalid: None });
    for (k, v) in values.iter().enumerate() {
        let name = format!("sample {}", k + 1);
        let mut d = doc.clone();
        for (p, x) in paths.iter().zip(v) {
            set_path(&mut d, p, Value::Float(*x)).map_err(|e| map.error(mc.span().start, format!("{name}: set \"{p}\": {e}")))?;
        }
        let note = paths.iter().zip(v).map(|(p, x)| format!("{p} = {}", super::num(*x))).collect::<Vec<_>>().join(", ");
        match model_of(study, &name, &d) {
            Ok(model) => out.cases.push(Case { name, note, model, invalid: None }),
            Err(why) => out.cases.push(Case { name, note, model: baseline.clone(), invalid: Some(format!("the sample makes an invalid model: {why}")) }),
        }
    }
    out.samples = Some(crate::study::Samples { paths, values, seed: seed as u64 });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edited_keeps_the_comments_and_reads_as_changed() {
        let text = "# a model\nunits = \"si\"\n[[shaft]]\n  [[shaft.element]]\n  length = 0.5   # half a metre\n  od = 0.02\n[[interface]]\nstations = [2, 0]\nmoment_damping = 10.0\n";
        let changes = vec![("shaft.0.element.0.od".to_string(), Value::Float(0.025)), ("interface.0.moment_damping".to_string(), Value::Float(1.5e5))];
        let e = edited(text, &changes).unwrap();
        assert!(e.contains("# half a metre") && e.contains("od = 0.025") && e.contains("moment_damping = 150000.0"), "{e}");
        let mut doc: Value = toml::from_str(text).unwrap();
        for (k, v) in &changes {
            set_path(&mut doc, k, v.clone()).unwrap();
        }
        assert_eq!(toml::from_str::<Value>(&e).unwrap(), doc, "the same document as the re-written one");
        assert!(edited(text, &[("interface.0.moment_stiffness".to_string(), Value::Float(1.0))]).is_none(), "a new key");
    }
}
