//! The lowest eigenpairs by shift-invert: faer's restarted Krylov–Schur `partial_eigen` on the
//! operator `A⁻¹` (one dense LU of the state matrix A), so that the eigenvalues of largest
//! |θ| = 1/|λ| converge first — the partial solve ROSS gets from ARPACK.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::matrix_free::LinOp;
use faer::matrix_free::eigen::{PartialEigenParams, partial_eigen, partial_eigen_scratch};
use faer::prelude::*;
use faer::{Mat, MatMut, MatRef, Par};

/// `x ↦ A⁻¹ x` from an LU of A.
#[derive(Debug)]
struct Inverse<'a>(&'a PartialPivLu<f64>, usize);

impl LinOp<f64> for Inverse<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.1
    }
    fn ncols(&self) -> usize {
        self.1
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        out.copy_from(self.0.solve(rhs));
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack)
    }
}

/// The `count` eigenvalues of A of smallest |λ| and their eigenvectors (columns), or `None`
/// when fewer than `count` converged (the caller then uses the dense solver) or A is singular.
pub fn smallest(a: &Mat<f64>, count: usize) -> Option<(Vec<c64>, Mat<c64>)> {
    let ns = a.nrows();
    let lu = a.partial_piv_lu();
    // a singular A (a free-free rotor's zero eigenvalues) has no inverse
    let (mut umax, mut umin) = (0.0f64, f64::INFINITY);
    for i in 0..ns {
        let u = lu.U()[(i, i)].abs();
        umax = umax.max(u);
        umin = umin.min(u);
    }
    if !(umin > 1e-13 * umax) {
        return None;
    }
    let op = Inverse(&lu, ns);
    // deterministic, non-special start vector
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut v0 = Col::<f64>::from_fn(ns, |_| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 10_000) as f64 / 10_000.0 - 0.5
    });
    v0 /= v0.norm_l2();
    let params =
        PartialEigenParams { min_dim: (2 * count).max(30).min(ns), max_dim: (4 * count + 20).max(60).min(ns), max_restarts: 1000, ..Default::default() };
    let par = Par::Seq;
    let mut mem = MemBuffer::new(partial_eigen_scratch(&op, count, par, params));
    let mut vecs = Mat::<c64>::zeros(ns, count);
    let mut theta = vec![c64::new(0.0, 0.0); count];
    let info = partial_eigen(vecs.as_mut(), &mut theta, &op, v0.as_ref(), f64::EPSILON * 128.0, par, MemStack::new(&mut mem), params);
    if info.n_converged_eigen < count {
        return None;
    }
    let lambda = theta.iter().map(|t| c64::new(1.0, 0.0) / t).collect();
    Some((lambda, vecs))
}
