//! Coulomb friction at a shrink-fit interface (Jafri 2007, eq. 22–47; theory manual §4.3).
//!
//! In the interface's rotating frame the slip rate `(α̇, β̇)` is opposed by a moment of constant
//! magnitude `M_s`: `M = −M_s (α̇, β̇)/|(α̇, β̇)|`. Seen from the fixed frame with
//! `u = θ̇x + ω θy`, `v = θ̇y − ω θx` (the slip rate rotated back), `M_θx = −M_s u/√(u² + v²)`,
//! `M_θy = −M_s v/√(u² + v²)` (eq. 46–47).
//!
//! **Describing function.** For a circular relative whirl of amplitude a at whirl frequency Ω,
//! the slip in the rotating frame is a circle traversed at the rate `|Ω − ω|`, its velocity of
//! constant size `a |Ω − ω|` and always tangent; the friction moment is parallel to it, so the
//! law is exactly the viscous interface with `C_eq(a, Ω) = M_s / (a |Ω − ω|)` and no stiffness.
//!
//! **Time domain.** The sign function is regularized over a slip-rate scale
//! `ε = 1e-6 rad/s`: `M = −M_s s/√(|s|² + ε²)` with s the rotating-frame slip rate, so that the
//! tangent is finite; the scale is far below the slip rate of a whirling rotor (a relative tilt
//! of 1e-4 rad slipping at |Ω − ω| ≈ 100 rad/s is 1e-2 rad/s). The law saturates a few ε from
//! stick, where a full Newton step overshoots; the integrator's line search
//! ([`crate::analysis::simulate`]) is what keeps a sticking joint's steps at full size.
//!
//! A pure Coulomb joint sticks at small amplitude (a rigid joint), so it has no small-amplitude
//! linearization; the linear analyses need an amplitude, or the stick–slip law of
//! [`super::StickSlipInterface`], whose elastic spring is the stuck joint.

use super::{
    Coefficients, ConnectionLaw, ForceTangent, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, SlipMoment, SlipSummary, TimeContext,
    add_rotating_moment_damping, interface_coefficients, slip_rate,
};

/// The regularization scale of the slip rate in time integration, rad/s.
pub const SLIP_RATE_SCALE: f64 = 1e-6;

/// Coulomb interface coefficients, SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoulombInterface {
    /// the slip moment M_s = 4 μ p L R², N·m, constant or from the fit at speed
    pub friction_moment: SlipMoment,
    /// radial stiffness between the two stations, N/m
    pub translational_stiffness: f64,
    /// radial damping, N·s/m
    pub translational_damping: f64,
}

/// `model = "coulomb"`: the slip moment (`friction_moment`, or `fit`) and no moment stiffness.
pub const LAW: InterfaceLaw = InterfaceLaw {
    name: "coulomb",
    requires: &[InterfaceKey::SlipMoment],
    takes: &[InterfaceKey::SlipMoment],
    build: |p: &InterfaceParams| -> Result<std::sync::Arc<dyn ConnectionLaw>, LawInputError> {
        Ok(std::sync::Arc::new(CoulombInterface {
            friction_moment: p.slip_moment.clone().unwrap_or_default(),
            translational_stiffness: p.translational_stiffness,
            translational_damping: p.translational_damping,
        }))
    },
};

impl CoulombInterface {
    /// The describing function's equivalent moment damping `M_s / (a |Ω − ω|)`.
    pub fn equivalent_damping(&self, amplitude: f64, whirl: f64, spin: f64) -> f64 {
        self.friction_moment.at(spin) / (amplitude.max(1e-300) * slip_rate(whirl, spin))
    }
}

impl ConnectionLaw for CoulombInterface {
    fn name(&self) -> &'static str {
        "coulomb"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let mut co = interface_coefficients(self.translational_stiffness, self.translational_damping, 0.0, ctx.undamped);
        if let (Some(a), Some(w), false) = (ctx.amplitude, ctx.whirl, ctx.undamped) {
            add_rotating_moment_damping(&mut co, self.equivalent_damping(a, w, ctx.spin), ctx.spin);
        }
        co
    }

    fn whirl_dependent(&self) -> bool {
        true
    }

    fn amplitude_dependent(&self) -> bool {
        true
    }

    fn linear_at_small_amplitude(&self) -> bool {
        false
    }

    fn circle_moments(&self, _a: f64, spin: f64) -> Option<(f64, f64)> {
        Some((0.0, self.friction_moment.at(spin)))
    }

    fn slip_summary(&self, spin: f64) -> Option<SlipSummary> {
        let slip_moment = self.friction_moment.at(spin);
        Some(SlipSummary { slip_moment, stuck_stiffness: None, first_slip: 0.0, full_slip: 0.0, slices: None, slices_converged: None, shear_lag: None })
    }

    fn force(&self, ctx: &TimeContext, d: &[f64; 4], v: &[f64; 4], _state: &[f64], _next: &mut [f64]) -> ForceTangent {
        let mut ft = super::jenkins::translational_force(self.translational_stiffness, self.translational_damping, d, v);
        // slip rate in fixed-frame components: u = θ̇x + ω θy, v = θ̇y − ω θx
        let w = ctx.spin;
        let (u, vv) = (v[2] + w * d[3], v[3] - w * d[2]);
        let r = (u * u + vv * vv + SLIP_RATE_SCALE * SLIP_RATE_SCALE).sqrt();
        let ms = self.friction_moment.at_time(w, ctx.time);
        // the connection applies −f to station i: f is the moment M_s s/|s| of the slip direction
        ft.force[2] = ms * u / r;
        ft.force[3] = ms * vv / r;
        // ∂f/∂(u, v) = M_s (I − ŝŝᵀ)/r with the regularized r, and (u, v) = (θ̇ + ω J θ)
        let (jxx, jxy, jyy) = (ms * (r * r - u * u) / r.powi(3), -ms * u * vv / r.powi(3), ms * (r * r - vv * vv) / r.powi(3));
        ft.damping[2][2] = jxx;
        ft.damping[2][3] = jxy;
        ft.damping[3][2] = jxy;
        ft.damping[3][3] = jyy;
        // u depends on θy (+ω), v on θx (−ω)
        ft.stiffness[2][2] = -w * jxy;
        ft.stiffness[2][3] = w * jxx;
        ft.stiffness[3][2] = -w * jyy;
        ft.stiffness[3][3] = w * jxy;
        ft
    }
}
