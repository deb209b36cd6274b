//! A single-degree-of-freedom model fitted to a measured frequency response function (Jafri
//! 2007, App. D, eq. D2: the foundation's modal K, C, M; theory manual §7).
//!
//! The model's receptance is `H(ω) = 1/(K − Mω² + iCω)`; its mobility `iω H` and accelerance
//! `−ω² H` (eq. D2 is `|A/F| = ω²/√((K − Mω²)² + (Cω)²)`). K, C, M > 0 are found by
//! Levenberg–Marquardt on their logarithms, minimizing the relative residuals
//! `(H_model − H_data)/|H_data|` (real and imaginary parts) when the data has a phase, or
//! `ln|H_model| − ln|H_data|` when it is a magnitude only, so that every frequency counts alike
//! whatever the response's size. The start: the natural frequency at the largest receptance, ζ
//! from the half-power width there, `C = 1/(|H|_max ω_n)`, `K = C ω_n/(2ζ)`, `M = K/ω_n²`.
//!
//! The intervals are 95 % confidence intervals from the Jacobian at the solution,
//! `cov = s² (JᵀJ)⁻¹` with `s² = Σr²/(m − 3)` (m residuals), on the logarithms and Student's t
//! with m − 3 degrees of freedom; the residual reported is `√(Σr²/m)`, the rms relative misfit.

// index loops keep the textbook form of the normal equations
#![allow(clippy::needless_range_loop)]

use faer::c64;
use faer::linalg::solvers::Solve;
use serde::Serialize;

/// What the response is per unit force.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FrfKind {
    /// displacement / force
    Receptance,
    /// velocity / force
    Mobility,
    /// acceleration / force (eq. D2)
    Accelerance,
}

impl FrfKind {
    /// `iω` raised to the power that turns receptance into this kind.
    fn factor(self, w: f64) -> c64 {
        match self {
            FrfKind::Receptance => c64::new(1.0, 0.0),
            FrfKind::Mobility => c64::new(0.0, w),
            FrfKind::Accelerance => c64::new(-w * w, 0.0),
        }
    }
}

/// The fitted model and how well it fits (module docs), SI.
#[derive(Clone, Debug, Serialize)]
pub struct FrfFit {
    /// the response kind fitted
    pub kind: FrfKind,
    /// stiffness K, N/m
    pub stiffness: f64,
    /// its 95 % interval
    pub stiffness_interval: [f64; 2],
    /// damping C, N·s/m
    pub damping: f64,
    /// its 95 % interval
    pub damping_interval: [f64; 2],
    /// mass M, kg
    pub mass: f64,
    /// its 95 % interval
    pub mass_interval: [f64; 2],
    /// natural frequency √(K/M)/2π, Hz
    pub natural_frequency_hz: f64,
    /// damping ratio C/(2√(KM))
    pub damping_ratio: f64,
    /// rms relative misfit
    pub residual: f64,
    /// the frequencies fitted, Hz
    pub frequency_hz: Vec<f64>,
    /// the model's |response| at them, SI
    pub fitted_magnitude: Vec<f64>,
    /// the model's phase at them, degrees
    pub fitted_phase_deg: Vec<f64>,
}

/// The model's response of `kind` at ω for (K, C, M).
fn model(kind: FrfKind, w: f64, p: [f64; 3]) -> c64 {
    kind.factor(w) / c64::new(p[0] - p[2] * w * w, p[1] * w)
}

/// The residuals (module docs) at parameters `ln p`.
fn residuals(kind: FrfKind, w: &[f64], data: &[c64], magnitude_only: bool, lp: [f64; 3]) -> Vec<f64> {
    let p = lp.map(f64::exp);
    let mut r = Vec::with_capacity(2 * w.len());
    for (wi, d) in w.iter().zip(data) {
        let h = model(kind, *wi, p);
        if magnitude_only {
            r.push(h.norm().ln() - d.norm().ln());
        } else {
            let e = (h - d) / d.norm();
            r.push(e.re);
            r.push(e.im);
        }
    }
    r
}

