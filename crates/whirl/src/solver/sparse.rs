//! The lowest eigenpairs of `(λ² M + λ C + K) q = 0` straight from the sparse matrices, by
//! shift-invert: an Arnoldi run (`arnoldi`; faer's restarted Krylov–Schur `partial_eigen` if
//! it does not converge) on the operator `S = (A − σB)⁻¹ B` of the first-order pencil, whose
//! eigenvalues `θ = 1/(λ − σ)` of largest |θ| are the λ nearest the shift σ — the partial solve
//! ROSS gets from ARPACK, without ever forming a dense matrix.
//!
//! With the state `z = (q, p)`, `p = q̇ / w0` (w0 a typical frequency, so that both halves have
//! the same scale), the pencil is `A z = λ B z` with `A = [0, w0 I; −K, −w0 C]` and
//! `B = diag(I, w0 M)`. Solving `(A − σB) y = B x` for y:
//! ```text
//! (K + σC + σ²M) y₁ = −w0 M x₂ − (C + σM) x₁,     y₂ = (x₁ + σ y₁) / w0,
//! ```
//! one sparse LU of `K + σC + σ²M` (symbolic analysis once per model, numeric once per speed)
//! and two sparse products per step. A singular M (massless coordinates) is no obstacle: B is
//! then singular and its infinite eigenvalues map to θ = 0, the last to converge, so no
//! condensation is needed. σ = 0 (only K is factored) unless K is singular (a free-free
//! rotor), when a small negative real shift keeps the arithmetic real.
//!
//! Repeated eigenvalues (a second Krylov run and Rayleigh–Ritz on the union) and close pairs
//! (Rayleigh–Ritz on the run's span) are corrected as the theory manual's §5.6 describes. Every
//! pair returned is checked against the quadratic pencil itself: the relative residual
//! `‖(λ²M + λC + K) q‖ / ((|λ|²‖M‖ + |λ|‖C‖ + ‖K‖) ‖q‖)` must be below 1e-7 (a guard against
//! non-convergence; the accuracy against the dense solver is what `tests/sparse.rs` measures), and
//! the number of converged pairs must be what was asked; otherwise a wider subspace is tried
//! once, and then the caller falls back to the dense solver.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::SolveCore;
use faer::matrix_free::LinOp;
use faer::matrix_free::eigen::{PartialEigenParams, partial_eigen, partial_eigen_scratch};
use faer::prelude::*;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par};

use crate::assembly::{SparseMatrices, SparseMatrix};

/// `x ↦ (A − σB)⁻¹ B x` of the module docs.
#[derive(Debug)]
struct ShiftInvert<'a> {
    lu: Lu<usize, f64>,
    m: &'a SparseMatrix,
    /// `C + σM`
    c_shift: SparseMatrix,
    sigma: f64,
    w0: f64,
    n: usize,
}

impl ShiftInvert<'_> {
    /// `y = S x` (module docs): the right-hand side `−w0 M x₂ − (C + σM) x₁` in one pass over
    /// the pattern M and C + σM share, solved in place in y₁.
    fn apply_one(&self, x: &[f64], y: &mut [f64]) {
        let n = self.n;
        let (x1, x2) = x.split_at(n);
        let (y1, y2) = y.split_at_mut(n);
        y1.fill(0.0);
        let (col_ptr, row_idx) = self.m.pattern().columns();
        let (m, c) = (self.m.values(), self.c_shift.values());
        for j in 0..n {
            let (a, b) = (self.w0 * x2[j], x1[j]);
            if a == 0.0 && b == 0.0 {
                continue;
            }
            let r = col_ptr[j]..col_ptr[j + 1];
            for ((&i, &mv), &cv) in row_idx[r.clone()].iter().zip(&m[r.clone()]).zip(&c[r]) {
                y1[i] -= mv * a + cv * b;
            }
        }
        self.lu.solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(y1, n, 1));
        for ((y2, &x1), &y1) in y2.iter_mut().zip(x1).zip(y1.iter()) {
            *y2 = (x1 + self.sigma * y1) / self.w0;
        }
    }
}

