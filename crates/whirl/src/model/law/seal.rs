//! A plain annular liquid seal computed from its geometry (theory manual §3.5): Childs' short-seal
//! solution of the bulk-flow equations with Hirs' turbulent friction (Childs 1983, "Dynamic
//! analysis of turbulent annular seals based on Hirs' lubrication equation", J. Lubr. Tech. 105,
//! 429–436; Childs 1993, *Turbomachinery Rotordynamics*, §4.3).
//!
//! A seal of radius R, length L and radial clearance C passes a liquid of density ρ and kinematic
//! viscosity ν under the pressure drop ΔP. Its mean axial velocity V follows from
//! `ΔP = (1 + ξ + 2σ) ρ V²/2` with ξ the inlet loss and `σ = λ L / C` the friction loss, Hirs'
//! friction factor being `λ = n₀ Rₐ^m₀ (1 + 1/(4b²))^((1+m₀)/2)`, `Rₐ = 2 V C / ν`,
//! `b = V/(R ω)` (the fluid turning at half the shaft speed, Rω/2, through the whole seal).
//! With `T = L/V`, `β = 1/(1 + 4b²)`, `B = 1 + 4b²β(1 + m₀)`, `E = (1 + ξ)/(2(1 + ξ + Bσ))`,
//!
//! ```text
//! μ₀ = 2σ² E (1 − m₀)/(1 + ξ + 2σ)
//! μ₁ = 2σ²/(1 + ξ + 2σ) · (E/σ + (B/2)(1/6 + E))
//! μ₂ = σ (1/6 + E)/(1 + ξ + 2σ)
//! ```
//!
//! the seal's reaction on the rotor is `−(f_x, f_y)` with
//! `f = [K k; −k K] q + [C c; −c C] q̇ + M q̈` and, `K₀ = π R ΔP / λ`,
//!
//! ```text
//! K = K₀ (μ₀ − μ₂ ω²T²/4)    k = K₀ μ₁ ωT/2
//! C = K₀ μ₁ T                c = K₀ μ₂ ωT²
//! M = K₀ μ₂ T²
//! ```
//!
//! so that the whirl-frequency ratio `k/(Cω)` is ½. K₀ μ₀ is the Lomakin stiffness: the axial
//! pressure profile steepens on the narrow side of an eccentric rotor. ω is signed (the shaft's
//! spin, x towards y): k and c change sign with it. The solution is for short seals (L/D up to
//! about ½, where the circumferential pressure gradient is negligible) and turbulent flow;
//! [`AnnularSeal::state`] refuses a laminar one (Rₐ below 2000).

use super::{Coefficients, ConnectionLaw, LinearContext};

/// The axial Reynolds number below which the flow is not turbulent and Hirs' law does not hold.
pub const MIN_AXIAL_REYNOLDS: f64 = 2000.0;

/// A plain annular liquid seal (module docs), SI.
#[derive(Clone, Debug, PartialEq)]
pub struct AnnularSeal {
    /// rotor radius R, m
    pub radius: f64,
    /// seal length L, m
    pub length: f64,
    /// radial clearance C, m
    pub clearance: f64,
    /// pressure drop across the seal ΔP, Pa
    pub pressure_drop: f64,
    /// liquid density ρ, kg/m³
    pub density: f64,
    /// dynamic viscosity, Pa·s
    pub viscosity: f64,
    /// inlet loss coefficient ξ
    pub inlet_loss: f64,
    /// Hirs' friction constants n₀ and m₀ (`λ = n₀ Rₐ^m₀ …`)
    pub friction: (f64, f64),
}

/// The seal's flow and coefficients at one speed (module docs), SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SealState {
    /// mean axial velocity V, m/s
    pub axial_velocity: f64,
    /// leakage 2πRCV, m³/s
    pub leakage: f64,
    /// axial Reynolds number Rₐ = 2VC/ν
    pub axial_reynolds: f64,
    /// Hirs' friction factor λ
    pub friction_factor: f64,
    /// direct stiffness K, N/m
    pub k_direct: f64,
    /// cross-coupled stiffness k, N/m
    pub k_cross: f64,
    /// direct damping C, N·s/m
    pub c_direct: f64,
    /// cross-coupled damping c, N·s/m
    pub c_cross: f64,
    /// added mass M, kg
    pub mass: f64,
}

impl SealState {
    /// The whirl-frequency ratio `k/(C ω)` at spin ω (½ for this solution), `None` at rest.
    pub fn whirl_frequency_ratio(&self, spin: f64) -> Option<f64> {
        (spin != 0.0).then(|| self.k_cross / (self.c_direct * spin))
    }
}

impl AnnularSeal {
    /// Hirs' friction factor λ at axial velocity `v` and spin `omega` (module docs).
    fn friction_factor(&self, v: f64, omega: f64) -> f64 {
        let (n0, m0) = self.friction;
        let ra = 2.0 * v * self.clearance * self.density / self.viscosity;
        // 1/(4b²) = (Rω/(2V))²
        let swirl = (self.radius * omega / (2.0 * v)).powi(2);
        n0 * ra.powf(m0) * (1.0 + swirl).powf((1.0 + m0) / 2.0)
    }

    /// The pressure the seal needs to pass axial velocity `v`: `(1 + ξ + 2σ) ρ V²/2`.
    fn pressure_for(&self, v: f64, omega: f64) -> f64 {
        let sigma = self.friction_factor(v, omega) * self.length / self.clearance;
        (1.0 + self.inlet_loss + 2.0 * sigma) * self.density * v * v / 2.0
    }

