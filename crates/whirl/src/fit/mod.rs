//! Interference fits of N concentric rotating rings (Jafri 2007, App. A; theory manual §6).
//!
//! Each ring k (from the inside out, the innermost may be solid) obeys the plane-stress
//! rotating-annulus solution (Timoshenko & Goodier, *Theory of Elasticity*, §32; Jafri 2007, eq. A1–A2)
//! ```text
//! σr(r) = A − B/r² − (3 + ν)/8 ρω²r²
//! σt(r) = A + B/r² − (1 + 3ν)/8 ρω²r²
//! u(r)  = r/E (σt − ν σr) = r/E [(1 − ν)A + (1 + ν)B/r² − (1 − ν²)/8 ρω²r²]
//! ```
//! with B = 0 for a solid ring. Plane strain (long cylinders) is the same solution with
//! E' = E/(1 − ν²), ν' = ν/(1 − ν). The 2N constants follow from: free inner and outer
//! surfaces (σr = 0), and at each closed interface k of radius b continuous radial stress
//! σr_k(b) = σr_{k+1}(b) = −p_k and the radial interference u_{k+1}(b) − u_k(b) = δ_k (Jafri 2007,
//! eq. A7–A14 for N = 3). An interface whose pressure would be negative is **open**: both
//! faces are then free (σr = 0) and the rings on either side move separately; the contact set
//! is found by iterating until no open interface overlaps and no closed one pulls.
//!
//! The **fit at speed** of an interface is the static fit less the centrifugal growth
//! difference of the two rings rotating free (Jafri 2007, eq. A38):
//! `δ(ω) = δ0 − (u_{k+1,free}(b) − u_{k,free}(b))`; for a solid shaft in a ring of the same
//! material it is eq. A57, `δ(ω) = δ0 − (3 + ν)/(4E) ρω² Ri Ro²`. The **contact-loss speed** is
//! where p_k reaches zero, found by root finding in ω² (p is piecewise linear in ω²), so it is
//! exact for two rings: `ω = √(4Eδ0 / ((3 + ν)ρ Ri Ro²))`.
//!
//! A **uniform temperature rise** ΔT_k of ring k (from the temperature at which the
//! interferences are given, coefficient of expansion α_k) strains it without stress: its free
//! radial growth `α_k ΔT_k r` (plane stress; `(1 + ν) α ΔT r` in plane strain) adds to u, so that
//! an interface loses `(α_{k+1} ΔT_{k+1} − α_k ΔT_k) b` of its interference: the heated hub or
//! the aluminium sleeve that loosens a fit (Jafri 2007, the heat-gun test). The fit at speed
//! and the contact-loss speed include it.
//!
//! Plane stress is the default: the dissertation's rings are thin disks (a 5 in long disk on a
//! 2.5 in shaft, sleeves over 2 in wide disks), and its App. A works in plane stress.

use faer::Mat;
use faer::linalg::solvers::Solve;
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
/// The stress state assumed in the rings.
pub enum Plane {
    /// thin disks (σz = 0), the default
    Stress,
    /// long cylinders (εz = 0)
    Strain,
}

/// One ring, SI.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ring {
    /// its name (for reports)
    pub name: String,
    /// nominal inner radius (0: solid)
    pub inner_radius: f64,
    /// outer radius, m
    pub outer_radius: f64,
    /// Young's modulus, Pa
    pub e: f64,
    /// Poisson's ratio
    pub nu: f64,
    /// density, kg/m³
    pub rho: f64,
    /// yield stress, Pa
    pub yield_stress: f64,
    /// axial length, m, if given
    pub length: Option<f64>,
    /// coefficient of thermal expansion α, 1/K
    pub thermal_expansion: f64,
    /// uniform temperature rise ΔT from the temperature at which the interferences are given, K
    pub temperature_rise: f64,
}

impl Ring {
    /// A ring at the temperature its interferences are given at (no thermal growth).
    #[allow(clippy::too_many_arguments)]
    pub fn new(name: &str, inner_radius: f64, outer_radius: f64, e: f64, nu: f64, rho: f64, yield_stress: f64, length: Option<f64>) -> Ring {
        Ring { name: name.into(), inner_radius, outer_radius, e, nu, rho, yield_stress, length, thermal_expansion: 0.0, temperature_rise: 0.0 }
    }
}

