//! Unit systems at the input/output boundary.
//!
//! whirl computes in SI (N, m, kg, s, rad) only. A model file says `units = "si"` or
//! `units = "us"`; in US customary units lengths are inches, forces pound-force, time seconds,
//! so the consistent mass unit is lbf·s²/in (≈ 175.127 kg), the unit the dissertation (Jafri 2007) and XLTRC use for
//! foundation masses, and densities may be given as weight densities (lbf/in³), as the dissertation
//! does. Speeds are always rpm at the boundary and frequencies are reported in Hz and cpm.

/// The highest speed whirl analyses, rpm (well above any rotor's).
pub const MAX_RPM: f64 = 1e7;

use serde::Serialize;

/// Metres per inch (exact by definition).
pub const INCH: f64 = 0.0254;
/// Newtons per pound-force (exact by definition).
pub const LBF: f64 = 4.448_221_615_260_5;
/// Standard gravity, m/s² (exact by definition; 386.0886 in/s², the dissertation rounds to 386.088).
pub const G0: f64 = 9.806_65;
/// The avoirdupois ounce (mass), kg.
pub const OUNCE: f64 = 0.028_349_523_125;

/// A speed an analysis accepts, rpm: finite, from 0 to [`MAX_RPM`]; `name` names it in the
/// error (the command line's option, the Python argument).
pub fn speed(name: &str, rpm: f64) -> crate::Result<f64> {
    if rpm.is_finite() && (0.0..=MAX_RPM).contains(&rpm) {
        Ok(rpm)
    } else {
        Err(crate::Error::invalid(name, crate::error::num(rpm), "must be a speed from 0 to 1e7 rpm"))
    }
}

/// rpm → rad/s.
pub fn rpm_to_rad(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}
/// rad/s → rpm (or cpm for a frequency).
pub fn rad_to_rpm(w: f64) -> f64 {
    w * 30.0 / std::f64::consts::PI
}

/// An absolute temperature as a file gives it (K, or °F in US units) in kelvin.
pub fn absolute_temperature_to_si(u: UnitSystem, t: f64) -> f64 {
    match u {
        UnitSystem::Si => t,
        UnitSystem::Us => (t - 32.0) / 1.8 + 273.15,
    }
}

/// The unit of an absolute temperature in `u`.
pub fn absolute_temperature_label(u: UnitSystem) -> &'static str {
    match u {
        UnitSystem::Si => "K",
        UnitSystem::Us => "°F",
    }
}

/// The two unit systems a model file may be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitSystem {
    /// N, m, kg, s
    Si,
    /// lbf, in, s (mass in lbf·s²/in)
    Us,
}

/// A physical quantity kind; `UnitSystem::to_si(kind)` is the factor from the file's unit to SI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// m or in
    Length,
    /// N or lbf
    Force,
    /// kg or lbf·s²/in
    Mass,
    /// mass density
    Density,
    /// weight density (force per volume)
    WeightDensity,
    /// modulus, stress, pressure
    Stress,
    /// translational stiffness, force/length
    Stiffness,
    /// translational damping, force·time/length
    Damping,
    /// moment stiffness, force·length/rad
    MomentStiffness,
    /// moment damping, force·length·time/rad
    MomentDamping,
    /// force/rad (translation-rotation coupling stiffness), equal to force·length/length
    CouplingStiffness,
    /// force·time/rad
    CouplingDamping,
    /// mass·length²
    Inertia,
    /// a dimensionless ratio (a taper, a loss factor)
    Ratio,
    /// unbalance, mass·eccentricity: kg·m or oz·in (the US balancing unit, not lbf·s²)
    Unbalance,
    /// coefficient of thermal expansion: 1/K or 1/°F
    ThermalExpansion,
    /// a temperature difference: K or °F (a rise, not an absolute temperature)
    TemperatureDifference,
}

impl UnitSystem {
    /// `"si"` or `"us"`, as written in a file.
    pub fn parse(s: &str) -> Option<UnitSystem> {
        match s {
            "si" => Some(UnitSystem::Si),
            "us" => Some(UnitSystem::Us),
            _ => None,
        }
    }

