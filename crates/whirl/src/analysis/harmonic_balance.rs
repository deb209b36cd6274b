//! The periodic steady forced response of a rotor with friction joints, by harmonic balance
//! with alternating frequency–time evaluation of the friction laws (theory manual §4.10).
//!
//! At a constant speed Ω the unbalance forces turn at Ω and gravity is constant; the friction
//! laws act in their shafts' rotating frames, so that a joint's relative motion, periodic with
//! `T = 2π/Ω` in the fixed frame, is periodic with T in its rotating frame too, and so is its
//! moment: the steady response is periodic with T. Each coordinate is the truncated Fourier
//! series `q(t) = Re Σ_{k=0}^{H} Q_k e^{ikΩt}` (Q_0 real).
//!
//! **Condensation on the joints.** With `B` the map from the reduced coordinates to the
//! joints' relative motions `Δ = B q` (4 per joint, physical `(x, y, θx, θy)`) and
//! `g(t) = f(Δ, Δ̇, s) − K_r Δ − C_r Δ̇` the joints' forces less a reference linear part (their
//! laws' tangent stuck at rest, so that the linear part is the rotor with its joints held),
//! harmonic k of the motion is
//! `Q_k = D_k⁻¹ (F_k − Bᵀ G_k)`, `D_k = K − (kΩ)² M + ikΩ C + Bᵀ (K_r + ikΩ C_r) B`,
//! with the rotor's matrices at Ω and its whirl-dependent terms at the frequency kΩ. Only the
//! joints' motions are unknowns: `R(Δ) = Δ_k − B D_k⁻¹ F_k + (B D_k⁻¹ Bᵀ) G_k(Δ) = 0` for
//! k = 0 … H, 4 (2H + 1) real unknowns a joint.
//!
//! **Alternating frequency–time.** `G_k(Δ)`: the motion sampled at N instants of a period, each
//! joint's law stepped through the samples from its slider states at the period's end, period
//! after period until the states repeat (its hysteresis loop closed), the forces of the last
//! period transformed back (`G_0 = mean g`, `G_k = (2/N) Σ g_j e^{−ikΩt_j}`).
//!
//! **Newton.** From the held joints (`G = 0`), Newton's method on R with a backtracking line
//! search, until `‖R‖ ≤ tol ‖Δ‖` (∞-norms over the unknowns). Its Jacobian comes from the laws'
//! own tangents at the samples, transformed like the forces (one evaluation; each sample's
//! slider state held, so it is exact where the joint sticks or slips steadily); after a step the
//! line search had to cut, from finite differences (one evaluation an unknown).
//!
//! Validated (`tests/harmonic_balance.rs`): joints that never slip give the linear unbalance
//! response and static deflection of the rotor with the joints held, exactly; slipping joints
//! give the steady state of a long `simulate` run, harmonic by harmonic.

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
    /// the highest harmonic H of the speed kept, 1 to 50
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
}

impl HarmonicSettings {
    /// At `rpm` with `harmonics` harmonics, no loads, default samples and probes, tolerance 1e-9.
    pub fn new(rpm: f64, harmonics: usize) -> HarmonicSettings {
        HarmonicSettings { rpm, harmonics, samples: None, unbalance: Vec::new(), gravity: false, probes: Vec::new(), tolerance: 1e-9 }
    }
}

/// A station's steady motion: complex amplitudes `[re, im]` of each harmonic, k = 0 … H
/// (`x(t) = Re Σ X_k e^{ikΩt}`), SI.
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
    /// the work its moment does on the rotor per period, J: `−∫ f·Δ̇ dt` in the fixed frame,
    /// negative where it damps the motion, positive where the slipping joint feeds it (energy
    /// from the drive, through the joint's rotating frame: theory manual §4.5)
    pub work_per_period: f64,
    /// the largest moment it transmits over the period, N·m
    pub peak_moment: f64,
}

