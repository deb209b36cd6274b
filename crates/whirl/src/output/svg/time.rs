//! The plots of a time simulation: traces and orbits, spectra and the waterfall of a run-up or
//! coast-down; and the periodic steady state of a harmonic balance over one period.

use super::{Chart, FWD, PALETTE, grid, orbit_chart};

/// The speed of a run: one speed, or from the start to the end speed of a run-up or coast-down.
fn speed_text(s: &crate::analysis::simulate::Simulation) -> String {
    if s.end_speed_rpm == s.speed_rpm { format!("{:.0} rpm", s.speed_rpm) } else { format!("{:.0} → {:.0} rpm", s.speed_rpm, s.end_speed_rpm) }
}

/// Time traces of several signals on one chart.
fn trace_chart(title: &str, yl: &str, time: &[f64], traces: &[(String, Vec<f64>)]) -> Chart {
    traces_against(title, "time (s)", yl, time, traces)
}

/// Traces of several signals against the abscissa `at` (labelled `xl`) on one chart.
fn traces_against(title: &str, xl: &str, yl: &str, at: &[f64], traces: &[(String, Vec<f64>)]) -> Chart {
    let (time, t1) = (at, at.last().copied().unwrap_or(1.0).max(1e-12));
    let amax = traces.iter().flat_map(|(_, v)| v.iter().map(|x| x.abs())).fold(0.0f64, f64::max) * 1.1;
    let amax = if amax > 1e-290 { amax } else { 1.0 };
    let mut c = Chart::new(title, xl, yl, (0.0, t1), (-amax, amax), false);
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
            c.vmark(fspin, "1X");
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
    let lines = waterfall(&x, &s.speed, s.sample_interval, 40, None);
    waterfall_chart(&lines, &format!("waterfall of station {} x, {}", p.station, speed_text(s)), title, vu, &[]).finish()
}

/// The waterfall chart of `lines` (amplitudes in `unit`): each spectrum above its mean speed,
/// the 1X and 2X lines dashed, and `marks` (Hz, rpm) circled.
pub(super) fn waterfall_chart(lines: &[crate::analysis::spectrum::WaterfallLine], heading: &str, title: &str, unit: &str, marks: &[(f64, f64)]) -> Chart {
    let (r0, r1) = lines.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| (a.min(l.speed_rpm), b.max(l.speed_rpm)));
    let (r0, r1) = if r0 <= r1 { (r0, r1) } else { (0.0, 1.0) };
    let span = (r1 - r0).max(1.0);
    let fmax = (2.5 * r1).max(1.0);
    let amax = lines.iter().flat_map(|l| l.spectrum.amplitude.iter()).fold(0.0f64, |a, &b| a.max(b)).max(1e-300);
    // the largest peak rises over four line spacings
    let spacing = span / lines.len().max(1) as f64;
    let scale = 4.0 * spacing / amax;
    let mut c =
        Chart::new(heading, "frequency (cpm)", "speed (rpm); spectrum amplitude above each line", (0.0, fmax), (r0 - spacing, r1 + 5.0 * spacing), false);
    for (k, rpm) in [(1.0, "1X"), (2.0, "2X")] {
        let top = (r1 + 5.0 * spacing).min(fmax / k);
        let pts = [(k * (r0 - spacing).max(0.0), (r0 - spacing).max(0.0)), (k * top, top)];
        c.svg.polyline(&c.clip(&pts), "#888", 1.0, Some("6,4"));
        if k * r1 < fmax {
            c.svg.text(c.px(k * r1) + 4.0, c.py(r1) - 4.0, rpm, 12.0, "start", "#555");
        }
    }
    c.svg.text(c.px(0.0) + 8.0, c.py(r1 + 5.0 * spacing) + 18.0, &format!("{title}; largest peak {amax:.3} {unit} 0-pk"), 12.0, "start", "black");
    for l in lines {
        let pts: Vec<(f64, f64)> =
            l.spectrum.frequency_hz.iter().zip(&l.spectrum.amplitude).map(|(f, a)| (60.0 * f, l.speed_rpm + scale * a)).filter(|(f, _)| *f <= fmax).collect();
        c.svg.polyline(&c.clip(&pts), FWD, 1.0, None);
    }
    for &(f, rpm) in marks {
        if 60.0 * f <= fmax {
            c.svg.circle(c.px(60.0 * f), c.py(rpm), 4.0, "none", PALETTE[1]);
        }
    }
    c
}

