//! Assembly of `M q̈ + (C + ω G) q̇ + (K + K_circ(ω)) q = F` (theory manual §1) over the
//! reduced coordinates that remain after rigid ties are eliminated ([`ties`]).
//!
//! Internally each node carries `(x, y, sx, sy)` with slopes `sx = dx/dz`, `sy = dy/dz`
//! ([`crate::model::beam`]); connections speak `(x, y, θx, θy)` and are converted here with
//! [`phys_to_int`]. The reduced matrices are `Tᵀ M T` etc., built by scattering every element
//! and connection block through `T` directly, into sparse matrices over one pattern
//! ([`sparse`]). What is constant (beams, disks, support masses) is assembled once in
//! [`System::new`]; connections are evaluated through their law at each speed in
//! [`System::sparse_at`] (and, dense, [`System::at`] and [`System::at_whirl`]).

pub mod constraint;
pub mod sparse;
pub mod ties;

use std::sync::Arc;

use faer::Mat;

pub use constraint::{RigidMode, unconstrained_mode};
pub use sparse::{Accumulate, Pattern, SparseMatrix};
pub use ties::Reduction;

use crate::model::Model;
use crate::model::law::{Block, LinearContext, hysteretic_factors};
use crate::units::rpm_to_rad;

/// The most reduced coordinates a model may have at all: its sparse matrices and the sparse
/// solver's work take about 10 kB a coordinate (2 GB at this size).
pub const MAX_MODEL_COORDINATES: usize = 200_000;

/// `phys = P · int` at a node: `(x, y, θx, θy) = (x, y, −sy, sx)` (theory manual §1).
pub const PHYS_FROM_INT: Block = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 1.0, 0.0]];

/// Convert a 4×4 matrix over physical coordinates to internal ones: `Pᵀ A P`.
pub fn phys_to_int(a: &Block) -> Block {
    let p = PHYS_FROM_INT;
    let mut out = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            let mut s = 0.0;
            for k in 0..4 {
                for l in 0..4 {
                    s += p[k][i] * a[k][l] * p[l][j];
                }
            }
            out[i][j] = s;
        }
    }
    out
}

/// The hysteretic loss-factor blocks of one shaft: `η K_e` in both planes and its cross blocks
/// `+η K_e` (x rows, y cols) / `−η K_e` (y rows, x cols), scaled at assembly by the damping and
/// circulatory factors of [`hysteretic_factors`] for the mode's frequency.
#[derive(Clone)]
struct LossFactor {
    spin_ratio: f64,
    damping: SparseMatrix,
    circulatory: SparseMatrix,
}

/// The assembled, tie-reduced system of a model.
#[derive(Clone)]
pub struct System {
    /// the tie reduction `q_full = T q`
    pub reduction: Reduction,
    /// number of reduced coordinates
    pub n: usize,
    /// mass matrix of the structure (constant; connections with mass coefficients add theirs at
    /// each speed, [`System::at`]); its pattern is the one every matrix of the system shares
    pub m: SparseMatrix,
    /// constant stiffness (beams)
    pub k0: SparseMatrix,
    /// constant damping: rotating material damping of shafts (β K_e), and the structure's
    /// proportional damping α M + β K ([`crate::model::Rayleigh`], fixed frame)
    pub c0: SparseMatrix,
    /// gyroscopic matrix per unit reference speed (rad/s), spin ratios included
    pub g: SparseMatrix,
    /// circulatory stiffness per unit reference speed from rotating material damping
    pub kcirc: SparseMatrix,
    loss_factors: Vec<LossFactor>,
    model: Model,
    /// [`constraint::rigid_body_count`], computed when first asked for
    rigid: std::sync::OnceLock<usize>,
}

/// The matrices at one speed, dense (the dense eigen-solver, the response and time analyses).
pub struct Matrices {
    /// mass
    pub m: Mat<f64>,
    /// damping, gyroscopic terms included
    pub c: Mat<f64>,
    /// stiffness, circulatory terms included
    pub k: Mat<f64>,
}

