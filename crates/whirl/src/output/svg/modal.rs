//! The modal plots: Campbell diagram, stability map, mode shape, critical speed map and the
//! API Level I log decrement versus cross-coupling.

use crate::analysis::campbell::Campbell;
use crate::analysis::critical_map::CriticalMap;
use crate::analysis::modes::{Mode, Whirl};
use crate::model::Model;
use crate::units::Quantity;

use super::{BWD, Chart, FWD, max_of, whirl_color};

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