/// The periodic steady state ([`harmonic_balance`]).
#[derive(Clone, Debug, Serialize)]
pub struct HarmonicBalance {
    /// the speed, rpm
    pub speed_rpm: f64,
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

/// Most Newton iterations.
const MAX_ITERATIONS: usize = 60;

/// Most periods a law is stepped through for its states to repeat.
const MAX_PERIODS: usize = 40;

/// A friction joint of the run: its connection, its shaft's spin ratio and its reference
/// stiffness and damping (its tangent stuck at rest).
struct Joint<'a> {
    conn: &'a Connection,
    ratio: f64,
    k_ref: [[f64; 4]; 4],
    c_ref: [[f64; 4]; 4],
}

/// The periodic steady forced response by harmonic balance (module docs).
pub fn harmonic_balance(sys_full: &System, set: &HarmonicSettings) -> crate::Result<HarmonicBalance> {
    let model = sys_full.model();
    let mut warnings = check(set, model)?;
    let h = set.harmonics;
    let n_samples = set.samples.unwrap_or_else(|| (32 * (2 * h + 1)).max(256));
    let omega = rpm_to_rad(set.rpm);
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
            let ctx = TimeContext { rpm: set.rpm, spin: ratio * omega, angle: 0.0, time: 0.0 };
            let rest = vec![0.0; c.law.internal_states()];
            let ft = c.law.force(&ctx, &[0.0; 4], &[0.0; 4], &rest, &mut rest.clone());
            Joint { conn: c, ratio, k_ref: ft.stiffness, c_ref: ft.damping }
        })
        .collect();
    let m = 4 * joints.len();
    // Bᵀ's columns: the reduced force of a unit force on each joint component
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
    let relative = |q: &[c64], j: &Joint| -> [c64; 4] {
        let (re, im): (Vec<f64>, Vec<f64>) = q.iter().map(|z| (z.re, z.im)).unzip();
        let (a, b) = (sys.relative(&re, j.conn.i, j.conn.j), sys.relative(&im, j.conn.i, j.conn.j));
        std::array::from_fn(|k| c64::new(a[k], b[k]))
    };
    // per harmonic: D_k⁻¹ F_k and D_k⁻¹ Bᵀ, and their joint components
    let gravity = if set.gravity { sys.gravity_load(crate::units::G0) } else { vec![0.0; sys.n] };
    let mut solved: Vec<(Vec<c64>, Vec<Vec<c64>>)> = Vec::with_capacity(h + 1);
    for k in 0..=h {
        let wk = k as f64 * omega;
        let mats = sys.at_whirl(set.rpm, Default::default(), wk);
        let mut d = Mat::<c64>::from_fn(sys.n, sys.n, |a, b| c64::new(mats.k[(a, b)] - wk * wk * mats.m[(a, b)], wk * mats.c[(a, b)]));
        for (jj, j) in joints.iter().enumerate() {
            for a in 0..4 {
                for b in 0..4 {
                    let v = c64::new(j.k_ref[a][b], wk * j.c_ref[a][b]);
                    if v == c64::new(0.0, 0.0) {
                        continue;
                    }
                    for r in 0..sys.n {
                        let x = bt[4 * jj + a][r];
                        if x == 0.0 {
                            continue;
                        }
                        for (s, y) in bt[4 * jj + b].iter().enumerate() {
                            if *y != 0.0 {
                                d[(r, s)] += v * (x * y);
                            }
                        }
                    }
                }
            }
        }
        let mut rhs = Mat::<c64>::zeros(sys.n, 1 + m);
        let force = load(&sys, k, omega, &set.unbalance, &gravity);
        for r in 0..sys.n {
            rhs[(r, 0)] = force[r];
            for (c, col) in bt.iter().enumerate() {
                rhs[(r, 1 + c)] = c64::new(col[r], 0.0);
            }
        }
        let x = d.partial_piv_lu().solve(&rhs);
        if (0..sys.n).any(|r| (0..=m).any(|c| !(x[(r, c)].re.is_finite() && x[(r, c)].im.is_finite()))) {
            return Err(crate::Error::Singular { part: crate::error::SingularPart::DynamicStiffness, speed_rpm: Some(set.rpm) });
        }
        let col = |c: usize| (0..sys.n).map(|r| x[(r, c)]).collect::<Vec<c64>>();
        solved.push((col(0), (1..=m).map(col).collect()));
    }
    // the joints' parts: u_k = B D_k⁻¹ F_k, G_k = B D_k⁻¹ Bᵀ (column c: B of D_k⁻¹ Bᵀ e_c)
    let on_joints = |q: &[c64]| -> Vec<c64> { joints.iter().flat_map(|j| relative(q, j)).collect() };
    let u: Vec<Vec<c64>> = solved.iter().map(|(f, _)| on_joints(f)).collect();
    let g: Vec<Vec<Vec<c64>>> = solved.iter().map(|(_, cols)| cols.iter().map(|c| on_joints(c)).collect()).collect();
    let aft = Aft::new(&joints, h, n_samples, omega, set.rpm);
    // unknowns: Δ_0 (m reals), then Re and Im of Δ_k, k = 1 … H
    let residual_and_tangents = |z: &[f64]| -> (Vec<f64>, Vec<JointPeriod>) {
        let delta = unpack(z, m, h);
        let (forces, periods) = aft.forces(&delta);
        let mut r = Vec::with_capacity(z.len());
        for k in 0..=h {
            let mut rk: Vec<c64> = (0..m).map(|a| delta[k][a] - u[k][a]).collect();
            for (c, col) in g[k].iter().enumerate() {
                for a in 0..m {
                    rk[a] += col[a] * forces[k][c];
                }
            }
            r.extend(rk.iter().map(|v| v.re));
            if k > 0 {
                r.extend(rk.iter().map(|v| v.im));
            }
        }
        (r, periods)
    };
    let residual = |z: &[f64]| residual_and_tangents(z).0;
    // the Jacobian from the laws' tangents at the samples (each step's own, its slider state
    // held): ∂R_k/∂z = I + (B D_k⁻¹ Bᵀ) ∂G_k/∂z, ∂G_k/∂z the transform of
    // (∂g/∂Δ) ∂Δ/∂z + (∂g/∂Δ̇) ∂Δ̇/∂z
    let twiddle = &aft.twiddle;
    let tangent_jacobian = |periods: &[JointPeriod]| -> Mat<f64> {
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
            let lw = l as f64 * omega;
            let mut dg = vec![[c64::new(0.0, 0.0); 4]; h + 1];
            for (s, (kt, ct)) in tangents.iter().enumerate() {
                // e^{ilΩt_s} = conj of twiddle[l][s]: cos = re, sin = −im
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
            for k in 0..=h {
                let row0 = offset(k, m);
                for a in 0..m {
                    let v: c64 = (0..4).map(|c| g[k][4 * jj + c][a] * dg[k][c]).sum();
                    jac[(row0 + a, p)] += v.re;
                    if k > 0 {
                        jac[(row0 + m + a, p)] += v.im;
                    }
                }
            }
        }
        jac
    };
    let inf = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut z = pack(&u, m, h);
    let (mut r, mut periods) = residual_and_tangents(&z);
    let mut iterations = 0;
    let scale = |z: &[f64]| inf(z).max(1e-300);
    // the laws' tangents make a Jacobian of one evaluation; where their held slider states make
    // it too poor for the line search, one by finite differences (one evaluation an unknown)
    let mut by_differences = false;
    while inf(&r) > set.tolerance * scale(&z) {
        if iterations == MAX_ITERATIONS {
            warnings.push(format!("Newton's method stopped after {MAX_ITERATIONS} iterations at ‖R‖/‖Δ‖ = {:.2e}", inf(&r) / scale(&z)));
            break;
        }
        iterations += 1;
        let nz = z.len();
        let jac = if by_differences {
            let step = 1e-7 * scale(&z);
            let mut jac = Mat::<f64>::zeros(nz, nz);
            for c in 0..nz {
                let mut zc = z.clone();
                zc[c] += step;
                let rc = residual(&zc);
                for a in 0..nz {
                    jac[(a, c)] = (rc[a] - r[a]) / step;
                }
            }
            jac
        } else {
            tangent_jacobian(&periods)
        };
        let rhs = Mat::<f64>::from_fn(nz, 1, |a, _| -r[a]);
        let dz = jac.partial_piv_lu().solve(&rhs);
        let before = inf(&r);
        let mut t = 1.0;
        let mut improved = false;
        while t >= 1e-4 {
            let trial: Vec<f64> = (0..nz).map(|a| z[a] + t * dz[(a, 0)]).collect();
            let (rt, pt) = residual_and_tangents(&trial);
            if inf(&rt) < before {
                (z, r, periods, improved) = (trial, rt, pt, true);
                break;
            }
            t *= 0.5;
        }
        if !improved {
            if by_differences {
                warnings.push(format!("Newton's method made no progress at ‖R‖/‖Δ‖ = {:.2e}", inf(&r) / scale(&z)));
                break;
            }
            by_differences = true;
        } else {
            // a full step keeps the cheap Jacobian; a cut one asks for the exact one
            by_differences = t < 1.0;
        }
        if !z.iter().all(|v| v.is_finite()) {
            return Err(crate::Error::invalid(
                "harmonic balance",
                "diverged",
                "a speed and loads at which the steady state exists; try more harmonics or samples",
            ));
        }
    }
    for k in 0..=h {
        model.note_whirl(k as f64 * set.rpm, &mut warnings);
    }
    let delta = unpack(&z, m, h);
    let (forces, per_joint) = aft.forces(&delta);
    for (j, _) in joints.iter().zip(&per_joint).filter(|(_, p)| !p.closed) {
        warnings.push(format!(
            "the slider states of '{}' had not repeated after {MAX_PERIODS} periods of the steady motion: its hysteresis loop is not closed (a slow drift); the result is its {MAX_PERIODS}th period",
            j.conn.name
        ));
    }
    // the stations' motion: Q_k = D_k⁻¹ F_k − D_k⁻¹ Bᵀ G_k
    let q: Vec<Vec<c64>> = (0..=h)
        .map(|k| {
            let (f, cols) = &solved[k];
            (0..sys.n).map(|r| f[r] - cols.iter().zip(&forces[k]).map(|(c, gk)| c[r] * gk).sum::<c64>()).collect()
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
            work_per_period: per_joint[jj].work,
            peak_moment: per_joint[jj].peak,
        })
        .collect();
    Ok(HarmonicBalance {
        speed_rpm: set.rpm,
        harmonics: h,
        samples: n_samples,
        iterations,
        residual: inf(&r) / scale(&z),
        probes,
        joints: joints_out,
        warnings,
    })
}

