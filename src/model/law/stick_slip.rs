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
//! **Time domain**: a return map (backward Euler of the slider): the trial deflection
//! `e* = x − p_old` is kept when `k_j |e*| ≤ M_s`; otherwise it is scaled back to length `a_s`
//! and the slider moves to `x − e`. Exact for any step in the stuck and the steadily slipping
//! state; its tangent is `k_j I` (stuck) or `k_j (a_s/|e*|)(I − êêᵀ)` (slipping).

use super::{
    Coefficients, ConnectionLaw, ForceTangent, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, SlipMoment, TimeContext,
    add_rotating_moment_damping, interface_coefficients, slip_rate,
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
        let a_s = self.slip_amplitude(spin);
        if a <= a_s {
            return (self.moment_stiffness, 0.0);
        }
        let r = a_s / a;
        (self.moment_stiffness * r * r, self.friction_moment.at(spin) * (1.0 - r * r).sqrt() / (a * nu))
    }
}

impl ConnectionLaw for StickSlipInterface {
    fn name(&self) -> &'static str {
        "stick-slip"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let (k, c) = match (ctx.amplitude, ctx.whirl) {
            (Some(a), Some(w)) => self.describing(a, ctx.spin, slip_rate(w, ctx.spin)),
            _ => (self.moment_stiffness, 0.0),
        };
        let mut co = interface_coefficients(self.translational_stiffness, self.translational_damping, k, ctx.undamped);
        if !ctx.undamped && c > 0.0 {
            add_rotating_moment_damping(&mut co, c, ctx.spin);
        }
        co
    }

    fn whirl_dependent(&self) -> bool {
        true
    }

    fn amplitude_dependent(&self) -> bool {
        true
    }

    fn internal_states(&self) -> usize {
        2
    }

    fn force(&self, ctx: &TimeContext, d: &[f64; 4], v: &[f64; 4], state: &[f64], next: &mut [f64]) -> ForceTangent {
        let lin = interface_coefficients(self.translational_stiffness, self.translational_damping, 0.0, false);
        let mut ft = ForceTangent { stiffness: lin.k, damping: lin.c, ..Default::default() };
        for a in 0..2 {
            ft.force[a] = lin.k[a][a] * d[a] + lin.c[a][a] * v[a];
        }
        // the relative tilt in the rotating frame: x = R(−φ) θ
        let (c, s) = (ctx.angle.cos(), ctx.angle.sin());
        let x = [c * d[2] + s * d[3], -s * d[2] + c * d[3]];
        let e_trial = [x[0] - state[0], x[1] - state[1]];
        let len = e_trial[0].hypot(e_trial[1]);
        let (k, ms) = (self.moment_stiffness, self.friction_moment.at_time(ctx.spin, ctx.time));
        let a_s = ms / k;
        let (e, t) = if k * len <= ms {
            next[..2].copy_from_slice(&state[..2]);
            (e_trial, [[k, 0.0], [0.0, k]])
        } else {
            let n = [e_trial[0] / len, e_trial[1] / len];
            let e = [a_s * n[0], a_s * n[1]];
            next[0] = x[0] - e[0];
            next[1] = x[1] - e[1];
            let g = k * a_s / len;
            (e, [[g * (1.0 - n[0] * n[0]), -g * n[0] * n[1]], [-g * n[0] * n[1], g * (1.0 - n[1] * n[1])]])
        };
        // the moment back in the fixed frame, M = R(φ) k e, and the tangent R t Rᵀ
        let m = [k * e[0], k * e[1]];
        ft.force[2] = c * m[0] - s * m[1];
        ft.force[3] = s * m[0] + c * m[1];
        let r = [[c, -s], [s, c]];
        for i in 0..2 {
            for j in 0..2 {
                ft.stiffness[2 + i][2 + j] = (0..2).map(|p| (0..2).map(|q| r[i][p] * t[p][q] * r[j][q]).sum::<f64>()).sum();
            }
        }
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
            let mut state = [0.0, 0.0];
            let (mut tangential, mut radial) = (0.0, 0.0);
            let steps = 20_000;
            let dt = 6.0 * std::f64::consts::TAU / (spin - whirl) / steps as f64;
            for k in 0..=steps {
                let t = k as f64 * dt;
                // forward whirl at Ω in the fixed frame: θ = a (cos Ωt, sin Ωt)
                let th = [a * (whirl * t).cos(), a * (whirl * t).sin()];
                let ctx = TimeContext { rpm: 0.0, spin, angle: spin * t, time: t };
                let mut next = [0.0; 2];
                let ft = law.force(&ctx, &[0.0, 0.0, th[0], th[1]], &[0.0; 4], &state, &mut next);
                state = next;
                // in the rotating frame the slip turns backwards at ν = Ω − ω < 0: its direction
                // of motion is −(−sin, cos) of the slip angle
                let ang = (whirl - spin) * t;
                let (radial_dir, motion_dir) = ([ang.cos(), ang.sin()], [ang.sin(), -ang.cos()]);
                let (c, s) = ((spin * t).cos(), (spin * t).sin());
                let m = [c * ft.force[2] + s * ft.force[3], -s * ft.force[2] + c * ft.force[3]];
                radial = m[0] * radial_dir[0] + m[1] * radial_dir[1];
                tangential = m[0] * motion_dir[0] + m[1] * motion_dir[1];
            }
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
