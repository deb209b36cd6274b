//! An interface's moment damping from a measured modal damping: the rap test's ζ of a mode (a
//! free-free rotor, or one at speed) turned into the C that gives it (Jafri 2007, App. B eq. 1,
//! `2ζ₁ω₁ = Φ₁ᵀ C_rot Φ₁`; theory manual §7).
//!
//! Eq. 1 is the first-order perturbation of a lightly damped mode: with Φ normalized to unit
//! modal mass, a damping matrix adds `Φᵀ C Φ / (2ω)` to ζ. An interface's damping matrix is its
//! moment damping C times that of C = 1, so to first order `ζ(C) = ζ₀ + C dζ/dC`, ζ₀ the mode's
//! damping from the rest of the model, and eq. 1 reads `C₁ = (ζ* − ζ₀) / (dζ/dC)`. whirl takes
//! dζ/dC at C = 0 from the mode's exact damping at a C that changes ζ by about 1e-6 (kept
//! between a thousandth of the lower bound and the upper bound), checked linear at a tenth of
//! that C, so that it holds for a complex mode at speed as well as for a
//! free-free one.
//!
//! Eq. 1 stops holding once Cω is no longer small against the interface's stiffness and the
//! rotor's tilt stiffness across it: more C then locks the interface, the slip across it
//! falls, and ζ(C) passes through a maximum and falls back towards the locked rotor's damping.
//! So whirl also solves `ζ(C) = ζ*` exactly: the mode nearest the measured frequency at C = 0 is
//! followed by its shape (the largest part of the last point's shape in the span of a mode's,
//! with its twin's at the same eigenvalue where it has one: the MAC, generalized) over a logarithmic grid of C between the bounds,
//! four points a decade, and every crossing of ζ* is refined in log C to 1e-6 (Illinois,
//! [`crate::root::illinois`]). A measured damping above the curve's maximum has no solution, and
//! the maximum — refined by Brent's method in log C ([`crate::root::maximize`]) — is reported:
//! the most damping the interface can give that mode.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

use super::{calibrated_interfaces, set_interface};
use faer::c64;

use crate::analysis::modes::{self, ModalOptions, Mode};
use crate::assembly::System;
use crate::model::Model;

/// What was measured and how to search.
#[derive(Clone, Copy, Debug)]
pub struct ModalTarget {
    /// the measured (damped) frequency of the mode, Hz: the model's mode nearest it is the one
    pub frequency_hz: f64,
    /// the measured damping ratio
    pub damping_ratio: f64,
    /// the speed of the test, rpm (0 for a rap test)
    pub speed_rpm: f64,
    /// the rotor hung free-free ([`Model::free_free`]), as in a rap test
    pub free_free: bool,
    /// the bounds of C searched, N·m·s/rad
    pub c_range: (f64, f64),
}

/// One moment damping that gives the measured ζ.
#[derive(Clone, Debug, Serialize)]
pub struct ModalSolution {
    /// the moment damping, N·m·s/rad
    pub moment_damping: f64,
    /// the mode's damped frequency with it, Hz
    pub frequency_hz: f64,
}

/// The moment damping of an interface from a measured modal damping (module docs), SI.
#[derive(Clone, Debug, Serialize)]
pub struct ModalDamping {
    /// the interface(s), comma separated
    pub connection: String,
    /// the speed, rpm
    pub speed_rpm: f64,
    /// whether the rotor was hung free-free
    pub free_free: bool,
    /// the measured frequency and damping ratio
    pub target_frequency_hz: f64,
    /// the measured damping ratio
    pub target_damping_ratio: f64,
    /// the model's mode nearest the measured frequency, without the interface's damping: its
    /// frequency, Hz
    pub mode_frequency_hz: f64,
    /// its damping ratio ζ₀, from the rest of the model
    pub mode_damping_ratio: f64,
    /// dζ/dC at C = 0, per N·m·s/rad: the modal damping a unit of moment damping gives, `Φᵀ C₁ Φ / 2ω`
    pub sensitivity: f64,
    /// eq. 1's first-order C, `(ζ* − ζ₀) / (dζ/dC)`, N·m·s/rad (`None` when the sensitivity is 0
    /// or ζ* ≤ ζ₀)
    pub first_order: Option<f64>,
    /// the exact solutions of ζ(C) = ζ*, ascending (none: ζ* is out of reach)
    pub solutions: Vec<ModalSolution>,
    /// the largest ζ of the mode over the range, and the C where it is (N·m·s/rad)
    pub max_damping_ratio: f64,
    /// the C of that maximum, N·m·s/rad
    pub max_at: f64,
    /// the curve: (C in N·m·s/rad, ζ, frequency in Hz) at each grid point
    pub curve: Vec<(f64, f64, f64)>,
    /// why there is no solution, or what to keep in mind
    pub notes: Vec<String>,
}

