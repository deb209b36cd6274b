//! Hysteretic friction at a shrink-fit interface (Jafri 2007, eq. 48–52).
//!
//! In the rotating frame `M = K α + C sgn(α̇) α`: the damping moment depends on the sign of
//! the slip rate, not its size, so the energy removed per cycle is
//! `E = 2πC [sgn(Ω − ω) |θf|² + sgn(Ω + ω) |θb|²]` (eq. 52), independent of the whirl
//! frequency. A mode at frequency Ω > 0 (the eigenvalue's imaginary part) whirls elliptically:
//! its slip is a forward circle θf, slipping at Ω − ω, and a backward one θb, slipping at
//! Ω + ω. Each sees its own equivalent viscous moment damping, `C/|Ω − ω|` and `C/(Ω + ω)`; in
//! the fixed frame, on (θx, θy) at the mode's frequency, that is the damping
//! `c_d = C [s_f + s_b]/(2Ω)` with the circulatory stiffness `K_θxθy = −K_θyθx = C [s_b − s_f]/2`,
//! `s_f = sgn(Ω − ω)`, `s_b = sgn(Ω + ω)` ([`hysteretic_factors`]; for one viscous C on both it is
//! C and C ω, the rotating damping of eq. 17–20). The analyses iterate each mode on its own Ω
//! ([`crate::analysis::modes::analyze`]). The signs are smoothed as `x/|x|` with `|x|` floored at
//! 1e-6 |Ω| (and 1e-12 rad/s), so that a mode exactly at its synchronous point stays finite.

use super::{Coefficients, ConnectionLaw, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, interface_coefficients};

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

/// Per unit hysteretic C, the fixed-frame damping and circulatory stiffness that give a motion
/// at frequency `|whirl|` (rad/s) its forward and backward slip their own equivalent viscous
/// damping, `C/|Ω − ω|` and `C/(Ω + ω)` at spin ω (module docs): `(c_d, k_J)` with
/// `c_d = (s_f + s_b)/(2Ω)`, `k_J = (s_b − s_f)/2`, to be applied as damping c_d on both
/// coordinates of the pair and stiffness `+k_J` (first row, second column), `−k_J` (second, first).
pub fn hysteretic_factors(whirl: f64, spin: f64) -> (f64, f64) {
    let nu = whirl.abs();
    let sf = (nu - spin) / slip_rate(nu, spin);
    let sb = (nu + spin) / slip_rate(nu, -spin);
    ((sf + sb) / (2.0 * nu.max(1e-12)), (sb - sf) / 2.0)
}

impl ConnectionLaw for HystereticInterface {
    fn name(&self) -> &'static str {
        "hysteretic"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let mut co = interface_coefficients(self.translational_stiffness, self.translational_damping, self.moment_stiffness, ctx.undamped);
        if let Some(w) = ctx.whirl.filter(|_| !ctx.undamped) {
            let (cd, kj) = hysteretic_factors(w, ctx.spin);
            let c = self.hysteretic_damping;
            co.c[2][2] += c * cd;
            co.c[3][3] += c * cd;
            co.k[2][3] += c * kj;
            co.k[3][2] -= c * kj;
        }
        co
    }

    fn whirl_dependent(&self) -> bool {
        self.hysteretic_damping > 0.0
    }
}