/// The interface between ring k and k + 1, SI.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitInterface {
    /// radial interference at rest (nominal outer radius of the inner ring minus nominal inner
    /// radius of the outer one), m
    pub interference: f64,
    /// friction coefficient μ, for the Coulomb moment capacity
    pub friction: Option<f64>,
    /// axial contact length L, m, for the Coulomb moment capacity
    pub contact_length: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
/// Concentric rings and their fits, SI.
pub struct FitModel {
    /// rings from the inside out
    pub rings: Vec<Ring>,
    /// the interfaces between neighbouring rings, inside out
    pub interfaces: Vec<FitInterface>,
    /// plane stress or plane strain
    pub plane: Plane,
}

/// The solution at one speed.
#[derive(Clone, Debug)]
pub struct FitState {
    /// the speed, rad/s
    pub omega: f64,
    /// (A, B) per ring, SI
    pub constants: Vec<(f64, f64)>,
    /// interface pressures (≥ 0), Pa
    pub pressure: Vec<f64>,
    /// whether each interface is in contact
    pub closed: Vec<bool>,
}

/// Tapered-sleeve fit (Jafri 2007, eq. 1–2): radial interference `δR = (T/2)(S − D)` for taper T
/// (diametral change per length), sleeve reference S and measured position D.
pub fn tapered_sleeve(taper: f64, s: f64, d: f64) -> f64 {
    0.5 * taper * (s - d)
}

/// Coulomb friction moment capacity of an interface, `|M| = 4 μ p L R²` (theory manual §4,
/// Jafri 2007, eq. 40–43).
pub fn friction_moment_capacity(mu: f64, pressure: f64, length: f64, radius: f64) -> f64 {
    4.0 * mu * pressure * length * radius * radius
}

impl FitModel {
    /// Effective (E, ν) for the plane assumption.
    fn elastic(&self, k: usize) -> (f64, f64) {
        let r = &self.rings[k];
        match self.plane {
            Plane::Stress => (r.e, r.nu),
            Plane::Strain => (r.e / (1.0 - r.nu * r.nu), r.nu / (1.0 - r.nu)),
        }
    }

    /// Interface radius (nominal outer radius of the inner ring).
    pub fn radius(&self, k: usize) -> f64 {
        self.rings[k].outer_radius
    }

    fn solid(&self, k: usize) -> bool {
        k == 0 && self.rings[0].inner_radius == 0.0
    }

    /// Coefficients of σr_k(r) = cA·A + cB·B − s: returns (cA, cB, s).
    fn sr(&self, k: usize, r: f64, w: f64) -> (f64, f64, f64) {
        let (_, nu) = self.elastic(k);
        (1.0, -1.0 / (r * r), (3.0 + nu) / 8.0 * self.rings[k].rho * w * w * r * r)
    }

    /// Coefficients of u_k(r) = cA·A + cB·B − s; s holds the centrifugal term and, less, the free
    /// thermal growth of a uniform temperature rise, which strains the ring without stressing it:
    /// `α ΔT r` in plane stress, `(1 + ν) α ΔT r` in plane strain (εz = 0; Timoshenko & Goodier
    /// §150).
    fn u(&self, k: usize, r: f64, w: f64) -> (f64, f64, f64) {
        let (e, nu) = self.elastic(k);
        (r * (1.0 - nu) / e, (1.0 + nu) / (e * r), r * (1.0 - nu * nu) / (8.0 * e) * self.rings[k].rho * w * w * r * r - self.thermal_growth(k, r))
    }

    /// The free radial thermal growth of ring k at r: `α ΔT r` (plane stress) or `(1 + ν) α ΔT r`
    /// (plane strain).
    pub fn thermal_growth(&self, k: usize, r: f64) -> f64 {
        let ring = &self.rings[k];
        let strain = ring.thermal_expansion * ring.temperature_rise;
        match self.plane {
            Plane::Stress => strain * r,
            Plane::Strain => (1.0 + ring.nu) * strain * r,
        }
    }

