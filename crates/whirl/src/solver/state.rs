//! The first-order (state) form of `(λ² M + λ C + K) q = 0` with massless coordinates handled
//! exactly (theory manual §5.1).
//!
//! The reduced coordinates split three ways at each speed:
//! - **m**, with mass (a nonzero row of M);
//! - **d**, massless but damped (zero M row, nonzero C row or column): first-order states;
//! - **s**, massless and undamped (zero M and C rows and columns): algebraic, removed by exact
//!   static condensation ([`condense`]; the rows of s carry no inertia or damping, so this is
//!   exact, not Guyan's approximation).
//!
//! On the state `x = (q_m, q̇_m, q_d)`:
//! ```text
//! q̇_d = −C_dd⁻¹ (K_dm q_m + C_dm q̇_m + K_dd q_d)                =: D_m q_m + D_v q̇_m + D_d q_d
//! q̈_m = −M_mm⁻¹ [(K_mm + C_md D_m) q_m + (C_mm + C_md D_v) q̇_m + (K_md + C_md D_d) q_d]
//! ```
//! so `ẋ = A x` with a real A of size 2·n_m + n_d, whose eigenvalues are exactly the finite
//! eigenvalues of the quadratic pencil (no fake masses, no infinite eigenvalues to filter).

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::assembly::Matrices;
use crate::error::SingularPart;

/// Exact static condensation of the coordinates `drop` of a stiffness matrix onto `keep`:
/// `K̃ = K_kk − K_kd K_dd⁻¹ K_dk` and the recovery `q_d = R q_k`, `R = −K_dd⁻¹ K_dk`. Exact when
/// the dropped coordinates carry no inertia and no damping. A singular `K_dd` (a massless part
/// that nothing holds) is an error.
pub fn condense(k: &Mat<f64>, keep: &[usize], drop: &[usize]) -> crate::Result<(Mat<f64>, Mat<f64>)> {
    let lu = pick(k, drop, drop).full_piv_lu();
    if singular(&lu) {
        return Err(crate::Error::Singular { part: SingularPart::MasslessStiffness, speed_rpm: None });
    }
    let r = -lu.solve(&pick(k, drop, keep));
    Ok((pick(k, keep, keep) + pick(k, keep, drop) * &r, r))
}

/// Whether a fully pivoted LU is numerically singular: smallest pivot below 1e-13 of the largest.
fn singular(lu: &faer::linalg::solvers::FullPivLu<f64>) -> bool {
    let u = lu.U();
    let (mut umax, mut umin) = (0.0f64, f64::INFINITY);
    for i in 0..u.nrows() {
        umax = umax.max(u[(i, i)].abs());
        umin = umin.min(u[(i, i)].abs());
    }
    !(umin > 1e-13 * umax)
}

pub(crate) fn pick(a: &Mat<f64>, rows: &[usize], cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
}

fn row_or_col_nonzero(a: &Mat<f64>, i: usize) -> bool {
    (0..a.nrows()).any(|k| a[(i, k)] != 0.0 || a[(k, i)] != 0.0)
}

/// The first-order form of the module docs: `ẋ = A x` and what is needed to map a state
/// vector back to the reduced coordinates.
pub struct StateForm {
    /// the state matrix A of `ẋ = A x`
    pub a: Mat<f64>,
    n: usize,
    nm: usize,
    nd: usize,
    /// reduced coordinates of (q_m, q_d), in state order
    ri: Vec<usize>,
    /// statically condensed coordinates and `q_s = R (q_m, q_d)`
    si: Vec<usize>,
    recover: Option<Mat<f64>>,
    /// the velocity scale of the state (module docs of [`state_form`])
    w0: f64,
}