impl LinOp<f64> for ShiftInvert<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        2 * self.n
    }
    fn ncols(&self) -> usize {
        2 * self.n
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        let ns = 2 * self.n;
        let mut x = vec![0.0; ns];
        let mut y = vec![0.0; ns];
        for j in 0..rhs.ncols() {
            for i in 0..ns {
                x[i] = rhs[(i, j)];
            }
            self.apply_one(&x, &mut y);
            for i in 0..ns {
                out[(i, j)] = y[i];
            }
        }
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack)
    }
}

/// The largest absolute row sum of a sparse matrix.
fn norm_inf(a: &SparseMatrix) -> f64 {
    let mut rows = vec![0.0f64; a.n()];
    for (i, _, v) in a.entries() {
        rows[i] += v.abs();
    }
    rows.into_iter().fold(0.0, f64::max)
}

/// The factorization of `K + σC + σ²M` if it is numerically regular: a solve of a fixed
/// right-hand side must be finite with a small residual.
fn factor(mats: &SparseMatrices, symbolic: &SymbolicLu<usize>, sigma: f64) -> Option<Lu<usize, f64>> {
    let ks = SparseMatrix::combination(&[(1.0, &mats.k), (sigma, &mats.c), (sigma * sigma, &mats.m)]);
    let lu = Lu::try_new_with_symbolic(symbolic.clone(), ks.as_faer()).ok()?;
    let n = ks.n();
    let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64 * 0.1).collect();
    let mut x = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
    lu.solve_in_place_with_conj(Conj::No, x.as_mut());
    let xs: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if !xs.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut r = b.clone();
    ks.mul_add(-1.0, &xs, &mut r);
    let (rn, xn, bn) =
        (r.iter().fold(0.0f64, |a, v| a.max(v.abs())), xs.iter().fold(0.0f64, |a, v| a.max(v.abs())), b.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    // a near-singular K amplifies the right-hand side by 1/σ_min: ‖x‖ ‖K‖ / ‖b‖ estimates the
    // condition number from below
    let knorm = norm_inf(&ks);
    (rn <= 1e-8 * (knorm * xn + bn) && xn * knorm <= 1e13 * bn).then_some(lu)
}

/// The eigenvalues nearest zero and their eigenvectors over the coordinates q (columns): at
/// least the `pairs` lowest complex pairs (with both members), at most `2 pairs + 4` eigenvalues
/// (the spare ones cover real roots among them), cut where |λ| jumps most (see `converged`);
/// `None` when the solve did not converge to verified pairs.
pub fn lowest(mats: &SparseMatrices, pairs: usize) -> Option<(Vec<c64>, Mat<c64>)> {
    let n = mats.k.n();
    let symbolic = mats.k.pattern().symbolic_lu()?;
    // w0² = mean of K_ii / M_ii over the coordinates with mass
    let ratios: Vec<f64> = (0..n).filter(|&i| mats.m.get(i, i) > 0.0).map(|i| (mats.k.get(i, i) / mats.m.get(i, i)).abs()).collect();
    let w0 = {
        let s = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
        if s > 0.0 && s.is_finite() { s.sqrt() } else { 1.0 }
    };
    let (sigma, lu) = [0.0, -1e-3 * w0].into_iter().find_map(|s| factor(mats, &symbolic, s).map(|lu| (s, lu)))?;
    let mut c_shift = mats.c.clone();
    c_shift.axpy(sigma, &mats.m);
    let op = ShiftInvert { lu, m: &mats.m, c_shift, sigma, w0, n };
    let ns = 2 * n;
    let tol = residual_tolerance(mats);
    let most = (2 * pairs + 4).min(ns);
    for widen in [1, 2] {
        // a small model whose doubled Arnoldi space would be half its states or more goes to
        // the dense solver at once (see SolverParams::arnoldi_up_to)
        if widen == 2 && n <= super::SolverParams::DEFAULT.arnoldi_up_to && 2 * arnoldi_space(most, widen) >= ns {
            break;
        }
        let Some((mut theta, mut vecs)) = krylov(&op, pairs, most, widen, 0) else { continue };
        let count = theta.len();

        // a repeated eigenvalue (an isotropic rotor at rest: every x mode has its y twin) has a
        // two-dimensional eigenspace, of which a Krylov space from one start vector holds one
        // direction: a second start vector's space holds another, and Rayleigh–Ritz on the
        // union has both
        if near_repeated(&theta) {
            // the second run asks for a few more, so that a repeated eigenvalue at the end of
            // the wanted set has its other direction in the union
            let extra = (count + 4).min(ns / 2);
            let Some((_, second)) = krylov(&op, extra.div_ceil(2), extra, widen, 1) else { continue };
            let extra = second.ncols();
            let union = Mat::<c64>::from_fn(ns, count + extra, |i, j| if j < count { vecs[(i, j)] } else { second[(i, j - count)] });
            let Some((t, v)) = rayleigh_ritz(&op, &union, count) else { continue };
            (theta, vecs) = (t, v);
        }
        let verified = |theta: &[c64], vecs: &Mat<c64>| {
            let lambda: Vec<c64> = theta.iter().map(|t| c64::new(sigma, 0.0) + c64::new(1.0, 0.0) / t).collect();
            let q = Mat::<c64>::from_fn(n, count, |i, j| vecs[(i, j)]);
            // a conjugate pair has one residual: the member with Im λ ≥ 0 is checked (and kept)
            let bad: Vec<usize> = (0..count).filter(|&j| lambda[j].im >= 0.0 && !(residual(mats, lambda[j], q.col(j)) <= tol(lambda[j]))).collect();
            (lambda, q, bad)
        };
        let (mut lambda, mut q, mut bad) = verified(&theta, &vecs);
        if !bad.is_empty() {
            refine(&op, &mut theta, &mut vecs, &bad);
            (lambda, q, bad) = verified(&theta, &vecs);
        }
        if bad.is_empty() {
            return Some((lambda, q));
        }
    }
    None
}

