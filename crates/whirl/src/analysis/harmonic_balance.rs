//! Periodic steady states of a rotor with friction joints by harmonic balance, with alternating
//! frequency–time evaluation of the friction laws (theory manual §4.10): the response forced by
//! unbalance and gravity, and the self-excited friction whirl.
//!
//! **Forced.** At a constant speed Ω the unbalance forces turn at Ω and gravity is constant; the
//! friction laws act in their shafts' rotating frames, so that a joint's relative motion,
//! periodic with `T = 2π/Ω` in the fixed frame, is periodic with T in its rotating frame too, and
//! so is its moment: the steady response is periodic with T. Each coordinate is the truncated
//! Fourier series `q(t) = Re Σ_{k=0}^{H} Q_k e^{ikwt}` (Q_0 real) with the fundamental w = Ω.
//!
//! **Self-excited.** Every friction law is isotropic in its rotating frame (turning the relative
//! motion turns the moment alike), so its moment in the fixed frame does not depend on the
//! shaft's angle and the rotor, anisotropic or not, is autonomous in the fixed frame: its
//! friction whirl is periodic there at its own frequency w, an unknown, closed by a phase
//! condition (`Im Δ_1[c] = 0` on the joint component largest at the start). No unbalance: a
//! whirl forced at Ω too would have two base frequencies. Newton starts from the describing
//! function's limit cycle ([`crate::analysis::limit_cycle`]), the whirling mode's shape scaled
//! to the joint's amplitude.
//!
//! **Condensation on the joints.** With `B` the map from the reduced coordinates to the
//! joints' relative motions `Δ = B q` (4 per joint, physical `(x, y, θx, θy)`) and
//! `g(t) = f(Δ, Δ̇, s) − K_r Δ − C_r Δ̇` the joints' forces less a reference linear part (their
//! laws' tangent stuck at rest, so that the linear part is the rotor with its joints held),
//! harmonic k of the motion is
//! `Q_k = D_k⁻¹ (F_k − Bᵀ G_k)`, `D_k = K − (kw)² M + ikw C + Bᵀ (K_r + ikw C_r) B`,
//! with the rotor's matrices at Ω and its whirl-dependent terms at the frequency kw. Only the
//! joints' motions are unknowns: `R(Δ) = Δ_k − B D_k⁻¹ F_k + (B D_k⁻¹ Bᵀ) G_k(Δ) = 0` for
//! k = 0 … H, 4 (2H + 1) real unknowns a joint (and w, self-excited).
//!
//! **Alternating frequency–time.** `G_k(Δ)`: the motion sampled at N instants of a period, each
//! joint's law stepped through the samples period after period with the time (and the joint's
//! rotating frame) running on, from where the last accepted iterate's loop ended (from rest at
//! the start), until its forces in the fixed frame repeat (its hysteresis loop closed), the
//! forces of the last period transformed back (`G_0 = mean g`, `G_k = (2/N) Σ g_j e^{−ikwt_j}`).
//!
//! **Newton**: a backtracking line search, until `‖R‖ ≤ tol ‖Δ‖` (∞-norms). Its
//! Jacobian starts from the laws' own tangents at the samples, transformed like the forces (each
//! sample's slider state held), is improved by Broyden's update after each full step, and is
//! rebuilt by finite differences after a step the line search had to cut.
//!
//! Validated (`tests/harmonic_balance.rs`): joints that never slip give the linear unbalance
//! response and static deflection of the rotor with the joints held, exactly; slipping joints
//! give the steady state of a long `simulate` run, harmonic by harmonic; the self-excited whirl
//! of an isotropic rotor is the describing function's exact circle, that of anisotropic ones the
//! ellipse a long run settles on.

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use serde::Serialize;

use crate::analysis::response::Unbalance;
use crate::assembly::System;
use crate::model::Connection;
use crate::model::law::TimeContext;
use crate::units::rpm_to_rad;

/// What to compute.
#[derive(Clone, Debug)]
pub struct HarmonicSettings {
    /// the constant speed, rpm (> 0)
    pub rpm: f64,
    /// the highest harmonic H of the fundamental kept, 1 to 50
    pub harmonics: usize,
    /// time samples a period for the friction laws (`None`: 32 (2H + 1) rounded up to at least
    /// 256)
    pub samples: Option<usize>,
    /// unbalances
    pub unbalance: Vec<Unbalance>,
    /// gravity in −y
    pub gravity: bool,
    /// stations whose harmonics are reported (empty: every disk's, or without disks the joints')
    pub probes: Vec<usize>,
    /// Newton's convergence: `‖R‖ ≤ tolerance ‖Δ‖`
    pub tolerance: f64,
    /// the self-excited whirl instead of the forced response (module docs): no unbalance, the
    /// whirl frequency an unknown, the start the describing function's limit cycle
    pub self_excited: bool,
    /// the most Newton iterations (then a warning, and the residual says how far it got)
    pub max_iterations: usize,
}

impl HarmonicSettings {
    /// At `rpm` with `harmonics` harmonics, no loads, default samples and probes, tolerance 1e-9.
    pub fn new(rpm: f64, harmonics: usize) -> HarmonicSettings {
        HarmonicSettings {
            rpm,
            harmonics,
            samples: None,
            unbalance: Vec::new(),
            gravity: false,
            probes: Vec::new(),
            tolerance: 1e-9,
            self_excited: false,
            max_iterations: 60,
        }
    }
}

/// A station's steady motion: complex amplitudes `[re, im]` of each harmonic, k = 0 … H
/// (`x(t) = Re Σ X_k e^{ikwt}`, w the fundamental), SI.
#[derive(Clone, Debug, Serialize)]
pub struct HarmonicProbe {
    /// the station
    pub station: usize,
    /// x, m
    pub x: Vec<[f64; 2]>,
    /// y, m
    pub y: Vec<[f64; 2]>,
}

