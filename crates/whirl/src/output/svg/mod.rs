//! Plots as self-contained SVG (text in the viewer's sans-serif font; no font files or system
//! libraries needed): Campbell diagram, stability map, mode shape, critical speed map, model
//! geometry, fits and studies, in the model's units. [`crate::io::write`] writes them safely.
//!
//! This module holds the drawing primitives ([`Svg`], [`Chart`], [`ticks`], the colours, the
//! grid of charts and the orbit chart); the plots are grouped by family in its files: `modal`
//! (Campbell, stability map, mode shape, critical speed map, Level I), `response` (Bode, polar,
//! orbits, deflected shape), `time` (simulation traces and orbits, spectra, waterfall), `fit`
//! (fit versus speed, stresses, yield, fits compared), `model` (geometry), `study` and
//! `test_data` (a measured frequency response and its fit).

mod bearing;
mod fit;
mod friction;
mod modal;
mod model;
mod response;
mod study;
mod test_data;
mod time;

use std::fmt::Write as _;

use crate::analysis::modes::Whirl;

pub use bearing::{bearing_svg, labyrinth_svg, seal_svg};
pub use fit::{fit_compare_svg, fit_stress_svg, fit_svg, fit_yield_svg};
pub use friction::friction_svg;
pub use modal::{campbell_svg, critical_map_svg, level1_svg, mode_shape_svg, stability_svg};
pub use model::geometry_svg;
pub use response::{bode_svg, deflected_shape_svg, polar_svg, response_orbits_svg};
pub use study::study_svg;
pub use test_data::{frf_svg, modal_damping_svg, runup_svg};
pub use time::{harmonic_balance_svg, simulation_svg, spectrum_svg, waterfall_svg};

const FWD: &str = "#1f5fb4";
const BWD: &str = "#c62828";
const PLN: &str = "#777777";

fn whirl_color(w: Whirl) -> &'static str {
    match w {
        Whirl::Forward => FWD,
        Whirl::Backward => BWD,
        Whirl::Planar | Whirl::Unresolved => PLN,
    }
}

/// A minimal SVG document.
pub struct Svg {
    w: f64,
    h: f64,
    body: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

impl Svg {
    /// An empty drawing of `w` × `h` px.
    pub fn new(w: f64, h: f64) -> Svg {
        Svg { w, h, body: String::new() }
    }
    #[allow(clippy::too_many_arguments)]
    /// A line segment.
    pub fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: &str, width: f64, dash: Option<&str>) {
        let d = dash.map(|d| format!(" stroke-dasharray=\"{d}\"")).unwrap_or_default();
        let _ = writeln!(self.body, "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"{stroke}\" stroke-width=\"{width}\"{d}/>");
    }
    /// A polyline (nothing for fewer than two points).
    pub fn polyline(&mut self, pts: &[(f64, f64)], stroke: &str, width: f64, dash: Option<&str>) {
        if pts.len() < 2 {
            return;
        }
        let d = dash.map(|d| format!(" stroke-dasharray=\"{d}\"")).unwrap_or_default();
        let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
        let _ = writeln!(
            self.body,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{stroke}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"{d}/>",
            p.join(" ")
        );
    }
    /// A circle.
    pub fn circle(&mut self, x: f64, y: f64, r: f64, fill: &str, stroke: &str) {
        let _ = writeln!(self.body, "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{r}\" fill=\"{fill}\" stroke=\"{stroke}\"/>");
    }
    #[allow(clippy::too_many_arguments)]
    /// A rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: &str, opacity: f64) {
        let _ = writeln!(
            self.body,
            "<rect x=\"{x:.2}\" y=\"{y:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{fill}\" fill-opacity=\"{opacity}\" stroke=\"{stroke}\" stroke-width=\"0.8\"/>",
            w.max(0.0),
            h.max(0.0)
        );
    }
    /// Text anchored `start`, `middle` or `end`.
    pub fn text(&mut self, x: f64, y: f64, s: &str, size: f64, anchor: &str, color: &str) {
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.2}\" y=\"{y:.2}\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" font-size=\"{size}\" text-anchor=\"{anchor}\" fill=\"{color}\">{}</text>",
            esc(s)
        );
    }
    /// Text rotated to read upwards (a y-axis label).
    pub fn vtext(&mut self, x: f64, y: f64, s: &str, size: f64) {
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.2}\" y=\"{y:.2}\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" font-size=\"{size}\" text-anchor=\"middle\" transform=\"rotate(-90 {x:.2} {y:.2})\">{}</text>",
            esc(s)
        );
    }
    /// The finished SVG document.
    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.body,
            w = self.w,
            h = self.h
        )
    }
}