    /// Factor that converts a value in this system's unit of `q` to SI.
    pub fn to_si(self, q: Quantity) -> f64 {
        if q == Quantity::Ratio {
            return 1.0;
        }
        match self {
            UnitSystem::Si => 1.0,
            UnitSystem::Us => {
                let l = INCH;
                let f = LBF;
                let m = f / l; // lbf·s²/in in kg
                match q {
                    Quantity::Length => l,
                    Quantity::Force => f,
                    Quantity::Mass => m,
                    Quantity::Density => m / (l * l * l),
                    Quantity::WeightDensity => f / (l * l * l),
                    Quantity::Stress => f / (l * l),
                    Quantity::Stiffness => f / l,
                    Quantity::Damping => f / l,
                    Quantity::MomentStiffness => f * l,
                    Quantity::MomentDamping => f * l,
                    Quantity::CouplingStiffness => f,
                    Quantity::CouplingDamping => f,
                    Quantity::Inertia => m * l * l,
                    Quantity::Ratio => 1.0,
                    Quantity::Unbalance => OUNCE * l,
                    // 1 °F of difference is 5/9 K
                    Quantity::ThermalExpansion => 1.8,
                    Quantity::TemperatureDifference => 1.0 / 1.8,
                }
            }
        }
    }

    /// Short unit label of `q` in this system, for tables and plots.
    pub fn label(self, q: Quantity) -> &'static str {
        match (self, q) {
            (UnitSystem::Si, Quantity::Length) => "m",
            (UnitSystem::Us, Quantity::Length) => "in",
            (UnitSystem::Si, Quantity::Force) => "N",
            (UnitSystem::Us, Quantity::Force) => "lbf",
            (UnitSystem::Si, Quantity::Mass) => "kg",
            (UnitSystem::Us, Quantity::Mass) => "lbf·s²/in",
            (UnitSystem::Si, Quantity::Stress) => "Pa",
            (UnitSystem::Us, Quantity::Stress) => "psi",
            (UnitSystem::Si, Quantity::Stiffness) => "N/m",
            (UnitSystem::Us, Quantity::Stiffness) => "lbf/in",
            (UnitSystem::Si, Quantity::Damping) => "N·s/m",
            (UnitSystem::Us, Quantity::Damping) => "lbf·s/in",
            (UnitSystem::Si, Quantity::MomentStiffness) => "N·m/rad",
            (UnitSystem::Us, Quantity::MomentStiffness) => "lbf·in/rad",
            (UnitSystem::Si, Quantity::MomentDamping) => "N·m·s/rad",
            (UnitSystem::Us, Quantity::MomentDamping) => "lbf·in·s/rad",
            (UnitSystem::Si, Quantity::Unbalance) => "kg·m",
            (UnitSystem::Us, Quantity::Unbalance) => "oz·in",
            (UnitSystem::Si, Quantity::ThermalExpansion) => "1/K",
            (UnitSystem::Us, Quantity::ThermalExpansion) => "1/°F",
            (UnitSystem::Si, Quantity::TemperatureDifference) => "K",
            (UnitSystem::Us, Quantity::TemperatureDifference) => "°F",
            (UnitSystem::Si, _) => "SI",
            (UnitSystem::Us, _) => "US",
        }
    }

    /// The unit vibration amplitudes are shown in, and its size in metres: µm (SI) or mils
    /// (US, thousandths of an inch).
    pub fn vibration(self) -> (&'static str, f64) {
        match self {
            UnitSystem::Si => ("µm", 1e-6),
            UnitSystem::Us => ("mils", 1e-3 * INCH),
        }
    }

    /// Convert an SI value of `q` to this system's unit.
    pub fn from_si(self, q: Quantity, v: f64) -> f64 {
        v / self.to_si(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn us_mass_unit_is_lbf_s2_per_in() {
        // 1 lbf·s²/in = 4.4482216152605 N / 0.0254 m/s² = 175.126835... kg
        let m = UnitSystem::Us.to_si(Quantity::Mass);
        assert!((m - 175.126_835_246_476_4).abs() < 1e-9);
        // weight density 0.283 lbf/in³ of steel is 7833 kg/m³ after division by g
        let rho = 0.283 * UnitSystem::Us.to_si(Quantity::WeightDensity) / G0;
        assert!((rho - 7833.4).abs() < 0.5, "{rho}");
    }

    #[test]
    fn us_unbalance_is_ounce_inches() {
        // 1 oz·in = 0.028349523125 kg × 0.0254 m
        assert!((UnitSystem::Us.to_si(Quantity::Unbalance) - 7.200_778_873_75e-4).abs() < 1e-16);
    }

    #[test]
    fn rpm_round_trip() {
        assert!((rad_to_rpm(rpm_to_rad(1234.5)) - 1234.5).abs() < 1e-12);
        assert!((rpm_to_rad(60.0) - 2.0 * std::f64::consts::PI).abs() < 1e-15);
    }
}