    /// Stresses (σr, σt) of ring k at r for constants (A, B).
    pub fn stresses(&self, k: usize, r: f64, w: f64, ab: (f64, f64)) -> (f64, f64) {
        let (_, nu) = self.elastic(k);
        let rho = self.rings[k].rho;
        let inv = if r > 0.0 { ab.1 / (r * r) } else { 0.0 };
        (ab.0 - inv - (3.0 + nu) / 8.0 * rho * w * w * r * r, ab.0 + inv - (1.0 + 3.0 * nu) / 8.0 * rho * w * w * r * r)
    }

    /// Radial displacement of ring k at r.
    pub fn displacement(&self, k: usize, r: f64, w: f64, ab: (f64, f64)) -> f64 {
        let (ca, cb, s) = self.u(k, r, w);
        ca * ab.0 + if r > 0.0 { cb * ab.1 } else { 0.0 } - s
    }

    /// Solve with a given contact set and interferences.
    fn solve_set(&self, w: f64, closed: &[bool], delta: &[f64]) -> Vec<(f64, f64)> {
        let n = self.rings.len();
        let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
        let mut rhs = Mat::<f64>::zeros(2 * n, 1);
        let mut row = 0;
        let put = |a: &mut Mat<f64>, rhs: &mut Mat<f64>, row: &mut usize, terms: &[(usize, (f64, f64, f64), f64)], value: f64| {
            // Σ sign·(cA A_k + cB B_k − s) = value
            let mut r = value;
            for &(k, (ca, cb, s), sign) in terms {
                a[(*row, 2 * k)] += sign * ca;
                a[(*row, 2 * k + 1)] += sign * cb;
                r += sign * s;
            }
            rhs[(*row, 0)] = r;
            *row += 1;
        };
        if self.solid(0) {
            a[(row, 1)] = 1.0;
            row += 1;
        } else {
            let r0 = self.rings[0].inner_radius;
            put(&mut a, &mut rhs, &mut row, &[(0, self.sr(0, r0, w), 1.0)], 0.0);
        }
        for k in 0..n - 1 {
            let b = self.radius(k);
            if closed[k] {
                put(&mut a, &mut rhs, &mut row, &[(k, self.sr(k, b, w), 1.0), (k + 1, self.sr(k + 1, b, w), -1.0)], 0.0);
                put(&mut a, &mut rhs, &mut row, &[(k + 1, self.u(k + 1, b, w), 1.0), (k, self.u(k, b, w), -1.0)], delta[k]);
            } else {
                put(&mut a, &mut rhs, &mut row, &[(k, self.sr(k, b, w), 1.0)], 0.0);
                put(&mut a, &mut rhs, &mut row, &[(k + 1, self.sr(k + 1, b, w), 1.0)], 0.0);
            }
        }
        let c = self.rings[n - 1].outer_radius;
        put(&mut a, &mut rhs, &mut row, &[(n - 1, self.sr(n - 1, c, w), 1.0)], 0.0);
        let x = a.partial_piv_lu().solve(&rhs);
        (0..n).map(|k| (x[(2 * k, 0)], x[(2 * k + 1, 0)])).collect()
    }

    /// The state at ω (rad/s) with interferences `delta` (defaults to the model's).
    pub fn state_with(&self, w: f64, delta: &[f64]) -> FitState {
        self.state_forced(w, delta, None)
    }

    /// Signed pressure of interface k with k held closed (negative: it would pull, i.e. it
    /// has opened); the other interfaces take their own contact state.
    pub fn signed_pressure(&self, k: usize, w: f64) -> f64 {
        let d: Vec<f64> = self.interfaces.iter().map(|i| i.interference).collect();
        let st = self.state_forced(w, &d, Some(k));
        -self.stresses(k, self.radius(k), w, st.constants[k]).0
    }

    fn state_forced(&self, w: f64, delta: &[f64], forced: Option<usize>) -> FitState {
        let m = self.interfaces.len();
        let mut closed = vec![true; m];
        for _ in 0..4 * m + 4 {
            let ab = self.solve_set(w, &closed, delta);
            let mut changed = false;
            for k in (0..m).filter(|&k| Some(k) != forced) {
                let b = self.radius(k);
                if closed[k] {
                    let p = -self.stresses(k, b, w, ab[k]).0;
                    if p < 0.0 {
                        closed[k] = false;
                        changed = true;
                    }
                } else {
                    let overlap = delta[k] - (self.displacement(k + 1, b, w, ab[k + 1]) - self.displacement(k, b, w, ab[k]));
                    if overlap > 0.0 {
                        closed[k] = true;
                        changed = true;
                    }
                }
            }
            if !changed {
                let pressure = (0..m).map(|k| if closed[k] { (-self.stresses(k, self.radius(k), w, ab[k]).0).max(0.0) } else { 0.0 }).collect();
                return FitState { omega: w, constants: ab, pressure, closed };
            }
        }
        // the contact set cycles only through round-off at an interface exactly at p = 0
        let ab = self.solve_set(w, &closed, delta);
        let pressure = (0..m).map(|k| if closed[k] { (-self.stresses(k, self.radius(k), w, ab[k]).0).max(0.0) } else { 0.0 }).collect();
        FitState { omega: w, constants: ab, pressure, closed }
    }

