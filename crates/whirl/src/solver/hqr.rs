//! Every eigenvalue of a real upper Hessenberg matrix by the Francis double-shift QR iteration,
//! eigenvalues only, and an eigenvector of one eigenvalue by inverse iteration: the small dense
//! kernel of the sparse solver (the Ritz pairs of an Arnoldi space of a few dozen to a hundred
//! vectors, [`super::sparse`]).
//!
//! The algorithm is the classical one (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! §7.5.5, Algorithm 7.5.1; Wilkinson's ad hoc shifts after 10 and 20 iterations without
//! deflation): the implicit double-shift step with the two eigenvalues of the trailing 2×2 block
//! as shifts, applied as 3×3 Householder reflectors chased down the active block only (the
//! Schur form itself is not needed, so rows and columns outside the active block are not
//! updated). A subdiagonal entry is set to zero when `|h_(i,i−1)| ≤ ε (|h_(i−1,i−1)| + |h_ii|)`,
//! and a new step starts where two consecutive subdiagonals are small enough for the bulge to be
//! decoupled there. Backward stable like LAPACK's `dlahqr`, whose Schur-vector bookkeeping it
//! leaves out. Updating only the active block makes it faster than faer's general solver on the
//! Hessenberg matrices of shift-invert Arnoldi runs, the more so the smaller they are (`cargo
//! bench --bench analyses -- hessenberg_qr`); faer's stays the dense reference solver, and this
//! one is used only where it pays: the sparse solver's Ritz values and the dense
//! eigenvalues-only solve of up to [`super::params::SolverParams::hqr_up_to`] states, after faer's Hessenberg
//! reduction (docs/theory.md §5.6). The iteration runs compiled for AVX2 and FMA where the
//! processor has them (`avx2_fma`), its row updates over zipped slices so that they vectorize.

use faer::{Col, MatRef, c64};

/// The eigenvalues of the square upper Hessenberg `h` (entries below the subdiagonal ignored),
/// or `None` when an eigenvalue needed more than 60 iterations (the callers then use faer's
/// solver).
pub fn eigenvalues(h: MatRef<'_, f64>) -> Option<Vec<c64>> {
    let n = h.nrows();
    assert_eq!(h.ncols(), n);
    // row-major, so that the reflectors' row updates run along rows
    let mut h: Vec<f64> = (0..n * n).map(|k| if k / n > k % n + 1 { 0.0 } else { h[(k / n, k % n)] }).collect();
    #[cfg(target_arch = "x86_64")]
    if super::avx2_fma() {
        // (an `unsafe fn` for Rust 1.85, as in the band LU's kernels)
        #[target_feature(enable = "avx2,fma")]
        unsafe fn wide(h: &mut [f64], n: usize) -> Option<Vec<c64>> {
            iterate(h, n)
        }
        // SAFETY: the processor has AVX2 and FMA (`avx2_fma`), all `wide` requires beyond safe Rust
        return unsafe { wide(&mut h, n) };
    }
    iterate(&mut h, n)
}

