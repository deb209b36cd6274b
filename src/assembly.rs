//! Assembly of `M q̈ + (C + ω G) q̇ + (K + K_circ(ω)) q = 0` (physics.md §1) over the reduced
//! coordinates that remain after rigid ties are eliminated.
//!
//! **Rigid ties** (physics.md §3) are eliminated exactly by a transformation `q_full = T q`:
//! a tied node n moves with its group's master node m (the lowest node of the group) as a rigid
//! lever, `x_n = x_m + (z_n − z_m) sx_m`, `y_n = y_m + (z_n − z_m) sy_m`, `s_n = s_m`; a group tied
//! to ground (station 0) has no coordinates. The reduced matrices are `Tᵀ M T` etc., built by
//! scattering every element and connection block through `T` directly.
//!
//! Nodes that nothing touches (no element, disk, connection or tie) get no coordinates.

use faer::Mat;

use crate::model::Model;
use crate::units::rpm_to_rad;

/// `phys = P · int` at a node: `(x, y, θx, θy) = (x, y, −sy, sx)` (physics.md §1).
pub const PHYS_FROM_INT: [[f64; 4]; 4] = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 1.0, 0.0]];

/// Convert a 4×4 matrix over physical coordinates to internal ones: `Pᵀ A P`.
pub fn phys_to_int(a: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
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

/// The assembled, tie-reduced system of a model.
#[derive(Clone)]
pub struct System {
    /// full coordinate `4·node + k` → reduced coordinates and coefficients (row of T)
    pub map: Vec<Vec<(usize, f64)>>,
    /// number of reduced coordinates
    pub n: usize,
    /// node and component (0 x, 1 y, 2 sx, 3 sy) that each reduced coordinate belongs to
    pub labels: Vec<(usize, usize)>,
    /// mass matrix (constant)
    pub m: Mat<f64>,
    /// constant stiffness (beams)
    pub k0: Mat<f64>,
    /// constant damping (rotating material damping of shafts, β K_e)
    pub c0: Mat<f64>,
    /// gyroscopic matrix per unit reference speed (rad/s), spin ratios included
    pub g: Mat<f64>,
    /// circulatory stiffness per unit reference speed from rotating material damping
    pub kcirc: Mat<f64>,
    /// per shaft with a loss factor: (spin ratio, η K_e in both planes, its cross blocks
    /// +ηK_e (x rows, y cols) / −ηK_e (y rows, x cols)); divided by |Ω − Ω_s| at assembly
    hysteresis: Vec<(f64, Mat<f64>, Mat<f64>)>,
    model: Model,
}

/// The matrices at one speed.
pub struct Matrices {
    pub m: Mat<f64>,
    pub c: Mat<f64>,
    pub k: Mat<f64>,
}

/// Options that change what is assembled.
#[derive(Clone, Copy, Debug, Default)]
pub struct AssemblyOptions {
    /// drop all damping (C and the circulatory terms it creates): the undamped problem
    pub undamped: bool,
}

impl System {
    pub fn new(model: &Model) -> crate::Result<System> {
        let nn = model.nodes.len();
        let mut touched = vec![false; nn];
        for e in &model.elements {
            touched[e.left] = true;
            touched[e.right] = true;
        }
        for d in &model.disks {
            touched[model.node_of_station(d.station)] = true;
        }
        for c in &model.connections {
            touched[model.node_of_station(c.i)] = true;
            if c.j != 0 {
                touched[model.node_of_station(c.j)] = true;
            }
        }
        // union-find over nodes; index `nn` stands for ground
        let ground = nn;
        let mut parent: Vec<usize> = (0..=nn).collect();
        fn find(p: &mut Vec<usize>, mut a: usize) -> usize {
            while p[a] != a {
                p[a] = p[p[a]];
                a = p[a];
            }
            a
        }
        for t in &model.ties {
            let a = model.node_of_station(t.i);
            touched[a] = true;
            let b = if t.j == 0 { ground } else { model.node_of_station(t.j) };
            if b != ground {
                touched[b] = true;
            }
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                // ground absorbs any group tied to it; otherwise the lower node is the master
                let (lo, hi) = if ra == ground || rb == ground { (ground, ra.min(rb)) } else { (ra.min(rb), ra.max(rb)) };
                parent[hi] = lo;
            }
        }
        let mut map = vec![Vec::new(); 4 * nn];
        let mut labels = Vec::new();
        let mut base = vec![usize::MAX; nn];
        for node in 0..nn {
            if !touched[node] {
                continue;
            }
            let root = find(&mut parent, node);
            if root == ground {
                continue;
            }
            if base[root] == usize::MAX {
                base[root] = labels.len();
                for k in 0..4 {
                    labels.push((root, k));
                }
            }
            let b = base[root];
            let dz = model.nodes[node].z - model.nodes[root].z;
            map[4 * node] = vec![(b, 1.0)];
            map[4 * node + 1] = vec![(b + 1, 1.0)];
            map[4 * node + 2] = vec![(b + 2, 1.0)];
            map[4 * node + 3] = vec![(b + 3, 1.0)];
            if dz != 0.0 {
                map[4 * node].push((b + 2, dz));
                map[4 * node + 1].push((b + 3, dz));
            }
        }
        let n = labels.len();
        if n == 0 {
            return Err(crate::Error::Model("the model has no free degree of freedom".into()));
        }
        let mut sys = System {
            map,
            n,
            labels,
            m: Mat::zeros(n, n),
            k0: Mat::zeros(n, n),
            c0: Mat::zeros(n, n),
            g: Mat::zeros(n, n),
            kcirc: Mat::zeros(n, n),
            hysteresis: Vec::new(),
            model: model.clone(),
        };
        for (k, sh) in model.shafts.iter().enumerate() {
            if sh.loss_factor <= 0.0 {
                continue;
            }
            let (mut ch, mut kh) = (Mat::zeros(n, n), Mat::zeros(n, n));
            for e in model.elements.iter().filter(|e| e.shaft == k) {
                let bm = crate::element::beam_matrices(&e.section, e.length, sh.theory);
                let xp = [4 * e.left, 4 * e.left + 2, 4 * e.right, 4 * e.right + 2];
                let yp = [4 * e.left + 1, 4 * e.left + 3, 4 * e.right + 1, 4 * e.right + 3];
                let mut hk = bm.k;
                let mut neg = bm.k;
                for a in 0..4 {
                    for b in 0..4 {
                        hk[a][b] = sh.loss_factor * bm.k[a][b];
                        neg[a][b] = -hk[a][b];
                    }
                }
                scatter(&sys.map, &mut ch, &xp, &xp, &hk);
                scatter(&sys.map, &mut ch, &yp, &yp, &hk);
                scatter(&sys.map, &mut kh, &xp, &yp, &hk);
                scatter(&sys.map, &mut kh, &yp, &xp, &neg);
            }
            sys.hysteresis.push((sh.spin_ratio, ch, kh));
        }
        for e in &model.elements {
            let sh = &model.shafts[e.shaft];
            let bm = crate::element::beam_matrices(&e.section, e.length, sh.theory);
            let xp = [4 * e.left, 4 * e.left + 2, 4 * e.right, 4 * e.right + 2];
            let yp = [4 * e.left + 1, 4 * e.left + 3, 4 * e.right + 1, 4 * e.right + 3];
            let beta = sh.rotating_damping;
            let mut neg_g = bm.g;
            let mut cr = bm.k;
            for a in 0..4 {
                for b in 0..4 {
                    neg_g[a][b] = -bm.g[a][b] * sh.spin_ratio;
                    cr[a][b] = beta * bm.k[a][b];
                }
            }
            let mut pos_g = bm.g;
            for row in pos_g.iter_mut() {
                for v in row.iter_mut() {
                    *v *= sh.spin_ratio;
                }
            }
            for p in [&xp, &yp] {
                scatter(&sys.map, &mut sys.m, p, p, &bm.m);
                scatter(&sys.map, &mut sys.k0, p, p, &bm.k);
                scatter(&sys.map, &mut sys.c0, p, p, &cr);
            }
            scatter(&sys.map, &mut sys.g, &xp, &yp, &pos_g);
            scatter(&sys.map, &mut sys.g, &yp, &xp, &neg_g);
            // rotating damping C_r seen from the fixed frame: +Ωs C_r (x rows, y cols),
            // −Ωs C_r (y rows, x cols), physics.md §2 (Zorzi & Nelson 1977)
            if beta > 0.0 {
                let mut pos = cr;
                let mut neg = cr;
                for a in 0..4 {
                    for b in 0..4 {
                        pos[a][b] = cr[a][b] * sh.spin_ratio;
                        neg[a][b] = -cr[a][b] * sh.spin_ratio;
                    }
                }
                scatter(&sys.map, &mut sys.kcirc, &xp, &yp, &pos);
                scatter(&sys.map, &mut sys.kcirc, &yp, &xp, &neg);
            }
        }
        for d in &model.disks {
            let nd = model.node_of_station(d.station);
            let sr = model.shafts[model.nodes[nd].shaft].spin_ratio;
            let p = [4 * nd, 4 * nd + 1, 4 * nd + 2, 4 * nd + 3];
            let mm = [[d.mass, 0.0, 0.0, 0.0], [0.0, d.mass, 0.0, 0.0], [0.0, 0.0, d.id, 0.0], [0.0, 0.0, 0.0, d.id]];
            // Id s̈x + Ip ω ṡy = …, Id s̈y − Ip ω ṡx = … (physics.md §1 in slopes)
            let gg = [[0.0; 4], [0.0; 4], [0.0, 0.0, 0.0, d.ip * sr], [0.0, 0.0, -d.ip * sr, 0.0]];
            scatter(&sys.map, &mut sys.m, &p, &p, &mm);
            scatter(&sys.map, &mut sys.g, &p, &p, &gg);
        }
        for c in &model.connections {
            if c.mass != (0.0, 0.0) {
                let nd = model.node_of_station(c.i);
                let p = [4 * nd, 4 * nd + 1, 4 * nd + 2, 4 * nd + 3];
                let mut mm = [[0.0; 4]; 4];
                mm[0][0] = c.mass.0;
                mm[1][1] = c.mass.1;
                scatter(&sys.map, &mut sys.m, &p, &p, &mm);
            }
        }
        Ok(sys)
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Whether the model has frequency-dependent (hysteretic) terms that need per-mode iteration.
    pub fn has_hysteresis(&self) -> bool {
        !self.hysteresis.is_empty() || self.model.connections.iter().any(|c| c.hysteretic_moment_damping > 0.0)
    }

    /// Matrices at `rpm` with the hysteretic terms as equivalent viscous rotating damping for a
    /// whirl at `whirl_rad` (signed: > 0 forward), `c_eq = C_h/|Ω − Ω_s|` with Ω_s the spin of the
    /// shaft concerned (physics.md §2 and §4; seed eq. 52). |Ω − Ω_s| is floored at 1e-6 |Ω| so a
    /// mode exactly at its synchronous point stays finite.
    pub fn at_whirl(&self, rpm: f64, opt: AssemblyOptions, whirl_rad: f64) -> Matrices {
        let mut mats = self.at(rpm, opt);
        if opt.undamped {
            return mats;
        }
        let w = rpm_to_rad(rpm);
        let slip = |spin: f64| (whirl_rad - spin).abs().max(1e-6 * whirl_rad.abs()).max(1e-12);
        for (sr, ch, kh) in &self.hysteresis {
            let nu = slip(sr * w);
            mats.c += ch * faer::Scale(1.0 / nu);
            mats.k += kh * faer::Scale(sr * w / nu);
        }
        for con in self.model.connections.iter().filter(|c| c.hysteretic_moment_damping > 0.0) {
            let spin = w * self.model.shafts[self.model.shaft_of_station(con.i)].spin_ratio;
            let ceq = con.hysteretic_moment_damping / slip(spin);
            let mut kp = [[0.0; 4]; 4];
            let mut cp = [[0.0; 4]; 4];
            cp[2][2] = ceq;
            cp[3][3] = ceq;
            kp[2][3] = ceq * spin;
            kp[3][2] = -ceq * spin;
            self.add_connection(&mut mats.k, con.i, con.j, &phys_to_int(&kp));
            self.add_connection(&mut mats.c, con.i, con.j, &phys_to_int(&cp));
        }
        mats
    }

    /// Matrices at `rpm` of the reference shaft (spin ratio 1), without hysteretic terms.
    pub fn at(&self, rpm: f64, opt: AssemblyOptions) -> Matrices {
        let w = rpm_to_rad(rpm);
        let n = self.n;
        let mut k = self.k0.clone();
        let mut c = Mat::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                c[(i, j)] = w * self.g[(i, j)];
                if !opt.undamped {
                    c[(i, j)] += self.c0[(i, j)];
                    k[(i, j)] += w * self.kcirc[(i, j)];
                }
            }
        }
        for con in &self.model.connections {
            let spin = w * self.model.shafts[self.model.shaft_of_station(con.i)].spin_ratio;
            // undamped: no interface cross-coupling, which is created by damping
            let (kp, cp) = con.matrices(rpm, if opt.undamped { 0.0 } else { spin });
            let ki = phys_to_int(&kp);
            let ci = phys_to_int(&cp);
            self.add_connection(&mut k, con.i, con.j, &ki);
            if !opt.undamped {
                self.add_connection(&mut c, con.i, con.j, &ci);
            }
        }
        Matrices { m: self.m.clone(), c, k }
    }

    /// Add a connection block `A` between stations i and j (j = 0: ground):
    /// `+A` on (i,i) and (j,j), `−A` on (i,j) and (j,i).
    fn add_connection(&self, mat: &mut Mat<f64>, i: usize, j: usize, a: &[[f64; 4]; 4]) {
        let ni = self.model.node_of_station(i);
        let pi = [4 * ni, 4 * ni + 1, 4 * ni + 2, 4 * ni + 3];
        scatter(&self.map, mat, &pi, &pi, a);
        if j != 0 {
            let nj = self.model.node_of_station(j);
            let pj = [4 * nj, 4 * nj + 1, 4 * nj + 2, 4 * nj + 3];
            let mut neg = *a;
            for row in neg.iter_mut() {
                for v in row.iter_mut() {
                    *v = -*v;
                }
            }
            scatter(&self.map, mat, &pj, &pj, a);
            scatter(&self.map, mat, &pi, &pj, &neg);
            scatter(&self.map, mat, &pj, &pi, &neg);
        }
    }

    /// Expand a reduced vector (real and imaginary parts) to the full node coordinates.
    pub fn expand(&self, re: &[f64], im: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let nf = self.map.len();
        let mut fr = vec![0.0; nf];
        let mut fi = vec![0.0; nf];
        for (p, row) in self.map.iter().enumerate() {
            for &(r, t) in row {
                fr[p] += t * re[r];
                fi[p] += t * im[r];
            }
        }
        (fr, fi)
    }
}

