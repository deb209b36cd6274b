//! Stick–slip friction at a shrink-fit interface: a Jenkins element, an elastic moment spring
//! `k_j` in series with a Coulomb slider of slip moment `M_s`, in two dimensions, in the
//! interface's rotating frame (the "realistic joint" that sticks below the slip limit, the
//! dissertation's Fig. 31 springs; theory manual §4.4).
//!
//! With the relative tilt `x = (α, β)` in the rotating frame and the slider position p (the
//! internal state), the moment is `M = k_j (x − p)` while `|k_j (x − p)| ≤ M_s` (stuck), and
//! the slider moves so that `|M| = M_s` with `ṗ ∥ (x − p)` otherwise (slipping).
//!
//! **Describing function** for a circular relative whirl of amplitude a at whirl frequency Ω
//! (steady state): with `a_s = M_s/k_j`, a stuck joint (`a ≤ a_s`) is the spring `k_j`; a
//! slipping one has its slider on a circle of radius `√(a² − a_s²)` with the spring deflection
//! (length a_s) perpendicular to it, so the moment has the in-phase part `M_s a_s/a` and the
//! tangential, dissipating part `M_s √(1 − (a_s/a)²)`:
//! `K_eq = k_j (a_s/a)²`, `C_eq = M_s √(1 − (a_s/a)²) / (a |Ω − ω|)` (a rotating damping).
//!
//! **Time domain**: each step follows the straight path from the last accepted relative tilt
//! to the new one, exactly (the spring stretches while stuck, and the stretch turns towards the
//! path as a tractrix once it reaches `a_s`: [`super::jenkins`]), so that a curved path taken
//! as its chords is second order in the step; the state is the slider and the tilt at the last
//! step. The tangent is `k_j I` stuck and the path's own derivative slipping.

use super::jenkins::{circle_moments, jenkins_step, moment_to_fixed_frame, to_rotating_frame, translational_force};
use super::{
    Coefficients, ConnectionLaw, ForceTangent, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, SlipMoment, SlipSummary, TimeContext,
    describing_coefficients,
};

/// Stick–slip interface coefficients, SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StickSlipInterface {
    /// the Jenkins spring k_j, N·m/rad
    pub moment_stiffness: f64,
    /// the slip moment M_s, N·m, constant or from the fit at speed
    pub friction_moment: SlipMoment,
    /// radial stiffness between the two stations, N/m
    pub translational_stiffness: f64,
    /// radial damping, N·s/m
    pub translational_damping: f64,
}

/// `model = "stick-slip"`: the slip moment (`friction_moment`, or `fit`) and a positive
/// `moment_stiffness`, the spring of the stuck joint.
pub const LAW: InterfaceLaw = InterfaceLaw {
    name: "stick-slip",
    // (moment_stiffness is required too: the check below says why)
    requires: &[InterfaceKey::SlipMoment],
    takes: &[InterfaceKey::SlipMoment, InterfaceKey::MomentStiffness],
    build: |p: &InterfaceParams| -> Result<std::sync::Arc<dyn ConnectionLaw>, LawInputError> {
        let k = p.moment_stiffness.unwrap_or(0.0);
        if !(k > 0.0) {
            return Err(LawInputError {
                key: Some(InterfaceKey::MomentStiffness),
                message: "a stick-slip interface needs a positive moment_stiffness (the elastic spring of the stuck joint)".into(),
            });
        }
        Ok(std::sync::Arc::new(StickSlipInterface {
            moment_stiffness: k,
            friction_moment: p.slip_moment.clone().unwrap_or_default(),
            translational_stiffness: p.translational_stiffness,
            translational_damping: p.translational_damping,
        }))
    },
};

impl StickSlipInterface {
    /// The slip amplitude `a_s = M_s / k_j` at the shaft's spin, rad.
    pub fn slip_amplitude(&self, spin: f64) -> f64 {
        self.friction_moment.at(spin) / self.moment_stiffness
    }

