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
    /// one of a repeated eigenvalue's modes (an isotropic rotor at rest): any combination of
    /// the pair is a mode, so neither has a whirl direction of its own ([`REPEATED`])
    Unresolved,
}

impl Whirl {
    /// `forward`, `backward` or `planar`.
    pub fn as_str(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::Planar => "planar",
            Whirl::Unresolved => "unresolved",
        }
    }
}

/// Planar-orbit threshold on |w| of [`Orbit::ratio`].
pub const PLANAR: f64 = 1e-3;

/// Two modes whose eigenvalues differ by less than this fraction of |λ| are one repeated
/// eigenvalue: their whirl is [`Whirl::Unresolved`] (the solver's round-off on a double
/// eigenvalue is near 1e-13; a gyroscopic split at 1 rpm is near 1e-5).
pub const REPEATED: f64 = 1e-8;

/// Label the modes of a repeated eigenvalue [`Whirl::Unresolved`] (adjacent in damped
/// frequency).
fn mark_repeated(modes: &mut [Mode]) {
    let mut order: Vec<usize> = (0..modes.len()).collect();
    order.sort_by(|&a, &b| modes[a].eigenvalue[1].total_cmp(&modes[b].eigenvalue[1]));
    for w in order.windows(2) {
        if same_root(&modes[w[1]], &modes[w[0]], REPEATED) {
            modes[w[0]].whirl = Whirl::Unresolved;
            modes[w[1]].whirl = Whirl::Unresolved;
        }
    }
}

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
/// The floor of the round-off allowance on ζ ([`zeta_tolerance`]).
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
    /// ζ ≥ −[`zeta_tolerance`] (or the model is neutral)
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
    /// vibration modes (ζ ≤ [`OVERDAMPED`]) by increasing damped frequency; numbered from 1 in
    /// this order by every command
    pub modes: Vec<Mode>,
    /// roots that do not vibrate: real eigenvalues and complex ones with ζ > [`OVERDAMPED`], as
    /// `[σ, ω_d]` in rad/s; one with σ > 0 is a divergence instability
    pub overdamped_roots: Vec<[f64; 2]>,
    /// rigid-body (zero) eigenvalues that were left out (free-free)
    pub rigid_body_modes: usize,
    /// the model is conservative at this speed (no damping, symmetric positive definite
    /// stiffness): every eigenvalue is on the imaginary axis, and ζ is reported as 0
    pub neutral: bool,
    /// every mode and root stable (or neutral)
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

/// The round-off allowance on ζ of an eigenvalue of magnitude `abs_lambda` from a state
/// matrix of norm `scale` (`‖A‖∞`): a backward-stable eigen-solver's σ is wrong by about
/// `ε ‖A‖` times the eigenvalue's condition number, so a mode is called unstable only when
/// `ζ < −max(STABILITY_TOL, 1e3 ε ‖A‖ / |λ|)` (theory manual §5.2; the factor 1e3 allows for
/// the conditioning of near-repeated eigenvalues).
pub fn zeta_tolerance(abs_lambda: f64, scale: f64) -> f64 {
    STABILITY_TOL.max(1e3 * f64::EPSILON * scale / abs_lambda)
}

/// ζ above which a root does not vibrate: its amplitude falls by more than e^140 in a cycle.
pub const OVERDAMPED: f64 = 0.999;

/// Whether the root σ + iω_d is a vibration mode: ζ ≤ [`OVERDAMPED`] and ω_d above 1e-3 |λ|
/// (a real double root that round-off split into a complex pair is not a vibration mode either:
/// ω_d below 1e-3 |λ| means ζ > 0.9999995).
pub fn is_vibration(sigma: f64, wd: f64) -> bool {
    damping_ratio(sigma, wd) <= OVERDAMPED && wd > 1e-3 * sigma.hypot(wd)
}

/// The eigenvalues at one speed, for the threshold search (see [`eigenvalues`]).
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// `(σ, ω_d)` of every finite, non-rigid eigenvalue with ω_d ≥ 0, rad/s
    pub roots: Vec<(f64, f64)>,
    /// `‖A‖∞` of the state matrix, for [`zeta_tolerance`]
    pub scale: f64,
    /// the model is conservative here ([`System::conservative_at`])
    pub neutral: bool,
}

