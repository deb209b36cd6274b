//! The damped eigenproblem `(λ² M + λ C + K) q = 0`: its first-order form with massless
//! coordinates condensed exactly ([`state`]), the dense solver for every eigenpair ([`solve`])
//! and the sparse shift-invert solver for the lowest ones ([`solve_lowest`], [`sparse`]).
//! This is the one place the analyses reach the eigen-solve.
//!
//! The dense solver is the reference: the sparse one agrees with it to 1e-8 on the lowest modes
//! of every shipped example (`tests/sparse.rs`) and takes over when only the lowest modes are
//! needed (Campbell diagrams, `modes --count`) on models of more than 80 coordinates.

pub mod band;
pub mod dense;
pub mod expm;
pub mod follow;
pub mod hqr;
pub mod params;
pub mod small;
pub mod sparse;
pub mod state;

use faer::prelude::*;

use crate::assembly::{Matrices, SparseMatrices};
pub use params::SolverParams;
pub use state::{StateForm, condense, state_form};

/// Whether the processor has AVX2 and FMA (checked once at run time, as faer's kernels do):
/// then the band LU ([`band`]) and the QR iteration ([`hqr`]) run compiled for them — the same
/// arithmetic, vectorized wider.
#[cfg(target_arch = "x86_64")]
fn avx2_fma() -> bool {
    static YES: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *YES.get_or_init(|| std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"))
}

/// The cores the sweeps and solvers share, read once per process: the standard library's
/// `available_parallelism` reads the cgroup quota files at every call, a visible cost in a
/// threshold search, which asks once per followed speed.
pub fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1))
}

/// One eigenpair in reduced coordinates.
#[derive(Clone, Debug)]
pub struct Eigenpair {
    /// the eigenvalue λ = σ + iω_d, rad/s
    pub lambda: c64,
    /// eigenvector over the reduced coordinates (real and imaginary parts), if computed
    pub re: Vec<f64>,
    /// imaginary part of the eigenvector
    pub im: Vec<f64>,
}

impl Eigenpair {
    /// The eigenvector as complex numbers (empty if not computed).
    pub fn vector(&self) -> Vec<c64> {
        self.re.iter().zip(&self.im).map(|(&a, &b)| c64::new(a, b)).collect()
    }
}

/// All finite eigenvalues of the pencil with `Im λ ≥ 0` (one of each conjugate pair).
#[derive(Clone, Debug)]
pub struct Eigensolution {
    /// the eigenpairs
    pub pairs: Vec<Eigenpair>,
    /// size of the state-space problem solved
    pub state_size: usize,
    /// `‖A‖∞` of the state matrix ([`StateForm::norm`])
    pub scale: f64,
}

/// Solve the eigenproblem. With `vectors = false` only eigenvalues are computed (cheaper).
/// Every eigenvalue of a model of more than [`SolverParams::max_dense_coordinates`] coordinates is refused (the
/// memory it would take is named).
pub fn solve(mats: &Matrices, vectors: bool) -> crate::Result<Eigensolution> {
    check_dense(mats.m.nrows())?;
    solve_state(&state_form(mats)?, vectors)
}

/// Whether a model of `n` reduced coordinates is small enough for the dense solver.
pub fn check_dense(n: usize) -> crate::Result<()> {
    let max = SolverParams::DEFAULT.max_dense_coordinates;
    if n > max {
        return Err(crate::Error::InvalidModel {
            item: "model".into(),
            problem: format!(
                "it has {n} degrees of freedom after ties; every eigenvalue (the dense solver, used by this analysis) is available up to \
                 {max} (its state matrix alone would need {:.1} GB); the lowest modes of any size come from the sparse solver \
                 (`whirl campbell`, `whirl modes --count`), except for a model with whirl-dependent terms (a loss factor, a hysteretic \
                 interface, a whirl table), whose modes are iterated with dense solves",
                (2.0 * n as f64).powi(2) * 8.0 * 6.0 / 1e9
            ),
        });
    }
    Ok(())
}