/// The eigenvector q of `(λ²M + λC + K) q = 0` for an eigenvalue λ already known to round-off
/// (from the dense solver): two steps of inverse iteration with the complex
/// `T(σ) = σ²M + σC + K` at σ = λ(1 + 1e-10), one sparse LU over the model's pattern (its
/// symbolic analysis shared with [`lowest`]). The component along λ's eigenvector grows by
/// about 1e10 a step over any other. `None` when the factorization fails or the pair's
/// relative residual is above the guard of [`lowest`] (1e-7).
pub fn eigenvector(mats: &SparseMatrices, lambda: c64) -> Option<Vec<c64>> {
    let n = mats.k.n();
    let symbolic = mats.k.pattern().symbolic_lu()?;
    let s = lambda * (1.0 + 1e-10);
    let (m, c, k) = (mats.m.values(), mats.c.values(), mats.k.values());
    let values: Vec<c64> = (0..m.len()).map(|i| s * s * m[i] + s * c[i] + c64::new(k[i], 0.0)).collect();
    let t = faer::sparse::SparseColMatRef::<usize, c64>::new(mats.k.pattern().symbolic(), &values);
    let lu = Lu::<usize, c64>::try_new_with_symbolic(symbolic, t).ok()?;
    let mut q = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(1.0 + (i % 7) as f64 * 0.1, 0.0));
    for _ in 0..2 {
        lu.solve_in_place_with_conj(Conj::No, q.as_mut());
        let big = (0..n).map(|i| q[(i, 0)].norm_sqr()).fold(0.0, f64::max).sqrt();
        if !(big.is_finite() && big > 0.0) {
            return None;
        }
        q.col_mut(0).iter_mut().for_each(|z| *z /= big);
    }
    (residual(mats, lambda, q.col(0)) <= residual_tolerance(mats)(lambda)).then(|| (0..n).map(|i| q[(i, 0)]).collect())
}

/// The guard on a returned pair (module docs): `‖(λ²M + λC + K) q‖ / ‖q‖` may be at most
/// `1e-7 (|λ|²‖M‖ + |λ|‖C‖ + ‖K‖)`; this is the bound as a function of λ.
fn residual_tolerance(mats: &SparseMatrices) -> impl Fn(c64) -> f64 {
    let norm = pencil_norm(mats);
    move |l: c64| 1e-7 * norm(l)
}

