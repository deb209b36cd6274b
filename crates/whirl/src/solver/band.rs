//! A band LU of `T(s) = s²M + sC + K` over the model's sparse pattern, complex or real: the
//! kernel of the mode following of [`super::follow`], which factors `T(σ)` once per followed
//! mode and speed at a complex σ, and of the time steps of [`crate::analysis::simulate`], whose
//! matrix `aM + bC + cK` is real.
//!
//! A rotor's coordinates couple only to their neighbours along the shafts, so in a good order
//! its matrices are banded: a single shaft numbered node by node has lower and upper bandwidth
//! 7 (four coordinates a node, an element joining two nodes); a second shaft or a sleeve
//! numbered after the first is joined to it at stations far apart in the numbering, which the
//! reverse Cuthill–McKee order (George & Liu, *Computer Solution of Large Sparse Positive
//! Definite Systems*, 1981, §4.3) brings back into a narrow band. The ordering ([`Band::new`])
//! is made once per pattern; the order kept is the model's own or the reverse Cuthill–McKee one,
//! whichever has the narrower band.
//!
//! The factorization is Gaussian elimination with row interchanges inside the band, the
//! scheme of LAPACK's `zgbtrf` (Golub & Van Loan, *Matrix Computations*, 4th ed., §4.3.5), with
//! threshold pivoting as sparse LU codes have it (Duff, Erisman & Reid, *Direct Methods for
//! Sparse Matrices*, 1986, §7.8): the diagonal entry stays the pivot unless an entry below it is
//! more than ten times larger (`THRESHOLD` 0.1, so that a multiplier is at most 10 in modulus).
//! With lower bandwidth `kl` and upper `ku`, each interchange can widen the upper band up to
//! `kl + ku`; the last column each row can reach is kept, so that the rows no interchange has
//! touched are eliminated over their own width, and the cost lies between `n·kl·ku` and
//! `n·kl·(kl + ku)` multiply–adds — for a 108-coordinate rotor about 10⁴, against the
//! general sparse LU's symbolic bookkeeping. Threshold pivoting interchanges fewer rows than
//! partial pivoting, so less of the band widens and the factorization is cheaper; the followed
//! modes still reach the backward error of [`super::follow`], which is what judges the solves
//! (docs/theory.md §5.6). Rows are stored as bands of width `2 kl + ku + 1` starting `kl`
//! columns left of the diagonal; the multipliers of each step are kept apart, and a solve
//! replays the interchanges and eliminations in order.
//! The elimination and the substitution run compiled for AVX2 and FMA where the processor has
//! them (`avx2_fma`, a run-time check), plain otherwise. The complex inner loops take two
//! entries a step ([`Entry::axpy`], [`Entry::dot`]), which the compiler then keeps in 256-bit
//! registers; the entries stay interleaved (real, imaginary), which suits rows this short better
//! than separate real and imaginary arrays. The real ones run over four partial sums.

use faer::c64;
use std::ops::{Div, Mul, Sub, SubAssign};

#[cfg(target_arch = "x86_64")]
use super::avx2_fma;

use crate::assembly::Pattern;

/// The band order of a pattern and where each stored entry lands in the band storage.
#[derive(Debug)]
pub struct Band {
    n: usize,
    /// `order[i]`: position in the band order of the model's coordinate i
    order: Vec<usize>,
    kl: usize,
    ku: usize,
    /// for each stored entry of the pattern (in value order), its index in a row-band array
    slot: Vec<usize>,
    /// the last column of each row's entries in the band order
    reach: Vec<usize>,
}

/// A scalar of the band LU: complex (`T(s)` at a complex s) or real (a time step's matrix).
pub trait Entry: Copy + PartialEq + Mul<Output = Self> + Div<Output = Self> + Sub<Output = Self> + SubAssign + std::fmt::Debug {
    /// 0
    const ZERO: Self;
    /// 1
    const ONE: Self;
    /// `s² m + s c + k`
    fn combine(s: Self, m: f64, c: f64, k: f64) -> Self;
    /// `|x|²`
    fn norm_sqr(self) -> f64;
    /// whether every part is finite
    fn is_finite(self) -> bool;
    /// `x −= f y` over the length of `x` (y at least as long)
    fn axpy(x: &mut [Self], f: Self, y: &[Self]);
    /// `Σ a_i b_i` (no conjugate) over the length of `a` (b at least as long)
    fn dot(a: &[Self], b: &[Self]) -> Self;
}