/// "Nice" tick values covering [lo, hi].
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if !(hi > lo) {
        return vec![lo];
    }
    let raw = (hi - lo) / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let start = (lo / step).ceil() * step;
    // ticks as start + k·step (not by repeated addition, which stalls when the step is below
    // the float spacing of the values), at most 4n + 2 of them
    let v: Vec<f64> =
        (0..=4 * n + 1).map(|k| start + k as f64 * step).take_while(|&t| t <= hi + 1e-9 * step).map(|t| if t.abs() < 1e-12 * step { 0.0 } else { t }).collect();
    if v.is_empty() { vec![lo] } else { v }
}

fn fmt_tick(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-4) {
        let s = format!("{v:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{e}")
    } else if v.fract().abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// A chart area with linear (or log-x) axes.
pub struct Chart {
    /// the drawing
    pub svg: Svg,
    x: (f64, f64),
    y: (f64, f64),
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    logx: bool,
}

impl Chart {
    /// A chart with axes over the ranges `x` and `y` (log x when `logx`).
    pub fn new(title: &str, xlabel: &str, ylabel: &str, x: (f64, f64), y: (f64, f64), logx: bool) -> Chart {
        let (w, h) = (900.0, 600.0);
        let mut svg = Svg::new(w, h);
        let (left, right, top, bottom) = (85.0, w - 30.0, 50.0, h - 65.0);
        svg.text(w / 2.0, 28.0, title, 17.0, "middle", "black");
        svg.text((left + right) / 2.0, h - 20.0, xlabel, 14.0, "middle", "black");
        svg.vtext(24.0, (top + bottom) / 2.0, ylabel, 14.0);
        let mut c = Chart { svg, x, y, left, right, top, bottom, logx };
        c.frame();
        c
    }
    /// Pixel x of data x.
    pub fn px(&self, x: f64) -> f64 {
        let t = if self.logx { (x.log10() - self.x.0.log10()) / (self.x.1.log10() - self.x.0.log10()) } else { (x - self.x.0) / (self.x.1 - self.x.0) };
        self.left + t * (self.right - self.left)
    }
    /// Pixel y of data y.
    pub fn py(&self, y: f64) -> f64 {
        self.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * (self.bottom - self.top)
    }
    fn frame(&mut self) {
        let xt: Vec<f64> = if self.logx {
            let (a, b) = (self.x.0.log10().ceil() as i32, self.x.1.log10().floor() as i32);
            (a..=b).map(|e| 10f64.powi(e)).collect()
        } else {
            ticks(self.x.0, self.x.1, 8)
        };
        for t in xt {
            let p = self.px(t);
            self.svg.line(p, self.top, p, self.bottom, "#e4e4e4", 1.0, None);
            let lab = if self.logx { format!("{t:.0e}") } else { fmt_tick(t) };
            self.svg.text(p, self.bottom + 18.0, &lab, 12.0, "middle", "black");
        }
        for t in ticks(self.y.0, self.y.1, 7) {
            let p = self.py(t);
            self.svg.line(self.left, p, self.right, p, "#e4e4e4", 1.0, None);
            self.svg.text(self.left - 6.0, p + 4.0, &fmt_tick(t), 12.0, "end", "black");
        }
        self.svg.rect(self.left, self.top, self.right - self.left, self.bottom - self.top, "none", "black", 0.0);
    }
    /// The points inside the plot area (a line leaving it is cut there).
    pub fn clip(&self, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
        pts.iter().map(|&(x, y)| (self.px(x), self.py(y.clamp(self.y.0, self.y.1)))).collect()
    }
    /// A dashed vertical line across the plot area at data x, labelled near its foot (clear of
    /// a legend at the top).
    pub fn vmark(&mut self, x: f64, label: &str) {
        let p = self.px(x);
        self.svg.line(p, self.top, p, self.bottom, "#555", 1.0, Some("6,4"));
        self.svg.text(p + 4.0, self.bottom - 8.0, label, 11.0, "start", "#555");
    }
    /// A legend: label, colour and dash pattern of each entry.
    pub fn legend(&mut self, items: &[(&str, &str, Option<&str>)]) {
        let (mut x, y) = (self.left + 12.0, self.top + 18.0);
        for (label, color, dash) in items {
            self.svg.line(x, y - 4.0, x + 26.0, y - 4.0, color, 2.5, *dash);
            self.svg.text(x + 31.0, y, label, 12.0, "start", "black");
            x += 40.0 + 7.0 * label.len() as f64;
        }
    }
    /// The finished SVG document.
    pub fn finish(self) -> String {
        self.svg.finish()
    }
}

