//! Hysteretic friction at a shrink-fit interface (Jafri 2007, eq. 48–52).
//!
//! In the rotating frame `M = K α + C sgn(α̇) α`: the damping moment depends on the sign of
//! the slip rate, not its size, so the energy removed per cycle is
//! `E = 2πC [sgn(Ω − ω) |θf|² + sgn(Ω + ω) |θb|²]` (eq. 52), independent of the whirl
//! frequency. In a linear analysis a mode whirling at Ω (signed, > 0 forward) sees it as the
//! equivalent viscous moment damping `C / |Ω − ω|` with its circulatory stiffness; the analyses
//! iterate each mode on its own Ω ([`crate::analysis::modes::analyze`]). `|Ω − ω|` is floored at
//! 1e-6 |Ω| (and 1e-12 rad/s), so that a mode exactly at its synchronous point stays finite.

use super::{
    Coefficients, ConnectionLaw, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, add_rotating_moment_damping, interface_coefficients,
};

/// Hysteretic interface coefficients, SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HystereticInterface {
    /// K, N·m/rad
    pub moment_stiffness: f64,
    /// the hysteretic C of eq. 48–51, N·m/rad
    pub hysteretic_damping: f64,
    /// radial stiffness between the two stations, N/m
    pub translational_stiffness: f64,
    /// radial damping, N·s/m
    pub translational_damping: f64,
}

/// `model = "hysteretic"`: `hysteretic_damping` C, and `moment_stiffness` K if given.
pub const LAW: InterfaceLaw = InterfaceLaw {
    name: "hysteretic",
    requires: &[InterfaceKey::HystereticDamping],
    takes: &[InterfaceKey::HystereticDamping, InterfaceKey::MomentStiffness],
    build: |p: &InterfaceParams| -> Result<std::sync::Arc<dyn ConnectionLaw>, LawInputError> {
        Ok(std::sync::Arc::new(HystereticInterface {
            moment_stiffness: p.moment_stiffness.unwrap_or(0.0),
            hysteretic_damping: p.hysteretic_damping.unwrap_or(0.0),
            translational_stiffness: p.translational_stiffness,
            translational_damping: p.translational_damping,
        }))
    },
};

/// `|Ω − ω|` with the floor of the module docs.
pub fn slip_rate(whirl: f64, spin: f64) -> f64 {
    (whirl - spin).abs().max(1e-6 * whirl.abs()).max(1e-12)
}

impl ConnectionLaw for HystereticInterface {
    fn name(&self) -> &'static str {
        "hysteretic"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let mut co = interface_coefficients(self.translational_stiffness, self.translational_damping, self.moment_stiffness, ctx.undamped);
        if let Some(w) = ctx.whirl.filter(|_| !ctx.undamped) {
            add_rotating_moment_damping(&mut co, self.hysteretic_damping / slip_rate(w, ctx.spin), ctx.spin);
        }
        co
    }

    fn whirl_dependent(&self) -> bool {
        self.hysteretic_damping > 0.0
    }
}
