//! The plot of a parametric study.

use std::fmt::Write as _;

use super::{Svg, esc, fmt_tick, ticks};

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
