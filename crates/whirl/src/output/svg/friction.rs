//! A friction interface's describing function against the relative tilt amplitude.

use super::{Chart, PALETTE, grid};
use crate::analysis::friction::FrictionCurve;
use crate::units::{Quantity, UnitSystem};

/// Two charts over the amplitude (log): the in-phase stiffness as a fraction of the stuck one
/// and the tangential moment as a fraction of the slip moment; and the energy per cycle (log),
/// with the first and full slip marked.
pub fn friction_svg(c: &FrictionCurve, u: UnitSystem, title: &str) -> String {
    let (lo, hi) = (c.amplitude[0], c.amplitude[c.amplitude.len() - 1]);
    let s = &c.summary;
    let mut frac = Chart::new(
        &format!("{title}: interface '{}' ({}) at {} rpm", c.interface, c.law, c.rpm),
        "relative tilt amplitude (rad)",
        "fraction",
        (lo, hi),
        (0.0, 1.05),
        true,
    );
    let mut rows: Vec<(&str, Vec<(f64, f64)>)> = Vec::new();
    if let Some(k0) = s.stuck_stiffness.filter(|k| *k > 0.0) {
        rows.push(("K_eq / stuck stiffness", c.amplitude.iter().zip(&c.stiffness).map(|(a, k)| (*a, k / k0)).collect()));
    }
    if s.slip_moment > 0.0 {
        rows.push(("M_tan / slip moment", c.amplitude.iter().zip(&c.tangential_moment).map(|(a, t)| (*a, t / s.slip_moment)).collect()));
    }
    for (k, (_, pts)) in rows.iter().enumerate() {
        frac.svg.polyline(&frac.clip(pts), PALETTE[k], 1.8, None);
    }
    let items: Vec<(&str, &str, Option<&str>)> = rows.iter().enumerate().map(|(k, (l, _))| (*l, PALETTE[k], None)).collect();
    frac.legend(&items);
    let moment = u.label(Quantity::MomentStiffness).trim_end_matches("/rad").to_string();
    let w: Vec<(f64, f64)> =
        c.amplitude.iter().zip(&c.energy_per_cycle).filter(|(_, w)| **w > 0.0).map(|(a, w)| (*a, u.from_si(Quantity::MomentStiffness, *w).log10())).collect();
    let (ylo, yhi) = w.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (ylo, yhi) = if ylo.is_finite() { (ylo.floor(), yhi.ceil().max(ylo.floor() + 1.0)) } else { (0.0, 1.0) };
    let mut energy =
        Chart::new("energy dissipated per cycle", "relative tilt amplitude (rad)", &format!("log10 energy per cycle ({moment})"), (lo, hi), (ylo, yhi), true);
    energy.svg.polyline(&energy.clip(&w), PALETTE[0], 1.8, None);
    for chart in [&mut frac, &mut energy] {
        for (a, label) in [(s.first_slip, "first slip"), (s.full_slip, "full slip")] {
            if a > lo && a < hi {
                chart.vmark(a, label);
            }
        }
    }
    grid(vec![frac, energy], 1)
}
