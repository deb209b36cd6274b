//! Time integration of the rotor with its nonlinear (friction) interface laws, at constant
//! speed or over a run-up or coast-down, with unbalance, gravity and initial conditions (theory
//! manual §4.7).
//!
//! **Equations.** `M q̈ + C(Ω) q̇ + K(Ω) q + g(q, q̇, s, t) = f(t)`: the linear part is assembled
//! at the speed without the amplitude-dependent connections; each of those adds its force
//! `g = f(Δ, Δ̇, s)` and tangent from its law's time-domain contract
//! ([`crate::model::law::ConnectionLaw::force`]), with the shaft's angle `φ(t) = ∫ Ω dt` for its
//! rotating frame and its internal state s (a slider) committed at the end of each step. Over a
//! run-up the speed is `Ω(t) = Ω_a + (Ω_b − Ω_a) t / T` (so `φ = Ω_a t + (Ω_b − Ω_a) t²/(2T)`,
//! angular acceleration `α = (Ω_b − Ω_a)/T`) and the speed-dependent matrices (gyroscopics,
//! bearing tables) are re-assembled whenever the speed has moved by [`SPEED_UPDATE_RPM`].
//!
//! **Loads.** An unbalance `m e` at phase ψ on a shaft of spin ratio r turns with the angle
//! `ϑ = r φ + ψ`: `f_x = m e (ϑ̇² cos ϑ + ϑ̈ sin ϑ)`, `f_y = m e (ϑ̇² sin ϑ − ϑ̈ cos ϑ)`
//! (Friswell et al. 2010, §6.2, with the angular-acceleration terms of a run-up). Gravity is
//! `−g M e_y` (Y vertical, g = 9.80665 m/s²; [`crate::assembly::System::gravity_load`]); the run
//! starts from rest in the undeflected position, so gravity also starts a transient.
//!
//! **Integrator.** The generalized-α method (Chung & Hulbert 1993): implicit, unconditionally
//! stable, second-order accurate, with the spectral radius ρ∞ at infinite frequency as its one
//! parameter — `α_m = (2ρ∞ − 1)/(ρ∞ + 1)`, `α_f = ρ∞/(ρ∞ + 1)`, `γ = 1/2 − α_m + α_f`,
//! `β = (1 − α_m + α_f)²/4` and the balance
//! `(1 − α_m) M a_{n+1} + α_m M a_n + (1 − α_f)(C v + K q + g − f)_{n+1} + α_f (C v + K q + g − f)_n = 0`
//! with Newmark's updates of v and q. ρ∞ = 1 is the average-acceleration rule (no numerical
//! dissipation); the default 0.8 damps the step-to-step chatter that a sticking joint's stiff
//! regularization excites in that rule, while the low-frequency whirl loses next to nothing
//! (the tests hold the Coulomb whirl's amplitude to 2 % and its energy balance to 1 %). Each
//! step is solved by Newton's method on the displacements to a relative change of 1e-10 (at
//! most 50 iterations). The Jacobian is the constant
//! `(1 − α_f)(K + γ/(βh) C) + (1 − α_m)/(βh²) M`, factored once per step size and speed, plus
//! the friction tangents on the few coordinates of the nonlinear connections, added by the
//! Sherman–Morrison–Woodbury identity; each Newton step is halved until the residual's norm
//! falls (a backtracking line search: the regularized Coulomb law saturates a few ε from stick,
//! where a full step overshoots). Massless coordinates are algebraic equations of the same
//! system, solved with it.
//!
//! **Step control.** With a tolerance, the local error of each step is estimated as
//! `e = (β − 1/6) h² (q̈_{n+1} − q̈_n)` (Zienkiewicz & Xie 1991) on the massive coordinates and
//! compared with `tol · max|q|` (the largest displacement met so far): a step over it is redone
//! at half the size, and after a step under an eighth of it the size doubles (the error scales
//! as h³), never above the maximum step `dt`. A step whose Newton iteration fails is also
//! halved, down to `dt / 2²⁰`. Without a tolerance every step is `dt`. Samples are written on a
//! uniform grid by cubic Hermite interpolation between steps, so spectra see uniform samples
//! whatever the steps were.
//!
//! **Steady state.** Over the last quarter of the run the relative tilt across each
//! nonlinear interface is measured; when its amplitude is steady (within 2 % over that window)
//! and has not decayed, it is reported as the limit cycle with the frequency of its zero
//! crossings and the work the friction moment does on the rotor per cycle,
//! `W = ∮ −f · dΔ` (J; positive: it feeds the whirl; Jafri 2007, eq. 21), integrated by the
//! trapezoidal rule over the window.

