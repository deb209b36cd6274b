//! Damped modes at one speed: eigenvalue, damped frequency, damping ratio, logarithmic
//! decrement, whirl direction and mode shape (theory manual §5).
//!
//! - `λ = σ + i ω_d`; damping ratio `ζ = −σ/|λ|`; log decrement `δ = 2πζ/√(1 − ζ²)`; a mode is
//!   unstable when `σ > 0` (ζ < 0, δ < 0). Reported frequencies are the damped `ω_d`.
//! - Whirl direction comes from the orbit of the node with the largest translation on a
//!   rotating shaft (on any shaft when none rotates), by [`Orbit`].
//! - Shapes are normalised so that the largest translation is 1 + 0i (the largest rotation for
//!   a pure tilt mode, whose translations are all below 1e-6 of rotation × model length; its
//!   whirl is then read from (θx, θy), which turn like (x, y)).

use serde::Serialize;

use crate::assembly::{AssemblyOptions, System};
use crate::solver;

/// Direction of a mode's orbit relative to the spin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// in the sense of the spin
    Forward,
    /// against the spin
    Backward,
    /// a straight-line orbit (|w| below [`PLANAR`])
    Planar,
}

impl Whirl {
    /// `forward`, `backward` or `planar`.
    pub fn as_str(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::Planar => "planar",
        }
    }
}

/// Planar-orbit threshold on |w| of [`Orbit::ratio`].
pub const PLANAR: f64 = 1e-3;

/// The elliptical orbit `x = Re(X e^{iωt})`, `y = Re(Y e^{iωt})` of complex amplitudes X, Y
/// (given as `[re, im]`), split into a forward circle of radius `|X + iY|/2` and a backward one
/// of radius `|X − iY|/2`. It turns from +X to +Y (forward) when `Im(X Ȳ) > 0`; the signed ratio
/// `w = 2 Im(X Ȳ)/(|X|² + |Y|²)` is +1 for a circular forward orbit and −1 for a circular
/// backward one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// the signed ratio w
    pub ratio: f64,
    /// radius of the forward-whirling part
    pub forward: f64,
    /// radius of the backward-whirling part
    pub backward: f64,
}

impl Orbit {
    /// The orbit of amplitudes X and Y.
    pub fn of(x: [f64; 2], y: [f64; 2]) -> Orbit {
        let im_xy = x[1] * y[0] - x[0] * y[1];
        let den = x[0] * x[0] + x[1] * x[1] + y[0] * y[0] + y[1] * y[1];
        Orbit {
            ratio: if den > 0.0 { 2.0 * im_xy / den } else { 0.0 },
            forward: (x[0] - y[1]).hypot(x[1] + y[0]) / 2.0,
            backward: (x[0] + y[1]).hypot(x[1] - y[0]) / 2.0,
        }
    }

    /// The whirl direction, planar when `|w| <` [`PLANAR`].
    pub fn whirl(&self) -> Whirl {
        if self.ratio.abs() < PLANAR {
            Whirl::Planar
        } else if self.ratio > 0.0 {
            Whirl::Forward
        } else {
            Whirl::Backward
        }
    }
}
/// A mode is called unstable when ζ < −STABILITY_TOL (round-off of an undamped system is
/// ~1e-13).
pub const STABILITY_TOL: f64 = 1e-9;

/// Displacement of one station in a mode: complex amplitudes `[re, im]`; translations relative
/// to the largest one (so dimensionless), rotations θx, θy in rad per metre of that largest
/// translation.
#[derive(Clone, Debug, Serialize)]
pub struct StationShape {
    /// station number
    pub station: usize,
    /// axial position, m
    pub z: f64,
    /// x translation `[re, im]`
    pub x: [f64; 2],
    /// y translation `[re, im]`
    pub y: [f64; 2],
    /// θx, rad/m
    pub theta_x: [f64; 2],
    /// θy, rad/m
    pub theta_y: [f64; 2],
}