/// `|λ|²‖M‖∞ + |λ|‖C‖∞ + ‖K‖∞` as a function of λ: the scale of [`residual`] for a pair of
/// eigenvalue λ (the denominator of its backward error).
pub(super) fn pencil_norm(mats: &SparseMatrices) -> impl Fn(c64) -> f64 + Sync {
    let norms = (norm_inf(&mats.m), norm_inf(&mats.c), norm_inf(&mats.k));
    move |l: c64| l.norm_sqr() * norms.0 + l.norm() * norms.1 + norms.2
}

/// Whether two of the eigenvalues (not a conjugate pair) lie within 1e-5 of each other.
fn near_repeated(theta: &[c64]) -> bool {
    theta.iter().enumerate().any(|(i, a)| theta[i + 1..].iter().any(|b| (a - b).norm() <= 1e-5 * a.norm() && (a - b.conj()).norm() > 1e-5 * a.norm()))
}

/// The eigenvalues of S of largest |θ| and their vectors, from the `which`-th deterministic
/// start vector: on a model of at most [`SolverParams::arnoldi_up_to`](super::SolverParams::arnoldi_up_to) coordinates [`arnoldi`] first (at
/// least `pairs` complex pairs, at most `count` values, cut at a gap: [`converged`]), and faer's
/// restarted Krylov–Schur (`count` values) above or when that does not converge within its
/// largest space; `None` when neither does.
fn krylov(op: &ShiftInvert<'_>, pairs: usize, count: usize, widen: usize, which: u64) -> Option<(Vec<c64>, Mat<c64>)> {
    let ns = 2 * op.n;
    let mut seed = 0x2545_f491_4f6c_dd1du64 ^ (which.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let mut v0 = Col::<f64>::from_fn(ns, |_| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % 10_000) as f64 / 10_000.0 - 0.5
    });
    v0 /= v0.norm_l2();
    if op.n <= super::SolverParams::DEFAULT.arnoldi_up_to {
        // (no restarted run after it: see SolverParams::arnoldi_up_to)
        return arnoldi(op, pairs, count, widen, v0.as_ref());
    }
    let params = PartialEigenParams {
        // the smallest subspace that converges on the uniform shafts of 100 to 5000 elements and
        // the shipped examples; a second try doubles it
        min_dim: (count * widen + 10).min(ns),
        max_dim: (3 * count * widen / 2 + 20).min(ns),
        // where the dense solver can take over (it does when this fails) it does so sooner:
        // converging runs take about ten restarts, while an accumulation of roots (see
        // SolverParams::arnoldi_up_to) runs to the limit, so a low limit cuts the wasted restarts short
        max_restarts: if op.n <= super::SolverParams::DEFAULT.max_dense_coordinates { 100 } else { 1000 },
        ..Default::default()
    };
    let par = Par::Seq;
    let mut mem = MemBuffer::new(partial_eigen_scratch(op, count, par, params));
    let mut vecs = Mat::<c64>::zeros(ns, count);
    let mut theta = vec![c64::new(0.0, 0.0); count];
    let info = partial_eigen(vecs.as_mut(), &mut theta, op, v0.as_ref(), f64::EPSILON * 128.0, par, MemStack::new(&mut mem), params);
    (info.n_converged_eigen >= count).then_some((theta, vecs))
}

/// The largest Krylov space [`arnoldi`] grows for `count` wanted values: `widen · (4 count + 40)`
/// vectors (before the cap at the state count).
fn arnoldi_space(count: usize, widen: usize) -> usize {
    widen * (4 * count + 40)
}