/// The matrices at one speed over the system's sparse pattern (the sparse eigen-solver).
#[derive(Clone, Debug)]
pub struct SparseMatrices {
    /// mass
    pub m: SparseMatrix,
    /// damping, gyroscopic terms included
    pub c: SparseMatrix,
    /// stiffness, circulatory terms included
    pub k: SparseMatrix,
}

impl SparseMatrices {
    /// Sparse copies of dense matrices, over the pattern of their nonzero entries.
    pub fn from_dense(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>) -> SparseMatrices {
        let n = m.nrows();
        let nonzero = |i: usize, j: usize| m[(i, j)] != 0.0 || c[(i, j)] != 0.0 || k[(i, j)] != 0.0;
        let entries = (0..n).flat_map(|j| (0..n).map(move |i| (i, j))).filter(|&(i, j)| nonzero(i, j)).collect();
        let pattern = Arc::new(Pattern::new(n, entries));
        let copy = |a: &Mat<f64>| {
            let mut s = SparseMatrix::zeros(&pattern);
            for j in 0..n {
                for i in 0..n {
                    if a[(i, j)] != 0.0 {
                        s.accumulate(i, j, a[(i, j)]);
                    }
                }
            }
            s
        };
        SparseMatrices { m: copy(m), c: copy(c), k: copy(k) }
    }

    /// The same matrices, dense.
    pub fn to_dense(&self) -> Matrices {
        Matrices { m: self.m.to_dense(), c: self.c.to_dense(), k: self.k.to_dense() }
    }
}

/// Options that change what is assembled.
#[derive(Clone, Copy, Debug, Default)]
pub struct AssemblyOptions {
    /// drop all damping (C and the circulatory terms it creates): the undamped problem
    pub undamped: bool,
    /// relative tilt amplitude (rad) at which friction laws are linearized (describing
    /// functions); `None`: small amplitude
    pub amplitude: Option<f64>,
}

/// Full coordinates of the x-plane `(w, s)` and y-plane pairs of an element's two nodes.
fn planes(left: usize, right: usize) -> ([usize; 4], [usize; 4]) {
    ([4 * left, 4 * left + 2, 4 * right, 4 * right + 2], [4 * left + 1, 4 * left + 3, 4 * right + 1, 4 * right + 3])
}

fn scaled(a: &Block, f: f64) -> Block {
    a.map(|row| row.map(|v| v * f))
}

impl System {
    /// Assemble a model that must not float: [`System::new`], then the rigid-body check
    /// ([`unconstrained_mode`]; [`crate::Error::Unconstrained`] names the shaft, station and
    /// direction that nothing holds). The model-file reader applies it to every model it reads.
    pub fn checked(model: &Model) -> crate::Result<System> {
        let sys = System::new(model)?;
        match unconstrained_mode(&sys) {
            Some(r) => {
                Err(crate::Error::Unconstrained { shaft: r.shaft, shaft_name: model.shafts[r.shaft].name.clone(), station: r.station, direction: r.direction })
            }
            None => Ok(sys),
        }
    }

    /// Assemble the constant parts of a model.
    pub fn new(model: &Model) -> crate::Result<System> {
        let reduction = Reduction::new(model);
        let n = reduction.n();
        if n == 0 {
            return Err(crate::Error::NoFreeDegree);
        }
        if n > MAX_MODEL_COORDINATES {
            return Err(crate::Error::InvalidModel {
                item: "model".into(),
                problem: format!("it has {n} degrees of freedom after ties; whirl handles at most {MAX_MODEL_COORDINATES}; use fewer elements or subelements"),
            });
        }
        let pattern = Arc::new(Pattern::new(n, pattern_entries(model, &reduction)));
        let z = || SparseMatrix::zeros(&pattern);
        let mut sys = System {
            reduction,
            n,
            m: z(),
            k0: z(),
            c0: z(),
            g: z(),
            kcirc: z(),
            loss_factors: Vec::new(),
            model: model.clone(),
            rigid: std::sync::OnceLock::new(),
        };
        sys.add_beams();
        sys.add_loss_factors();
        sys.add_masses();
        sys.check_connection_masses()?;
        // proportional damping of the structure, in the fixed frame (no circulatory part)
        let r = sys.model.rayleigh;
        if r.alpha != 0.0 || r.beta != 0.0 {
            let (m, k) = (sys.m.clone(), sys.k0.clone());
            sys.c0.axpy(r.alpha, &m);
            sys.c0.axpy(r.beta, &k);
        }
        Ok(sys)
    }