/// The Cholesky factor of the symmetric positive definite 3 × 3 matrix `a` (faer), `None` when
/// it is not positive definite.
fn cholesky(a: &[[f64; 3]; 3]) -> Option<faer::linalg::solvers::Llt<f64>> {
    faer::Mat::<f64>::from_fn(3, 3, |i, j| a[i][j]).llt(faer::Side::Lower).ok()
}

/// `x` with `a x = b` for the factor `a` of [`cholesky`].
fn solve(a: &faer::linalg::solvers::Llt<f64>, b: [f64; 3]) -> [f64; 3] {
    let x = a.solve(&faer::Mat::<f64>::from_fn(3, 1, |i, _| b[i]));
    [x[(0, 0)], x[(1, 0)], x[(2, 0)]]
}

/// The starting parameters (module docs) from the data converted to receptance.
fn start(kind: FrfKind, w: &[f64], data: &[c64]) -> Result<[f64; 3], String> {
    let rec: Vec<f64> = w.iter().zip(data).map(|(wi, d)| (*d / kind.factor(*wi)).norm()).collect();
    let k = (0..w.len()).max_by(|&i, &j| rec[i].total_cmp(&rec[j])).unwrap();
    let (wn, top) = (w[k], rec[k]);
    if !(top > 0.0 && wn > 0.0) {
        return Err("the response is zero".into());
    }
    // the half-power points, or the record's ends
    let half = top / std::f64::consts::SQRT_2;
    let lo = (0..k).rev().find(|&i| rec[i] < half).map(|i| w[i]).unwrap_or(w[0]);
    let hi = (k + 1..w.len()).find(|&i| rec[i] < half).map(|i| w[i]).unwrap_or(w[w.len() - 1]);
    let zeta = ((hi - lo) / (2.0 * wn)).clamp(1e-4, 0.5);
    let c = 1.0 / (top * wn);
    let kk = c * wn / (2.0 * zeta);
    Ok([kk, c, kk / (wn * wn)])
}

