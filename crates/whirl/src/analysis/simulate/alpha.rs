//! The generalized-α step (Chung & Hulbert 1993; theory manual §4.7).
//!
//! From ρ∞, the spectral radius at infinite frequency: `α_m = (2ρ∞ − 1)/(ρ∞ + 1)`,
//! `α_f = ρ∞/(ρ∞ + 1)`, `γ = 1/2 − α_m + α_f`, `β = (1 − α_m + α_f)²/4`, and the balance
//! `(1 − α_m) M a_{n+1} + α_m M a_n + (1 − α_f)(C v + K q + g − f)_{n+1} + α_f (C v + K q + g − f)_n = 0`
//! with Newmark's `q_{n+1} = q_n + h v_n + h² ((1/2 − β) a_n + β a_{n+1})`,
//! `v_{n+1} = v_n + h ((1 − γ) a_n + γ a_{n+1})`. Each step is solved by Newton's method on
//! `q_{n+1}` to a relative change of 1e-10 (at most 50 iterations) from the Taylor predictor
//! `q_n + h v_n + h² a_n / 2`. Its matrix is the constant
//! `J0 = (1 − α_f)(K + γ/(βh) C) + (1 − α_m)/(βh²) M`, factored once per step size and speed
//! over the model's band ([`crate::solver::band`]), plus the friction tangents `U B Uᵀ` on the
//! joints' coordinates ([`super::joints`]) by the Sherman–Morrison–Woodbury identity,
//! `(J0 + U B Uᵀ)⁻¹ r = y − S (I + B Uᵀ S)⁻¹ B Uᵀ y` with `y = J0⁻¹ r`, `S = J0⁻¹ U`. Each Newton
//! step is halved until the residual's norm falls (the regularized Coulomb law saturates a few ε
//! from stick, where a full step overshoots). The iterates' residuals are carried in the
//! low-rank form of [`GeneralizedAlpha::attempt`], so that a step costs one product with the
//! matrices and one back-substitution however many Newton iterations it takes. Without friction
//! the balance is linear in `q_{n+1}` and one solve is exact.

use super::joints::Joints;
use super::loads::{Loads, Profile};
use crate::assembly::{SparseMatrices, System};
use crate::error::SimulationFailure;
use crate::solver::band::{Band, BandLu};

/// The generalized-α parameters from ρ∞ (module docs).
#[derive(Clone, Copy, Debug)]
pub(super) struct Params {
    pub am: f64,
    pub af: f64,
    pub gamma: f64,
    pub beta: f64,
}

impl Params {
    pub fn new(rho: f64) -> Params {
        let (am, af) = ((2.0 * rho - 1.0) / (rho + 1.0), rho / (rho + 1.0));
        Params { am, af, gamma: 0.5 - am + af, beta: 0.25 * (1.0 - am + af).powi(2) }
    }
}

/// The factorizations kept at one speed (step sizes dt, dt/2, … dt/2⁷).
const KEPT_FACTORIZATIONS: usize = 8;

/// `J0` factored for one step size and speed, with `S = J0⁻¹ U` by columns.
struct Factored<'b> {
    lu: BandLu<'b, f64>,
    s: Vec<f64>,
    /// `Uᵀ S`, `nr × nr` by columns
    s_idx: Vec<f64>,
    h: f64,
    rpm: f64,
}

/// The work arrays of the Woodbury correction over the joints' `nr` coordinates: `Uᵀ y`, the
/// capacitance matrix `I + B Uᵀ S` (by columns), z and `Uᵀ δ`.
struct Capacitance {
    uy: Vec<f64>,
    capacitance: Vec<f64>,
    z: Vec<f64>,
    ud: Vec<f64>,
}

impl Capacitance {
    fn new(nr: usize) -> Capacitance {
        Capacitance { uy: vec![0.0; nr], capacitance: vec![0.0; nr * nr], z: vec![0.0; nr], ud: vec![0.0; nr] }
    }
}