impl Entry for c64 {
    const ZERO: c64 = c64::new(0.0, 0.0);
    const ONE: c64 = c64::new(1.0, 0.0);

    #[inline(always)]
    fn combine(s: c64, m: f64, c: f64, k: f64) -> c64 {
        let s2 = s * s;
        c64::new(s2.re * m + s.re * c + k, s2.im * m + s.im * c)
    }

    #[inline(always)]
    fn norm_sqr(self) -> f64 {
        c64::norm_sqr(&self)
    }

    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }

    /// Two entries a step, so that the 256-bit vector units take both at once (one at a time,
    /// the compiler keeps each complex product in a 128-bit register).
    #[inline(always)]
    fn axpy(x: &mut [c64], f: c64, y: &[c64]) {
        let (a, b) = (f.re, f.im);
        let y = &y[..x.len()];
        let mut xs = x.chunks_exact_mut(2);
        let mut ys = y.chunks_exact(2);
        for (x, y) in (&mut xs).zip(&mut ys) {
            let (y0, y1) = (y[0], y[1]);
            x[0] = c64::new(x[0].re - (a * y0.re - b * y0.im), x[0].im - (a * y0.im + b * y0.re));
            x[1] = c64::new(x[1].re - (a * y1.re - b * y1.im), x[1].im - (a * y1.im + b * y1.re));
        }
        for (x, &y) in xs.into_remainder().iter_mut().zip(ys.remainder()) {
            *x -= f * y;
        }
    }

    /// Two entries a step as in `axpy`, into two partial sums.
    #[inline(always)]
    fn dot(a: &[c64], b: &[c64]) -> c64 {
        let b = &b[..a.len()];
        let (mut s0, mut s1) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
        let mut av = a.chunks_exact(2);
        let mut bv = b.chunks_exact(2);
        for (a, b) in (&mut av).zip(&mut bv) {
            s0 = c64::new(s0.re + (a[0].re * b[0].re - a[0].im * b[0].im), s0.im + (a[0].re * b[0].im + a[0].im * b[0].re));
            s1 = c64::new(s1.re + (a[1].re * b[1].re - a[1].im * b[1].im), s1.im + (a[1].re * b[1].im + a[1].im * b[1].re));
        }
        for (&a, &b) in av.remainder().iter().zip(bv.remainder()) {
            s0 += a * b;
        }
        s0 + s1
    }
}

impl Entry for f64 {
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;

    #[inline(always)]
    fn combine(s: f64, m: f64, c: f64, k: f64) -> f64 {
        s * s * m + s * c + k
    }

    #[inline(always)]
    fn norm_sqr(self) -> f64 {
        self * self
    }

    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }

    #[inline(always)]
    fn axpy(x: &mut [f64], f: f64, y: &[f64]) {
        for (x, y) in x.iter_mut().zip(y) {
            *x -= f * y;
        }
    }

    /// Four partial sums (which the compiler vectorizes; one running sum it may not reorder).
    #[inline(always)]
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        let b = &b[..a.len()];
        let mut s = [0.0; 4];
        let (av, bv) = (a.chunks_exact(4), b.chunks_exact(4));
        let tail: f64 = av.remainder().iter().zip(bv.remainder()).map(|(a, b)| a * b).sum();
        for (a, b) in av.zip(bv) {
            for l in 0..4 {
                s[l] += a[l] * b[l];
            }
        }
        (s[0] + s[1]) + (s[2] + s[3]) + tail
    }
}

/// A factored `T(s)` ([`Band::factor`]).
#[derive(Debug)]
pub struct BandLu<'a, T: Entry = c64> {
    band: &'a Band,
    /// rows of U, each of width `w = 2 kl + ku + 1`, entry (i, j) at `i·w + j − i + kl`
    u: Vec<T>,
    /// the multipliers of step j, rows j + 1 … j + kl, at `j·kl + (i − j − 1)`
    l: Vec<T>,
    /// the row swapped with row j at step j
    pivot: Vec<usize>,
    /// the last column of each row of U that can be nonzero
    reach: Vec<usize>,
}