impl Spectrum {
    /// The instability margin `max_k (−ζ_k − tol_k)`: positive when some root is unstable by
    /// more than its round-off allowance; `−STABILITY_TOL` for a neutral model.
    pub fn margin(&self) -> f64 {
        if self.neutral {
            return -STABILITY_TOL;
        }
        self.roots
            .iter()
            .map(|&(s, w)| {
                let a = s.hypot(w);
                s / a - zeta_tolerance(a, self.scale)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// `max_k (−ζ_k)` without the round-off allowance: its zero is where the least-stable root
    /// crosses ζ = 0 (the threshold's root, once [`Spectrum::margin`] has bracketed it beyond the
    /// allowance); `−STABILITY_TOL` for a neutral model.
    pub fn margin_from_zero(&self) -> f64 {
        if self.neutral {
            return -STABILITY_TOL;
        }
        self.roots.iter().map(|&(s, w)| s / s.hypot(w)).fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The spins (rad/s) of the shafts that carry an amplitude-dependent (friction) interface, when
/// the laws are linearized at an amplitude: a root whirling at one of them (within 1e-4) is a
/// stuck joint turning with its shaft, which friction neither feeds nor damps (its describing
/// function has no slip rate there) — no whirl of the friction's making, left out of the
/// margins of [`crate::analysis::threshold`] and [`crate::analysis::limit_cycle`].
pub fn stuck_spins(sys: &System, rpm: f64, opt: ModalOptions) -> Vec<f64> {
    if opt.assembly.amplitude.is_none() {
        return Vec::new();
    }
    let m = sys.model();
    m.connections
        .iter()
        .filter(|c| c.law.amplitude_dependent())
        .map(|c| (crate::units::rpm_to_rad(rpm) * m.shafts[m.shaft_of_station(c.i)].spin_ratio).abs())
        .collect()
}

/// Whether a root whirling at `w` (rad/s) is one of the stuck joints of [`stuck_spins`].
pub fn is_stuck(w: f64, spins: &[f64]) -> bool {
    spins.iter().any(|&s| (w.abs() - s).abs() <= 1e-4 * s)
}

/// Eigenvalues at `rpm` only. Cheaper than [`analyze`]; a model with hysteretic terms goes
/// through [`analyze`]'s per-mode iteration.
pub fn eigenvalues(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<Spectrum> {
    if sys.whirl_dependent() {
        let r = analyze(sys, rpm, opt)?;
        let mut roots: Vec<(f64, f64)> = r.modes.iter().map(|m| (m.eigenvalue[0], m.eigenvalue[1])).collect();
        roots.extend(r.overdamped_roots.iter().map(|e| (e[0], e[1])));
        return Ok(Spectrum { roots, scale: r.modes.iter().map(|m| m.eigenvalue[0].hypot(m.eigenvalue[1])).fold(0.0, f64::max), neutral: false });
    }
    check_speed_value(rpm)?;
    check_linearizable(sys, opt)?;
    solver::check_dense(sys.n)?;
    let mats = sys.at(rpm, opt.assembly);
    let sol = solver::solve(&mats, false).map_err(|e| e.at_speed(rpm))?;
    let roots = finite_roots(sys, &sol, rpm)?.0.iter().map(|(_, p)| (p.lambda.re, p.lambda.im)).collect();
    Ok(Spectrum { roots, scale: sol.scale, neutral: sys.conservative_at(rpm, opt.assembly) })
}

/// Whether the lowest modes of `sys` come from the sparse solver when only they are asked for:
/// more than [`SolverParams::dense_up_to`](solver::SolverParams::dense_up_to) coordinates and no hysteretic terms (whose per-mode
/// iteration solves the whole pencil).
pub fn sparse_path(sys: &System) -> bool {
    sys.n > solver::SolverParams::DEFAULT.dense_up_to && !sys.whirl_dependent()
}

/// The eigenvalues of the `k` modes of smallest |λ| at `rpm` (the sparse solver,
/// [`solver::solve_lowest`]), as a [`Spectrum`] whose scale is that solve's. For a model
/// without hysteretic terms; the threshold search follows these between full checks.
pub fn lowest_spectrum(sys: &System, rpm: f64, opt: ModalOptions, k: usize) -> crate::Result<Spectrum> {
    Ok(lowest_with_vectors(sys, rpm, opt, k)?.0)
}

/// [`lowest_spectrum`] with each root's eigenpair `(λ, q)`, q over the model's coordinates, in
/// the order of [`Spectrum::roots`]: where a mode following starts ([`crate::solver::follow`]).
pub fn lowest_with_vectors(sys: &System, rpm: f64, opt: ModalOptions, k: usize) -> crate::Result<(Spectrum, Vec<solver::follow::Pair>)> {
    check_speed_value(rpm)?;
    check_linearizable(sys, opt)?;
    let sol = solver::solve_lowest(&sys.sparse_at(rpm, opt.assembly), k).map_err(|e| e.at_speed(rpm))?;
    let keep = finite_roots(sys, &sol, rpm)?.0;
    let roots = keep.iter().map(|(_, p)| (p.lambda.re, p.lambda.im)).collect();
    let pairs = keep.iter().map(|(_, p)| (p.lambda, p.vector())).collect();
    Ok((Spectrum { roots, scale: sol.scale, neutral: sys.conservative_at(rpm, opt.assembly) }, pairs))
}

/// The mode of an eigenvalue λ at `rpm` already found by a dense solve with state-matrix norm
/// `scale` ([`Spectrum`]), its shape by inverse iteration on the sparse matrices
/// ([`solver::solve_pair`]) instead of a second dense solve with every vector. `None` for a
/// model with hysteretic terms (whose modes are iterated), for a root that is not a vibration
/// mode, or when the inverse iteration fails its residual check: the caller then solves in full.
pub fn mode_of_eigenvalue(sys: &System, rpm: f64, opt: ModalOptions, lambda: (f64, f64), scale: f64) -> crate::Result<Option<Mode>> {
    if sys.whirl_dependent() {
        return Ok(None);
    }
    check_speed_value(rpm)?;
    check_linearizable(sys, opt)?;
    let Some(sol) = solver::solve_pair(&sys.sparse_at(rpm, opt.assembly), faer::c64::new(lambda.0, lambda.1), scale) else { return Ok(None) };
    Ok(modes_of(sys, &sol, rpm)?.0.into_iter().next())
}

/// A model the linear analyses can solve as asked: a law without a small-amplitude
/// linearization (a pure Coulomb slider sticks: a rigid joint) needs an amplitude.
fn check_linearizable(sys: &System, opt: ModalOptions) -> crate::Result<()> {
    if opt.assembly.amplitude.is_none() {
        linearizable(
            sys.model(),
            "use `whirl limit-cycle` or `threshold --amplitude` (amplitude-dependent), or a friction law with a stiffness for the stuck joint (docs/model-format.md, friction interfaces)",
        )?;
    }
    Ok(())
}

/// Every connection of `model` has a small-amplitude linearization; otherwise an error naming
/// the first that has none (a pure Coulomb joint sticks) and pointing to `alternative`.
pub fn linearizable(model: &crate::Model, alternative: &str) -> crate::Result<()> {
    match model.connections.iter().find(|c| !c.law.linear_at_small_amplitude()) {
        Some(c) => Err(crate::Error::WrongConnection {
            connection: c.name.clone(),
            problem: format!("its {} law has no small-amplitude linearization (the joint sticks); {alternative}", c.law.name()),
        }),
        None => Ok(()),
    }
}

/// A speed grid the sweeps accept — non-empty, finite, ≥ 0 and strictly increasing rpm — and its
/// two ends.
pub fn check_speed_grid(speeds: &[f64]) -> crate::Result<(f64, f64)> {
    if speeds.is_empty() || speeds.windows(2).any(|w| !(w[1] > w[0])) || !speeds.iter().all(|s| s.is_finite() && *s >= 0.0) {
        return Err(crate::Error::invalid("speeds", format!("{} speeds", speeds.len()), "a non-empty list of finite, strictly increasing speeds ≥ 0 rpm"));
    }
    Ok((speeds[0], speeds[speeds.len() - 1]))
}

/// A speed the analyses accept: finite and ≥ 0 rpm.
fn check_speed_value(rpm: f64) -> crate::Result<()> {
    if rpm.is_finite() && rpm >= 0.0 {
        Ok(())
    } else {
        Err(crate::Error::InvalidArgument { name: "speed".into(), value: crate::error::num(rpm), expected: "a finite speed ≥ 0 rpm".into() })
    }
}

/// |λ| below this fraction of the largest |λ| is a rigid-body (zero) eigenvalue — in a model
/// that has rigid-body modes by the one rule of [`crate::assembly::constraint::rigid_body_count`];
/// in any other model no eigenvalue is left out.
pub const RIGID: f64 = 1e-7;

/// The eigenpairs that count (finite, not rigid-body) and how many rigid-body ones were left
/// out; an error when an eigenvalue is not finite or none is left.
fn finite_roots<'a>(sys: &System, sol: &'a solver::Eigensolution, rpm: f64) -> crate::Result<(Vec<(usize, &'a solver::Eigenpair)>, usize)> {
    if let Some(p) = sol.pairs.iter().find(|p| !(p.lambda.re.is_finite() && p.lambda.im.is_finite())) {
        return Err(crate::Error::EigenSolver {
            speed_rpm: Some(rpm),
            detail: format!("a non-finite eigenvalue {}; check the model for extreme values", p.lambda),
        });
    }
    let lmax = sol.pairs.iter().map(|p| p.lambda.norm()).fold(0.0, f64::max);
    let tiny = |p: &solver::Eigenpair| p.lambda.norm() <= RIGID * lmax;
    type Indexed<'b> = Vec<(usize, &'b solver::Eigenpair)>;
    let (keep, rigid): (Indexed, Indexed) = if sol.pairs.iter().any(tiny) && sys.rigid_body_modes() > 0 {
        sol.pairs.iter().enumerate().partition(|(_, p)| !tiny(p))
    } else {
        (sol.pairs.iter().enumerate().collect(), Vec::new())
    };
    if keep.is_empty() {
        return Err(crate::Error::NoResult { analysis: "eigen-solve", why: format!("no finite, non-rigid eigenvalue at {rpm} rpm") });
    }
    Ok((keep, rigid.len()))
}

/// Modes of one solved pencil: (vibration modes by frequency, overdamped roots, rigid-body count).
fn modes_of(sys: &System, sol: &solver::Eigensolution, rpm: f64) -> crate::Result<(Vec<Mode>, Vec<[f64; 2]>, usize)> {
    let (modes, roots, rigid) = indexed_modes_of(sys, sol, rpm)?;
    Ok((modes.into_iter().map(|(m, _)| m).collect(), roots, rigid))
}

/// Modes, each with the index of its pair in the solution.
type IndexedModes = Vec<(Mode, usize)>;

/// [`modes_of`] with each mode's pair index in `sol.pairs`.
fn indexed_modes_of(sys: &System, sol: &solver::Eigensolution, rpm: f64) -> crate::Result<(IndexedModes, Vec<[f64; 2]>, usize)> {
    let model = sys.model();
    let (keep, rigid) = finite_roots(sys, sol, rpm)?;
    let mut modes = Vec::new();
    let mut roots = Vec::new();
    for (index, p) in keep {
        let (s, w) = (p.lambda.re, p.lambda.im);
        let tol = zeta_tolerance(p.lambda.norm(), sol.scale);
        if !is_vibration(s, w) {
            roots.push([s, w]);
            continue;
        }
        let (fr, fi) = sys.expand(&p.re, &p.im);
        modes.push((make_mode(model, s, w, tol, &fr, &fi), index));
    }
    modes.sort_by(|a, b| a.0.eigenvalue[1].total_cmp(&b.0.eigenvalue[1]));
    roots.sort_by(|a, b| b[0].total_cmp(&a[0]));
    Ok((modes, roots, rigid))
}

/// The modes of eigenpairs followed to `rpm` ([`crate::solver::follow`]), in their order: what
/// [`analyze`] makes of each solved pair (ζ's round-off allowance from `scale`, the norm of the
/// last full solve, [`Spectrum::scale`]; ζ = 0 on a conservative model). `None` when one of them
/// is no longer a vibration mode ([`is_vibration`]): the caller then solves in full.
pub fn modes_of_followed(sys: &System, rpm: f64, opt: ModalOptions, pairs: &[solver::follow::Followed], scale: f64) -> Option<Vec<Mode>> {
    let neutral = sys.conservative_at(rpm, opt.assembly);
    let mut out = Vec::with_capacity(pairs.len());
    for solver::follow::Followed { lambda: l, vector: q, .. } in pairs {
        if !is_vibration(l.re, l.im) {
            return None;
        }
        let (re, im): (Vec<f64>, Vec<f64>) = q.iter().map(|z| (z.re, z.im)).unzip();
        let (fr, fi) = sys.expand(&re, &im);
        let mut m = make_mode(sys.model(), l.re, l.im, zeta_tolerance(l.norm(), scale), &fr, &fi);
        if neutral {
            neutralize(&mut m);
        }
        out.push(m);
    }
    mark_repeated(&mut out);
    Some(out)
}

/// A mode of a conservative model: exactly imaginary by energy conservation, so what the
/// solver left of σ is round-off.
fn neutralize(m: &mut Mode) {
    m.eigenvalue[0] = 0.0;
    m.damping_ratio = 0.0;
    m.log_dec = 0.0;
    m.stable = true;
}

/// Whether a mode `c` is one that another start has already converged to (in `out`): two
/// starts from a repeated pair of the base pencil would otherwise both find one of its
/// successors, and the other would be lost.
fn taken(out: &[Mode], c: &Mode) -> bool {
    out.iter().any(|o| same_root(o, c, REPEATED_WHIRL) && mac(&o.vector, &c.vector) > 0.9)
}

/// One mode's whirl iteration (theory manual §5.3) with a full solve of the pencil at its whirl
/// each pass, the mode found again by MAC among the roots no other start has converged to; a
/// nearly planar mode whose whirl flips from pass to pass keeps the less stable of its cycle.
fn whirl_iteration_solved(sys: &System, rpm: f64, opt: ModalOptions, start: &Mode, out: &[Mode], warnings: &mut Vec<String>) -> crate::Result<Mode> {
    let mut cur = start.clone();
    let mut converged = false;
    // the signed whirl two passes back, to see the iteration cycle
    let mut before: Option<f64> = None;
    for _ in 0..40 {
        let m2 = sys.at_whirl(rpm, opt.assembly, signed_whirl(&cur));
        let sol = solver::solve(&m2, true).map_err(|e| e.at_speed(rpm))?;
        let (ms, _, _) = modes_of(sys, &sol, rpm)?;
        // a mode another start has already converged to is not this one's
        let free: Vec<&Mode> = ms.iter().filter(|c| !taken(out, c)).collect();
        let pool: Vec<&Mode> = if free.is_empty() { ms.iter().collect() } else { free };
        // a repeated root's members span its eigenspace together: cur is matched to the space
        // and continued as its part in it (the solver's basis of the space is arbitrary)
        let space = |c: &Mode| -> Vec<Vec<[f64; 2]>> {
            ms.iter().filter(|m| same_root(m, c, REPEATED_WHIRL)).fold(Vec::new(), |mut b, m| {
                b.extend(orthonormal_to(&b, m.vector.clone()));
                b
            })
        };
        let score = |c: &Mode| match space(c) {
            b if b.len() > 1 => in_space(&b, &cur.vector).1,
            _ => mac(&c.vector, &cur.vector),
        };
        let scored: Vec<(f64, &Mode)> = pool.into_iter().map(|c| (score(c), c)).collect();
        let Some(&(_, best)) = scored.iter().max_by(|a, b| a.0.total_cmp(&b.0)) else { break };
        let b = space(best);
        let projected = (b.len() > 1).then(|| physical_mode(sys.model(), best.eigenvalue, &in_space(&b, &cur.vector).0, sol.scale));
        let next = projected.as_ref().unwrap_or(best);
        let done = (signed_whirl(next) - signed_whirl(&cur)).abs() <= 1e-9 * next.eigenvalue[1];
        // a nearly planar mode whose whirl direction flips from pass to pass (the law
        // evaluated forward makes it backward and the other way round) has no
        // self-consistent whirl: the less stable of the two is kept
        let flips = signed_whirl(next) * signed_whirl(&cur) < 0.0 && before.is_some_and(|b| (signed_whirl(next) - b).abs() <= 1e-9 * next.eigenvalue[1]);
        if flips {
            if next.damping_ratio < cur.damping_ratio {
                cur = next.clone();
            }
            warnings.push(format!(
                "the mode near {:.1} cpm is nearly planar (whirl ratio {:.3}) and flips its whirl direction under its own whirl-dependent terms: the less stable of the two is kept",
                cur.frequency_cpm, cur.whirl_ratio
            ));
            converged = true;
            break;
        }
        before = Some(signed_whirl(&cur));
        cur = next.clone();
        if done {
            converged = true;
            break;
        }
    }
    if !converged {
        warnings.push(format!("the whirl-frequency iteration of the mode near {:.1} cpm did not converge in 40 passes", cur.frequency_cpm));
    }
    Ok(cur)
}

/// Whether two modes' eigenvalues differ by at most `tol` of |λ|.
fn same_root(a: &Mode, b: &Mode, tol: f64) -> bool {
    (a.eigenvalue[0] - b.eigenvalue[0]).hypot(a.eigenvalue[1] - b.eigenvalue[1]) <= tol * b.eigenvalue[0].hypot(b.eigenvalue[1])
}

/// The other members of a repeated root that the whirl iteration has converged `cur` to, at
/// most `wanted` of them: on an axisymmetric rotor at rest the x and y twins are one double
/// root of the pencil at their whirl, whose two eigenvectors the dense solver returns in an
/// arbitrary basis, often nearly parallel, so that iterating the second twin from its own
/// start finds the first (taken) and wanders off to another mode. Here the pencil at cur's
/// whirl is solved once and, if cur's eigenvalue is repeated in it (to 1e-6 of |λ|), its other
/// members are the eigenspace's vectors orthogonal to cur's (Gram–Schmidt in the physical
/// coordinates); each is kept only if it is also a root of the pencil at its own signed whirl
/// (a law that tells forward from backward whirl could split them), otherwise its start is
/// iterated as usual.
fn repeated_root_completed(sys: &System, rpm: f64, opt: ModalOptions, cur: &Mode, wanted: usize) -> crate::Result<Vec<Mode>> {
    let sol = solver::solve(&sys.at_whirl(rpm, opt.assembly, signed_whirl(cur)), true).map_err(|e| e.at_speed(rpm))?;
    let (ms, _, _) = modes_of(sys, &sol, rpm)?;
    let members: Vec<&Mode> = ms.iter().filter(|m| same_root(m, cur, REPEATED_WHIRL)).collect();
    let Some(first) = orthonormal_to(&[], cur.vector.clone()) else { return Ok(Vec::new()) };
    let mut basis = vec![first];
    let mut out = Vec::new();
    for m in members {
        if out.len() >= wanted {
            break;
        }
        let Some(u) = orthonormal_to(&basis, m.vector.clone()) else { continue };
        basis.push(u.clone());
        let [re, im] = m.eigenvalue;
        let twin = physical_mode(sys.model(), m.eigenvalue, &u, sol.scale);
        let own = signed_whirl(&twin) * signed_whirl(cur) > 0.0 || {
            let at = solver::solve(&sys.at_whirl(rpm, opt.assembly, signed_whirl(&twin)), false).map_err(|e| e.at_speed(rpm))?;
            at.pairs.iter().any(|p| (p.lambda.re - re).hypot(p.lambda.im - im) <= REPEATED_WHIRL * re.hypot(im))
        };
        if own {
            out.push(twin);
        }
    }
    Ok(out)
}

/// Two roots of a pencil at a mode's whirl within this fraction of |λ| are one repeated root
/// (the whirl iteration's eigenspaces; looser than [`REPEATED`], the pencil being solved at a
/// whirl converged to 1e-9).
const REPEATED_WHIRL: f64 = 1e-6;

/// The mode of eigenvalue `lambda` whose vector over the physical coordinates (x, y, θx, θy)
/// is `v`, as [`make_mode`] makes it from the model's (x, y, sx, sy) with θx = −sy, θy = sx;
/// `scale` is the solve's (ζ's round-off allowance).
fn physical_mode(model: &crate::Model, lambda: [f64; 2], v: &[[f64; 2]], scale: f64) -> Mode {
    let (mut fr, mut fi) = (vec![0.0; v.len()], vec![0.0; v.len()]);
    for b in (0..v.len()).step_by(4) {
        for (k, (from, sign)) in [(0, 1.0), (1, 1.0), (3, 1.0), (2, -1.0)].into_iter().enumerate() {
            fr[b + k] = sign * v[b + from][0];
            fi[b + k] = sign * v[b + from][1];
        }
    }
    let [re, im] = lambda;
    make_mode(model, re, im, zeta_tolerance(re.hypot(im), scale), &fr, &fi)
}

/// The part of `v` in the space of the orthonormal `basis` (`Σ (uᴴv) u`) and the fraction of
/// its squared norm that part holds (the MAC of v with the space).
fn in_space(basis: &[Vec<[f64; 2]>], v: &[[f64; 2]]) -> (Vec<[f64; 2]>, f64) {
    let mut p = vec![[0.0, 0.0]; v.len()];
    for u in basis {
        let (mut re, mut im) = (0.0, 0.0);
        for (a, q) in u.iter().zip(v) {
            re += a[0] * q[0] + a[1] * q[1];
            im += a[0] * q[1] - a[1] * q[0];
        }
        for (a, x) in u.iter().zip(p.iter_mut()) {
            x[0] += re * a[0] - im * a[1];
            x[1] += re * a[1] + im * a[0];
        }
    }
    let n2 = |w: &[[f64; 2]]| w.iter().map(|a| a[0] * a[0] + a[1] * a[1]).sum::<f64>();
    let whole = n2(v);
    let part = if whole > 0.0 { n2(&p) / whole } else { 0.0 };
    (p, part)
}

/// `v` with its part in the space of the orthonormal `basis` removed ([`in_space`]),
/// normalized; `None` when less than 1e-6 of its norm is left.
fn orthonormal_to(basis: &[Vec<[f64; 2]>], v: Vec<[f64; 2]>) -> Option<Vec<[f64; 2]>> {
    let norm = |v: &[[f64; 2]]| v.iter().map(|p| p[0] * p[0] + p[1] * p[1]).sum::<f64>().sqrt();
    let n0 = norm(&v);
    let r: Vec<[f64; 2]> = v.iter().zip(in_space(basis, &v).0).map(|(a, p)| [a[0] - p[0], a[1] - p[1]]).collect();
    let n = norm(&r);
    (n > 1e-6 * n0 && n0 > 0.0).then(|| r.iter().map(|p| [p[0] / n, p[1] / n]).collect())
}

/// One mode's whirl iteration (theory manual §5.3) by following: each pass the pencil at its
/// current whirl, the pair continued from the last by inverse iteration with one band LU
/// ([`solver::follow`]) instead of a full solve, to the same convergence (the signed whirl
/// within 1e-9). `None` when a pass cannot be followed with certainty, when the whirl changes
/// direction (a nearly planar mode's cycle, which [`whirl_iteration_solved`] resolves), when it
/// does not converge in 40 passes, or when it arrives at a mode another start has: the caller
/// then iterates the mode with full solves. `scale` is the base pencil's (ζ's round-off
/// allowance).
#[allow(clippy::too_many_arguments)]
fn whirl_iteration_followed(
    sys: &System,
    rpm: f64,
    opt: ModalOptions,
    band: &solver::band::Band,
    start: &Mode,
    q: &[faer::c64],
    scale: f64,
    out: &[Mode],
) -> Option<Mode> {
    let mut cur = start.clone();
    let (mut lambda, mut vector) = (faer::c64::new(cur.eigenvalue[0], cur.eigenvalue[1]), q.to_vec());
    let mut change = 1e-2 * lambda.norm();
    for _ in 0..40 {
        let mats = sys.sparse_at_whirl(rpm, opt.assembly, signed_whirl(&cur));
        let branch = solver::follow::Branch { shift: lambda, spread: change.max(1e-4 * lambda.norm()), vector };
        let (l, v) = solver::follow::follow(&mats, band, &[branch])?.pop()?;
        if !is_vibration(l.re, l.im) {
            return None;
        }
        let (re, im): (Vec<f64>, Vec<f64>) = v.iter().map(|z| (z.re, z.im)).unzip();
        let (fr, fi) = sys.expand(&re, &im);
        let next = make_mode(sys.model(), l.re, l.im, zeta_tolerance(l.norm(), scale), &fr, &fi);
        if signed_whirl(&next) * signed_whirl(&cur) < 0.0 {
            return None;
        }
        let done = (signed_whirl(&next) - signed_whirl(&cur)).abs() <= 1e-9 * next.eigenvalue[1];
        (change, lambda, vector, cur) = ((l - lambda).norm(), l, v, next);
        if done {
            return (!taken(out, &cur)).then_some(cur);
        }
    }
    None
}

/// Signed whirl frequency of a mode: +ω_d forward, −ω_d backward.
fn signed_whirl(m: &Mode) -> f64 {
    if m.whirl_ratio < 0.0 { -m.eigenvalue[1] } else { m.eigenvalue[1] }
}

/// Damped modes at `rpm`.
///
/// With hysteretic terms (a shaft `loss_factor`, a `hysteretic` interface) each of the lowest
/// modes (`opt.lowest`, default 12) is iterated: its equivalent viscous damping is set for its
/// own signed whirl frequency Ω, the pencil solved, the mode found again by MAC (a repeated
/// root's by its eigenspace, and its twins completed, theory manual §5.3), Ω updated,
/// until Ω changes by less than 1e-9 relative (at most 40 passes; a mode that has not
/// converged is reported with a warning). The modes are those of the base pencil without the
/// hysteretic terms to start with.
///
/// ```
/// use whirl::analysis::modes::{analyze, ModalOptions};
/// # let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let m = whirl::io::model_file::load(&examples.join("friswell_5_9_1.toml")).unwrap();
/// let sys = whirl::assembly::System::new(&m).unwrap();
/// let r = analyze(&sys, 0.0, ModalOptions::default()).unwrap();
/// // Friswell et al. 2010, Example 5.9.1: the first natural frequency at rest is 86.66 rad/s
/// assert!((r.modes[0].eigenvalue[1] - 86.66).abs() < 0.01);
/// assert!(r.stable);
/// ```
pub fn analyze(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<ModalResult> {
    Ok(analyze_keeping(sys, rpm, opt, false, true)?.0)
}

/// [`analyze`] with each mode's eigenvector over the model's coordinates beside it (that of
/// `modes[i]` in `vectors[i]`), and the solve's [`Spectrum::scale`]: where a mode following
/// starts ([`crate::solver::follow`]). The vectors are empty for a model with hysteretic
/// terms, whose modes are iterated rather than solved once.
pub fn analyze_with_vectors(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<(ModalResult, Vec<Vec<faer::c64>>, f64)> {
    analyze_keeping(sys, rpm, opt, true, true)
}

/// [`analyze_with_vectors`]; with `follow` false the whirl iteration solves every pass in full
/// (the reference its following is tested against).
fn analyze_keeping(sys: &System, rpm: f64, opt: ModalOptions, keep_vectors: bool, follow: bool) -> crate::Result<(ModalResult, Vec<Vec<faer::c64>>, f64)> {
    check_speed_value(rpm)?;
    check_linearizable(sys, opt)?;
    let mut warnings = sys.model().check_speed(rpm)?;
    let sol = match opt.lowest {
        Some(k) if !sys.whirl_dependent() => {
            let sol = lowest_vibrating(sys, rpm, opt, k)?;
            if sol.pairs.len() < sol.state_size / 2 {
                warnings.push(format!(
                    "only the {} roots of smallest |λ| were computed (the sparse solver): the stability verdict covers them; `whirl threshold` checks every mode",
                    sol.pairs.len()
                ));
            }
            sol
        }
        _ => {
            solver::check_dense(sys.n)?;
            solver::solve(&sys.at(rpm, opt.assembly), true).map_err(|e| e.at_speed(rpm))?
        }
    };
    let (indexed, roots, rigid) = indexed_modes_of(sys, &sol, rpm)?;
    let (mut modes, mut index): (Vec<Mode>, Vec<usize>) = indexed.into_iter().unzip();
    // the undamped problem drops the hysteretic terms, not a whirl table's stiffness and mass
    let stiffness_over_whirl = || sys.model().connections.iter().any(|c| c.law.tables().iter().any(|(name, t)| t.whirl_dependent() && !name.starts_with('c')));
    if sys.whirl_dependent() && (!opt.assembly.undamped || stiffness_over_whirl()) {
        let n = opt.lowest.unwrap_or(12).min(modes.len());
        let starts: Vec<(Mode, Vec<faer::c64>)> = modes.iter().zip(&index).take(n).map(|(m, &i)| (m.clone(), sol.pairs[i].vector())).collect();
        index.clear();
        // following pays where a band LU is cheaper than the dense solve of every pass
        let band = follow.then(|| solver::band::Band::new(sys.sparse_at(rpm, opt.assembly).k.pattern())).filter(solver::follow::pays);
        let mut out: Vec<Mode> = Vec::with_capacity(n);
        // the starts whose mode a repeated root's completion has already given
        let mut given: Vec<usize> = Vec::new();
        for (k, (start, q)) in starts.iter().enumerate() {
            if given.contains(&k) {
                continue;
            }
            let followed = band.as_ref().and_then(|b| whirl_iteration_followed(sys, rpm, opt, b, start, q, sol.scale, &out));
            let cur = match followed {
                Some(m) => m,
                None => whirl_iteration_solved(sys, rpm, opt, start, &out, &mut warnings)?,
            };
            // the later starts of the same repeated root of the base pencil (twins at rest)
            let twins: Vec<usize> = (k + 1..starts.len()).filter(|&j| same_root(&starts[j].0, start, REPEATED)).collect();
            let completed = if twins.is_empty() { Vec::new() } else { repeated_root_completed(sys, rpm, opt, &cur, twins.len())? };
            out.push(cur);
            for (m, j) in completed.into_iter().zip(twins) {
                out.push(m);
                given.push(j);
            }
        }
        out.sort_by(|a, b| a.eigenvalue[1].total_cmp(&b.eigenvalue[1]));
        for m in &out {
            sys.model().note_whirl(m.frequency_cpm, &mut warnings);
        }
        // the overdamped roots stay the base pencil's, whichever way the modes were iterated
        modes = out;
    }
    if let Some(k) = opt.lowest {
        if modes.len() < k && sol.pairs.len() >= sol.state_size / 2 {
            warnings.push(format!(
                "the model has {} vibration modes at this speed, fewer than the {k} asked for (its other roots are overdamped or real)",
                modes.len()
            ));
        }
        modes.truncate(k.max(1));
        index.truncate(k.max(1));
    }
    let neutral = !sys.whirl_dependent() && sys.conservative_at(rpm, opt.assembly);
    if neutral {
        modes.iter_mut().for_each(neutralize);
    }
    // (iterated twins of a repeated root come from one pencil, `repeated_root_completed`)
    mark_repeated(&mut modes);
    let vectors = if keep_vectors { index.iter().map(|&i| sol.pairs[i].vector()).collect() } else { Vec::new() };
    let stable = neutral || (modes.iter().all(|m| m.stable) && roots.iter().all(|r| r[0] <= zeta_tolerance(r[0].hypot(r[1]), sol.scale) * r[0].hypot(r[1])));
    Ok((ModalResult { speed_rpm: rpm, modes, overdamped_roots: roots, rigid_body_modes: rigid, neutral, stable, warnings }, vectors, sol.scale))
}

/// The sparse solve of the roots of smallest |λ| at `rpm` that holds the `k` lowest vibration
/// modes: the solver is asked for `k` pairs, and for twice as many each time overdamped or real
/// roots among them leave fewer than `k` vibration modes, until it has them or has solved every
/// root (the model then has fewer, and the result says so).
fn lowest_vibrating(sys: &System, rpm: f64, opt: ModalOptions, k: usize) -> crate::Result<solver::Eigensolution> {
    let mats = sys.sparse_at(rpm, opt.assembly);
    let mut ask = k.max(1);
    loop {
        let sol = solver::solve_lowest(&mats, ask).map_err(|e| e.at_speed(rpm))?;
        let vibrating = finite_roots(sys, &sol, rpm)?.0.iter().filter(|(_, p)| is_vibration(p.lambda.re, p.lambda.im)).count();
        if vibrating >= k || sol.pairs.len() >= sol.state_size / 2 {
            return Ok(sol);
        }
        ask *= 2;
    }
}

fn make_mode(model: &crate::Model, s: f64, w: f64, tol: f64, fr: &[f64], fi: &[f64]) -> Mode {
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
        // compared by squared amplitude (no hypot per component: this runs on every mode)
        let mut best = (0usize, 0.0f64);
        for n in nodes {
            for c in comps {
                let [re, im] = v[4 * n + c];
                let a2 = re * re + im * im;
                if a2 > best.1 {
                    best = (4 * n + c, a2);
                }
            }
        }
        (best.0, best.1.sqrt())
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
        stable: zeta >= -tol,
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

/// Match each previous shape to one candidate: pairs assigned greedily by decreasing MAC, ties
/// broken by closeness in frequency; `(shape, frequency)` in, `(candidate, MAC)` per previous
/// shape out (`None` when the candidates ran out). With `window = Some(r)`, a candidate whose
/// frequency differs from the previous one by more than the factor r is not a continuation. The
/// one mode matcher of the Campbell diagram and the critical-speed map.
pub fn match_by_mac(prev: &[(&[[f64; 2]], f64)], cands: &[(&[[f64; 2]], f64)], window: Option<f64>) -> Vec<Option<(usize, f64)>> {
    let mut scores = Vec::new();
    for (a, p) in prev.iter().enumerate() {
        for (b, c) in cands.iter().enumerate() {
            if window.is_some_and(|r| !(c.1 <= r * p.1 && p.1 <= r * c.1)) {
                continue;
            }
            let df = (p.1 - c.1).abs() / p.1.abs().max(1e-12);
            scores.push((mac(p.0, c.0), df, a, b));
        }
    }
    scores.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.total_cmp(&y.1)));
    let mut got: Vec<Option<(usize, f64)>> = vec![None; prev.len()];
    let mut used = vec![false; cands.len()];
    for (s, _, a, b) in scores {
        if got[a].is_none() && !used[b] {
            got[a] = Some((b, s));
            used[b] = true;
        }
    }
    got
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed's single-disk rotor with its micro-slip fit linearized at 3e-4 rad has nearly
    /// planar modes whose whirl flips under the describing function; for each such mode the one
    /// kept is the less stable of its cycle: the pencil at the kept mode's own whirl gives the
    /// cycle's other mode (best MAC), which is no less stable.
    #[test]
    fn a_flipping_mode_keeps_the_less_stable_of_its_cycle() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/jafri/single_disk_loose_microslip.toml");
        let m = crate::io::model_file::load(&path).unwrap();
        let sys = System::new(&m).unwrap();
        let mut opt = ModalOptions::default();
        opt.assembly.amplitude = Some(3e-4);
        let rpm = 5800.0;
        let r = analyze(&sys, rpm, opt).unwrap();
        let flipped: Vec<f64> = r
            .warnings
            .iter()
            .filter(|w| w.contains("nearly planar"))
            .map(|w| w.split("near ").nth(1).unwrap().split(' ').next().unwrap().parse::<f64>().unwrap())
            .collect();
        assert!(!flipped.is_empty(), "{:?}", r.warnings);
        for cpm in flipped {
            let kept = r.modes.iter().min_by(|a, b| (a.frequency_cpm - cpm).abs().total_cmp(&(b.frequency_cpm - cpm).abs())).unwrap();
            let m2 = sys.at_whirl(rpm, opt.assembly, signed_whirl(kept));
            let (ms, _, _) = modes_of(&sys, &solver::solve(&m2, true).unwrap(), rpm).unwrap();
            let other = ms.iter().max_by(|a, b| mac(&a.vector, &kept.vector).total_cmp(&mac(&b.vector, &kept.vector))).unwrap();
            assert!(signed_whirl(other) * signed_whirl(kept) < 0.0, "the cycle's other mode whirls the other way");
            assert!(kept.damping_ratio <= other.damping_ratio, "kept ζ {} against {}", kept.damping_ratio, other.damping_ratio);
        }
    }

    /// The modes at `rpm` with the whirl iteration's passes followed equal those with every pass
    /// solved in full: eigenvalues to 1e-8 of |λ|, ζ to 1e-8, the same verdict.
    fn followed_equals_solved(sys: &System, rpm: f64, opt: ModalOptions) {
        let (a, _, _) = analyze_keeping(sys, rpm, opt, false, true).unwrap();
        let (b, _, _) = analyze_keeping(sys, rpm, opt, false, false).unwrap();
        assert_eq!(a.modes.len(), b.modes.len());
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!(same_root(x, y, 1e-8), "{rpm} rpm: {:?} against {:?}", x.eigenvalue, y.eigenvalue);
            assert!((x.damping_ratio - y.damping_ratio).abs() <= 1e-8, "ζ {} against {}", x.damping_ratio, y.damping_ratio);
        }
        assert_eq!(a.stable, b.stable);
    }

    /// Two axisymmetric rotors small enough for the dense solver with whirl-dependent terms:
    /// Friswell's Example 5.9.1 with a shaft loss factor of 2e-3 (28 coordinates), and the
    /// compressor rotor whose labyrinth is evaluated at each mode's own whirl (36).
    fn small_whirl_dependent_models() -> [crate::Model; 2] {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut lossy = crate::io::model_file::load(&root.join("friswell_5_9_1.toml")).unwrap();
        lossy.shafts[0].loss_factor = 2e-3;
        let path = root.join("seals/compressor_labyrinth.toml");
        let text = std::fs::read_to_string(&path).unwrap().replacen("\n[bearing.labyrinth]\n", "\n[bearing.labyrinth]\ncoefficients = \"whirl\"\n", 1);
        [lossy, crate::io::model_file::parse(&path, &text).unwrap()]
    }

    /// The whirl iteration by following arrives at the modes the full solves of every pass
    /// arrive at: the seed's micro-slip rotor linearized at 1e-4 and 3e-4 rad (its nearly planar
    /// modes left to the full iteration), and the same rotor with a shaft loss factor.
    #[test]
    fn whirl_iteration_by_following_equals_full_solves() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/jafri/single_disk_loose_microslip.toml");
        let m = crate::io::model_file::load(&path).unwrap();
        let mut lossy = m.clone();
        lossy.shafts[0].loss_factor = 2e-3;
        for (model, amplitude) in [(&m, Some(1e-4)), (&m, Some(3e-4)), (&lossy, Some(2e-4))] {
            let sys = System::new(model).unwrap();
            assert!(sys.n > solver::SolverParams::DEFAULT.dense_up_to, "the test needs a model the following is used on");
            let mut opt = ModalOptions::default();
            opt.assembly.amplitude = amplitude;
            for rpm in [3000.0, 5800.0] {
                // the following is what is tested: most of the lowest modes follow
                let sol = solver::solve(&sys.at(rpm, opt.assembly), true).unwrap();
                let (indexed, _, _) = indexed_modes_of(&sys, &sol, rpm).unwrap();
                let band = solver::band::Band::new(sys.sparse_at(rpm, opt.assembly).k.pattern());
                assert!(solver::follow::pays(&band));
                let followed = indexed
                    .iter()
                    .take(12)
                    .filter(|(md, i)| whirl_iteration_followed(&sys, rpm, opt, &band, md, &sol.pairs[*i].vector(), sol.scale, &[]).is_some())
                    .count();
                assert!(followed >= 6, "{rpm} rpm: only {followed} of the 12 lowest modes followed");
                followed_equals_solved(&sys, rpm, opt);
            }
        }
    }

    /// The same on models small enough for the dense solver ([`small_whirl_dependent_models`]),
    /// at rest (twins) and spinning.
    #[test]
    fn whirl_iteration_by_following_equals_full_solves_on_small_models() {
        for model in &small_whirl_dependent_models() {
            let sys = System::new(model).unwrap();
            assert!(sys.whirl_dependent() && sys.n <= solver::SolverParams::DEFAULT.dense_up_to);
            let opt = ModalOptions::default();
            for rpm in [0.0, 250.0, 2000.0, 8000.0, 12000.0] {
                followed_equals_solved(&sys, rpm, opt);
            }
        }
    }

    /// An axisymmetric rotor at rest with whirl-dependent terms has its modes in twins (x and y,
    /// one double root of the pencil at their whirl): the whirl iteration gives both members of
    /// every pair among the lowest modes, orthogonal to each other, each a root of the pencil at
    /// its own whirl ([`small_whirl_dependent_models`]).
    #[test]
    fn whirl_dependent_twins_at_rest_are_both_found() {
        for model in &small_whirl_dependent_models() {
            let sys = System::new(model).unwrap();
            assert!(sys.whirl_dependent());
            let opt = ModalOptions::default();
            let r = analyze(&sys, 0.0, opt).unwrap();
            assert_eq!(r.modes.len(), 12);
            for pair in r.modes.chunks(2) {
                let (a, b) = (&pair[0], &pair[1]);
                assert!(same_root(a, b, 1e-8), "{} and {} cpm are not twins", a.frequency_cpm, b.frequency_cpm);
                assert!(mac(&a.vector, &b.vector) < 1e-6, "twins at {} cpm: MAC {}", a.frequency_cpm, mac(&a.vector, &b.vector));
            }
            for m in &r.modes {
                let sol = solver::solve(&sys.at_whirl(0.0, opt.assembly, signed_whirl(m)), false).unwrap();
                let near = sol.pairs.iter().map(|p| (p.lambda.re - m.eigenvalue[0]).hypot(p.lambda.im - m.eigenvalue[1])).fold(f64::INFINITY, f64::min);
                assert!(near <= 1e-8 * m.eigenvalue[0].hypot(m.eigenvalue[1]), "{} cpm is no root of the pencil at its whirl ({near})", m.frequency_cpm);
            }
        }
    }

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