/// A friction joint in the steady state.
#[derive(Clone, Debug, Serialize)]
pub struct HarmonicJoint {
    /// the connection's name
    pub name: String,
    /// harmonics k = 0 … H of its relative motion `(x, y, θx, θy)`, each `[re, im]`, SI
    pub relative: Vec<[[f64; 2]; 4]>,
    /// the size of its first harmonic's relative tilt, rad: `√((|Θx₁|² + |Θy₁|²)/2)`, the radius
    /// of a circular whirl (the describing function's amplitude)
    pub tilt_amplitude: f64,
    /// the work its moment does on the rotor per period, J: `−∫ f·Δ̇ dt` in the fixed frame,
    /// negative where it damps the motion, positive where the slipping joint feeds it (energy
    /// from the drive, through the joint's rotating frame: theory manual §4.5)
    pub work_per_period: f64,
    /// the largest moment it transmits over the period, N·m
    pub peak_moment: f64,
    /// its law's tangents averaged over the period, `K̄ = ⟨∂f/∂Δ⟩` and `C̄ = ⟨∂f/∂Δ̇⟩` (rows and
    /// columns over `(x, y, θx, θy)`, SI): the linear joint a small disturbance of the steady
    /// state sees, averaged over the period (theory manual §4.9)
    pub mean_stiffness: [[f64; 4]; 4],
    /// (see `mean_stiffness`)
    pub mean_damping: [[f64; 4]; 4],
}

/// The describing function's steady whirl ([`crate::analysis::limit_cycle`]).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DescribedCycle {
    /// its frequency, Hz
    pub frequency_hz: f64,
    /// the joint's relative tilt amplitude, rad
    pub tilt_amplitude: f64,
}

/// The periodic steady state ([`harmonic_balance`]).
#[derive(Clone, Debug, Serialize)]
pub struct HarmonicBalance {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// the self-excited whirl ([`HarmonicSettings::self_excited`]), or the forced response
    pub self_excited: bool,
    /// the fundamental frequency, Hz: the speed's (forced), or the whirl's (self-excited)
    pub frequency_hz: f64,
    /// the describing function's limit cycle the self-excited balance started from
    pub describing_function: Option<DescribedCycle>,
    /// the harmonics kept
    pub harmonics: usize,
    /// time samples a period
    pub samples: usize,
    /// Newton iterations taken
    pub iterations: usize,
    /// the final `‖R‖ / ‖Δ‖`
    pub residual: f64,
    /// the stations' motion
    pub probes: Vec<HarmonicProbe>,
    /// the friction joints
    pub joints: Vec<HarmonicJoint>,
    /// anything the user should know
    pub warnings: Vec<String>,
}

/// Most periods a law is stepped through for its forces to repeat.
const MAX_PERIODS: usize = 40;

/// A friction joint of the run: its connection, its shaft's spin ratio and its reference
/// stiffness and damping (its tangent stuck at rest).
struct Joint<'a> {
    conn: &'a Connection,
    ratio: f64,
    k_ref: [[f64; 4]; 4],
    c_ref: [[f64; 4]; 4],
}

/// The rotor of a balance: its linear part (the model without its friction joints), the
/// joints, and the map between them.
struct Rotor<'a> {
    sys: System,
    joints: Vec<Joint<'a>>,
    /// Bᵀ's columns: the reduced force of a unit force on each joint component
    bt: Vec<Vec<f64>>,
    /// the harmonics kept
    h: usize,
    /// the speed, rpm and rad/s
    rpm: f64,
    spin: f64,
    /// the external loads' reduced forces: gravity (or zero) and the unbalances
    gravity: Vec<f64>,
    unbalance: Vec<Unbalance>,
}

/// The rotor condensed on its joints at one fundamental frequency w: per harmonic k the
/// solves `D_k⁻¹ F_k` and `D_k⁻¹ Bᵀ`, and their joints' parts `u_k = B D_k⁻¹ F_k` and
/// `B D_k⁻¹ Bᵀ` (column c: B of `D_k⁻¹ Bᵀ e_c`).
struct Condensed {
    w: f64,
    solved: Vec<(Vec<c64>, Vec<Vec<c64>>)>,
    u: Vec<Vec<c64>>,
    g: Vec<Vec<Vec<c64>>>,
}

