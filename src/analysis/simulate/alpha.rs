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
//! from stick, where a full step overshoots). Without friction the balance is linear in
//! `q_{n+1}` and one solve is exact.

use faer::c64;

use super::joints::Joints;
use super::loads::{Loads, Profile};
use crate::assembly::{SparseMatrices, System};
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
    lu: BandLu<'b>,
    s: Vec<f64>,
    /// `Uᵀ S`, `nr × nr` by columns
    s_idx: Vec<f64>,
    h: f64,
    rpm: f64,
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
    // work arrays
    start: Vec<f64>,
    r: Vec<f64>,
    r_try: Vec<f64>,
    dq: Vec<f64>,
    q_try: Vec<f64>,
    cbuf: Vec<c64>,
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
            start: vec![0.0; n],
            r: vec![0.0; n],
            r_try: vec![0.0; n],
            dq: vec![0.0; n],
            q_try: vec![0.0; n],
            cbuf: vec![c64::new(0.0, 0.0); n],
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
        if s.a.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(crate::Error::NoResult { analysis: "simulate", why: "the initial acceleration is not finite (a singular mass matrix)".into() })
        }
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
    fn factor(&mut self, h: f64) -> crate::Result<()> {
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
        let lu = self.band.factor(&m, &c, &k, c64::new(1.0, 0.0)).ok_or_else(|| crate::Error::NoResult {
            analysis: "simulate",
            why: format!("the step matrix is singular at {:.1} rpm (a part of the model that nothing holds)", self.mats_rpm),
        })?;
        let n = self.sys.n;
        let idx = &self.joints.idx;
        let mut s = vec![0.0; n * idx.len()];
        for (col, &r) in idx.iter().enumerate() {
            let mut e = vec![c64::new(0.0, 0.0); n];
            e[r] = c64::new(1.0, 0.0);
            lu.solve_in_place(&mut e);
            for (i, x) in e.iter().enumerate() {
                s[col * n + i] = x.re;
            }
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

    /// The residual of the balance at `q1` (end of a step h to t1) into `out`, the trial's
    /// v, a, g, power and slider states set from it (tangents added to kt, ct when asked); its norm.
    fn residual(&mut self, h: f64, t1: f64, q1: &[f64], out_is_try: bool, tangents: bool) -> f64 {
        let Params { am, af, .. } = self.p;
        let (mut tr, mut tv) = (std::mem::take(&mut self.trial.a), std::mem::take(&mut self.trial.v));
        self.newmark(h, q1, &mut tr, &mut tv);
        self.trial.a = tr;
        self.trial.v = tv;
        let t = &mut self.trial;
        t.g.iter_mut().for_each(|x| *x = 0.0);
        let tan = if tangents { Some((&mut self.kt[..], &mut self.ct[..])) } else { None };
        self.joints.eval(q1, &t.v, t1, &self.now.sliders, &mut t.sliders, &mut t.g, &mut t.power, tan);
        let out = if out_is_try { &mut self.r_try } else { &mut self.r };
        // r = −[(1 − α_m) M a1 + (1 − α_f)(g1 + C v1 + K q1 − f1) + start]
        for (o, (s, (g, f))) in out.iter_mut().zip(self.start.iter().zip(t.g.iter().zip(&t.f))) {
            *o = -(s + (1.0 - af) * (g - f));
        }
        let m = &self.mats;
        crate::assembly::SparseMatrix::mul_add_three([(-(1.0 - am), &m.m, &t.a), (-(1.0 - af), &m.c, &t.v), (-(1.0 - af), &m.k, q1)], out);
        out.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    /// `dq = (J0 + U B Uᵀ)⁻¹ r` with the tangents in kt, ct (module docs).
    fn newton_step(&mut self, h: f64) {
        let n = self.sys.n;
        let fac = self.factored.last().expect("factored before the step");
        for (c, &x) in self.cbuf.iter_mut().zip(&self.r) {
            *c = c64::new(x, 0.0);
        }
        fac.lu.solve_in_place(&mut self.cbuf);
        for (d, c) in self.dq.iter_mut().zip(&self.cbuf) {
            *d = c.re;
        }
        let idx = &self.joints.idx;
        let nr = idx.len();
        if nr == 0 {
            return;
        }
        let Params { af, gamma, beta, .. } = self.p;
        let c1 = gamma / (beta * h);
        // B = (1 − α_f)(K_t + c1 C_t); the small system (I + B Uᵀ S) z = B Uᵀ y
        let b: Vec<f64> = self.kt.iter().zip(&self.ct).map(|(k, c)| (1.0 - af) * (k + c1 * c)).collect();
        let mut by = vec![0.0; nr];
        let mut small = vec![0.0; nr * nr];
        for e in 0..nr {
            let ye = self.dq[idx[e]];
            for a in 0..nr {
                let bae = b[a + nr * e];
                if bae == 0.0 {
                    continue;
                }
                by[a] += bae * ye;
                for c in 0..nr {
                    small[a + nr * c] += bae * fac.s_idx[e + nr * c];
                }
            }
        }
        let small = faer::Mat::<f64>::from_fn(nr, nr, |a, c| small[a + nr * c] + f64::from(u8::from(a == c)));
        let z = faer::linalg::solvers::Solve::solve(&small.partial_piv_lu(), &faer::Mat::<f64>::from_fn(nr, 1, |a, _| by[a]));
        for c in 0..nr {
            let zc = z[(c, 0)];
            for (d, s) in self.dq.iter_mut().zip(&fac.s[c * n..(c + 1) * n]) {
                *d -= s * zc;
            }
        }
    }

    /// Try a step of size h from t: `Ok(true)` when Newton's method converged (the trial state
    /// is then the end of the step), `Ok(false)` when it did not.
    pub fn attempt(&mut self, t: f64, h: f64) -> crate::Result<bool> {
        let n = self.sys.n;
        let t1 = t + h;
        let rpm1 = self.profile.rpm(t1);
        if (rpm1 - self.mats_rpm).abs() > super::SPEED_UPDATE_RPM {
            self.mats = self.sys.sparse_at(rpm1, Default::default());
            self.mats_rpm = rpm1;
        }
        self.factor(h)?;
        let Params { am, af, .. } = self.p;
        // the start-of-step part: α_m M a_n + α_f (C v_n + K q_n + g_n − f_n)
        let s = &self.now;
        for i in 0..n {
            self.start[i] = af * (s.g[i] - s.f[i]);
        }
        let m = &self.mats;
        crate::assembly::SparseMatrix::mul_add_three([(am, &m.m, &s.a), (af, &m.c, &s.v), (af, &m.k, &s.q)], &mut self.start);
        let mut f1 = std::mem::take(&mut self.trial.f);
        self.loads.at(t1, &mut f1);
        self.trial.f = f1;
        let mut q1: Vec<f64> = (0..n).map(|i| s.q[i] + h * s.v[i] + 0.5 * h * h * s.a[i]).collect();
        let friction = !self.joints.idx.is_empty();
        self.clear_tangents();
        let mut norm = self.residual(h, t1, &q1, false, friction);
        let mut previous;
        for _ in 0..50 {
            self.newton_step(h);
            self.clear_tangents();
            if !friction {
                for (q, d) in q1.iter_mut().zip(&self.dq) {
                    *q += d;
                }
                let (mut a1, mut v1) = (std::mem::take(&mut self.trial.a), std::mem::take(&mut self.trial.v));
                self.newmark(h, &q1, &mut a1, &mut v1);
                (self.trial.a, self.trial.v, self.trial.q) = (a1, v1, q1);
                return Ok(self.trial.q.iter().all(|x| x.is_finite()));
            }
            // backtracking on the residual's norm
            let mut lambda = 1.0;
            let mut q_try = std::mem::take(&mut self.q_try);
            loop {
                for i in 0..n {
                    q_try[i] = q1[i] + lambda * self.dq[i];
                }
                let n_try = self.residual(h, t1, &q_try, true, true);
                if n_try <= (1.0 - 1e-4 * lambda) * norm || lambda < 1e-3 || !n_try.is_finite() {
                    (previous, norm) = (norm, n_try);
                    break;
                }
                self.clear_tangents();
                lambda *= 0.5;
            }
            std::mem::swap(&mut self.r, &mut self.r_try);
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
                // the trial's v, a, g, sliders and power are those of q1 (the last residual)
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
