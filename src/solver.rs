//! The damped eigenproblem `(λ² M + λ C + K) q = 0` with massless coordinates handled exactly
//! (physics.md §5).
//!
//! The reduced coordinates split three ways at each speed:
//! - **m**, with mass (a nonzero row of M);
//! - **d**, massless but damped (zero M row, nonzero C row or column): first-order states;
//! - **s**, massless and undamped (zero M and C rows and columns): algebraic, removed by exact
//!   static condensation `q_s = −K_ss⁻¹ K_sr q_r`, `K̃ = K_rr − K_rs K_ss⁻¹ K_sr` (the rows of s
//!   carry no inertia or damping, so this is exact, not Guyan's approximation).
//!
//! On the state `x = (q_m, q̇_m, q_d)`:
//! ```text
//! q̇_d = −C_dd⁻¹ (K_dm q_m + C_dm q̇_m + K_dd q_d)                =: D_m q_m + D_v q̇_m + D_d q_d
//! q̈_m = −M_mm⁻¹ [(K_mm + C_md D_m) q_m + (C_mm + C_md D_v) q̇_m + (K_md + C_md D_d) q_d]
//! ```
//! so `ẋ = A x` with a real A of size 2·n_m + n_d, whose eigenvalues are exactly the finite
//! eigenvalues of the quadratic pencil (no fake masses, no infinite eigenvalues to filter).
//! faer's dense real eigensolver does the rest. This is the one place the analyses reach the
//! eigen-solve; a partial or iterative solver can replace [`solve`] behind the same signature.

use faer::linalg::solvers::Solve;
use faer::prelude::*;
use faer::{Mat, Side};

use crate::assembly::Matrices;

/// One eigenpair in reduced coordinates.
#[derive(Clone, Debug)]
pub struct Eigenpair {
    pub lambda: c64,
    /// eigenvector over the reduced coordinates (real and imaginary parts), if computed
    pub re: Vec<f64>,
    pub im: Vec<f64>,
}

/// All finite eigenvalues of the pencil with `Im λ ≥ 0` (one of each conjugate pair).
#[derive(Clone, Debug)]
pub struct Eigensolution {
    pub pairs: Vec<Eigenpair>,
    /// size of the state-space problem solved
    pub state_size: usize,
}

/// Whether a fully pivoted LU is numerically singular: smallest pivot below 1e-13 of the largest.
fn singular(lu: &faer::linalg::solvers::FullPivLu<f64>) -> bool {
    let u = lu.U();
    let (mut umax, mut umin) = (0.0f64, f64::INFINITY);
    for i in 0..u.nrows() {
        umax = umax.max(u[(i, i)].abs());
        umin = umin.min(u[(i, i)].abs());
    }
    !(umin > 1e-13 * umax)
}

fn pick(a: &Mat<f64>, rows: &[usize], cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
}

fn row_or_col_nonzero(a: &Mat<f64>, i: usize) -> bool {
    (0..a.nrows()).any(|k| a[(i, k)] != 0.0 || a[(k, i)] != 0.0)
}

/// The first-order form of the module docs: `ẋ = A x` and what is needed to map a state
/// vector back to the reduced coordinates.
pub struct StateForm {
    pub a: Mat<f64>,
    n: usize,
    nm: usize,
    nd: usize,
    /// reduced coordinates of (q_m, q_d), in state order
    ri: Vec<usize>,
    /// statically condensed coordinates and `q_s = R (q_m, q_d)`
    si: Vec<usize>,
    recover: Option<Mat<f64>>,
}

