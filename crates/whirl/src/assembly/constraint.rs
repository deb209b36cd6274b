//! The load-time check that nothing floats: a rigid-body mode left unconstrained.

use faer::Conj;
use faer::Mat;
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::Lu;

use super::{Accumulate, AssemblyOptions, SparseMatrix, System};

/// A rigid-body (zero-stiffness) mode found by [`unconstrained_mode`].
#[derive(Clone, Debug)]
pub struct RigidMode {
    /// station (or, for a sub-element node, the nearest station) that moves most
    pub station: usize,
    /// shaft index
    pub shaft: usize,
    /// "x", "y", "θx" or "θy"
    pub direction: &'static str,
}

/// Up to this many coordinates a rigid-body mode the sparse rule finds (or a stiffness it cannot
/// factor) is counted again by a dense SVD, the reference; a model without one, the common
/// case, never forms a dense matrix (the SVD of a 108-coordinate rotor took 3 ms of a 4 ms load).
const DENSE_LIMIT: usize = 400;

/// How many rigid-body modes the Jacobi-scaled stiffness has, and the coordinate that moves most
/// in one of them (see [`rigid_body_count`]).
fn nullity(sys: &System) -> (usize, Option<usize>) {
    let k = sys.sparse_at(0.0, AssemblyOptions { undamped: true, amplitude: None }).k;
    let n = sys.n;
    let loose: Vec<usize> = (0..n).filter(|&i| !(k.get(i, i) > 0.0)).collect();
    if !loose.is_empty() {
        return (loose.len(), Some(loose[0]));
    }
    let d: Vec<f64> = (0..n).map(|i| 1.0 / k.get(i, i).sqrt()).collect();
    let mut ks = SparseMatrix::zeros(k.pattern());
    for (i, j, v) in k.entries() {
        if v != 0.0 {
            ks.accumulate(i, j, d[i] * v * d[j]);
        }
    }
    // the sparse rule first (no dense matrix); a model it finds a rigid-body mode in, or cannot
    // factor, of at most DENSE_LIMIT coordinates gets the exact count and vector of the SVD
    let (count, v) = match sparse_nullity(&ks) {
        Some((0, v)) => (0, v),
        _ if n <= DENSE_LIMIT => dense_nullity(&ks),
        found => found.unwrap_or((0, None)),
    };
    let moves = v.and_then(|v| (0..n).max_by(|&a, &b| (v[a] * d[a]).abs().total_cmp(&(v[b] * d[b]).abs())));
    (count, moves)
}

/// Singular values of the dense `ks` below 1e-12 of the largest, and the right singular vector
/// of the smallest when there is one.
fn dense_nullity(ks: &SparseMatrix) -> (usize, Option<Vec<f64>>) {
    let n = ks.n();
    let Ok(svd) = ks.to_dense().svd() else { return (0, None) };
    let s = svd.S();
    let smax = s[0];
    let count = (0..n).filter(|&i| !(s[i] > 1e-12 * smax)).count();
    (count, (count > 0).then(|| (0..n).map(|i| svd.V()[(i, n - 1)]).collect()))
}

/// The rule of [`dense_nullity`] without a dense matrix: σ_max by power iteration on `KᵀK`, the
/// smallest singular values by block inverse iteration on `(KᵀK + δ)⁻¹` (one sparse LU of
/// `K + δI`, δ = 1e-14 σ_max, far below the 1e-12 threshold) with twelve vectors and a
/// Rayleigh–Ritz step: `K V` of the converged block has the smallest singular values of K
/// (bounds from above: a count of 0 means every singular value of K is above the threshold,
/// up to the power iteration's estimate of σ_max). `None` when the shifted matrix cannot be
/// factored.
fn sparse_nullity(ks: &SparseMatrix) -> Option<(usize, Option<Vec<f64>>)> {
    let n = ks.n();
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + ((i * 7919) % 13) as f64 * 0.05).collect();
    let mut smax = 0.0;
    for _ in 0..30 {
        let mut y = vec![0.0; n];
        ks.mul_add(1.0, &x, &mut y);
        let mut z = vec![0.0; n];
        // Kᵀ y: the transpose product over the stored entries
        for (i, j, v) in ks.entries() {
            z[j] += v * y[i];
        }
        let nz = z.iter().map(|v| v * v).sum::<f64>().sqrt();
        let nx = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        smax = (nz / nx).sqrt();
        x = z.iter().map(|v| v / nz).collect();
    }
    let mut shifted = ks.clone();
    for i in 0..n {
        shifted.accumulate(i, i, 1e-14 * smax);
    }
    let Some(Ok(lu)) = shifted.pattern().symbolic_lu().map(|s| Lu::try_new_with_symbolic(s, shifted.as_faer())) else {
        return None;
    };
    let p = n.min(12);
    let mut v = Mat::<f64>::from_fn(n, p, |i, j| (((i + 1) * (j + 3) * 2654435761usize) % 1000) as f64 / 1000.0 - 0.5);
    for _ in 0..5 {
        lu.solve_transpose_in_place_with_conj(Conj::No, v.as_mut());
        lu.solve_in_place_with_conj(Conj::No, v.as_mut());
        orthonormalize(&mut v);
        if !(0..n).all(|i| (0..p).all(|j| v[(i, j)].is_finite())) {
            return None;
        }
    }
    // Rayleigh–Ritz: the singular values of K V (n × p)
    let mut kv = Mat::<f64>::zeros(n, p);
    for j in 0..p {
        let col: Vec<f64> = (0..n).map(|i| v[(i, j)]).collect();
        let mut y = vec![0.0; n];
        ks.mul_add(1.0, &col, &mut y);
        for i in 0..n {
            kv[(i, j)] = y[i];
        }
    }
    // K V = Q R with Q orthonormal: K V and the small R have the same singular values and right
    // singular vectors
    let r = orthonormalize(&mut kv);
    let Ok(svd) = r.svd() else { return None };
    let s = svd.S();
    let count = (0..p).filter(|&i| !(s[i] > 1e-12 * smax)).count();
    // the right singular vector of the smallest, back in the coordinates: V w
    let w = svd.V().col(p - 1).to_owned();
    let vec = (count > 0).then(|| (0..n).map(|i| (0..p).map(|j| v[(i, j)] * w[j]).sum()).collect());
    Some((count, vec))
}