/// Build the state matrix (exact condensation of massless coordinates, module docs).
pub fn state_form(mats: &Matrices) -> crate::Result<StateForm> {
    let n = mats.m.nrows();
    let (mut mi, mut di, mut si) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        if row_or_col_nonzero(&mats.m, i) {
            mi.push(i);
        } else if row_or_col_nonzero(&mats.c, i) {
            di.push(i);
        } else {
            si.push(i);
        }
    }
    let mut ri = mi.clone();
    ri.extend_from_slice(&di);
    // static condensation of s
    let (k, recover) = if si.is_empty() {
        (pick(&mats.k, &ri, &ri), None)
    } else {
        let (k, r) = condense(&mats.k, &ri, &si)?;
        (k, Some(r))
    };
    let nm = mi.len();
    let nd = di.len();
    if nm == 0 {
        return Err(crate::Error::NoResult { analysis: "eigen-solve", why: "the model has no mass".into() });
    }
    let c = pick(&mats.c, &ri, &ri);
    let mmm = pick(&mats.m, &mi, &mi);
    let llt = mmm.llt(Side::Lower).map_err(|_| crate::Error::Singular { part: SingularPart::Mass, speed_rpm: None })?;
    let idx_m: Vec<usize> = (0..nm).collect();
    let idx_d: Vec<usize> = (nm..nm + nd).collect();
    let kmm = pick(&k, &idx_m, &idx_m);
    let cmm = pick(&c, &idx_m, &idx_m);
    let ns = 2 * nm + nd;
    let mut a = Mat::<f64>::zeros(ns, ns);
    // The velocity states are scaled, v = q̇ / w0 with w0² the mean of |diag(M⁻¹K)|, so that
    // the blocks of A have similar size; this balances the matrix and keeps the round-off of
    // repeated eigenvalues near 1e-12 instead of 1e-9. Eigenvalues are unchanged; the
    // eigenvectors' q part is untouched.
    let mk = llt.solve(&kmm);
    let w0 = {
        let s: f64 = (0..nm).map(|i| mk[(i, i)].abs()).sum::<f64>() / nm as f64;
        if s > 0.0 && s.is_finite() { s.sqrt() } else { 1.0 }
    };
    for i in 0..nm {
        a[(i, nm + i)] = w0;
    }
    if nd == 0 {
        let ak = -mk * faer::Scale(1.0 / w0);
        let ac = -llt.solve(&cmm);
        a.submatrix_mut(nm, 0, nm, nm).copy_from(&ak);
        a.submatrix_mut(nm, nm, nm, nm).copy_from(&ac);
    } else {
        let cdd = pick(&c, &idx_d, &idx_d);
        let lu = cdd.full_piv_lu();
        if singular(&lu) {
            return Err(crate::Error::Singular { part: SingularPart::MasslessDamping, speed_rpm: None });
        }
        let dm = -lu.solve(&pick(&k, &idx_d, &idx_m));
        let dv = -lu.solve(&pick(&c, &idx_d, &idx_m));
        let dd = -lu.solve(&pick(&k, &idx_d, &idx_d));
        let cmd = pick(&c, &idx_m, &idx_d);
        let kmd = pick(&k, &idx_m, &idx_d);
        let inv = faer::Scale(1.0 / w0);
        let am = -llt.solve(&(&kmm + &cmd * &dm)) * inv;
        let av = -llt.solve(&(&cmm + &cmd * &dv));
        let ad = -llt.solve(&(&kmd + &cmd * &dd)) * inv;
        a.submatrix_mut(nm, 0, nm, nm).copy_from(&am);
        a.submatrix_mut(nm, nm, nm, nm).copy_from(&av);
        a.submatrix_mut(nm, 2 * nm, nm, nd).copy_from(&ad);
        a.submatrix_mut(2 * nm, 0, nd, nm).copy_from(&dm);
        a.submatrix_mut(2 * nm, nm, nd, nm).copy_from(&(dv * faer::Scale(w0)));
        a.submatrix_mut(2 * nm, 2 * nm, nd, nd).copy_from(&dd);
    }
    Ok(StateForm { a, n, nm, nd, ri, si, recover, w0 })
}

impl StateForm {
    /// `‖A‖∞`, the largest absolute row sum of the state matrix: the scale of the round-off in
    /// its eigenvalues (a backward-stable solver's eigenvalues are exact for a matrix within
    /// about `ε ‖A‖` of A).
    pub fn norm(&self) -> f64 {
        (0..self.a.nrows()).map(|i| (0..self.a.ncols()).map(|j| self.a[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max)
    }

    /// The state `x = (q_m, q̇_m / w0, q_d)` of reduced displacements `q` and velocities `v`; the
    /// condensed coordinates and the damped massless ones' velocities follow from the others
    /// and are not read.
    pub fn state_of(&self, q: &[f64], v: &[f64]) -> Vec<f64> {
        let (nm, nd) = (self.nm, self.nd);
        let mut x = vec![0.0; 2 * nm + nd];
        for (p, &g) in self.ri.iter().enumerate() {
            if p < nm {
                x[p] = q[g];
                x[nm + p] = v[g] / self.w0;
            } else {
                x[nm + p] = q[g];
            }
        }
        x
    }

    /// Reduced coordinates (re, im) of the state vector given entry by entry by `x`.
    pub fn coordinates(&self, x: impl Fn(usize) -> (f64, f64)) -> (Vec<f64>, Vec<f64>) {
        let (n, nm, nd) = (self.n, self.nm, self.nd);
        // q over the r set: (q_m, q_d) = (x[0..nm], x[2nm..])
        let nr = nm + nd;
        let mut qr_re = vec![0.0; nr];
        let mut qr_im = vec![0.0; nr];
        for i in 0..nm {
            (qr_re[i], qr_im[i]) = x(i);
        }
        for i in 0..nd {
            (qr_re[nm + i], qr_im[nm + i]) = x(2 * nm + i);
        }
        let mut re = vec![0.0; n];
        let mut im = vec![0.0; n];
        for (p, &g) in self.ri.iter().enumerate() {
            re[g] = qr_re[p];
            im[g] = qr_im[p];
        }
        if let Some(r) = &self.recover {
            for (p, &g) in self.si.iter().enumerate() {
                let (mut sr, mut sim) = (0.0, 0.0);
                for q in 0..nr {
                    sr += r[(p, q)] * qr_re[q];
                    sim += r[(p, q)] * qr_im[q];
                }
                re[g] = sr;
                im[g] = sim;
            }
        }
        (re, im)
    }
}
