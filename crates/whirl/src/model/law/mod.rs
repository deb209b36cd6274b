//! The connection-law seam: how a connection between two stations (or a station and ground)
//! acts on their relative motion.
//!
//! A connection joins station i to station j (j = 0: ground). On the relative coordinates
//! `Δ = (x, y, θx, θy)_i − (x, y, θx, θy)_j` it applies the generalized force `−f` to i and
//! `+f` to j (Jafri, Texas A&M, 2007, eq. 60; theory manual `docs/theory.md` §3). A
//! [`ConnectionLaw`] says what `f` is:
//!
//! - for the **linear analyses** (modes, Campbell, threshold) its coefficients
//!   `f = K Δ + C Δ̇` at a speed and, for laws whose damping depends on the whirl frequency
//!   (hysteretic friction), at a mode's signed whirl frequency Ω ([`ConnectionLaw::linear`]);
//! - for a **time integrator** its force and tangent as functions of the relative displacement,
//!   velocity and internal state ([`ConnectionLaw::force`]). A linear law gets this from its
//!   coefficients; a nonlinear one (Coulomb friction, a stick–slip slider) overrides it.
//!
//! Every coordinate here is physical: `(x, y, θx, θy)` with θ the rotation-vector components
//! (θy = dx/dz, θx = −dy/dz).
//!
//! An interface (friction) law also describes itself to the model file: its `model = "…"` name,
//! the keys of the `[[interface]]` table it requires and takes, and how it is built from their
//! values, checked ([`InterfaceLaw`]). Adding one is a file in this folder that implements the
//! trait and declares its [`InterfaceLaw`], plus its line in [`INTERFACE_LAWS`].

use std::fmt::Debug;

use super::table::SpeedTable;

mod coulomb;
mod film_table;
mod hysteretic;
mod jenkins;
mod journal;
mod labyrinth;
mod micro_slip;
mod reynolds;
mod seal;
mod slip_moment;
mod stick_slip;
mod tabulated;
mod viscous;

pub use coulomb::CoulombInterface;
pub use film_table::{COEFFICIENT_TOLERANCE, GRID_TOLERANCE, TABLE_STEP};
pub use hysteretic::{HystereticInterface, hysteretic_factors, slip_rate};
pub use journal::{FilmModel, JournalBearing, JournalState, MAX_ECCENTRICITY, PadSupport};
pub use labyrinth::{BLASIUS, CavityTemperature, Flow, Gas, LabyrinthSeal, LabyrinthState, Teeth, UNIVERSAL_GAS_CONSTANT};
pub use micro_slip::{Contact, MAX_SLICES, MicroSlipInterface, SLICE_TOLERANCE, Slice};
pub use reynolds::{Grid, Pad};
pub use seal::{AnnularSeal, MIN_AXIAL_REYNOLDS, SealState};
pub use slip_moment::{Heating, SlipMoment};
pub use stick_slip::StickSlipInterface;
pub use tabulated::Tabulated;
pub use viscous::ViscousInterface;

/// A key of an `[[interface]]` table that an interface law may take, beside the translational
/// stiffness and damping every interface takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InterfaceKey {
    /// `moment_stiffness`, N·m/rad
    MomentStiffness,
    /// `moment_damping`, N·m·s/rad
    MomentDamping,
    /// `hysteretic_damping`, N·m/rad
    HystereticDamping,
    /// the slip moment: `friction_moment` (N·m) or `fit = "FILE"` (from the fit at speed)
    SlipMoment,
    /// `tangential_ratio`: a fit contact's tangential over normal stiffness (micro-slip; default
    /// Mindlin's `4G*/E*`)
    TangentialRatio,
}

impl InterfaceKey {
    /// Every key, in the order of the messages.
    pub const ALL: [InterfaceKey; 5] =
        [InterfaceKey::MomentStiffness, InterfaceKey::MomentDamping, InterfaceKey::HystereticDamping, InterfaceKey::SlipMoment, InterfaceKey::TangentialRatio];