    /// The contact's normal stiffness at interface k, Pa/m: the rise of its contact pressure per
    /// unit rise of its radial interference, every interface closed, at rest (Lamé: the rings'
    /// radial compliances in series; for a solid shaft in a hub of one material, plane stress,
    /// `E (c² − b²)/(2 b c²)`). The rings are linear, so the difference of two solves is exact.
    pub fn contact_stiffness(&self, k: usize) -> f64 {
        let closed = vec![true; self.interfaces.len()];
        let mut delta = vec![0.0; self.interfaces.len()];
        let b = self.radius(k);
        let p = |delta: &[f64]| -self.stresses(k, b, 0.0, self.solve_set(0.0, &closed, delta)[k]).0;
        let p0 = p(&delta);
        delta[k] = 1e-3 * b;
        (p(&delta) - p0) / (1e-3 * b)
    }

    /// The contact's tangential stiffness at interface k, Pa/m: the normal one scaled by
    /// Mindlin's ratio for the two rings' materials, `k_t/k_n = 4 G*/E*` with
    /// `1/E* = Σ (1 − ν²)/E` and `1/G* = Σ (2 − ν)/G` (Johnson 1985, §7.2; `2(1 − ν)/(2 − ν)`
    /// for one material).
    pub fn tangential_contact_stiffness(&self, k: usize) -> f64 {
        let pair = [&self.rings[k], &self.rings[k + 1]];
        let e_star: f64 = 1.0 / pair.iter().map(|r| (1.0 - r.nu * r.nu) / r.e).sum::<f64>();
        let g_star: f64 = 1.0 / pair.iter().map(|r| (2.0 - r.nu) * 2.0 * (1.0 + r.nu) / r.e).sum::<f64>();
        self.contact_stiffness(k) * 4.0 * g_star / e_star
    }

    /// The bending stiffness EI of what lies inside interface k (rings 0..=k, each
    /// `E π (r_o⁴ − r_i⁴)/4`), N·m².
    pub fn bending_stiffness_inside(&self, k: usize) -> f64 {
        self.rings[..=k].iter().map(|r| r.e * std::f64::consts::PI * (r.outer_radius.powi(4) - r.inner_radius.powi(4)) / 4.0).sum()
    }

    /// The state at speed `w` (rad/s) with the interferences as given.
    pub fn state(&self, w: f64) -> FitState {
        let d: Vec<f64> = self.interfaces.iter().map(|i| i.interference).collect();
        self.state_with(w, &d)
    }

    /// Free centrifugal growth of ring k (both faces traction-free) at r.
    pub fn free_growth(&self, k: usize, r: f64, w: f64) -> f64 {
        let single = FitModel { rings: vec![self.rings[k].clone()], interfaces: vec![], plane: self.plane };
        let ab = single.solve_set(w, &[], &[]);
        single.displacement(0, r, w, ab[0])
    }

    /// Fit at speed of interface k (Jafri 2007, eq. A38), radial.
    pub fn fit_at_speed(&self, k: usize, w: f64) -> f64 {
        let b = self.radius(k);
        self.interfaces[k].interference - (self.free_growth(k + 1, b, w) - self.free_growth(k, b, w))
    }

