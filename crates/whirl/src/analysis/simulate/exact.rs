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
//! error however long the run. The transient is stepped in the state matrix's modes,
//! `A = V Λ V⁻¹`, `x(t_k) = V e^{Λ t_k} V⁻¹ x(0)`: one dense eigen-solve, then per sample one
//! complex product per mode and recorded value; when the eigenvectors are nearly dependent
//! (a defective or nearly defective A) by the matrix `Φ` itself, one exponential (a few dozen
//! products of the state matrix) and one product of Φ with the state per sample.

use faer::{Mat, c64};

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

/// The condition number `‖V‖₁ ‖V⁻¹‖₁` (unit columns) above which [`Transient`] steps the
/// state by Φ instead of by modes: the modal coordinates of the start carry a relative
/// round-off of about κ ε, 1e-8 at this bound; near-defective state matrices (a free-free
/// rotor's rigid-body pairs, coalescing modes) pass it.
const MODAL_CONDITION: f64 = 1e8;

/// The recorded values of the free transient `y_k = Y x(t_k)`, `x(t_k) = Φ^k x(0)` (module
/// docs), stepped one sample at a time.
enum Transient {
    /// `A = V Λ V⁻¹`: `y_k = Re Σ_j g_j z_j μ_j^k`, `μ_j = e^{λ_j Δt}`, `g_j = Y v_j` (twice over
    /// for the eigenvalue of a conjugate pair with Im λ > 0, the other one left out), `z = V⁻¹ x(0)`
    Modal(Modes),
    /// `x_{k+1} = Φ x_k` with `Φ = e^{A Δt}` ([`crate::solver::expm`]), `y = Y x`
    Matrix { phi: Mat<f64>, out: Mat<f64>, x: Mat<f64>, next: Mat<f64> },
}

/// The modal coordinates of [`Transient::Modal`], real and imaginary parts apart. The recorded
/// values are formed for [`BLOCK`] samples at a time, `Re(G Z) = [Re G, −Im G] [Re Z; Im Z]`,
/// one real matrix product (faer's kernels) instead of a dot product per value and sample.
struct Modes {
    lambda: Vec<c64>,
    /// `μ_j = e^{λ_j Δt}` and `z_j(0)`
    mu: (Vec<f64>, Vec<f64>),
    start: Vec<c64>,
    /// `z_j(t_k)` of the next sample to go into a block
    z: (Vec<f64>, Vec<f64>),
    /// `[Re G, −Im G]`, a row per recorded value
    g: Mat<f64>,
    /// `[Re Z; Im Z]` of a block's samples, a column each
    zb: Mat<f64>,
    /// the block's values, a column per sample
    yb: Mat<f64>,
    /// the current sample's column in the block (`BLOCK`: the block is used up)
    col: usize,
    ds: f64,
    k: usize,
}

/// Samples per block of [`Modes`].
const BLOCK: usize = 64;

impl Modes {
    /// Fill the next block: the modal coordinates of its samples, then their values.
    fn refill(&mut self) {
        let m = self.lambda.len();
        for b in 0..BLOCK {
            let col = self.zb.col_mut(b).try_as_col_major_mut().expect("a column of a matrix is contiguous").as_slice_mut();
            col[..m].copy_from_slice(&self.z.0);
            col[m..].copy_from_slice(&self.z.1);
            self.step();
        }
        faer::linalg::matmul::matmul(self.yb.as_mut(), faer::Accum::Replace, self.g.as_ref(), self.zb.as_ref(), 1.0, faer::Par::Seq);
        self.col = 0;
    }

    /// `z_j ← μ_j z_j`, re-anchored every [`REANCHOR`] samples.
    fn step(&mut self) {
        self.k += 1;
        let (zr, zi) = (&mut self.z.0, &mut self.z.1);
        if self.k % REANCHOR == 0 {
            let t = self.k as f64 * self.ds;
            for (j, (s, l)) in self.start.iter().zip(&self.lambda).enumerate() {
                let zj = s * (l * t).exp();
                (zr[j], zi[j]) = (zj.re, zj.im);
            }
        } else {
            for (((a, b), c), d) in zr.iter_mut().zip(zi.iter_mut()).zip(&self.mu.0).zip(&self.mu.1) {
                (*a, *b) = (*a * c - *b * d, *a * d + *b * c);
            }
        }
    }
}

