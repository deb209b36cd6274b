//! One self-contained HTML report of a model: every plot inline as SVG, no scripts, fonts or
//! network access, so that it opens anywhere and can be mailed as one file.
//!
//! Sections: the model drawing and its station table; the Campbell diagram; stability (log
//! decrement) versus speed with the threshold; the unstable mode's shape at the threshold; the
//! critical speed map; the unbalance response (Bode, with API 684 amplification factors); the
//! fit versus speed when a fit file is given; and every warning met. An analysis that cannot run
//! on the model (a Coulomb joint has no linear analyses) says why in its section instead of
//! stopping the report.

use std::fmt::Write as _;

use crate::analysis::modes::ModalOptions;
use crate::analysis::response::Unbalance;
use crate::analysis::threshold::ThresholdSettings;
use crate::analysis::{campbell, critical_map, response, threshold};
use crate::assembly::System;
use crate::model::Model;
use crate::output::{svg, table};

/// What the report covers.
#[derive(Clone, Debug)]
pub struct ReportSettings {
    /// speeds of the Campbell diagram, the stability map and the response, rpm
    pub speeds: Vec<f64>,
    /// unbalances of the response section (empty: 1e-4 kg·m at the heaviest disk, or at the
    /// middle station of the first shaft)
    pub unbalance: Vec<Unbalance>,
    /// a fit file's model and its unit system, for the fit section
    pub fit: Option<(crate::fit::FitModel, crate::units::UnitSystem)>,
    /// the model file's name, shown in the heading
    pub source: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The report as one HTML document.
pub fn html(model: &Model, set: &ReportSettings) -> crate::Result<String> {
    let sys = System::new(model)?;
    let mut warnings: Vec<String> = model.notes.clone();
    let mut body = String::new();
    let title = if model.title.is_empty() { "whirl report".to_string() } else { model.title.clone() };
    let section = |body: &mut String, id: &str, heading: &str, content: &str| {
        let _ = writeln!(body, "<section id=\"{id}\"><h2>{}</h2>\n{content}\n</section>", esc(heading));
    };
    let long = |text: &str, what: &str| format!("<details><summary>{what}</summary><pre>{}</pre></details>", esc(text));
    let unavailable = |e: &crate::Error| format!("<p class=\"na\">Not available for this model: {}</p>", esc(&e.to_string()));
    let (lo, hi) = (set.speeds.first().copied().unwrap_or(0.0), set.speeds.last().copied().unwrap_or(0.0));

    section(
        &mut body,
        "model",
        "Model",
        &format!("<figure>{}</figure>\n{}", svg::geometry_svg(model), long(&table::geometry_table(model), "stations, shafts and connections")),
    );

    let opt = ModalOptions::default();
    let content = match campbell::campbell(&sys, &set.speeds, 8, opt) {
        Ok(c) => {
            let thr = threshold::threshold(&sys, &ThresholdSettings::new(lo, hi.max(lo + 1.0)));
            warnings.extend(c.warnings.iter().cloned());
            let (tline, mode_fig) = match &thr {
                Ok(t) => {
                    warnings.extend(t.warnings.iter().cloned());
                    match (t.threshold_rpm, &t.unstable_mode) {
                        (Some(at), Some(um)) => (
                            format!("<p>Threshold speed of instability: <b>{at:.1} rpm</b> ({:.1} cpm, {} whirl).</p>", um.frequency_cpm, um.whirl.as_str()),
                            format!("<h3>The unstable mode at the threshold</h3><figure>{}</figure>", svg::mode_shape_svg(model, &um.mode, at)),
                        ),
                        _ if t.neutral => (format!("<p>The model is undamped (neutral) over {lo:.0} to {hi:.0} rpm: no threshold.</p>"), String::new()),
                        _ => (format!("<p>Stable over {lo:.0} to {hi:.0} rpm.</p>"), String::new()),
                    }
                }
                Err(e) => (unavailable(e), String::new()),
            };
            section(
                &mut body,
                "campbell",
                "Campbell diagram",
                &format!(
                    "<figure>{}</figure>\n{}",
                    svg::campbell_svg(&c, &title),
                    long(&table::campbell_table(&c), "frequencies and log decrements at every speed")
                ),
            );
            let t_rpm = thr.as_ref().ok().and_then(|t| t.threshold_rpm);
            format!("{tline}<figure>{}</figure>{mode_fig}", svg::stability_svg(&c, t_rpm, &format!("stability map: {title}")))
        }
        Err(e) => {
            section(&mut body, "campbell", "Campbell diagram", &unavailable(&e));
            unavailable(&e)
        }
    };
    section(&mut body, "stability", "Stability versus speed", &content);

    let (klo, khi) = critical_map::default_range(model);
    let content = match critical_map::critical_map(model, &[], klo, khi, 60, 4) {
        Ok(cm) => format!("<figure>{}</figure>", svg::critical_map_svg(&cm, model.units)),
        Err(e) => unavailable(&e),
    };
    section(&mut body, "critical-map", "Undamped critical speed map", &content);

    let unbalance = if set.unbalance.is_empty() { default_unbalance(model) } else { set.unbalance.clone() };
    let content = match response::response(&sys, &unbalance, &set.speeds, &unbalance.iter().map(|u| u.station).collect::<Vec<_>>(), None) {
        Ok(r) => {
            let u = model.units.to_si(crate::units::Quantity::Unbalance);
            let what: Vec<String> = unbalance
                .iter()
                .map(|b| {
                    format!(
                        "{:.4e} {} at station {}, {:.0}°",
                        b.magnitude / u,
                        model.units.label(crate::units::Quantity::Unbalance),
                        b.station,
                        b.phase.to_degrees()
                    )
                })
                .collect();
            let peaks = table::response_peaks_table(&r, model.units);
            format!("<p>Unbalance: {}.</p><figure>{}</figure><pre>{}</pre>", esc(&what.join("; ")), svg::bode_svg(&r, model.units, &title), esc(&peaks))
        }
        Err(e) => unavailable(&e),
    };
    section(&mut body, "response", "Unbalance response", &content);

    if let Some((fm, fu)) = &set.fit {
        let speeds: Vec<f64> = (0..=100).map(|k| hi.max(1.0) * k as f64 / 100.0).collect();
        let content = match crate::fit::report(fm, &speeds, None, 0.0) {
            Ok(r) => {
                format!("<figure>{}</figure>{}", svg::fit_svg(&r, *fu, "fit versus speed"), long(&table::fit_table(&r, *fu, "fit"), "the fit at every speed"))
            }
            Err(e) => unavailable(&e),
        };
        section(&mut body, "fit", "Interference fit versus speed", &content);
    }

    warnings.sort();
    warnings.dedup();
    let content = if warnings.is_empty() {
        "<p>None.</p>".to_string()
    } else {
        format!("<ul>{}</ul>", warnings.iter().map(|w| format!("<li>{}</li>", esc(w))).collect::<String>())
    };
    section(&mut body, "warnings", "Warnings", &content);

    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>\nbody {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}\nfigure {{ margin: 1em 0; }}\nfigure svg {{ max-width: 100%; height: auto; border: 1px solid #ddd; }}\npre {{ background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 12px; }}\n.na {{ color: #a33; }}\nh2 {{ border-bottom: 1px solid #ccc; }}\n</style></head>\n<body>\n<h1>{t}</h1>\n<p>Model <code>{src}</code>, whirl {v}; speeds {lo:.0} to {hi:.0} rpm; values in the model's units ({units:?}).</p>\n{body}</body></html>\n",
        t = esc(&title),
        src = esc(&set.source),
        v = env!("CARGO_PKG_VERSION"),
        units = model.units,
    ))
}

/// 1e-4 kg·m at the heaviest disk, else at the middle station of the first shaft.
fn default_unbalance(model: &Model) -> Vec<Unbalance> {
    let station = model
        .disks
        .iter()
        .filter(|d| model.shafts[model.shaft_of_station(d.station)].spin_ratio != 0.0)
        .max_by(|a, b| a.mass.total_cmp(&b.mass))
        .map(|d| d.station)
        .unwrap_or_else(|| {
            let (a, b) = model.shafts[0].stations;
            (a + b) / 2
        });
    vec![Unbalance { station, magnitude: 1e-4, phase: 0.0 }]
}
