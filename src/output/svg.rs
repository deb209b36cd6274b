//! Plots as self-contained SVG (text in the viewer's sans-serif font; no font files or system
//! libraries needed): Campbell diagram, stability map, mode shape, critical speed map, model
//! geometry, fits and studies, in the model's units. [`crate::io::write`] writes them safely.

use std::fmt::Write as _;

use crate::analysis::campbell::Campbell;
use crate::analysis::critical_map::CriticalMap;
use crate::analysis::modes::{Mode, Whirl};
use crate::model::{ConnectionKind, Model};
use crate::units::Quantity;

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

/// Campbell diagram: tracked damped frequencies (cpm) versus speed, forward solid blue,
/// backward dashed red, the 1X line, critical speeds circled, unstable points marked.
pub fn campbell_svg(c: &Campbell, title: &str) -> String {
    let s = &c.speeds_rpm;
    let xmax = s[s.len() - 1];
    let fmax = max_of(c.modes.iter().flat_map(|m| m.frequency_cpm.iter()));
    let ymax = (fmax * 1.05).max(xmax * 0.2);
    let mut ch = Chart::new(title, "rotor speed (rpm)", "damped natural frequency (cpm)", (s[0], xmax), (0.0, ymax), false);
    for m in &c.modes {
        for k in 1..s.len() {
            let w = m.whirl[k];
            let pts = ch.clip(&[(s[k - 1], m.frequency_cpm[k - 1]), (s[k], m.frequency_cpm[k])]);
            let dash = if w == Whirl::Backward { Some("7,4") } else { None };
            ch.svg.polyline(&pts, whirl_color(w), 2.0, dash);
        }
        for (k, &sk) in s.iter().enumerate() {
            if !m.stable[k] && m.frequency_cpm[k] <= ymax {
                let (x, y) = (ch.px(sk), ch.py(m.frequency_cpm[k]));
                ch.svg.line(x - 3.0, y - 3.0, x + 3.0, y + 3.0, "black", 1.2, None);
                ch.svg.line(x - 3.0, y + 3.0, x + 3.0, y - 3.0, "black", 1.2, None);
            }
        }
    }
    let top = xmax.min(ymax);
    let p = ch.clip(&[(s[0], s[0]), (top, top)]);
    ch.svg.polyline(&p, "black", 1.2, Some("3,3"));
    ch.svg.text(ch.px(top) - 4.0, ch.py(top) + 14.0, "1X", 12.0, "end", "black");
    for cs in &c.critical_speeds {
        if cs.whirl == Whirl::Forward {
            let (x, y) = (ch.px(cs.speed_rpm), ch.py(cs.speed_rpm));
            ch.svg.circle(x, y, 6.0, "none", "black");
            ch.svg.text(x + 8.0, y - 8.0, &format!("{:.0} rpm", cs.speed_rpm), 11.0, "start", "black");
        }
    }
    ch.legend(&[("forward", FWD, None), ("backward", BWD, Some("7,4")), ("1X", "black", Some("3,3")), ("× unstable", "black", None)]);
    ch.finish()
}