/// The number of samples per state coordinate above which [`Transient`] takes the modal form:
/// the eigen-solve costs about as much more than the exponential as this many products of Φ with
/// the state (a 56- and a 380-state rotor measured, `docs/benchmarks.md`), while a modal sample
/// costs next to nothing.
const MODAL_SAMPLES_PER_STATE: usize = 12;

/// Samples between which the modal coordinates are re-anchored at `z_j(0) e^{λ_j t_k}`, so that
/// the round-off of the repeated products stays below ~1e-13.
const REANCHOR: usize = 1024;

impl Transient {
    /// The transient from state `x0` with outputs `out` (rows) over `samples` samples at
    /// interval `ds`.
    fn new(a: &Mat<f64>, out: Mat<f64>, x0: &[f64], ds: f64, samples: usize) -> crate::Result<Transient> {
        let ns = a.nrows();
        if samples > MODAL_SAMPLES_PER_STATE * ns
            && let Some(modal) = Transient::modal(a, &out, x0, ds)?
        {
            return Ok(modal);
        }
        let phi = crate::solver::expm::expm(a, ds);
        Ok(Transient::Matrix { phi, out, x: Mat::from_fn(ns, 1, |i, _| x0[i]), next: Mat::zeros(ns, 1) })
    }

    /// The modal form, `None` when the eigenvectors are too close to dependent ([`MODAL_CONDITION`]).
    fn modal(a: &Mat<f64>, out: &Mat<f64>, x0: &[f64], ds: f64) -> crate::Result<Option<Transient>> {
        let ns = a.nrows();
        let (lambda, v) = crate::solver::dense::eigen(a, true)?;
        let mut v = v.expect("eigenvectors were asked for");
        for j in 0..ns {
            let norm = (0..ns).map(|i| v[(i, j)].norm()).sum::<f64>();
            if !(norm > 0.0 && norm.is_finite()) {
                return Ok(None);
            }
            for i in 0..ns {
                v[(i, j)] /= c64::new(norm, 0.0);
            }
        }
        let w = faer::linalg::solvers::DenseSolveCore::inverse(&v.partial_piv_lu());
        let w_norm = (0..ns).map(|j| (0..ns).map(|i| w[(i, j)].norm()).sum::<f64>()).fold(0.0, f64::max);
        if !(w_norm.is_finite() && w_norm <= MODAL_CONDITION) {
            return Ok(None);
        }
        let kept: Vec<usize> = (0..ns).filter(|&j| lambda[j].im >= 0.0).collect();
        let (v, lambda_all) = (&v, &lambda);
        let m = kept.len();
        let gj = |r: usize, j: usize| (0..ns).map(|i| v[(i, j)] * out[(r, i)]).sum::<c64>() * if lambda_all[j].im > 0.0 { 2.0 } else { 1.0 };
        let g = Mat::<f64>::from_fn(out.nrows(), 2 * m, |r, c| if c < m { gj(r, kept[c]).re } else { -gj(r, kept[c - m]).im });
        let start: Vec<c64> = kept.iter().map(|&j| (0..ns).map(|i| w[(j, i)] * x0[i]).sum()).collect();
        let lambda: Vec<c64> = kept.iter().map(|&j| lambda[j]).collect();
        let parts = |x: &[c64]| (x.iter().map(|c| c.re).collect(), x.iter().map(|c| c.im).collect());
        let mu: Vec<c64> = lambda.iter().map(|l| (l * ds).exp()).collect();
        let (zb, yb) = (Mat::zeros(2 * m, BLOCK), Mat::zeros(out.nrows(), BLOCK));
        Ok(Some(Transient::Modal(Modes { mu: parts(&mu), z: parts(&start), g, zb, yb, col: BLOCK, lambda, start, ds, k: 0 })))
    }

    /// Add the current sample's transient values to `values`.
    fn add_to(&mut self, values: &mut [f64]) {
        match self {
            Transient::Modal(m) => {
                if m.col == BLOCK {
                    m.refill();
                }
                for (r, v) in values.iter_mut().enumerate() {
                    *v += m.yb[(r, m.col)];
                }
            }
            Transient::Matrix { out, x, next, .. } => {
                let y = next.subrows_mut(0, out.nrows());
                faer::linalg::matmul::matmul(y, faer::Accum::Replace, out.as_ref(), x.as_ref(), 1.0, faer::Par::Seq);
                for (k, v) in values.iter_mut().enumerate() {
                    *v += next[(k, 0)];
                }
            }
        }
    }