/// The full dense eigen-solve of a built state form.
fn solve_state(sf: &StateForm, vectors: bool) -> crate::Result<Eigensolution> {
    let ns = sf.a.nrows();
    let (lambda, vecs) = dense::eigen(&sf.a, vectors)?;
    let mut pairs = Vec::new();
    for (kk, &l) in lambda.iter().enumerate() {
        if l.im < 0.0 {
            continue;
        }
        let (re, im) = match &vecs {
            Some(u) => sf.coordinates(|r| (u[(r, kk)].re, u[(r, kk)].im)),
            None => (Vec::new(), Vec::new()),
        };
        pairs.push(Eigenpair { lambda: l, re, im });
    }
    Ok(Eigensolution { pairs, state_size: ns, scale: sf.norm() })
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

/// The `k` eigenpairs (Im λ ≥ 0) of smallest |λ|, by the sparse shift-invert solver
/// ([`sparse`]), whose converged count and residuals are checked: when they fail, or the model
/// is small (80 coordinates or fewer), the dense solver gives every pair instead. Returns more
/// than `k` pairs when they come at no extra cost. The `scale` of a sparse solve is the largest
/// |λ| it found (the round-off of shift-invert is relative to the eigenvalues it computes, not
/// to the whole state matrix).
pub fn solve_lowest(mats: &SparseMatrices, k: usize) -> crate::Result<Eigensolution> {
    let n = mats.k.n();
    // k pairs are 2k eigenvalues; a few more cover real (overdamped) roots among them
    let count = 2 * k + 4;
    if n <= SolverParams::DEFAULT.dense_up_to || count >= n {
        return solve(&mats.to_dense(), true);
    }
    let Some((lambda, q)) = sparse::lowest(mats, k) else {
        if n <= SolverParams::DEFAULT.max_dense_coordinates {
            return solve(&mats.to_dense(), true);
        }
        return Err(crate::Error::EigenSolver {
            speed_rpm: None,
            detail: format!("the sparse partial eigen-solve of {} states did not converge to {count} verified eigenvalues", 2 * n),
        });
    };
    let pairs: Vec<Eigenpair> = lambda
        .iter()
        .enumerate()
        .filter(|(_, l)| l.im >= 0.0)
        .map(|(c, &l)| Eigenpair { lambda: l, re: (0..n).map(|i| q[(i, c)].re).collect(), im: (0..n).map(|i| q[(i, c)].im).collect() })
        .collect();
    let scale = lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
    Ok(Eigensolution { pairs, state_size: 2 * n, scale })
}

/// The one eigenpair of a known eigenvalue λ (Im λ ≥ 0, from a dense solve of the same
/// pencil whose `scale` it keeps): its vector by inverse iteration on the sparse matrices
/// ([`sparse::eigenvector`]), `None` when that fails its residual check.
pub fn solve_pair(mats: &SparseMatrices, lambda: c64, scale: f64) -> Option<Eigensolution> {
    let q = sparse::eigenvector(mats, lambda)?;
    let pair = Eigenpair { lambda, re: q.iter().map(|z| z.re).collect(), im: q.iter().map(|z| z.im).collect() };
    Some(Eigensolution { pairs: vec![pair], state_size: 2 * mats.k.n(), scale })
}

#[cfg(test)]
mod sparse_tests {
    use super::*;

    /// A chain of 120 masses and springs with damping and a skew (circulatory) coupling between
    /// neighbours: the sparse solver's lowest pairs equal the dense solver's.
    #[test]
    fn shift_invert_matches_the_dense_solver() {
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
        let sparse = crate::assembly::SparseMatrices::from_dense(&m, &c, &k);
        let mats = Matrices { m, c, k };
        let full = solve(&mats, true).unwrap();
        let part = solve_lowest(&sparse, 12).unwrap();
        let mut f: Vec<c64> = full.pairs.iter().map(|p| p.lambda).collect();
        f.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        let mut p: Vec<c64> = part.pairs.iter().map(|p| p.lambda).collect();
        p.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        assert!(p.len() >= 12);
        for i in 0..12 {
            assert!((f[i] - p[i]).norm() < 1e-9 * f[i].norm(), "{i}: {:?} vs {:?}", f[i], p[i]);
        }
        // the vector of a known eigenvalue by inverse iteration (solve_pair) is the dense
        // solver's, to a MAC of 1 − 1e-10, for a low, a middle and the highest pair
        let mut by_size: Vec<&Eigenpair> = full.pairs.iter().collect();
        by_size.sort_by(|a, b| a.lambda.norm().total_cmp(&b.lambda.norm()));
        for pick in [0, by_size.len() / 2, by_size.len() - 1] {
            let d = by_size[pick];
            let s = solve_pair(&sparse, d.lambda, full.scale).unwrap();
            let q = &s.pairs[0];
            let shape = |p: &Eigenpair| p.re.iter().zip(&p.im).map(|(&r, &i)| [r, i]).collect::<Vec<_>>();
            let mac = crate::analysis::modes::mac(&shape(d), &shape(q));
            assert!(mac > 1.0 - 1e-10, "pair {pick} (λ = {}): MAC {mac}", d.lambda);
        }
    }
}