/// Arnoldi without restarts: the Krylov space `span{v0, S v0, …, S^(m−1) v0}` grows, with an
/// orthonormal basis V (classical Gram–Schmidt, twice) and the Hessenberg matrix
/// `H = Vᵀ S V` of the Arnoldi relation `S V_m = V_m H_m + β v_(m+1) e_mᵀ`, until the Ritz
/// values of largest |θ| that [`converged`] wants (from `2 pairs` to `count` of them) have
/// converged: a Ritz pair `(θ, V y)` has the residual
/// `‖S V y − θ V y‖ = β |e_mᵀ y|` (Saad, *Numerical Methods for Large Eigenvalue Problems*,
/// §6.2), which must be below `1e-12 |θ|` (or `1e-14 max|θ|`, the round-off floor). The space is
/// checked at `4 pairs + 10` vectors and then every `count / 4 + 2` more, up to
/// `widen · (4 count + 40)`; `None` when it has not converged by then. For the few dozen eigenvalues of shift-invert,
/// which converge fast, this costs one small dense eigen-solve per check instead of the
/// restarted method's one per restart.
fn arnoldi(op: &ShiftInvert<'_>, pairs: usize, count: usize, widen: usize, v0: faer::ColRef<'_, f64>) -> Option<(Vec<c64>, Mat<c64>)> {
    let ns = 2 * op.n;
    let mmax = arnoldi_space(count, widen).min(ns);
    // the first check when the fewest values wanted (2 pairs) could have converged
    let mut check = (2 * (2 * pairs).min(count) + 10).min(mmax);
    // the basis, column-major, and H, grown a column at a time (most runs end at the first
    // check: no zeroed storage for the largest space)
    let mut v: Vec<f64> = Vec::with_capacity(ns * (check + 1));
    v.extend(v0.iter());
    let mut h = Mat::<f64>::zeros(check + 1, check);
    let mut w = vec![0.0; ns];
    let mut proj = vec![0.0; mmax];
    for j in 0..mmax {
        op.apply_one(&v[j * ns..(j + 1) * ns], &mut w);
        // classical Gram–Schmidt, twice: p = Vᵀw, w ← w − V p (sequential products into
        // buffers held across the steps)
        for _ in 0..2 {
            let basis = MatRef::from_column_major_slice(&v, ns, j + 1);
            let mut p = MatMut::from_column_major_slice_mut(&mut proj[..basis.ncols()], basis.ncols(), 1);
            matmul(p.rb_mut(), Accum::Replace, basis.transpose(), MatRef::from_column_major_slice(&w, ns, 1), 1.0, Par::Seq);
            matmul(MatMut::from_column_major_slice_mut(&mut w, ns, 1), Accum::Add, basis, p.rb(), -1.0, Par::Seq);
            for i in 0..basis.ncols() {
                h[(i, j)] += proj[i];
            }
        }
        let beta = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        h[(j + 1, j)] = beta;
        let m = j + 1;
        // an invariant subspace (β = 0 to round-off) holds its Ritz pairs exactly
        let invariant = !(beta > 1e-14 * h.get(0..m, 0..m).norm_max());
        if m == check || m == mmax || invariant {
            let basis = MatRef::from_column_major_slice(&v, ns, m);
            if let Some(found) = converged(basis, &h, m, pairs, count, if invariant { 0.0 } else { beta }) {
                return Some(found);
            }
            if invariant {
                return None;
            }
            check = (check + count / 4 + 2).min(mmax);
            h.resize_with(check + 1, check, |_, _| 0.0);
        }
        v.extend(w.iter().map(|x| x / beta));
    }
    None
}