    /// A connection with mass coefficients (a seal's fluid inertia) adds to the mass of the
    /// stations it joins at each speed; the stations must carry mass of their own, so that the
    /// coordinates with mass — which the time integrators and the state form sort by once — are
    /// the same at every speed.
    fn check_connection_masses(&self) -> crate::Result<()> {
        let lines = self.m.nonzero_lines();
        for c in self.model.connections.iter().filter(|c| c.law.has_mass()) {
            for s in [c.i, c.j].into_iter().filter(|&s| s != 0) {
                let nd = self.model.node_of_station(s);
                let massless = (0..2).any(|k| self.reduction.map[4 * nd + k].iter().any(|&(r, _)| !lines[r]));
                if massless {
                    return Err(crate::Error::InvalidModel {
                        item: format!("{} '{}'", c.kind.as_str(), c.name),
                        problem: format!(
                            "it has mass coefficients but station {s} carries no mass of its own; give that station a mass (a support's mass, a disk) or join the connection to a shaft station"
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// Beam elements: M, K (elastic and geometric), G, the element's own proportional damping
    /// `α M_e + β (K_e + K_P)` and the rotating material damping `C_r = β K_e`, which the fixed
    /// frame sees as damping `C_r` in each plane and circulatory stiffness `+Ω_s C_r` (x rows,
    /// y cols), `−Ω_s C_r` (y rows, x cols) (Zorzi & Nelson 1977; theory manual §2.3).
    fn add_beams(&mut self) {
        let model = &self.model;
        for e in &model.elements {
            let sh = &model.shafts[e.shaft];
            let bm = e.matrices();
            let (xp, yp) = planes(e.left, e.right);
            let stiffness = bm.stiffness();
            let cr = scaled(&bm.k, sh.rotating_damping);
            let (alpha, beta) = (e.rayleigh.alpha, e.rayleigh.beta);
            let damping: [[f64; 4]; 4] = std::array::from_fn(|a| std::array::from_fn(|b| cr[a][b] + alpha * bm.m[a][b] + beta * stiffness[a][b]));
            for p in [&xp, &yp] {
                scatter(&self.reduction.map, &mut self.m, p, p, &bm.m);
                scatter(&self.reduction.map, &mut self.k0, p, p, &stiffness);
                scatter(&self.reduction.map, &mut self.c0, p, p, &damping);
            }
            scatter(&self.reduction.map, &mut self.g, &xp, &yp, &scaled(&bm.g, sh.spin_ratio));
            scatter(&self.reduction.map, &mut self.g, &yp, &xp, &scaled(&bm.g, -sh.spin_ratio));
            if sh.rotating_damping > 0.0 {
                scatter(&self.reduction.map, &mut self.kcirc, &xp, &yp, &scaled(&cr, sh.spin_ratio));
                scatter(&self.reduction.map, &mut self.kcirc, &yp, &xp, &scaled(&cr, -sh.spin_ratio));
            }
        }
    }

    /// The loss-factor blocks of each shaft with η > 0 (see [`LossFactor`]).
    fn add_loss_factors(&mut self) {
        let model = &self.model;
        for (k, sh) in model.shafts.iter().enumerate() {
            if sh.loss_factor <= 0.0 {
                continue;
            }
            let (mut damping, mut circulatory) = (SparseMatrix::zeros(self.m.pattern()), SparseMatrix::zeros(self.m.pattern()));
            for e in model.elements.iter().filter(|e| e.shaft == k) {
                let bm = e.matrices();
                let (xp, yp) = planes(e.left, e.right);
                let hk = scaled(&bm.k, sh.loss_factor);
                scatter(&self.reduction.map, &mut damping, &xp, &xp, &hk);
                scatter(&self.reduction.map, &mut damping, &yp, &yp, &hk);
                scatter(&self.reduction.map, &mut circulatory, &xp, &yp, &hk);
                scatter(&self.reduction.map, &mut circulatory, &yp, &xp, &scaled(&hk, -1.0));
            }
            self.loss_factors.push(LossFactor { spin_ratio: sh.spin_ratio, damping, circulatory });
        }
    }

    /// Disks (`m`, `It`, and `Ip` in G: `It s̈x + Ip ω ṡy = …`, `It s̈y − Ip ω ṡx = …`, theory
    /// manual §1 in slopes) and support masses.
    fn add_masses(&mut self) {
        let model = &self.model;
        let node4 = |s: usize| {
            let nd = model.node_of_station(s);
            [4 * nd, 4 * nd + 1, 4 * nd + 2, 4 * nd + 3]
        };
        for d in &model.disks {
            let p = node4(d.station);
            let sr = model.shafts[model.shaft_of_station(d.station)].spin_ratio;
            let mm = [[d.mass, 0.0, 0.0, 0.0], [0.0, d.mass, 0.0, 0.0], [0.0, 0.0, d.it, 0.0], [0.0, 0.0, 0.0, d.it]];
            let gg = [[0.0; 4], [0.0; 4], [0.0, 0.0, 0.0, d.ip * sr], [0.0, 0.0, -d.ip * sr, 0.0]];
            scatter(&self.reduction.map, &mut self.m, &p, &p, &mm);
            scatter(&self.reduction.map, &mut self.g, &p, &p, &gg);
        }
        for c in model.connections.iter().filter(|c| c.mass != (0.0, 0.0)) {
            let p = node4(c.i);
            let mut mm = [[0.0; 4]; 4];
            mm[0][0] = c.mass.0;
            mm[1][1] = c.mass.1;
            scatter(&self.reduction.map, &mut self.m, &p, &p, &mm);
        }
    }

    /// The model this system was assembled from.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Whether the model has whirl-frequency-dependent terms (a hysteretic interface, a shaft
    /// loss factor) that need per-mode iteration.
    pub fn whirl_dependent(&self) -> bool {
        !self.loss_factors.is_empty() || self.model.connections.iter().any(|c| c.law.whirl_dependent())
    }

    /// How many rigid-body modes the model has ([`constraint::rigid_body_count`]; 0 for any model
    /// that passed the load-time check, more for a free-free rotor).
    pub fn rigid_body_modes(&self) -> usize {
        *self.rigid.get_or_init(|| constraint::rigid_body_count(self))
    }

    /// Whether the model is conservative at `rpm`: no damping anywhere (shaft material, loss
    /// factors, connections) and a symmetric, positive definite stiffness. Its energy is then
    /// conserved and positive, so every eigenvalue lies exactly on the imaginary axis: the
    /// verdict is *neutral*, whatever round-off the eigen-solver leaves in the real parts
    /// (theory manual §5.2).
    pub fn conservative_at(&self, rpm: f64, opt: AssemblyOptions) -> bool {
        if !opt.undamped {
            if !self.loss_factors.is_empty() || !self.c0.is_zero() || !self.kcirc.is_zero() {
                return false;
            }
            let w = rpm_to_rad(rpm);
            for con in &self.model.connections {
                if con.law.whirl_dependent() {
                    return false;
                }
                let co = con.coefficients(&LinearContext { rpm, spin: self.spin_at(con.i, w), whirl: None, undamped: false, amplitude: None });
                if co.c.iter().flatten().any(|&v| v != 0.0) || (0..4).any(|a| (0..4).any(|b| co.k[a][b] != co.k[b][a])) {
                    return false;
                }
            }
        }
        let k = self.sparse_at(rpm, opt).k;
        let symmetric = k.entries().all(|(i, j, v)| {
            let t = k.get(j, i);
            v == t || (v - t).abs() <= 1e-14 * (k.get(i, i).abs() + k.get(j, j).abs())
        });
        // positive definite: the sparse Cholesky factorization exists (only the lower half read)
        symmetric && faer::sparse::SparseColMatRef::sp_cholesky(&k.as_faer(), faer::Side::Lower).is_ok()
    }

    /// Spin of station `s`'s shaft at reference speed `w` (rad/s).
    fn spin_at(&self, s: usize, w: f64) -> f64 {
        w * self.model.shafts[self.model.shaft_of_station(s)].spin_ratio
    }

    /// Matrices at `rpm` (the reference shaft's speed, spin ratio 1) for the base pencil:
    /// whirl-dependent (hysteretic) terms are left out.
    pub fn at(&self, rpm: f64, opt: AssemblyOptions) -> Matrices {
        self.assemble(rpm, opt, None).to_dense()
    }

    /// [`System::at`] over the sparse pattern.
    pub fn sparse_at(&self, rpm: f64, opt: AssemblyOptions) -> SparseMatrices {
        self.assemble(rpm, opt, None)
    }

    /// Matrices at `rpm` with the hysteretic terms as the equivalent viscous damping of a motion at
    /// the frequency `|whirl_rad|`: its forward part sees `C_h/|Ω − Ω_s|`, its backward part
    /// `C_h/(Ω + Ω_s)`, Ω_s the spin of the shaft concerned (theory manual §2.3 and §4.2; Jafri
    /// 2007, eq. 52), as the damping and circulatory stiffness of [`hysteretic_factors`].
    pub fn at_whirl(&self, rpm: f64, opt: AssemblyOptions, whirl_rad: f64) -> Matrices {
        self.assemble(rpm, opt, Some(whirl_rad)).to_dense()
    }

    /// [`System::at_whirl`] over the sparse pattern.
    pub fn sparse_at_whirl(&self, rpm: f64, opt: AssemblyOptions, whirl_rad: f64) -> SparseMatrices {
        self.assemble(rpm, opt, Some(whirl_rad))
    }

    fn assemble(&self, rpm: f64, opt: AssemblyOptions, whirl: Option<f64>) -> SparseMatrices {
        let w = rpm_to_rad(rpm);
        let mut k = self.k0.clone();
        let mut c = SparseMatrix::zeros(self.m.pattern());
        c.axpy(w, &self.g);
        if !opt.undamped {
            c.axpy(1.0, &self.c0);
            k.axpy(w, &self.kcirc);
            if let Some(om) = whirl {
                for lf in &self.loss_factors {
                    let (cd, kj) = hysteretic_factors(om, lf.spin_ratio * w);
                    c.axpy(cd, &lf.damping);
                    k.axpy(kj, &lf.circulatory);
                }
            }
        }
        let mut m = self.m.clone();
        for con in &self.model.connections {
            let ctx = LinearContext { rpm, spin: self.spin_at(con.i, w), whirl, undamped: opt.undamped, amplitude: opt.amplitude };
            let co = con.coefficients(&ctx);
            self.add_connection(&mut k, con.i, con.j, &phys_to_int(&co.k));
            if !opt.undamped {
                self.add_connection(&mut c, con.i, con.j, &phys_to_int(&co.c));
            }
            if con.law.has_mass() {
                self.add_connection(&mut m, con.i, con.j, &phys_to_int(&co.m));
            }
        }
        SparseMatrices { m, c, k }
    }

    /// Add a connection block `A` (internal coordinates) between stations i and j (j = 0:
    /// ground): `+A` on (i,i) and (j,j), `−A` on (i,j) and (j,i).
    fn add_connection(&self, mat: &mut impl Accumulate, i: usize, j: usize, a: &Block) {
        let node4 = |s: usize| {
            let nd = self.model.node_of_station(s);
            [4 * nd, 4 * nd + 1, 4 * nd + 2, 4 * nd + 3]
        };
        let pi = node4(i);
        scatter(&self.reduction.map, mat, &pi, &pi, a);
        if j != 0 {
            let pj = node4(j);
            let neg = scaled(a, -1.0);
            scatter(&self.reduction.map, mat, &pj, &pj, a);
            scatter(&self.reduction.map, mat, &pi, &pj, &neg);
            scatter(&self.reduction.map, mat, &pj, &pi, &neg);
        }
    }

    /// Add a connection's physical block `A` over `(x, y, θx, θy)` between stations i and j to a
    /// reduced matrix (a tangent in time integration): `+A` on (i,i) and (j,j), `−A` across.
    pub fn add_connection_block(&self, mat: &mut impl Accumulate, i: usize, j: usize, a: &Block) {
        self.add_connection(mat, i, j, &phys_to_int(a));
    }

    /// The relative motion `Δ = q_i − q_j` over `(x, y, θx, θy)` of stations i and j (j = 0:
    /// ground) for the reduced vector `q`.
    pub fn relative(&self, q: &[f64], i: usize, j: usize) -> [f64; 4] {
        let at = |s: usize| -> [f64; 4] {
            if s == 0 {
                return [0.0; 4];
            }
            let nd = self.model.node_of_station(s);
            let c = |k: usize| self.reduction.map[4 * nd + k].iter().map(|&(r, t)| t * q[r]).sum::<f64>();
            // (x, y, θx, θy) = (x, y, −sy, sx)
            [c(0), c(1), -c(3), c(2)]
        };
        let (a, b) = (at(i), at(j));
        [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]]
    }

    /// Add a connection's force `f` (physical, over `(x, y, θx, θy)`) to a reduced force
    /// vector `r` as it enters the left-hand side: `+f` at station i, `−f` at j (the connection
    /// applies `−f` to i, Jafri 2007 eq. 60).
    pub fn add_connection_force(&self, r: &mut [f64], i: usize, j: usize, f: &[f64; 4]) {
        // internal components of a physical force: Pᵀ f, with (x, y, θx, θy) = (x, y, −sy, sx)
        let fi = [f[0], f[1], f[3], -f[2]];
        for (s, sign) in [(i, 1.0), (j, -1.0)] {
            if s == 0 {
                continue;
            }
            let nd = self.model.node_of_station(s);
            for (k, v) in fi.iter().enumerate() {
                for &(red, t) in &self.reduction.map[4 * nd + k] {
                    r[red] += sign * t * v;
                }
            }
        }
    }

    /// The load of gravity `g` (m/s²) acting in −y (Y is vertical, theory manual §1) on every
    /// mass of the model, reduced: `Tᵀ (−g M_full e_y)` with `e_y` the unit vertical translation
    /// of every node (consistent element masses, disks, support masses).
    pub fn gravity_load(&self, g: f64) -> Vec<f64> {
        let model = &self.model;
        let mut full = vec![0.0; self.reduction.map.len()];
        for e in &model.elements {
            let bm = e.matrices();
            let (_, yp) = planes(e.left, e.right);
            for (a, &p) in yp.iter().enumerate() {
                full[p] -= g * (bm.m[a][0] + bm.m[a][2]);
            }
        }
        for d in &model.disks {
            full[4 * model.node_of_station(d.station) + 1] -= g * d.mass;
        }
        for c in model.connections.iter().filter(|c| c.i != 0) {
            full[4 * model.node_of_station(c.i) + 1] -= g * c.mass.1;
        }
        self.project(&full)
    }

    /// Expand a reduced vector (real and imaginary parts) to the full node coordinates.
    pub fn expand(&self, re: &[f64], im: &[f64]) -> (Vec<f64>, Vec<f64>) {
        (self.reduction.expand(re), self.reduction.expand(im))
    }

    /// Project a force over the full node coordinates onto the reduced ones (`Tᵀ f`).
    pub fn project(&self, f: &[f64]) -> Vec<f64> {
        self.reduction.project(f)
    }
}

/// Every position of the reduced matrices that an element, disk, support mass or connection can
/// fill (see [`sparse`]): the full blocks of the nodes each one joins, through the reduction.
fn pattern_entries(model: &Model, reduction: &Reduction) -> Vec<(usize, usize)> {
    let ones = [[1.0; 4]; 4];
    let mut out = Vec::new();
    let node4 = |nd: usize| [4 * nd, 4 * nd + 1, 4 * nd + 2, 4 * nd + 3];
    let join = |out: &mut Vec<(usize, usize)>, a: usize, b: usize| {
        for (p, q) in [(a, a), (a, b), (b, a), (b, b)] {
            scatter(&reduction.map, out, &node4(p), &node4(q), &ones);
        }
    };
    for e in &model.elements {
        join(&mut out, e.left, e.right);
    }
    for d in &model.disks {
        let nd = model.node_of_station(d.station);
        join(&mut out, nd, nd);
    }
    for c in &model.connections {
        let ni = model.node_of_station(c.i);
        let nj = if c.j == 0 { ni } else { model.node_of_station(c.j) };
        join(&mut out, ni, nj);
    }
    out
}

/// `mat[T rows] += Tᵀ block T` for the full coordinates `rows` × `cols`.
fn scatter(map: &[Vec<(usize, f64)>], mat: &mut impl Accumulate, rows: &[usize; 4], cols: &[usize; 4], block: &Block) {
    for (a, &p) in rows.iter().enumerate() {
        for (b, &q) in cols.iter().enumerate() {
            let v = block[a][b];
            if v == 0.0 {
                continue;
            }
            for &(ra, ta) in &map[p] {
                for &(rb, tb) in &map[q] {
                    mat.accumulate(ra, rb, ta * v * tb);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phys_int_round_trip_of_interface_coupling() {
        // K_θxθy = +Cω, K_θyθx = −Cω becomes K[sx][sy] = +Cω, K[sy][sx] = −Cω in slopes
        let mut a = [[0.0; 4]; 4];
        a[2][3] = 1.0;
        a[3][2] = -1.0;
        let b = phys_to_int(&a);
        assert_eq!(b[2][3], 1.0);
        assert_eq!(b[3][2], -1.0);
        let mut a = [[0.0; 4]; 4];
        a[0][2] = 5.0; // force in x per θx
        let b = phys_to_int(&a);
        assert_eq!(b[0][3], -5.0); // θx = −sy
    }

    /// `Tᵀ` is the adjoint of `T`: `(T v)·f = v·(Tᵀ f)` for any v, f, on a model with a tie
    /// lever (z offsets).
    #[test]
    fn project_is_the_transpose_of_expand() {
        let m = crate::io::model_file::parse(
            std::path::Path::new("t.toml"),
            r#"
units = "si"
[[material]]
name = "s"
density = 7800
e = 2e11
nu = 0.3
[[shaft]]
  [[shaft.element]]
  length = 0.5
  od = 0.05
  material = "s"
  repeat = 2
[[shaft]]
start = 0.1
  [[shaft.element]]
  length = 0.3
  od = 0.2
  material = "s"
[[bearing]]
stations = [1, 0]
kxx = 1e7
kyy = 1e7
[[bearing]]
stations = [3, 0]
kxx = 1e7
kyy = 1e7
[[tie]]
stations = [2, 4]
"#,
        )
        .unwrap();
        let sys = System::new(&m).unwrap();
        let nf = sys.reduction.map.len();
        let v: Vec<f64> = (0..sys.n).map(|i| (i as f64 * 0.37).sin()).collect();
        let f: Vec<f64> = (0..nf).map(|i| (i as f64 * 0.71).cos()).collect();
        let tv = sys.reduction.expand(&v);
        let lhs: f64 = tv.iter().zip(&f).map(|(a, b)| a * b).sum();
        let rhs: f64 = v.iter().zip(sys.project(&f)).map(|(a, b)| a * b).sum();
        assert!((lhs - rhs).abs() < 1e-12 * lhs.abs().max(1.0), "{lhs} vs {rhs}");
        // and the tie is a lever: station 4 is not the master, so its x has two terms
        assert!(sys.reduction.map.iter().any(|row| row.len() == 2));
    }
}