/// The settings and the model checked; the model's notes on the speed (a table held or extended).
fn check(set: &HarmonicSettings, model: &crate::model::Model) -> crate::Result<Vec<String>> {
    if !(set.rpm.is_finite() && set.rpm > 0.0) {
        return Err(crate::Error::invalid("speed", crate::error::num(set.rpm), "a positive speed in rpm (the period of the steady state is one revolution)"));
    }
    if !(1..=50).contains(&set.harmonics) {
        return Err(crate::Error::invalid("harmonics", set.harmonics, "from 1 to 50"));
    }
    if let Some(n) = set.samples
        && !(2 * set.harmonics + 2..=1 << 16).contains(&n)
    {
        return Err(crate::Error::invalid("samples", n, format!("from {} (twice the harmonics and more) to 65536", 2 * set.harmonics + 2)));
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
    for c in model.connections.iter().filter(|c| c.law.amplitude_dependent()) {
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
    /// whether its slider states repeated
    closed: bool,
    /// at each sample its law's tangents less the reference ones, `∂g/∂Δ` and `∂g/∂Δ̇`
    tangents: Vec<(Block, Block)>,
}

/// The alternating frequency–time evaluation of the joints' forces (module docs).
struct Aft<'a> {
    joints: &'a [Joint<'a>],
    h: usize,
    n: usize,
    omega: f64,
    rpm: f64,
    period: f64,
    /// `e^{−ikΩt_s}` at the samples `t_s = sT/N`, k = 0 … H
    twiddle: Vec<Vec<c64>>,
}