impl Band {
    /// The band order of `pattern` (module docs).
    pub fn new(pattern: &Pattern) -> Band {
        let n = pattern.n();
        let (col_ptr, row_idx) = pattern.columns();
        let identity: Vec<usize> = (0..n).collect();
        let rcm = reverse_cuthill_mckee(n, col_ptr, row_idx);
        let width = |order: &[usize]| bandwidths(order, col_ptr, row_idx);
        let (a, b) = (width(&identity), width(&rcm));
        // the cost of the factorization is n·kl·(kl + ku)
        let cost = |(kl, ku): (usize, usize)| kl * (kl + ku);
        let (order, (kl, ku)) = if cost(b) < cost(a) { (rcm, b) } else { (identity, a) };
        let w = 2 * kl + ku + 1;
        let entries: Vec<(usize, usize)> =
            (0..n).flat_map(|j| (col_ptr[j]..col_ptr[j + 1]).map(move |e| (row_idx[e], j))).map(|(i, j)| (order[i], order[j])).collect();
        let slot = entries.iter().map(|&(i, j)| i * w + j + kl - i).collect();
        let mut reach: Vec<usize> = (0..n).collect();
        for &(i, j) in &entries {
            reach[i] = reach[i].max(j);
        }
        Band { n, order, kl, ku, slot, reach }
    }

    /// The number of coordinates.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The complex multiply–adds of one factorization at most, `n·kl·(kl + ku)`.
    pub fn factor_cost(&self) -> usize {
        self.n * self.kl * (self.kl + self.ku)
    }

    /// Lower and upper bandwidth in the band order.
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// Factor `T(s) = s²M + sC + K` from the value arrays of M, C and K over the pattern;
    /// `None` when a pivot is exactly zero (T(s) singular) or not finite.
    /// (s complex for a complex factorization, real for a real one).
    pub fn factor<T: Entry>(&self, m: &[f64], c: &[f64], k: &[f64], s: T) -> Option<BandLu<'_, T>> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        if m.len() != self.slot.len() || c.len() != self.slot.len() || k.len() != self.slot.len() {
            return None;
        }
        let w = 2 * kl + ku + 1;
        let mut u = vec![T::ZERO; n * w];
        for (((&at, &m), &c), &k) in self.slot.iter().zip(m).zip(c).zip(k) {
            u[at] = T::combine(s, m, c, k);
        }
        let mut l = vec![T::ZERO; n * kl];
        let mut pivot = vec![0; n];
        let mut reach = self.reach.clone();
        if !eliminate_fast(&mut u, &mut l, &mut pivot, &mut reach, n, kl, ku) {
            return None;
        }
        Some(BandLu { band: self, u, l, pivot, reach })
    }
}

/// [`eliminate`] for AVX2 and FMA where [`avx2_fma`], plain otherwise.
fn eliminate_fast<T: Entry>(u: &mut [T], l: &mut [T], pivot: &mut [usize], reach: &mut [usize], n: usize, kl: usize, ku: usize) -> bool {
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // (an `unsafe fn`: a safe function with a target feature needs Rust 1.86, the crate
        // promises 1.85; the caller must have checked the features)
        #[target_feature(enable = "avx2,fma")]
        unsafe fn wide<T: Entry>(u: &mut [T], l: &mut [T], pivot: &mut [usize], reach: &mut [usize], n: usize, kl: usize, ku: usize) -> bool {
            eliminate(u, l, pivot, reach, n, kl, ku)
        }
        // SAFETY: the processor has AVX2 and FMA (`avx2_fma`), all `wide` requires beyond safe Rust
        return unsafe { wide(u, l, pivot, reach, n, kl, ku) };
    }
    eliminate(u, l, pivot, reach, n, kl, ku)
}

