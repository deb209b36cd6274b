//! Undamped critical speed map: synchronous critical speeds versus bearing stiffness.
//!
//! For each stiffness `k` of a logarithmic sweep every `[[bearing]]` (or the chosen ones) is
//! replaced by an isotropic, undamped `kxx = kyy = k` without cross-coupling; other
//! connections keep their stiffness (at 0 rpm), all damping is dropped. A synchronous critical
//! speed is a speed Ω at which a whirl at `λ = iΩ` solves
//! `(−Ω² M + iΩ·Ω G + K) q = 0`, i.e. the generalized problem `K q = Ω² (M − iG) q`
//! (Friswell §5.8, undamped critical speeds). Massless coordinates are condensed statically,
//! exactly (they carry neither mass nor gyroscopic terms). Real positive eigenvalues `μ = Ω²`
//! are the criticals; their whirl (forward/backward) comes from the mode shape. Each forward
//! critical is followed from one stiffness to the next by its shape (MAC,
//! [`crate::analysis::modes::match_by_mac`]), so that a line of the map is one mode, not the
//! n-th lowest root; the bearings' own kxx and kyy versus speed are returned to overlay.
//!
//! **Continuity.** Along one mode `μ = Ω²` grows with the bearing stiffness k, and at most in
//! proportion: `dμ/dk = qᴴ B q / qᴴ (M − iG) q ≤ μ/k` with `K = K_s + k B`, `K_s ≥ 0` (a forward
//! mode has `qᴴ (M − iG) q > 0`). A line's continuation is matched only within that bound, and a
//! step from k₀ to k₁ over which a followed line falls, or finds no continuation at most
//! `√(k₁/k₀)` above it, has lost its mode: where two modes veer, their shapes trade places
//! within a step. Such a step is halved (in log k) until every line keeps the bound or the step
//! is down to [`MIN_STEP`], where the line's identity is lost and the result's warnings say at
//! which stiffness; the map then has the extra stiffness points.

use std::sync::Arc;

use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::prelude::*;
use serde::Serialize;

use crate::analysis::modes::{Orbit, Whirl};
use crate::assembly::{AssemblyOptions, System};
use crate::model::law::Tabulated;
use crate::model::{ConnectionKind, Model};
use crate::solver::state::pick;
use crate::units::rad_to_rpm;

/// Critical speeds versus bearing stiffness.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalMap {
    /// swept bearing stiffness, N/m
    pub stiffness: Vec<f64>,
    /// forward synchronous critical speeds (rpm): `forward_rpm[p][k]` is mode k (followed from
    /// stiffness to stiffness by its shape, MAC) at stiffness p; null where the mode has no
    /// critical speed
    pub forward_rpm: Vec<Vec<Option<f64>>>,
    /// backward synchronous critical speeds (rpm) at each stiffness, lowest first
    pub backward_rpm: Vec<Vec<f64>>,
    /// the swept connections
    pub bearings: Vec<String>,
    /// the swept bearings' own stiffness versus speed (from their tables), to overlay: where
    /// a bearing's curve crosses a critical-speed line the rotor runs at that critical
    pub bearing_curves: Vec<BearingCurve>,
    /// where a line could not be followed continuously (module docs)
    pub warnings: Vec<String>,
}

/// A bearing's direct stiffnesses versus speed.
#[derive(Clone, Debug, Serialize)]
pub struct BearingCurve {
    /// the bearing's name
    pub name: String,
    /// speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// kxx at those speeds, N/m
    pub kxx: Vec<f64>,
    /// kyy at those speeds, N/m
    pub kyy: Vec<f64>,
}

/// One synchronous critical speed and its shape over the massive coordinates.
#[derive(Clone)]
struct Critical {
    rpm: f64,
    whirl: Whirl,
    shape: Vec<[f64; 2]>,
}

/// Synchronous undamped critical speeds (rpm) of a system: (forward, backward), lowest first.
pub fn synchronous_criticals(sys: &System, n_max: usize) -> crate::Result<(Vec<f64>, Vec<f64>)> {
    let all = synchronous(sys)?;
    let pick = |f: &dyn Fn(Whirl) -> bool| all.iter().filter(|c| f(c.whirl)).map(|c| c.rpm).take(n_max).collect();
    Ok((pick(&|w| w != Whirl::Backward), pick(&|w| w == Whirl::Backward)))
}

