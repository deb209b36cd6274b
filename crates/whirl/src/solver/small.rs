//! A small dense linear solve in place, without allocation: Gaussian elimination with partial
//! pivoting (Golub & Van Loan, *Matrix Computations*, 4th ed., §3.4). For systems of a few to a
//! few dozen unknowns solved many times — the capacitance matrix `I + B Uᵀ S` of the friction
//! joints in every Newton iteration of a time step ([`crate::analysis::simulate`]) — where a
//! general LU's set-up and allocations cost more than its arithmetic.

/// Solve `A x = b` in place: `a` the `n × n` matrix by columns (overwritten by its LU factors),
/// `b` overwritten by x. False when a pivot is zero or not finite (A singular to working
/// precision), with `a` and `b` then meaningless.
pub fn solve_in_place(a: &mut [f64], b: &mut [f64]) -> bool {
    let n = b.len();
    debug_assert_eq!(a.len(), n * n);
    for j in 0..n {
        let p = (j..n).max_by(|&x, &y| a[x + n * j].abs().total_cmp(&a[y + n * j].abs())).unwrap_or(j);
        let d = a[p + n * j];
        if !(d != 0.0 && d.is_finite()) {
            return false;
        }
        if p != j {
            for c in j..n {
                a.swap(p + n * c, j + n * c);
            }
            b.swap(p, j);
        }
        // the multipliers into column j below the diagonal, then each later column updated
        // down its contiguous part (right-looking, column by column)
        let (head, tail) = a.split_at_mut(n * (j + 1));
        let l = &mut head[n * j + j + 1..];
        for x in l.iter_mut() {
            *x /= d;
        }
        let bj = b[j];
        for (bi, li) in b[j + 1..].iter_mut().zip(l.iter()) {
            *bi -= li * bj;
        }
        for col in tail.chunks_exact_mut(n) {
            let u = col[j];
            if u != 0.0 {
                for (x, li) in col[j + 1..].iter_mut().zip(l.iter()) {
                    *x -= li * u;
                }
            }
        }
    }
    // back substitution by columns: x_j = b_j / u_jj, then b_i −= u_ij x_j above
    for j in (0..n).rev() {
        let col = &a[n * j..n * j + j + 1];
        b[j] /= col[j];
        let xj = b[j];
        for (bi, u) in b[..j].iter_mut().zip(col) {
            *bi -= u * xj;
        }
    }
    b.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::prelude::*;

    /// A nonsymmetric 7 × 7 system that needs interchanges (a zero leading entry): the solution
    /// equals faer's partial-pivoting LU's to 1e-13 of its size; a singular one is refused.
    #[test]
    fn solves_like_a_general_lu_and_refuses_a_singular_matrix() {
        let n = 7;
        let entry = |i: usize, j: usize| if (i, j) == (0, 0) { 0.0 } else { ((3 * i + 5 * j) as f64 * 0.7).sin() + if i == j { 0.5 } else { 0.0 } };
        let mut a: Vec<f64> = (0..n * n).map(|k| entry(k % n, k / n)).collect();
        let mut b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let want = Mat::<f64>::from_fn(n, n, entry).partial_piv_lu().solve(Mat::<f64>::from_fn(n, 1, |i, _| b[i]));
        assert!(solve_in_place(&mut a, &mut b));
        let size = (0..n).map(|i| want[(i, 0)].abs()).fold(0.0, f64::max);
        for i in 0..n {
            assert!((b[i] - want[(i, 0)]).abs() <= 1e-13 * size, "x[{i}] = {} against {}", b[i], want[(i, 0)]);
        }
        // two equal columns
        let mut a: Vec<f64> = (0..9).map(|k| [1.0, 2.0, 3.0][k % 3] * if k / 3 == 2 { 1.0 } else { [1.0, 4.0][k / 3 % 2] }).collect();
        a[3..6].copy_from_slice(&[1.0, 2.0, 3.0]);
        assert!(!solve_in_place(&mut a, &mut [1.0, 1.0, 1.0]));
    }
}