/// [`substitute`] for AVX2 and FMA where [`avx2_fma`], plain otherwise.
fn substitute_fast<T: Entry>(x: &mut [T], l: &[T], u: &[T], pivot: &[usize], reach: &[usize], kl: usize, ku: usize) {
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // (an `unsafe fn` for Rust 1.85, as in `eliminate_fast`)
        #[target_feature(enable = "avx2,fma")]
        unsafe fn wide<T: Entry>(x: &mut [T], l: &[T], u: &[T], pivot: &[usize], reach: &[usize], kl: usize, ku: usize) {
            substitute(x, l, u, pivot, reach, kl, ku)
        }
        // SAFETY: the processor has AVX2 and FMA (`avx2_fma`), all `wide` requires beyond safe Rust
        return unsafe { wide(x, l, u, pivot, reach, kl, ku) };
    }
    substitute(x, l, u, pivot, reach, kl, ku)
}

/// Gaussian elimination with threshold pivoting ([`THRESHOLD`]) of the row-band storage `u` of
/// [`BandLu`] in place, its multipliers into `l`, its interchanges into `pivot` and each row's
/// last reachable column into `reach` (module docs); false at a zero or non-finite pivot.
#[inline(always)]
fn eliminate<T: Entry>(u: &mut [T], l: &mut [T], pivot: &mut [usize], reach: &mut [usize], n: usize, kl: usize, ku: usize) -> bool {
    let w = 2 * kl + ku + 1;
    for j in 0..n {
        let last = (j + kl).min(n - 1);
        // column j of rows j … last sits at i·w + j − i + kl: a stride of w − 1
        let col = |i: usize| i * w + j + kl - i;
        // (a plain loop, which is compiled into the caller's AVX2 code where a fold is not)
        let (mut p, mut best) = (j, u[col(j)].norm_sqr());
        for i in j + 1..=last {
            let v = u[col(i)].norm_sqr();
            if v > best {
                (p, best) = (i, v);
            }
        }
        // threshold pivoting: the diagonal stays unless an entry below it is over 1/THRESHOLD
        // times larger
        if u[col(j)].norm_sqr() >= THRESHOLD * THRESHOLD * best {
            p = j;
        }
        pivot[j] = p;
        if p != j {
            // (both rows' entries, up to the farther reach)
            let len = reach[j].max(reach[p]) - j + 1;
            let (a, b) = (col(j), col(p));
            let (head, tail) = u.split_at_mut(b);
            head[a..a + len].swap_with_slice(&mut tail[..len]);
            reach.swap(j, p);
        }
        let right = reach[j];
        let len = right - j + 1;
        let d = u[col(j)];
        if !(d.norm_sqr() > 0.0 && d.is_finite()) {
            return false;
        }
        let inv = T::ONE / d;
        let (head, tail) = u.split_at_mut(col(j) + len);
        let pivot_row = &head[col(j) + 1..];
        for (t, f_out) in (j + 1..=last).zip(l[j * kl..].iter_mut()) {
            // row t −= f · row j over the columns j + 1 … right (both rows hold them; row
            // t's storage lies after row j's)
            let at = col(t) - (col(j) + len);
            let f = tail[at] * inv;
            *f_out = f;
            if f == T::ZERO {
                continue;
            }
            T::axpy(&mut tail[at + 1..at + len], f, pivot_row);
            reach[t] = reach[t].max(right);
        }
    }
    true
}

/// The pivoting threshold of [`eliminate`]: the diagonal entry is kept as the pivot while its
/// modulus is at least this fraction of the largest below it (module docs).
const THRESHOLD: f64 = 0.1;

impl<T: Entry> BandLu<'_, T> {
    /// Solve `T(s) x = b` in place (b and x in the model's coordinate order).
    pub fn solve_in_place(&self, b: &mut [T]) {
        let band = self.band;
        let (n, kl, ku) = (band.n, band.kl, band.ku);
        let mut x = vec![T::ZERO; n];
        for (&o, &v) in band.order.iter().zip(b.iter()) {
            x[o] = v;
        }
        substitute_fast(&mut x, &self.l, &self.u, &self.pivot, &self.reach, kl, ku);
        for (&o, v) in band.order.iter().zip(b.iter_mut()) {
            *v = x[o];
        }
    }
}