/// Stability map: logarithmic decrement of every tracked mode versus speed, the zero line and
/// the threshold speed.
pub fn stability_svg(c: &Campbell, threshold: Option<f64>, title: &str) -> String {
    let s = &c.speeds_rpm;
    let vals: Vec<f64> = c.modes.iter().flat_map(|m| m.log_dec.iter().cloned()).filter(|v| v.is_finite()).collect();
    let ymin = vals.iter().cloned().fold(0.0f64, f64::min);
    let ymax0 = vals.iter().cloned().fold(0.0f64, f64::max);
    // keep the interesting band: heavily damped modes would flatten everything else
    let ymax = ymax0.clamp(0.05, 2.0);
    let ymin = ymin.max(-2.0).min(-0.05 * ymax);
    let pad = 0.05 * (ymax - ymin);
    let mut ch = Chart::new(title, "rotor speed (rpm)", "logarithmic decrement", (s[0], s[s.len() - 1]), (ymin - pad, ymax + pad), false);
    let palette = ["#1f5fb4", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00", "#00838f", "#5d4037", "#ad1457", "#9e9d24", "#455a64"];
    for (i, m) in c.modes.iter().enumerate() {
        let pts: Vec<(f64, f64)> = s.iter().zip(&m.log_dec).map(|(a, b)| (*a, *b)).collect();
        let col = palette[i % palette.len()];
        ch.svg.polyline(&ch.clip(&pts), col, 1.8, None);
        let last = pts[pts.len() - 1];
        if last.1 <= ymax + pad && last.1 >= ymin - pad {
            ch.svg.text(ch.px(last.0) - 4.0, ch.py(last.1) - 4.0, &format!("{}", m.index), 11.0, "end", col);
        }
    }
    let z = ch.py(0.0);
    let (l, r) = (ch.px(s[0]), ch.px(s[s.len() - 1]));
    ch.svg.line(l, z, r, z, "black", 1.5, None);
    if let Some(t) = threshold {
        let x = ch.px(t);
        ch.svg.line(x, ch.py(ymin - pad), x, ch.py(ymax + pad), "black", 1.5, Some("6,4"));
        ch.svg.text(x + 6.0, ch.py(ymax + pad) + 16.0, &format!("threshold {t:.0} rpm"), 12.0, "start", "black");
    }
    ch.svg.text(l + 6.0, z + 14.0, "δ < 0: unstable", 11.0, "start", "#555");
    ch.finish()
}

/// Mode shape: real and imaginary parts of x and y translations along the rotor, each shaft
/// drawn separately, stations marked.
pub fn mode_shape_svg(model: &Model, mode: &Mode, speed_rpm: f64) -> String {
    let lu = model.units.label(Quantity::Length);
    let lf = model.units.to_si(Quantity::Length);
    let zs: Vec<f64> = mode.shape.iter().map(|s| s.z / lf).collect();
    let (z0, z1) = (zs.iter().cloned().fold(f64::INFINITY, f64::min), zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
    let title = format!(
        "mode at {speed_rpm:.0} rpm: {:.1} cpm ({:.2} Hz), ζ = {:.4}, log dec = {:.4}, {}",
        mode.frequency_cpm,
        mode.frequency_hz,
        mode.damping_ratio,
        mode.log_dec,
        mode.whirl.as_str()
    );
    let mut ch = Chart::new(&title, &format!("axial position ({lu})"), "relative displacement", (z0, z1.max(z0 + 1e-9)), (-1.1, 1.1), false);
    let colors = ["#1f5fb4", "#2e7d32", "#ef6c00", "#6a1b9a", "#00838f"];
    for (k, sh) in model.shafts.iter().enumerate() {
        let st: Vec<&crate::analysis::modes::StationShape> = mode.shape.iter().filter(|s| s.station >= sh.stations.0 && s.station <= sh.stations.1).collect();
        let col = colors[k % colors.len()];
        let curve = |f: &dyn Fn(&crate::analysis::modes::StationShape) -> f64| -> Vec<(f64, f64)> { st.iter().map(|s| (s.z / lf, f(s))).collect() };
        ch.svg.polyline(&ch.clip(&curve(&|s| s.x[0])), col, 2.2, None);
        ch.svg.polyline(&ch.clip(&curve(&|s| s.x[1])), col, 1.2, Some("9,3,2,3"));
        ch.svg.polyline(&ch.clip(&curve(&|s| s.y[0])), col, 1.6, Some("7,4"));
        ch.svg.polyline(&ch.clip(&curve(&|s| s.y[1])), col, 1.2, Some("2,3"));
        for s in &st {
            ch.svg.circle(ch.px(s.z / lf), ch.py(s.x[0]), 2.5, col, col);
        }
        if let Some(last) = st.last() {
            ch.svg.text(ch.px(last.z / lf) + 3.0, ch.py(last.x[0]) - 6.0, &sh.name, 11.0, "start", col);
        }
    }
    ch.legend(&[("Re x", "#333", None), ("Im x", "#333", Some("9,3,2,3")), ("Re y", "#333", Some("7,4")), ("Im y", "#333", Some("2,3"))]);
    ch.finish()
}

/// Critical speed map: forward synchronous critical speeds versus bearing stiffness (log x).
pub fn critical_map_svg(cm: &CriticalMap, u: crate::units::UnitSystem) -> String {
    let ks: Vec<f64> = cm.stiffness.iter().map(|k| u.from_si(Quantity::Stiffness, *k)).collect();
    let (kmin, kmax) = (ks[0], ks[ks.len() - 1]);
    let nmodes = cm.forward_rpm.iter().map(|v| v.len()).max().unwrap_or(0);
    let ymax = max_of(cm.forward_rpm.iter().flatten().flatten()) * 1.05;
    let mut ch = Chart::new(
        &format!("undamped critical speed map (bearings: {})", cm.bearings.join(", ")),
        &format!("bearing stiffness ({})", u.label(Quantity::Stiffness)),
        "critical speed (rpm)",
        (kmin, kmax),
        (0.0, ymax.max(1.0)),
        true,
    );
    for m in 0..nmodes {
        let pts: Vec<(f64, f64)> = ks.iter().zip(&cm.forward_rpm).filter_map(|(k, v)| v.get(m).copied().flatten().map(|f| (*k, f))).collect();
        ch.svg.polyline(&ch.clip(&pts), FWD, 2.0, None);
        if let Some(p) = pts.last() {
            ch.svg.text(ch.px(p.0) - 4.0, ch.py(p.1) - 5.0, &format!("{}", m + 1), 11.0, "end", FWD);
        }
    }
    // the bearings' own kxx (solid) and kyy (dashed) versus speed: where they cross a line, the
    // rotor runs at that critical speed
    let colors = ["#2e7d32", "#ef6c00", "#6a1b9a", "#00838f"];
    let mut legend: Vec<(String, &str, Option<&str>)> = vec![("forward criticals".into(), FWD, None)];
    for (b, curve) in cm.bearing_curves.iter().enumerate() {
        let col = colors[b % colors.len()];
        for (vals, dash) in [(&curve.kxx, None), (&curve.kyy, Some("6,4"))] {
            let pts: Vec<(f64, f64)> =
                vals.iter().zip(&curve.speeds_rpm).filter(|(k, _)| **k > 0.0).map(|(k, r)| (u.from_si(Quantity::Stiffness, *k), *r)).collect();
            let inside: Vec<(f64, f64)> = pts.into_iter().filter(|p| p.0 >= kmin && p.0 <= kmax).collect();
            ch.svg.polyline(&ch.clip(&inside), col, 1.4, dash);
        }
        legend.push((format!("{} kxx / kyy", curve.name), col, None));
    }
    let items: Vec<(&str, &str, Option<&str>)> = legend.iter().map(|(a, b, c)| (a.as_str(), *b, *c)).collect();
    ch.legend(&items);
    ch.finish()
}

/// Geometry of the model: each shaft's outline (rotating shafts above, non-rotating ones drawn
/// below them), disks, bearings and supports (springs), interfaces and connections, ties, and
/// station numbers, like the dissertation's Fig. 47–49.
pub fn geometry_svg(model: &Model) -> String {
    let lu_si = model.units.to_si(Quantity::Length);
    let lu = model.units.label(Quantity::Length);
    let z0 = model.nodes.iter().map(|n| n.z).fold(f64::INFINITY, f64::min) / lu_si;
    let z1 = model.nodes.iter().map(|n| n.z).fold(f64::NEG_INFINITY, f64::max) / lu_si;
    let (w, h) = (1000.0, 620.0);
    let mut svg = Svg::new(w, h);
    svg.text(w / 2.0, 26.0, if model.title.is_empty() { "model geometry" } else { &model.title }, 16.0, "middle", "black");
    let (left, right) = (80.0, w - 40.0);
    let sx = (right - left) / (z1 - z0).max(1e-12);
    // vertical scale: the largest diameter of the rotating parts spans 150 px; non-rotating
    // shafts (foundations, casings) are schematic and drawn at most 60 px thick
    let rotating_el = |e: &&crate::model::Element| model.shafts[e.shaft].spin_ratio != 0.0;
    let dmax = model
        .elements
        .iter()
        .filter(rotating_el)
        .map(|e| e.layer_od.max(e.od.0).max(e.od.1))
        .chain(model.disks.iter().filter_map(|d| d.od))
        .fold(0.0, f64::max)
        / lu_si;
    let sy = 150.0 / dmax.max(1e-12);
    let rotating_axis = 210.0;
    let fixed_axis = 470.0;
    let axis_of = |shaft: usize| if model.shafts[shaft].spin_ratio != 0.0 { rotating_axis } else { fixed_axis };
    let zpx = |z: f64| left + (z / lu_si - z0) * sx;
    let colors = ["#9ab7d9", "#e3b778", "#a5d6a7", "#ce93d8", "#80cbc4"];
    for (k, sh) in model.shafts.iter().enumerate() {
        let ax = if sh.spin_ratio != 0.0 { rotating_axis } else { fixed_axis };
        svg.line(left - 10.0, ax, right + 10.0, ax, "#999", 0.8, Some("12,3,2,3"));
        let col = colors[k % colors.len()];
        let cap = if sh.spin_ratio != 0.0 { f64::INFINITY } else { 30.0 };
        for e in model.elements.iter().filter(|e| e.shaft == k) {
            let (xa, xb) = (zpx(model.nodes[e.left].z), zpx(model.nodes[e.right].z));
            let (ra, rb) = ((e.od.0 / lu_si / 2.0 * sy).min(cap), (e.od.1 / lu_si / 2.0 * sy).min(cap));
            let pts = [(xa, ax - ra), (xb, ax - rb), (xb, ax + rb), (xa, ax + ra), (xa, ax - ra)];
            svg.polyline(&pts, "#333", 1.0, None);
            let _ = writeln!(
                svg.body,
                "<polygon points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{col}\" fill-opacity=\"0.55\"/>",
                xa,
                ax - ra,
                xb,
                ax - rb,
                xb,
                ax + rb,
                xa,
                ax + ra
            );
            if e.layer_od > e.od.0.max(e.od.1) {
                let r = e.layer_od / lu_si / 2.0 * sy;
                svg.rect(xa, ax - r, xb - xa, 2.0 * r, "none", "#555", 0.0);
            }
        }
        let same_axis_before = model.shafts[..k].iter().filter(|o| (o.spin_ratio != 0.0) == (sh.spin_ratio != 0.0)).count();
        svg.text(left - 8.0, ax - 4.0 + 13.0 * same_axis_before as f64, &sh.name, 11.0, "end", "#333");
    }
    for d in &model.disks {
        let n = model.node_of_station(d.station);
        let ax = axis_of(model.nodes[n].shaft);
        let x = zpx(model.nodes[n].z);
        let r = d.od.map(|o| o / lu_si / 2.0 * sy).unwrap_or(40.0);
        let hw = d.width.map(|wd| wd / lu_si / 2.0 * sx).unwrap_or(3.0);
        svg.rect(x - hw, ax - r, 2.0 * hw, 2.0 * r, "#555", "black", 0.6);
    }
    // station numbers
    for (s0, &n) in model.station_node.iter().enumerate() {
        let node = &model.nodes[n];
        let ax = axis_of(node.shaft);
        let x = zpx(node.z);
        let below = if model.shafts[node.shaft].spin_ratio != 0.0 { -1.0 } else { 1.0 };
        let stack = (node.shaft % 2) as f64 * 12.0;
        let y = ax + below * (95.0 + stack);
        svg.line(x, ax - 3.0, x, ax + 3.0, "black", 1.0, None);
        svg.text(x, y, &format!("{}", s0 + 1), 10.0, "middle", "#222");
    }
    // connections
    let spring = |svg: &mut Svg, x: f64, ya: f64, yb: f64, col: &str| {
        let n = 8;
        let mut pts = vec![(x, ya)];
        for k in 1..n {
            let t = k as f64 / n as f64;
            pts.push((x + if k % 2 == 0 { -5.0 } else { 5.0 }, ya + t * (yb - ya)));
        }
        pts.push((x, yb));
        svg.polyline(&pts, col, 1.4, None);
    };
    for c in &model.connections {
        let ni = model.node_of_station(c.i);
        let (xi, ai) = (zpx(model.nodes[ni].z), axis_of(model.nodes[ni].shaft));
        let col = match c.kind {
            ConnectionKind::Bearing => "#c62828",
            ConnectionKind::Support => "#2e7d32",
            ConnectionKind::Interface => "#6a1b9a",
            ConnectionKind::Connection => "#ef6c00",
        };
        if c.j == 0 {
            let yb = ai + 75.0;
            spring(&mut svg, xi, ai, yb, col);
            svg.line(xi - 9.0, yb, xi + 9.0, yb, "black", 1.5, None);
            for k in 0..4 {
                let xx = xi - 9.0 + 6.0 * k as f64;
                svg.line(xx, yb, xx - 4.0, yb + 5.0, "black", 1.0, None);
            }
        } else {
            let nj = model.node_of_station(c.j);
            let (xj, aj) = (zpx(model.nodes[nj].z), axis_of(model.nodes[nj].shaft));
            if (ai - aj).abs() > 1.0 {
                spring(&mut svg, xi, ai, aj, col);
            } else {
                svg.circle(xi, ai, 5.0, col, "black");
                svg.circle(xj, aj, 5.0, "none", col);
            }
        }
        svg.text(xi + 7.0, ai + if c.j == 0 { 55.0 } else { -12.0 }, &c.name, 10.0, "start", col);
    }
    for t in &model.ties {
        let ni = model.node_of_station(t.i);
        let (xi, ai) = (zpx(model.nodes[ni].z), axis_of(model.nodes[ni].shaft));
        svg.rect(xi - 3.5, ai - 3.5, 7.0, 7.0, "black", "black", 1.0);
    }
    // legend and scale
    let ly = h - 28.0;
    let items = [("bearing", "#c62828"), ("support", "#2e7d32"), ("interface", "#6a1b9a"), ("4×4 connection", "#ef6c00"), ("■ rigid tie", "black")];
    let mut x = left;
    for (lab, col) in items {
        svg.line(x, ly - 4.0, x + 20.0, ly - 4.0, col, 2.5, None);
        svg.text(x + 24.0, ly, lab, 12.0, "start", "black");
        x += 40.0 + 7.5 * lab.len() as f64;
    }
    svg.text(right, ly, &format!("axial {z0:.3}–{z1:.3} {lu}; diameters exaggerated ×{:.1}", sy / sx), 11.0, "end", "#444");
    svg.finish()
}

/// A fit report (SI) with its lengths, stresses and moments in the unit system `u`, for plots.
fn in_units(r: &crate::fit::FitReport, u: crate::units::UnitSystem) -> crate::fit::FitReport {
    let (l, p, m) = (u.to_si(Quantity::Length), u.to_si(Quantity::Stress), u.to_si(Quantity::MomentStiffness));
    let sl = |v: &[f64], f: f64| v.iter().map(|x| x / f).collect::<Vec<f64>>();
    let mut o = r.clone();
    for f in o.interfaces.iter_mut() {
        (f.radius, f.interference, f.interference_diametral, f.pressure) = (f.radius / l, f.interference / l, f.interference_diametral / l, f.pressure / p);
        f.friction_moment_capacity = f.friction_moment_capacity.map(|x| x / m);
    }
    for g in o.rings.iter_mut() {
        (g.inner_radius, g.outer_radius) = (g.inner_radius / l, g.outer_radius / l);
        g.yield_interference = g.yield_interference.iter().map(|d| d.map(|d| d / l)).collect();
    }
    for s in o.at_speed.iter_mut() {
        (s.pressure, s.fit, s.fit_diametral, s.assembled_radius) = (sl(&s.pressure, p), sl(&s.fit, l), sl(&s.fit_diametral, l), sl(&s.assembled_radius, l));
        s.friction_moment_capacity = s.friction_moment_capacity.iter().map(|x| x.map(|x| x / m)).collect();
        s.rings.iter_mut().for_each(|g| g.von_mises_max_at_radius /= l);
    }
    for g in o.stress_distribution.rings.iter_mut() {
        (g.radius, g.sigma_r, g.sigma_t, g.von_mises) = (sl(&g.radius, l), sl(&g.sigma_r, p), sl(&g.sigma_t, p), sl(&g.von_mises, p));
    }
    o
}

/// Pressure (left) and fit at speed (right) of every interface versus speed (Jafri 2007, Fig. A5, A8).
pub fn fit_svg(r: &crate::fit::FitReport, u: crate::units::UnitSystem, title: &str) -> String {
    let r = &in_units(r, u);
    let sp = &r.speeds_rpm;
    let n = r.interfaces.len();
    let (x0, x1) = (sp[0], sp[sp.len() - 1].max(sp[0] + 1.0));
    let pmax = max_of(r.at_speed.iter().flat_map(|s| s.pressure.iter())).max(1e-12) * 1.05;
    let fmin = r.at_speed.iter().flat_map(|s| s.fit.iter()).cloned().fold(0.0f64, f64::min);
    let fmax = max_of(r.at_speed.iter().flat_map(|s| s.fit.iter())).max(1e-12) * 1.05;
    let mut a = Chart::new(
        &format!("{title}: contact pressure"),
        "speed (rpm)",
        &format!("interface pressure ({})", u.label(Quantity::Stress)),
        (x0, x1),
        (0.0, pmax),
        false,
    );
    let mut b = Chart::new(
        &format!("{title}: fit at speed (eq. A38)"),
        "speed (rpm)",
        &format!("radial fit ({})", u.label(Quantity::Length)),
        (x0, x1),
        (fmin.min(0.0) * 1.05, fmax),
        false,
    );
    let palette = ["#1f5fb4", "#c62828", "#2e7d32", "#6a1b9a"];
    for k in 0..n {
        let col = palette[k % palette.len()];
        let pp: Vec<(f64, f64)> = r.at_speed.iter().map(|s| (s.speed_rpm, s.pressure[k])).collect();
        let fp: Vec<(f64, f64)> = r.at_speed.iter().map(|s| (s.speed_rpm, s.fit[k])).collect();
        a.svg.polyline(&a.clip(&pp), col, 2.0, None);
        b.svg.polyline(&b.clip(&fp), col, 2.0, None);
        if let Some(c) = r.interfaces[k].contact_loss_rpm.filter(|c| *c >= x0 && *c <= x1) {
            {
                let x = a.px(c);
                a.svg.circle(x, a.py(0.0), 5.0, "none", col);
                a.svg.text(x, a.py(0.0) - 9.0, &format!("contact lost {c:.0} rpm"), 11.0, "middle", col);
            }
        }
        if let Some(last) = fp.last() {
            b.svg.text(b.px(last.0) - 4.0, b.py(last.1) - 6.0, &format!("interface {}", k + 1), 11.0, "end", col);
        }
    }
    let z = b.py(0.0);
    let (l, rr) = (b.px(x0), b.px(x1));
    b.svg.line(l, z, rr, z, "black", 1.2, None);
    side_by_side(a, b)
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

fn speed_text(s: &crate::analysis::simulate::Simulation) -> String {
    if s.end_speed_rpm == s.speed_rpm { format!("{:.0} rpm", s.speed_rpm) } else { format!("{:.0} → {:.0} rpm", s.speed_rpm, s.end_speed_rpm) }
}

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

/// Time traces of several signals on one chart.
fn trace_chart(title: &str, yl: &str, time: &[f64], traces: &[(String, Vec<f64>)]) -> Chart {
    let t1 = time.last().copied().unwrap_or(1.0).max(1e-12);
    let amax = traces.iter().flat_map(|(_, v)| v.iter().map(|x| x.abs())).fold(0.0f64, f64::max) * 1.1;
    let amax = if amax > 1e-290 { amax } else { 1.0 };
    let mut c = Chart::new(title, "time (s)", yl, (0.0, t1), (-amax, amax), false);
    for (k, (name, v)) in traces.iter().enumerate() {
        let col = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = time.iter().zip(v).map(|(t, x)| (*t, *x)).collect();
        c.svg.polyline(&c.clip(&decimate(&pts, 4000)), col, 1.0, None);
        c.svg.text(c.px(t1) - 8.0, c.py(amax) + 18.0 + 16.0 * k as f64, name, 12.0, "end", col);
    }
    c
}

/// At most about `max` points of a dense polyline, keeping each bucket's extremes so that an
/// envelope survives.
fn decimate(pts: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if pts.len() <= max {
        return pts.to_vec();
    }
    let bucket = pts.len().div_ceil(max / 2);
    pts.chunks(bucket)
        .flat_map(|c| {
            let lo = c.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or(c[0]);
            let hi = c.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or(c[0]);
            if lo.0 <= hi.0 { [lo, hi] } else { [hi, lo] }
        })
        .collect()
}

/// A simulation: the relative tilt across each interface versus time and its orbit over the
/// last quarter of the run (with the steady whirl's amplitude as a circle), then the probes'
/// x versus time and their orbits, displacements in µm or mils.
pub fn simulation_svg(s: &crate::analysis::simulate::Simulation, u: crate::units::UnitSystem, title: &str) -> String {
    let (vu, vf) = u.vibration();
    let n = s.time.len();
    let from = 3 * n / 4;
    let mut charts = Vec::new();
    if !s.interface_tilt.is_empty() {
        let traces: Vec<(String, Vec<f64>)> = s.interface_tilt.iter().map(|(name, tr)| (name.clone(), tr.iter().map(|x| x[0]).collect())).collect();
        charts.push(trace_chart(&format!("{title}: relative tilt θx across the interfaces, {}", speed_text(s)), "relative tilt θx (rad)", &s.time, &traces));
        let orbits: Vec<(String, Vec<(f64, f64)>)> =
            s.interface_tilt.iter().map(|(name, tr)| (name.clone(), tr[from.min(tr.len())..].iter().map(|x| (x[0], x[1])).collect())).collect();
        let mut b = orbit_chart("orbit of the relative tilt, last quarter of the run", "θx (rad)", "θy (rad)", &orbits);
        if let Some(c) = &s.limit_cycle {
            for f in &c.interfaces {
                let r = f.tilt_amplitude;
                let circle: Vec<(f64, f64)> = (0..=96).map(|k| std::f64::consts::TAU * k as f64 / 96.0).map(|p| (r * p.cos(), r * p.sin())).collect();
                b.svg.polyline(&b.clip(&circle), "black", 1.0, Some("5,4"));
            }
            b.svg.text(b.px(b.x.1) - 8.0, b.py(b.y.0) - 10.0, &format!("steady whirl {:.2} Hz", c.frequency_hz), 12.0, "end", "black");
        }
        charts.push(b);
    }
    if !s.probes.is_empty() {
        let traces: Vec<(String, Vec<f64>)> = s.probes.iter().map(|p| (format!("station {} x", p.station), p.x.iter().map(|x| x / vf).collect())).collect();
        charts.push(trace_chart(&format!("{title}: probes, {}", speed_text(s)), &format!("x ({vu}, 0-peak)"), &s.time, &traces));
        let orbits: Vec<(String, Vec<(f64, f64)>)> = s
            .probes
            .iter()
            .map(|p| (format!("station {}", p.station), (from.min(p.x.len())..p.x.len()).map(|k| (p.x[k] / vf, p.y[k] / vf)).collect()))
            .collect();
        charts.push(orbit_chart("orbits of the probes, last quarter of the run", &format!("x ({vu})"), &format!("y ({vu})"), &orbits));
    }
    grid(charts, 2)
}

/// The spectra of the last half of the run: each probe's x (µm or mils, 0-peak) and each
/// interface's relative tilt θx (rad), with the running speed (1X) marked.
pub fn spectrum_svg(s: &crate::analysis::simulate::Simulation, u: crate::units::UnitSystem, title: &str) -> String {
    use crate::analysis::spectrum::amplitude_spectrum;
    let (vu, vf) = u.vibration();
    let half = s.time.len() / 2;
    let mut charts = Vec::new();
    type Signals = Vec<(String, Vec<f64>)>;
    let sets: [(String, String, Signals); 2] = [
        (
            format!("{title}: spectrum of the probes, last half, {}", speed_text(s)),
            format!("x amplitude ({vu}, 0-peak)"),
            s.probes.iter().map(|p| (format!("station {}", p.station), p.x[half..].iter().map(|x| x / vf).collect())).collect(),
        ),
        (
            "spectrum of the relative tilt θx across the interfaces, last half".into(),
            "amplitude (rad)".into(),
            s.interface_tilt.iter().map(|(name, tr)| (name.clone(), tr[half..].iter().map(|x| x[0]).collect())).collect(),
        ),
    ];
    for (ct, yl, signals) in sets {
        let spectra: Vec<(String, crate::analysis::spectrum::Spectrum)> =
            signals.into_iter().filter_map(|(name, x)| amplitude_spectrum(&x, s.sample_interval).map(|sp| (name, sp))).collect();
        let Some((_, first)) = spectra.first() else { continue };
        let fspin = 0.5 * (s.speed_rpm + s.end_speed_rpm) / 60.0;
        let fmax = (3.0 * fspin)
            .max(spectra.iter().filter_map(|(_, sp)| sp.peak(0.5).map(|p| 1.5 * p.0)).fold(0.0, f64::max))
            .min(*first.frequency_hz.last().unwrap_or(&1.0))
            .max(1e-9);
        let amax = spectra.iter().flat_map(|(_, sp)| sp.amplitude.iter()).fold(0.0f64, |a, &b| a.max(b)).max(1e-300) * 1.1;
        let mut c = Chart::new(&ct, "frequency (Hz)", &yl, (0.0, fmax), (0.0, amax), false);
        for (k, (name, sp)) in spectra.iter().enumerate() {
            let col = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = sp.frequency_hz.iter().zip(&sp.amplitude).filter(|(f, _)| **f <= fmax).map(|(f, a)| (*f, *a)).collect();
            c.svg.polyline(&c.clip(&pts), col, 1.2, None);
            c.svg.text(c.px(fmax) - 8.0, c.py(amax) + 18.0 + 16.0 * k as f64, name, 12.0, "end", col);
        }
        if fspin > 0.0 && fspin < fmax {
            let x = c.px(fspin);
            c.svg.line(x, c.top, x, c.bottom, "#555", 1.0, Some("6,4"));
            c.svg.text(x + 4.0, c.top + 14.0, "1X", 12.0, "start", "#555");
        }
        charts.push(c);
    }
    grid(charts, 2)
}

/// A waterfall (cascade) of the first probe's x over a run-up or coast-down: the spectrum of
/// each segment drawn above its mean speed, with the 1X and 2X lines; frequencies in cpm.
pub fn waterfall_svg(s: &crate::analysis::simulate::Simulation, u: crate::units::UnitSystem, title: &str) -> String {
    use crate::analysis::spectrum::waterfall;
    let (vu, vf) = u.vibration();
    let Some(p) = s.probes.first() else {
        return Chart::new(&format!("{title}: no probe to draw"), "frequency (cpm)", "speed (rpm)", (0.0, 1.0), (0.0, 1.0), false).finish();
    };
    let x: Vec<f64> = p.x.iter().map(|v| v / vf).collect();
    let lines = waterfall(&x, &s.speed, s.sample_interval, 40);
    let (r0, r1) = (s.speed_rpm.min(s.end_speed_rpm), s.speed_rpm.max(s.end_speed_rpm));
    let span = (r1 - r0).max(1.0);
    let fmax = (2.5 * r1).max(1.0);
    let amax = lines.iter().flat_map(|l| l.spectrum.amplitude.iter()).fold(0.0f64, |a, &b| a.max(b)).max(1e-300);
    // the largest peak rises over four line spacings
    let spacing = span / lines.len().max(1) as f64;
    let scale = 4.0 * spacing / amax;
    let mut c = Chart::new(
        &format!("waterfall of station {} x, {}", p.station, speed_text(s)),
        "frequency (cpm)",
        "speed (rpm); spectrum amplitude above each line",
        (0.0, fmax),
        (r0 - spacing, r1 + 5.0 * spacing),
        false,
    );
    for (k, rpm) in [(1.0, "1X"), (2.0, "2X")] {
        let top = (r1 + 5.0 * spacing).min(fmax / k);
        let pts = [(k * (r0 - spacing).max(0.0), (r0 - spacing).max(0.0)), (k * top, top)];
        c.svg.polyline(&c.clip(&pts), "#888", 1.0, Some("6,4"));
        if k * r1 < fmax {
            c.svg.text(c.px(k * r1) + 4.0, c.py(r1) - 4.0, rpm, 12.0, "start", "#555");
        }
    }
    c.svg.text(c.px(0.0) + 8.0, c.py(r1 + 5.0 * spacing) + 18.0, &format!("{title}; largest peak {amax:.3} {vu} 0-pk"), 12.0, "start", "black");
    for l in &lines {
        let pts: Vec<(f64, f64)> =
            l.spectrum.frequency_hz.iter().zip(&l.spectrum.amplitude).map(|(f, a)| (60.0 * f, l.speed_rpm + scale * a)).filter(|(f, _)| *f <= fmax).collect();
        c.svg.polyline(&c.clip(&pts), FWD, 1.0, None);
    }
    c.finish()
}

/// Bode plot of an unbalance response: each probe's semi-major axis (µm or mils, 0-peak) and
/// the phase of its x versus speed, the peaks marked with their amplification factors.
pub fn bode_svg(r: &crate::analysis::response::Response, u: crate::units::UnitSystem, title: &str) -> String {
    let (vu, vf) = u.vibration();
    let (lo, hi) = (r.speeds_rpm.first().copied().unwrap_or(0.0), r.speeds_rpm.last().copied().unwrap_or(1.0));
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let amax = r.probes.iter().flat_map(|p| p.major_axis.iter()).fold(0.0f64, |a, &b| a.max(b)) / vf * 1.1;
    let amax = if amax > 0.0 { amax } else { 1.0 };
    let mut a =
        Chart::new(&format!("{title}: unbalance response"), "speed (rpm)", &format!("orbit semi-major axis ({vu}, 0-peak)"), (lo, hi), (0.0, amax), false);
    let mut b = Chart::new("phase of x (degrees, leading the unbalance)", "speed (rpm)", "phase (deg)", (lo, hi), (-180.0, 180.0), false);
    for (k, p) in r.probes.iter().enumerate() {
        let col = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = r.speeds_rpm.iter().zip(&p.major_axis).map(|(s, v)| (*s, v / vf)).collect();
        a.svg.polyline(&a.clip(&pts), col, 1.6, None);
        a.svg.text(a.px(hi) - 8.0, a.py(amax) + 18.0 + 16.0 * k as f64, &format!("station {}", p.station), 12.0, "end", col);
        // phase, broken where it wraps
        let mut seg: Vec<(f64, f64)> = Vec::new();
        for (s, ph) in r.speeds_rpm.iter().zip(&p.x_phase_deg) {
            if let Some(&(_, last)) = seg.last()
                && (ph - last).abs() > 180.0
            {
                b.svg.polyline(&b.clip(&seg), col, 1.4, None);
                seg.clear();
            }
            seg.push((*s, *ph));
        }
        b.svg.polyline(&b.clip(&seg), col, 1.4, None);
    }
    for pk in &r.peaks {
        if let Some(af) = pk.amplification_factor {
            let (x, y) = (a.px(pk.speed_rpm), a.py(pk.major_axis / vf));
            a.svg.circle(x, y, 4.0, "none", "black");
            a.svg.text(x + 6.0, y - 6.0, &format!("{:.0} rpm, AF {af:.1}", pk.speed_rpm), 11.0, "start", "black");
        }
    }
    grid(vec![a, b], 1)
}

/// Polar plot of each probe's x response (the tip of `Q_x` in the complex plane, µm or mils)
/// over the speeds, the lowest speed marked.
pub fn polar_svg(r: &crate::analysis::response::Response, u: crate::units::UnitSystem, title: &str) -> String {
    let (vu, vf) = u.vibration();
    let traces: Vec<(String, Vec<(f64, f64)>)> = r
        .probes
        .iter()
        .map(|p| {
            let pts = p.x_amplitude.iter().zip(&p.x_phase_deg).map(|(a, ph)| (a / vf * ph.to_radians().cos(), a / vf * ph.to_radians().sin())).collect();
            (format!("station {} x", p.station), pts)
        })
        .collect();
    let mut c = orbit_chart(
        &format!("{title}: polar plot of x ({:.0} to {:.0} rpm)", r.speeds_rpm.first().unwrap_or(&0.0), r.speeds_rpm.last().unwrap_or(&0.0)),
        &format!("in phase ({vu})"),
        &format!("leading by 90° ({vu})"),
        &traces,
    );
    for (k, (_, pts)) in traces.iter().enumerate() {
        if let Some(&(x, y)) = pts.first() {
            c.svg.circle(c.px(x), c.py(y), 3.0, PALETTE[k % PALETTE.len()], "black");
        }
    }
    c.finish()
}

/// The probes' orbits at chosen speeds of a response (indices `ks` into its speeds), in µm or
/// mils, each speed one colour, the probe's station labelled; a dot marks where the orbit is at
/// the unbalance's reference angle (t = 0).
pub fn response_orbits_svg(r: &crate::analysis::response::Response, u: crate::units::UnitSystem, ks: &[usize], title: &str) -> String {
    let (vu, vf) = u.vibration();
    let mut traces = Vec::new();
    let mut starts = Vec::new();
    for &k in ks {
        for p in &r.probes {
            let q = r.shapes[k][p.station - 1];
            let pts: Vec<(f64, f64)> = (0..=96)
                .map(|j| std::f64::consts::TAU * j as f64 / 96.0)
                .map(|t| ((q[0] * t.cos() - q[1] * t.sin()) / vf, (q[2] * t.cos() - q[3] * t.sin()) / vf))
                .collect();
            starts.push(pts[0]);
            traces.push((format!("station {} at {:.0} rpm", p.station, r.speeds_rpm[k]), pts));
        }
    }
    let mut c = orbit_chart(&format!("{title}: orbits"), &format!("x ({vu})"), &format!("y ({vu})"), &traces);
    for (i, (x, y)) in starts.iter().enumerate() {
        c.svg.circle(c.px(*x), c.py(*y), 3.0, PALETTE[i % PALETTE.len()], "black");
    }
    c.finish()
}

/// The rotor's deflected shape at one speed of a response: the orbit's semi-major axis at every
/// station of each shaft along the rotor (µm or mils, 0-peak).
pub fn deflected_shape_svg(model: &Model, r: &crate::analysis::response::Response, k: usize, title: &str) -> String {
    let (vu, vf) = model.units.vibration();
    let lf = model.units.to_si(Quantity::Length);
    let shape = &r.shapes[k];
    let major: Vec<f64> = shape.iter().map(|q| crate::analysis::modes::Orbit::of([q[0], q[1]], [q[2], q[3]])).map(|o| (o.forward + o.backward) / vf).collect();
    let zs: Vec<f64> = (1..=model.n_stations()).map(|s| model.station_z(s) / lf).collect();
    let (z0, z1) = zs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, &z| (a.0.min(z), a.1.max(z)));
    let z1 = if z1 > z0 { z1 } else { z0 + 1.0 };
    let amax = major.iter().cloned().fold(0.0, f64::max) * 1.1;
    let amax = if amax > 0.0 { amax } else { 1.0 };
    let mut c = Chart::new(
        &format!("{title}: deflected shape at {:.0} rpm", r.speeds_rpm[k]),
        &format!("axial position ({})", model.units.label(Quantity::Length)),
        &format!("orbit semi-major axis ({vu}, 0-peak)"),
        (z0, z1),
        (0.0, amax),
        false,
    );
    for (si, _) in model.shafts.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (1..=model.n_stations()).filter(|&s| model.shaft_of_station(s) == si).map(|s| (zs[s - 1], major[s - 1])).collect();
        let col = PALETTE[si % PALETTE.len()];
        c.svg.polyline(&c.clip(&pts), col, 1.8, None);
        for p in &pts {
            c.svg.circle(c.px(p.0), c.py(p.1), 2.5, col, col);
        }
    }
    c.finish()
}

/// Level I: the first forward mode's log decrement versus applied cross-coupling (model units),
/// with Q_A, Q_0 and the δ = 0.1 criterion marked.
pub fn level1_svg(r: &crate::analysis::level1::Level1, u: crate::units::UnitSystem, title: &str) -> String {
    let f = u.to_si(Quantity::Stiffness);
    let qmax = r.curve.iter().map(|p| p[0]).fold(0.0, f64::max).max(2.5 * r.q_a) / f;
    let (dlo, dhi) = r.curve.iter().fold((0.0f64, 0.2f64), |a, p| (a.0.min(p[1]), a.1.max(p[1])));
    let pad = 0.08 * (dhi - dlo);
    let mut c = Chart::new(
        &format!("{title}: API Level I at {:.0} rpm — {}", r.speed_rpm, if r.passes { "passes" } else { "Level II required" }),
        &format!("applied cross-coupled stiffness Q ({})", u.label(Quantity::Stiffness)),
        "log decrement of the first forward mode",
        (0.0, qmax),
        (dlo - pad, dhi + pad),
        false,
    );
    let pts: Vec<(f64, f64)> = r.curve.iter().map(|p| (p[0] / f, p[1])).collect();
    c.svg.polyline(&c.clip(&pts), FWD, 2.0, None);
    let (y1, y0) = (c.py(dhi + pad), c.py(dlo - pad));
    for (k, (q, label)) in [(Some(r.q_a), "Q_A"), (r.q_0, "Q_0"), (Some(2.0 * r.q_a), "2 Q_A")].into_iter().enumerate() {
        if let Some(q) = q
            && q / f <= qmax
        {
            let x = c.px(q / f);
            c.svg.line(x, y1, x, y0, "#555", 1.0, Some("6,4"));
            c.svg.text(x + 4.0, y1 + 14.0 + 15.0 * k as f64, label, 12.0, "start", "#555");
        }
    }
    let yl = c.py(0.1);
    c.svg.line(c.px(0.0), yl, c.px(qmax), yl, BWD, 1.0, Some("4,3"));
    c.svg.text(c.px(qmax) - 6.0, yl - 5.0, "log dec 0.1", 12.0, "end", BWD);
    c.finish()
}

/// Radial and tangential stress across the rings at one speed.
pub fn fit_stress_svg(r: &crate::fit::FitReport, u: crate::units::UnitSystem, title: &str) -> String {
    let r = &in_units(r, u);
    let d = &r.stress_distribution;
    let all: Vec<f64> = d.rings.iter().flat_map(|g| g.sigma_r.iter().chain(g.sigma_t.iter()).cloned()).collect();
    let (lo, hi) = (all.iter().cloned().fold(0.0f64, f64::min), all.iter().cloned().fold(0.0f64, f64::max));
    let pad = 0.05 * (hi - lo).max(1e-12);
    let rmax = d.rings.last().map(|g| *g.radius.last().unwrap_or(&1.0)).unwrap_or(1.0);
    let mut c = Chart::new(
        &format!("{title}: stresses at {:.0} rpm", d.speed_rpm),
        &format!("radius ({})", u.label(Quantity::Length)),
        &format!("stress ({})", u.label(Quantity::Stress)),
        (0.0, rmax),
        (lo - pad, hi + pad),
        false,
    );
    for g in &d.rings {
        let a: Vec<(f64, f64)> = g.radius.iter().zip(&g.sigma_r).map(|(x, y)| (*x, *y)).collect();
        let b: Vec<(f64, f64)> = g.radius.iter().zip(&g.sigma_t).map(|(x, y)| (*x, *y)).collect();
        c.svg.polyline(&c.clip(&a), FWD, 2.0, None);
        c.svg.polyline(&c.clip(&b), BWD, 2.0, Some("7,4"));
        let x = c.px(g.radius[0]);
        c.svg.line(x, c.py(lo - pad), x, c.py(hi + pad), "#999", 0.8, Some("2,3"));
        c.svg.text(c.px(0.5 * (g.radius[0] + g.radius[g.radius.len() - 1])), c.py(hi + pad) + 40.0, &g.name, 12.0, "middle", "#333");
    }
    let z = c.py(0.0);
    let (l, rr) = (c.px(0.0), c.px(rmax));
    c.svg.line(l, z, rr, z, "black", 1.0, None);
    c.legend(&[("σr radial", FWD, None), ("σt tangential", BWD, Some("7,4"))]);
    c.finish()
}

/// Normalised von Mises stress of every ring versus one interface's interference at rest, with
/// the yield line (Jafri 2007, Fig. A3, A4, A7).
pub fn fit_yield_svg(m: &crate::fit::FitModel, u: crate::units::UnitSystem, interface: usize, title: &str) -> String {
    let l = u.to_si(Quantity::Length);
    let ys: Vec<Option<f64>> = (0..m.rings.len()).map(|k| m.yield_interference(interface, k)).collect();
    let d_max = ys.iter().flatten().cloned().fold(2.0 * m.interfaces[interface].interference, f64::max) * 1.25;
    let data = crate::fit::stress_versus_fit(m, interface, d_max, 60);
    let top = data.iter().flat_map(|(_, v)| v.iter()).cloned().fold(1.2f64, f64::max).min(3.0);
    let mut c = Chart::new(
        &format!("{title}: von Mises / yield at rest vs interface {} fit", interface + 1),
        &format!("radial interference of interface {} ({})", interface + 1, u.label(Quantity::Length)),
        "max von Mises stress / yield",
        (0.0, d_max / l),
        (0.0, top),
        false,
    );
    let palette = ["#1f5fb4", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00"];
    for k in 0..m.rings.len() {
        let col = palette[k % palette.len()];
        let pts: Vec<(f64, f64)> = data.iter().map(|(d, v)| (d / l, v[k])).collect();
        c.svg.polyline(&c.clip(&pts), col, 2.0, None);
        if let Some(Some(y)) = ys.get(k) {
            let x = c.px(y / l);
            c.svg.circle(x, c.py(1.0), 5.0, "none", col);
            c.svg.text(x + 6.0, c.py(1.0) + 16.0 + 14.0 * k as f64, &format!("{} yields at {:.4}", m.rings[k].name, y / l), 11.0, "start", col);
        }
    }
    let (x0, x1) = (c.px(0.0), c.px(d_max / l));
    let y1 = c.py(1.0);
    c.svg.line(x0, y1, x1, y1, "black", 1.2, Some("6,4"));
    let names: Vec<(String, &str)> = m.rings.iter().enumerate().map(|(k, r)| (r.name.clone(), palette[k % palette.len()])).collect();
    let items: Vec<(&str, &str, Option<&str>)> = names.iter().map(|(n, col)| (n.as_str(), *col, None)).collect();
    c.legend(&items);
    c.finish()
}

/// Study plot: first critical speed and threshold of every case (bars; a stable case reaches
/// the top of the range and is hatched).
pub fn study_svg(rs: &[crate::study::CaseResult], range_top: f64) -> String {
    let n = rs.len().max(1);
    let (w, h) = (260.0 + 70.0 * n as f64, 640.0);
    let mut svg = Svg::new(w, h);
    let (left, right, top, bottom) = (180.0, w - 20.0, 50.0, h - 230.0);
    svg.text(w / 2.0, 28.0, "parametric study: first critical speed and threshold", 16.0, "middle", "black");
    let ymax = range_top * 1.05;
    let py = |v: f64| bottom - v / ymax * (bottom - top);
    for t in ticks(0.0, ymax, 6) {
        svg.line(left, py(t), right, py(t), "#e4e4e4", 1.0, None);
        svg.text(left - 6.0, py(t) + 4.0, &fmt_tick(t), 12.0, "end", "black");
    }
    svg.vtext(left - 60.0, (top + bottom) / 2.0, "speed (rpm)", 14.0);
    let slot = (right - left) / n as f64;
    for (i, r) in rs.iter().enumerate() {
        let x = left + slot * i as f64 + slot * 0.15;
        let bw = slot * 0.33;
        if let Some(c) = r.first_critical_rpm {
            svg.rect(x, py(c), bw, bottom - py(c), "#9ab7d9", "#1f5fb4", 1.0);
        }
        match r.threshold_rpm {
            Some(t) => svg.rect(x + bw, py(t), bw, bottom - py(t), "#c62828", "#7f1d1d", 0.85),
            None if r.error.is_none() => {
                svg.rect(x + bw, py(range_top), bw, bottom - py(range_top), "none", "#c62828", 0.0);
                svg.text(x + 1.5 * bw, py(range_top) - 4.0, "stable", 10.0, "middle", "#c62828");
            }
            None => svg.text(x + bw, bottom - 6.0, "error", 10.0, "middle", "black"),
        }
        let lx = x + bw;
        let _ = writeln!(
            svg.body,
            "<text x=\"{lx:.1}\" y=\"{:.1}\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"11\" text-anchor=\"end\" transform=\"rotate(-40 {lx:.1} {:.1})\">{}</text>",
            bottom + 14.0,
            bottom + 14.0,
            esc(&r.name)
        );
    }
    svg.rect(left, top, right - left, bottom - top, "none", "black", 0.0);
    let ly = h - 18.0;
    svg.rect(left, ly - 10.0, 14.0, 10.0, "#9ab7d9", "#1f5fb4", 1.0);
    svg.text(left + 20.0, ly, "first critical speed", 12.0, "start", "black");
    svg.rect(left + 170.0, ly - 10.0, 14.0, 10.0, "#c62828", "#7f1d1d", 0.85);
    svg.text(left + 190.0, ly, "threshold speed of instability (outline: stable over the range)", 12.0, "start", "black");
    svg.finish()
}

/// Fit at speed of several fit models' first interface on one chart, with vertical marks at
/// given speeds (e.g. measured thresholds) and a horizontal line at a reference fit.
pub fn fit_compare_svg(curves: &[(String, &crate::fit::FitReport)], marks: &[f64], reference_fit: Option<f64>, u: crate::units::UnitSystem) -> String {
    let converted: Vec<(String, crate::fit::FitReport)> = curves.iter().map(|(t, r)| (t.clone(), in_units(r, u))).collect();
    let curves: Vec<(String, &crate::fit::FitReport)> = converted.iter().map(|(t, r)| (t.clone(), r)).collect();
    let reference_fit = reference_fit.map(|f| f / u.to_si(Quantity::Length));
    let x1 = curves.iter().map(|(_, r)| *r.speeds_rpm.last().unwrap_or(&1.0)).fold(1.0, f64::max);
    let fmax = curves.iter().flat_map(|(_, r)| r.at_speed.iter().map(|s| s.fit[0])).fold(0.0, f64::max) * 1.08;
    let fmin = curves.iter().flat_map(|(_, r)| r.at_speed.iter().map(|s| s.fit[0])).fold(0.0, f64::min);
    let mut c = Chart::new(
        "fit at speed (eq. A38) and measured threshold speeds",
        "speed (rpm)",
        &format!("radial fit ({})", u.label(Quantity::Length)),
        (0.0, x1),
        (fmin.min(0.0), fmax),
        false,
    );
    let palette = ["#1f5fb4", "#c62828", "#2e7d32", "#6a1b9a"];
    for (k, (name, r)) in curves.iter().enumerate() {
        let col = palette[k % palette.len()];
        let pts: Vec<(f64, f64)> = r.at_speed.iter().map(|s| (s.speed_rpm, s.fit[0])).collect();
        c.svg.polyline(&c.clip(&pts), col, 2.2, None);
        c.svg.text(c.px(pts[0].0) + 6.0, c.py(pts[0].1) - 6.0, name, 12.0, "start", col);
    }
    for (k, m) in marks.iter().enumerate() {
        let x = c.px(*m);
        c.svg.line(x, c.py(fmin.min(0.0)), x, c.py(fmax), palette[k % palette.len()], 1.5, Some("6,4"));
        c.svg.text(x + 4.0, c.py(fmax) + 14.0 + 14.0 * k as f64, &format!("{m:.0} rpm"), 11.0, "start", palette[k % palette.len()]);
    }
    if let Some(f) = reference_fit {
        let y = c.py(f);
        let (l, r) = (c.px(0.0), c.px(x1));
        c.svg.line(l, y, r, y, "black", 1.2, Some("3,3"));
        c.svg.text(r - 4.0, y - 5.0, &format!("{f} {}", u.label(Quantity::Length)), 11.0, "end", "black");
    }
    let z = c.py(0.0);
    let (l, r) = (c.px(0.0), c.px(x1));
    c.svg.line(l, z, r, z, "black", 1.0, None);
    c.finish()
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
