//! A journal bearing versus speed: its coefficients and the journal's locus; an annular seal's
//! coefficients and leakage.

use super::{Chart, PALETTE, grid};
use crate::analysis::bearing::{BearingSweep, LabyrinthSweep, SealSweep};
use crate::units::{Quantity, UnitSystem};

/// `lo..hi` of the values, widened when flat.
fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).abs().max(hi.abs().max(lo.abs()) * 1e-3).max(1e-300);
    (lo - pad, hi + pad)
}

/// One chart of coefficients against speed.
fn coefficients(speeds_rpm: &[f64], title: &str, ylabel: &str, rows: &[(&str, &[f64])], f: impl Fn(f64) -> f64) -> Chart {
    let (lo, hi) = (speeds_rpm.first().copied().unwrap_or(0.0), speeds_rpm.last().copied().unwrap_or(1.0));
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let y = span(rows.iter().flat_map(|(_, v)| v.iter().map(|x| f(*x))));
    let mut c = Chart::new(title, "speed (rpm)", ylabel, (lo, hi), y, false);
    for (k, (name, v)) in rows.iter().enumerate() {
        let pts: Vec<(f64, f64)> = speeds_rpm.iter().zip(v.iter()).map(|(s, x)| (*s, f(*x))).collect();
        c.svg.polyline(&c.clip(&pts), PALETTE[k], 1.6, None);
        c.svg.text(c.px(hi) - 8.0, c.py(y.1) + 18.0 + 16.0 * k as f64, name, 12.0, "end", PALETTE[k]);
    }
    c
}

/// The bearing's stiffness and damping against speed and the journal's locus in its clearance
/// (x/c, y/c), in the model's units.
pub fn bearing_svg(b: &BearingSweep, u: UnitSystem, title: &str) -> String {
    let clearance = b.radial_clearance;
    let ks = coefficients(
        &b.speeds_rpm,
        &format!("{title}: bearing '{}' stiffness", b.bearing),
        &format!("stiffness ({})", u.label(Quantity::Stiffness)),
        &[("kxx", &b.kxx), ("kxy", &b.kxy), ("kyx", &b.kyx), ("kyy", &b.kyy)],
        |x| u.from_si(Quantity::Stiffness, x),
    );
    let cs = coefficients(
        &b.speeds_rpm,
        "damping",
        &format!("damping ({})", u.label(Quantity::Damping)),
        &[("cxx", &b.cxx), ("cxy", &b.cxy), ("cyx", &b.cyx), ("cyy", &b.cyy)],
        |x| u.from_si(Quantity::Damping, x),
    );
    let pts: Vec<(f64, f64)> = b.x.iter().zip(&b.y).map(|(x, y)| (x / clearance, y / clearance)).collect();
    // the bore's outline (the circle ε = 1, or the pads' surfaces), the locus inside
    let reach = b.bore.iter().flatten().map(|p| p[0].abs().max(p[1].abs())).chain(pts.iter().map(|p| p.0.abs().max(p.1.abs()))).fold(1.0, f64::max) * 1.1;
    let plain = b.bore.len() == 1 && b.bore[0].first().zip(b.bore[0].last()).is_some_and(|(a, z)| (a[0] - z[0]).hypot(a[1] - z[1]) < 1e-9);
    let name =
        if plain { "journal locus in the clearance (ε = 1 on the circle)" } else { "journal locus among the pads (grey: where the journal touches a pad)" };
    let mut locus = Chart::new(name, "x / c", "y / c", (-reach, reach), (-reach, reach), false);
    for outline in &b.bore {
        let line: Vec<(f64, f64)> = outline.iter().map(|p| (p[0], p[1])).collect();
        locus.svg.polyline(&locus.clip(&line), "#888888", 1.0, None);
    }
    locus.svg.polyline(&locus.clip(&pts), PALETTE[0], 1.6, None);
    for (k, (p, s)) in pts.iter().zip(&b.speeds_rpm).enumerate() {
        if k == 0 || k + 1 == pts.len() {
            let (x, y) = (locus.px(p.0), locus.py(p.1));
            locus.svg.circle(x, y, 3.0, PALETTE[0], "none");
            locus.svg.text(x + 6.0, y, &format!("{s:.0} rpm"), 11.0, "start", "black");
        }
    }
    grid(vec![ks, cs, locus], 1)
}

/// An axisymmetric seal's two charts: direct and cross-coupled stiffness, direct and
/// cross-coupled damping.
fn seal_charts(speeds_rpm: &[f64], title: &str, k: [&[f64]; 2], c: [&[f64]; 2], u: UnitSystem) -> (Chart, Chart) {
    let ks = coefficients(speeds_rpm, title, &format!("stiffness ({})", u.label(Quantity::Stiffness)), &[("K direct", k[0]), ("k cross-coupled", k[1])], |x| {
        u.from_si(Quantity::Stiffness, x)
    });
    let cs = coefficients(speeds_rpm, "damping", &format!("damping ({})", u.label(Quantity::Damping)), &[("C direct", c[0]), ("c cross-coupled", c[1])], |x| {
        u.from_si(Quantity::Damping, x)
    });
    (ks, cs)
}

/// The seal's stiffness, damping and added mass against speed, in the model's units.
pub fn seal_svg(s: &SealSweep, u: UnitSystem, title: &str) -> String {
    let (ks, cs) = seal_charts(&s.speeds_rpm, &format!("{title}: seal '{}' stiffness", s.seal), [&s.k_direct, &s.k_cross], [&s.c_direct, &s.c_cross], u);
    let ms = coefficients(&s.speeds_rpm, "added mass", &format!("mass ({})", u.label(Quantity::Mass)), &[("M", &s.mass)], |x| u.from_si(Quantity::Mass, x));
    grid(vec![ks, cs, ms], 1)
}

/// The labyrinth's synchronous stiffness and damping against speed, in the model's units.
pub fn labyrinth_svg(s: &LabyrinthSweep, u: UnitSystem, title: &str) -> String {
    let (ks, cs) = seal_charts(&s.speeds_rpm, &format!("{title}: labyrinth '{}' stiffness", s.seal), [&s.k_direct, &s.k_cross], [&s.c_direct, &s.c_cross], u);
    let mut charts = vec![ks, cs];
    if let (Some(rpm), Some(p)) = (s.speeds_rpm.last(), s.pressure.last()) {
        // the pressure station by station at the last speed
        let to = |x: f64| u.from_si(Quantity::Stress, x);
        let y = span(p.iter().map(|x| to(*x)).chain(std::iter::once(0.0)));
        let n = p.len().saturating_sub(1).max(1) as f64;
        let mut c =
            Chart::new(&format!("pressure at {rpm:.0} rpm"), "station (0: inlet)", &format!("pressure ({})", u.label(Quantity::Stress)), (0.0, n), y, false);
        let pts: Vec<(f64, f64)> = p.iter().enumerate().map(|(i, x)| (i as f64, to(*x))).collect();
        c.svg.polyline(&c.clip(&pts), PALETTE[0], 1.6, None);
        for &(x, yv) in &pts {
            c.svg.circle(c.px(x), c.py(yv), 2.5, PALETTE[0], "none");
        }
        charts.push(c);
    }
    grid(charts, 1)
}