impl<'a> Rotor<'a> {
    fn new(model: &'a crate::model::Model, set: &HarmonicSettings) -> crate::Result<Rotor<'a>> {
        let spin = rpm_to_rad(set.rpm);
        let mut linear_model = model.clone();
        linear_model.connections.retain(|c| !c.law.amplitude_dependent());
        let sys = System::new(&linear_model)?;
        crate::solver::check_dense(sys.n)?;
        let joints: Vec<Joint> = model
            .connections
            .iter()
            .filter(|c| c.law.amplitude_dependent())
            .map(|c| {
                let ratio = model.shafts[model.shaft_of_station(c.i)].spin_ratio;
                let ctx = TimeContext { rpm: set.rpm, spin: ratio * spin, angle: 0.0, time: 0.0 };
                let rest = vec![0.0; c.law.internal_states()];
                let ft = c.law.force(&ctx, &[0.0; 4], &[0.0; 4], &rest, &mut rest.clone());
                Joint { conn: c, ratio, k_ref: ft.stiffness, c_ref: ft.damping }
            })
            .collect();
        let bt: Vec<Vec<f64>> = joints
            .iter()
            .flat_map(|j| {
                (0..4).map(|a| {
                    let mut f = [0.0; 4];
                    f[a] = 1.0;
                    let mut r = vec![0.0; sys.n];
                    sys.add_connection_force(&mut r, j.conn.i, j.conn.j, &f);
                    r
                })
            })
            .collect();
        let gravity = if set.gravity { sys.gravity_load(crate::units::G0) } else { vec![0.0; sys.n] };
        Ok(Rotor { sys, joints, bt, h: set.harmonics, rpm: set.rpm, spin, gravity, unbalance: set.unbalance.clone() })
    }

    /// The joints' unknowns: 4 relative components a joint.
    fn m(&self) -> usize {
        4 * self.joints.len()
    }

    /// The relative motions `(x, y, θx, θy)` of every joint in the complex amplitude `q`.
    fn on_joints(&self, q: &[c64]) -> Vec<c64> {
        let (re, im): (Vec<f64>, Vec<f64>) = q.iter().map(|z| (z.re, z.im)).unzip();
        self.joints
            .iter()
            .flat_map(|j| {
                let (a, b) = (self.sys.relative(&re, j.conn.i, j.conn.j), self.sys.relative(&im, j.conn.i, j.conn.j));
                std::array::from_fn::<c64, 4, _>(|k| c64::new(a[k], b[k]))
            })
            .collect()
    }

    /// The rotor condensed on its joints at the fundamental frequency w, rad/s: per harmonic
    /// `D_k = K − (kw)² M + ikw C + Bᵀ (K_r + ikw C_r) B`, with the rotor's matrices at the
    /// speed and its whirl-dependent terms at kw, and the load's harmonic k ([`load`]).
    fn condense(&self, w: f64) -> crate::Result<Condensed> {
        let (sys, m) = (&self.sys, self.m());
        let mut solved: Vec<(Vec<c64>, Vec<Vec<c64>>)> = Vec::with_capacity(self.h + 1);
        for k in 0..=self.h {
            let wk = k as f64 * w;
            let mats = sys.at_whirl(self.rpm, Default::default(), wk);
            let mut d = Mat::<c64>::from_fn(sys.n, sys.n, |a, b| c64::new(mats.k[(a, b)] - wk * wk * mats.m[(a, b)], wk * mats.c[(a, b)]));
            for (jj, j) in self.joints.iter().enumerate() {
                for a in 0..4 {
                    for b in 0..4 {
                        let v = c64::new(j.k_ref[a][b], wk * j.c_ref[a][b]);
                        if v == c64::new(0.0, 0.0) {
                            continue;
                        }
                        for r in 0..sys.n {
                            let x = self.bt[4 * jj + a][r];
                            if x == 0.0 {
                                continue;
                            }
                            for (s, y) in self.bt[4 * jj + b].iter().enumerate() {
                                if *y != 0.0 {
                                    d[(r, s)] += v * (x * y);
                                }
                            }
                        }
                    }
                }
            }
            let mut rhs = Mat::<c64>::zeros(sys.n, 1 + m);
            let force = load(sys, k, self.spin, &self.unbalance, &self.gravity);
            for r in 0..sys.n {
                rhs[(r, 0)] = force[r];
                for (c, col) in self.bt.iter().enumerate() {
                    rhs[(r, 1 + c)] = c64::new(col[r], 0.0);
                }
            }
            let x = d.partial_piv_lu().solve(&rhs);
            if (0..sys.n).any(|r| (0..=m).any(|c| !(x[(r, c)].re.is_finite() && x[(r, c)].im.is_finite()))) {
                return Err(crate::Error::Singular { part: crate::error::SingularPart::DynamicStiffness, speed_rpm: Some(self.rpm) });
            }
            let col = |c: usize| (0..sys.n).map(|r| x[(r, c)]).collect::<Vec<c64>>();
            solved.push((col(0), (1..=m).map(col).collect()));
        }
        let u = solved.iter().map(|(f, _)| self.on_joints(f)).collect();
        let g = solved.iter().map(|(_, cols)| cols.iter().map(|c| self.on_joints(c)).collect()).collect();
        Ok(Condensed { w, solved, u, g })
    }
}

/// The balance at one iterate: its residual, the joints over the last period, their forces'
/// harmonics and the condensation it was evaluated with.
struct Eval {
    r: Vec<f64>,
    periods: Vec<JointPeriod>,
    forces: Vec<Vec<c64>>,
    cond: std::rc::Rc<Condensed>,
}

/// The residual `R_k = Δ_k − u_k + (B D_k⁻¹ Bᵀ) G_k`, k = 0 … H, as reals ([`pack`]'s order).
fn balance(cond: &Condensed, delta: &[Vec<c64>], forces: &[Vec<c64>]) -> Vec<f64> {
    let m = delta[0].len();
    let mut r = Vec::with_capacity(m * (2 * delta.len() - 1));
    for (k, dk) in delta.iter().enumerate() {
        let mut rk: Vec<c64> = (0..m).map(|a| dk[a] - cond.u[k][a]).collect();
        for (c, col) in cond.g[k].iter().enumerate() {
            for a in 0..m {
                rk[a] += col[a] * forces[k][c];
            }
        }
        r.extend(rk.iter().map(|v| v.re));
        if k > 0 {
            r.extend(rk.iter().map(|v| v.im));
        }
    }
    r
}

/// The Jacobian `∂R/∂Δ` from the laws' tangents at the samples (each step's own, its slider
/// state held): `∂R_k/∂z = I + (B D_k⁻¹ Bᵀ) ∂G_k/∂z`, `∂G_k/∂z` the transform of
/// `(∂g/∂Δ) ∂Δ/∂z + (∂g/∂Δ̇) ∂Δ̇/∂z`, at the fundamental frequency `cond.w`.
fn tangent_jacobian(cond: &Condensed, periods: &[JointPeriod], twiddle: &[Vec<c64>]) -> Mat<f64> {
    let (h, m, w) = (cond.u.len() - 1, cond.u[0].len(), cond.w);
    let n_samples = twiddle[0].len();
    let nz = m * (2 * h + 1);
    let mut jac = Mat::<f64>::identity(nz, nz);
    // unknown p: harmonic l, real (false) or imaginary part, component b
    let unknowns: Vec<(usize, bool, usize)> =
        (0..m).map(|b| (0, false, b)).chain((1..=h).flat_map(|l| (0..m).map(move |b| (l, false, b)).chain((0..m).map(move |b| (l, true, b))))).collect();
    for (p, &(l, imag, b)) in unknowns.iter().enumerate() {
        let (jj, bc) = (b / 4, b % 4);
        let tangents = &periods[jj].tangents;
        if tangents.iter().all(|(kt, ct)| (0..4).all(|c| kt[c][bc] == 0.0 && ct[c][bc] == 0.0)) {
            continue;
        }
        // ∂G_k[c]/∂z_p for the joint's four components c, k = 0 … H
        let lw = l as f64 * w;
        let mut dg = vec![[c64::new(0.0, 0.0); 4]; h + 1];
        for (s, (kt, ct)) in tangents.iter().enumerate() {
            // e^{ilwt_s} = conj of twiddle[l][s]: cos = re, sin = −im
            let (cs, sn) = (twiddle[l][s].re, -twiddle[l][s].im);
            let (phi, dphi) = if imag { (-sn, -lw * cs) } else { (cs, -lw * sn) };
            let col: [f64; 4] = std::array::from_fn(|c| kt[c][bc] * phi + ct[c][bc] * dphi);
            if col.iter().all(|&x| x == 0.0) {
                continue;
            }
            for (k, d) in dg.iter_mut().enumerate() {
                let e = twiddle[k][s];
                for c in 0..4 {
                    d[c] += e * col[c];
                }
            }
        }
        for (k, d) in dg.iter_mut().enumerate() {
            let f = if k == 0 { 1.0 } else { 2.0 } / n_samples as f64;
            d.iter_mut().for_each(|x| *x *= f);
        }
        for (k, dgk) in dg.iter().enumerate() {
            let row0 = offset(k, m);
            for a in 0..m {
                let v: c64 = (0..4).map(|c| cond.g[k][4 * jj + c][a] * dgk[c]).sum();
                jac[(row0 + a, p)] += v.re;
                if k > 0 {
                    jac[(row0 + m + a, p)] += v.im;
                }
            }
        }
    }
    jac
}

/// The ∞-norm.
fn inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The Jacobian of the balance at an iterate and its evaluation ([`newton`]).
type JacobianOf<'a> = dyn Fn(&[f64], &Eval) -> crate::Result<Mat<f64>> + 'a;

/// Newton's method on the balance from `z` until `‖R‖∞ ≤ tol ‖z[..nd]‖∞` (the joints' motions'
/// size), with a backtracking line search. The Jacobian starts from `jacobian` (the laws'
/// tangents with each sample's slider held, which misses how the slider's history moves with
/// the motion) and is improved by Broyden's update after each full step (superlinear where the
/// tangents alone converge linearly); after a step the search had to cut, it is rebuilt by
/// finite differences (one evaluation an unknown). Returns the solution, its evaluation and the
/// iterations taken.
#[allow(clippy::too_many_arguments)]
fn newton(
    mut z: Vec<f64>,
    nd: usize,
    (tol, max_iterations): (f64, usize),
    eval: &dyn Fn(&[f64]) -> crate::Result<Eval>,
    jacobian: &JacobianOf,
    aft: &Aft,
    warnings: &mut Vec<String>,
) -> crate::Result<(Vec<f64>, Eval, usize)> {
    let scale = |z: &[f64]| inf(&z[..nd]).max(1e-300);
    let mut e = eval(&z)?;
    aft.commit(&e.periods);
    let mut iterations = 0;
    let mut by_differences = false;
    let mut kept: Option<Mat<f64>> = None;
    let nz = z.len();
    while inf(&e.r) > tol * scale(&z) {
        if iterations == max_iterations {
            warnings.push(format!("Newton's method stopped after {max_iterations} iterations at ‖R‖/‖Δ‖ = {:.2e}", inf(&e.r) / scale(&z)));
            break;
        }
        iterations += 1;
        let jac = match kept.take() {
            Some(j) => j,
            None if by_differences => {
                let mut jac = Mat::<f64>::zeros(nz, nz);
                for c in 0..nz {
                    let step = 1e-7 * z[c].abs().max(scale(&z));
                    let mut zc = z.clone();
                    zc[c] += step;
                    let rc = eval(&zc)?.r;
                    for a in 0..nz {
                        jac[(a, c)] = (rc[a] - e.r[a]) / step;
                    }
                }
                jac
            }
            None => jacobian(&z, &e)?,
        };
        let rhs = Mat::<f64>::from_fn(nz, 1, |a, _| -e.r[a]);
        let dz = jac.partial_piv_lu().solve(&rhs);
        let before = inf(&e.r);
        let mut t = 1.0;
        let mut accepted = None;
        while t >= 1e-4 {
            let trial: Vec<f64> = (0..nz).map(|a| z[a] + t * dz[(a, 0)]).collect();
            // (a trial the balance cannot evaluate — a whirl frequency through zero, a singular
            // dynamic stiffness — is a step too long)
            if trial.iter().all(|v| v.is_finite())
                && let Ok(et) = eval(&trial)
                && inf(&et.r) < before
            {
                accepted = Some((trial, et));
                break;
            }
            t *= 0.5;
        }
        let Some((trial, et)) = accepted else {
            if by_differences {
                warnings.push(format!("Newton's method made no progress at ‖R‖/‖Δ‖ = {:.2e}", inf(&e.r) / scale(&z)));
                break;
            }
            by_differences = true;
            continue;
        };
        if t == 1.0 {
            // Broyden: J += (Δr − J Δz) Δzᵀ / (Δzᵀ Δz)
            let mut jac = jac;
            let step: Vec<f64> = (0..nz).map(|a| dz[(a, 0)]).collect();
            let norm2: f64 = step.iter().map(|x| x * x).sum();
            if norm2 > 0.0 {
                for a in 0..nz {
                    let js: f64 = (0..nz).map(|b| jac[(a, b)] * step[b]).sum();
                    let miss = (et.r[a] - e.r[a] - js) / norm2;
                    for b in 0..nz {
                        jac[(a, b)] += miss * step[b];
                    }
                }
            }
            kept = Some(jac);
            by_differences = false;
        } else {
            by_differences = true;
        }
        (z, e) = (trial, et);
        aft.commit(&e.periods);
    }
    Ok((z, e, iterations))
}

/// The forced steady state: the fundamental the speed, Newton from the held joints.
fn forced(rotor: &Rotor, aft: &Aft, tol: (f64, usize), warnings: &mut Vec<String>) -> crate::Result<(Vec<Vec<c64>>, Eval, usize)> {
    let (m, h) = (rotor.m(), rotor.h);
    let cond = std::rc::Rc::new(rotor.condense(rotor.spin)?);
    let eval = |z: &[f64]| -> crate::Result<Eval> {
        let delta = unpack(z, m, h);
        let (forces, periods) = aft.forces(&delta, cond.w);
        Ok(Eval { r: balance(&cond, &delta, &forces), periods, forces, cond: cond.clone() })
    };
    let jacobian = |_: &[f64], e: &Eval| Ok(tangent_jacobian(&e.cond, &e.periods, &aft.twiddle));
    let (z, e, iterations) = newton(pack(&cond.u, m, h), m * (2 * h + 1), tol, &eval, &jacobian, aft, warnings)?;
    Ok((unpack(&z, m, h), e, iterations))
}

/// The self-excited whirl: the unknowns the joints' harmonics and the fundamental w, closed by
/// the phase condition `Im Δ_1[c] = 0` on the component c largest in the start; Newton from the
/// describing function's limit cycle (its mode's shape scaled to the joint's amplitude, at its
/// frequency), the static part from the held joints. The Jacobian's column in w by a finite
/// difference.
fn self_excited(
    sys_full: &System,
    rotor: &Rotor,
    aft: &Aft,
    tol: (f64, usize),
    warnings: &mut Vec<String>,
) -> crate::Result<(Vec<Vec<c64>>, Eval, usize, DescribedCycle)> {
    use crate::analysis::limit_cycle::{LimitCycleSettings, limit_cycle_and_mode};
    let (m, h) = (rotor.m(), rotor.h);
    let nd = m * (2 * h + 1);
    let (lc, mode) = limit_cycle_and_mode(sys_full, &LimitCycleSettings::new(rotor.rpm))?;
    let (Some(cycle), Some(mode)) = (lc.limit_cycle, mode) else {
        return Err(crate::Error::NoResult {
            analysis: "harmonic balance",
            why: format!("the describing function finds no limit cycle at {} rpm to start the self-excited whirl from ({})", rotor.rpm, lc.notes.join("; ")),
        });
    };
    let a = cycle.interfaces[0].tilt_amplitude;
    let start = DescribedCycle { frequency_hz: mode.frequency_hz, tilt_amplitude: a };
    // the mode's joint motion, scaled to the tilt amplitude a
    let at = |s: usize| -> [c64; 4] {
        mode.shape.iter().find(|st| st.station == s).map_or([c64::new(0.0, 0.0); 4], |st| [st.x, st.y, st.theta_x, st.theta_y].map(|v| c64::new(v[0], v[1])))
    };
    let conn = rotor.joints[0].conn;
    let (si, sj) = (at(conn.i), at(conn.j));
    let shape: [c64; 4] = std::array::from_fn(|k| si[k] - sj[k]);
    let size = tilt_size(shape[2], shape[3]);
    if !(size > 0.0) {
        return Err(crate::Error::NoResult { analysis: "harmonic balance", why: format!("the whirling mode does not tilt the joint '{}'", conn.name) });
    }
    // the phase fixed on the larger tilt component, the one the friction acts on
    let phase = if shape[3].norm() > shape[2].norm() { 3 } else { 2 };
    let turn = shape[phase].conj() / shape[phase].norm();
    let phase_at = offset(1, m) + m + phase;
    // the condensations met, by w (a finite-difference column in Δ keeps w)
    let cache: std::cell::RefCell<Vec<std::rc::Rc<Condensed>>> = Default::default();
    let condensed = |w: f64| -> crate::Result<std::rc::Rc<Condensed>> {
        if let Some(c) = cache.borrow().iter().find(|c| c.w == w) {
            return Ok(c.clone());
        }
        let c = std::rc::Rc::new(rotor.condense(w)?);
        let mut kept = cache.borrow_mut();
        kept.insert(0, c.clone());
        kept.truncate(3);
        Ok(c)
    };
    let w0 = mode.eigenvalue[1];
    let mut delta = vec![vec![c64::new(0.0, 0.0); m]; h + 1];
    delta[0] = condensed(w0)?.u[0].clone();
    for (d, s) in delta[1].iter_mut().zip(shape) {
        *d = s * turn * (a / size);
    }
    // the frequency's unknown scaled to the joint's amplitude, so that the unknowns are of one
    // size for the line search's norm and Broyden's update: z_w = w a / w0
    let scale = a / w0;
    let mut z = pack(&delta, m, h);
    z.push(w0 * scale);
    let eval = |z: &[f64]| -> crate::Result<Eval> {
        let w = z[nd] / scale;
        if !(w.is_finite() && w > 0.0) {
            return Err(crate::Error::NoResult {
                analysis: "harmonic balance",
                why: "the whirl frequency fell to zero: no self-excited whirl at this speed".into(),
            });
        }
        let cond = condensed(w)?;
        let delta = unpack(&z[..nd], m, h);
        let (forces, periods) = aft.forces(&delta, w);
        let mut r = balance(&cond, &delta, &forces);
        r.push(z[phase_at]);
        Ok(Eval { r, periods, forces, cond })
    };
    let jacobian = |z: &[f64], e: &Eval| -> crate::Result<Mat<f64>> {
        let inner = tangent_jacobian(&e.cond, &e.periods, &aft.twiddle);
        let mut jac = Mat::<f64>::zeros(nd + 1, nd + 1);
        for a in 0..nd {
            for b in 0..nd {
                jac[(a, b)] = inner[(a, b)];
            }
        }
        let step = 1e-7 * z[nd];
        let mut zw = z.to_vec();
        zw[nd] += step;
        let rw = eval(&zw)?.r;
        for a in 0..=nd {
            jac[(a, nd)] = (rw[a] - e.r[a]) / step;
        }
        jac[(nd, phase_at)] = 1.0;
        Ok(jac)
    };
    let (z, e, iterations) = newton(z, nd, tol, &eval, &jacobian, aft, warnings)?;
    let delta = unpack(&z[..nd], m, h);
    let found = tilt_size(delta[1][2], delta[1][3]);
    if !(found > 1e-6 * a) {
        return Err(crate::Error::NoResult {
            analysis: "harmonic balance",
            why: format!(
                "from the describing function's limit cycle ({a:.3e} rad at {:.3} Hz) the balance fell to rest: no self-excited whirl found",
                start.frequency_hz
            ),
        });
    }
    Ok((delta, e, iterations, start))
}

/// The periodic steady state by harmonic balance (module docs).
pub fn harmonic_balance(sys_full: &System, set: &HarmonicSettings) -> crate::Result<HarmonicBalance> {
    let model = sys_full.model();
    let mut warnings = check(set, model)?;
    let h = set.harmonics;
    let n_samples = set.samples.unwrap_or_else(|| (32 * (2 * h + 1)).max(256));
    let rotor = Rotor::new(model, set)?;
    let (m, sys, joints) = (rotor.m(), &rotor.sys, &rotor.joints);
    let aft = Aft::new(joints, h, n_samples, rotor.spin, set.rpm);
    let (delta, e, iterations, start) = if set.self_excited {
        let (d, e, i, s) = self_excited(sys_full, &rotor, &aft, (set.tolerance, set.max_iterations), &mut warnings)?;
        (d, e, i, Some(s))
    } else {
        let (d, e, i) = forced(&rotor, &aft, (set.tolerance, set.max_iterations), &mut warnings)?;
        (d, e, i, None)
    };
    let w = e.cond.w;
    let cpm = crate::units::rad_to_rpm(w);
    for k in 0..=h {
        model.note_whirl(k as f64 * cpm, &mut warnings);
    }
    for (j, _) in joints.iter().zip(&e.periods).filter(|(_, p)| !p.closed) {
        warnings.push(format!(
            "the forces of '{}' had not repeated after {MAX_PERIODS} periods of the steady motion: its hysteresis loop is not closed (a slow drift); the result is its {MAX_PERIODS}th period",
            j.conn.name
        ));
    }
    let nd = m * (2 * h + 1);
    let residual = inf(&e.r) / inf(&pack(&delta, m, h)[..nd]).max(1e-300);
    // the stations' motion: Q_k = D_k⁻¹ F_k − D_k⁻¹ Bᵀ G_k
    let q: Vec<Vec<c64>> = (0..=h)
        .map(|k| {
            let (f, cols) = &e.cond.solved[k];
            (0..sys.n).map(|r| f[r] - cols.iter().zip(&e.forces[k]).map(|(c, gk)| c[r] * gk).sum::<c64>()).collect()
        })
        .collect();
    // default probes: the disks', or without disks the joints' stations
    let mut probes_at: Vec<usize> = if set.probes.is_empty() { model.disks.iter().map(|d| d.station).collect() } else { set.probes.clone() };
    if probes_at.is_empty() {
        probes_at = joints.iter().flat_map(|j| [j.conn.i, j.conn.j]).filter(|&s| s != 0).collect();
        probes_at.sort_unstable();
        probes_at.dedup();
    }
    let probes = probes_at
        .iter()
        .map(|&s| {
            let at = |k: usize| -> ([f64; 2], [f64; 2]) {
                let (re, im): (Vec<f64>, Vec<f64>) = q[k].iter().map(|z| (z.re, z.im)).unzip();
                let (a, b) = (sys.relative(&re, s, 0), sys.relative(&im, s, 0));
                ([a[0], b[0]], [a[1], b[1]])
            };
            let (x, y): (Vec<[f64; 2]>, Vec<[f64; 2]>) = (0..=h).map(at).unzip();
            HarmonicProbe { station: s, x, y }
        })
        .collect();
    let joints_out = joints
        .iter()
        .enumerate()
        .map(|(jj, j)| HarmonicJoint {
            name: j.conn.name.clone(),
            relative: (0..=h).map(|k| std::array::from_fn(|a| [delta[k][4 * jj + a].re, delta[k][4 * jj + a].im])).collect(),
            tilt_amplitude: tilt_size(delta[1][4 * jj + 2], delta[1][4 * jj + 3]),
            work_per_period: e.periods[jj].work,
            peak_moment: e.periods[jj].peak,
            mean_stiffness: mean_tangent(&e.periods[jj].tangents, &j.k_ref, |t| &t.0),
            mean_damping: mean_tangent(&e.periods[jj].tangents, &j.c_ref, |t| &t.1),
        })
        .collect();
    Ok(HarmonicBalance {
        speed_rpm: set.rpm,
        self_excited: set.self_excited,
        frequency_hz: w / (2.0 * std::f64::consts::PI),
        describing_function: start,
        harmonics: h,
        samples: n_samples,
        iterations,
        residual,
        probes,
        joints: joints_out,
        warnings,
    })
}

/// A tangent averaged over the samples: the reference `base` plus the mean of the samples'
/// differences from it (`part` picks the stiffness or the damping).
fn mean_tangent(tangents: &[(Block, Block)], base: &Block, part: impl Fn(&(Block, Block)) -> &Block) -> Block {
    let n = tangents.len().max(1) as f64;
    std::array::from_fn(|a| std::array::from_fn(|b| base[a][b] + tangents.iter().map(|t| part(t)[a][b]).sum::<f64>() / n))
}

/// The settings and the model checked; the model's notes on the speed (a table held or extended).
fn check(set: &HarmonicSettings, model: &crate::model::Model) -> crate::Result<Vec<String>> {
    if !(set.rpm.is_finite() && set.rpm > 0.0) {
        return Err(crate::Error::invalid("speed", crate::error::num(set.rpm), "a positive speed in rpm"));
    }
    if !(1..=50).contains(&set.harmonics) {
        return Err(crate::Error::invalid("harmonics", set.harmonics, "from 1 to 50"));
    }
    if let Some(n) = set.samples
        && !(2 * set.harmonics + 2..=1 << 16).contains(&n)
    {
        return Err(crate::Error::invalid("samples", n, format!("from {} (twice the harmonics and more) to 65536", 2 * set.harmonics + 2)));
    }
    if !(1..=10_000).contains(&set.max_iterations) {
        return Err(crate::Error::invalid("max_iterations", set.max_iterations, "from 1 to 10000"));
    }
    if !(set.tolerance > 0.0 && set.tolerance < 1e-2) {
        return Err(crate::Error::invalid("tolerance", crate::error::num(set.tolerance), "a relative residual between 0 and 0.01"));
    }
    for u in &set.unbalance {
        u.check(model.n_stations())?;
    }
    model.check_stations("probe", &set.probes)?;
    if !set.unbalance.is_empty() && crate::analysis::response::unbalance_spin_ratio(model, &set.unbalance)? != 1.0 {
        return Err(crate::Error::invalid(
            "unbalance",
            "on a shaft not turning at the speed",
            "unbalances on shafts of spin ratio 1: the steady state's period is one revolution of the speed",
        ));
    }
    let friction = model.connections.iter().filter(|c| c.law.amplitude_dependent()).count();
    if set.self_excited && friction > 1 {
        return Err(crate::Error::invalid(
            "self-excited whirl",
            format!("a model with {friction} friction joints"),
            "a model with one friction joint (the balance starts from the describing function's limit cycle, which handles one)",
        ));
    }
    if set.self_excited && !set.unbalance.is_empty() {
        return Err(crate::Error::invalid(
            "unbalance",
            "with the self-excited whirl",
            "no unbalance: a self-excited whirl forced at the speed as well is quasi-periodic (two base frequencies), which one fundamental cannot hold",
        ));
    }
    for c in model.connections.iter().filter(|c| c.law.amplitude_dependent()).take_while(|_| !set.self_excited) {
        let r = model.shafts[model.shaft_of_station(c.i)].spin_ratio;
        if r.fract() != 0.0 {
            return Err(crate::Error::InvalidModel {
                item: format!("{} '{}'", c.kind.as_str(), c.name),
                problem: format!(
                    "its shaft turns at {r} × the speed: its rotating frame is not periodic with one revolution; harmonic balance needs whole spin ratios"
                ),
            });
        }
    }
    if !model.connections.iter().any(|c| c.law.amplitude_dependent()) {
        return Err(crate::Error::invalid(
            "model",
            "no friction joint",
            "a model with a friction interface (coulomb, stick-slip, micro-slip); a linear model's steady response is `whirl response`",
        ));
    }
    model.check_speed(set.rpm)
}

/// Harmonic k of the external load (reduced): gravity at k = 0, the unbalances at k = 1
/// (`F_x = m e Ω² e^{iψ}`, `F_y = −i F_x`, on a shaft of spin ratio r turning at rΩ: its
/// harmonic is then not k = 1 unless r = 1, which [`check`] does not allow otherwise).
fn load(sys: &System, k: usize, omega: f64, unbalance: &[Unbalance], gravity: &[f64]) -> Vec<c64> {
    let mut f = vec![c64::new(0.0, 0.0); sys.n];
    if k == 0 {
        for (a, g) in f.iter_mut().zip(gravity) {
            a.re = *g;
        }
    }
    if k == 1 {
        let (fr, fi) = crate::analysis::response::unbalance_load(sys, omega, unbalance);
        for (a, (r, i)) in f.iter_mut().zip(fr.iter().zip(&fi)) {
            *a = c64::new(*r, *i);
        }
    }
    f
}

/// The size of a first harmonic's relative tilt `(Θx, Θy)`: `√((|Θx|² + |Θy|²)/2)`, the radius
/// of a circular whirl (the describing function's amplitude).
fn tilt_size(tx: c64, ty: c64) -> f64 {
    ((tx.norm_sqr() + ty.norm_sqr()) / 2.0).sqrt()
}

/// The real unknowns of harmonics `delta[k][a]` (Δ_0 real).
fn pack(delta: &[Vec<c64>], m: usize, h: usize) -> Vec<f64> {
    let mut z = Vec::with_capacity(m * (2 * h + 1));
    z.extend(delta[0].iter().map(|v| v.re));
    for d in &delta[1..=h] {
        z.extend(d.iter().map(|v| v.re));
        z.extend(d.iter().map(|v| v.im));
    }
    z
}

/// Where harmonic k's real parts start among the real unknowns ([`pack`]; its imaginary parts
/// follow, k ≥ 1).
fn offset(k: usize, m: usize) -> usize {
    if k == 0 { 0 } else { m + 2 * m * (k - 1) }
}

/// The harmonics of the real unknowns `z` ([`pack`]).
fn unpack(z: &[f64], m: usize, h: usize) -> Vec<Vec<c64>> {
    let mut out = vec![z[..m].iter().map(|&v| c64::new(v, 0.0)).collect::<Vec<_>>()];
    for k in 1..=h {
        let base = offset(k, m);
        out.push((0..m).map(|a| c64::new(z[base + a], z[base + m + a])).collect());
    }
    out
}

/// A 4×4 block over a joint's `(x, y, θx, θy)`.
type Block = [[f64; 4]; 4];

/// A joint over the last period of an [`Aft`] evaluation.
struct JointPeriod {
    /// the work of its moment on the rotor, J
    work: f64,
    /// its largest moment, N·m
    peak: f64,
    /// whether its forces repeated
    closed: bool,
    /// at each sample its law's tangents less the reference ones, `∂g/∂Δ` and `∂g/∂Δ̇`
    tangents: Vec<(Block, Block)>,
    /// its slider states and the time at the end
    end: SliderEnd,
}

/// The alternating frequency–time evaluation of the joints' forces (module docs).
struct Aft<'a> {
    joints: &'a [Joint<'a>],
    h: usize,
    n: usize,
    /// the speed, rad/s and rpm: the joints' frames turn at their spin ratio times it
    spin: f64,
    rpm: f64,
    /// `e^{−2πiks/N}` at the samples s of a period, k = 0 … H
    twiddle: Vec<Vec<c64>>,
    /// per joint, its slider states and the time at the end of the last accepted evaluation
    /// ([`Aft::commit`]), where the next one starts (none: at rest, at time 0)
    warm: std::cell::RefCell<Vec<Option<SliderEnd>>>,
}

