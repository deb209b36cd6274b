//! The finite-length journal-bearing film: the isothermal Reynolds equation on the whole film
//! with the Reynolds (Swift–Stieber) cavitation condition, by finite volumes (theory manual
//! §3.4.2).
//!
//! In the frame where the journal centre sits at `(e, 0)`, the film of a bearing of radius R,
//! length L, radial clearance c and viscosity μ is `h(θ) = c − e cos θ` (θ from x towards y),
//! and the pressure solves
//!
//! `∂/∂x (h³ ∂p/∂x) + ∂/∂z (h³ ∂p/∂z) = 12 μ ((ω/2) ∂h/∂θ + ∂h/∂t)`,  `x = Rθ`,
//!
//! with p = 0 at the ends `z = ±L/2`, periodic in θ, and the cavitation condition p ≥ 0 with
//! the film's flux continuous where it ruptures: the variational inequality
//! `p ≥ 0, 𝓛p − b ≥ 0, p (𝓛p − b) = 0` (Kinderlehrer & Stampacchia 1980, ch. VII; the
//! discrete form is the linear complementarity problem that Christopherson's projected
//! relaxation solves). Here it is solved exactly, not relaxed: a primal–dual active-set
//! iteration (Hintermüller, Ito & Kunisch, SIAM J. Optim. 13, 2003) that solves the film on the
//! nodes that carry pressure, frees a node whose pressure came out negative and takes back a
//! node whose multiplier `𝓛p − b` came out negative, until the set no longer changes (finitely
//! many steps for this M-matrix).
//!
//! The grid has `n_θ` cells around and `n_z` over the half length (the film is symmetric about
//! the mid-plane for an aligned journal); each node's control volume balances the Poiseuille
//! fluxes `h³ ∂p/∂n` through its faces (h³ taken at the faces) against the Couette flux
//! `(ωR/2) h` (h at the faces) and the squeeze `∂h/∂t` (at the node). The matrix is symmetric
//! positive definite; the column of nodes where the film diverges fastest carries no pressure
//! and cuts the periodic film open, so that, ordered column by column, the system is banded with
//! half-bandwidth `n_z` and a band Cholesky factorization (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., §4.3.6) solves it in `n_θ n_z³` operations.
//!
//! The force on the journal is `F = −∫∫ p (cos θ, sin θ) R dθ dz`. The stiffness and damping
//! are its derivatives with the cavitated region held (the rupture boundary moves only to second
//! order, p and ∇p vanishing on it — Lund's perturbation method, Lund & Thomsen 1978): the
//! derivative of the discrete film `𝓛 ∂p = ∂b − (∂𝓛) p` solved with the same factorization, so
//! that K and C are exact for the discrete film, not differenced.

/// The grid of the film: cells around the bearing and over its half length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Grid {
    /// cells around the circumference
    pub circumferential: usize,
    /// cells from the mid-plane to one end
    pub axial: usize,
}

/// A bearing's film geometry and oil, SI.
#[derive(Clone, Copy, Debug)]
pub(super) struct Film {
    pub radius: f64,
    pub length: f64,
    pub clearance: f64,
    pub viscosity: f64,
}

/// The film solved at one journal position, in the frame where the journal sits at `(e, 0)`.
#[derive(Clone, Debug)]
pub(super) struct FilmPoint {
    /// the film's force on the journal, N
    pub force: [f64; 2],
    /// `K = −∂F/∂(x, y)`, N/m
    pub k: [[f64; 2]; 2],
    /// `C = −∂F/∂(ẋ, ẏ)`, N·s/m
    pub c: [[f64; 2]; 2],
    /// the largest pressure, Pa
    pub peak_pressure: f64,
}

/// The node arrays of the film at one eccentricity: thickness and its cube at the nodes and at
/// the faces between node i and i + 1, all divided by the clearance.
struct Thickness {
    node: Vec<f64>,
    face: Vec<f64>,
}