/// The Ritz pairs of largest |θ| of an Arnoldi space of `m` vectors with residual factor β
/// (see [`arnoldi`]), if all have converged: at least `2 pairs` of them (more while they hold
/// fewer than `pairs` complex pairs), at most `most`, cut at the largest drop in |θ|. The Ritz values are the eigenvalues of `H_m`
/// (eigenvalues only, [`super::hqr`]); each wanted one's vector `y` comes from inverse iteration on the
/// Hessenberg `H_m − θI` ([`super::hqr::null_vector`]), a solve of O(m²).
fn converged(v: MatRef<'_, f64>, h: &Mat<f64>, m: usize, pairs: usize, most: usize, beta: f64) -> Option<(Vec<c64>, Mat<c64>)> {
    if m < most {
        return None;
    }
    let hm = h.get(0..m, 0..m);
    let mu = super::hqr::eigenvalues(hm)?;
    let size: Vec<f64> = mu.iter().map(|x| x.norm()).collect();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| size[b].total_cmp(&size[a]));
    // how many: the fewest (from 2 pairs) that hold `pairs` values with Im θ > 0, and then, up
    // to `most`, the cut before the largest drop |θ_c| / |θ_(c+1)| of the Ritz values. A Ritz
    // value converges at the rate of its distance to the first one left out, so a cut at a gap
    // converges in the fewest steps (a rotor's modes come in close x/y or forward/backward
    // pairs; a cut between the two of a pair can take many more)
    let most = most.min(m - 1);
    let mut least = (2 * pairs).min(most);
    while least < most && order[..least].iter().filter(|&&k| mu[k].im > 0.0).count() < pairs {
        least += 1;
    }
    let gap = |c: usize| size[order[c - 1]] / size[order[c]].max(f64::MIN_POSITIVE);
    let count = (least..=most).fold(least, |best, c| if gap(c) > gap(best) { c } else { best });
    if count == 0 {
        return None;
    }
    order.truncate(count);
    let top = size[order[0]];
    // the wanted y, each as (column of the products with the real basis, conjugated): a
    // conjugate pair's second member is the first's conjugate, not computed again
    let mut ys: Vec<Col<c64>> = Vec::with_capacity(count);
    let mut of: Vec<Option<(usize, bool)>> = vec![None; count];
    // the smallest |θ| converge last: they are checked first
    for j in (0..count).rev() {
        if of[j].is_some() {
            continue;
        }
        let k = order[j];
        let y = super::hqr::null_vector(hm, mu[k]);
        if !(beta * y[m - 1].norm() <= (1e-12 * size[k]).max(1e-14 * top)) {
            return None;
        }
        of[j] = Some((ys.len(), false));
        // H is real: the conjugate Ritz value (the QR iteration gives the pair exactly
        // conjugate) has the conjugate vector and the same residual
        if mu[k].im != 0.0 {
            if let Some(jc) = (0..count).find(|&jc| of[jc].is_none() && mu[order[jc]] == mu[k].conj()) {
                of[jc] = Some((ys.len(), true));
            }
        }
        ys.push(y);
    }
    let p = ys.len();
    let (yr, yi) = (Mat::<f64>::from_fn(m, p, |i, c| ys[c][i].re), Mat::<f64>::from_fn(m, p, |i, c| ys[c][i].im));
    let (xr, xi) = (v * &yr, v * &yi);
    // (every wanted value has its vector by the loop above)
    let of: Vec<(usize, bool)> = of.into_iter().collect::<Option<_>>()?;
    let x = Mat::<c64>::from_fn(v.nrows(), count, |i, j| {
        let (c, conj) = of[j];
        c64::new(xr[(i, c)], if conj { -xi[(i, c)] } else { xi[(i, c)] })
    });
    Some((order.iter().map(|&k| mu[k]).collect(), x))
}

/// The `count` Ritz pairs of S of largest |θ| over the span of `vectors` improved by two steps
/// of subspace iteration (Rayleigh–Ritz with an orthonormal basis of the span), among those
/// that are eigenpairs of S (residual `‖S v − θ v‖ ≤ 1e-8 max|θ|`): the span of two runs'
/// vectors holds each simple eigenvector twice, and the directions left over give Ritz values
/// that are not eigenvalues.
fn rayleigh_ritz(op: &ShiftInvert<'_>, vectors: &Mat<c64>, count: usize) -> Option<(Vec<c64>, Mat<c64>)> {
    let mut basis = vectors.qr().compute_thin_Q();
    // two steps of subspace iteration first: the directions a run left least converged (the
    // second copies of repeated eigenvalues) gain a factor |θ_wanted / θ_unwanted| each
    for _ in 0..2 {
        basis = apply_complex(op, &basis).qr().compute_thin_Q();
    }
    let (sb, mu, w) = ritz(op, &basis)?;
    let top = mu.iter().map(|m| m.norm()).fold(0.0, f64::max);
    let mut order: Vec<usize> = (0..mu.len())
        .filter(|&k| {
            let wk = w.col(k);
            let r = &sb * wk - (&basis * wk) * faer::Scale(mu[k]);
            r.norm_l2() <= 1e-8 * top * wk.norm_l2()
        })
        .collect();
    if order.len() < count {
        return None;
    }
    order.sort_by(|&a, &b| mu[b].norm().total_cmp(&mu[a].norm()));
    order.truncate(count);
    let theta = order.iter().map(|&k| mu[k]).collect();
    let v = Mat::<c64>::from_fn(basis.ncols(), count, |i, j| w[(i, order[j])]);
    Some((theta, &basis * v))
}