/// The state at the start of a step, or at the end of a trial step.
#[derive(Clone)]
pub(super) struct State {
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    /// the joints' slider states
    pub sliders: Vec<Vec<f64>>,
    /// the friction forces (left-hand side) and the external load
    pub g: Vec<f64>,
    pub f: Vec<f64>,
    /// each joint's power on the rotor
    pub power: Vec<f64>,
}

/// The integrator: the state, the matrices at the current speed, the factorization and the
/// work arrays of one step.
pub(super) struct GeneralizedAlpha<'a> {
    p: Params,
    sys: &'a System,
    band: &'a Band,
    joints: &'a Joints<'a>,
    loads: &'a Loads<'a>,
    profile: Profile,
    mats: SparseMatrices,
    mats_rpm: f64,
    /// the factorizations at the matrices' speed, one per step size met (the step control uses
    /// dt / 2^k, a few sizes), the one in use last
    factored: Vec<Factored<'a>>,
    /// the accepted state and the trial step's end state
    pub now: State,
    pub trial: State,
    // work arrays: the residual, the three mixed states of the balance, J0⁻¹ r0, the Newton
    // step, B and B Uᵀ δ
    r: Vec<f64>,
    mix: [Vec<f64>; 3],
    y0: Vec<f64>,
    dq: Vec<f64>,
    b: Vec<f64>,
    bud: Vec<f64>,
    small: Capacitance,
    q_try: Vec<f64>,
    kt: Vec<f64>,
    ct: Vec<f64>,
}