    /// The key as written in the model file.
    pub fn name(self) -> &'static str {
        match self {
            InterfaceKey::MomentStiffness => "moment_stiffness",
            InterfaceKey::MomentDamping => "moment_damping",
            InterfaceKey::HystereticDamping => "hysteretic_damping",
            InterfaceKey::SlipMoment => "friction_moment",
            InterfaceKey::TangentialRatio => "tangential_ratio",
        }
    }
}

/// The values of an `[[interface]]` table, SI, as the model file read them (a key left out is
/// `None`; the translational ones default to 0).
#[derive(Clone, Debug, Default)]
pub struct InterfaceParams {
    /// `moment_stiffness`
    pub moment_stiffness: Option<f64>,
    /// `moment_damping`
    pub moment_damping: Option<f64>,
    /// `hysteretic_damping`
    pub hysteretic_damping: Option<f64>,
    /// `friction_moment` as a constant, or the slip moment of `fit = "FILE"`
    pub slip_moment: Option<SlipMoment>,
    /// `tangential_ratio`
    pub tangential_ratio: Option<f64>,
    /// `translational_stiffness`
    pub translational_stiffness: f64,
    /// `translational_damping`
    pub translational_damping: f64,
}

/// An interface law's parameters that break one of its rules: the key at fault (`None`: the
/// table as a whole) and what would be valid.
#[derive(Clone, Debug)]
pub struct LawInputError {
    /// the key at fault
    pub key: Option<InterfaceKey>,
    /// what is wrong and what would be valid
    pub message: String,
}

/// An interface law as the model file knows it (module docs).
pub struct InterfaceLaw {
    /// its `model = "…"` name
    pub name: &'static str,
    /// the keys it needs
    pub requires: &'static [InterfaceKey],
    /// the keys it takes when given (its required ones included)
    pub takes: &'static [InterfaceKey],
    /// the law from its checked parameters, or what is wrong with them
    pub build: fn(&InterfaceParams) -> Result<std::sync::Arc<dyn ConnectionLaw>, LawInputError>,
}

/// Every interface law, the default (`model` left out) first.
pub const INTERFACE_LAWS: [InterfaceLaw; 5] = [viscous::LAW, hysteretic::LAW, coulomb::LAW, stick_slip::LAW, micro_slip::LAW];

/// The interface law called `name` in a model file.
pub fn interface_law(name: &str) -> Option<&'static InterfaceLaw> {
    INTERFACE_LAWS.iter().find(|l| l.name == name)
}

/// The interface laws' names for a message: `"viscous" (default), "hysteretic", …`.
pub fn interface_law_names() -> String {
    let names: Vec<String> = INTERFACE_LAWS.iter().enumerate().map(|(i, l)| format!("\"{}\"{}", l.name, if i == 0 { " (default)" } else { "" })).collect();
    names.join(", ")
}

/// The kinds of law computed from a geometry ([`ConnectionLaw::computed_from`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Geometry {
    /// a plain journal bearing ([`JournalBearing`]): a film with an equilibrium, none at rest
    JournalBearing,
    /// a plain annular seal ([`AnnularSeal`]): a flow, at rest as well
    AnnularSeal,
    /// a labyrinth gas seal ([`LabyrinthSeal`]): a flow, at rest as well
    LabyrinthSeal,
}

impl Geometry {
    /// Whether the law works at rest (a seal's flow), unlike a bearing's film.
    pub fn at_rest(self) -> bool {
        self != Geometry::JournalBearing
    }
}

/// A 4×4 matrix over `(x, y, θx, θy)`.
pub type Block = [[f64; 4]; 4];

/// Where a linear law is evaluated.
#[derive(Clone, Copy, Debug)]
pub struct LinearContext {
    /// reference speed, rpm (speed tables are in rpm)
    pub rpm: f64,
    /// spin of station i's shaft, rad/s (the interface's rotating frame turns at this rate)
    pub spin: f64,
    /// signed whirl frequency of the mode being iterated, rad/s (> 0 forward); `None` for the
    /// base pencil, where hysteretic terms are left out and whirl tables read at the
    /// synchronous whirl
    pub whirl: Option<f64>,
    /// the undamped problem: damping and the circulatory stiffness it creates are dropped
    pub undamped: bool,
    /// amplitude of a circular relative tilt whirl (rad) at which an amplitude-dependent
    /// (friction) law is linearized by its describing function; `None`: small amplitude
    pub amplitude: Option<f64>,
}