/// Build the state matrix (exact condensation of massless coordinates, module docs).
pub fn state_form(mats: &Matrices) -> crate::Result<StateForm> {
    let n = mats.m.nrows();
    let (mut mi, mut di, mut si) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        if row_or_col_nonzero(&mats.m, i) {
            mi.push(i);
        } else if row_or_col_nonzero(&mats.c, i) {
            di.push(i);
        } else {
            si.push(i);
        }
    }
    let mut ri = mi.clone();
    ri.extend_from_slice(&di);
    // static condensation of s
    let (k, recover) = if si.is_empty() {
        (pick(&mats.k, &ri, &ri), None)
    } else {
        let kss = pick(&mats.k, &si, &si);
        let lu = kss.full_piv_lu();
        if singular(&lu) {
            return Err(crate::Error::Model(
                "a massless, undamped part of the model has no stiffness to hold it (singular K_ss): \
                 a station with nothing attached but a zero coefficient, or a massless shaft that floats"
                    .into(),
            ));
        }
        let ksr = pick(&mats.k, &si, &ri);
        let r = -lu.solve(&ksr); // q_s = R q_r
        let krr = pick(&mats.k, &ri, &ri);
        let krs = pick(&mats.k, &ri, &si);
        (krr + &krs * &r, Some(r))
    };
    let nm = mi.len();
    let nd = di.len();
    if nm == 0 {
        return Err(crate::Error::Model("the model has no mass".into()));
    }
    let c = pick(&mats.c, &ri, &ri);
    let mmm = pick(&mats.m, &mi, &mi);
    let llt = mmm.llt(Side::Lower).map_err(|_| crate::Error::Model("the mass matrix is not positive definite".into()))?;
    let idx_m: Vec<usize> = (0..nm).collect();
    let idx_d: Vec<usize> = (nm..nm + nd).collect();
    let kmm = pick(&k, &idx_m, &idx_m);
    let cmm = pick(&c, &idx_m, &idx_m);
    let ns = 2 * nm + nd;
    let mut a = Mat::<f64>::zeros(ns, ns);
    // The velocity states are scaled, v = q̇ / w0 with w0² the mean of |diag(M⁻¹K)|, so that
    // the blocks of A have similar size; this balances the matrix and keeps the round-off of
    // repeated eigenvalues near 1e-12 instead of 1e-9. Eigenvalues are unchanged; the
    // eigenvectors' q part is untouched.
    let w0 = {
        let mk = llt.solve(&kmm);
        let s: f64 = (0..nm).map(|i| mk[(i, i)].abs()).sum::<f64>() / nm as f64;
        if s > 0.0 && s.is_finite() { s.sqrt() } else { 1.0 }
    };
    for i in 0..nm {
        a[(i, nm + i)] = w0;
    }
    if nd == 0 {
        let ak = -llt.solve(&kmm) * faer::Scale(1.0 / w0);
        let ac = -llt.solve(&cmm);
        a.submatrix_mut(nm, 0, nm, nm).copy_from(&ak);
        a.submatrix_mut(nm, nm, nm, nm).copy_from(&ac);
    } else {
        let cdd = pick(&c, &idx_d, &idx_d);
        let lu = cdd.full_piv_lu();
        if singular(&lu) {
            return Err(crate::Error::Model("the damping among massless, damped coordinates is singular (C_dd)".into()));
        }
        let dm = -lu.solve(&pick(&k, &idx_d, &idx_m));
        let dv = -lu.solve(&pick(&c, &idx_d, &idx_m));
        let dd = -lu.solve(&pick(&k, &idx_d, &idx_d));
        let cmd = pick(&c, &idx_m, &idx_d);
        let kmd = pick(&k, &idx_m, &idx_d);
        let inv = faer::Scale(1.0 / w0);
        let am = -llt.solve(&(&kmm + &cmd * &dm)) * inv;
        let av = -llt.solve(&(&cmm + &cmd * &dv));
        let ad = -llt.solve(&(&kmd + &cmd * &dd)) * inv;
        a.submatrix_mut(nm, 0, nm, nm).copy_from(&am);
        a.submatrix_mut(nm, nm, nm, nm).copy_from(&av);
        a.submatrix_mut(nm, 2 * nm, nm, nd).copy_from(&ad);
        a.submatrix_mut(2 * nm, 0, nd, nm).copy_from(&dm);
        a.submatrix_mut(2 * nm, nm, nd, nm).copy_from(&(dv * faer::Scale(w0)));
        a.submatrix_mut(2 * nm, 2 * nm, nd, nd).copy_from(&dd);
    }
    Ok(StateForm { a, n, nm, nd, ri, si, recover })
}