fn max_of<'a>(it: impl Iterator<Item = &'a f64>) -> f64 {
    it.fold(0.0f64, |a, &b| if b.is_finite() { a.max(b) } else { a })
}

/// Two charts side by side in one SVG.
fn side_by_side(a: Chart, b: Chart) -> String {
    grid(vec![a, b], 2)
}

/// Charts in a grid of `cols` columns, in one SVG.
fn grid(charts: Vec<Chart>, cols: usize) -> String {
    let rows = charts.len().div_ceil(cols.max(1));
    let (w, h) = (900 * cols.min(charts.len()).max(1), 600 * rows.max(1));
    let inner = |s: &str| s.split_once('\n').map(|(_, r)| r.trim_end().trim_end_matches("</svg>").to_string()).unwrap_or_default();
    let mut o = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n");
    for (k, c) in charts.into_iter().enumerate() {
        let _ = writeln!(o, "<g transform=\"translate({} {})\">{}</g>", 900 * (k % cols), 600 * (k / cols), inner(&c.finish()));
    }
    o.push_str("</svg>\n");
    o
}

const PALETTE: [&str; 6] = ["#1f5fb4", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00", "#00838f"];

/// Orbits (x, y) of several traces on one square chart, each labelled.
fn orbit_chart(title: &str, xl: &str, yl: &str, traces: &[(String, Vec<(f64, f64)>)]) -> Chart {
    let r = traces.iter().flat_map(|(_, p)| p.iter().map(|q| q.0.abs().max(q.1.abs()))).fold(0.0f64, f64::max) * 1.15;
    let r = if r > 1e-290 { r } else { 1.0 };
    // equal scales on both axes (the plot area is 785 × 485 px), so that a circle looks round
    let rx = r * 785.0 / 485.0;
    let mut c = Chart::new(title, xl, yl, (-rx, rx), (-r, r), false);
    for (k, (name, p)) in traces.iter().enumerate() {
        let col = PALETTE[k % PALETTE.len()];
        c.svg.polyline(&c.clip(p), col, 1.3, None);
        c.svg.text(c.px(-rx) + 8.0, c.py(r) + 18.0 + 16.0 * k as f64, name, 12.0, "start", col);
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_keep_their_digits() {
        assert_eq!(fmt_tick(0.0015), "0.0015");
        assert_eq!(fmt_tick(0.00025), "0.00025");
        assert_eq!(fmt_tick(2500.0), "2500");
        assert_eq!(fmt_tick(2.5e-5), "2.5e-5");
        assert_eq!(fmt_tick(1e7), "1e7");
    }

    #[test]
    fn ticks_are_nice_and_cover() {
        let t = ticks(0.0, 10000.0, 8);
        assert_eq!(t.first(), Some(&0.0));
        assert_eq!(t.last(), Some(&10000.0));
        assert!(t.len() >= 5 && t.len() <= 12);
    }

    /// A range narrower than the float spacing of its values still ends (it looped for ever
    /// when ticks were added one step at a time).
    #[test]
    fn ticks_end_on_ranges_below_the_float_spacing() {
        let t = ticks(1e15, 1e15 + 0.25, 6);
        assert!(!t.is_empty() && t.len() <= 26, "{}", t.len());
        let t = ticks(1e300, f64::MAX, 6);
        assert!(t.len() <= 26);
    }
}