/// Where a law is evaluated in time integration.
#[derive(Clone, Copy, Debug)]
pub struct TimeContext {
    /// reference speed, rpm
    pub rpm: f64,
    /// spin of station i's shaft, rad/s
    pub spin: f64,
    /// the angle that shaft has turned through, rad: the rotating frame of the interface is the
    /// fixed frame turned by it
    pub angle: f64,
    /// the time in the run, s (a heated fit's slip moment changes with it)
    pub time: f64,
}

/// `f = K Δ + C Δ̇ + M Δ̈`: stiffness, damping and mass over `(x, y, θx, θy)`, SI. The mass
/// (a seal's or a bearing's added fluid inertia, Childs 1993 §4) is zero for every law but
/// those that say [`ConnectionLaw::has_mass`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coefficients {
    /// stiffness ∂f/∂Δ
    pub k: Block,
    /// damping ∂f/∂Δ̇
    pub c: Block,
    /// mass ∂f/∂Δ̈
    pub m: Block,
}

impl Coefficients {
    /// The lateral coefficients of an axisymmetric seal (Childs 1993 §4.2):
    /// `{fx, fy} = [K k; −k K] {Δx, Δy} + [C c; −c C] {Δ̇x, Δ̇y} + M {Δ̈x, Δ̈y}` in the sense of
    /// [`Coefficients`], the damping left out
    /// of an undamped analysis; tilts carry nothing.
    pub fn axisymmetric(k_direct: f64, k_cross: f64, c_direct: f64, c_cross: f64, mass: f64, undamped: bool) -> Coefficients {
        let mut co = Coefficients::default();
        co.k[0][0] = k_direct;
        co.k[1][1] = k_direct;
        co.k[0][1] = k_cross;
        co.k[1][0] = -k_cross;
        if !undamped {
            co.c[0][0] = c_direct;
            co.c[1][1] = c_direct;
            co.c[0][1] = c_cross;
            co.c[1][0] = -c_cross;
        }
        co.m[0][0] = mass;
        co.m[1][1] = mass;
        co
    }
}

/// A friction law's slipping in numbers, SI ([`ConnectionLaw::slip_summary`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlipSummary {
    /// the slip moment of the whole joint, N·m
    pub slip_moment: f64,
    /// the stuck joint's moment stiffness, N·m/rad (`None`: a rigid stuck joint)
    pub stuck_stiffness: Option<f64>,
    /// the relative tilt amplitude at which the joint starts to slip, rad
    pub first_slip: f64,
    /// the amplitude beyond which all of it slips, rad
    pub full_slip: f64,
    /// the contact's slices, for a law made of them
    pub slices: Option<usize>,
    /// whether the slices' convergence rule was met
    pub slices_converged: Option<bool>,
    /// the contact's shear lag λL, for a law made of slices
    pub shear_lag: Option<f64>,
}

/// The force of a law in a time step and its tangent `∂f/∂Δ`, `∂f/∂Δ̇`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceTangent {
    /// `f` over `(x, y, θx, θy)`: the connection applies `−f` to station i and `+f` to j
    pub force: [f64; 4],
    /// `∂f/∂Δ`
    pub stiffness: Block,
    /// `∂f/∂Δ̇`
    pub damping: Block,
}

/// How one connection acts. Implementations are plain data (SI) and cheap to evaluate.
pub trait ConnectionLaw: Debug + Send + Sync {
    /// Short name of the law, as in the model file (`"table"`, `"viscous"`, …).
    fn name(&self) -> &'static str;

    /// Linear coefficients at a speed (and whirl frequency, see [`LinearContext`]).
    fn linear(&self, ctx: &LinearContext) -> Coefficients;

    /// Whether [`ConnectionLaw::linear`] may give a nonzero mass block [`Coefficients::m`]; the
    /// assembly adds it to the mass matrix at each speed only for such laws.
    fn has_mass(&self) -> bool {
        false
    }

