//! The matrix exponential `e^{A t}` by scaling and squaring (Moler & Van Loan, *Nineteen dubious
//! ways to compute the exponential of a matrix, twenty-five years later*, SIAM Review 45, 2003,
//! method 3): with `2^s ≥ 2 ‖A t‖₁` the Taylor polynomial of degree 16 of `e^{B}`,
//! `B = A t / 2^s` (so `‖B‖₁ ≤ 1/2`, truncation below `0.5¹⁷/17! ≈ 2e-20` relative), evaluated
//! by Horner's rule and squared s times. The kernel of the exact time step of a linear model
//! (`analysis::simulate`), where A is the state matrix and t the sample interval.

use faer::Mat;

/// `e^{A t}` (module docs).
pub fn expm(a: &Mat<f64>, t: f64) -> Mat<f64> {
    let n = a.nrows();
    let norm = (0..n).map(|j| (0..n).map(|i| a[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max) * t.abs();
    let s = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let b = a * faer::Scale(t / 2f64.powi(s));
    let identity = Mat::<f64>::identity(n, n);
    let mut e = identity.clone();
    for k in (1..=16).rev() {
        e = &identity + (&b * &e) * faer::Scale(1.0 / f64::from(k));
    }
    for _ in 0..s {
        e = &e * &e;
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotation generator: `e^{[[0, ω], [−ω, 0]] t}` is the rotation by ωt, to round-off,
    /// for an angle small and one of many turns (many squarings).
    #[test]
    fn the_exponential_of_a_rotation_generator_is_the_rotation() {
        for (w, t) in [(3.0, 0.1), (2.0 * std::f64::consts::PI * 1e4, 1e-3)] {
            let a = Mat::<f64>::from_fn(2, 2, |i, j| [[0.0, w], [-w, 0.0]][i][j]);
            let e = expm(&a, t);
            let (s, c) = (w * t).sin_cos();
            let want = [[c, s], [-s, c]];
            for i in 0..2 {
                for j in 0..2 {
                    assert!((e[(i, j)] - want[i][j]).abs() < 1e-10, "{w} {t}: {} vs {}", e[(i, j)], want[i][j]);
                }
            }
        }
    }

    /// A damped oscillator's exponential against its closed form
    /// `e^{At} = e^{−ζωt} [cos ω_d t I + sin ω_d t (A + ζω I)/ω_d]`.
    #[test]
    fn the_exponential_of_a_damped_oscillator_matches_its_closed_form() {
        let (w, z, t) = (50.0, 0.05, 0.37);
        let a = Mat::<f64>::from_fn(2, 2, |i, j| [[0.0, 1.0], [-w * w, -2.0 * z * w]][i][j]);
        let wd = w * (1.0 - z * z).sqrt();
        let e = expm(&a, t);
        let decay = (-z * w * t).exp();
        for i in 0..2 {
            for j in 0..2 {
                let id = if i == j { 1.0 } else { 0.0 };
                let want = decay * ((wd * t).cos() * id + (wd * t).sin() * (a[(i, j)] + z * w * id) / wd);
                assert!((e[(i, j)] - want).abs() < 1e-12 * (1.0 + want.abs()) * w, "({i}, {j}): {} vs {want}", e[(i, j)]);
            }
        }
    }
}