/// The mode of `model` with moment damping `c` on the interfaces `idx` that continues `prev`
/// (shape, frequency in Hz) — `None` when none does (the mode has become overdamped, or has
/// merged into another) — or without `prev` the one nearest the target frequency.
fn mode_at(model: &Model, idx: &[usize], c: f64, t: &ModalTarget, prev: Option<(&[[f64; 2]], f64)>) -> crate::Result<Option<Mode>> {
    let m = set_interface(model, idx, c, None);
    let m = if t.free_free { m.free_free() } else { m };
    let sys = System::new(&m)?;
    let res = modes::analyze(&sys, t.speed_rpm, ModalOptions::default())?;
    Ok(match prev {
        Some((shape, f)) => {
            // a mode with a twin at the same eigenvalue (x and y of an axisymmetric rotor) is
            // any combination of the two: the score is how much of the last shape lies in the
            // span of the cluster's shapes
            let lam = |m: &Mode| c64::new(m.eigenvalue[0], m.eigenvalue[1]);
            let score = |m: &Mode| -> f64 {
                let cluster: Vec<&[[f64; 2]]> =
                    res.modes.iter().filter(|o| (lam(o) - lam(m)).norm() <= 1e-6 * lam(m).norm()).map(|o| o.vector.as_slice()).collect();
                in_span(shape, &cluster)
            };
            res.modes
                .iter()
                .filter(|m| m.frequency_hz <= 1.5 * f && f <= 1.5 * m.frequency_hz)
                .map(|m| (score(m), modes::mac(shape, &m.vector), m))
                .filter(|(cluster, _, _)| *cluster > 0.5)
                .max_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)))
                .map(|(_, _, m)| m.clone())
        }
        None => res.modes.iter().min_by(|a, b| (a.frequency_hz - t.frequency_hz).abs().total_cmp(&(b.frequency_hz - t.frequency_hz).abs())).cloned(),
    })
}

/// The fraction of `v`'s squared norm in the span of `basis` (complex vectors as [re, im]):
/// `bᴴ G⁻¹ b / vᴴv` with `G = Uᴴ U`, `b = Uᴴ v`; for one vector its MAC with `v`
/// ([`crate::analysis::modes::mac`]).
fn in_span(v: &[[f64; 2]], basis: &[&[[f64; 2]]]) -> f64 {
    use faer::linalg::solvers::Solve;
    let z = |a: &[[f64; 2]]| -> Vec<c64> { a.iter().map(|p| c64::new(p[0], p[1])).collect() };
    let (v, u): (Vec<c64>, Vec<Vec<c64>>) = (z(v), basis.iter().map(|b| z(b)).collect());
    let dot = |a: &[c64], b: &[c64]| a.iter().zip(b).map(|(x, y)| x.conj() * y).sum::<c64>();
    let vv = dot(&v, &v).re;
    if u.is_empty() || vv == 0.0 {
        return 0.0;
    }
    let k = u.len();
    let g = faer::Mat::<c64>::from_fn(k, k, |i, j| dot(&u[i], &u[j]));
    let b = faer::Mat::<c64>::from_fn(k, 1, |i, _| dot(&u[i], &v));
    let x = g.partial_piv_lu().solve(&b);
    let p: c64 = (0..k).map(|i| b[(i, 0)].conj() * x[(i, 0)]).sum();
    (p.re / vv).clamp(0.0, 1.0)
}