/// Solve the eigenproblem. With `vectors = false` only eigenvalues are computed (cheaper).
pub fn solve(mats: &Matrices, vectors: bool) -> crate::Result<Eigensolution> {
    solve_state(&state_form(mats)?, vectors)
}

/// The full dense eigen-solve of a built state form.
fn solve_state(sf: &StateForm, vectors: bool) -> crate::Result<Eigensolution> {
    let (a, ns) = (&sf.a, sf.a.nrows());
    let mut pairs = Vec::new();
    if !vectors {
        let ev = a.eigenvalues().map_err(|e| crate::Error::Model(format!("eigensolver failed: {e:?}")))?;
        for l in ev {
            if l.im >= 0.0 {
                pairs.push(Eigenpair { lambda: l, re: Vec::new(), im: Vec::new() });
            }
        }
    } else {
        let eig = a.eigen().map_err(|e| crate::Error::Model(format!("eigensolver failed: {e:?}")))?;
        let s = eig.S();
        let u = eig.U();
        for kk in 0..ns {
            let l = s[kk];
            if l.im < 0.0 {
                continue;
            }
            let (re, im) = sf.coordinates(|r| (u[(r, kk)].re, u[(r, kk)].im));
            pairs.push(Eigenpair { lambda: l, re, im });
        }
    }
    Ok(Eigensolution { pairs, state_size: ns })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two masses in series with a massless middle point: k1 from ground to a massless point,
    /// k2 from it to mass m. Exact: k = k1 k2/(k1 + k2), λ = ± i √(k/m).
    #[test]
    fn static_condensation_is_exact() {
        let (k1, k2, m) = (3.0, 6.0, 2.0);
        let mats = Matrices {
            m: Mat::from_fn(2, 2, |i, j| if i == 1 && j == 1 { m } else { 0.0 }),
            c: Mat::zeros(2, 2),
            k: Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 0) => k1 + k2,
                (1, 1) => k2,
                _ => -k2,
            }),
        };
        let s = solve(&mats, true).unwrap();
        assert_eq!(s.pairs.len(), 1);
        let w = (k1 * k2 / (k1 + k2) / m).sqrt();
        assert!((s.pairs[0].lambda.im - w).abs() < 1e-12);
        // the massless point moves k2/(k1+k2) of the mass
        let v = &s.pairs[0];
        let ratio = (v.re[0] * v.re[1] + v.im[0] * v.im[1]) / (v.re[1].powi(2) + v.im[1].powi(2));
        assert!((ratio - k2 / (k1 + k2)).abs() < 1e-12);
    }

    /// Mass m on spring k1 to ground, and a massless point joined to it by a damper c and to
    /// ground by a spring k2 (a Maxwell element). The characteristic polynomial is
    /// m c λ³ + m k2 λ² + c (k1 + k2) λ + k1 k2 = 0.
    #[test]
    fn massless_damped_coordinate_is_first_order() {
        let (m, k1, k2, c) = (1.5, 4.0, 2.5, 0.7);
        let mats = Matrices {
            m: Mat::from_fn(2, 2, |i, j| if i == 0 && j == 0 { m } else { 0.0 }),
            c: Mat::from_fn(2, 2, |i, j| if i == j { c } else { -c }),
            k: Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 0) => k1,
                (1, 1) => k2,
                _ => 0.0,
            }),
        };
        let s = solve(&mats, false).unwrap();
        assert_eq!(s.state_size, 3);
        for p in &s.pairs {
            let l = p.lambda;
            let r = l * l * l * (m * c) + l * l * (m * k2) + l * (c * (k1 + k2)) + c64::new(k1 * k2, 0.0);
            assert!(r.norm() < 1e-10, "{l:?} residual {r:?}");
        }
    }
}