/// The periodic steady state of a harmonic balance over one period (a revolution, or the
/// self-excited whirl's), rebuilt from its harmonics: each probe's x and y (when they move) and
/// each joint's relative tilt against the period's phase, and their orbits about their static
/// positions (harmonics 1 and up; the static part, gravity's sag turned by the joints, is
/// printed on the chart).
pub fn harmonic_balance_svg(h: &crate::analysis::harmonic_balance::HarmonicBalance, u: crate::units::UnitSystem, title: &str) -> String {
    let (vu, vf) = u.vibration();
    let n = 256;
    // the period as its phase in degrees (the traces' abscissa): a revolution's shaft angle
    // for the forced response
    let angle: Vec<f64> = (0..=n).map(|j| 360.0 * j as f64 / n as f64).collect();
    // x(φ) = Re Σ X_k e^{ikφ} from harmonic `from` up
    let from_harmonic = |z: &[[f64; 2]], from: usize| -> Vec<f64> {
        angle
            .iter()
            .map(|deg| {
                let phi = deg.to_radians();
                z.iter().enumerate().skip(from).map(|(k, c)| c[0] * (k as f64 * phi).cos() - c[1] * (k as f64 * phi).sin()).sum::<f64>()
            })
            .collect()
    };
    let series = |z: &[[f64; 2]]| from_harmonic(z, 0);
    let dynamic = |z: &[[f64; 2]]| from_harmonic(z, 1);
    let (what, abscissa, period) = if h.self_excited {
        (format!("whirl at {:.2} Hz", h.frequency_hz), "phase of the whirl (deg)", "one whirl period")
    } else {
        ("steady state".to_string(), "shaft angle (deg)", "one revolution")
    };
    let heading = format!("{title}: {what} at {:.0} rpm, {} harmonics", h.speed_rpm, h.harmonics);
    let mut charts = Vec::new();
    // (a disk that only tilts has no displacement to draw)
    let moving = h.probes.iter().any(|p| p.x.iter().chain(&p.y).any(|z| z[0].hypot(z[1]) > 1e-30));
    if moving {
        let traces: Vec<(String, Vec<f64>)> = h
            .probes
            .iter()
            .flat_map(|p| {
                [(format!("station {} x", p.station), series(&p.x)), (format!("station {} y", p.station), series(&p.y))]
                    .map(|(name, v)| (name, v.iter().map(|x| x / vf).collect::<Vec<f64>>()))
            })
            .collect();
        charts.push(traces_against(&heading, abscissa, &format!("displacement ({vu})"), &angle, &traces));
        let orbits: Vec<(String, Vec<(f64, f64)>)> = h
            .probes
            .iter()
            .map(|p| {
                let (x, y) = (dynamic(&p.x), dynamic(&p.y));
                (
                    format!("station {} (static {:.3}, {:.3})", p.station, p.x[0][0] / vf, p.y[0][0] / vf),
                    x.iter().zip(&y).map(|(a, b)| (a / vf, b / vf)).collect(),
                )
            })
            .collect();
        charts.push(orbit_chart(&format!("orbits about the static position, {period}"), &format!("x ({vu})"), &format!("y ({vu})"), &orbits));
    }
    if !h.joints.is_empty() {
        type Trace = (String, Vec<f64>);
        type Orbit = (String, Vec<(f64, f64)>);
        let (traces, tilts): (Vec<[Trace; 2]>, Vec<Orbit>) = h
            .joints
            .iter()
            .map(|j| {
                let (tx, ty): (Vec<[f64; 2]>, Vec<[f64; 2]>) = j.relative.iter().map(|r| (r[2], r[3])).unzip();
                (
                    [(format!("{} θx", j.name), series(&tx)), (format!("{} θy", j.name), series(&ty))],
                    (format!("{} (static {:.3e}, {:.3e} rad)", j.name, tx[0][0], ty[0][0]), dynamic(&tx).into_iter().zip(dynamic(&ty)).collect()),
                )
            })
            .unzip();
        let traces: Vec<(String, Vec<f64>)> = traces.into_iter().flatten().collect();
        let name = if moving { "relative tilt across the joints".to_string() } else { heading.clone() };
        charts.push(traces_against(&name, abscissa, "relative tilt (rad)", &angle, &traces));
        charts.push(orbit_chart(&format!("relative tilt across the joints about its static value, {period}"), "θx (rad)", "θy (rad)", &tilts));
    }
    grid(charts, 2)
}