    /// The describing function at amplitude a, spin ω and rotating-frame slip rate
    /// `ν = |Ω − ω|`: `(K_eq, C_eq)` of the module docs.
    pub fn describing(&self, a: f64, spin: f64, nu: f64) -> (f64, f64) {
        let (radial, tangential) = circle_moments(self.moment_stiffness, self.friction_moment.at(spin), a);
        (radial / a, tangential / (a * nu))
    }
}

impl ConnectionLaw for StickSlipInterface {
    fn name(&self) -> &'static str {
        "stick-slip"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        // a joint without a slip moment (a fit that has lost contact) holds nothing, stuck or not
        let stuck = if self.friction_moment.at(ctx.spin) > 0.0 { self.moment_stiffness } else { 0.0 };
        describing_coefficients(ctx, self.translational_stiffness, self.translational_damping, stuck, |a, spin| {
            circle_moments(self.moment_stiffness, self.friction_moment.at(spin), a)
        })
    }

    fn whirl_dependent(&self) -> bool {
        true
    }

    fn amplitude_dependent(&self) -> bool {
        true
    }

    fn internal_states(&self) -> usize {
        // the slider, the relative tilt in the rotating frame at the last step
        4
    }

    fn circle_moments(&self, a: f64, spin: f64) -> Option<(f64, f64)> {
        Some(circle_moments(self.moment_stiffness, self.friction_moment.at(spin), a))
    }

    fn slip_summary(&self, spin: f64) -> Option<SlipSummary> {
        let a_s = self.slip_amplitude(spin);
        Some(SlipSummary {
            slip_moment: self.friction_moment.at(spin),
            stuck_stiffness: Some(self.moment_stiffness),
            first_slip: a_s,
            full_slip: a_s,
            slices: None,
            slices_converged: None,
            shear_lag: None,
        })
    }

    fn force(&self, ctx: &TimeContext, d: &[f64; 4], v: &[f64; 4], state: &[f64], next: &mut [f64]) -> ForceTangent {
        let mut ft = translational_force(self.translational_stiffness, self.translational_damping, d, v);
        let x = to_rotating_frame(ctx.angle, d);
        let ms = self.friction_moment.at_time(ctx.spin, ctx.time);
        let (m, slider, t) = jenkins_step(self.moment_stiffness, ms, [state[2], state[3]], x, [state[0], state[1]]);
        next[..2].copy_from_slice(&slider);
        next[2..4].copy_from_slice(&x);
        moment_to_fixed_frame(ctx.angle, m, t, &mut ft);
        ft
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The law's own time-domain force, driven around a circular relative whirl in the
    /// rotating frame, settles to the describing function's moments: the tangential part
    /// `M_s √(1 − (a_s/a)²)` and the in-phase part `M_s a_s / a`; below the slip amplitude it
    /// sticks and dissipates nothing.
    #[test]
    fn steady_circular_slip_gives_the_jenkins_moments() {
        let ms = 30.0;
        let law =
            StickSlipInterface { moment_stiffness: 2.0e4, friction_moment: SlipMoment::Constant(ms), translational_stiffness: 0.0, translational_damping: 0.0 };
        let a_s = law.slip_amplitude(100.0);
        for a in [0.5 * a_s, 1.5 * a_s, 4.0 * a_s] {
            let (spin, whirl) = (100.0, 40.0);
            let (radial, tangential) = super::super::steady_circle(&law, a, spin, whirl);
            let r = a_s / a;
            let (want_t, want_r) = if a <= a_s { (0.0, law.moment_stiffness * a) } else { (ms * (1.0 - r * r).sqrt(), ms * r) };
            assert!((tangential - want_t).abs() <= 2e-3 * ms, "a/a_s = {}: tangential {tangential} vs {want_t}", a / a_s);
            assert!((radial - want_r).abs() <= 2e-3 * ms.max(want_r), "a/a_s = {}: radial {radial} vs {want_r}", a / a_s);
            // and the describing function says the same
            let (keq, ceq) = law.describing(a, spin, spin - whirl);
            assert!((keq * a - want_r).abs() <= 1e-12 * want_r.max(1.0));
            assert!((ceq * a * (spin - whirl) - want_t).abs() <= 1e-12 * ms);
        }
    }
}