impl StateForm {
    /// Reduced coordinates (re, im) of the state vector given entry by entry by `x`.
    pub fn coordinates(&self, x: impl Fn(usize) -> (f64, f64)) -> (Vec<f64>, Vec<f64>) {
        let (n, nm, nd) = (self.n, self.nm, self.nd);
        // q over the r set: (q_m, q_d) = (x[0..nm], x[2nm..])
        let nr = nm + nd;
        let mut qr_re = vec![0.0; nr];
        let mut qr_im = vec![0.0; nr];
        for i in 0..nm {
            (qr_re[i], qr_im[i]) = x(i);
        }
        for i in 0..nd {
            (qr_re[nm + i], qr_im[nm + i]) = x(2 * nm + i);
        }
        let mut re = vec![0.0; n];
        let mut im = vec![0.0; n];
        for (p, &g) in self.ri.iter().enumerate() {
            re[g] = qr_re[p];
            im[g] = qr_im[p];
        }
        if let Some(r) = &self.recover {
            for (p, &g) in self.si.iter().enumerate() {
                let (mut sr, mut sim) = (0.0, 0.0);
                for q in 0..nr {
                    sr += r[(p, q)] * qr_re[q];
                    sim += r[(p, q)] * qr_im[q];
                }
                re[g] = sr;
                im[g] = sim;
            }
        }
        (re, im)
    }
}

/// The `k` eigenpairs (Im λ ≥ 0) of smallest |λ|, by shift-invert Arnoldi on `A⁻¹` (the
/// partial solver ROSS gets from ARPACK): a Krylov basis of `A⁻¹` from one dense LU of A,
/// Rayleigh–Ritz on the small Hessenberg matrix, `λ = 1/θ`. Ritz pairs are accepted when
/// every one of the dominant ones has residual `|h_{m+1,m} y_m| ≤ 1e-11 |θ|`; otherwise the
/// basis is enlarged. Falls back to the full solver when A is singular (free-free) or small.
/// Returns more than `k` pairs when they come at no extra cost.
pub fn solve_lowest(mats: &Matrices, k: usize) -> crate::Result<Eigensolution> {
    let sf = state_form(mats)?;
    let ns = sf.a.nrows();
    // k pairs are 2k eigenvalues; a basis of about twice that converges them in one run
    let mut m = 4 * k + 20;
    if ns <= 160 || m >= ns / 2 {
        return solve_state(&sf, true);
    }
    let lu = sf.a.partial_piv_lu();
    loop {
        match arnoldi(&lu, ns, m, k)? {
            Some(ritz) => {
                let mut pairs = Vec::new();
                for (l, x) in ritz {
                    let (re, im) = sf.coordinates(|r| (x[r].re, x[r].im));
                    pairs.push(Eigenpair { lambda: l, re, im });
                }
                return Ok(Eigensolution { pairs, state_size: ns });
            }
            None if 3 * m / 2 < ns / 2 => m = 3 * m / 2,
            None => return solve_state(&sf, true),
        }
    }
}

