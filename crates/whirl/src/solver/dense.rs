//! The dense eigen-solve of a real state matrix, through faer's `evd_real` with the library's own
//! choices: sequential (a sweep already runs one solve per core) and the unblocked Francis
//! double-shift QR iteration for the Schur form; eigenvalues alone of a matrix of up to
//! [`SolverParams::hqr_up_to`](super::params::SolverParams::hqr_up_to) rows by faer's Hessenberg reduction and whirl's own QR ([`super::hqr`]).
//!
//! Why unblocked: faer's blocked multishift QR with aggressive early deflation never returns on
//! some matrices with exactly repeated eigenvalues (an isotropic rotor at exactly 0 rpm loops in
//! the deflation window's sorting); the unblocked iteration has an iteration limit and reports
//! non-convergence as an error, which whirl returns naming the speed.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::schur::SchurParams;
use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
use faer::prelude::*;
use faer::{Auto, Mat, Par, Spec};

fn params() -> Spec<EvdParams, f64> {
    let auto = <EvdParams as Auto<f64>>::auto();
    let schur = SchurParams { blocking_threshold: usize::MAX, ..<SchurParams as Auto<f64>>::auto() };
    EvdParams { schur, ..auto }.into()
}

/// Every eigenvalue of `a` and, with `vectors`, the right eigenvectors (columns), complex.
pub fn eigen(a: &Mat<f64>, vectors: bool) -> crate::Result<(Vec<c64>, Option<Mat<c64>>)> {
    let n = a.nrows();
    if !vectors && n <= super::SolverParams::DEFAULT.hqr_up_to {
        if let Some(lambda) = eigenvalues_by_hqr(a) {
            return Ok((lambda, None));
        }
    }
    let par = Par::Seq;
    let (mut s_re, mut s_im) = (Diag::<f64>::zeros(n), Diag::<f64>::zeros(n));
    let mut u = vectors.then(|| Mat::<f64>::zeros(n, n));
    let want = if vectors { ComputeEigenvectors::Yes } else { ComputeEigenvectors::No };
    let mut mem = MemBuffer::new(evd::evd_scratch::<f64>(n, ComputeEigenvectors::No, want, par, params()));
    evd::evd_real(a.as_ref(), s_re.as_mut(), s_im.as_mut(), None, u.as_mut().map(|u| u.as_mut()), par, MemStack::new(&mut mem), params())
        .map_err(|e| crate::Error::EigenSolver { speed_rpm: None, detail: format!("{e:?}") })?;
    let lambda: Vec<c64> = (0..n).map(|k| c64::new(s_re[k], s_im[k])).collect();
    // real Schur convention: a complex pair at columns k, k + 1 has the eigenvector
    // u_k + i u_{k+1} for the eigenvalue with Im > 0 and its conjugate for the other
    let vecs = u.map(|u| {
        let mut v = Mat::<c64>::zeros(n, n);
        let mut k = 0;
        while k < n {
            if s_im[k] != 0.0 && k + 1 < n {
                let sign = if s_im[k] > 0.0 { 1.0 } else { -1.0 };
                for r in 0..n {
                    let (re, im) = (u[(r, k)], u[(r, k + 1)]);
                    v[(r, k)] = c64::new(re, sign * im);
                    v[(r, k + 1)] = c64::new(re, -sign * im);
                }
                k += 2;
            } else {
                for r in 0..n {
                    v[(r, k)] = c64::new(u[(r, k)], 0.0);
                }
                k += 1;
            }
        }
        v
    });
    Ok((lambda, vecs))
}

/// Every eigenvalue of `a` by faer's Householder reduction to Hessenberg form and whirl's
/// eigenvalues-only Francis QR ([`super::hqr`]); `None` when a non-finite entry or the QR
/// iteration's limit stops it (the caller then takes faer's full solver).
fn eigenvalues_by_hqr(a: &Mat<f64>) -> Option<Vec<c64>> {
    use faer::linalg::evd::hessenberg::{HessenbergParams, hessenberg_in_place, hessenberg_in_place_scratch};
    let n = a.nrows();
    if n < 2 || !a.col_iter().all(|c| c.iter().all(|v| v.is_finite())) {
        return None;
    }
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
    let mut h = a.clone();
    let mut householder = Mat::<f64>::zeros(bs, n - 1);
    let params: Spec<HessenbergParams, f64> = <HessenbergParams as Auto<f64>>::auto().into();
    let mut mem = MemBuffer::new(hessenberg_in_place_scratch::<f64>(n, bs, Par::Seq, params));
    hessenberg_in_place(h.as_mut(), householder.as_mut(), Par::Seq, MemStack::new(&mut mem), params);
    // (hqr ignores what the reduction left below the subdiagonal: the reflectors)
    super::hqr::eigenvalues(h.as_ref())
}

/// Every eigenvalue and right eigenvector (columns) of a complex matrix, with the same choices
/// as [`eigen`].
pub fn eigen_complex(a: &Mat<c64>) -> crate::Result<(Vec<c64>, Mat<c64>)> {
    let n = a.nrows();
    let par = Par::Seq;
    let auto = <EvdParams as Auto<c64>>::auto();
    let schur = SchurParams { blocking_threshold: usize::MAX, ..<SchurParams as Auto<c64>>::auto() };
    let params: Spec<EvdParams, c64> = EvdParams { schur, ..auto }.into();
    let mut s = Diag::<c64>::zeros(n);
    let mut u = Mat::<c64>::zeros(n, n);
    let mut mem = MemBuffer::new(evd::evd_scratch::<c64>(n, ComputeEigenvectors::No, ComputeEigenvectors::Yes, par, params));
    evd::evd_cplx(a.as_ref(), s.as_mut(), None, Some(u.as_mut()), par, MemStack::new(&mut mem), params)
        .map_err(|e| crate::Error::EigenSolver { speed_rpm: None, detail: format!("{e:?}") })?;
    Ok(((0..n).map(|k| s[k]).collect(), u))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Residuals `‖A v − λ v‖` of every pair of a non-symmetric matrix with complex and real
    /// eigenvalues, and of a matrix with exactly repeated eigenvalues.
    #[test]
    fn eigenpairs_have_small_residuals() {
        let n = 9;
        let a = Mat::<f64>::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j { 0.5 } else { 0.0 } + if j == i + 1 { 3.0 } else { 0.0 });
        let blocks = Mat::<f64>::from_fn(8, 8, |i, j| match (i / 2 == j / 2, i % 2, j % 2) {
            (true, 0, 1) => 2.0,
            (true, 1, 0) => -2.0,
            _ => 0.0,
        });
        for m in [a, blocks] {
            // the eigenvalues-only path finds the same eigenvalues (to round-off of ‖A‖)
            let (l, v) = eigen(&m, true).unwrap();
            let (mut l0, _) = eigen(&m, false).unwrap();
            let mut l1 = l.clone();
            let key = |z: &c64| (z.im, z.re);
            l0.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            l1.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            let size = m.norm_max() * m.nrows() as f64;
            assert!(l0.iter().zip(&l1).all(|(x, y)| (x - y).norm() <= 1e-12 * size), "{l0:?} vs {l1:?}");
            let v = v.unwrap();
            let mc = Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
            for (k, &lk) in l.iter().enumerate() {
                let col = v.col(k);
                let r = &mc * col - col * faer::Scale(lk);
                assert!(r.norm_l2() < 1e-10 * col.norm_l2().max(1.0), "{k}: λ = {lk}, residual {}", r.norm_l2());
            }
        }
    }
}