impl<'a> GeneralizedAlpha<'a> {
    /// The integrator at t = 0 from `(q, v)` for steps up to h, with the initial acceleration of
    /// [`GeneralizedAlpha::initial_acceleration`].
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        sys: &'a System,
        band: &'a Band,
        joints: &'a Joints<'a>,
        loads: &'a Loads<'a>,
        profile: Profile,
        rho: f64,
        h: f64,
        q: Vec<f64>,
        v: Vec<f64>,
    ) -> crate::Result<GeneralizedAlpha<'a>> {
        let n = sys.n;
        let rpm = profile.rpm(0.0);
        let mats = sys.sparse_at(rpm, Default::default());
        let nl = joints.len();
        let (kt, ct) = joints.zero_tangents();
        let zero = State { q, v, a: vec![0.0; n], sliders: joints.rest_states(), g: vec![0.0; n], f: vec![0.0; n], power: vec![0.0; nl] };
        let mut me = GeneralizedAlpha {
            p: Params::new(rho),
            sys,
            band,
            joints,
            loads,
            profile,
            mats,
            mats_rpm: rpm,
            factored: Vec::new(),
            trial: zero.clone(),
            now: zero,
            r: vec![0.0; n],
            mix: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            y0: vec![0.0; n],
            dq: vec![0.0; n],
            b: vec![0.0; kt.len()],
            bud: vec![0.0; joints.idx.len()],
            small: Capacitance::new(joints.idx.len()),
            q_try: vec![0.0; n],
            kt,
            ct,
        };
        me.initial_acceleration(h)?;
        Ok(me)
    }

    /// The acceleration at t = 0 from the balance on the massive coordinates,
    /// `(M + γ h C_t) a = f − (C v + K q + g)` with `C_t` the joints' damping tangent and h the
    /// largest step: a joint at rest is stuck, its regularized law a damper of the order of
    /// `M_s/ε`, and without its term the first step would start from an acceleration that
    /// slips it (a relative slip rate many ε wide, where the law is saturated and Newton's
    /// method has no tangent to follow); with it, the stuck joint's relative acceleration is
    /// small, as it is in the step that follows. A free joint's term is an O(h) change of the
    /// starting acceleration only.
    fn initial_acceleration(&mut self, h: f64) -> crate::Result<()> {
        let s = &mut self.now;
        let mut scratch = s.sliders.clone();
        self.joints.eval(&s.q, &s.v, 0.0, &s.sliders, &mut scratch, &mut s.g, &mut s.power, Some((&mut self.kt[..], &mut self.ct[..])));
        self.loads.at(0.0, &mut s.f);
        let mut rhs: Vec<f64> = s.f.iter().zip(&s.g).map(|(f, g)| f - g).collect();
        self.mats.c.mul_add(-1.0, &s.v, &mut rhs);
        self.mats.k.mul_add(-1.0, &s.q, &mut rhs);
        let massive = massive(self.sys);
        let mut mm = faer::Mat::<f64>::from_fn(massive.len(), massive.len(), |i, j| self.mats.m.get(massive[i], massive[j]));
        let idx = &self.joints.idx;
        let nr = idx.len();
        let at: Vec<Option<usize>> = idx.iter().map(|r| massive.iter().position(|m| m == r)).collect();
        for (a, pa) in at.iter().enumerate() {
            for (b, pb) in at.iter().enumerate() {
                if let (Some(i), Some(j)) = (pa, pb) {
                    mm[(*i, *j)] += self.p.gamma * h * self.ct[a + nr * b];
                }
            }
        }
        self.clear_tangents();
        let b = faer::Mat::<f64>::from_fn(massive.len(), 1, |i, _| rhs[massive[i]]);
        let acc = faer::linalg::solvers::Solve::solve(&mm.partial_piv_lu(), &b);
        let s = &mut self.now;
        for (i, &m) in massive.iter().enumerate() {
            s.a[m] = acc[(i, 0)];
        }
        if s.a.iter().all(|x| x.is_finite()) { Ok(()) } else { Err(crate::Error::Simulation { time_s: 0.0, failure: SimulationFailure::InitialAcceleration }) }
    }

    /// The local error estimate of the trial step of size h, `(β − 1/6) h² (a_{n+1} − a_n)`
    /// (Zienkiewicz & Xie 1991), into `e`.
    pub fn error(&self, h: f64, e: &mut [f64]) {
        let c = (self.p.beta - 1.0 / 6.0) * h * h;
        for ((e, a1), a0) in e.iter_mut().zip(&self.trial.a).zip(&self.now.a) {
            *e = c * (a1 - a0);
        }
    }

    /// Accept the trial step.
    pub fn accept(&mut self) {
        std::mem::swap(&mut self.now, &mut self.trial);
    }

    /// Factor `J0` for step size h at the matrices' speed, unless it is among the kept ones;
    /// the one for h is put last.
    fn factor(&mut self, t: f64, h: f64) -> crate::Result<()> {
        if self.factored.first().is_some_and(|f| f.rpm != self.mats_rpm) {
            self.factored.clear();
        }
        if let Some(k) = self.factored.iter().position(|f| f.h == h) {
            let f = self.factored.remove(k);
            self.factored.push(f);
            return Ok(());
        }
        let Params { am, af, gamma, beta } = self.p;
        let (c0, c1) = (1.0 / (beta * h * h), gamma / (beta * h));
        let scaled = |x: &crate::assembly::SparseMatrix, a: f64| x.values().iter().map(|v| a * v).collect::<Vec<f64>>();
        let (m, c, k) = (scaled(&self.mats.m, (1.0 - am) * c0), scaled(&self.mats.c, (1.0 - af) * c1), scaled(&self.mats.k, 1.0 - af));
        let lu = self
            .band
            .factor(&m, &c, &k, 1.0)
            .ok_or(crate::Error::Simulation { time_s: t, failure: SimulationFailure::SingularStepMatrix { speed_rpm: self.mats_rpm } })?;
        let n = self.sys.n;
        let idx = &self.joints.idx;
        let mut s = vec![0.0; n * idx.len()];
        for (col, &r) in idx.iter().enumerate() {
            let column = &mut s[col * n..(col + 1) * n];
            column[r] = 1.0;
            lu.solve_in_place(column);
        }
        if self.factored.len() == KEPT_FACTORIZATIONS {
            self.factored.remove(0);
        }
        let nr = idx.len();
        let s_idx = (0..nr * nr).map(|k| s[(k / nr) * n + idx[k % nr]]).collect();
        self.factored.push(Factored { lu, s, s_idx, h, rpm: self.mats_rpm });
        Ok(())
    }

    /// Newmark's velocity and acceleration at the end of a step of size h ending at `q1`.
    fn newmark(&self, h: f64, q1: &[f64], a1: &mut [f64], v1: &mut [f64]) {
        let Params { gamma, beta, .. } = self.p;
        let s = &self.now;
        for i in 0..q1.len() {
            a1[i] = (q1[i] - s.q[i] - h * s.v[i]) / (beta * h * h) - (1.0 - 2.0 * beta) / (2.0 * beta) * s.a[i];
            v1[i] = s.v[i] + h * ((1.0 - gamma) * s.a[i] + gamma * a1[i]);
        }
    }

    /// The trial's v and a by Newmark from `q1`, and its friction forces, slider states and
    /// power at `q1` (tangents added to kt, ct when asked).
    fn trial_at(&mut self, h: f64, t1: f64, q1: &[f64], tangents: bool) {
        let (mut a1, mut v1) = (std::mem::take(&mut self.trial.a), std::mem::take(&mut self.trial.v));
        self.newmark(h, q1, &mut a1, &mut v1);
        (self.trial.a, self.trial.v) = (a1, v1);
        let t = &mut self.trial;
        t.g.iter_mut().for_each(|x| *x = 0.0);
        let tan = if tangents { Some((&mut self.kt[..], &mut self.ct[..])) } else { None };
        self.joints.eval(q1, &t.v, t1, &self.now.sliders, &mut t.sliders, &mut t.g, &mut t.power, tan);
    }

    /// The residual of the balance at the trial state (end of the step, [`GeneralizedAlpha::trial_at`])
    /// into `self.r`, in one pass over the matrices' pattern:
    /// `r = −[M ((1 − α_m) a₁ + α_m a_n) + C ((1 − α_f) v₁ + α_f v_n) + K ((1 − α_f) q₁ + α_f q_n)
    /// + (1 − α_f)(g₁ − f₁) + α_f (g_n − f_n)]`.
    fn residual(&mut self, q1: &[f64]) {
        let Params { am, af, .. } = self.p;
        let (s, t) = (&self.now, &self.trial);
        let [ma, cv, kq] = &mut self.mix;
        for i in 0..q1.len() {
            self.r[i] = -((1.0 - af) * (t.g[i] - t.f[i]) + af * (s.g[i] - s.f[i]));
            ma[i] = (1.0 - am) * t.a[i] + am * s.a[i];
            cv[i] = (1.0 - af) * t.v[i] + af * s.v[i];
            kq[i] = (1.0 - af) * q1[i] + af * s.q[i];
        }
        let m = &self.mats;
        crate::assembly::SparseMatrix::mul_add_three([(-1.0, &m.m, ma), (-1.0, &m.c, cv), (-1.0, &m.k, kq)], &mut self.r);
    }

    /// `y0 = J0⁻¹ r` by the band LU of the current step size.
    fn solve_linear(&mut self) {
        let fac = self.factored.last().expect("factored before the step");
        self.y0.copy_from_slice(&self.r);
        fac.lu.solve_in_place(&mut self.y0);
    }

    /// The Newton step `δ = (J0 + U B Uᵀ)⁻¹ (ρ r0 + U w)` into `self.dq`, with the tangents in
    /// kt, ct: `J0⁻¹` of the residual is `y = ρ y0 + S w`, and by the Woodbury identity
    /// `δ = y − S z`, `(I + B Uᵀ S) z = B Uᵀ y` (module docs). Also `B Uᵀ δ` into `self.bud`,
    /// what the step leaves of the linear balance on the joints' coordinates.
    fn newton_step(&mut self, h: f64, rho: f64, w: &[f64]) {
        let n = self.sys.n;
        let fac = self.factored.last().expect("factored before the step");
        let idx = &self.joints.idx;
        let nr = idx.len();
        let Params { af, gamma, beta, .. } = self.p;
        let c1 = gamma / (beta * h);
        // B = (1 − α_f)(K_t + c1 C_t), nr × nr by columns
        for (b, (k, c)) in self.b.iter_mut().zip(self.kt.iter().zip(&self.ct)) {
            *b = (1.0 - af) * (k + c1 * c);
        }
        let us = &fac.s_idx;
        // Uᵀ y
        let uy = &mut self.small.uy;
        for a in 0..nr {
            uy[a] = rho * self.y0[idx[a]] + (0..nr).map(|c| us[a + nr * c] * w[c]).sum::<f64>();
        }
        // I + B Uᵀ S and B Uᵀ y, over B's nonzero entries (a slipping joint's are few)
        let Capacitance { uy, capacitance: cap, z, ud } = &mut self.small;
        cap.iter_mut().enumerate().for_each(|(k, x)| *x = f64::from(u8::from(k % nr == k / nr)));
        z.iter_mut().for_each(|x| *x = 0.0);
        for e in 0..nr {
            for a in 0..nr {
                let bae = self.b[a + nr * e];
                if bae != 0.0 {
                    z[a] += bae * uy[e];
                    for c in 0..nr {
                        cap[a + nr * c] += bae * us[e + nr * c];
                    }
                }
            }
        }
        if !crate::solver::small::solve_in_place(cap, z) {
            // a singular capacitance matrix: the step with J0 alone (B = 0, so that the
            // residual's update below stays exact; Newton's method converges more slowly, or the
            // step is rejected)
            z.iter_mut().for_each(|x| *x = 0.0);
            self.b.iter_mut().for_each(|x| *x = 0.0);
        }
        // δ = ρ y0 + S (w − z)
        for (d, y) in self.dq.iter_mut().zip(&self.y0) {
            *d = rho * y;
        }
        for c in 0..nr {
            let x = w[c] - z[c];
            for (d, s) in self.dq.iter_mut().zip(&fac.s[c * n..(c + 1) * n]) {
                *d += s * x;
            }
        }
        // B Uᵀ δ with Uᵀ δ = Uᵀ y − Uᵀ S z
        for a in 0..nr {
            ud[a] = uy[a] - (0..nr).map(|c| us[a + nr * c] * z[c]).sum::<f64>();
        }
        for a in 0..nr {
            self.bud[a] = (0..nr).map(|e| self.b[a + nr * e] * ud[e]).sum();
        }
    }

    /// Try a step of size h from t: `Ok(true)` when Newton's method converged (the trial state
    /// is then the end of the step), `Ok(false)` when it did not.
    ///
    /// The balance's linear part is affine in `q₁` with the Jacobian `−J0`, so after the
    /// predictor's residual `r0` and `y0 = J0⁻¹ r0` every Newton iterate's residual has the form
    /// `ρ r0 + U w`: a step `λδ` with `(J0 + U B Uᵀ) δ = r` leaves
    /// `r' = (1 − λ) r + λ U B Uᵀ δ − (1 − α_f) U (g' − g)` (the friction forces live on the
    /// joints' coordinates). An iteration then costs the joints' forces and a few products with
    /// `S`, not a product with the matrices and a back-substitution; its residual's norm is
    /// `‖ρ r0 + U w‖² = ρ² ‖r0‖² + 2ρ w·Uᵀr0 + ‖w‖²`.
    pub fn attempt(&mut self, t: f64, h: f64) -> crate::Result<bool> {
        let n = self.sys.n;
        let t1 = t + h;
        let rpm1 = self.profile.rpm(t1);
        if (rpm1 - self.mats_rpm).abs() > super::SPEED_UPDATE_RPM {
            self.mats = self.sys.sparse_at(rpm1, Default::default());
            self.mats_rpm = rpm1;
        }
        self.factor(t, h)?;
        let mut f1 = std::mem::take(&mut self.trial.f);
        self.loads.at(t1, &mut f1);
        self.trial.f = f1;
        let s = &self.now;
        let mut q1: Vec<f64> = (0..n).map(|i| s.q[i] + h * s.v[i] + 0.5 * h * h * s.a[i]).collect();
        let friction = !self.joints.idx.is_empty();
        self.clear_tangents();
        self.trial_at(h, t1, &q1, friction);
        self.residual(&q1);
        self.solve_linear();
        if !friction {
            for (q, d) in q1.iter_mut().zip(&self.y0) {
                *q += d;
            }
            let (mut a1, mut v1) = (std::mem::take(&mut self.trial.a), std::mem::take(&mut self.trial.v));
            self.newmark(h, &q1, &mut a1, &mut v1);
            (self.trial.a, self.trial.v, self.trial.q) = (a1, v1, q1);
            return Ok(self.trial.q.iter().all(|x| x.is_finite()));
        }
        let idx = &self.joints.idx;
        let nr = idx.len();
        let r0_idx: Vec<f64> = idx.iter().map(|&i| self.r[i]).collect();
        let r0_norm2 = self.r.iter().map(|x| x * x).sum::<f64>();
        let norm_of = |rho: f64, w: &[f64]| (rho * rho * r0_norm2 + (0..nr).map(|a| w[a] * (2.0 * rho * r0_idx[a] + w[a])).sum::<f64>()).max(0.0).sqrt();
        let (mut rho, mut w, mut w_try) = (1.0, vec![0.0; nr], vec![0.0; nr]);
        let mut g_idx: Vec<f64> = idx.iter().map(|&i| self.trial.g[i]).collect();
        let mut norm = r0_norm2.sqrt();
        let mut previous;
        let af = self.p.af;
        for _ in 0..50 {
            self.newton_step(h, rho, &w);
            self.clear_tangents();
            // backtracking on the residual's norm
            let mut lambda = 1.0;
            let mut q_try = std::mem::take(&mut self.q_try);
            loop {
                for i in 0..n {
                    q_try[i] = q1[i] + lambda * self.dq[i];
                }
                self.trial_at(h, t1, &q_try, true);
                for a in 0..nr {
                    w_try[a] = (1.0 - lambda) * w[a] + lambda * self.bud[a] - (1.0 - af) * (self.trial.g[self.joints.idx[a]] - g_idx[a]);
                }
                let n_try = norm_of((1.0 - lambda) * rho, &w_try);
                if n_try <= (1.0 - 1e-4 * lambda) * norm || lambda < 1e-3 || !n_try.is_finite() {
                    (previous, norm) = (norm, n_try);
                    break;
                }
                self.clear_tangents();
                lambda *= 0.5;
            }
            rho *= 1.0 - lambda;
            std::mem::swap(&mut w, &mut w_try);
            for (g, &i) in g_idx.iter_mut().zip(&self.joints.idx) {
                *g = self.trial.g[i];
            }
            let (mut change, mut size) = (0.0f64, 0.0f64);
            for i in 0..n {
                change = change.max((q_try[i] - q1[i]).abs());
                size = size.max(q_try[i].abs());
            }
            std::mem::swap(&mut q1, &mut q_try);
            self.q_try = q_try;
            if !change.is_finite() || !norm.is_finite() {
                return Ok(false);
            }
            // converged: the last change below 1e-10 of the displacements, or a full step that
            // left a residual so much smaller than the one it started from that the next change,
            // about `change · |r_new|/|r_old|` for Newton's method, would be below 1e-12 of them
            let next = if lambda == 1.0 { change * norm / previous.max(1e-300) } else { f64::INFINITY };
            if change <= 1e-10 * size.max(1e-300) || next <= 1e-12 * size || change == 0.0 || norm == 0.0 {
                // the trial's v, a, g, sliders and power are those of q1 (the last evaluation)
                self.trial.q = q1;
                self.clear_tangents();
                return Ok(true);
            }
        }
        Ok(false)
    }

    fn clear_tangents(&mut self) {
        self.kt.iter_mut().for_each(|x| *x = 0.0);
        self.ct.iter_mut().for_each(|x| *x = 0.0);
    }
}

/// The reduced coordinates with mass (a nonzero row of M).
pub(super) fn massive(sys: &System) -> Vec<usize> {
    let lines = sys.m.nonzero_lines();
    (0..sys.n).filter(|&i| lines[i]).collect()
}