/// [`mode_at`] where the mode must exist: at C = 0 and in the linear range.
fn mode_there(model: &Model, idx: &[usize], c: f64, t: &ModalTarget, prev: Option<(&[[f64; 2]], f64)>) -> crate::Result<Mode> {
    mode_at(model, idx, c, t, prev)?.ok_or_else(|| crate::Error::NoResult {
        analysis: "modal-damping",
        why: format!("the model has no oscillatory mode near {:.3} Hz to follow at a moment damping of {c:.3e} N·m·s/rad", t.frequency_hz),
    })
}

/// The largest ζ along the followed grid (C, its mode), refined between the grid points about
/// the grid's largest by Brent's method in ln C (to 1e-6), the mode followed from the grid
/// point below: (C in N·m·s/rad, ζ).
fn maximum(model: &Model, idx: &[usize], t: &ModalTarget, grid: &[(f64, Mode)]) -> crate::Result<(f64, f64)> {
    let k = (0..grid.len()).max_by(|&a, &b| grid[a].1.damping_ratio.total_cmp(&grid[b].1.damping_ratio)).expect("the grid has points");
    let (ck, zk) = (grid[k].0, grid[k].1.damping_ratio);
    if k == 0 || k == grid.len() - 1 {
        // at an end of the range: the maximum is the bound's
        return Ok((ck, zk));
    }
    let from = &grid[k - 1].1;
    let zeta =
        |ln_c: f64| mode_at(model, idx, ln_c.exp(), t, Some((&from.vector, from.frequency_hz))).map(|m| m.map_or(f64::NEG_INFINITY, |m| m.damping_ratio));
    let ((x, z), _) = crate::root::maximize(zeta, grid[k - 1].0.ln(), (ck.ln(), zk), grid[k + 1].0.ln(), 1e-6, 60)?;
    Ok(if z > zk { (x.exp(), z) } else { (ck, zk) })
}