/// Every synchronous critical, lowest first.
fn synchronous(sys: &System) -> crate::Result<Vec<Critical>> {
    let mats = sys.at(0.0, AssemblyOptions { undamped: true, amplitude: None });
    let n = sys.n;
    let g = &sys.g.to_dense();
    let massive: Vec<usize> = (0..n).filter(|&i| (0..n).any(|k| mats.m[(i, k)] != 0.0 || g[(i, k)] != 0.0)).collect();
    let stat: Vec<usize> = (0..n).filter(|i| !massive.contains(i)).collect();
    let k = if stat.is_empty() { pick(&mats.k, &massive, &massive) } else { crate::solver::condense(&mats.k, &massive, &stat)?.0 };
    let nm = massive.len();
    let b = Mat::<c64>::from_fn(nm, nm, |i, j| c64::new(mats.m[(massive[i], massive[j])], -g[(massive[i], massive[j])]));
    let kc = Mat::<c64>::from_fn(nm, nm, |i, j| c64::new(k[(i, j)], 0.0));
    let a = b.partial_piv_lu().solve(&kc);
    let (s, u) = crate::solver::dense::eigen_complex(&a)?;
    let mut out = Vec::new();
    for (kk, mu) in s.iter().enumerate() {
        if !(mu.re > 0.0) || mu.im.abs() > 1e-6 * mu.re {
            continue;
        }
        let w = mu.re.sqrt();
        // whirl from the largest translation pair of the shape
        let (mut best, mut amp) = (None, 0.0);
        for (p, &gi) in massive.iter().enumerate() {
            let (node, comp) = sys.reduction.labels[gi];
            if comp == 0 {
                let a = u[(p, kk)].norm();
                if a > amp {
                    amp = a;
                    best = Some((p, node));
                }
            }
        }
        let whirl = match best {
            Some((p, node)) => {
                let py = massive.iter().position(|&gi| sys.reduction.labels[gi] == (node, 1));
                let x = u[(p, kk)];
                let y = py.map(|q| u[(q, kk)]).unwrap_or(c64::new(0.0, 0.0));
                Orbit::of([x.re, x.im], [y.re, y.im]).whirl()
            }
            None => Whirl::Planar,
        };
        out.push(Critical { rpm: rad_to_rpm(w), whirl, shape: (0..nm).map(|p| [u[(p, kk)].re, u[(p, kk)].im]).collect() });
    }
    out.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    Ok(out)
}

/// Sweep the stiffness of the bearings (all `[[bearing]]` when `which` is empty) over
/// `[k_lo, k_hi]` (SI) with `points` logarithmically spaced values.
pub fn critical_map(model: &Model, which: &[String], k_lo: f64, k_hi: f64, points: usize, n_modes: usize) -> crate::Result<CriticalMap> {
    let idx: Vec<usize> = if which.is_empty() {
        (0..model.connections.len()).filter(|&i| model.connections[i].kind == ConnectionKind::Bearing).collect()
    } else {
        which.iter().map(|w| model.connection_index(w)).collect::<crate::Result<_>>()?
    };
    if idx.is_empty() {
        return Err(crate::Error::NoResult {
            analysis: "critical-speed map",
            why: "the model has no [[bearing]] to sweep; name connections with --bearings".into(),
        });
    }
    let range_ok = k_lo > 0.0 && k_hi > k_lo && k_hi.is_finite();
    if !range_ok || !(2..=10_000).contains(&points) {
        return Err(crate::Error::InvalidArgument {
            name: "stiffness range".into(),
            value: format!("{}..{} N/m, {points} points", crate::error::num(k_lo), crate::error::num(k_hi)),
            expected: "need 0 < k_min < k_max (finite) and 2 to 10000 points".into(),
        });
    }
    let mut out = CriticalMap {
        stiffness: Vec::new(),
        forward_rpm: Vec::new(),
        backward_rpm: Vec::new(),
        bearings: idx.iter().map(|&i| model.connections[i].name.clone()).collect(),
        bearing_curves: idx.iter().map(|&i| bearing_curve(&model.connections[i])).collect(),
        warnings: Vec::new(),
    };
    // every critical with every swept bearing at stiffness k, lowest first
    let at = |k: f64| -> crate::Result<Vec<Critical>> {
        let mut m = model.clone();
        for &i in &idx {
            m.connections[i].law = Arc::new(Tabulated::isotropic(k, 0.0));
        }
        synchronous(&System::new(&m)?)
    };
    let backward = |all: &[Critical]| all.iter().filter(|c| c.whirl == Whirl::Backward).take(n_modes).map(|c| c.rpm).collect();
    let grid: Vec<f64> = (0..points).map(|p| k_lo * (k_hi / k_lo).powf(p as f64 / (points - 1) as f64)).collect();
    // the modes followed: the lowest `n_modes` forward criticals at the first stiffness
    let all = at(grid[0])?;
    let mut prev: Vec<Critical> = all.iter().filter(|c| c.whirl != Whirl::Backward).take(n_modes).cloned().collect();
    out.stiffness.push(grid[0]);
    out.forward_rpm.push(prev.iter().map(|c| Some(c.rpm)).collect());
    out.backward_rpm.push(backward(&all));
    for &target in &grid[1..] {
        let mut k0 = *out.stiffness.last().expect("the first stiffness");
        while k0 < target {
            let mut k1 = target;
            loop {
                let all = at(k1)?;
                let bound = (k1 / k0).sqrt() * (1.0 + 1e-6);
                let (row, next) = follow_lines(&prev, &all, n_modes, bound);
                // (a continuation above the bound is no match: such a line has none)
                let broken: Vec<usize> = (0..row.len()).filter(|&l| row[l].is_none_or(|r| r < (1.0 - 1e-6) * prev[l].rpm)).collect();
                if broken.is_empty() || k1 / k0 <= 1.0 + MIN_STEP {
                    for l in broken {
                        let to = row[l].map_or("no critical within the bound".to_string(), |r| format!("{r:.1} rpm"));
                        out.warnings.push(format!(
                            "forward line {} goes from {:.1} rpm to {to} between {:.4e} and {:.4e} N/m: its mode could not be followed there",
                            l + 1,
                            prev[l].rpm,
                            k0,
                            k1
                        ));
                    }
                    out.stiffness.push(k1);
                    out.forward_rpm.push(row);
                    out.backward_rpm.push(backward(&all));
                    prev = next;
                    k0 = k1;
                    break;
                }
                k1 = (k0 * k1).sqrt();
            }
        }
    }
    Ok(out)
}