/// Fit the single-degree-of-freedom model of `kind` to the response `data` (complex; with
/// `magnitude_only` only its size counts) at `frequency_hz` (module docs).
pub fn fit_frf(kind: FrfKind, frequency_hz: &[f64], data: &[c64], magnitude_only: bool) -> Result<FrfFit, String> {
    let w: Vec<f64> = frequency_hz.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
    if w.len() < 4 {
        return Err(format!("{} frequencies are too few to fit three parameters; give at least 4", w.len()));
    }
    if let Some(i) = (0..w.len()).find(|&i| !(w[i] > 0.0) || !(data[i].norm() > 0.0)) {
        return Err(format!("row {} of the data has frequency {} Hz and |response| {}: both must be positive", i + 1, frequency_hz[i], data[i].norm()));
    }
    let mut lp = start(kind, &w, data)?.map(f64::ln);
    let cost = |lp: [f64; 3]| residuals(kind, &w, data, magnitude_only, lp).iter().map(|r| r * r).sum::<f64>();
    let jacobian = |lp: [f64; 3]| -> (Vec<f64>, Vec<[f64; 3]>) {
        let r0 = residuals(kind, &w, data, magnitude_only, lp);
        let mut j = vec![[0.0; 3]; r0.len()];
        let h = 1e-6;
        for p in 0..3 {
            let mut up = lp;
            up[p] += h;
            let mut dn = lp;
            dn[p] -= h;
            let (ru, rd) = (residuals(kind, &w, data, magnitude_only, up), residuals(kind, &w, data, magnitude_only, dn));
            for i in 0..r0.len() {
                j[i][p] = (ru[i] - rd[i]) / (2.0 * h);
            }
        }
        (r0, j)
    };
    let normal = |r: &[f64], j: &[[f64; 3]]| {
        let mut a = [[0.0; 3]; 3];
        let mut g = [0.0; 3];
        for (ri, ji) in r.iter().zip(j) {
            for p in 0..3 {
                g[p] += ji[p] * ri;
                for q in 0..3 {
                    a[p][q] += ji[p] * ji[q];
                }
            }
        }
        (a, g)
    };
    // Levenberg–Marquardt: the damped normal equations (JᵀJ + λ diag JᵀJ) δ = −Jᵀr, λ cut after
    // a step that lowers the cost and raised until one does; done when no step does or the
    // steps have become negligible
    let mut lambda = 1e-3;
    let mut c0 = cost(lp);
    'outer: for _ in 0..200 {
        let (r, j) = jacobian(lp);
        let (a, g) = normal(&r, &j);
        for _ in 0..30 {
            let mut damped = a;
            for p in 0..3 {
                damped[p][p] *= 1.0 + lambda;
                damped[p][p] += 1e-15;
            }
            let Some(factor) = cholesky(&damped) else { break 'outer };
            let step = solve(&factor, g.map(|v| -v));
            let trial = [lp[0] + step[0], lp[1] + step[1], lp[2] + step[2]];
            let c1 = cost(trial);
            if c1 < c0 {
                let negligible = step.iter().all(|s| s.abs() < 1e-13) || c0 - c1 <= 1e-16 * c0;
                lp = trial;
                c0 = c1;
                lambda = (lambda / 3.0).max(1e-12);
                if negligible || c0 <= 1e-30 {
                    break 'outer;
                }
                continue 'outer;
            }
            lambda *= 4.0;
        }
        break;
    }
    let (r, j) = jacobian(lp);
    let (a, _) = normal(&r, &j);
    let m = r.len();
    let s2 = c0 / (m as f64 - 3.0).max(1.0);
    let factor = cholesky(&a).ok_or("the fit is degenerate: the data cannot tell K, C and M apart")?;
    // the diagonal of (JᵀJ)⁻¹, column by column
    let cov: Vec<f64> = (0..3).map(|k| solve(&factor, std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 }))[k]).collect();
    let t = crate::analysis::decay::t975(m.saturating_sub(3));
    let p = lp.map(f64::exp);
    let interval = |k: usize| {
        let h = t * (s2 * cov[k]).max(0.0).sqrt();
        [(lp[k] - h).exp(), (lp[k] + h).exp()]
    };
    let fitted: Vec<c64> = w.iter().map(|wi| model(kind, *wi, p)).collect();
    Ok(FrfFit {
        kind,
        stiffness: p[0],
        stiffness_interval: interval(0),
        damping: p[1],
        damping_interval: interval(1),
        mass: p[2],
        mass_interval: interval(2),
        natural_frequency_hz: (p[0] / p[2]).sqrt() / (2.0 * std::f64::consts::PI),
        damping_ratio: p[1] / (2.0 * (p[0] * p[2]).sqrt()),
        residual: (c0 / m as f64).sqrt(),
        frequency_hz: frequency_hz.to_vec(),
        fitted_magnitude: fitted.iter().map(|h| h.norm()).collect(),
        fitted_phase_deg: fitted.iter().map(|h| h.im.atan2(h.re).to_degrees()).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact data of a known oscillator gives back its K, C and M, from the start the half-power
    /// rule finds; the magnitude alone does too.
    #[test]
    fn exact_data_gives_its_parameters() {
        let (k, c, m) = (48_000.0 * 175.1268, 21.83 * 175.1268, 0.16 * 175.1268);
        for kind in [FrfKind::Receptance, FrfKind::Mobility, FrfKind::Accelerance] {
            let f: Vec<f64> = (1..=200).map(|i| i as f64 * 1.0).collect();
            let data: Vec<c64> = f.iter().map(|fi| model(kind, 2.0 * std::f64::consts::PI * fi, [k, c, m])).collect();
            for magnitude_only in [false, true] {
                let fit = fit_frf(kind, &f, &data, magnitude_only).unwrap();
                for (got, want) in [(fit.stiffness, k), (fit.damping, c), (fit.mass, m)] {
                    assert!((got / want - 1.0).abs() < 1e-6, "{kind:?} magnitude only {magnitude_only}: {got} against {want}");
                }
            }
        }
    }
}
