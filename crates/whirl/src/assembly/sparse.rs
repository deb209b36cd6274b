//! Sparse storage of the assembled matrices: one compressed-column pattern, fixed when the
//! [`super::System`] is built, that every matrix of the model (M, C, K and their constant and
//! per-speed parts) shares, so that adding two of them is a loop over values and the symbolic
//! factorization of `K + σC + σ²M` is done once per model.
//!
//! The pattern holds, through the tie reduction, the full 8×8 block of every element's two
//! nodes, the 4×4 block of every disk and support mass, the four 4×4 blocks of every connection
//! (whatever its coefficients at a given speed, so that a speed table that passes through zero
//! keeps its place) and the whole diagonal. A rotor's matrices have about 24 entries a row, so
//! a 5000-coordinate model's M, C and K take about 3 MB together instead of 600 MB dense.

use std::sync::{Arc, OnceLock};

use faer::Mat;
use faer::sparse::linalg::solvers::SymbolicLu;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};

/// A square compressed-column sparsity pattern with sorted row indices.
#[derive(Debug)]
pub struct Pattern {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// the symbolic LU analysis (fill-reducing ordering) of the pattern, made when first asked
    /// for and shared by every matrix over it, at every speed
    symbolic_lu: OnceLock<Option<SymbolicLu<usize>>>,
}

impl Pattern {
    /// The pattern of `entries` (row, column) and of the whole diagonal of an `n × n` matrix.
    pub fn new(n: usize, mut entries: Vec<(usize, usize)>) -> Pattern {
        entries.extend((0..n).map(|i| (i, i)));
        entries.sort_unstable_by_key(|&(i, j)| (j, i));
        entries.dedup();
        let mut col_ptr = vec![0; n + 1];
        for &(_, j) in &entries {
            col_ptr[j + 1] += 1;
        }
        for j in 0..n {
            col_ptr[j + 1] += col_ptr[j];
        }
        Pattern { n, col_ptr, row_idx: entries.into_iter().map(|(i, _)| i).collect(), symbolic_lu: OnceLock::new() }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Position of entry (i, j) in the value array, if it is in the pattern.
    pub fn find(&self, i: usize, j: usize) -> Option<usize> {
        let (a, b) = (self.col_ptr[j], self.col_ptr[j + 1]);
        self.row_idx[a..b].binary_search(&i).ok().map(|k| a + k)
    }

    /// The pattern as faer's symbolic matrix.
    pub fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.col_ptr, None, &self.row_idx)
    }

    /// The symbolic LU analysis of the pattern (computed once), `None` if faer refuses it.
    pub fn symbolic_lu(&self) -> Option<SymbolicLu<usize>> {
        self.symbolic_lu.get_or_init(|| SymbolicLu::try_new(self.symbolic()).ok()).clone()
    }

    /// The compressed columns: column j's entries are `col_ptr[j]..col_ptr[j + 1]` of the
    /// values, in the rows `row_idx` of those positions.
    pub fn columns(&self) -> (&[usize], &[usize]) {
        (&self.col_ptr, &self.row_idx)
    }

    /// (row, column) of every stored position, in value order.
    fn positions(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.n).flat_map(move |j| (self.col_ptr[j]..self.col_ptr[j + 1]).map(move |k| (self.row_idx[k], j)))
    }
}

/// A matrix over a shared [`Pattern`].
#[derive(Clone, Debug)]
pub struct SparseMatrix {
    pattern: Arc<Pattern>,
    values: Vec<f64>,
}

impl SparseMatrix {
    /// The zero matrix over `pattern`.
    pub fn zeros(pattern: &Arc<Pattern>) -> SparseMatrix {
        SparseMatrix { pattern: pattern.clone(), values: vec![0.0; pattern.nnz()] }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.pattern.n
    }