impl<'a> Aft<'a> {
    fn new(joints: &'a [Joint<'a>], h: usize, n: usize, omega: f64, rpm: f64) -> Aft<'a> {
        let twiddle = (0..=h).map(|k| (0..n).map(|s| c64::from_polar(1.0, -2.0 * std::f64::consts::PI * (k * s) as f64 / n as f64)).collect()).collect();
        Aft { joints, h, n, omega, rpm, period: 2.0 * std::f64::consts::PI / omega, twiddle }
    }

    /// The harmonics `G_k` of the joints' forces less their reference part, and per joint the
    /// work of its moment on the rotor per period, its largest moment and whether its states
    /// repeated within [`MAX_PERIODS`] periods.
    fn forces(&self, delta: &[Vec<c64>]) -> (Vec<Vec<c64>>, Vec<JointPeriod>) {
        let (h, n, w) = (self.h, self.n, self.omega);
        let m = 4 * self.joints.len();
        let times: Vec<f64> = (0..n).map(|j| j as f64 * self.period / n as f64).collect();
        // the motion at each sample
        let sample = |s: usize| -> (Vec<f64>, Vec<f64>) {
            let (mut d, mut v) = (vec![0.0; m], vec![0.0; m]);
            for (k, dk) in delta.iter().enumerate().take(h + 1) {
                let e = self.twiddle[k][s].conj();
                for a in 0..m {
                    let z = dk[a] * e;
                    d[a] += z.re;
                    // d/dt Re(Δ e^{ikΩt}) = Re(ikΩ Δ e^{ikΩt})
                    v[a] -= k as f64 * w * z.im;
                }
            }
            (d, v)
        };
        let motion: Vec<(Vec<f64>, Vec<f64>)> = (0..n).map(sample).collect();
        let mut g = vec![vec![0.0; m]; n];
        let mut per_joint = Vec::with_capacity(self.joints.len());
        for (jj, j) in self.joints.iter().enumerate() {
            let law = &j.conn.law;
            let mut state = vec![0.0; law.internal_states()];
            let mut next = state.clone();
            let mut forces = vec![[0.0; 4]; n];
            let mut tangents = vec![([[0.0; 4]; 4], [[0.0; 4]; 4]); n];
            let mut closed = false;
            for _ in 0..MAX_PERIODS {
                let start = state.clone();
                for (s, &t) in times.iter().enumerate() {
                    // (time 0: the fit at the start, as in every analysis but a run in time)
                    let ctx = TimeContext { rpm: self.rpm, spin: j.ratio * w, angle: j.ratio * w * t, time: 0.0 };
                    let d: [f64; 4] = std::array::from_fn(|a| motion[s].0[4 * jj + a]);
                    let v: [f64; 4] = std::array::from_fn(|a| motion[s].1[4 * jj + a]);
                    let ft = law.force(&ctx, &d, &v, &state, &mut next);
                    forces[s] = ft.force;
                    tangents[s] = (
                        std::array::from_fn(|a| std::array::from_fn(|b| ft.stiffness[a][b] - j.k_ref[a][b])),
                        std::array::from_fn(|a| std::array::from_fn(|b| ft.damping[a][b] - j.c_ref[a][b])),
                    );
                    std::mem::swap(&mut state, &mut next);
                }
                let big = start.iter().chain(&state).fold(0.0f64, |a, x| a.max(x.abs()));
                if start.iter().zip(&state).all(|(a, b)| (a - b).abs() <= 1e-12 * big.max(1e-300)) {
                    closed = true;
                    break;
                }
            }
            let (mut work, mut peak) = (0.0, 0.0f64);
            for s in 0..n {
                let (d, v) = (&motion[s].0[4 * jj..4 * jj + 4], &motion[s].1[4 * jj..4 * jj + 4]);
                work -= (0..4).map(|a| forces[s][a] * v[a]).sum::<f64>() * self.period / n as f64;
                peak = peak.max(forces[s][2].hypot(forces[s][3]));
                for a in 0..4 {
                    let reference: f64 = (0..4).map(|b| j.k_ref[a][b] * d[b] + j.c_ref[a][b] * v[b]).sum();
                    g[s][4 * jj + a] = forces[s][a] - reference;
                }
            }
            per_joint.push(JointPeriod { work, peak, closed, tangents });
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
}
