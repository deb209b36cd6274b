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
    let title = if model.title.is_empty() { "whirl report".to_string() } else { model.title.clone() };
    let (lo, hi) = (set.speeds.first().copied().unwrap_or(0.0), set.speeds.last().copied().unwrap_or(0.0));
    let mut page = Page { body: String::new(), warnings: model.notes.clone(), title };
    page.section(
        "model",
        "Model",
        &format!("<figure>{}</figure>\n{}", svg::geometry_svg(model), long(&table::geometry_table(model), "stations, shafts and connections")),
    );
    let stability = page.campbell_section(model, &sys, &set.speeds, (lo, hi));
    page.section("stability", "Stability versus speed", &stability);
    let (klo, khi) = critical_map::default_range(model);
    let content = match critical_map::critical_map(model, &[], klo, khi, 60, 4) {
        Ok(cm) => format!("<figure>{}</figure>", svg::critical_map_svg(&cm, model.units)),
        Err(e) => unavailable(&e),
    };
    page.section("critical-map", "Undamped critical speed map", &content);
    let content = page.response_content(model, &sys, set);
    page.section("response", "Unbalance response", &content);
    // bearings and seals computed from their geometry: equilibrium, locus and coefficients over
    // the report's speeds (journal bearings from the first speed above rest)
    for (c, kind) in model.connections.iter().filter_map(|c| c.law.computed_from().map(|k| (c, k))) {
        let turning: Vec<f64> = set.speeds.iter().copied().filter(|&s| s > 0.0 || kind.at_rest()).collect();
        let content = match crate::analysis::bearing::sweep(model, &c.name, &turning) {
            Ok(crate::analysis::bearing::Sweep::Journal(b)) => {
                format!(
                    "<figure>{}</figure>{}",
                    svg::bearing_svg(&b, model.units, &page.title),
                    long(&table::bearing_table(&b, model.units), "the film at every speed")
                )
            }
            Ok(crate::analysis::bearing::Sweep::Seal(sl)) => {
                format!(
                    "<figure>{}</figure>{}",
                    svg::seal_svg(&sl, model.units, &page.title),
                    long(&table::seal_table(&sl, model.units), "the seal at every speed")
                )
            }
            Ok(crate::analysis::bearing::Sweep::Labyrinth(sl)) => {
                format!(
                    "<figure>{}</figure>{}",
                    svg::labyrinth_svg(&sl, model.units, &page.title),
                    long(&table::labyrinth_table(&sl, model.units), "the labyrinth at every speed")
                )
            }
            Err(e) => unavailable(&e),
        };
        page.section(&format!("bearing-{}", c.name), &format!("Bearing '{}' from its geometry", c.name), &content);
    }
    if let Some((fm, fu)) = &set.fit {
        let speeds: Vec<f64> = (0..=100).map(|k| hi.max(1.0) * k as f64 / 100.0).collect();
        let content = match crate::fit::report(fm, &speeds, None, 0.0) {
            Ok(r) => {
                format!("<figure>{}</figure>{}", svg::fit_svg(&r, *fu, "fit versus speed"), long(&table::fit_table(&r, *fu, "fit"), "the fit at every speed"))
            }
            Err(e) => unavailable(&e),
        };
        page.section("fit", "Interference fit versus speed", &content);
    }
    Ok(page.finish(set, (lo, hi), model.units))
}

/// A report page as it is written: its sections so far and the warnings of every analysis.
struct Page {
    body: String,
    warnings: Vec<String>,
    title: String,
}

/// A long text folded away under `what`.
fn long(text: &str, what: &str) -> String {
    format!("<details><summary>{what}</summary><pre>{}</pre></details>", esc(text))
}

/// What a section shows when its analysis cannot run on the model.
fn unavailable(e: &crate::Error) -> String {
    format!("<p class=\"na\">Not available for this model: {}</p>", esc(&e.to_string()))
}

impl Page {
    fn section(&mut self, id: &str, heading: &str, content: &str) {
        let _ = writeln!(self.body, "<section id=\"{id}\"><h2>{}</h2>\n{content}\n</section>", esc(heading));
    }

    /// The Campbell section (written), and the stability section's content: the threshold over
    /// the report's speeds, the stability map and the unstable mode.
    fn campbell_section(&mut self, model: &Model, sys: &System, speeds: &[f64], (lo, hi): (f64, f64)) -> String {
        let c = match campbell::campbell(sys, speeds, 8, ModalOptions::default()) {
            Ok(c) => c,
            Err(e) => {
                self.section("campbell", "Campbell diagram", &unavailable(&e));
                return unavailable(&e);
            }
        };
        let thr = threshold::threshold(sys, &ThresholdSettings::new(lo, hi.max(lo + 1.0)));
        self.warnings.extend(c.warnings.iter().cloned());
        let (tline, mode_fig) = match &thr {
            Ok(t) => {
                self.warnings.extend(t.warnings.iter().cloned());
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
        let content = format!(
            "<figure>{}</figure>\n{}",
            svg::campbell_svg(&c, &self.title),
            long(&table::campbell_table(&c), "frequencies and log decrements at every speed")
        );
        self.section("campbell", "Campbell diagram", &content);
        let t_rpm = thr.as_ref().ok().and_then(|t| t.threshold_rpm);
        format!("{tline}<figure>{}</figure>{mode_fig}", svg::stability_svg(&c, t_rpm, &format!("stability map: {}", self.title)))
    }

    /// The response section's content: the unbalance (the report's, or the default one), the
    /// Bode plot and the peaks with their amplification factors.
    fn response_content(&self, model: &Model, sys: &System, set: &ReportSettings) -> String {
        let unbalance = if set.unbalance.is_empty() { default_unbalance(model) } else { set.unbalance.clone() };
        match response::response(sys, &unbalance, &set.speeds, &unbalance.iter().map(|u| u.station).collect::<Vec<_>>(), None) {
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
                format!(
                    "<p>Unbalance: {}.</p><figure>{}</figure><pre>{}</pre>",
                    esc(&what.join("; ")),
                    svg::bode_svg(&r, model.units, &self.title),
                    esc(&peaks)
                )
            }
            Err(e) => unavailable(&e),
        }
    }

    /// The warnings section and the whole page around the sections.
    fn finish(mut self, set: &ReportSettings, (lo, hi): (f64, f64), units: crate::units::UnitSystem) -> String {
        self.warnings.sort();
        self.warnings.dedup();
        let content = if self.warnings.is_empty() {
            "<p>None.</p>".to_string()
        } else {
            format!("<ul>{}</ul>", self.warnings.iter().map(|w| format!("<li>{}</li>", esc(w))).collect::<String>())
        };
        self.section("warnings", "Warnings", &content);
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>\nbody {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }}\nfigure {{ margin: 1em 0; }}\nfigure svg {{ max-width: 100%; height: auto; border: 1px solid #ddd; }}\npre {{ background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 12px; }}\n.na {{ color: #a33; }}\nh2 {{ border-bottom: 1px solid #ccc; }}\n</style></head>\n<body>\n<h1>{t}</h1>\n<p>Model <code>{src}</code>, whirl {v}; speeds {lo:.0} to {hi:.0} rpm; values in the model's units ({units:?}).</p>\n{body}</body></html>\n",
            t = esc(&self.title),
            src = esc(&set.source),
            v = env!("CARGO_PKG_VERSION"),
            body = self.body,
        )
    }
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
