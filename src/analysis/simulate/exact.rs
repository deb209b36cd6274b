//! The exact response of a linear model at constant speed (theory manual §4.7).
//!
//! With no friction connection and a constant speed the equations are linear with constant
//! coefficients and the loads are gravity (constant) and unbalances (harmonic at their shaft's
//! speed `ω_u = r Ω`), so the response is the sum of
//! - the particular solution: the static sag `K q_g = f_g` and each unbalance's steady orbit
//!   `Re(Q_u e^{iω_u t})` with `(K − ω_u² M + iω_u C) Q_u = F_u`
//!   ([`crate::analysis::response::forced`]);
//! - the free transient from what the initial state lacks of the particular one,
//!   `x(t_k) = Φ^k x(0)` with `Φ = e^{A Δt}` over the first-order form `ẋ = A x`
//!   ([`crate::solver::state_form`], massless coordinates condensed exactly;
//!   [`crate::solver::expm`]).
//!
//! Both are exact at the samples (to round-off): no step size, no numerical damping, no phase
//! error however long the run. The cost is one exponential (a few dozen products of the state
//! matrix) and one product of Φ with the state per sample.

use faer::Mat;

use super::loads::Loads;
use super::record::Recorder;
use crate::assembly::System;

/// The state size up to which [`super::Method::Auto`] takes the exact method for a linear run
/// (above it, the dense exponential costs more than stepping the sparse model).
pub(super) const EXACT_UP_TO: usize = 1200;

/// The steady part: static sag and each unbalance's orbit (ω, Re Q, Im Q), module docs.
struct Particular {
    static_q: Vec<f64>,
    orbits: Vec<(f64, Vec<f64>, Vec<f64>)>,
}

impl Particular {
    fn new(sys: &System, mats: &crate::assembly::Matrices, loads: &Loads, w: f64) -> crate::Result<Particular> {
        let n = sys.n;
        let static_q = if loads.gravity.iter().any(|&g| g != 0.0) {
            let lu = mats.k.full_piv_lu();
            let q = faer::linalg::solvers::Solve::solve(&lu, &Mat::<f64>::from_fn(n, 1, |i, _| loads.gravity[i]));
            let q: Vec<f64> = (0..n).map(|i| q[(i, 0)]).collect();
            if !q.iter().all(|x| x.is_finite()) {
                return Err(crate::Error::Singular { part: crate::error::SingularPart::Stiffness, speed_rpm: None });
            }
            q
        } else {
            vec![0.0; n]
        };
        let mut orbits = Vec::new();
        for (u, r) in &loads.unbalance {
            let wu = r * w;
            if wu != 0.0 {
                let (re, im) = crate::analysis::response::forced(sys, mats, wu, std::slice::from_ref(u))?;
                orbits.push((wu, re, im));
            }
        }
        Ok(Particular { static_q, orbits })
    }

    /// Displacement and velocity of the particular solution at t.
    fn at(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let mut q = self.static_q.clone();
        let mut v = vec![0.0; q.len()];
        for (w, re, im) in &self.orbits {
            let (s, c) = (w * t).sin_cos();
            for i in 0..q.len() {
                // Re((a + ib)(c + is)) and its derivative
                q[i] += re[i] * c - im[i] * s;
                v[i] += -w * (re[i] * s + im[i] * c);
            }
        }
        (q, v)
    }
}

/// The samples of the exact response at `rpm` from `(q0, v0)` into `rec` (module docs).
pub(super) fn run(sys: &System, loads: &Loads, rpm: f64, q0: &[f64], v0: &[f64], rec: &mut Recorder) -> crate::Result<()> {
    let mats = sys.at(rpm, Default::default());
    let form = crate::solver::state_form(&mats)?;
    let particular = Particular::new(sys, &mats, loads, crate::units::rpm_to_rad(rpm))?;
    let (qp, vp) = particular.at(0.0);
    let dq: Vec<f64> = q0.iter().zip(&qp).map(|(a, b)| a - b).collect();
    let dv: Vec<f64> = v0.iter().zip(&vp).map(|(a, b)| a - b).collect();
    let ns = form.a.nrows();
    let phi = crate::solver::expm::expm(&form.a, rec.ds);
    let x0 = form.state_of(&dq, &dv);
    let mut x = Mat::<f64>::from_fn(ns, 1, |i, _| x0[i]);
    let mut next = Mat::<f64>::zeros(ns, 1);
    // the recorded values are linear in q: those of the transient through one output matrix
    // (by rows; its columns the values of each state unit vector), the particular's from the
    // values of its parts
    let cols: Vec<Vec<f64>> = (0..ns).map(|j| rec.values(&form.coordinates(|i| (f64::from(u8::from(i == j)), 0.0)).0)).collect();
    let n_out = rec.values(&dq).len();
    let out = Mat::<f64>::from_fn(n_out, ns, |i, j| cols[j][i]);
    let mut y = Mat::<f64>::zeros(n_out, 1);
    let steady = rec.values(&particular.static_q);
    let orbits: Vec<(f64, Vec<f64>, Vec<f64>)> = particular.orbits.iter().map(|(w, re, im)| (*w, rec.values(re), rec.values(im))).collect();
    let task = crate::progress::Task::start("simulate", rec.samples + 1);
    while !rec.done() {
        let t = rec.next_time();
        let mut values = steady.clone();
        for (w, re, im) in &orbits {
            let (s, c) = (w * t).sin_cos();
            for (v, (a, b)) in values.iter_mut().zip(re.iter().zip(im)) {
                *v += a * c - b * s;
            }
        }
        faer::linalg::matmul::matmul(y.as_mut(), faer::Accum::Replace, out.as_ref(), x.as_ref(), 1.0, faer::Par::Seq);
        for (k, v) in values.iter_mut().enumerate() {
            *v += y[(k, 0)];
        }
        rec.push(values, Vec::new());
        task.set(rec.time.len());
        faer::linalg::matmul::matmul(next.as_mut(), faer::Accum::Replace, phi.as_ref(), x.as_ref(), 1.0, faer::Par::Seq);
        std::mem::swap(&mut x, &mut next);
        if !x.col(0).iter().all(|v| v.is_finite()) {
            return Err(crate::Error::NoResult { analysis: "simulate", why: format!("the free response overflowed at t = {t:.6} s") });
        }
    }
    Ok(())
}
