//! The unbalance response plots: Bode, polar, orbits and deflected shape.

use crate::model::Model;
use crate::units::Quantity;

use super::{Chart, PALETTE, grid, orbit_chart};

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