/// `mat[T rows] += Tᵀ block T` for the full coordinates `rows` × `cols`.
fn scatter(map: &[Vec<(usize, f64)>], mat: &mut Mat<f64>, rows: &[usize; 4], cols: &[usize; 4], block: &[[f64; 4]; 4]) {
    for (a, &p) in rows.iter().enumerate() {
        for (b, &q) in cols.iter().enumerate() {
            let v = block[a][b];
            if v == 0.0 {
                continue;
            }
            for &(ra, ta) in &map[p] {
                for &(rb, tb) in &map[q] {
                    mat[(ra, rb)] += ta * v * tb;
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
}

/// A rigid-body (zero-stiffness) mode found by [`unconstrained_mode`].
#[derive(Clone, Debug)]
pub struct RigidMode {
    /// station (or, for a sub-element node, the nearest station) that moves most
    pub station: usize,
    pub shaft: usize,
    /// "x", "y", "θx" or "θy"
    pub direction: &'static str,
}

/// Whether the stiffness at 0 rpm (tables held at their first value) leaves a rigid-body mode:
/// the smallest singular value of the Jacobi-scaled `D K D`, `D = diag(K)^(−1/2)`, below 1e-12
/// of the largest. Returns the coordinate that moves most in that mode.
pub fn unconstrained_mode(sys: &System) -> Option<RigidMode> {
    let mats = sys.at(0.0, AssemblyOptions { undamped: true });
    let n = sys.n;
    let model = &sys.model;
    let name = |comp: usize| ["x", "y", "θy", "θx"][comp];
    let describe = |i: usize| {
        let (node, comp) = sys.labels[i];
        let st = model.nodes[node].station.unwrap_or_else(|| {
            // nearest station on the same shaft
            (1..=model.n_stations())
                .filter(|&s| model.shaft_of_station(s) == model.nodes[node].shaft)
                .min_by(|&a, &b| (model.station_z(a) - model.nodes[node].z).abs().total_cmp(&(model.station_z(b) - model.nodes[node].z).abs()))
                .unwrap_or(1)
        });
        RigidMode { station: st, shaft: model.nodes[node].shaft, direction: name(comp) }
    };
    for i in 0..n {
        if mats.k[(i, i)] <= 0.0 {
            return Some(describe(i));
        }
    }
    let d: Vec<f64> = (0..n).map(|i| 1.0 / mats.k[(i, i)].sqrt()).collect();
    let ks = Mat::<f64>::from_fn(n, n, |i, j| d[i] * mats.k[(i, j)] * d[j]);
    let svd = ks.svd().ok()?;
    let s = svd.S();
    let (smax, smin) = (s[0], s[n - 1]);
    if smin > 1e-12 * smax {
        return None;
    }
    let v = svd.V();
    let i = (0..n).max_by(|&a, &b| (v[(a, n - 1)] * d[a]).abs().total_cmp(&(v[(b, n - 1)] * d[b]).abs()))?;
    Some(describe(i))
}