/// The interchanges and eliminations of a [`BandLu`] replayed on `x` (in band order), then the
/// back substitution with U.
#[inline(always)]
fn substitute<T: Entry>(x: &mut [T], l: &[T], u: &[T], pivot: &[usize], reach: &[usize], kl: usize, ku: usize) {
    let n = x.len();
    let w = 2 * kl + ku + 1;
    for j in 0..n {
        let p = pivot[j];
        if p != j {
            x.swap(j, p);
        }
        let xj = x[j];
        let last = (j + kl).min(n - 1);
        T::axpy(&mut x[j + 1..=last], xj, &l[j * kl..]);
    }
    for j in (0..n).rev() {
        let right = reach[j];
        let row = &u[j * w + kl..j * w + kl + (right - j) + 1];
        x[j] = (x[j] - T::dot(&row[1..], &x[j + 1..=right])) / row[0];
    }
}

/// Lower and upper bandwidth of the pattern with coordinate i moved to `order[i]`.
fn bandwidths(order: &[usize], col_ptr: &[usize], row_idx: &[usize]) -> (usize, usize) {
    let (mut kl, mut ku) = (0, 0);
    for j in 0..order.len() {
        for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
            let (a, b) = (order[i], order[j]);
            if a > b {
                kl = kl.max(a - b);
            } else {
                ku = ku.max(b - a);
            }
        }
    }
    (kl, ku)
}