impl Thickness {
    /// `f(h/c, θ)` at the nodes and the faces: `f = h̄` gives the film, `f = 3 h̄² ∂h̄/∂q` its
    /// derivative's cube.
    fn new(n: usize, f: impl Fn(f64) -> f64) -> Thickness {
        let dth = std::f64::consts::TAU / n as f64;
        Thickness { node: (0..n).map(|i| f(i as f64 * dth)).collect(), face: (0..n).map(|i| f((i as f64 + 0.5) * dth)).collect() }
    }
}

/// The discrete film operator of one grid (module docs), with the right-hand sides it needs.
struct Operator<'a> {
    film: &'a Film,
    grid: Grid,
    /// the axial width of node k's control volume (from the mid-plane at k = 0), m
    width: Vec<f64>,
    /// `R Δθ / (z_{k+1} − z_k)`: the axial conductance of the face between node k and k + 1
    /// (k + 1 = n_z: the end)
    axial: Vec<f64>,
    /// R Δθ, m
    dx: f64,
}

impl<'a> Operator<'a> {
    fn new(film: &'a Film, grid: Grid) -> Operator<'a> {
        let (nt, nz) = (grid.circumferential, grid.axial);
        let dx = film.radius * std::f64::consts::TAU / nt as f64;
        let z = axial_nodes(0.5 * film.length, nz, 2.0 * dx);
        let width = (0..nz).map(|k| 0.5 * (z[k + 1] - z[k]) + if k > 0 { 0.5 * (z[k] - z[k - 1]) } else { 0.0 }).collect();
        let axial = (0..nz).map(|k| dx / (z[k + 1] - z[k])).collect();
        Operator { film, grid, width, axial, dx }
    }

    fn nodes(&self) -> usize {
        self.grid.circumferential * self.grid.axial
    }

    /// `y = 𝓛_u p` over the whole film for the face and node values `u` of the film's cube (or
    /// its derivative), p on the nodes (column by column, k fastest; 0 beyond the ends).
    fn apply(&self, u: &Thickness, p: &[f64]) -> Vec<f64> {
        let (nt, nz) = (self.grid.circumferential, self.grid.axial);
        let mut y = vec![0.0; p.len()];
        for i in 0..nt {
            let (ip, im) = ((i + 1) % nt, (i + nt - 1) % nt);
            for k in 0..nz {
                let pc = p[i * nz + k];
                let around = self.width[k] / self.dx * (u.face[i] * (pc - p[ip * nz + k]) + u.face[im] * (pc - p[im * nz + k]));
                let out = if k + 1 < nz { p[i * nz + k + 1] } else { 0.0 };
                let inner = if k > 0 { self.axial[k - 1] * (pc - p[i * nz + k - 1]) } else { 0.0 };
                y[i * nz + k] = around + u.node[i] * (self.axial[k] * (pc - out) + inner);
            }
        }
        y
    }

    /// The Couette right-hand side `b = −12 μ (ω/2) ∂h̄/∂θ R Δθ w_k` for the face values of `h̄` (or
    /// of its derivative), divided by c² (the operator is on h̄³).
    fn couette(&self, h: &Thickness, omega: f64) -> Vec<f64> {
        let (nt, nz) = (self.grid.circumferential, self.grid.axial);
        let dth = std::f64::consts::TAU / nt as f64;
        let scale = -12.0 * self.film.viscosity * 0.5 * omega / (self.film.clearance * self.film.clearance) * self.dx;
        (0..nt * nz).map(|n| (n / nz, n % nz)).map(|(i, k)| scale * (h.face[i] - h.face[(i + nt - 1) % nt]) / dth * self.width[k]).collect()
    }

    /// The squeeze right-hand side for the journal moving at unit speed along `(cos φ, sin φ)`:
    /// `∂h/∂t = −cos(θ − φ)`, so `b = 12 μ cos(θ − φ) R Δθ w_k / c³`.
    fn squeeze(&self, phi: f64) -> Vec<f64> {
        let (nt, nz) = (self.grid.circumferential, self.grid.axial);
        let dth = std::f64::consts::TAU / nt as f64;
        let c = self.film.clearance;
        let scale = 12.0 * self.film.viscosity / (c * c * c) * self.dx;
        (0..nt * nz).map(|n| (n / nz, n % nz)).map(|(i, k)| scale * (i as f64 * dth - phi).cos() * self.width[k]).collect()
    }

    /// The force `F = −2 ∫∫ p (cos θ, sin θ) R dθ dz` (both halves) of nodal pressures p.
    fn force(&self, p: &[f64]) -> [f64; 2] {
        let (nt, nz) = (self.grid.circumferential, self.grid.axial);
        let dth = std::f64::consts::TAU / nt as f64;
        let mut f = [0.0; 2];
        for i in 0..nt {
            let line: f64 = (0..nz).map(|k| p[i * nz + k] * self.width[k]).sum();
            let (s, co) = (i as f64 * dth).sin_cos();
            f[0] -= 2.0 * line * co * self.dx;
            f[1] -= 2.0 * line * s * self.dx;
        }
        f
    }

    /// The band Cholesky factor of the operator on the `active` nodes, the film cut open at
    /// column `cut` (module docs).
    fn factor(&self, u: &Thickness, active: &[bool], cut: usize) -> Result<BandCholesky, String> {
        let (nt, nz) = (self.grid.circumferential, self.grid.axial);
        let columns: Vec<usize> = (1..nt).map(|s| (cut + s) % nt).collect();
        let mut band = BandCholesky::zeros(columns.len() * nz, nz);
        for (pos, &i) in columns.iter().enumerate() {
            let im = (i + nt - 1) % nt;
            for k in 0..nz {
                let row = pos * nz + k;
                if !active[i * nz + k] {
                    band.set(row, row, 1.0);
                    continue;
                }
                let inner = if k > 0 { self.axial[k - 1] } else { 0.0 };
                let around = self.width[k] / self.dx;
                band.set(row, row, around * (u.face[i] + u.face[im]) + u.node[i] * (self.axial[k] + inner));
                if k > 0 && active[i * nz + k - 1] {
                    band.set(row, row - 1, -inner * u.node[i]);
                }
                if pos > 0 && active[im * nz + k] {
                    band.set(row, row - nz, -around * u.face[im]);
                }
            }
        }
        band.factor()?;
        Ok(band)
    }

    /// Solve the factored system for the right-hand side `b` on the active nodes (zero on the
    /// others), in the whole film's node order.
    fn solve(&self, band: &BandCholesky, active: &[bool], cut: usize, b: &[f64]) -> Vec<f64> {
        let (nt, nz) = (self.grid.circumferential, self.grid.axial);
        let columns: Vec<usize> = (1..nt).map(|s| (cut + s) % nt).collect();
        let mut x: Vec<f64> = columns.iter().flat_map(|&i| (0..nz).map(move |k| i * nz + k)).map(|n| if active[n] { b[n] } else { 0.0 }).collect();
        band.solve_in_place(&mut x);
        let mut p = vec![0.0; nt * nz];
        for (pos, &i) in columns.iter().enumerate() {
            p[i * nz..(i + 1) * nz].copy_from_slice(&x[pos * nz..(pos + 1) * nz]);
        }
        p
    }
}

/// The axial node positions `z_0 = 0 (mid-plane) … z_n = half` (the end): uniform where n cells
/// of at most `end` fit, otherwise `z = half (1 − sinh(β(1 − k/n)) / sinh β)`, which keeps the
/// cells next to the end (where a long bearing's pressure falls to zero) `end` long and lets
/// them grow geometrically towards the mid-plane, β from `β / sinh β = n end / half`.
fn axial_nodes(half: f64, n: usize, end: f64) -> Vec<f64> {
    let r = n as f64 * end / half;
    if r >= 1.0 {
        return (0..=n).map(|k| half * k as f64 / n as f64).collect();
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while hi / hi.sinh() > r {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid / mid.sinh() > r { lo = mid } else { hi = mid }
    }
    let beta = 0.5 * (lo + hi);
    (0..=n).map(|k| half * (1.0 - (beta * (1.0 - k as f64 / n as f64)).sinh() / beta.sinh())).collect()
}

/// The largest number of active-set iterations before the film is declared unsolvable.
const MAX_ACTIVE_SET_STEPS: usize = 200;

/// The step of the central differences that give K and C, as a fraction of the clearance (and
/// of the clearance times the speed for C): large against the grid's jumps of the rupture
/// boundary, small against the film's curvature (module docs).
const STEP: f64 = 1e-2;

/// A solved film: the nodal pressures, which nodes carry pressure, and the force on the journal.
struct Pressure {
    p: Vec<f64>,
    active: Vec<bool>,
    force: [f64; 2],
}

/// The film's pressure with the journal centre at `q` (fractions of the clearance) moving at
/// `v` (m/s), turning at `omega`, with the Reynolds condition (module docs); `start` is the
/// active set of a nearby solve on the same grid, if any.
fn pressure(op: &Operator, q: [f64; 2], v: [f64; 2], omega: f64, start: Option<&[bool]>) -> Result<Pressure, String> {
    let (nt, nz) = (op.grid.circumferential, op.grid.axial);
    let cube = Thickness::new(nt, |t| (1.0 - q[0] * t.cos() - q[1] * t.sin()).powi(3));
    let h = Thickness::new(nt, |t| 1.0 - q[0] * t.cos() - q[1] * t.sin());
    if h.node.iter().chain(&h.face).any(|&h| h <= 0.0) {
        return Err("the journal touches the bearing (film thickness zero)".into());
    }
    let speed = v[0].hypot(v[1]);
    let squeeze = if speed > 0.0 { op.squeeze(v[1].atan2(v[0])) } else { vec![0.0; op.nodes()] };
    let b: Vec<f64> = op.couette(&h, omega).iter().zip(&squeeze).map(|(c, s)| c + speed * s).collect();
    // the film is fed at the line of maximum thickness, θ = π (the equilibrium's): no pressure there
    let cut = nt / 2;
    let mut active: Vec<bool> = match start {
        Some(s) if s.len() == op.nodes() => s.to_vec(),
        _ => b.iter().map(|&v| v > 0.0).collect(),
    };
    for k in 0..nz {
        active[cut * nz + k] = false;
    }
    for _ in 0..MAX_ACTIVE_SET_STEPS {
        let band = op.factor(&cube, &active, cut)?;
        let p = op.solve(&band, &active, cut, &b);
        let residual = op.apply(&cube, &p);
        let mut next: Vec<bool> = (0..op.nodes()).map(|n| if active[n] { p[n] > 0.0 } else { residual[n] - b[n] < 0.0 }).collect();
        for k in 0..nz {
            next[cut * nz + k] = false;
        }
        if next == active {
            let force = op.force(&p);
            return Ok(Pressure { p, active, force });
        }
        active = next;
    }
    Err(format!("the cavitation boundary did not settle in {MAX_ACTIVE_SET_STEPS} active-set steps"))
}

/// The film with the journal at `(eps c, 0)`, turning at `omega`: its force and largest pressure,
/// and K and C by central differences of the force (module docs).
pub(super) fn solve(film: &Film, grid: Grid, eps: f64, omega: f64) -> Result<FilmPoint, String> {
    let op = Operator::new(film, grid);
    let Pressure { p, active, force } = pressure(&op, [eps, 0.0], [0.0; 2], omega, None)?;
    let mut k = [[0.0; 2]; 2];
    let mut c = [[0.0; 2]; 2];
    let (dq, dv) = (STEP * eps.min(1.0 - eps), STEP * eps.min(1.0 - eps) * film.clearance * omega.abs());
    for j in 0..2 {
        let mut e = [0.0; 2];
        e[j] = 1.0;
        let at = |q: [f64; 2], v: [f64; 2]| pressure(&op, q, v, omega, Some(&active)).map(|r| r.force);
        let (fp, fm) = (at([eps + dq * e[0], dq * e[1]], [0.0; 2])?, at([eps - dq * e[0], -dq * e[1]], [0.0; 2])?);
        let (gp, gm) = (at([eps, 0.0], [dv * e[0], dv * e[1]])?, at([eps, 0.0], [-dv * e[0], -dv * e[1]])?);
        for i in 0..2 {
            k[i][j] = -(fp[i] - fm[i]) / (2.0 * dq * film.clearance);
            c[i][j] = -(gp[i] - gm[i]) / (2.0 * dv);
        }
    }
    Ok(FilmPoint { force, k, c, peak_pressure: p.iter().copied().fold(0.0, f64::max) })
}

/// A symmetric positive definite band matrix and its Cholesky factor `L Lᵀ`, the lower band
/// stored row by row (`(bw + 1)` entries a row, the diagonal last).
struct BandCholesky {
    n: usize,
    bw: usize,
    a: Vec<f64>,
}

impl BandCholesky {
    fn zeros(n: usize, bw: usize) -> BandCholesky {
        BandCholesky { n, bw, a: vec![0.0; n * (bw + 1)] }
    }

    /// Entry (r, c) of the lower band, `r − bw ≤ c ≤ r`.
    fn at(&self, r: usize, c: usize) -> usize {
        r * (self.bw + 1) + self.bw + c - r
    }

    fn set(&mut self, r: usize, c: usize, v: f64) {
        let i = self.at(r, c);
        self.a[i] = v;
    }

    /// `A = L Lᵀ` in place, row by row (Golub & Van Loan §4.3.6).
    fn factor(&mut self) -> Result<(), String> {
        let bw = self.bw;
        for r in 0..self.n {
            let first = r.saturating_sub(bw);
            for c in first..=r {
                let lo = first.max(c.saturating_sub(bw));
                let (ri, ci) = (self.at(r, lo), self.at(c, lo));
                let dot: f64 = self.a[ri..ri + (c - lo)].iter().zip(&self.a[ci..ci + (c - lo)]).map(|(x, y)| x * y).sum();
                let i = self.at(r, c);
                let v = self.a[i] - dot;
                if c == r {
                    if !(v > 0.0 && v.is_finite()) {
                        return Err("the film's pressure equation is singular (a film thickness at or below zero)".into());
                    }
                    self.a[i] = v.sqrt();
                } else {
                    self.a[i] = v / self.a[self.at(c, c)];
                }
            }
        }
        Ok(())
    }

    /// `x ← A⁻¹ x` with the factor.
    fn solve_in_place(&self, x: &mut [f64]) {
        let bw = self.bw;
        for r in 0..self.n {
            let lo = r.saturating_sub(bw);
            let ri = self.at(r, lo);
            let dot: f64 = self.a[ri..ri + (r - lo)].iter().zip(&x[lo..r]).map(|(a, b)| a * b).sum();
            x[r] = (x[r] - dot) / self.a[self.at(r, r)];
        }
        for r in (0..self.n).rev() {
            x[r] /= self.a[self.at(r, r)];
            let lo = r.saturating_sub(bw);
            let (xr, row) = (x[r], &self.a[self.at(r, lo)..self.at(r, r)]);
            for (xc, a) in x[lo..r].iter_mut().zip(row) {
                *xc -= a * xr;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_cholesky_solves_a_band_system() {
        // the 1-D Laplacian with a shift: tridiagonal, SPD; check A x = b by multiplication
        let n = 7;
        let mut m = BandCholesky::zeros(n, 2);
        let dense = |r: usize, c: usize| {
            if r == c {
                3.0
            } else if r.abs_diff(c) == 1 {
                -1.0
            } else if r.abs_diff(c) == 2 {
                0.25
            } else {
                0.0
            }
        };
        for r in 0..n {
            for c in r.saturating_sub(2)..=r {
                m.set(r, c, dense(r, c));
            }
        }
        m.factor().unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 1.0).collect();
        let mut x = b.clone();
        m.solve_in_place(&mut x);
        for (r, br) in b.iter().enumerate() {
            let ax: f64 = x.iter().enumerate().map(|(c, xc)| dense(r, c) * xc).sum();
            assert!((ax - br).abs() < 1e-13, "row {r}: {ax} against {br}");
        }
    }
}