impl<'a> Aft<'a> {
    fn new(joints: &'a [Joint<'a>], h: usize, n: usize, spin: f64, rpm: f64) -> Aft<'a> {
        let twiddle = (0..=h).map(|k| (0..n).map(|s| c64::from_polar(1.0, -2.0 * std::f64::consts::PI * (k * s) as f64 / n as f64)).collect()).collect();
        Aft { joints, h, n, spin, rpm, twiddle, warm: std::cell::RefCell::new(vec![None; joints.len()]) }
    }

    /// Start the next evaluations from where `periods` (an accepted iterate's) ended: the
    /// hysteresis loops of a nearby motion close in a period or two, not from rest.
    fn commit(&self, periods: &[JointPeriod]) {
        *self.warm.borrow_mut() = periods.iter().map(|p| Some(p.end.clone())).collect();
    }

    /// The harmonics `G_k` of the joints' forces less their reference part for the motion of
    /// fundamental frequency w (rad/s), and per joint the work of its moment on the rotor per
    /// period, its largest moment, whether its forces repeated within [`MAX_PERIODS`] periods,
    /// and its tangents at the samples. Time runs on from period to period, the joints' frames
    /// turning with it: a self-excited whirl's period is not a revolution's, and the slider
    /// states in the rotating frame need not repeat where the forces in the fixed frame do.
    fn forces(&self, delta: &[Vec<c64>], w: f64) -> (Vec<Vec<c64>>, Vec<JointPeriod>) {
        let (h, n) = (self.h, self.n);
        let m = 4 * self.joints.len();
        let period = 2.0 * std::f64::consts::PI / w;
        let dt = period / n as f64;
        // the motion at each sample
        let sample = |s: usize| -> (Vec<f64>, Vec<f64>) {
            let (mut d, mut v) = (vec![0.0; m], vec![0.0; m]);
            for (k, dk) in delta.iter().enumerate().take(h + 1) {
                let e = self.twiddle[k][s].conj();
                for a in 0..m {
                    let z = dk[a] * e;
                    d[a] += z.re;
                    // d/dt Re(Δ e^{ikwt}) = Re(ikw Δ e^{ikwt})
                    v[a] -= k as f64 * w * z.im;
                }
            }
            (d, v)
        };
        let at_samples: Vec<(Vec<f64>, Vec<f64>)> = (0..n).map(sample).collect();
        let mut g = vec![vec![0.0; m]; n];
        let mut per_joint = Vec::with_capacity(self.joints.len());
        for (jj, j) in self.joints.iter().enumerate() {
            let start = self.warm.borrow()[jj].clone();
            let Stepped { forces, tangents, closed, end } = self.step_law(j, jj, &at_samples, dt, start);
            let (mut work, mut peak) = (0.0, 0.0f64);
            for s in 0..n {
                let (d, v) = (&at_samples[s].0[4 * jj..4 * jj + 4], &at_samples[s].1[4 * jj..4 * jj + 4]);
                work -= (0..4).map(|a| forces[s][a] * v[a]).sum::<f64>() * dt;
                peak = peak.max(forces[s][2].hypot(forces[s][3]));
                for a in 0..4 {
                    let reference: f64 = (0..4).map(|b| j.k_ref[a][b] * d[b] + j.c_ref[a][b] * v[b]).sum();
                    g[s][4 * jj + a] = forces[s][a] - reference;
                }
            }
            per_joint.push(JointPeriod { work, peak, closed, tangents, end });
        }
        // back to harmonics
        let harmonics = (0..=h)
            .map(|k| {
                let f = if k == 0 { 1.0 / n as f64 } else { 2.0 / n as f64 };
                (0..m).map(|a| (0..n).map(|s| g[s][a] * self.twiddle[k][s]).sum::<c64>() * f).collect()
            })
            .collect();
        (harmonics, per_joint)
    }

    /// Joint `j` (the `jj`th) stepped through the motion at the samples (`dt` apart) period
    /// after period from its slider at rest until its forces repeat: its forces and tangents
    /// less the reference ones at the samples of the last period.
    fn step_law(&self, j: &Joint, jj: usize, motion: &[(Vec<f64>, Vec<f64>)], dt: f64, start: Option<SliderEnd>) -> Stepped {
        let n = self.n;
        let law = &j.conn.law;
        let (mut state, t0) = start.unwrap_or_else(|| (vec![0.0; law.internal_states()], 0.0));
        let mut periods = 0;
        let mut next = state.clone();
        let mut forces = vec![[0.0; 4]; n];
        let mut tangents = vec![([[0.0; 4]; 4], [[0.0; 4]; 4]); n];
        let mut closed = false;
        for p in 0..MAX_PERIODS {
            periods = p + 1;
            let (mut change, mut big) = (0.0f64, 0.0f64);
            for (s, (dm, vm)) in motion.iter().enumerate() {
                let t = t0 + (p * n + s) as f64 * dt;
                // (time 0: the fit at the start, as in every analysis but a run in time)
                let ctx = TimeContext { rpm: self.rpm, spin: j.ratio * self.spin, angle: j.ratio * self.spin * t, time: 0.0 };
                let d: [f64; 4] = std::array::from_fn(|a| dm[4 * jj + a]);
                let v: [f64; 4] = std::array::from_fn(|a| vm[4 * jj + a]);
                let ft = law.force(&ctx, &d, &v, &state, &mut next);
                std::mem::swap(&mut state, &mut next);
                for (f, was) in ft.force.iter().zip(&forces[s]) {
                    change = change.max((f - was).abs());
                    big = big.max(f.abs());
                }
                forces[s] = ft.force;
                tangents[s] = (
                    std::array::from_fn(|a| std::array::from_fn(|b| ft.stiffness[a][b] - j.k_ref[a][b])),
                    std::array::from_fn(|a| std::array::from_fn(|b| ft.damping[a][b] - j.c_ref[a][b])),
                );
            }
            if law.internal_states() == 0 || (p > 0 && change <= 1e-12 * big.max(1e-300)) {
                closed = true;
                break;
            }
        }
        Stepped { forces, tangents, closed, end: (state, t0 + (periods * n) as f64 * dt) }
    }
}

/// A joint's slider states and the time where an evaluation ended.
type SliderEnd = (Vec<f64>, f64);

/// A joint's law stepped through a period ([`Aft::step_law`]).
struct Stepped {
    forces: Vec<[f64; 4]>,
    tangents: Vec<(Block, Block)>,
    closed: bool,
    end: SliderEnd,
}