    /// Lowest speed (rad/s) at which interface k loses contact, searching up to `w_max`.
    pub fn contact_loss(&self, k: usize, w_max: f64) -> Option<f64> {
        let p = |w2: f64| self.signed_pressure(k, w2.max(0.0).sqrt());
        if p(0.0) <= 0.0 {
            return Some(0.0);
        }
        // bracket in ω², then regula falsi (Illinois) in ω²: exact in one step where p is
        // linear in ω²
        let mut hi = (w_max / 64.0).powi(2);
        let mut lo = 0.0;
        let (mut plo, mut phi) = (p(lo), p(hi));
        while phi > 0.0 {
            if hi >= w_max * w_max {
                return None;
            }
            lo = hi;
            plo = phi;
            hi = (hi * 4.0).min(w_max * w_max);
            phi = p(hi);
        }
        let infallible = |w2: f64| Ok::<f64, std::convert::Infallible>(p(w2));
        let Ok(((hi, _), _)) = crate::root::illinois(infallible, (hi, phi), (lo, plo), |neg, pos| (neg - pos).abs() <= 1e-14 * neg, 200);
        Some(hi.sqrt())
    }

    /// Lowest speed (rad/s) at which the fit at speed of interface k is down to `target`.
    pub fn speed_at_fit(&self, k: usize, target: f64, w_max: f64) -> Option<f64> {
        let f = |w2: f64| self.fit_at_speed(k, w2.sqrt()) - target;
        if f(0.0) <= 0.0 {
            return Some(0.0);
        }
        if f(w_max * w_max) > 0.0 {
            return None;
        }
        // δ(ω) − target is linear in ω²: the Illinois method's first secant step is exact
        let top = w_max * w_max;
        let g = |w2: f64| Ok::<f64, std::convert::Infallible>(f(w2));
        let Ok(((hi, _), _)) = crate::root::illinois(g, (top, f(top)), (0.0, f(0.0)), |neg, pos| (neg - pos).abs() <= 1e-15 * neg, 200);
        Some(hi.sqrt())
    }

    /// Equivalent stresses at r of ring k: (Tresca, von Mises), Pa.
    pub fn equivalent(&self, k: usize, r: f64, w: f64, ab: (f64, f64)) -> (f64, f64) {
        let (sr, st) = self.stresses(k, r, w, ab);
        let sz = match self.plane {
            Plane::Stress => 0.0,
            Plane::Strain => self.rings[k].nu * (sr + st),
        };
        let tresca = (sr - st).abs().max((st - sz).abs()).max((sz - sr).abs());
        let mises = (0.5 * ((sr - st).powi(2) + (st - sz).powi(2) + (sz - sr).powi(2))).sqrt();
        (tresca, mises)
    }

    /// Sample radii of ring k (21 points, the inner face at r = 0 for a solid ring).
    pub fn radii(&self, k: usize) -> Vec<f64> {
        let (a, b) = (self.rings[k].inner_radius, self.rings[k].outer_radius);
        (0..=20).map(|i| a + (b - a) * i as f64 / 20.0).collect()
    }

    /// Largest (Tresca, von Mises)/yield in ring k and the radius where von Mises peaks.
    pub fn max_equivalent(&self, k: usize, st: &FitState) -> (f64, f64, f64) {
        let y = self.rings[k].yield_stress;
        let mut best = (0.0f64, 0.0f64, 0.0f64);
        for r in self.radii(k) {
            let (t, m) = self.equivalent(k, r, st.omega, st.constants[k]);
            best.0 = best.0.max(t / y);
            if m / y > best.1 {
                best.1 = m / y;
                best.2 = r;
            }
        }
        best
    }

