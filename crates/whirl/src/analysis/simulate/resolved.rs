//! The resolved band of a run: the part of a local-error estimate that lies in the modes the
//! time step resolves (theory manual §4.7).
//!
//! A rotor model's highest modes (a stiff interface spring against a small mass, the shortest
//! elements' shear modes) lie tens of kHz above anything a load or a friction joint drives;
//! the generalized-α rule with ρ∞ < 1 damps them within a few steps, but each time a joint
//! sticks or slips they ring, and their accelerations, `ω²` times their tiny displacements,
//! would dominate the error estimate `(β − 1/6) h² (a_{n+1} − a_n)` and drive the step down to
//! their period. The estimate is therefore measured on the undamped modes below the band's
//! cutoff: with `Φ_r` the mass-normalized modes of `(K_s, M)` (K_s the symmetric part of the
//! stiffness at the start speed, massless coordinates condensed exactly) with `ω ≤ 2π f_c`,
//! the error `e` counts as `Φ_r Φ_rᵀ M e`, its M-orthogonal projection on them.

use faer::{Mat, Par, Side};

use crate::assembly::Matrices;

/// The projection on the resolved modes (module docs).
pub(super) struct ResolvedBand {
    /// the massive coordinates (the rows of `phi`)
    massive: Vec<usize>,
    /// the resolved modes over the massive coordinates, mass-normalized, `n_m × r`
    phi: Mat<f64>,
    /// `M_mm Φ_r`
    mphi: Mat<f64>,
    /// modes kept and modes in all (massive coordinates)
    pub kept: usize,
    pub total: usize,
}

impl ResolvedBand {
    /// The modes of `mats` below `cutoff_hz` over the massive coordinates; `None` when every
    /// mode is below it (nothing to filter) or the undamped problem cannot be formed (a
    /// singular mass or massless stiffness), in which case the whole estimate counts.
    pub fn new(mats: &Matrices, massive: &[usize], cutoff_hz: f64) -> Option<ResolvedBand> {
        let n = mats.k.nrows();
        let nm = massive.len();
        let is_massive = {
            let mut v = vec![false; n];
            massive.iter().for_each(|&i| v[i] = true);
            v
        };
        let rest: Vec<usize> = (0..n).filter(|&i| !is_massive[i]).collect();
        let ks = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (mats.k[(i, j)] + mats.k[(j, i)]));
        let k = if rest.is_empty() { crate::solver::state::pick(&ks, massive, massive) } else { crate::solver::condense(&ks, massive, &rest).ok()?.0 };
        let m = crate::solver::state::pick(&mats.m, massive, massive);
        let m = Mat::<f64>::from_fn(nm, nm, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
        let llt = m.llt(Side::Lower).ok()?;
        // A = L⁻¹ K L⁻ᵀ, symmetric; its eigenvectors y give Φ = L⁻ᵀ y
        let l = llt.L().to_owned();
        let mut a = k;
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), a.as_mut(), Par::Seq);
        let mut at = a.transpose().to_owned();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l.as_ref(), at.as_mut(), Par::Seq);
        let a = Mat::<f64>::from_fn(nm, nm, |i, j| 0.5 * (at[(i, j)] + at[(j, i)]));
        let eig = a.self_adjoint_eigen(Side::Lower).ok()?;
        let w2_max = (2.0 * std::f64::consts::PI * cutoff_hz).powi(2);
        let s = eig.S();
        let keep: Vec<usize> = (0..nm).filter(|&i| s[i] <= w2_max).collect();
        if keep.len() == nm || !s.column_vector().iter().all(|x| x.is_finite()) {
            return None;
        }
        let mut phi = Mat::<f64>::from_fn(nm, keep.len(), |i, j| eig.U()[(i, keep[j])]);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
        let mphi = &m * &phi;
        Some(ResolvedBand { massive: massive.to_vec(), phi, mphi, kept: keep.len(), total: nm })
    }

    /// The largest entry of the projection `Φ_r Φ_rᵀ M e` of a reduced vector `e`.
    pub fn norm(&self, e: &[f64]) -> f64 {
        let em: Vec<f64> = self.massive.iter().map(|&g| e[g]).collect();
        let mut p = vec![0.0; em.len()];
        for k in 0..self.phi.ncols() {
            let eta: f64 =
                self.mphi.col(k).try_as_col_major().expect("an owned matrix's column is contiguous").as_slice().iter().zip(&em).map(|(a, b)| a * b).sum();
            for (p, f) in p.iter_mut().zip(self.phi.col(k).try_as_col_major().expect("an owned matrix's column is contiguous").as_slice()) {
                *p += f * eta;
            }
        }
        p.iter().fold(0.0, |m, x| m.max(x.abs()))
    }
}