/// The reverse Cuthill–McKee order of the symmetrized pattern, as `order[i]` = new position of
/// coordinate i: each connected part from a pseudo-peripheral start (the end of a breadth-first
/// search from a node of least degree, repeated while it lengthens the search), neighbours taken
/// by increasing degree, the whole sequence reversed.
fn reverse_cuthill_mckee(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Vec<usize> {
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for j in 0..n {
        for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
            if i != j {
                adj[i].push(j);
                adj[j].push(i);
            }
        }
    }
    for a in &mut adj {
        a.sort_unstable();
        a.dedup();
    }
    let degree: Vec<usize> = adj.iter().map(Vec::len).collect();
    for a in &mut adj {
        a.sort_by_key(|&v| degree[v]);
    }
    // breadth-first levels from `start` over the unvisited nodes: (sequence, depth)
    let bfs = |start: usize, done: &[bool]| -> (Vec<usize>, Vec<usize>) {
        let mut seen = done.to_vec();
        let mut level = vec![usize::MAX; n];
        let mut seq = vec![start];
        seen[start] = true;
        level[start] = 0;
        let mut head = 0;
        while head < seq.len() {
            let v = seq[head];
            head += 1;
            for &u in &adj[v] {
                if !seen[u] {
                    seen[u] = true;
                    level[u] = level[v] + 1;
                    seq.push(u);
                }
            }
        }
        (seq, level)
    };
    let mut done = vec![false; n];
    let mut sequence = Vec::with_capacity(n);
    while sequence.len() < n {
        let Some(start) = (0..n).filter(|&v| !done[v]).min_by_key(|&v| degree[v]) else { break };
        let (mut seq, mut level) = bfs(start, &done);
        loop {
            let depth = level[*seq.last().expect("the start is in its own search")];
            let far = seq.iter().copied().filter(|&v| level[v] == depth).min_by_key(|&v| degree[v]).expect("the last level is not empty");
            let (s2, l2) = bfs(far, &done);
            if l2[*s2.last().expect("the start is in its own search")] <= depth {
                break;
            }
            (seq, level) = (s2, l2);
        }
        for &v in &seq {
            done[v] = true;
        }
        sequence.extend(seq);
    }
    let mut order = vec![0; n];
    for (pos, &v) in sequence.iter().rev().enumerate() {
        order[v] = pos;
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::prelude::*;

    /// A pattern of two "shafts" numbered one after the other and joined at both ends (a wide
    /// band in the model's order), with values that make T(s) nonsymmetric and need pivoting:
    /// the band solve agrees with a dense LU of the same complex matrix to round-off.
    #[test]
    fn band_solve_matches_dense() {
        let n = 40;
        let mut entries = Vec::new();
        for i in 0..n {
            for d in 1..=3 {
                if i + d < n && (i < 20) == (i + d < 20) {
                    entries.push((i, i + d));
                    entries.push((i + d, i));
                }
            }
        }
        // the sleeve's ends joined to the shaft's
        for (a, b) in [(0, 20), (19, 39), (5, 27)] {
            entries.push((a, b));
            entries.push((b, a));
        }
        let pattern = Pattern::new(n, entries);
        let band = Band::new(&pattern);
        let (kl, ku) = band.bandwidths();
        assert!(kl < 20 && ku < 20, "the reverse Cuthill–McKee order narrows the band: {kl}, {ku}");
        let nnz = pattern.nnz();
        let val = |seed: f64| (0..nnz).map(|e| ((e as f64 * seed).sin() * 3.0).round() / 2.0).collect::<Vec<_>>();
        let (m, c, k) = (val(0.37), val(1.91), val(2.73));
        let s = c64::new(0.3, 1.7);
        let lu = band.factor(&m, &c, &k, s).expect("nonsingular");
        let b: Vec<c64> = (0..n).map(|i| c64::new(1.0 + i as f64, (i as f64).cos())).collect();
        solves_like_dense(&pattern, &lu, [&m, &c, &k], s, &b);
    }

    /// The band solve of `b` equals a dense LU's of the same `T(s)` to 1e-11 of the solution.
    fn solves_like_dense(pattern: &Pattern, lu: &BandLu, [m, c, k]: [&[f64]; 3], s: c64, b: &[c64]) {
        let n = pattern.n();
        let (col_ptr, row_idx) = pattern.columns();
        let mut t = Mat::<c64>::zeros(n, n);
        for j in 0..n {
            for e in col_ptr[j]..col_ptr[j + 1] {
                t[(row_idx[e], j)] = s * s * m[e] + s * c[e] + c64::new(k[e], 0.0);
            }
        }
        let mut x = b.to_vec();
        lu.solve_in_place(&mut x);
        let xd = t.partial_piv_lu().solve(Mat::<c64>::from_fn(n, 1, |i, _| b[i]));
        let err = (0..n).map(|i| (x[i] - xd[(i, 0)]).norm()).fold(0.0, f64::max);
        let size = (0..n).map(|i| xd[(i, 0)].norm()).fold(0.0, f64::max);
        assert!(err <= 1e-11 * size, "band vs dense: {err:e} of {size:e}");
    }

    /// A band matrix whose diagonal is a thousandth of its neighbours, so that the threshold
    /// pivoting interchanges rows and the upper band widens: the band solve agrees with a dense
    /// LU to round-off.
    #[test]
    fn interchanges_widen_the_band_correctly() {
        let n = 30;
        let entries = (0..n).flat_map(|i| (1..=2).filter(move |d| i + d < n).flat_map(move |d| [(i, i + d), (i + d, i)])).collect();
        let pattern = Pattern::new(n, entries);
        let band = Band::new(&pattern);
        let (col_ptr, row_idx) = pattern.columns();
        let nnz = pattern.nnz();
        let mut k = vec![0.0; nnz];
        for j in 0..n {
            for e in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[e];
                k[e] = if i == j { 1e-3 } else { 1.0 + 0.1 * ((i * 7 + j * 3) % 5) as f64 * if i > j { 1.0 } else { -1.0 } };
            }
        }
        let (m, c) = (vec![0.0; nnz], vec![0.0; nnz]);
        let s = c64::new(0.0, 0.0);
        let lu = band.factor(&m, &c, &k, s).expect("nonsingular");
        let swaps = lu.pivot.iter().enumerate().filter(|(j, p)| *j != **p).count();
        assert!(swaps >= 3, "the threshold pivoting interchanged rows: {swaps}");
        assert!(lu.reach.iter().enumerate().any(|(i, &r)| r > i + band.ku), "an interchange widened a row");
        let b: Vec<c64> = (0..n).map(|i| c64::new((i as f64).sin(), 1.0)).collect();
        solves_like_dense(&pattern, &lu, [&m, &c, &k], s, &b);
    }

    /// A single chain keeps the model's order (already the narrowest band).
    #[test]
    fn chain_keeps_its_order() {
        let n = 12;
        let entries = (0..n - 1).flat_map(|i| [(i, i + 1), (i + 1, i)]).collect();
        let band = Band::new(&Pattern::new(n, entries));
        assert_eq!(band.bandwidths(), (1, 1));
    }
}
