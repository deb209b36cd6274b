//! Viscous friction at a shrink-fit interface (Jafri 2007, ch. III, eq. 17–20).
//!
//! In the interface's rotating frame the slip (α, β) is resisted by `M = K α + C α̇` (and the
//! same in β). Seen from the fixed frame, with ω the spin of station i's shaft:
//! ```text
//! M_θx = K θx + C (θ̇x + ω θy)
//! M_θy = K θy + C (θ̇y − ω θx)
//! ```
//! so the interface is a connection with moment stiffness K, moment damping C and the
//! speed-proportional circulatory stiffness `K_θxθy = +Cω`, `K_θyθx = −Cω` (the dissertation's
//! Tables 1–5). Its work per cycle (eq. 21) is negative for forward whirl below the spin: the
//! source of the instability above the first forward critical speed.

use super::{
    Coefficients, ConnectionLaw, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, add_rotating_moment_damping, interface_coefficients,
};

/// Viscous interface coefficients, SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ViscousInterface {
    /// K, N·m/rad
    pub moment_stiffness: f64,
    /// C, N·m·s/rad
    pub moment_damping: f64,
    /// radial stiffness between the two stations, N/m
    pub translational_stiffness: f64,
    /// radial damping, N·s/m (not rotating: no cross-coupling)
    pub translational_damping: f64,
}

/// `model = "viscous"` (the default): `moment_damping` C, and `moment_stiffness` K if given.
pub const LAW: InterfaceLaw = InterfaceLaw {
    name: "viscous",
    requires: &[InterfaceKey::MomentDamping],
    takes: &[InterfaceKey::MomentDamping, InterfaceKey::MomentStiffness],
    build: |p: &InterfaceParams| -> Result<std::sync::Arc<dyn ConnectionLaw>, LawInputError> {
        Ok(std::sync::Arc::new(ViscousInterface {
            moment_stiffness: p.moment_stiffness.unwrap_or(0.0),
            moment_damping: p.moment_damping.unwrap_or(0.0),
            translational_stiffness: p.translational_stiffness,
            translational_damping: p.translational_damping,
        }))
    },
};

impl ConnectionLaw for ViscousInterface {
    fn name(&self) -> &'static str {
        "viscous"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let mut co = interface_coefficients(self.translational_stiffness, self.translational_damping, self.moment_stiffness, ctx.undamped);
        if !ctx.undamped {
            add_rotating_moment_damping(&mut co, self.moment_damping, ctx.spin);
        }
        co
    }

    fn moment_coefficients(&self) -> Option<(f64, f64)> {
        Some((self.moment_damping, self.moment_stiffness))
    }

    fn with_moment_coefficients(&self, c: f64, k: f64) -> Option<std::sync::Arc<dyn ConnectionLaw>> {
        Some(std::sync::Arc::new(ViscousInterface { moment_damping: c, moment_stiffness: k, ..self.clone() }))
    }
}
