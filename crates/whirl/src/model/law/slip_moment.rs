//! The slip moment of a friction interface: a constant, or from the interference fit at the
//! running speed (theory manual §4.6): `M_s(Ω) = 4 μ p(Ω) L R²` (Jafri 2007, eq. 40–43 with the
//! fit's contact pressure p from App. A), zero once the fit has lost contact. A fit may be
//! heated in time (the dissertation's heat-gun test, p. 21): one ring's temperature rise grows
//! at a constant rate from its fit-file value, `ΔT(t) = ΔT₀ + Ṫ t`, so that its free thermal
//! growth loosens (or tightens) the fit as a run goes on.

use std::sync::{Arc, Mutex};

use crate::fit::{FitModel, friction_moment_capacity};

/// Where a friction law's slip moment comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum SlipMoment {
    /// a fixed M_s, N·m
    Constant(f64),
    /// from a fit: interface `interface` (0-based) of `fit`, friction coefficient `mu`, axial
    /// contact length `length` (m); R is that interface's radius
    Fit {
        /// the rings and their interferences
        fit: Arc<FitModel>,
        /// which of its interfaces, 0-based
        interface: usize,
        /// friction coefficient μ
        mu: f64,
        /// axial contact length L, m
        length: f64,
        /// a ring heated in time, if one is
        heating: Option<Heating>,
        /// the last (spin, time) asked for and its M_s
        last: LastValue,
    },
}

/// A ring of a fit heated at a constant rate over a run (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heating {
    /// the ring, 0-based
    pub ring: usize,
    /// dΔT/dt, K/s
    pub rate: f64,
}

/// The last `(spin, time, M_s)` of a fit's slip moment: a time step asks for it at one spin in every
/// Newton iteration of every friction law, and the fit's solve costs more than the rest of the
/// law. Clones start empty; it never takes part in comparisons.
#[derive(Debug, Default)]
pub struct LastValue(Mutex<Option<(f64, f64, f64)>>);

impl Clone for LastValue {
    fn clone(&self) -> Self {
        LastValue::default()
    }
}

impl PartialEq for LastValue {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Default for SlipMoment {
    fn default() -> Self {
        SlipMoment::Constant(0.0)
    }
}

impl SlipMoment {
    /// M_s at the shaft's spin `spin` (rad/s), N·m, at the start of a run.
    pub fn at(&self, spin: f64) -> f64 {
        self.at_time(spin, 0.0)
    }

    /// M_s at the shaft's spin `spin` (rad/s) at time `t` (s) of a run, N·m: a heated ring's
    /// temperature rise is `ΔT₀ + Ṫ t` (module docs).
    pub fn at_time(&self, spin: f64, t: f64) -> f64 {
        match self {
            SlipMoment::Constant(m) => *m,
            SlipMoment::Fit { fit, interface, mu, length, heating, last } => {
                let t = if heating.is_some() { t } else { 0.0 };
                let mut last = last.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                if let Some((s, tl, m)) = *last
                    && s == spin
                    && tl == t
                {
                    return m;
                }
                let p = match heating {
                    Some(h) => {
                        let mut warm = FitModel::clone(fit);
                        warm.rings[h.ring].temperature_rise += h.rate * t;
                        warm.state(spin.abs()).pressure[*interface]
                    }
                    None => fit.state(spin.abs()).pressure[*interface],
                };
                let m = friction_moment_capacity(*mu, p.max(0.0), *length, fit.radius(*interface));
                *last = Some((spin, t, m));
                m
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::{FitInterface, Plane, Ring};

    /// A solid steel shaft (radius b) in a steel hub (b..c) whose hub is heated: the closed form
    /// (Lamé, one material, plane stress) `p = E δ_eff (c² − b²)/(2 b c²)` with the free thermal
    /// growth taken off the interference, `δ_eff = δ − α ΔT(t) b`, and `M_s = 4 μ p L b²`.
    #[test]
    fn a_heated_hub_loosens_as_the_closed_form() {
        let (b, c, e, delta, alpha, mu, l) = (0.03, 0.1, 2.0e11, 3e-5, 1.2e-5, 0.2, 0.05);
        let mut hub = Ring::new("hub", b, c, e, 0.3, 7800.0, 350e6, Some(l));
        hub.thermal_expansion = alpha;
        hub.temperature_rise = 10.0;
        let fit = FitModel {
            rings: vec![Ring::new("shaft", 0.0, b, e, 0.3, 7800.0, 350e6, None), hub],
            interfaces: vec![FitInterface { interference: delta, friction: Some(mu), contact_length: Some(l) }],
            plane: Plane::Stress,
        };
        let rate = 20.0;
        let m = SlipMoment::Fit { fit: Arc::new(fit), interface: 0, mu, length: l, heating: Some(Heating { ring: 1, rate }), last: Default::default() };
        for t in [0.0, 1.0, 3.3, 10.0, 20.0] {
            let d_eff = (delta - alpha * (10.0 + rate * t) * b).max(0.0);
            let p = e * d_eff * (c * c - b * b) / (2.0 * b * c * c);
            let want = 4.0 * mu * p * l * b * b;
            let got = m.at_time(0.0, t);
            assert!((got - want).abs() <= 1e-9 * want.max(1.0), "t = {t}: {got} against {want}");
        }
        assert_eq!(m.at_time(0.0, 20.0), 0.0, "contact lost once the hub has grown by the interference");
    }
}
