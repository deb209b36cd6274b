//! Measured data and what whirl fits to it: a frequency response against its
//! single-degree-of-freedom fit; a run-up's Bode plot and waterfall.

use super::{Chart, PALETTE, grid};
use crate::analysis::frf::FrfFit;
use crate::analysis::runup::RunUp;

/// The measured response (points) and the fit (line), magnitude and phase against frequency;
/// `data` as (magnitude, phase in degrees or `None`) per frequency, in the fit's units
/// (`scale` converts the SI magnitude to them, `unit` names them).
pub fn frf_svg(fit: &FrfFit, data: &[(f64, Option<f64>)], scale: f64, unit: &str, title: &str) -> String {
    let f = &fit.frequency_hz;
    let (lo, hi) = (f[0], f[f.len() - 1]);
    let top = data.iter().map(|d| d.0).chain(fit.fitted_magnitude.iter().copied()).fold(0.0, f64::max) * scale;
    let mut mag = Chart::new(
        &format!("{title}: {:?} and its one-degree-of-freedom fit", fit.kind).to_lowercase(),
        "frequency (Hz)",
        &format!("|response| ({unit})"),
        (lo, hi),
        (0.0, 1.05 * top),
        false,
    );
    let fitted: Vec<(f64, f64)> = f.iter().zip(&fit.fitted_magnitude).map(|(x, y)| (*x, y * scale)).collect();
    mag.svg.polyline(&mag.clip(&fitted), PALETTE[1], 1.8, None);
    for (x, d) in f.iter().zip(data) {
        let (px, py) = (mag.px(*x), mag.py((d.0 * scale).min(1.05 * top)));
        mag.svg.circle(px, py, 2.5, "none", PALETTE[0]);
    }
    mag.svg.text(mag.px(hi) - 8.0, mag.py(1.05 * top) + 18.0, "measured", 12.0, "end", PALETTE[0]);
    mag.svg.text(mag.px(hi) - 8.0, mag.py(1.05 * top) + 34.0, "fit", 12.0, "end", PALETTE[1]);
    let mut charts = vec![mag];
    if data.iter().all(|d| d.1.is_some()) {
        let mut ph = Chart::new("phase", "frequency (Hz)", "phase (deg)", (lo, hi), (-190.0, 190.0), false);
        let fitted: Vec<(f64, f64)> = f.iter().zip(&fit.fitted_phase_deg).map(|(x, y)| (*x, *y)).collect();
        ph.svg.polyline(&ph.clip(&fitted), PALETTE[1], 1.8, None);
        for (x, d) in f.iter().zip(data) {
            ph.svg.circle(ph.px(*x), ph.py(d.1.unwrap_or(0.0).clamp(-190.0, 190.0)), 2.5, "none", PALETTE[0]);
        }
        charts.push(ph);
    }
    grid(charts, 1)
}

/// A measured run-up: every probe's 1X amplitude and phase lag versus speed, and the first
/// probe's waterfall with the tracked sub-synchronous component circled; amplitudes in `unit`.
pub fn runup_svg(r: &RunUp, unit: &str, title: &str) -> String {
    let sy = &r.synchronous;
    let (lo, hi) = (r.speed_range_rpm[0].min(r.speed_range_rpm[1]), r.speed_range_rpm[0].max(r.speed_range_rpm[1]));
    // a run at constant speed: a range of ±1 % about it
    let (lo, hi) = if hi - lo > 1e-6 * hi.abs().max(1.0) { (lo, hi) } else { (0.99 * lo - 1.0, 1.01 * hi + 1.0) };
    let top = sy.amplitude.iter().flatten().fold(0.0f64, |a, &b| a.max(b)).max(1e-300);
    let label = if unit.is_empty() { "1X amplitude (0-pk)".to_string() } else { format!("1X amplitude ({unit} 0-pk)") };
    let mut amp = Chart::new(
        &format!("{title}: 1X response, {} revolutions a point", sy.revolutions_per_point),
        "speed (rpm)",
        &label,
        (lo, hi),
        (0.0, 1.05 * top),
        false,
    );
    let mut lag = Chart::new("1X phase lag from the keyphasor", "speed (rpm)", "phase lag (deg)", (lo, hi), (0.0, 360.0), false);
    let mut legend = Vec::new();
    for (p, name) in r.probes.iter().enumerate() {
        let col = PALETTE[p % PALETTE.len()];
        let a: Vec<(f64, f64)> = sy.speed_rpm.iter().zip(&sy.amplitude[p]).map(|(x, y)| (*x, *y)).collect();
        amp.svg.polyline(&amp.clip(&a), col, 1.6, None);
        for (x, y) in sy.speed_rpm.iter().zip(&sy.phase_lag_deg[p]) {
            lag.svg.circle(lag.px(*x), lag.py(*y), 1.8, col, col);
        }
        legend.push((name.as_str(), col, None));
    }
    amp.legend(&legend);
    let sub = &r.subsynchronous;
    let marks: Vec<(f64, f64)> = sub.frequency_hz.iter().zip(&sub.speed_rpm).filter_map(|(f, s)| f.map(|f| (f, *s))).collect();
    let first = r.probes.first().map(String::as_str).unwrap_or("");
    let heading = format!("waterfall of {first}; sub-synchronous component circled");
    let wf = super::time::waterfall_chart(r.waterfall.first().map(Vec::as_slice).unwrap_or(&[]), &heading, title, unit, &marks);
    grid(vec![amp, lag, wf], 1)
}

/// The mode's damping ratio against the interface's moment damping (log scale, in `u`), the
/// measured ζ dashed and the solutions circled.
pub fn modal_damping_svg(r: &crate::calibrate::modal_damping::ModalDamping, u: crate::units::UnitSystem, title: &str) -> String {
    use crate::units::Quantity;
    let f = |c: f64| u.from_si(Quantity::MomentDamping, c);
    let (lo, hi) = (f(r.curve[0].0), f(r.curve[r.curve.len() - 1].0));
    // a curve lost after its first point: a decade about it
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo / 10f64.sqrt(), lo * 10f64.sqrt()) };
    let top = r.curve.iter().map(|p| p.1).fold(r.target_damping_ratio, f64::max) * 1.1;
    let mut c = Chart::new(
        &format!("{title}: ζ of the {:.1} Hz mode against C of '{}'", r.mode_frequency_hz, r.connection),
        &format!("moment damping ({})", u.label(Quantity::MomentDamping)),
        "damping ratio ζ",
        (lo, hi),
        (0.0, top),
        true,
    );
    let pts: Vec<(f64, f64)> = r.curve.iter().map(|p| (f(p.0), p.1)).collect();
    c.svg.polyline(&c.clip(&pts), PALETTE[0], 1.8, None);
    let y = c.py(r.target_damping_ratio);
    c.svg.line(c.px(lo), y, c.px(hi), y, PALETTE[1], 1.2, Some("6,4"));
    for s in &r.solutions {
        c.svg.circle(c.px(f(s.moment_damping)), y, 4.0, "none", PALETTE[1]);
    }
    c.legend(&[("the model's ζ", PALETTE[0], None), ("measured ζ", PALETTE[1], Some("6,4"))]);
    c.finish()
}