/// The QR iteration of [`eigenvalues`] on the row-major copy `h` of the n × n matrix.
///
/// A textbook kernel kept in one piece: the deflation test, the exceptional shifts, the search
/// for two small consecutive subdiagonals and the double-shift bulge chase of the Francis sweep
/// (Golub & Van Loan, *Matrix Computations*, 4th ed., §7.5; the structure of EISPACK's `hqr`)
/// share their loop indices and running values, and splitting them would only pass those
/// around; it is compiled for AVX2 and FMA in one piece too (`wide` above).
#[inline(always)]
fn iterate(h: &mut [f64], n: usize) -> Option<Vec<c64>> {
    let mut out = vec![c64::new(0.0, 0.0); n];
    if n == 0 {
        return Some(out);
    }
    let at = |i: usize, j: usize| i * n + j;
    let mut norm = 0.0f64;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += h[at(i, j)].abs();
        }
    }
    if !norm.is_finite() {
        return None;
    }
    // the exceptional shifts accumulate into t (the matrix is shifted by −t)
    let mut t = 0.0;
    // the active block is rows and columns l..=nn, nn counting down as eigenvalues deflate
    let mut nn = n as isize - 1;
    while nn >= 0 {
        let e = nn as usize;
        let mut its = 0;
        loop {
            // the lowest l ≥ 1 whose subdiagonal entry is negligible (0 when there is none)
            let mut l = e;
            while l >= 1 {
                let mut s = h[at(l - 1, l - 1)].abs() + h[at(l, l)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if h[at(l, l - 1)].abs() <= f64::EPSILON * s {
                    h[at(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = h[at(e, e)];
            if l == e {
                // one real eigenvalue
                out[e] = c64::new(x + t, 0.0);
                nn -= 1;
                break;
            }
            let y = h[at(e - 1, e - 1)];
            let w = h[at(e, e - 1)] * h[at(e - 1, e)];
            if l + 1 == e {
                // a 2×2 block: a real pair or a complex conjugate pair
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                let x = x + t;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    out[e - 1] = c64::new(x + z, 0.0);
                    out[e] = c64::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
                } else {
                    out[e - 1] = c64::new(x + p, z);
                    out[e] = c64::new(x + p, -z);
                }
                nn -= 2;
                break;
            }
            if its == 60 {
                return None;
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if its == 10 || its == 20 {
                // Wilkinson's exceptional shift
                t += x;
                for i in 0..=e {
                    h[at(i, i)] -= x;
                }
                let s = h[at(e, e - 1)].abs() + h[at(e - 1, e - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // the first column of (H − s1)(H − s2) from row m, where two consecutive small
            // subdiagonals let the step start
            let (mut m, mut p, mut q, mut r);
            m = e - 2;
            loop {
                let z = h[at(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
                q = h[at(m + 1, m + 1)] - z - rr - ss;
                r = h[at(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
                if u <= f64::EPSILON * v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=e {
                h[at(i, i - 2)] = 0.0;
                if i != m + 2 {
                    h[at(i, i - 3)] = 0.0;
                }
            }
            // the double-shift step on rows and columns m..=e of the active block l..=e
            let mut k = m;
            while k < e {
                let last = k + 1 == e;
                let mut xs = 1.0;
                if k != m {
                    p = h[at(k, k - 1)];
                    q = h[at(k + 1, k - 1)];
                    r = if last { 0.0 } else { h[at(k + 2, k - 1)] };
                    xs = p.abs() + q.abs() + r.abs();
                    if xs != 0.0 {
                        p /= xs;
                        q /= xs;
                        r /= xs;
                    }
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            h[at(k, k - 1)] = -h[at(k, k - 1)];
                        }
                    } else {
                        h[at(k, k - 1)] = -s * xs;
                    }
                    p += s;
                    let (vx, vy, vz) = (p / s, q / s, r / s);
                    let (q1, r1) = (q / p, r / p);
                    // rows k, k+1, k+2 from the left, columns k..=e
                    let (row_k, rest) = h[at(k, 0)..].split_at_mut(n);
                    let (row_k1, rest) = rest.split_at_mut(n);
                    // (zipped slices of the active columns: no bounds checks, so the loops vectorize)
                    let (row_k, row_k1) = (&mut row_k[k..=e], &mut row_k1[k..=e]);
                    if last {
                        for (a, b) in row_k.iter_mut().zip(row_k1.iter_mut()) {
                            let pp = *a + q1 * *b;
                            *b -= pp * vy;
                            *a -= pp * vx;
                        }
                    } else {
                        for ((a, b), c) in row_k.iter_mut().zip(row_k1.iter_mut()).zip(rest[k..=e].iter_mut()) {
                            let pp = *a + q1 * *b + r1 * *c;
                            *c -= pp * vz;
                            *b -= pp * vy;
                            *a -= pp * vx;
                        }
                    }
                    // columns k, k+1, k+2 from the right, rows l..=min(e, k+3)
                    // (row by row at the row length's stride, the branch on `last` outside the loop)
                    let rows = h[at(l, k)..].chunks_mut(n).take(e.min(k + 3) + 1 - l);
                    if last {
                        for row in rows {
                            let [a, b, ..] = row else { unreachable!("k + 1 < n") };
                            let pp = vx * *a + vy * *b;
                            *b -= pp * q1;
                            *a -= pp;
                        }
                    } else {
                        for row in rows {
                            let [a, b, c, ..] = row else { unreachable!("k + 2 < n") };
                            let pp = vx * *a + vy * *b + vz * *c;
                            *c -= pp * r1;
                            *b -= pp * q1;
                            *a -= pp;
                        }
                    }
                }
                k += 1;
            }
        }
    }
    Some(out)
}

/// A unit vector y with `(H − θI) y ≈ 0` for an upper Hessenberg H (entries below the
/// subdiagonal ignored) and an eigenvalue θ of it:
/// two steps of inverse iteration, each one LU solve with partial pivoting that, H being
/// Hessenberg, chooses between two rows per column (Golub & Van Loan, *Matrix Computations*,
/// §7.6.1); a zero pivot is replaced by ε‖H‖ (θ is an eigenvalue: the matrix is singular to
/// round-off, which is what makes the iteration converge in one or two steps).
pub fn null_vector(h: MatRef<'_, f64>, theta: c64) -> Col<c64> {
    let m = h.nrows();
    let zero = c64::new(0.0, 0.0);
    // U row-major, so that the row operations and the back substitution run along rows
    let mut u = vec![zero; m * m];
    for i in 0..m {
        for j in i.saturating_sub(1)..m {
            u[i * m + j] = c64::new(h[(i, j)], 0.0);
        }
        u[i * m + i] -= theta;
    }
    let l1 = |z: c64| z.re.abs() + z.im.abs();
    let tiny = f64::EPSILON * h.norm_max().max(l1(theta)).max(f64::MIN_POSITIVE);
    // P A = L U: at column j the rows j and j+1 are the candidates; l[j] the multiplier of the
    // row eliminated, swap[j] whether the two rows were exchanged
    let mut l = vec![zero; m];
    let mut swap = vec![false; m];
    for j in 0..m.saturating_sub(1) {
        let (top, rest) = u[j * m..].split_at_mut(m);
        let next = &mut rest[..m];
        if l1(next[j]) > l1(top[j]) {
            swap[j] = true;
            top[j..].swap_with_slice(&mut next[j..]);
        }
        if l1(top[j]) < tiny {
            top[j] = c64::new(tiny, 0.0);
        }
        let f = next[j] / top[j];
        l[j] = f;
        for c in j..m {
            next[c] -= f * top[c];
        }
    }
    if l1(u[m * m - 1]) < tiny {
        u[m * m - 1] = c64::new(tiny, 0.0);
    }
    let mut y: Vec<c64> = (0..m).map(|i| c64::new(1.0 + (i % 5) as f64 * 0.1, 0.0)).collect();
    for _ in 0..2 {
        for j in 0..m.saturating_sub(1) {
            if swap[j] {
                y.swap(j, j + 1);
            }
            let t = y[j];
            y[j + 1] -= l[j] * t;
        }
        for i in (0..m).rev() {
            let row = &u[i * m..(i + 1) * m];
            let mut s = y[i];
            for c in i + 1..m {
                s -= row[c] * y[c];
            }
            y[i] = s / row[i];
        }
        let nrm = y.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        y.iter_mut().for_each(|z| *z /= nrm);
    }
    Col::from_fn(m, |i| y[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    /// The largest distance from an eigenvalue of `a` to the nearest unused one of `b`.
    fn distance(a: &[c64], b: &[c64]) -> f64 {
        let mut used = vec![false; b.len()];
        a.iter()
            .map(|x| {
                let k = (0..b.len()).filter(|&k| !used[k]).min_by(|&i, &j| (b[i] - x).norm().total_cmp(&(b[j] - x).norm())).unwrap();
                used[k] = true;
                (b[k] - x).norm()
            })
            .fold(0.0, f64::max)
    }

    /// The eigenvalues of Hessenberg matrices (random entries; a block-diagonal matrix of
    /// rotations with exactly repeated complex pairs; a matrix with a zero subdiagonal) equal
    /// faer's general solver's (its Schur form, with vectors) to 1e-10 of the matrix norm.
    #[test]
    fn matches_the_general_solver() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 100_000) as f64 / 50_000.0 - 1.0
        };
        let mut cases: Vec<Mat<f64>> = Vec::new();
        for n in [1usize, 2, 3, 4, 7, 20, 61, 120, 400] {
            cases.push(Mat::from_fn(n, n, |i, j| if i > j + 1 { 0.0 } else { rnd() }));
        }
        cases.push(Mat::from_fn(12, 12, |i, j| match (i / 2 == j / 2, i % 2, j % 2) {
            (true, 0, 1) => 3.0,
            (true, 1, 0) => -3.0,
            (true, _, _) => -0.1,
            _ => 0.0,
        }));
        cases.push(Mat::from_fn(9, 9, |i, j| if i > j + 1 || (i == 5 && j == 4) { 0.0 } else { (i + 2 * j) as f64 * 0.3 - 2.0 }));
        for a in cases {
            let n = a.nrows();
            let mine = eigenvalues(a.as_ref()).expect("converges");
            // faer's Schur form (the eigenvalues-only dense path is this routine itself)
            let (theirs, _) = crate::solver::dense::eigen(&a, true).unwrap();
            let d = distance(&mine, &theirs);
            assert!(d <= 1e-10 * a.norm_max() * n as f64, "n = {n}: {d}");
        }
    }

    /// Inverse iteration's vector of each eigenvalue of a Hessenberg matrix with complex pairs
    /// is an eigenvector: `‖(H − θI) y‖ ≤ 1e-12 ‖H‖` for the unit y.
    #[test]
    fn null_vectors_are_eigenvectors() {
        let n = 30;
        let a =
            Mat::<f64>::from_fn(n, n, |i, j| if i > j + 1 { 0.0 } else { ((i * 31 + j * 17) % 11) as f64 / 5.0 - 1.0 + if i == j + 1 { 2.0 } else { 0.0 } });
        let theta = eigenvalues(a.as_ref()).unwrap();
        assert!(theta.iter().any(|t| t.im != 0.0));
        let ac = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a[(i, j)], 0.0));
        for t in theta {
            let y = null_vector(a.as_ref(), t);
            let r = &ac * &y - &y * faer::Scale(t);
            assert!(r.norm_l2() <= 1e-12 * a.norm_max() * n as f64, "θ = {t}: residual {}", r.norm_l2());
        }
    }
}