use faer::Mat;
use faer::linalg::solvers::Solve;
use serde::Serialize;

use crate::assembly::System;
use crate::model::law::TimeContext;
use crate::units::{rad_to_rpm, rpm_to_rad};

/// The speed change, rpm, after which a run-up re-assembles its speed-dependent matrices.
pub const SPEED_UPDATE_RPM: f64 = 0.5;

/// An initial displacement or velocity of one station coordinate.
#[derive(Clone, Copy, Debug)]
pub struct Initial {
    /// the station
    pub station: usize,
    /// 0 x, 1 y, 2 θx, 3 θy
    pub dof: usize,
    /// m or rad (displacement), m/s or rad/s (velocity)
    pub value: f64,
    /// a velocity rather than a displacement
    pub velocity: bool,
}

pub use crate::analysis::response::Unbalance;

/// What to simulate.
#[derive(Clone, Debug)]
pub struct SimulationSettings {
    /// speed at the start, rpm
    pub rpm: f64,
    /// speed at the end of a run-up or coast-down, rpm (`None`: constant speed)
    pub end_rpm: Option<f64>,
    /// simulated time, s
    pub duration: f64,
    /// the time step (fixed), or the largest step (with a tolerance), s
    pub dt: f64,
    /// relative local error per step for the step control (`None`: fixed steps)
    pub tolerance: Option<f64>,
    /// initial conditions (the rest starts at rest)
    pub initial: Vec<Initial>,
    /// unbalances
    pub unbalance: Vec<Unbalance>,
    /// gravity in −y
    pub gravity: bool,
    /// stations whose x and y are recorded (empty: the disks', else the interfaces')
    pub probes: Vec<usize>,
    /// the generalized-α method's spectral radius at infinite frequency ρ∞ (1: no numerical
    /// dissipation, the average-acceleration rule; smaller damps the chatter of a sticking
    /// friction joint's stiff regularization)
    pub rho_inf: f64,
}

impl SimulationSettings {
    /// Constant speed, fixed steps, no loads, default probes.
    pub fn new(rpm: f64, duration: f64, dt: f64) -> SimulationSettings {
        SimulationSettings {
            rpm,
            end_rpm: None,
            duration,
            dt,
            tolerance: None,
            initial: Vec::new(),
            unbalance: Vec::new(),
            gravity: false,
            probes: Vec::new(),
            rho_inf: 0.8,
        }
    }
}

/// One friction interface in the steady whirl.
#[derive(Clone, Debug, Serialize)]
pub struct SteadyInterface {
    /// the interface's name
    pub id: String,
    /// amplitude of the relative tilt across it, rad
    pub tilt_amplitude: f64,
    /// work of its friction moment on the rotor per whirl cycle, J (> 0: feeds the whirl)
    pub work_per_cycle: f64,
}

/// The steady whirl found in time.
#[derive(Clone, Debug, Serialize)]
pub struct SteadyWhirl {
    /// frequency of the relative tilt's zero crossings, Hz
    pub frequency_hz: f64,
    /// the friction interfaces
    pub interfaces: Vec<SteadyInterface>,
}

/// The motion of one station.
#[derive(Clone, Debug, Serialize)]
pub struct Probe {
    /// the station
    pub station: usize,
    /// x at the sample times, m
    pub x: Vec<f64>,
    /// y at the sample times, m
    pub y: Vec<f64>,
}

/// The result of a run.
#[derive(Clone, Debug, Serialize)]
pub struct Simulation {
    /// the speed at the start, rpm
    pub speed_rpm: f64,
    /// the speed at the end, rpm (equal to `speed_rpm` at constant speed)
    pub end_speed_rpm: f64,
    /// the largest (or fixed) time step, s
    pub dt: f64,
    /// steps taken (accepted)
    pub steps: usize,
    /// steps redone at a smaller size
    pub rejected_steps: usize,
    /// the smallest step taken, s
    pub min_step: f64,
    /// the sample interval, s
    pub sample_interval: f64,
    /// sample times, s
    pub time: Vec<f64>,
    /// the speed at the sample times, rpm
    pub speed: Vec<f64>,
    /// per interface: its name and the relative tilt (θx, θy) at the sample times, rad
    pub interface_tilt: Vec<(String, Vec<[f64; 2]>)>,
    /// the probes' motion
    pub probes: Vec<Probe>,
    /// per friction interface: the work its moment has done on the rotor since t = 0, J, at the
    /// sample times
    pub friction_work: Vec<(String, Vec<f64>)>,
    /// the steady whirl, `None` (null) when the motion decays or has not settled
    pub limit_cycle: Option<SteadyWhirl>,
    /// what the steady-state check found
    pub notes: Vec<String>,
}