/// Modified Gram–Schmidt, twice, on the columns of `a` in place (a zero column stays zero):
/// `a = Q R` with the returned R. For the few columns of [`sparse_nullity`] (faer's blocked QR
/// would start its large-matrix kernel, whose first call reads the CPU's cache sizes: a
/// millisecond of every load).
fn orthonormalize(a: &mut Mat<f64>) -> Mat<f64> {
    let (n, p) = (a.nrows(), a.ncols());
    let mut r = Mat::<f64>::zeros(p, p);
    for j in 0..p {
        for _ in 0..2 {
            for i in 0..j {
                let d: f64 = (0..n).map(|k| a[(k, i)] * a[(k, j)]).sum();
                r[(i, j)] += d;
                for k in 0..n {
                    a[(k, j)] -= d * a[(k, i)];
                }
            }
        }
        let nrm = (0..n).map(|k| a[(k, j)] * a[(k, j)]).sum::<f64>().sqrt();
        r[(j, j)] = nrm;
        if nrm > 0.0 {
            for k in 0..n {
                a[(k, j)] /= nrm;
            }
        }
    }
    r
}

/// The one rigid-body rule, for the load-time check and the analyses alike: the stiffness at
/// 0 rpm (tables held at their first value) has a rigid-body mode for each singular value of
/// the Jacobi-scaled `D K D`, `D = diag(K)^(−1/2)`, below 1e-12 of the largest (and for each
/// coordinate without any stiffness). Returns how many there are.
pub fn rigid_body_count(sys: &System) -> usize {
    nullity(sys).0
}

/// Whether the model has a rigid-body mode by the rule of [`rigid_body_count`], and which
/// coordinate moves most in it.
pub fn unconstrained_mode(sys: &System) -> Option<RigidMode> {
    let (count, moves) = nullity(sys);
    if count == 0 {
        return None;
    }
    let i = moves?;
    let model = sys.model();
    let name = |comp: usize| ["x", "y", "θy", "θx"][comp];
    let (node, comp) = sys.reduction.labels[i];
    let st = model.nodes[node].station.unwrap_or_else(|| {
        // nearest station on the same shaft
        (1..=model.n_stations())
            .filter(|&s| model.shaft_of_station(s) == model.nodes[node].shaft)
            .min_by(|&a, &b| (model.station_z(a) - model.nodes[node].z).abs().total_cmp(&(model.station_z(b) - model.nodes[node].z).abs()))
            .unwrap_or(1)
    });
    Some(RigidMode { station: st, shaft: model.nodes[node].shaft, direction: name(comp) })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sparse rule counts what the dense SVD counts: a chain of springs held at one end has
    /// none, the same chain free has one (and a free pair of chains two).
    #[test]
    fn sparse_nullity_matches_the_dense_svd() {
        for (n, grounds) in [(500usize, vec![0usize]), (500, vec![]), (501, vec![250]), (9, vec![4]), (9, vec![]), (28, vec![3]), (28, vec![]), (29, vec![0])] {
            let mut k = Mat::<f64>::zeros(n, n);
            for i in 0..n - 1 {
                // two chains when n is odd: no spring across the middle
                if n % 2 == 1 && i == n / 2 {
                    continue;
                }
                let s = 1.0 + (i % 5) as f64;
                k[(i, i)] += s;
                k[(i + 1, i + 1)] += s;
                k[(i, i + 1)] -= s;
                k[(i + 1, i)] -= s;
            }
            for &g in &grounds {
                k[(g, g)] += 3.0;
            }
            let z = Mat::<f64>::zeros(n, n);
            let ks = crate::assembly::SparseMatrices::from_dense(&z, &z, &k).k;
            let (dc, _) = dense_nullity(&ks);
            let (sc, v) = sparse_nullity(&ks).unwrap();
            assert_eq!(dc, sc, "n = {n}, grounds {grounds:?}");
            assert_eq!(v.is_some(), sc > 0);
        }
    }
}
