//! Mode following: the eigenpairs of `(λ²M + λC + K) q = 0` at one speed carried to the next
//! by inverse iteration from the last speed's, instead of a fresh partial solve — the
//! continuation a Campbell sweep needs (a tracked mode *is* the branch it continues).
//!
//! Each followed mode (a [`Branch`]) brings its eigenvalue predicted at the new speed (the
//! caller extrapolates from the last two speeds) and its eigenvector there. Branches whose
//! predictions lie close together (a rotor's x/y twins, forward and backward whirl at low
//! speed, two modes at a crossing) are followed as one cluster: block inverse iteration with the
//! shift-invert operator `S = (A − σB)⁻¹B` of [`super::sparse`] at the cluster's mean prediction
//! σ, one complex band LU of `T(σ) = σ²M + σC + K` ([`super::band`]) and one solve per vector a
//! step, from the branches' vectors `z = (q, σ_b q/w0)`, `w0 = |σ|`. Each step takes
//! Rayleigh–Ritz on the current orthonormal block Z: `H = Zᴴ(SZ)`, `H w = θ w`, `λ = σ + 1/θ`,
//! with the Ritz vector one step on (`SZw`). An eigenvalue nearest σ dominates any other λ₂ by
//! `|λ₂ − σ| / |λ − σ|` a step, so a cluster converges in one or two steps when the prediction
//! is good and no other eigenvalue is near.
//!
//! **Convergence** is judged by the backward error of the pair in the quadratic pencil itself
//! (Tisseur, *Backward error and condition of polynomial eigenvalue problems*, Linear Algebra
//! Appl. 309, 2000, Theorem 1 with the ∞-norm):
//! `η(λ, q) = ‖T(λ) q‖ / ((|λ|²‖M‖ + |λ|‖C‖ + ‖K‖) ‖q‖) ≤ 1e-15` ([`BACKWARD_ERROR`]) — a
//! pair that is exact for matrices perturbed by 1e-15 of their norms. The eigenvalue's error is
//! η times its condition number, which the stiff fits of a built-up rotor make large: on the
//! Vance–Ying rotor a pair at 181 Hz accepted at η = 3.3e-15 (about what the backward-stable
//! dense solve leaves, 1e-15 to 4e-15 on the shipped rotors) was 3e-8 off the dense solve's
//! value, a condition number near 1e7; inverse iteration goes on converging below that (one
//! more step gives η ≈ 1e-17), so the target is set below the dense solver's own. Where
//! round-off stops the iteration above it — with σ already refactored at the Ritz estimate, so
//! that a slow decrease cannot be a far shift's slow convergence — a cluster whose largest η no
//! longer halves in a step is accepted at up to 1e-13 ([`STALLED`]).
//! (The residual of S, which the Arnoldi run tests, is no measure here: with σ a hair from λ, S
//! is nearly singular and its residual stalls at round-off far above 1e-12 |θ| while λ is
//! exact.) After five steps without convergence σ moves to the mean Ritz estimate and T is
//! factored once more; after ten the cluster has failed.
//!
//! **Certainty.** The pairs of a cluster are matched to its branches by MAC with their last
//! vectors, and kept only if each branch's last vector lies in the span of the cluster's new
//! ones (at least 0.8 of its squared norm; for a single branch, a MAC of 0.8): the iteration
//! did not settle on a neighbouring mode. No two branches may arrive at the same eigenvalue
//! (1e-8 relative). Any failure
//! returns `None` and the caller solves that speed afresh.
//!
//! **The sweep.** [`Sweep::run`] is the one driver of a followed sweep, for the Campbell diagram
//! and the threshold scan alike: it carries the set from speed to speed by [`step`] and leaves to
//! the caller's [`Follower`] what a speed means — accepting the followed set (or refusing it, so
//! that the speed is solved afresh), the fresh solve and the set it starts, and any check made
//! at a speed before it is followed.

use faer::{Mat, c64};

use super::band::Band;
use super::sparse::{pencil_norm, residual};
use crate::assembly::SparseMatrices;