/// The smallest stiffness step (as `k₁/k₀ − 1`) the map takes to follow a line (module docs).
pub const MIN_STEP: f64 = 1e-3;

/// The followed lines `prev` at the next stiffness, among all its criticals `all` (a nearly
/// planar mode's whirl may turn from forward to backward along its line), each continuation
/// within the factor `window` of the line's last critical speed: each line's critical speed (None
/// where it has no continuation) and the lines' criticals to follow from there.
fn follow_lines(prev: &[Critical], all: &[Critical], n_modes: usize, window: f64) -> (Vec<Option<f64>>, Vec<Critical>) {
    let top = prev.iter().map(|c| c.rpm).fold(0.0, f64::max) * window;
    let cands: Vec<&Critical> = all.iter().filter(|c| c.rpm <= top).take(4 * n_modes + 8).collect();
    let got = crate::analysis::modes::match_by_mac(
        &prev.iter().map(|c| (&c.shape[..], c.rpm)).collect::<Vec<_>>(),
        &cands.iter().map(|c| (&c.shape[..], c.rpm)).collect::<Vec<_>>(),
        Some(window),
    );
    let row = got.iter().map(|g| g.map(|(b, _)| cands[b].rpm)).collect();
    let next = prev.iter().zip(&got).map(|(p, g)| g.map_or_else(|| p.clone(), |(b, _)| cands[b].clone())).collect();
    (row, next)
}

/// A bearing's kxx and kyy over its table speeds (0 and 20 000 rpm for constants).
fn bearing_curve(c: &crate::model::Connection) -> BearingCurve {
    // a table's speeds, and a whirl table's frequencies (the synchronous curve runs along them)
    let mut speeds: Vec<f64> = c
        .law
        .tables()
        .iter()
        .flat_map(|(_, t)| {
            let mut at = t.speeds().map(<[f64]>::to_vec).unwrap_or_default();
            if let crate::model::SpeedTable::Whirl { frequencies_cpm, .. } = t {
                at.extend(frequencies_cpm);
            }
            at
        })
        .collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    if speeds.len() < 2 {
        speeds = vec![0.0, 20_000.0];
    }
    let at = |rpm: f64| c.coefficients(&crate::model::law::LinearContext { rpm, spin: 0.0, whirl: None, undamped: true, amplitude: None }).k;
    BearingCurve {
        name: c.name.clone(),
        kxx: speeds.iter().map(|&r| at(r)[0][0]).collect(),
        kyy: speeds.iter().map(|&r| at(r)[1][1]).collect(),
        speeds_rpm: speeds,
    }
}

/// The default sweep: two decades either side of the bearings' mean `kxx` at 0 rpm (1e7 N/m
/// when no bearing has one), N/m.
pub fn default_range(model: &Model) -> (f64, f64) {
    let mean = mean_bearing_stiffness(model).unwrap_or(1e7);
    (mean * 1e-2, mean * 1e2)
}

/// Mean `kxx` at 0 rpm of the model's bearings (N/m).
pub fn mean_bearing_stiffness(model: &Model) -> Option<f64> {
    let ctx = crate::model::law::LinearContext { rpm: 0.0, spin: 0.0, whirl: None, undamped: true, amplitude: None };
    let ks: Vec<f64> =
        model.connections.iter().filter(|c| c.kind == ConnectionKind::Bearing).map(|c| c.coefficients(&ctx).k[0][0]).filter(|k| *k > 0.0).collect();
    (!ks.is_empty()).then(|| ks.iter().sum::<f64>() / ks.len() as f64)
}
