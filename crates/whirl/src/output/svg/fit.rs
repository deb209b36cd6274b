//! The plots of interference fits: pressure and fit versus speed, stresses across the rings,
//! yield versus interference, and several fits compared.

use crate::units::Quantity;

use super::{BWD, Chart, FWD, PALETTE, max_of, side_by_side};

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
    let palette = &PALETTE[..4];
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
    let palette = &PALETTE[..5];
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
    let palette = &PALETTE[..4];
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