/// The backward error a followed pair must reach (module docs).
pub const BACKWARD_ERROR: f64 = 1e-15;

/// The largest backward error accepted where round-off stops the iteration above
/// [`BACKWARD_ERROR`] (module docs).
pub const STALLED: f64 = 1e-13;

/// Whether following the modes of a model with this band pays ([`SolverParams::follow_band_cost`](super::SolverParams::follow_band_cost)), whatever
/// its size: the band LU's cost grows linearly with the coordinates, so on large models too
/// following is faster and holds less memory than fresh restarted solves (docs/benchmarks.md),
/// and its pairs meet a backward error of 1e-15 ([`BACKWARD_ERROR`]) where the fresh ones meet
/// the sparse solver's guard of 1e-7.
pub fn pays(band: &Band) -> bool {
    let (kl, ku) = band.bandwidths();
    kl * (kl + ku) <= super::SolverParams::DEFAULT.follow_band_cost
}

/// An eigenvalue and its eigenvector over the model's coordinates.
pub type Pair = (c64, Vec<c64>);

/// One eigenpair to carry to a nearby pencil by [`follow`]: the eigenvalue predicted there and
/// the vector at the last pencil, over the model's coordinates.
#[derive(Clone, Debug)]
pub struct Branch {
    /// the predicted eigenvalue, rad/s
    pub shift: c64,
    /// how far the prediction may be off, rad/s (the last step's change of the eigenvalue is a
    /// safe guess): branches whose predictions lie within ten times this of each other are
    /// followed together
    pub spread: f64,
    /// the eigenvector at the last pencil
    pub vector: Vec<c64>,
}

/// An eigenpair followed along a parameter (a sweep's speed): its eigenvalue and eigenvector at
/// the last value, and its eigenvalues at the two values before, for the prediction.
#[derive(Clone, Debug)]
pub struct Followed {
    /// the eigenvalue at `at`, rad/s
    pub lambda: c64,
    /// the parameter's last value
    pub at: f64,
    /// the eigenvalue and parameter before, if any
    pub before: Option<(c64, f64)>,
    /// the eigenvalue and parameter before `before`, if any
    pub earlier: Option<(c64, f64)>,
    /// the eigenvector at `at`, over the model's coordinates
    pub vector: Vec<c64>,
}

impl Followed {
    /// The branch to follow to the value `at`: the eigenvalue extrapolated from the last three
    /// values by the parabola through them (Lagrange form), from two by the line (held at the
    /// first), trusted to within the last step's change as the line extrapolates it (at least
    /// 1e-4 |λ|). The parabola's error is of third order in the step against the line's second,
    /// so that more of the followed modes reach [`BACKWARD_ERROR`] in the first inverse
    /// iteration.
    pub fn branch(&self, at: f64) -> Branch {
        let (shift, change) = match self.before {
            Some((l1, a1)) if self.at > a1 => {
                let d = (self.lambda - l1) * ((at - self.at) / (self.at - a1));
                let shift = match self.earlier {
                    Some((l2, a2)) if a1 > a2 => {
                        let (x0, x1, x2) = (self.at, a1, a2);
                        let w0 = (at - x1) * (at - x2) / ((x0 - x1) * (x0 - x2));
                        let w1 = (at - x0) * (at - x2) / ((x1 - x0) * (x1 - x2));
                        let w2 = (at - x0) * (at - x1) / ((x2 - x0) * (x2 - x1));
                        self.lambda * w0 + l1 * w1 + l2 * w2
                    }
                    _ => self.lambda + d,
                };
                (shift, d.norm())
            }
            _ => (self.lambda, 0.0),
        };
        Branch { shift, spread: change.max(1e-4 * self.lambda.norm()), vector: self.vector.clone() }
    }
}