/// The Ritz pairs of S over an orthonormal `basis`: `S V`, and the eigenvalues and (basis
/// coordinates of the) eigenvectors of `H = Vᴴ S V`.
fn ritz(op: &ShiftInvert<'_>, basis: &Mat<c64>) -> Option<(Mat<c64>, Vec<c64>, Mat<c64>)> {
    let sb = apply_complex(op, basis);
    let (mu, w) = super::dense::eigen_complex(&(basis.adjoint() * &sb)).ok()?;
    Some((sb, mu, w))
}

/// `S X` for a complex X (S is real: its real and imaginary parts separately).
fn apply_complex(op: &ShiftInvert<'_>, x: &Mat<c64>) -> Mat<c64> {
    let (ns, p) = (x.nrows(), x.ncols());
    let mut out = Mat::<c64>::zeros(ns, p);
    let (mut xr, mut yr, mut yi) = (vec![0.0; ns], vec![0.0; ns], vec![0.0; ns]);
    for j in 0..p {
        for i in 0..ns {
            xr[i] = x[(i, j)].re;
        }
        op.apply_one(&xr, &mut yr);
        for i in 0..ns {
            xr[i] = x[(i, j)].im;
        }
        op.apply_one(&xr, &mut yi);
        for i in 0..ns {
            out[(i, j)] = c64::new(yr[i], yi[i]);
        }
    }
    out
}

/// Rayleigh–Ritz on the operator S over the span of the Krylov eigenvectors: with V an
/// orthonormal basis of that span, `H = Vᴴ S V` (a dense problem of the size of the span) has
/// every eigenpair of S whose vector lies in the span exactly. This recovers the vectors of
/// nearly repeated eigenvalues (an x and a y mode a hair apart), which a Krylov run can mix.
/// Only the pairs in `bad` are replaced, each by the Ritz pair whose θ is nearest to its own
/// (within 1e-6 relative).
fn refine(op: &ShiftInvert<'_>, theta: &mut [c64], vecs: &mut Mat<c64>, bad: &[usize]) {
    let (ns, p) = (vecs.nrows(), vecs.ncols());
    let basis = vecs.qr().compute_thin_Q();
    let Some((_, mu, w)) = ritz(op, &basis) else { return };
    for &j in bad {
        let t = theta[j];
        let Some(k) = (0..p).min_by(|&a, &b| (mu[a] - t).norm().total_cmp(&(mu[b] - t).norm())) else { continue };
        if (mu[k] - t).norm() > 1e-6 * t.norm() {
            continue;
        }
        let v = &basis * w.col(k);
        theta[j] = mu[k];
        for i in 0..ns {
            vecs[(i, j)] = v[i];
        }
    }
}

/// `‖(λ²M + λC + K) q‖∞ / ‖q‖∞` for a complex q: one pass over the pattern the three
/// matrices share.
pub(super) fn residual(mats: &SparseMatrices, l: c64, q: faer::ColRef<'_, c64>) -> f64 {
    let n = q.nrows();
    let l2 = l * l;
    let (m, c, k) = (mats.m.values(), mats.c.values(), mats.k.values());
    let (col_ptr, row_idx) = mats.k.pattern().columns();
    let mut r = vec![c64::new(0.0, 0.0); n];
    for j in 0..n {
        let qj = q[j];
        // (λ²m + λc + k) q_j = m (λ² q_j) + c (λ q_j) + k q_j: three real-by-complex products
        let (a, b) = (l2 * qj, l * qj);
        let rg = col_ptr[j]..col_ptr[j + 1];
        for (((&i, &mv), &cv), &kv) in row_idx[rg.clone()].iter().zip(&m[rg.clone()]).zip(&c[rg.clone()]).zip(&k[rg]) {
            r[i] += c64::new(mv * a.re + cv * b.re + kv * qj.re, mv * a.im + cv * b.im + kv * qj.im);
        }
    }
    let rn = r.iter().map(|v| v.norm_sqr()).fold(0.0, f64::max);
    let qn = (0..n).map(|i| q[i].norm_sqr()).fold(0.0, f64::max);
    (rn / qn).sqrt()
}