    /// At rest: the radial interference of interface `i` (others as given) at which ring `k`
    /// starts to yield by von Mises; `None` above 10 % of the interface radius.
    pub fn yield_interference(&self, i: usize, k: usize) -> Option<f64> {
        let base: Vec<f64> = self.interfaces.iter().map(|x| x.interference).collect();
        let g = |d: f64| {
            let mut dd = base.clone();
            dd[i] = d;
            self.max_equivalent(k, &self.state_with(0.0, &dd)).1 - 1.0
        };
        if g(0.0) >= 0.0 {
            return Some(0.0);
        }
        let dmax = 0.1 * self.radius(i);
        let gmax = g(dmax);
        if gmax <= 0.0 {
            return (gmax == 0.0).then_some(dmax);
        }
        let h = |d: f64| Ok::<f64, std::convert::Infallible>(g(d));
        let Ok(((lo, hi), _)) = crate::root::illinois(h, (0.0, g(0.0)), (dmax, gmax), |neg, pos| (neg - pos).abs() <= 1e-13 * dmax, 200);
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel(a: f64, b: f64) -> Ring {
        Ring::new("s", a, b, 200e9, 0.3, 7800.0, 350e6, None)
    }

    /// Lamé: a thick cylinder a..b under internal pressure p (modelled as a solid "plug" of
    /// negligible stiffness is awkward, so test the closed form through the constants):
    /// σr = p a²/(b² − a²) (1 − b²/r²), σt = p a²/(b² − a²) (1 + b²/r²).
    #[test]
    fn lame_from_constants() {
        let (a, b, p) = (0.05, 0.1, 50e6);
        let m = FitModel { rings: vec![steel(a, b)], interfaces: vec![], plane: Plane::Stress };
        let aa = p * a * a / (b * b - a * a);
        let ab = (aa, aa * b * b);
        for r in [a, 0.07, b] {
            let (sr, st) = m.stresses(0, r, 0.0, ab);
            assert!((sr - aa * (1.0 - b * b / (r * r))).abs() < 1e-6 * p);
            assert!((st - aa * (1.0 + b * b / (r * r))).abs() < 1e-6 * p);
        }
        assert!((m.stresses(0, a, 0.0, ab).0 + p).abs() < 1e-6 * p);
    }

    /// The contact stiffness of a solid shaft in a hub of one material (plane stress) is Lamé's
    /// `E (c² − b²)/(2 b c²)`; Mindlin's ratio is `2(1 − ν)/(2 − ν)`; a hollow shaft's EI is
    /// `E π (b⁴ − a⁴)/4`.
    #[test]
    fn contact_stiffness_is_lames() {
        let (b, c) = (0.03, 0.1);
        let m = FitModel {
            rings: vec![steel(0.0, b), steel(b, c)],
            interfaces: vec![FitInterface { interference: 3e-5, friction: None, contact_length: None }],
            plane: Plane::Stress,
        };
        let want = 200e9 * (c * c - b * b) / (2.0 * b * c * c);
        assert!((m.contact_stiffness(0) / want - 1.0).abs() < 1e-9, "{} vs {want}", m.contact_stiffness(0));
        assert!((m.tangential_contact_stiffness(0) / (want * 1.4 / 1.7) - 1.0).abs() < 1e-9);
        let hollow = FitModel { rings: vec![steel(0.01, b), steel(b, c)], ..m };
        let ei = 200e9 * std::f64::consts::PI * (b.powi(4) - 0.01f64.powi(4)) / 4.0;
        assert!((hollow.bending_stiffness_inside(0) / ei - 1.0).abs() < 1e-12);
    }

    #[test]
    fn tapered_sleeve_formula() {
        // Jafri 2007, eq. 2: δR = 0.02083 (1.596 − D) in with T = 1/24 (0.02083 is 1/48 rounded)
        let d = tapered_sleeve(1.0 / 24.0, 1.596, 1.54);
        assert!((d - (1.596 - 1.54) / 48.0).abs() < 1e-15);
        assert!((d / (0.02083 * (1.596 - 1.54)) - 1.0).abs() < 2e-4);
    }
}

/// Results of `whirl fit`, SI (lengths m, stresses and pressures Pa, moments N·m).
#[derive(Clone, Debug, Serialize)]
pub struct FitReport {
    /// plane stress or plane strain
    pub plane: Plane,
    /// per ring
    pub rings: Vec<RingReport>,
    /// per interface
    pub interfaces: Vec<InterfaceReport>,
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// per speed
    pub at_speed: Vec<SpeedReport>,
    /// across the rings at the `--stress-speed`
    pub stress_distribution: StressDistribution,
}

#[derive(Clone, Debug, Serialize)]
/// One ring of a fit report.
pub struct RingReport {
    /// its name
    pub name: String,
    /// inner radius, m
    pub inner_radius: f64,
    /// outer radius, m
    pub outer_radius: f64,
    /// at rest: radial interference of each interface (others as given) at which this ring
    /// starts to yield (von Mises); null when not below 10 % of the radius
    pub yield_interference: Vec<Option<f64>>,
    /// its coefficient of thermal expansion, 1/K
    pub thermal_expansion: f64,
    /// its uniform temperature rise from the temperature at which the interferences are given, K
    pub temperature_rise: f64,
}

#[derive(Clone, Debug, Serialize)]
/// One interface of a fit report.
pub struct InterfaceReport {
    /// 1-based, inside out
    pub index: usize,
    /// nominal radius, m
    pub radius: f64,
    /// radial interference at rest, m
    pub interference: f64,
    /// diametral interference at rest, m
    pub interference_diametral: f64,
    /// contact pressure at rest
    pub pressure: f64,
    /// the lowest speed at which contact is lost, rpm
    pub contact_loss_rpm: Option<f64>,
    /// Coulomb moment capacity 4 μ p L R² at rest, when friction and contact_length are given
    pub friction_moment_capacity: Option<f64>,
    /// speed at which the fit at speed is down to the `--fit-target`
    pub speed_at_fit_target_rpm: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
/// A fit at one speed.
pub struct SpeedReport {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// contact pressure of each interface, Pa
    pub pressure: Vec<f64>,
    /// fit at speed (Jafri 2007, eq. A38), radial and diametral
    pub fit: Vec<f64>,
    /// fit at speed, diametral, m
    pub fit_diametral: Vec<f64>,
    /// whether each interface is in contact
    pub contact: Vec<bool>,
    /// interface radius after assembly and spin (radius + displacement of the inner ring)
    pub assembled_radius: Vec<f64>,
    /// Coulomb moment capacity 4 μ p L R² of each interface, N·m
    pub friction_moment_capacity: Vec<Option<f64>>,
    /// equivalent stresses of each ring
    pub rings: Vec<RingStress>,
}

#[derive(Clone, Debug, Serialize)]
/// The stresses of one ring at one speed.
pub struct RingStress {
    /// its name
    pub name: String,
    /// largest Tresca stress over yield
    pub max_tresca_over_yield: f64,
    /// largest von Mises stress over yield
    pub max_von_mises_over_yield: f64,
    /// radius of the largest von Mises stress, m
    pub von_mises_max_at_radius: f64,
}

#[derive(Clone, Debug, Serialize)]
/// Stresses across the rings at one speed.
pub struct StressDistribution {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// per ring
    pub rings: Vec<RingDistribution>,
}

#[derive(Clone, Debug, Serialize)]
/// Stresses across one ring.
pub struct RingDistribution {
    /// its name
    pub name: String,
    /// sample radii, m
    pub radius: Vec<f64>,
    /// radial stress, Pa
    pub sigma_r: Vec<f64>,
    /// tangential stress, Pa
    pub sigma_t: Vec<f64>,
    /// von Mises stress, Pa
    pub von_mises: Vec<f64>,
}

/// Evaluate a fit model over `speeds_rpm`; `fit_target` (SI, m) asks for the speed at which
/// each fit is down to it; `stress_rpm` is the speed of the stress distribution.
///
/// An error when a number of the report is not finite (extreme inputs), naming what.
pub fn report(m: &FitModel, speeds_rpm: &[f64], fit_target: Option<f64>, stress_rpm: f64) -> crate::Result<FitReport> {
    let r = report_values(m, speeds_rpm, fit_target, stress_rpm);
    let bad = |what: &str| {
        Err(crate::Error::NoResult { analysis: "fit", why: format!("the {what} is not a finite number; check the rings' dimensions, moduli and densities") })
    };
    if r.interfaces.iter().any(|f| !(f.pressure.is_finite() && f.radius.is_finite() && f.friction_moment_capacity.is_none_or(f64::is_finite))) {
        return bad("pressure at rest");
    }
    for s in &r.at_speed {
        if s.pressure.iter().chain(&s.fit).chain(&s.assembled_radius).any(|x| !x.is_finite())
            || s.rings.iter().any(|x| !(x.max_von_mises_over_yield.is_finite() && x.max_tresca_over_yield.is_finite()))
        {
            return bad(&format!("result at {} rpm", s.speed_rpm));
        }
    }
    if r.stress_distribution.rings.iter().any(|x| x.sigma_r.iter().chain(&x.sigma_t).chain(&x.von_mises).any(|v| !v.is_finite())) {
        return bad("stress distribution");
    }
    Ok(r)
}

fn report_values(m: &FitModel, speeds_rpm: &[f64], fit_target: Option<f64>, stress_rpm: f64) -> FitReport {
    use crate::units::{rad_to_rpm, rpm_to_rad};
    let w_max = rpm_to_rad(1.0e6);
    let rest = m.state(0.0);
    let cap = |k: usize, press: f64| {
        let f = &m.interfaces[k];
        match (f.friction, f.contact_length) {
            (Some(mu), Some(len)) => Some(friction_moment_capacity(mu, press, len, m.radius(k))),
            _ => None,
        }
    };
    let rings = (0..m.rings.len())
        .map(|k| RingReport {
            name: m.rings[k].name.clone(),
            inner_radius: m.rings[k].inner_radius,
            outer_radius: m.rings[k].outer_radius,
            yield_interference: (0..m.interfaces.len()).map(|i| m.yield_interference(i, k)).collect(),
            thermal_expansion: m.rings[k].thermal_expansion,
            temperature_rise: m.rings[k].temperature_rise,
        })
        .collect();
    let interfaces = (0..m.interfaces.len())
        .map(|k| InterfaceReport {
            index: k + 1,
            radius: m.radius(k),
            interference: m.interfaces[k].interference,
            interference_diametral: 2.0 * m.interfaces[k].interference,
            pressure: rest.pressure[k],
            contact_loss_rpm: m.contact_loss(k, w_max).map(rad_to_rpm),
            friction_moment_capacity: cap(k, rest.pressure[k]),
            speed_at_fit_target_rpm: fit_target.and_then(|t| m.speed_at_fit(k, t, w_max)).map(rad_to_rpm),
        })
        .collect();
    let at_speed = speeds_rpm
        .iter()
        .map(|&rpm| {
            let w = rpm_to_rad(rpm);
            let st = m.state(w);
            let n = m.interfaces.len();
            SpeedReport {
                speed_rpm: rpm,
                pressure: st.pressure.clone(),
                fit: (0..n).map(|k| m.fit_at_speed(k, w)).collect(),
                fit_diametral: (0..n).map(|k| 2.0 * m.fit_at_speed(k, w)).collect(),
                contact: st.closed.clone(),
                assembled_radius: (0..n).map(|k| m.radius(k) + m.displacement(k, m.radius(k), w, st.constants[k])).collect(),
                friction_moment_capacity: (0..n).map(|k| cap(k, st.pressure[k])).collect(),
                rings: (0..m.rings.len())
                    .map(|k| {
                        let (t, v, r) = m.max_equivalent(k, &st);
                        RingStress { name: m.rings[k].name.clone(), max_tresca_over_yield: t, max_von_mises_over_yield: v, von_mises_max_at_radius: r }
                    })
                    .collect(),
            }
        })
        .collect();
    let ws = rpm_to_rad(stress_rpm);
    let st = m.state(ws);
    let dist = StressDistribution {
        speed_rpm: stress_rpm,
        rings: (0..m.rings.len())
            .map(|k| {
                let rs = m.radii(k);
                let s: Vec<(f64, f64)> = rs.iter().map(|&r| m.stresses(k, r, ws, st.constants[k])).collect();
                RingDistribution {
                    name: m.rings[k].name.clone(),
                    radius: rs.clone(),
                    sigma_r: s.iter().map(|x| x.0).collect(),
                    sigma_t: s.iter().map(|x| x.1).collect(),
                    von_mises: rs.iter().map(|&r| m.equivalent(k, r, ws, st.constants[k]).1).collect(),
                }
            })
            .collect(),
    };
    FitReport { plane: m.plane, rings, interfaces, speeds_rpm: speeds_rpm.to_vec(), at_speed, stress_distribution: dist }
}

/// At rest, the largest von Mises stress / yield of every ring as interface `i`'s interference
/// goes from 0 to `d_max` (SI), the others as given (Jafri 2007, Fig. A3, A4, A7): `(δ, [ratio per ring])`.
pub fn stress_versus_fit(m: &FitModel, i: usize, d_max: f64, points: usize) -> Vec<(f64, Vec<f64>)> {
    let base: Vec<f64> = m.interfaces.iter().map(|x| x.interference).collect();
    (0..=points)
        .map(|p| {
            let d = d_max * p as f64 / points as f64;
            let mut dd = base.clone();
            dd[i] = d;
            let st = m.state_with(0.0, &dd);
            (d, (0..m.rings.len()).map(|k| m.max_equivalent(k, &st).1).collect())
        })
        .collect()
}