    /// Whether [`ConnectionLaw::linear`] depends on `ctx.whirl`, so that the linear analyses must
    /// iterate each mode on its own whirl frequency.
    fn whirl_dependent(&self) -> bool {
        false
    }

    /// The speed tables of the law with their coefficient names (`kxx`, `cayay`, …), for the
    /// check of a speed range against the tables' extrapolation policy.
    fn tables(&self) -> Vec<(String, &SpeedTable)> {
        Vec::new()
    }

    /// Whether the law can be evaluated with its journal (station i's shaft) turning at `spin`
    /// rad/s, and if not why (a fluid-film bearing has no equilibrium at rest); the default
    /// has no such limit.
    fn check(&self, _spin: f64) -> Result<(), String> {
        Ok(())
    }

    /// The fluid film's state at journal speed `spin` (rad/s) for a law computed from a
    /// bearing's geometry (eccentricity, attitude, coefficients), or why there is none; `None`
    /// for a law without a film.
    fn film_state(&self, _spin: f64) -> Option<Result<JournalState, String>> {
        None
    }

    /// The outline of a film bearing's bore for a plot of the journal's locus: where the journal
    /// centre touches the bore, in fractions of the clearance, one polyline per pad (the circle
    /// ε = 1 for a plain bore); empty for a law without a film.
    fn bore(&self) -> Vec<Vec<[f64; 2]>> {
        Vec::new()
    }

    /// What the law is computed from when it is computed from a bearing's or seal's geometry
    /// (the commands that show such a law's film or flow ask this), `None` otherwise.
    fn computed_from(&self) -> Option<Geometry> {
        None
    }

    /// The seal's flow and coefficients at spin `spin` (rad/s) for a law computed from a seal's
    /// geometry, or why there are none; `None` for a law that is not such a seal.
    fn seal_state(&self, _spin: f64) -> Option<Result<SealState, String>> {
        None
    }

    /// The labyrinth's flow and synchronous coefficients at spin `spin` (rad/s) for a law
    /// computed from a labyrinth seal's geometry, or why there are none; `None` otherwise.
    fn labyrinth_state(&self, _spin: f64) -> Option<Result<LabyrinthState, String>> {
        None
    }

    /// Whether the law depends on the amplitude of the motion (friction), so that a linear
    /// analysis needs an amplitude ([`LinearContext::amplitude`]) to linearize it.
    fn amplitude_dependent(&self) -> bool {
        false
    }

    /// The steady moments `(in-phase, tangential)` of a friction law on a circular relative tilt
    /// whirl of amplitude `a` (rad) with its shaft at spin `spin`, N·m (theory manual §4.5): its
    /// describing function is `K_eq = in-phase/a`, `C_eq = tangential/(a ν)` and its energy per
    /// cycle `2π a · tangential`; `None` for a law that is not amplitude-dependent.
    fn circle_moments(&self, _a: f64, _spin: f64) -> Option<(f64, f64)> {
        None
    }

    /// What a friction law's slipping is made of at spin `spin`, for a report; `None` for a law
    /// that is not amplitude-dependent.
    fn slip_summary(&self, _spin: f64) -> Option<SlipSummary> {
        None
    }

    /// Whether the law has a small-amplitude linearization: a pure Coulomb slider has none (it
    /// sticks, a rigid joint), so the linear analyses refuse it without an amplitude.
    fn linear_at_small_amplitude(&self) -> bool {
        true
    }

    /// Number of internal state variables (a friction slider's position); 0 for a linear law.
    fn internal_states(&self) -> usize {
        0
    }

    /// Force and tangent at relative displacement `d` and velocity `v` (fixed frame), from the
    /// internal state `state` of the last accepted step; writes the state this motion leads to
    /// in `next` (same length as `state`). The default is the linear law at the base pencil:
    /// `f = K d + C v`.
    fn force(&self, ctx: &TimeContext, d: &[f64; 4], v: &[f64; 4], _state: &[f64], _next: &mut [f64]) -> ForceTangent {
        let co = self.linear(&LinearContext { rpm: ctx.rpm, spin: ctx.spin, whirl: None, undamped: false, amplitude: None });
        let mut force = [0.0; 4];
        for (a, f) in force.iter_mut().enumerate() {
            *f = (0..4).map(|b| co.k[a][b] * d[b] + co.c[a][b] * v[b]).sum();
        }
        ForceTangent { force, stiffness: co.k, damping: co.c }
    }