    /// The flow and the coefficients at spin `omega` (rad/s), or why there are none (a laminar
    /// flow).
    pub fn state(&self, omega: f64) -> Result<SealState, String> {
        // the pressure needed grows monotonically with V (σ falls as V^m₀, m₀ > −1): bisect
        // between rest and the velocity without friction
        let (mut lo, mut hi) = (0.0, (2.0 * self.pressure_drop / (self.density * (1.0 + self.inlet_loss))).sqrt());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.pressure_for(mid, omega) < self.pressure_drop {
                lo = mid
            } else {
                hi = mid
            }
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        let v = 0.5 * (lo + hi);
        let ra = 2.0 * v * self.clearance * self.density / self.viscosity;
        if ra < MIN_AXIAL_REYNOLDS {
            return Err(format!(
                "the flow through the seal is laminar (axial Reynolds number 2VC/ν = {ra:.0}, below {MIN_AXIAL_REYNOLDS:.0}): the turbulent bulk-flow solution does not apply; raise the pressure drop or the clearance, or give the seal's coefficients in a table"
            ));
        }
        let (_, m0) = self.friction;
        let lambda = self.friction_factor(v, omega);
        let sigma = lambda * self.length / self.clearance;
        let xi = self.inlet_loss;
        // 4b² β = 4b²/(1 + 4b²) = 1/(1 + 1/(4b²)), finite at rest
        let b4beta = 1.0 / (1.0 + (self.radius * omega / (2.0 * v)).powi(2));
        let bb = 1.0 + b4beta * (1.0 + m0);
        let e = (1.0 + xi) / (2.0 * (1.0 + xi + bb * sigma));
        let den = 1.0 + xi + 2.0 * sigma;
        let mu0 = 2.0 * sigma * sigma * e * (1.0 - m0) / den;
        let mu1 = 2.0 * sigma * sigma / den * (e / sigma + bb / 2.0 * (1.0 / 6.0 + e));
        let mu2 = sigma * (1.0 / 6.0 + e) / den;
        let t = self.length / v;
        let k0 = std::f64::consts::PI * self.radius * self.pressure_drop / lambda;
        let wt = omega * t;
        Ok(SealState {
            axial_velocity: v,
            leakage: 2.0 * std::f64::consts::PI * self.radius * self.clearance * v,
            axial_reynolds: ra,
            friction_factor: lambda,
            k_direct: k0 * (mu0 - mu2 * wt * wt / 4.0),
            k_cross: k0 * mu1 * wt / 2.0,
            c_direct: k0 * mu1 * t,
            c_cross: k0 * mu2 * wt * t,
            mass: k0 * mu2 * t * t,
        })
    }
}

impl ConnectionLaw for AnnularSeal {
    fn name(&self) -> &'static str {
        "annular seal"
    }

    fn has_mass(&self) -> bool {
        true
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        // a laminar flow is refused before any analysis (`check`)
        match self.state(ctx.spin) {
            Ok(s) => Coefficients::axisymmetric(s.k_direct, s.k_cross, s.c_direct, s.c_cross, s.mass, ctx.undamped),
            Err(_) => Coefficients::default(),
        }
    }

    fn check(&self, spin: f64) -> Result<(), String> {
        self.state(spin).map(|_| ())
    }

    fn computed_from(&self) -> Option<super::Geometry> {
        Some(super::Geometry::AnnularSeal)
    }

    fn seal_state(&self, spin: f64) -> Option<Result<SealState, String>> {
        Some(self.state(spin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Kanki & Kawakami's (1984) short water seal (R 100 mm, L 40 mm, C 0.5 mm, 2000 rpm,
    /// ΔP 9.8 bar, water at 25.6 °C), whose measured leakage is 9047 cm³/s.
    fn kanki() -> AnnularSeal {
        AnnularSeal {
            radius: 0.1,
            length: 0.04,
            clearance: 5e-4,
            pressure_drop: 9.8e5,
            density: 995.5,
            viscosity: 7.888e-4,
            inlet_loss: 0.1,
            friction: (0.066, -0.25),
        }
    }

    /// The velocity found passes the pressure drop, and the coefficients keep the solution's
    /// identities: k/(Cω) = ½, c = M ω (c = K₀μ₂ωT², M = K₀μ₂T²), no cross-coupling at rest,
    /// k and c odd in ω.
    #[test]
    fn flow_balances_and_coefficients_keep_their_identities() {
        let s = kanki();
        let w = 2000.0 * std::f64::consts::PI / 30.0;
        let st = s.state(w).unwrap();
        assert!((s.pressure_for(st.axial_velocity, w) / s.pressure_drop - 1.0).abs() < 1e-12);
        assert!((st.whirl_frequency_ratio(w).unwrap() - 0.5).abs() < 1e-12);
        assert!((st.c_cross - st.mass * w).abs() < 1e-12 * st.c_cross);
        let back = s.state(-w).unwrap();
        assert!((back.k_cross + st.k_cross).abs() < 1e-9 * st.k_cross && (back.c_cross + st.c_cross).abs() < 1e-9 * st.c_cross);
        assert_eq!(back.k_direct, st.k_direct);
        let rest = s.state(0.0).unwrap();
        assert!(rest.k_cross == 0.0 && rest.c_cross == 0.0 && rest.k_direct > 0.0 && rest.mass > 0.0);
    }

    #[test]
    fn a_laminar_seal_is_refused() {
        let s = AnnularSeal { pressure_drop: 1e2, viscosity: 0.05, ..kanki() };
        assert!(s.state(100.0).unwrap_err().contains("laminar"));
    }
}