    /// Move to the next sample.
    fn advance(&mut self) {
        match self {
            Transient::Modal(m) => {
                if m.col == BLOCK {
                    // a sample passed without its values: the block's coordinates move on
                    m.refill();
                }
                m.col += 1;
            }
            Transient::Matrix { phi, x, next, .. } => {
                faer::linalg::matmul::matmul(next.as_mut(), faer::Accum::Replace, phi.as_ref(), x.as_ref(), 1.0, faer::Par::Seq);
                std::mem::swap(x, next);
            }
        }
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
    // the recorded values are linear in q: those of the transient through one output matrix
    // (by rows; its columns the values of each state unit vector), the particular's from the
    // values of its parts
    let cols: Vec<Vec<f64>> = (0..ns).map(|j| rec.values(&form.coordinates(|i| (f64::from(u8::from(i == j)), 0.0)).0)).collect();
    let n_out = rec.values(&dq).len();
    let out = Mat::<f64>::from_fn(n_out, ns, |i, j| cols[j][i]);
    let mut transient = Transient::new(&form.a, out, &form.state_of(&dq, &dv), rec.ds, rec.samples)?;
    let steady = rec.values(&particular.static_q);
    let orbits: Vec<(f64, Vec<f64>, Vec<f64>)> = particular.orbits.iter().map(|(w, re, im)| (*w, rec.values(re), rec.values(im))).collect();
    let task = crate::progress::Task::start("simulate", rec.samples + 1);
    let mut values = steady.clone();
    while !rec.done() {
        let t = rec.next_time();
        values.copy_from_slice(&steady);
        for (w, re, im) in &orbits {
            let (s, c) = (w * t).sin_cos();
            for (v, (a, b)) in values.iter_mut().zip(re.iter().zip(im)) {
                *v += a * c - b * s;
            }
        }
        transient.add_to(&mut values);
        if !values.iter().all(|v| v.is_finite()) {
            return Err(crate::Error::Simulation { time_s: t, failure: crate::error::SimulationFailure::Overflow });
        }
        rec.push(&values, &[]);
        task.set(rec.time.len());
        transient.advance();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The samples of `y = x₁` of a transient over `n` samples.
    fn samples(t: &mut Transient, n: usize) -> Vec<f64> {
        (0..n)
            .map(|_| {
                let mut y = [0.0];
                t.add_to(&mut y);
                t.advance();
                y[0]
            })
            .collect()
    }

    /// A damped oscillator `ẍ + 2ζω ẋ + ω² x = 0` from x = 1 by modes equals its closed form to
    /// 1e-12 over 3000 samples (re-anchoring included), and by Φ over 20; the drift `ẍ = 0` (a Jordan block, no
    /// modal form) is stepped by Φ and gives `x = x₀ + v₀ t` exactly.
    #[test]
    fn modal_and_matrix_transients_follow_their_closed_forms() {
        let (w, z, ds) = (2.0 * std::f64::consts::PI * 50.0, 0.02, 1e-4);
        let a = Mat::<f64>::from_fn(2, 2, |i, j| [[0.0, 1.0], [-w * w, -2.0 * z * w]][i][j]);
        let out = Mat::<f64>::from_fn(1, 2, |_, j| f64::from(u8::from(j == 0)));
        let wd = w * (1.0 - z * z).sqrt();
        // a long run by modes, a short one (fewer samples than the eigen-solve is worth) by Φ
        for n in [3000, 20] {
            let mut t = Transient::new(&a, out.clone(), &[1.0, 0.0], ds, n).unwrap();
            assert_eq!(matches!(t, Transient::Modal(_)), n > MODAL_SAMPLES_PER_STATE * 2);
            for (k, y) in samples(&mut t, n).into_iter().enumerate() {
                let tk = k as f64 * ds;
                let want = (-z * w * tk).exp() * ((wd * tk).cos() + z * w / wd * (wd * tk).sin());
                assert!((y - want).abs() < 1e-12, "t = {tk}: {y} against {want}");
            }
        }
        let drift = Mat::<f64>::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 1.0 } else { 0.0 });
        let mut t = Transient::new(&drift, out, &[0.5, 2.0], ds, 100).unwrap();
        assert!(matches!(t, Transient::Matrix { .. }));
        for (k, y) in samples(&mut t, 100).into_iter().enumerate() {
            assert!((y - (0.5 + 2.0 * k as f64 * ds)).abs() < 1e-13);
        }
    }
}