    /// The rotating moment damping C and moment stiffness K of a law that has them as its own
    /// parameters (`(C, K)`, SI), which a calibration to a measured threshold may set; `None` for
    /// a law whose moments are not such a pair.
    fn moment_coefficients(&self) -> Option<(f64, f64)> {
        None
    }

    /// The same law with moment damping `c` and moment stiffness `k` (SI), for a law that has
    /// [`ConnectionLaw::moment_coefficients`].
    fn with_moment_coefficients(&self, _c: f64, _k: f64) -> Option<std::sync::Arc<dyn ConnectionLaw>> {
        None
    }
}

/// The common part of an interface law: translational stiffness and damping `kt`, `ct` on x and
/// y and moment stiffness `km` on θx and θy (damping left out for the undamped problem).
pub fn interface_coefficients(kt: f64, ct: f64, km: f64, undamped: bool) -> Coefficients {
    let mut co = Coefficients::default();
    for a in 0..2 {
        co.k[a][a] = kt;
        co.k[a + 2][a + 2] = km;
        co.c[a][a] = if undamped { 0.0 } else { ct };
    }
    co
}

/// The linear coefficients of a friction law whose stuck joint is the spring `stuck` and whose
/// steady moments on a circle of radius a at spin ω are `circle(a, ω) = (M_rad, M_tan)`: stuck at
/// small amplitude (no amplitude, or none above zero), else its describing function (§4.5)
/// `K_eq = M_rad/a` and the rotating damping `C_eq = M_tan/(a ν)`, `ν = |Ω − ω|`; beside the
/// translational `kt`, `ct`.
pub fn describing_coefficients(ctx: &LinearContext, kt: f64, ct: f64, stuck: f64, circle: impl FnOnce(f64, f64) -> (f64, f64)) -> Coefficients {
    let (k, c) = match (ctx.amplitude, ctx.whirl) {
        (Some(a), Some(w)) if a > 0.0 => {
            let (radial, tangential) = circle(a, ctx.spin);
            (radial / a, tangential / (a * slip_rate(w, ctx.spin)))
        }
        _ => (stuck, 0.0),
    };
    let mut co = interface_coefficients(kt, ct, k, ctx.undamped);
    if !ctx.undamped && c > 0.0 {
        add_rotating_moment_damping(&mut co, c, ctx.spin);
    }
    co
}

/// The interface's moment coupling seen from the fixed frame (Jafri 2007, eq. 17–20): a moment
/// damping `c` acting on the slip rate in the frame turning at `spin` gives
/// `M_θx = c (θ̇x + spin·θy)`, `M_θy = c (θ̇y − spin·θx)`, i.e. damping `c` on θx, θy and the
/// circulatory stiffness `K_θxθy = +c·spin`, `K_θyθx = −c·spin`.
pub fn add_rotating_moment_damping(co: &mut Coefficients, c: f64, spin: f64) {
    co.c[2][2] += c;
    co.c[3][3] += c;
    co.k[2][3] += c * spin;
    co.k[3][2] -= c * spin;
}