/// One damped mode.
#[derive(Clone, Debug, Serialize)]
pub struct Mode {
    /// eigenvalue λ = [σ, ω_d] in rad/s
    pub eigenvalue: [f64; 2],
    /// damped frequency ω_d/2π, Hz
    pub frequency_hz: f64,
    /// damped frequency, cpm
    pub frequency_cpm: f64,
    /// undamped-equivalent |λ| in Hz
    pub natural_frequency_hz: f64,
    /// damping ratio ζ = −σ/|λ| (negative: unstable)
    pub damping_ratio: f64,
    /// logarithmic decrement δ = 2πζ/√(1 − ζ²)
    pub log_dec: f64,
    /// whirl direction
    pub whirl: Whirl,
    /// signed orbit ratio w (see module docs)
    pub whirl_ratio: f64,
    /// ζ ≥ −[`STABILITY_TOL`]
    pub stable: bool,
    /// the shape at every station
    pub shape: Vec<StationShape>,
    /// full node vector over (x, y, θx, θy), SI, normalised; for mode tracking
    #[serde(skip)]
    pub vector: Vec<[f64; 2]>,
}

/// All modes of a model at one speed.
#[derive(Clone, Debug, Serialize)]
pub struct ModalResult {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// oscillatory modes (ω_d > 0) by increasing damped frequency
    pub modes: Vec<Mode>,
    /// real (non-oscillatory) eigenvalues σ, rad/s; one > 0 is a divergence instability
    pub real_roots: Vec<f64>,
    /// rigid-body (zero) eigenvalues that were left out (free-free)
    pub rigid_body_modes: usize,
    /// every mode and real root stable
    pub stable: bool,
    /// held speed tables, unconverged iterations
    pub warnings: Vec<String>,
}

/// Options of a modal solve.
#[derive(Clone, Copy, Debug, Default)]
pub struct ModalOptions {
    /// what is assembled
    pub assembly: AssemblyOptions,
    /// `Some(k)`: only the `k` modes of smallest |λ| are needed, so the partial (shift-invert
    /// Arnoldi) solver may be used; `None`: every mode, full dense solver.
    pub lowest: Option<usize>,
}

/// `ζ` from an eigenvalue.
pub fn damping_ratio(sigma: f64, wd: f64) -> f64 {
    let a = (sigma * sigma + wd * wd).sqrt();
    if a == 0.0 { 0.0 } else { -sigma / a }
}

/// Logarithmic decrement `δ = 2πζ/√(1 − ζ²)`.
pub fn log_dec(zeta: f64) -> f64 {
    2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).max(1e-300).sqrt()
}