    /// Entry (i, j); zero outside the pattern.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.pattern.find(i, j).map_or(0.0, |k| self.values[k])
    }

    /// `self += a · x` (same pattern).
    pub fn axpy(&mut self, a: f64, x: &SparseMatrix) {
        debug_assert!(Arc::ptr_eq(&self.pattern, &x.pattern));
        for (v, &w) in self.values.iter_mut().zip(&x.values) {
            *v += a * w;
        }
    }

    /// Whether every stored value is zero.
    pub fn is_zero(&self) -> bool {
        self.values.iter().all(|&v| v == 0.0)
    }

    /// For each index i, whether row or column i has a nonzero entry.
    pub fn nonzero_lines(&self) -> Vec<bool> {
        let mut out = vec![false; self.n()];
        for (r, c, v) in self.entries() {
            if v != 0.0 {
                out[r] = true;
                out[c] = true;
            }
        }
        out
    }

    /// The nonzero-or-stored entries (row, column, value).
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        self.pattern.positions().zip(&self.values).map(|((i, j), &v)| (i, j, v))
    }

    /// The dense matrix.
    pub fn to_dense(&self) -> Mat<f64> {
        let mut d = Mat::zeros(self.n(), self.n());
        for (i, j, v) in self.entries() {
            d[(i, j)] = v;
        }
        d
    }

    /// `y += a · A x`.
    pub fn mul_add(&self, a: f64, x: &[f64], y: &mut [f64]) {
        let p = &self.pattern;
        for (j, &xj) in x.iter().enumerate() {
            if xj == 0.0 {
                continue;
            }
            for k in p.col_ptr[j]..p.col_ptr[j + 1] {
                y[p.row_idx[k]] += a * self.values[k] * xj;
            }
        }
    }

    /// `y += Σ_k a_k X_k x_k` over three matrices of one pattern in one pass over it (the
    /// balance `a M q̈ + b C q̇ + c K q` of a time step).
    pub fn mul_add_three(terms: [(f64, &SparseMatrix, &[f64]); 3], y: &mut [f64]) {
        let [(a0, m0, x0), (a1, m1, x1), (a2, m2, x2)] = terms;
        let p = &m0.pattern;
        assert!(Arc::ptr_eq(p, &m1.pattern) && Arc::ptr_eq(p, &m2.pattern), "matrices of one pattern");
        let (v0, v1, v2) = (&m0.values[..], &m1.values[..], &m2.values[..]);
        for j in 0..p.n {
            let (b0, b1, b2) = (a0 * x0[j], a1 * x1[j], a2 * x2[j]);
            let range = p.col_ptr[j]..p.col_ptr[j + 1];
            for ((&i, (&e0, &e1)), &e2) in p.row_idx[range.clone()].iter().zip(v0[range.clone()].iter().zip(&v1[range.clone()])).zip(&v2[range]) {
                y[i] += e0 * b0 + e1 * b1 + e2 * b2;
            }
        }
    }

    /// The matrix as faer's sparse view (for its sparse factorizations).
    pub fn as_faer(&self) -> SparseColMatRef<'_, usize, f64> {
        SparseColMatRef::new(self.pattern.symbolic(), &self.values)
    }

    /// The shared pattern.
    pub fn pattern(&self) -> &Arc<Pattern> {
        &self.pattern
    }

    /// The values, in the pattern's order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// `Σ_k a_k X_k` over matrices of one pattern (the shifted matrix `K + σC + σ²M`).
    pub fn combination(terms: &[(f64, &SparseMatrix)]) -> SparseMatrix {
        let mut out = SparseMatrix::zeros(&terms[0].1.pattern);
        for (a, x) in terms {
            out.axpy(*a, x);
        }
        out
    }
}

/// Something a matrix block can be added into: a dense matrix (tangents of the time
/// integration), a [`SparseMatrix`], or a list of positions (to build the [`Pattern`]).
pub trait Accumulate {
    /// `self[i, j] += v`
    fn accumulate(&mut self, i: usize, j: usize, v: f64);
}

impl Accumulate for Mat<f64> {
    fn accumulate(&mut self, i: usize, j: usize, v: f64) {
        self[(i, j)] += v;
    }
}

impl Accumulate for SparseMatrix {
    fn accumulate(&mut self, i: usize, j: usize, v: f64) {
        let k = self.pattern.find(i, j).unwrap_or_else(|| panic!("entry ({i}, {j}) is outside the assembled pattern (a bug in whirl's assembly)"));
        self.values[k] += v;
    }
}

impl Accumulate for Vec<(usize, usize)> {
    fn accumulate(&mut self, i: usize, j: usize, _v: f64) {
        self.push((i, j));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_find_and_dense_round_trip() {
        let p = Arc::new(Pattern::new(4, vec![(0, 3), (2, 1), (0, 3), (3, 0)]));
        assert_eq!(p.nnz(), 4 + 3);
        let mut a = SparseMatrix::zeros(&p);
        a.accumulate(0, 3, 2.0);
        a.accumulate(3, 0, -1.0);
        a.accumulate(2, 2, 5.0);
        a.accumulate(0, 3, 1.0);
        assert_eq!(a.get(0, 3), 3.0);
        assert_eq!(a.get(1, 3), 0.0);
        let d = a.to_dense();
        assert_eq!(d[(3, 0)], -1.0);
        assert_eq!(d[(2, 2)], 5.0);
        let x = [1.0, 2.0, 3.0, 4.0];
        let mut y = [0.0; 4];
        a.mul_add(1.0, &x, &mut y);
        let yd = &d * Mat::from_fn(4, 1, |i, _| x[i]);
        for i in 0..4 {
            assert_eq!(y[i], yd[(i, 0)]);
        }
    }
}