/// The moments `(radial, tangential)` a friction law's own time-domain force settles to on a
/// steady forward circular relative whirl θ = a (cos Ωt, sin Ωt) of its shaft turning at `spin`
/// (six slip cycles in the rotating frame, from rest): the radial part along the slip circle's
/// radius, the tangential one against the slip's motion, in the rotating frame (for a test
/// against the describing function).
#[cfg(test)]
fn steady_circle(law: &dyn ConnectionLaw, a: f64, spin: f64, whirl: f64) -> (f64, f64) {
    let mut state = vec![0.0; law.internal_states()];
    let (mut radial, mut tangential) = (0.0, 0.0);
    let steps = 20_000;
    let dt = 6.0 * std::f64::consts::TAU / (spin - whirl).abs() / steps as f64;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let th = [a * (whirl * t).cos(), a * (whirl * t).sin()];
        let ctx = TimeContext { rpm: 0.0, spin, angle: spin * t, time: t };
        let mut next = vec![0.0; state.len()];
        let ft = law.force(&ctx, &[0.0, 0.0, th[0], th[1]], &[0.0; 4], &state, &mut next);
        state = next;
        // in the rotating frame the slip turns at ν = Ω − ω, its direction of motion
        // sgn(ν) (−sin, cos) of the slip angle
        let ang = (whirl - spin) * t;
        let sign = (whirl - spin).signum();
        let (radial_dir, motion_dir) = ([ang.cos(), ang.sin()], [-sign * ang.sin(), sign * ang.cos()]);
        let (c, s) = ((spin * t).cos(), (spin * t).sin());
        let m = [c * ft.force[2] + s * ft.force[3], -s * ft.force[2] + c * ft.force[3]];
        radial = m[0] * radial_dir[0] + m[1] * radial_dir[1];
        tangential = m[0] * motion_dir[0] + m[1] * motion_dir[1];
    }
    (radial, tangential)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default force of a linear law is `K d + C v` with the base-pencil coefficients.
    #[test]
    fn default_force_is_the_linear_law() {
        let law = ViscousInterface { moment_stiffness: 5.0, moment_damping: 2.0, translational_stiffness: 7.0, translational_damping: 0.5 };
        let ctx = TimeContext { rpm: 0.0, spin: 3.0, angle: 0.4, time: 0.0 };
        let (d, v) = ([1.0, 2.0, 0.1, -0.2], [0.0, 1.0, 0.3, 0.4]);
        let ft = law.force(&ctx, &d, &v, &[], &mut []);
        // M_θx = K θx + C (θ̇x + ω θy), M_θy = K θy + C (θ̇y − ω θx)
        let want = [7.0 * 1.0, 7.0 * 2.0 + 0.5 * 1.0, 5.0 * 0.1 + 2.0 * (0.3 + 3.0 * -0.2), 5.0 * -0.2 + 2.0 * (0.4 - 3.0 * 0.1)];
        for (a, w) in want.iter().enumerate() {
            assert!((ft.force[a] - w).abs() < 1e-14, "{a}: {} vs {w}", ft.force[a]);
        }
    }

    /// A slip moment from a steel shaft in a steel hub, for a law that needs the fit's contact.
    fn fit_slip_moment() -> SlipMoment {
        use crate::fit::{FitInterface, FitModel, Plane, Ring};
        let fit = FitModel {
            rings: vec![Ring::new("shaft", 0.0, 0.02, 2e11, 0.3, 7800.0, 350e6, None), Ring::new("hub", 0.02, 0.08, 2e11, 0.3, 7800.0, 350e6, Some(0.05))],
            interfaces: vec![FitInterface { interference: 2e-5, friction: Some(0.2), contact_length: Some(0.05) }],
            plane: Plane::Stress,
        };
        SlipMoment::Fit { fit: std::sync::Arc::new(fit), interface: 0, mu: 0.2, length: 0.05, heating: None, last: Default::default() }
    }

    /// The registry of interface laws is consistent: unique names, the required keys among the
    /// taken ones, the default first, and every law built from parameters with its required keys
    /// (a positive value for each) has its own name.
    #[test]
    fn interface_laws_describe_themselves() {
        let names: Vec<&str> = INTERFACE_LAWS.iter().map(|l| l.name).collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len());
        assert_eq!(interface_law("viscous").map(|l| l.name), Some(INTERFACE_LAWS[0].name));
        for l in &INTERFACE_LAWS {
            assert!(l.requires.iter().all(|k| l.takes.contains(k)), "{}", l.name);
            assert!(interface_law_names().contains(&format!("\"{}\"", l.name)));
            let p = InterfaceParams {
                moment_stiffness: Some(1e4),
                moment_damping: Some(10.0),
                hysteretic_damping: Some(5.0),
                slip_moment: Some(if l.name == "micro-slip" { fit_slip_moment() } else { SlipMoment::Constant(2.0) }),
                ..Default::default()
            };
            let built = (l.build)(&p).unwrap_or_else(|e| panic!("{}: {}", l.name, e.message));
            assert_eq!(built.name(), l.name);
        }
    }
}