/// What a followed sweep does at each of its speeds: the caller's side of [`Sweep::run`] (the
/// Campbell diagram tracks modes by it, the threshold scan its margins). The sweep follows the
/// set of pairs from one speed to the next and asks [`Follower::followed`] to accept it, or
/// solves the speed afresh by [`Follower::fresh`] — at its first speed, wherever following
/// fails, is refused, or [`Follower::must_solve`] says so.
pub trait Follower {
    /// Before the `k`-th speed of the sweep (at `rpm`) is followed or solved: what the caller
    /// prepares there (a full-spectrum check).
    fn prepare(&mut self, _k: usize, _rpm: f64) -> crate::Result<()> {
        Ok(())
    }
    /// Whether the `k`-th speed is to be solved afresh without trying to follow.
    fn must_solve(&self, _k: usize) -> bool {
        false
    }
    /// The set followed to `rpm` (the `k`-th speed): whether the caller takes it (`false`: the
    /// speed is solved afresh instead).
    fn followed(&mut self, k: usize, rpm: f64, next: &[Followed]) -> crate::Result<bool>;
    /// A fresh solve at `rpm` (the `k`-th speed): the set to follow from there (`None`: solve
    /// the next speed afresh too). `last` is the set at the speed before, when there was one,
    /// for the new set's history.
    fn fresh(&mut self, k: usize, rpm: f64, last: Option<&[Followed]>) -> crate::Result<Option<Vec<Followed>>>;
}

/// A sweep whose modes are followed from speed to speed (module docs): the band order of the
/// model's pattern, made only where following pays ([`pays`]).
pub struct Sweep {
    band: Band,
}

impl Sweep {
    /// The followed sweep of a model of this sparsity pattern, `None` where following does not
    /// pay.
    pub fn new(pattern: &crate::assembly::sparse::Pattern) -> Option<Sweep> {
        let band = Band::new(pattern);
        pays(&band).then_some(Sweep { band })
    }

    /// Whether one speed's clusters are shared among the cores ([`SolverParams::parallel_from`](super::SolverParams::parallel_from)): then a sweep
    /// is followed in one piece, not in a segment of speeds per core.
    pub fn parallel_within_a_speed(&self) -> bool {
        self.band.factor_cost() >= super::SolverParams::DEFAULT.parallel_from
    }

    /// Follow `follower` over the consecutive `speeds` (the first the `first`-th of the whole
    /// sweep), with `matrices(rpm)` the pencil at a speed; `tick` after each speed.
    pub fn run<F: Follower>(
        &self,
        speeds: &[f64],
        first: usize,
        matrices: impl Fn(f64) -> SparseMatrices,
        follower: &mut F,
        tick: impl Fn(),
    ) -> crate::Result<()> {
        let mut set: Option<Vec<Followed>> = None;
        for (i, &rpm) in speeds.iter().enumerate() {
            let k = first + i;
            follower.prepare(k, rpm)?;
            let next = match &set {
                Some(s) if !follower.must_solve(k) => step(&matrices(rpm), &self.band, s, rpm),
                _ => None,
            };
            set = match next {
                Some(next) if follower.followed(k, rpm, &next)? => Some(next),
                _ => follower.fresh(k, rpm, set.as_deref())?,
            };
            tick();
        }
        Ok(())
    }
}

/// [`follow`] a set of [`Followed`] pairs to the value `at` of the parameter, whose matrices are
/// `mats`: the set there, in its order; `None` as for [`follow`].
pub fn step(mats: &SparseMatrices, band: &Band, set: &[Followed], at: f64) -> Option<Vec<Followed>> {
    let branches: Vec<Branch> = set.iter().map(|f| f.branch(at)).collect();
    let pairs = follow(mats, band, &branches)?;
    Some(set.iter().zip(pairs).map(|(f, (lambda, vector))| Followed { lambda, at, before: Some((f.lambda, f.at)), earlier: f.before, vector }).collect())
}