/// The speed profile of a run.
#[derive(Clone, Copy)]
struct Profile {
    w0: f64,
    alpha: f64,
}

impl Profile {
    fn speed(&self, t: f64) -> f64 {
        self.w0 + self.alpha * t
    }
    fn angle(&self, t: f64) -> f64 {
        self.w0 * t + 0.5 * self.alpha * t * t
    }
}

fn mul(a: &Mat<f64>, x: &[f64], out: &mut [f64]) {
    let n = x.len();
    for (i, o) in out.iter_mut().enumerate() {
        *o = (0..n).map(|j| a[(i, j)] * x[j]).sum();
    }
}

/// The factored step matrix `J0 = K + c1 C + c0 M` and `S = J0⁻¹ U` for the Woodbury update.
struct StepMatrix {
    lu: faer::linalg::solvers::PartialPivLu<f64>,
    s: Mat<f64>,
    h: f64,
    rpm: f64,
}

/// Run the simulation (module docs).
pub fn simulate(sys_full: &System, set: &SimulationSettings) -> crate::Result<Simulation> {
    let bad = crate::Error::invalid;
    if !(set.dt > 0.0 && set.dt.is_finite() && set.duration > 0.0 && set.duration.is_finite()) || set.duration / set.dt > 1e7 {
        return Err(bad("duration / dt", crate::error::num(set.duration / set.dt), "need a finite dt > 0, a finite duration > 0 and at most 1e7 steps"));
    }
    for (name, v) in [("speed", Some(set.rpm)), ("end speed", set.end_rpm)] {
        if let Some(v) = v
            && !(0.0..=crate::units::MAX_RPM).contains(&v)
        {
            return Err(bad(name, crate::error::num(v), "a finite speed ≥ 0 rpm"));
        }
    }
    if let Some(tol) = set.tolerance
        && !(tol > 1e-14 && tol < 1.0)
    {
        return Err(bad("tolerance", crate::error::num(tol), "a relative error per step between 1e-14 and 1"));
    }
    let model = sys_full.model();
    let n_st = model.n_stations();
    for u in &set.unbalance {
        u.check(n_st)?;
    }
    model.check_stations("probe", &set.probes)?;
    let nl: Vec<usize> = (0..model.connections.len()).filter(|&i| model.connections[i].law.amplitude_dependent()).collect();
    let mut linear_model = model.clone();
    linear_model.connections.retain(|c| !c.law.amplitude_dependent());
    let sys = System::new(&linear_model)?;
    let n = sys.n;
    let end_rpm = set.end_rpm.unwrap_or(set.rpm);
    let profile = Profile { w0: rpm_to_rad(set.rpm), alpha: rpm_to_rad(end_rpm - set.rpm) / set.duration };
    let rpm_at = |t: f64| rad_to_rpm(profile.speed(t));
    let spin_ratio = |s: usize| model.shafts[model.shaft_of_station(s)].spin_ratio;

    // initial state
    let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
    for ic in &set.initial {
        if ic.station == 0 || ic.station > n_st || ic.dof > 3 {
            return Err(bad("initial", format!("{}:{}", ic.station, ic.dof), &format!("a station 1..{n_st} and a coordinate x, y, ax or ay")));
        }
        let nd = model.node_of_station(ic.station);
        // physical (x, y, θx, θy) → internal (x, y, sx, sy): θx = −sy, θy = sx
        let (k, sign) = [(0, 1.0), (1, 1.0), (3, -1.0), (2, 1.0)][ic.dof];
        let row = &sys.reduction.map[4 * nd + k];
        let [(r, t)] = row[..] else {
            return Err(bad("initial", format!("station {}", ic.station), "a station whose coordinates are its own (not tied to another, not clamped)"));
        };
        let target = if ic.velocity { &mut v } else { &mut q };
        target[r] = sign * ic.value / t;
    }
    let gravity = if set.gravity { sys.gravity_load(crate::units::G0) } else { vec![0.0; n] };
    // external load at time t
    let external = |t: f64, f: &mut [f64]| {
        f.copy_from_slice(&gravity);
        for u in &set.unbalance {
            let r = spin_ratio(u.station);
            let (th, w, a) = (r * profile.angle(t) + u.phase, r * profile.speed(t), r * profile.alpha);
            let (s, c) = th.sin_cos();
            let fu = [u.magnitude * (w * w * c + a * s), u.magnitude * (w * w * s - a * c), 0.0, 0.0];
            // Pᵀ f_u at the station's reduced coordinates
            sys.add_connection_force(f, u.station, 0, &fu);
        }
    };
    let mut states: Vec<Vec<f64>> = nl.iter().map(|&i| vec![0.0; model.connections[i].law.internal_states()]).collect();
    // the reduced coordinates the nonlinear connections touch (the Woodbury update's U)
    let mut idx: Vec<usize> = Vec::new();
    for &ci in &nl {
        for s in [model.connections[ci].i, model.connections[ci].j] {
            if s == 0 {
                continue;
            }
            let nd = model.node_of_station(s);
            for k in 0..4 {
                idx.extend(sys.reduction.map[4 * nd + k].iter().map(|&(r, _)| r));
            }
        }
    }
    idx.sort_unstable();
    idx.dedup();
    let nr = idx.len();
    // nonlinear forces into `r` (left-hand side) and their tangents into `kt`, `ct` at (q, v, t);
    // returns the power −Σ f·Δ̇ of each friction connection on the rotor
    let nonlinear = |q: &[f64], v: &[f64], t: f64, states: &[Vec<f64>], next: &mut [Vec<f64>], r: &mut [f64], kt: &mut Mat<f64>, ct: &mut Mat<f64>| {
        let mut power = vec![0.0; nl.len()];
        for (k, &ci) in nl.iter().enumerate() {
            let c = &model.connections[ci];
            let ratio = spin_ratio(c.i);
            let ctx = TimeContext { rpm: rpm_at(t), spin: ratio * profile.speed(t), angle: ratio * profile.angle(t) };
            let dv = sys.relative(v, c.i, c.j);
            let ft = c.law.force(&ctx, &sys.relative(q, c.i, c.j), &dv, &states[k], &mut next[k]);
            power[k] = -(0..4).map(|a| ft.force[a] * dv[a]).sum::<f64>();
            sys.add_connection_force(r, c.i, c.j, &ft.force);
            sys.add_connection_block(kt, c.i, c.j, &ft.stiffness);
            sys.add_connection_block(ct, c.i, c.j, &ft.damping);
        }
        power
    };
    let clear = |m: &mut Mat<f64>| {
        for &a in &idx {
            for &b in &idx {
                m[(a, b)] = 0.0;
            }
        }
    };
    let mut mats = sys.at(set.rpm, Default::default());
    let mut mats_rpm = set.rpm;
    // the massive coordinates: initial acceleration M a = f − (C v + K q + g), and the error norm
    let massive: Vec<usize> = {
        let lines = sys.m.nonzero_lines();
        (0..n).filter(|&i| lines[i]).collect()
    };
    let (mut kt, mut ct) = (Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n));
    let mut acc = vec![0.0; n];
    let mut power0;
    // the nonlinear and the external force at the start of the step
    let (mut g0, mut f0) = (vec![0.0; n], vec![0.0; n]);
    {
        let g = &mut g0;
        let mut scratch = states.clone();
        power0 = nonlinear(&q, &v, 0.0, &states, &mut scratch, g, &mut kt, &mut ct);
        clear(&mut kt);
        clear(&mut ct);
        let (mut cv, mut kq, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        mul(&mats.c, &v, &mut cv);
        mul(&mats.k, &q, &mut kq);
        external(0.0, &mut f);
        f0.copy_from_slice(&f);
        let rhs = Mat::<f64>::from_fn(massive.len(), 1, |i, _| f[massive[i]] - (cv[massive[i]] + kq[massive[i]] + g[massive[i]]));
        let mm = Mat::<f64>::from_fn(massive.len(), massive.len(), |i, j| mats.m[(massive[i], massive[j])]);
        let a = mm.partial_piv_lu().solve(&rhs);
        for (i, &m) in massive.iter().enumerate() {
            acc[m] = a[(i, 0)];
        }
    }
    if !(0.0..=1.0).contains(&set.rho_inf) {
        return Err(bad("rho_inf", crate::error::num(set.rho_inf), "a spectral radius at infinite frequency from 0 to 1"));
    }
    // generalized-α (Chung & Hulbert 1993) from ρ∞
    let rho = set.rho_inf;
    let (am, af) = ((2.0 * rho - 1.0) / (rho + 1.0), rho / (rho + 1.0));
    let gamma = 0.5 - am + af;
    let beta = 0.25 * (1.0 - am + af).powi(2);
    let adaptive = set.tolerance.is_some();
    let h_max = set.dt;
    let h_min = set.dt / f64::from(1u32 << 20);
    let samples = ((set.duration / h_max).ceil() as usize).clamp(1, 20_000);
    let ds = set.duration / samples as f64;
    // traced: every interface (friction or linear) and every other friction connection
    let traced: Vec<usize> =
        (0..model.connections.len()).filter(|&i| model.connections[i].kind == crate::model::ConnectionKind::Interface || nl.contains(&i)).collect();
    let probes: Vec<usize> = if !set.probes.is_empty() {
        set.probes.clone()
    } else {
        let mut p: Vec<usize> = model.disks.iter().map(|d| d.station).collect();
        if p.is_empty() {
            p = traced.iter().map(|&ci| model.connections[ci].i).filter(|&s| s != 0).collect();
        }
        if p.is_empty() {
            p.push(n_st.div_ceil(2));
        }
        p.sort_unstable();
        p.dedup();
        p
    };
    // the recorded quantities of a state: each traced tilt (2) and each probe's x, y (2)
    let record = |q: &[f64]| -> Vec<f64> {
        let mut out = Vec::with_capacity(2 * (traced.len() + probes.len()));
        for &ci in &traced {
            let d = sys.relative(q, model.connections[ci].i, model.connections[ci].j);
            out.extend([d[2], d[3]]);
        }
        for &s in &probes {
            let d = sys.relative(q, s, 0);
            out.extend([d[0], d[1]]);
        }
        out
    };
    // the recorded quantities and their rates at the start of the step (the end of the last one)
    let (mut x0, mut d0) = (record(&q), record(&v));
    let mut rows: Vec<Vec<f64>> = vec![x0.clone()];
    let mut work_rows: Vec<Vec<f64>> = vec![vec![0.0; nl.len()]];
    let mut out = Simulation {
        speed_rpm: set.rpm,
        end_speed_rpm: end_rpm,
        dt: h_max,
        steps: 0,
        rejected_steps: 0,
        min_step: h_max,
        sample_interval: ds,
        time: vec![0.0],
        speed: vec![set.rpm],
        interface_tilt: Vec::new(),
        probes: Vec::new(),
        friction_work: Vec::new(),
        limit_cycle: None,
        notes: Vec::new(),
    };
    let factor = |mats: &crate::assembly::Matrices, h: f64, rpm: f64| -> StepMatrix {
        let (c0, c1) = (1.0 / (beta * h * h), gamma / (beta * h));
        let j0 = Mat::<f64>::from_fn(n, n, |i, j| (1.0 - af) * (mats.k[(i, j)] + c1 * mats.c[(i, j)]) + (1.0 - am) * c0 * mats.m[(i, j)]);
        let lu = j0.partial_piv_lu();
        let u = Mat::<f64>::from_fn(n, nr, |i, j| if i == idx[j] { 1.0 } else { 0.0 });
        let s = lu.solve(&u);
        StepMatrix { lu, s, h, rpm }
    };
    let mut step_matrix: Option<StepMatrix> = None;
    let mut t = 0.0;
    let mut h = if adaptive { h_max / 4.0 } else { h_max };
    let mut work = vec![0.0; nl.len()];
    let mut qscale = q.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let (mut r, mut tmp1, mut tmp2, mut tmp3, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut next_sample = 1usize;
    let task = crate::progress::Task::start("simulate", 1000);
    while set.duration - t > 1e-12 * set.duration {
        task.set((1000.0 * t / set.duration) as usize);
        if out.steps + out.rejected_steps >= 10_000_000 {
            return Err(crate::Error::NoResult { analysis: "simulate", why: format!("more than 1e7 steps before t = {t:.6} s; loosen the tolerance") });
        }
        let h_step = h.min(set.duration - t);
        let t1 = t + h_step;
        let rpm1 = rpm_at(t1);
        if (rpm1 - mats_rpm).abs() > SPEED_UPDATE_RPM {
            mats = sys.at(rpm1, Default::default());
            mats_rpm = rpm1;
        }
        if step_matrix.as_ref().is_none_or(|s| s.h != h_step || s.rpm != mats_rpm) {
            step_matrix = Some(factor(&mats, h_step, mats_rpm));
        }
        let sm = step_matrix.as_ref().expect("factored above");
        let c1 = gamma / (beta * h_step);
        external(t1, &mut f);
        // the start-of-step part of the balance: α_m M a_n + α_f (C v_n + K q_n + g_n − f_n)
        let mut start = vec![0.0; n];
        mul(&mats.m, &acc, &mut tmp1);
        mul(&mats.c, &v, &mut tmp2);
        mul(&mats.k, &q, &mut tmp3);
        for i in 0..n {
            start[i] = am * tmp1[i] + af * (tmp2[i] + tmp3[i] + g0[i] - f0[i]);
        }
        let mut q1 = q.clone();
        let mut next = states.clone();
        let newmark = |q1: &[f64], a1: &mut [f64], v1: &mut [f64]| {
            for i in 0..n {
                a1[i] = (q1[i] - q[i] - h_step * v[i]) / (beta * h_step * h_step) - (1.0 - 2.0 * beta) / (2.0 * beta) * acc[i];
                v1[i] = v[i] + h_step * ((1.0 - gamma) * acc[i] + gamma * a1[i]);
            }
        };
        let (mut a1, mut v1) = (vec![0.0; n], vec![0.0; n]);
        // the residual of the balance at q1 into r (and the friction tangents into kt, ct); its norm
        let mut residual = |q1: &[f64], next: &mut [Vec<f64>], r: &mut [f64], kt: &mut Mat<f64>, ct: &mut Mat<f64>| -> f64 {
            newmark(q1, &mut a1, &mut v1);
            r.iter_mut().for_each(|x| *x = 0.0);
            nonlinear(q1, &v1, t1, &states, next, r, kt, ct);
            mul(&mats.m, &a1, &mut tmp1);
            mul(&mats.c, &v1, &mut tmp2);
            mul(&mats.k, q1, &mut tmp3);
            for i in 0..n {
                r[i] = -((1.0 - am) * tmp1[i] + (1.0 - af) * (r[i] + tmp2[i] + tmp3[i] - f[i]) + start[i]);
            }
            r.iter().map(|x| x * x).sum::<f64>().sqrt()
        };
        let mut converged = false;
        let mut norm = residual(&q1, &mut next, &mut r, &mut kt, &mut ct);
        let mut r_try = vec![0.0; n];
        for _ in 0..50 {
            // (J0 + U B Uᵀ) dq = r:  y = J0⁻¹ r, dq = y − S (I + B Uᵀ S)⁻¹ B Uᵀ y
            let y = sm.lu.solve(&Mat::<f64>::from_fn(n, 1, |i, _| r[i]));
            let mut dq: Vec<f64> = (0..n).map(|i| y[(i, 0)]).collect();
            if nr > 0 {
                let b = Mat::<f64>::from_fn(nr, nr, |a, c| (1.0 - af) * (kt[(idx[a], idx[c])] + c1 * ct[(idx[a], idx[c])]));
                let by = Mat::<f64>::from_fn(nr, 1, |a, _| (0..nr).map(|c| b[(a, c)] * y[(idx[c], 0)]).sum());
                let small = Mat::<f64>::from_fn(nr, nr, |a, c| f64::from(u8::from(a == c)) + (0..nr).map(|e| b[(a, e)] * sm.s[(idx[e], c)]).sum::<f64>());
                let z = small.partial_piv_lu().solve(&by);
                for (i, d) in dq.iter_mut().enumerate() {
                    *d -= (0..nr).map(|c| sm.s[(i, c)] * z[(c, 0)]).sum::<f64>();
                }
            }
            clear(&mut kt);
            clear(&mut ct);
            // backtracking on the residual's norm: a regularized friction law saturates a little
            // away from stick, where a full Newton step overshoots
            let mut lambda = 1.0;
            let mut q_try = q1.clone();
            loop {
                for i in 0..n {
                    q_try[i] = q1[i] + lambda * dq[i];
                }
                let n_try = residual(&q_try, &mut next, &mut r_try, &mut kt, &mut ct);
                if nr == 0 || n_try <= (1.0 - 1e-4 * lambda) * norm || lambda < 1e-3 || !n_try.is_finite() {
                    norm = n_try;
                    break;
                }
                clear(&mut kt);
                clear(&mut ct);
                lambda *= 0.5;
            }
            std::mem::swap(&mut r, &mut r_try);
            let (mut change, mut size) = (0.0f64, 0.0f64);
            for i in 0..n {
                change = change.max((q_try[i] - q1[i]).abs());
                size = size.max(q_try[i].abs());
            }
            q1 = q_try;
            if !change.is_finite() || !norm.is_finite() {
                break;
            }
            if change <= 1e-10 * size.max(1e-300) || change == 0.0 || norm == 0.0 {
                converged = true;
                break;
            }
        }
        clear(&mut kt);
        clear(&mut ct);
        if !converged {
            if h_step > h_min {
                h = h_step / 2.0;
                out.rejected_steps += 1;
                continue;
            }
            return Err(crate::Error::NoResult {
                analysis: "simulate",
                why: format!("Newton's method did not converge in the step to t = {t1:.6} s even at dt = {h_step:.3e} s"),
            });
        }
        newmark(&q1, &mut a1, &mut v1);
        let mut ratio = 0.0;
        if let Some(tol) = set.tolerance {
            let scale = q1.iter().fold(qscale, |a, x| a.max(x.abs())).max(1e-300);
            let err = massive.iter().map(|&i| ((beta - 1.0 / 6.0) * h_step * h_step * (a1[i] - acc[i])).abs()).fold(0.0, f64::max);
            ratio = err / (tol * scale);
            if ratio > 1.0 && h_step > h_min {
                h = h_step / 2.0;
                out.rejected_steps += 1;
                continue;
            }
        }
        // commit the slider states for this converged step
        r.iter_mut().for_each(|x| *x = 0.0);
        let power1 = nonlinear(&q1, &v1, t1, &states, &mut next, &mut r, &mut kt, &mut ct);
        clear(&mut kt);
        clear(&mut ct);
        states = next;
        g0.copy_from_slice(&r);
        f0.copy_from_slice(&f);
        let w0 = work.clone();
        for k in 0..nl.len() {
            work[k] += 0.5 * h_step * (power0[k] + power1[k]);
        }
        // samples in (t, t1] by cubic Hermite interpolation
        let (x1, d1) = (record(&q1), record(&v1));
        while next_sample <= samples && next_sample as f64 * ds <= t1 + 1e-9 * ds {
            let ts = next_sample as f64 * ds;
            let s = ((ts - t) / h_step).clamp(0.0, 1.0);
            let (h00, h10, h01, h11) = (2.0 * s.powi(3) - 3.0 * s * s + 1.0, s.powi(3) - 2.0 * s * s + s, -2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
            rows.push((0..x0.len()).map(|k| h00 * x0[k] + h10 * h_step * d0[k] + h01 * x1[k] + h11 * h_step * d1[k]).collect());
            work_rows.push((0..nl.len()).map(|k| w0[k] + s * (work[k] - w0[k])).collect());
            out.time.push(ts);
            out.speed.push(rpm_at(ts));
            next_sample += 1;
        }
        qscale = q1.iter().fold(qscale, |a, x| a.max(x.abs()));
        (q, v, acc, power0, x0, d0) = (q1, v1, a1, power1, x1, d1);
        t = t1;
        out.steps += 1;
        out.min_step = out.min_step.min(h_step);
        // grow after an easy step (with the step control) or back towards dt after a halving
        // for Newton's sake (fixed steps); a last step shortened to land on the end changes nothing
        if (!adaptive || ratio < 0.125) && h_step == h && h < h_max {
            h = (2.0 * h).min(h_max);
        }
    }
    let nt = traced.len();
    out.interface_tilt =
        traced.iter().enumerate().map(|(k, &ci)| (model.connections[ci].name.clone(), rows.iter().map(|r| [r[2 * k], r[2 * k + 1]]).collect())).collect();
    out.probes = probes
        .iter()
        .enumerate()
        .map(|(k, &s)| Probe { station: s, x: rows.iter().map(|r| r[2 * nt + 2 * k]).collect(), y: rows.iter().map(|r| r[2 * nt + 2 * k + 1]).collect() })
        .collect();
    out.friction_work = nl.iter().enumerate().map(|(k, &ci)| (model.connections[ci].name.clone(), work_rows.iter().map(|w| w[k]).collect())).collect();
    let mut notes = Vec::new();
    let spin_hz = traced.first().map_or(0.0, |&ci| spin_ratio(model.connections[ci].i).abs() * end_rpm / 60.0);
    out.limit_cycle = steady_whirl(&out, spin_hz, &mut notes);
    out.notes = notes;
    Ok(out)
}

/// The steady whirl of the module docs, from the last quarter of the samples; a steady whirl at
/// the running speed `spin_hz` (within 1 %) is forced or locked-in (an unbalance response, or a
/// stuck joint's residual bend turning with the shaft), not a self-excited limit cycle.
fn steady_whirl(sim: &Simulation, spin_hz: f64, notes: &mut Vec<String>) -> Option<SteadyWhirl> {
    let (_, first) = sim.interface_tilt.first()?;
    let n = first.len();
    let from = 3 * n / 4;
    let mut amplitudes = Vec::new();
    for (name, tr) in &sim.interface_tilt {
        let amp: Vec<f64> = tr[from..].iter().map(|x| x[0].hypot(x[1])).collect();
        let (lo, hi) = amp.iter().fold((f64::INFINITY, 0.0f64), |a, &x| (a.0.min(x), a.1.max(x)));
        let start = tr.iter().take(n / 20 + 1).map(|x| x[0].hypot(x[1])).fold(0.0, f64::max);
        if hi <= 1e-3 * start || hi == 0.0 {
            notes.push(format!("interface '{name}': the relative tilt decayed to {} rad", crate::error::num(hi)));
            return None;
        }
        if hi - lo > 0.02 * hi {
            notes.push(format!(
                "interface '{name}': the relative tilt varies from {} to {} rad over the last quarter: not (yet) a steady whirl",
                crate::error::num(lo),
                crate::error::num(hi)
            ));
            return None;
        }
        amplitudes.push((name.clone(), 0.5 * (lo + hi)));
    }
    // frequency from the zero crossings of θx over the window
    let tr = &sim.interface_tilt[0].1;
    let crossings: Vec<f64> = (from + 1..n)
        .filter(|&k| (tr[k - 1][0] < 0.0) != (tr[k][0] < 0.0))
        .map(|k| {
            let (a, b) = (tr[k - 1][0], tr[k][0]);
            sim.time[k - 1] + (sim.time[k] - sim.time[k - 1]) * a / (a - b)
        })
        .collect();
    if crossings.len() < 3 {
        notes.push("too few cycles in the last quarter to measure a frequency; simulate longer".into());
        return None;
    }
    let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    if (1.0 / period - spin_hz).abs() < 0.01 * spin_hz {
        notes.push(format!(
            "the relative tilt settled into a synchronous whirl at the running speed ({:.3} Hz, amplitude {} rad): forced or a stuck joint turning with the shaft, not a self-excited limit cycle",
            1.0 / period,
            crate::error::num(amplitudes[0].1)
        ));
        return None;
    }
    // the friction work over whole cycles between the first and last crossing of the same sign
    let last = crossings.len() - 1 - (crossings.len() - 1) % 2;
    let cycles = last as f64 / 2.0;
    let at = |series: &[f64], time: f64| {
        let k = sim.time.partition_point(|&x| x < time).clamp(1, sim.time.len() - 1);
        let s = (time - sim.time[k - 1]) / (sim.time[k] - sim.time[k - 1]);
        series[k - 1] + s * (series[k] - series[k - 1])
    };
    let interfaces = amplitudes
        .into_iter()
        .map(|(id, tilt_amplitude)| {
            let work_per_cycle =
                sim.friction_work.iter().find(|(name, _)| *name == id).map(|(_, w)| (at(w, crossings[last]) - at(w, crossings[0])) / cycles).unwrap_or(0.0);
            SteadyInterface { id, tilt_amplitude, work_per_cycle }
        })
        .collect();
    Some(SteadyWhirl { frequency_hz: 1.0 / period, interfaces })
}