/// The moment damping of the interfaces `key` (comma-separated names or `i-j`) that gives the
/// measured mode's damping (module docs).
pub fn modal_damping(model: &Model, key: &str, t: &ModalTarget) -> crate::Result<ModalDamping> {
    let bad =
        |name: &str, value: f64, expected: &str| crate::Error::InvalidArgument { name: name.into(), value: crate::io::num(value), expected: expected.into() };
    if !(t.frequency_hz > 0.0 && t.frequency_hz.is_finite()) {
        return Err(bad("frequency", t.frequency_hz, "the measured frequency of the mode, > 0 Hz"));
    }
    if !(t.damping_ratio > 0.0 && t.damping_ratio < 1.0) {
        return Err(bad("damping ratio", t.damping_ratio, "the measured damping ratio, between 0 and 1"));
    }
    let (lo, hi) = t.c_range;
    if !(lo > 0.0 && lo.is_finite()) {
        return Err(bad("c-min (the lower bound of the moment damping)", lo, "a finite moment damping > 0"));
    }
    if !(hi > lo && hi.is_finite()) {
        return Err(bad("c-max (the upper bound of the moment damping)", hi, "a finite moment damping above the lower bound"));
    }
    let idx = calibrated_interfaces(model, key)?;
    let base = mode_there(model, &idx, 0.0, t, None)?;
    let z0 = base.damping_ratio;
    // dζ/dC at 0: from the C that changes ζ by about 1e-6 (scaled from the lower bound's
    // change, far above the eigen-solver's round-off and far inside the linear range), checked
    // linear at a tenth of it
    let from = Some((base.vector.as_slice(), base.frequency_hz));
    let dz = |c: f64| mode_there(model, &idx, c, t, from).map(|m| m.damping_ratio - z0);
    let d_lo = dz(lo)?;
    let h = if d_lo.abs() > 0.0 { (lo * 1e-6 / d_lo.abs()).clamp(1e-3 * lo, hi) } else { lo };
    let (s1, s10) = (dz(h)? / h, dz(0.1 * h)? / (0.1 * h));
    let mut notes = Vec::new();
    if (s1 - s10).abs() > 1e-2 * s1.abs().max(s10.abs()) {
        notes.push(format!("ζ is not linear in C below {h:.3e} N·m·s/rad (slopes {s10:.4e} and {s1:.4e}); eq. 1's first order is uncertain"));
    }
    let sensitivity = s1;
    let first_order = (sensitivity > 0.0 && t.damping_ratio > z0).then(|| (t.damping_ratio - z0) / sensitivity);
    // the curve over the range, the mode followed by its shape
    let decades = (hi / lo).log10();
    let points = (4.0 * decades).ceil().max(1.0) as usize;
    // (C, the mode) at each grid point
    let mut grid: Vec<(f64, Mode)> = Vec::with_capacity(points + 1);
    for k in 0..=points {
        let c = lo * (hi / lo).powf(k as f64 / points as f64);
        let prev = grid.last().map_or(&base, |g| &g.1);
        let Some(m) = mode_at(model, &idx, c, t, Some((&prev.vector, prev.frequency_hz)))? else {
            notes.push(format!(
                "above C = {c:.3e} N·m·s/rad the mode is no longer an oscillatory mode of its own (overdamped, or merged into another): the search stops there"
            ));
            break;
        };
        grid.push((c, m));
    }
    let curve: Vec<(f64, f64, f64)> = grid.iter().map(|(c, m)| (*c, m.damping_ratio, m.frequency_hz)).collect();
    if curve.is_empty() {
        return Err(crate::Error::NoResult {
            analysis: "modal-damping",
            why: format!("the mode is lost already at the lower bound {lo:.3e} N·m·s/rad; lower it"),
        });
    }
    let points = curve.len() - 1;
    let (max_at, max_z) = maximum(model, &idx, t, &grid)?;
    let mut solutions = Vec::new();
    let crossing = |a: f64, b: f64| (a - t.damping_ratio) * (b - t.damping_ratio) <= 0.0;
    if z0 < t.damping_ratio && curve[0].1 > t.damping_ratio {
        notes.push(format!("the measured ζ is reached below the lower bound {lo:.3e} N·m·s/rad, which gives ζ = {:.5}; lower the bound", curve[0].1));
    }
    for k in 0..points {
        let (a, b) = (curve[k], curve[k + 1]);
        if !crossing(a.1, b.1) || a.1 == b.1 {
            continue;
        }
        // the root of ζ(ln C) − ζ* in the bracket (Illinois), the mode followed from its lower end
        let from = (&grid[k].1.vector, grid[k].1.frequency_hz);
        let mut freq = a.2;
        let excess = |ln_c: f64| -> crate::Result<f64> {
            let m = mode_there(model, &idx, ln_c.exp(), t, Some((from.0.as_slice(), from.1)))?;
            freq = m.frequency_hz;
            Ok(m.damping_ratio - t.damping_ratio)
        };
        let (lo_end, hi_end) = ((a.0.ln(), a.1 - t.damping_ratio), (b.0.ln(), b.1 - t.damping_ratio));
        let (neg, pos) = if lo_end.1 <= 0.0 { (lo_end, hi_end) } else { (hi_end, lo_end) };
        let ((n, p), _) = crate::root::illinois(excess, neg, pos, |x, y| (x - y).abs() < 1e-6, 60)?;
        solutions.push(ModalSolution { moment_damping: (0.5 * (n + p)).exp(), frequency_hz: freq });
    }
    if t.damping_ratio <= z0 {
        notes.push(format!("the mode is already damped ζ₀ = {z0:.5} without the interface's damping, at or above the measured {:.5}", t.damping_ratio));
    } else if solutions.is_empty() {
        notes.push(format!(
            "no moment damping in {lo:.3e}..{hi:.3e} N·m·s/rad gives ζ = {:.5}: the most this interface gives the mode is ζ = {max_z:.5} at C = {max_at:.4e} N·m·s/rad (more C locks the interface)",
            t.damping_ratio
        ));
    }
    Ok(ModalDamping {
        connection: key.to_string(),
        speed_rpm: t.speed_rpm,
        free_free: t.free_free,
        target_frequency_hz: t.frequency_hz,
        target_damping_ratio: t.damping_ratio,
        mode_frequency_hz: base.frequency_hz,
        mode_damping_ratio: z0,
        sensitivity,
        first_order,
        solutions,
        max_damping_ratio: max_z,
        max_at,
        curve,
        notes,
    })
}