/// The eigenpairs `(λ, q)` of `mats` that continue the `branches`, in their order, each with
/// `Im λ ≥ 0` and `max |q_i| = 1`; `None` when any of them cannot be followed with certainty
/// (module docs). `band` is the band order of the matrices' pattern.
pub fn follow(mats: &SparseMatrices, band: &Band, branches: &[Branch]) -> Option<Vec<Pair>> {
    let n = mats.k.n();
    if branches.iter().any(|b| b.vector.len() != n || !(b.shift.re.is_finite() && b.shift.im.is_finite() && b.spread >= 0.0)) {
        return None;
    }
    // clusters: a branch joins the first cluster with a member whose prediction is within ten
    // times the larger spread
    let mut clusters: Vec<Vec<usize>> = Vec::new();
    for (b, br) in branches.iter().enumerate() {
        let near = |o: &usize| (branches[*o].shift - br.shift).norm() <= 10.0 * br.spread.max(branches[*o].spread).max(1e-9 * br.shift.norm());
        match clusters.iter().position(|c| c.iter().any(near)) {
            Some(k) => clusters[k].push(b),
            None => clusters.push(vec![b]),
        }
    }
    let norm = pencil_norm(mats);
    let run = |cs: &[Vec<usize>]| cs.iter().map(|members| follow_cluster(mats, band, &norm, branches, members)).collect::<Vec<_>>();
    // on a large model the clusters are shared among the cores (a cluster's factorization then
    // outweighs a thread's start by far); the order of the results is the clusters'
    let cores = super::cores().min(clusters.len());
    let found: Vec<Option<Vec<Pair>>> = if cores > 1 && band.factor_cost() >= super::SolverParams::DEFAULT.parallel_from {
        crate::parallel::map(&clusters, cores, |members| follow_cluster(mats, band, &norm, branches, members))
    } else {
        run(&clusters)
    };
    let mut out: Vec<Option<Pair>> = vec![None; branches.len()];
    for (members, found) in clusters.iter().zip(found) {
        for (b, pair) in members.iter().zip(found?) {
            out[*b] = Some(pair);
        }
    }
    let out: Vec<Pair> = out.into_iter().collect::<Option<_>>()?;
    for (i, (l, _)) in out.iter().enumerate() {
        if out[..i].iter().any(|(o, _)| (o - l).norm() <= 1e-8 * o.norm().max(l.norm())) {
            return None;
        }
    }
    Some(out)
}