/// One Arnoldi run of length `m`; `Some` with the converged lowest pairs, `None` when fewer
/// than `k` pairs converged.
fn arnoldi(lu: &faer::linalg::solvers::PartialPivLu<f64>, ns: usize, m: usize, k: usize) -> crate::Result<Option<Vec<(c64, Vec<c64>)>>> {
    let mut v = Mat::<f64>::zeros(ns, m + 1);
    let mut h = Mat::<f64>::zeros(m + 1, m);
    // deterministic, non-special start vector
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    for i in 0..ns {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        v[(i, 0)] = (seed % 10_000) as f64 / 10_000.0 - 0.5;
    }
    let nrm = v.col(0).norm_l2();
    for i in 0..ns {
        v[(i, 0)] /= nrm;
    }
    let mut w = Mat::<f64>::zeros(ns, 1);
    for j in 0..m {
        w.col_mut(0).copy_from(v.col(j));
        lu.solve_in_place(&mut w);
        // classical Gram–Schmidt, twice (CGS2), as matrix-vector products
        for _ in 0..2 {
            let vj = v.subcols(0, j + 1);
            let c = vj.transpose() * &w;
            w -= vj * &c;
            for i in 0..=j {
                h[(i, j)] += c[(i, 0)];
            }
        }
        let beta = w.col(0).norm_l2();
        h[(j + 1, j)] = beta;
        if beta == 0.0 {
            return Ok(None);
        }
        for r in 0..ns {
            v[(r, j + 1)] = w[(r, 0)] / beta;
        }
    }
    let hm = h.submatrix(0, 0, m, m).to_owned();
    let eig = hm.eigen().map_err(|e| crate::Error::Model(format!("eigensolver failed: {e:?}")))?;
    let (th, y) = (eig.S(), eig.U());
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| th[b].norm().total_cmp(&th[a].norm()));
    let beta = h[(m, m - 1)];
    let mut sel = Vec::new();
    for &i in &order {
        let t = th[i];
        if t.norm() == 0.0 || beta * y[(m - 1, i)].norm() > 1e-11 * t.norm() {
            break;
        }
        // λ = 1/θ has Im λ ≥ 0 when Im θ ≤ 0
        if t.im <= 0.0 {
            sel.push(i);
        }
    }
    let count = sel.len();
    // Ritz vectors V_m y, real and imaginary parts as two matrix products
    let yr = Mat::<f64>::from_fn(m, count, |r, c| y[(r, sel[c])].re);
    let yi = Mat::<f64>::from_fn(m, count, |r, c| y[(r, sel[c])].im);
    let vm = v.subcols(0, m);
    let (xr, xi) = (vm * &yr, vm * &yi);
    let out: Vec<(c64, Vec<c64>)> = sel
        .iter()
        .enumerate()
        .map(|(c, &i)| (c64::new(1.0, 0.0) / th[i], (0..ns).map(|r| c64::new(xr[(r, c)], xi[(r, c)])).collect()))
        .collect();
    Ok(if count >= k { Some(out) } else { None })
}

#[cfg(test)]
mod partial_tests {
    use super::*;

    /// A chain of 120 masses and springs with damping and a skew (circulatory) coupling between
    /// neighbours: the partial solver's lowest pairs equal the full solver's.
    #[test]
    fn arnoldi_matches_the_full_solver() {
        let n = 120;
        let m = Mat::from_fn(n, n, |i, j| if i == j { 1.0 + (i % 7) as f64 * 0.1 } else { 0.0 });
        let k = Mat::from_fn(n, n, |i, j| {
            if i == j {
                2.0e4
            } else if i + 1 == j {
                -1.0e4 + 30.0
            } else if j + 1 == i {
                -1.0e4 - 30.0
            } else {
                0.0
            }
        });
        let c = Mat::from_fn(n, n, |i, j| if i == j { 0.5 + (i % 3) as f64 * 0.2 } else { 0.0 });
        let mats = Matrices { m, c, k };
        let full = solve(&mats, true).unwrap();
        let part = solve_lowest(&mats, 12).unwrap();
        let mut f: Vec<c64> = full.pairs.iter().map(|p| p.lambda).collect();
        f.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        let mut p: Vec<c64> = part.pairs.iter().map(|p| p.lambda).collect();
        p.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        assert!(p.len() >= 12);
        for i in 0..12 {
            assert!((f[i] - p[i]).norm() < 1e-9 * f[i].norm(), "{i}: {:?} vs {:?}", f[i], p[i]);
        }
    }
}