/// Eigenvalues at `rpm` only: `(σ, ω_d)` pairs with ω_d ≥ 0. Cheaper than [`analyze`]; a model
/// with hysteretic terms goes through [`analyze`]'s per-mode iteration.
pub fn eigenvalues(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<Vec<(f64, f64)>> {
    if sys.has_hysteresis() {
        let r = analyze(sys, rpm, opt)?;
        let mut v: Vec<(f64, f64)> = r.modes.iter().map(|m| (m.eigenvalue[0], m.eigenvalue[1])).collect();
        v.extend(r.real_roots.iter().map(|&s| (s, 0.0)));
        return Ok(v);
    }
    let mats = sys.at(rpm, opt.assembly);
    let sol = solver::solve(&mats, false).map_err(|e| e.at_speed(rpm))?;
    Ok(sol.pairs.iter().map(|p| (p.lambda.re, p.lambda.im)).collect())
}

/// |λ| below this fraction of the largest |λ| is a rigid-body (zero) eigenvalue.
pub const RIGID: f64 = 1e-7;

/// Modes of one solved pencil: (oscillatory modes by frequency, real roots, rigid-body count).
fn modes_of(sys: &System, sol: &solver::Eigensolution) -> (Vec<Mode>, Vec<f64>, usize) {
    let model = sys.model();
    let lmax = sol.pairs.iter().map(|p| p.lambda.norm()).fold(0.0, f64::max);
    let mut modes = Vec::new();
    let mut real_roots = Vec::new();
    let mut rigid = 0;
    for p in &sol.pairs {
        let (s, w) = (p.lambda.re, p.lambda.im);
        if p.lambda.norm() <= RIGID * lmax {
            rigid += 1;
            continue;
        }
        // ω_d below 1e-3 |λ| (ζ > 0.9999995) is an overdamped, real root: a real double root
        // that round-off split into a complex pair is not a vibration mode
        if w <= 1e-3 * p.lambda.norm() {
            real_roots.push(s);
            continue;
        }
        let (fr, fi) = sys.expand(&p.re, &p.im);
        modes.push(make_mode(model, s, w, &fr, &fi));
    }
    modes.sort_by(|a, b| a.eigenvalue[1].total_cmp(&b.eigenvalue[1]));
    real_roots.sort_by(|a, b| b.total_cmp(a));
    (modes, real_roots, rigid)
}

/// Signed whirl frequency of a mode: +ω_d forward, −ω_d backward.
fn signed_whirl(m: &Mode) -> f64 {
    if m.whirl_ratio < 0.0 { -m.eigenvalue[1] } else { m.eigenvalue[1] }
}

/// Damped modes at `rpm`.
///
/// With hysteretic terms (a shaft `loss_factor`, a `hysteretic` interface) each of the lowest
/// modes (`opt.lowest`, default 12) is iterated: its equivalent viscous damping is set for its
/// own signed whirl frequency Ω, the pencil solved, the mode found again by MAC, Ω updated,
/// until Ω changes by less than 1e-9 relative (at most 40 passes; a mode that has not
/// converged is reported with a warning). The modes are those of the base pencil without the
/// hysteretic terms to start with.
///
/// ```
/// use whirl::analysis::modes::{analyze, ModalOptions};
/// let m = whirl::io::model_file::load(std::path::Path::new("examples/friswell_5_9_1.toml")).unwrap();
/// let sys = whirl::assembly::System::new(&m).unwrap();
/// let r = analyze(&sys, 0.0, ModalOptions::default()).unwrap();
/// // Friswell et al. 2010, Example 5.9.1: the first natural frequency at rest is 86.66 rad/s
/// assert!((r.modes[0].eigenvalue[1] - 86.66).abs() < 0.01);
/// assert!(r.stable);
/// ```
pub fn analyze(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<ModalResult> {
    let mut warnings = sys.model().check_speed(rpm)?;
    let mats = sys.at(rpm, opt.assembly);
    let sol = match opt.lowest {
        Some(k) if !sys.has_hysteresis() => solver::solve_lowest(&mats, k).map_err(|e| e.at_speed(rpm))?,
        _ => solver::solve(&mats, true).map_err(|e| e.at_speed(rpm))?,
    };
    let (mut modes, mut real_roots, rigid) = modes_of(sys, &sol);
    if sys.has_hysteresis() && !opt.assembly.undamped {
        let n = opt.lowest.unwrap_or(12).min(modes.len());
        let mut out = Vec::with_capacity(n);
        let mut roots = Vec::new();
        for start in modes.iter().take(n) {
            let mut cur = start.clone();
            let mut converged = false;
            for _ in 0..40 {
                let m2 = sys.at_whirl(rpm, opt.assembly, signed_whirl(&cur));
                let (ms, rr, _) = modes_of(sys, &solver::solve(&m2, true).map_err(|e| e.at_speed(rpm))?);
                let Some(next) = ms.iter().max_by(|a, b| mac(&a.vector, &cur.vector).total_cmp(&mac(&b.vector, &cur.vector))) else { break };
                let done = (signed_whirl(next) - signed_whirl(&cur)).abs() <= 1e-9 * next.eigenvalue[1];
                cur = next.clone();
                if roots.is_empty() {
                    roots = rr;
                }
                if done {
                    converged = true;
                    break;
                }
            }
            if !converged {
                warnings.push(format!("hysteretic iteration of the mode near {:.1} cpm did not converge in 40 passes", cur.frequency_cpm));
            }
            out.push(cur);
        }
        out.sort_by(|a, b| a.eigenvalue[1].total_cmp(&b.eigenvalue[1]));
        modes = out;
        real_roots = roots;
    }
    if let Some(k) = opt.lowest {
        modes.truncate(k.max(1));
    }
    let lmax = modes.iter().map(|m| m.eigenvalue[0].hypot(m.eigenvalue[1])).fold(0.0, f64::max);
    let stable = modes.iter().all(|m| m.stable) && real_roots.iter().all(|&s| s <= STABILITY_TOL * lmax);
    Ok(ModalResult { speed_rpm: rpm, modes, real_roots, rigid_body_modes: rigid, stable, warnings })
}

fn make_mode(model: &crate::Model, s: f64, w: f64, fr: &[f64], fi: &[f64]) -> Mode {
    use std::f64::consts::PI;
    let nn = model.nodes.len();
    // physical node vector (x, y, θx, θy) = (x, y, −sy, sx)
    let mut v: Vec<[f64; 2]> = Vec::with_capacity(4 * nn);
    for n in 0..nn {
        let b = 4 * n;
        v.push([fr[b], fi[b]]);
        v.push([fr[b + 1], fi[b + 1]]);
        v.push([-fr[b + 3], -fi[b + 3]]);
        v.push([fr[b + 2], fi[b + 2]]);
    }
    // Reference kind: translations, unless the mode is a pure tilt (every translation below
    // 1e-6 of the largest rotation times the model's length), then rotations.
    let z0 = model.nodes.iter().map(|n| n.z).fold(f64::INFINITY, f64::min);
    let z1 = model.nodes.iter().map(|n| n.z).fold(f64::NEG_INFINITY, f64::max);
    let span = (z1 - z0).max(1e-9);
    fn largest(v: &[[f64; 2]], comps: [usize; 2], nodes: &mut dyn Iterator<Item = usize>) -> (usize, f64) {
        let mut best = (0usize, 0.0f64);
        for n in nodes {
            for c in comps {
                let a = v[4 * n + c][0].hypot(v[4 * n + c][1]);
                if a > best.1 {
                    best = (4 * n + c, a);
                }
            }
        }
        best
    }
    let t = largest(&v, [0, 1], &mut (0..nn));
    let r = largest(&v, [2, 3], &mut (0..nn));
    let comps = if t.1 >= 1e-6 * r.1 * span { [0, 1] } else { [2, 3] };
    let reference = if comps[0] == 0 { t } else { r };
    if reference.1 > 0.0 {
        let [a, b] = v[reference.0];
        let d = a * a + b * b;
        for z in v.iter_mut() {
            let [c, e] = *z;
            // (c + ie) / (a + ib)
            *z = [(c * a + e * b) / d, (e * a - c * b) / d];
        }
    }
    // whirl at the node with the largest amplitude of that kind among the rotating shafts'
    // nodes (the rotor's orbit; a foundation's orbit says nothing about the rotor's whirl), or
    // among all nodes when no shaft rotates. (θx, θy) turn like (x, y).
    let rotating = |n: usize| model.shafts[model.nodes[n].shaft].spin_ratio != 0.0;
    let any_rot = (0..nn).any(rotating);
    let node = largest(&v, comps, &mut (0..nn).filter(|&n| !any_rot || rotating(n))).0 / 4;
    let orbit = Orbit::of(v[4 * node + comps[0]], v[4 * node + comps[1]]);
    let (ratio, whirl) = (orbit.ratio, orbit.whirl());
    let zeta = damping_ratio(s, w);
    let shape = (1..=model.n_stations())
        .map(|st| {
            let n = model.node_of_station(st);
            StationShape { station: st, z: model.nodes[n].z, x: v[4 * n], y: v[4 * n + 1], theta_x: v[4 * n + 2], theta_y: v[4 * n + 3] }
        })
        .collect();
    Mode {
        eigenvalue: [s, w],
        frequency_hz: w / (2.0 * PI),
        frequency_cpm: w * 30.0 / PI,
        natural_frequency_hz: s.hypot(w) / (2.0 * PI),
        damping_ratio: zeta,
        log_dec: log_dec(zeta),
        whirl,
        whirl_ratio: ratio,
        stable: zeta >= -STABILITY_TOL,
        shape,
        vector: v,
    }
}

/// Modal assurance criterion of two complex shapes, `|φ₁ᴴφ₂|² / (|φ₁|²|φ₂|²)`.
pub fn mac(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let (mut re, mut im, mut na, mut nb) = (0.0, 0.0, 0.0, 0.0);
    for (p, q) in a.iter().zip(b) {
        // conj(p) q
        re += p[0] * q[0] + p[1] * q[1];
        im += p[0] * q[1] - p[1] * q[0];
        na += p[0] * p[0] + p[1] * p[1];
        nb += q[0] * q[0] + q[1] * q[1];
    }
    if na == 0.0 || nb == 0.0 { 0.0 } else { (re * re + im * im) / (na * nb) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_dec_of_small_damping() {
        let z = 0.01;
        assert!((log_dec(z) - 2.0 * std::f64::consts::PI * z / (1.0f64 - 1e-4).sqrt()).abs() < 1e-15);
        assert!(log_dec(-0.01) < 0.0);
    }

    #[test]
    fn mac_is_phase_invariant() {
        let a = [[1.0, 0.0], [0.0, 1.0]];
        let b = [[0.0, 2.0], [-2.0, 0.0]]; // 2i · a
        assert!((mac(&a, &b) - 1.0).abs() < 1e-15);
        let c = [[1.0, 0.0], [0.0, -1.0]];
        assert!(mac(&a, &c) < 1e-15);
    }
}