/// Block inverse iteration for one cluster of [`follow`]: the pairs of `members`, in order.
fn follow_cluster(mats: &SparseMatrices, band: &Band, norm: &impl Fn(c64) -> f64, branches: &[Branch], members: &[usize]) -> Option<Vec<Pair>> {
    let n = mats.k.n();
    let p = members.len();
    let (m, c, k) = (mats.m.values(), mats.c.values(), mats.k.values());
    let (col_ptr, row_idx) = mats.k.pattern().columns();
    let zero = c64::new(0.0, 0.0);
    let one = c64::new(1.0, 0.0);
    let mut sigma = members.iter().map(|&b| branches[b].shift).fold(zero, |a, s| a + s) / p as f64;
    let w0 = sigma.norm().max(f64::MIN_POSITIVE.sqrt());
    // the block, 2n × p, column-major: (q, σ_b q / w0) per branch, orthonormalized
    let mut z: Vec<c64> = Vec::with_capacity(2 * n * p);
    for &b in members {
        let br = &branches[b];
        z.extend(br.vector.iter().copied());
        z.extend(br.vector.iter().map(|&v| v * br.shift / w0));
    }
    if !orthonormalize(&mut z, 2 * n, p) {
        return None;
    }
    let eta = |l: c64, q: &[c64]| residual(mats, l, faer::ColRef::from_slice(q)) / norm(l);
    let mut y = vec![zero; 2 * n * p];
    let mut sx = vec![zero; n];
    let mut estimate = sigma;
    let mut last_worst = f64::INFINITY;
    for factor in 0..2 {
        sigma = estimate;
        let lu = band.factor(m, c, k, sigma)?;
        for _step in 0..5 {
            for j in 0..p {
                let (x1, x2) = z[2 * n * j..2 * n * (j + 1)].split_at(n);
                let (y1, y2) = y[2 * n * j..2 * n * (j + 1)].split_at_mut(n);
                // y₁ = T(σ)⁻¹ (−w0 M x₂ − (C + σM) x₁), y₂ = (x₁ + σ y₁) / w0
                y1.fill(zero);
                for col in 0..n {
                    let (a, b) = (x2[col] * w0 + x1[col] * sigma, x1[col]);
                    for e in col_ptr[col]..col_ptr[col + 1] {
                        y1[row_idx[e]] -= a * m[e] + b * c[e];
                    }
                }
                lu.solve_in_place(y1);
                for ((y2, &x1), &y1) in y2.iter_mut().zip(x1).zip(y1.iter()) {
                    *y2 = (x1 + sigma * y1) / w0;
                }
            }
            if !y.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
                return None;
            }
            // Rayleigh–Ritz on Z: H = Zᴴ Y
            let h = Mat::<c64>::from_fn(p, p, |i, j| inner(&z[2 * n * i..2 * n * (i + 1)], &y[2 * n * j..2 * n * (j + 1)]));
            let (theta, w) = match p {
                1 => (vec![h[(0, 0)]], Mat::<c64>::from_fn(1, 1, |_, _| one)),
                2 => eigen2(&h)?,
                _ => super::dense::eigen_complex(&h).ok()?,
            };
            let mut worst = 0.0f64;
            let mut pairs: Vec<Pair> = Vec::with_capacity(p);
            for r in 0..p {
                // the Ritz vector X = Z w one step on, S X ≈ Y w; the pair is (σ + 1/θ, the q
                // half of S X)
                sx.fill(zero);
                for j in 0..p {
                    let wj = w[(j, r)];
                    for (sv, &yv) in sx.iter_mut().zip(&y[2 * n * j..2 * n * j + n]) {
                        *sv += yv * wj;
                    }
                }
                let big = sx.iter().map(|v| v.norm_sqr()).fold(0.0, f64::max).sqrt();
                if !(big > 0.0 && big.is_finite()) {
                    return None;
                }
                let lambda = sigma + one / theta[r];
                let q: Vec<c64> = sx.iter().map(|v| v * (1.0 / big)).collect();
                worst = worst.max(eta(lambda, &q));
                pairs.push((lambda, q));
            }
            // converged, or stopped by round-off above the target (module docs)
            if worst <= BACKWARD_ERROR || (factor == 1 && worst <= STALLED && worst >= 0.5 * last_worst) {
                return assign(branches, members, pairs);
            }
            z.copy_from_slice(&y);
            if !orthonormalize(&mut z, 2 * n, p) {
                return None;
            }
            last_worst = if worst.is_nan() { f64::INFINITY } else { worst };
            // the next factorization's shift: the mean Ritz estimate
            estimate = pairs.iter().fold(zero, |a, q| a + q.0) / p as f64;
        }
    }
    None
}

/// Eigenvalues and eigenvectors (columns) of a complex 2×2 matrix `[a, b; c, d]` in closed
/// form: `λ = t ± √(t² − det)` with `t` half the trace, the vector `(b, λ − a)` or `(λ − d, c)`
/// from the row of `H − λI` with the larger entries, a diagonal matrix's the unit vectors;
/// `None` for a defective matrix (a double eigenvalue with one vector).
fn eigen2(h: &Mat<c64>) -> Option<(Vec<c64>, Mat<c64>)> {
    let (a, b, c, d) = (h[(0, 0)], h[(0, 1)], h[(1, 0)], h[(1, 1)]);
    let t = (a + d) * 0.5;
    let disc = ((a - d) * 0.5 * ((a - d) * 0.5) + b * c).sqrt();
    let l = [t + disc, t - disc];
    let size = a.norm() + b.norm() + c.norm() + d.norm();
    if b.norm() <= 1e-300 && c.norm() <= 1e-300 {
        return Some((vec![a, d], Mat::<c64>::from_fn(2, 2, |i, j| if i == j { c64::new(1.0, 0.0) } else { c64::new(0.0, 0.0) })));
    }
    if !(disc.norm() > 1e-14 * size) {
        return None;
    }
    let mut w = Mat::<c64>::zeros(2, 2);
    for (r, &lr) in l.iter().enumerate() {
        // the null vector of the row of H − λI with the larger entries: as the block converges
        // H turns diagonal, and the other row's entries are both round-off
        let (u, v) = if (a - lr).norm() + b.norm() >= c.norm() + (d - lr).norm() { (b, lr - a) } else { (lr - d, c) };
        let nrm = (u.norm_sqr() + v.norm_sqr()).sqrt();
        if !(nrm > 0.0) {
            return None;
        }
        (w[(0, r)], w[(1, r)]) = (u / nrm, v / nrm);
    }
    Some((l.to_vec(), w))
}

/// The converged pairs of a cluster matched to its branches (greedy, largest MAC with their last
/// vectors first); `None` unless every branch's last vector lies in the span of the pairs'
/// (at least 0.8 of its squared norm): the iteration did not settle on a neighbouring mode. For
/// one branch that is a MAC of 0.8; for a cluster it accepts the turn of the vectors inside a
/// nearly repeated pair (an isotropic rotor's x and y modes at rest become its forward and
/// backward modes, to which each has a MAC of 0.5).
fn assign(branches: &[Branch], members: &[usize], pairs: Vec<Pair>) -> Option<Vec<Pair>> {
    let mac = |a: &[c64], b: &[c64]| inner(a, b).norm_sqr() / (inner(a, a).re * inner(b, b).re);
    // a pair with Im λ < 0 is the conjugate of the branch's (the pencil is real)
    let pairs: Vec<Pair> = pairs.into_iter().map(|(l, q)| if l.im < 0.0 { (l.conj(), q.iter().map(|v| v.conj()).collect()) } else { (l, q) }).collect();
    let n = pairs.first().map_or(0, |p| p.1.len());
    let mut basis: Vec<c64> = pairs.iter().flat_map(|p| p.1.iter().copied()).collect();
    if !orthonormalize(&mut basis, n, pairs.len()) {
        return None;
    }
    for &b in members {
        let v = &branches[b].vector;
        let inside: f64 = basis.chunks(n).map(|q| inner(q, v).norm_sqr()).sum();
        if !(inside >= 0.8 * inner(v, v).re) {
            return None;
        }
    }
    let mut scores: Vec<(f64, usize, usize)> = Vec::new();
    for (a, &b) in members.iter().enumerate() {
        for (r, (_, q)) in pairs.iter().enumerate() {
            scores.push((mac(&branches[b].vector, q), a, r));
        }
    }
    scores.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut got: Vec<Option<usize>> = vec![None; members.len()];
    let mut used = vec![false; pairs.len()];
    for (_, a, r) in scores {
        if got[a].is_none() && !used[r] {
            got[a] = Some(r);
            used[r] = true;
        }
    }
    got.into_iter().map(|r| r.map(|r| pairs[r].clone())).collect()
}

/// The inner product `aᴴ b` of two complex vectors (over the length of the shorter).
fn inner(a: &[c64], b: &[c64]) -> c64 {
    a.iter().zip(b).fold(c64::new(0.0, 0.0), |s, (x, y)| s + x.conj() * y)
}

/// Modified Gram–Schmidt (twice) on the `p` complex columns of length `len` in `z`
/// (column-major); false if a column is dependent on the others.
fn orthonormalize(z: &mut [c64], len: usize, p: usize) -> bool {
    for j in 0..p {
        for _ in 0..2 {
            for i in 0..j {
                let (head, tail) = z.split_at_mut(len * j);
                let (qi, zj) = (&head[len * i..len * (i + 1)], &mut tail[..len]);
                let d = inner(qi, zj);
                for (v, &q) in zj.iter_mut().zip(qi) {
                    *v -= d * q;
                }
            }
        }
        let zj = &mut z[len * j..len * (j + 1)];
        let nrm = zj.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if !(nrm > 0.0 && nrm.is_finite()) {
            return false;
        }
        zj.iter_mut().for_each(|v| *v /= nrm);
    }
    true
}
