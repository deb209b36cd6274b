//! Micro-slip at a shrink fit: the contact cut into axial slices, each a 2-D Jenkins element,
//! so that the fit slips first at the ends of the contact and dissipates energy long before the
//! whole contact lets go (theory manual §4.8).
//!
//! **The contact.** A shaft of radius R is held in a hub over the axial length L with the contact
//! pressure p(Ω) of the fit at speed (App. A, the rings' Lamé solution). A relative tilt of the
//! hub against the shaft section moves the contact surface axially by `R ψ cos φ` (ψ the local
//! relative rotation, φ around the circumference); while stuck, the contact's tangential
//! stiffness per unit area `k_t` resists it, so that a slice dz carries the moment
//! `k_r ψ dz`, `k_r = π R³ k_t`, and at full slip the moment `4 μ p R² dz` (the integral of
//! `μ p |cos φ| R² dφ`: Jafri 2007, eq. 40–43, per unit length). `k_t` is the rings' normal
//! contact stiffness (the pressure per radial interference, Lamé) times Mindlin's ratio
//! `4 G*/E*` (Johnson 1985, §7.2) — a ratio of local contact compliances, taken here for the
//! rings' whole compliance: an assumption.
//!
//! **The end concentration.** The hub passes the moment it carries into the shaft through the
//! contact, and the shaft bends inside it (EI, the rings inside the interface): as a beam on
//! the rotational elastic foundation `k_r` of the hub (rigid itself), its relative rotation
//! obeys `EI ψ'' = k_r ψ`, so with the moment entering from both ends `ψ(z) ∝ cosh(λ z)`,
//! `λ² = k_r/EI`, z from the contact's middle (the shear lag of a bonded joint, Volkersen 1938).
//! The joint's relative tilt a is the mean of ψ over the contact, so each slice deflects by
//! `g(z) a` with `g(z) = (λL/2) cosh(λz)/sinh(λL/2)` (mean 1): the ends (`g(±L/2) =
//! (λL/2)/tanh(λL/2)`) slip first, the middle (`(λL/2)/sinh(λL/2)`) last.
//!
//! **The joint.** n slices of length L/n at their midpoints, slice i a Jenkins element of spring
//! `k_i = k_r L/n` and limit `M_i = M_s(Ω)/n` (`M_s = 4 μ p L R²`, the slip moment of the whole
//! fit) driven by the deflection `g_i x` (x the relative tilt in the rotating frame). The joint
//! moment is the sum of the slices' moments (equilibrium), `M = Σ M_i(g_i x)` — in x, Iwan's
//! parallel Jenkins elements of springs `k_i g_i` and limits `M_i` — so that stuck it
//! is `K₀ x` with `K₀ = Σ k_i g_i = k_r L` exactly, and fully slipping it is M_s; between them
//! the slices let go from the ends inward. The slices' shape is the stuck one (the slipped ends
//! are not let to shed load onto the middle): an assumed-shape model, exact at both limits.
//! With λ → 0 (a shaft much stiffer than the contact) every slice has the same slip amplitude
//! and the joint is one stick–slip element with the totals `k_j = K₀`, M_s, exactly.
//!
//! **Describing function** for a circular relative whirl of amplitude a at slip rate ν (each
//! slice's deflection runs on a circle of radius `g_i a`, §4.4): the sums of the slices' in-phase
//! and tangential moments give `K_eq = Σ M_rad,i/a` and `C_eq = Σ M_tan,i/(a ν)`; the energy
//! per cycle the rotor loses to the joint is `2π a Σ M_tan,i`. For slip amplitudes spread evenly
//! from zero it grows as a³ (Iwan 1966, whose parallel Jenkins elements these are); for a fit,
//! the first slip is at the finite amplitude `a_s/g_max`, `a_s = M_s/K₀`.
//!
//! **The number of slices** is chosen by a convergence rule: doubled from 4 until the describing
//! function over the slipping range (from the first slip to beyond the last) changes by less
//! than 1e-3 M_s.

use std::f64::consts::PI;

use super::jenkins::{circle_moments, jenkins_step, moment_to_fixed_frame, to_rotating_frame, translational_force};
use super::{
    Coefficients, ConnectionLaw, ForceTangent, InterfaceKey, InterfaceLaw, InterfaceParams, LawInputError, LinearContext, SlipMoment, SlipSummary, TimeContext,
    describing_coefficients,
};
use crate::fit::FitModel;

/// The describing function's tolerance of the convergence rule on the number of slices, as a
/// fraction of the slip moment.
pub const SLICE_TOLERANCE: f64 = 1e-3;

/// The most slices the convergence rule takes.
pub const MAX_SLICES: usize = 1024;

/// The contact of a fit as the micro-slip law sees it, SI (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// the interface radius R, m
    pub radius: f64,
    /// the axial contact length L, m
    pub length: f64,
    /// the tangential contact stiffness k_t, Pa/m
    pub tangential_stiffness: f64,
    /// the bending stiffness EI of what lies inside the interface, N·m²
    pub bending_stiffness: f64,
}

impl Contact {
    /// The contact of interface `interface` (0-based) of a fit over the length `length`; its
    /// tangential stiffness the normal one times `ratio` when given, else Mindlin's
    /// ([`FitModel::tangential_contact_stiffness`]).
    pub fn from_fit(fit: &FitModel, interface: usize, length: f64, ratio: Option<f64>) -> Contact {
        Contact {
            radius: fit.radius(interface),
            length,
            tangential_stiffness: ratio.map_or_else(|| fit.tangential_contact_stiffness(interface), |r| r * fit.contact_stiffness(interface)),
            bending_stiffness: fit.bending_stiffness_inside(interface),
        }
    }

    /// The stuck joint's moment stiffness `K₀ = π R³ k_t L`, N·m/rad.
    pub fn stuck_stiffness(&self) -> f64 {
        PI * self.radius.powi(3) * self.tangential_stiffness * self.length
    }

    /// The shear lag λL, `λ² = π R³ k_t/EI`.
    pub fn shear_lag(&self) -> f64 {
        self.length * (PI * self.radius.powi(3) * self.tangential_stiffness / self.bending_stiffness).sqrt()
    }

    /// The slices' deflection per unit joint tilt at `ζ = z/L` ∈ [−½, ½]: `g = (λL/2)
    /// cosh(λLζ)/sinh(λL/2)` (mean 1; 1 for λL → 0).
    pub fn gain(&self, zeta: f64) -> f64 {
        let h = 0.5 * self.shear_lag();
        if h < 1e-6 {
            return 1.0;
        }
        // cosh(2hζ)/sinh(h) without overflow: (e^{2hζ−h} + e^{−2hζ−h})/(1 − e^{−2h})
        let x = 2.0 * h * zeta;
        h * ((x - h).exp() + (-x - h).exp()) / -(-2.0 * h).exp_m1()
    }

    /// n slices at their midpoints (module docs): spring `K₀/n`, share `1/n` and the gains
    /// normalized so that their mean is 1 exactly.
    pub fn slices(&self, n: usize) -> Vec<Slice> {
        let g: Vec<f64> = (0..n).map(|i| self.gain(-0.5 + (i as f64 + 0.5) / n as f64)).collect();
        let mean = g.iter().sum::<f64>() / n as f64;
        let k = self.stuck_stiffness() / n as f64;
        g.iter().map(|&g| Slice { stiffness: k, share: 1.0 / n as f64, gain: g / mean }).collect()
    }

    /// The slices by the convergence rule (module docs) and whether it converged within
    /// [`MAX_SLICES`].
    pub fn converged_slices(&self) -> (Vec<Slice>, bool) {
        // the describing function relative to M_s depends on a/a_s and the gains only: M_s = 1
        let joint = |slices: Vec<Slice>| MicroSlipInterface { slices, friction_moment: SlipMoment::Constant(1.0), ..Default::default() };
        let a_s = 1.0 / self.stuck_stiffness();
        let (lo, hi) = (0.8 * a_s / self.gain(0.5), 1.5 * a_s / self.gain(0.0));
        let amplitudes: Vec<f64> = (0..32).map(|j| lo * (hi / lo).powf(j as f64 / 31.0)).collect();
        let mut n = 4;
        let mut coarse = joint(self.slices(n));
        while n < MAX_SLICES {
            let fine = joint(self.slices(2 * n));
            let change = amplitudes
                .iter()
                .map(|&a| {
                    let (c, f) = (coarse.circle(a, 1.0), fine.circle(a, 1.0));
                    (c.0 - f.0).abs().max((c.1 - f.1).abs())
                })
                .fold(0.0, f64::max);
            if change <= SLICE_TOLERANCE {
                return (coarse.slices, true);
            }
            n *= 2;
            coarse = fine;
        }
        (coarse.slices, false)
    }
}

/// One slice of the contact: a 2-D Jenkins element (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slice {
    /// its spring, N·m/rad of its own deflection
    pub stiffness: f64,
    /// its share of the joint's slip moment (the shares sum to 1)
    pub share: f64,
    /// its deflection per unit relative tilt of the joint
    pub gain: f64,
}

/// A micro-slip interface, SI (module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MicroSlipInterface {
    /// the slices
    pub slices: Vec<Slice>,
    /// the joint's slip moment M_s, constant or from the fit at speed
    pub friction_moment: SlipMoment,
    /// the contact the slices were cut from, if they were
    pub contact: Option<Contact>,
    /// whether the slices met the convergence rule (module docs)
    pub slices_converged: bool,
    /// radial stiffness between the two stations, N/m
    pub translational_stiffness: f64,
    /// radial damping, N·s/m
    pub translational_damping: f64,
}

/// `model = "micro-slip"`: an interference fit (`fit = "FILE"`, with `friction` μ and the fit
/// interface's `contact_length`), from which the contact stiffness, the shaft's bending and the
/// slip moment all come.
pub const LAW: InterfaceLaw = InterfaceLaw {
    name: "micro-slip",
    // (the slip moment is required too, from a fit only: the check below says so)
    requires: &[],
    takes: &[InterfaceKey::SlipMoment, InterfaceKey::TangentialRatio],
    build: |p: &InterfaceParams| -> Result<std::sync::Arc<dyn ConnectionLaw>, LawInputError> {
        if let Some(r) = p.tangential_ratio
            && !(r > 0.0 && r <= 10.0)
        {
            return Err(LawInputError {
                key: Some(InterfaceKey::TangentialRatio),
                message: format!(
                    "tangential_ratio = {r}: the contact's tangential over normal stiffness, above 0 and at most 10 (Mindlin's 4G*/E* is 0.8–0.9 for metals)"
                ),
            });
        }
        let Some(SlipMoment::Fit { fit, interface, length, .. }) = &p.slip_moment else {
            return Err(LawInputError {
                key: Some(InterfaceKey::SlipMoment),
                message: "a micro-slip interface takes its contact from an interference fit: fit = \"FILE\" (its rings give the contact stiffness and the shaft's bending), not a friction_moment".into(),
            });
        };
        let contact = Contact::from_fit(fit, *interface, *length, p.tangential_ratio);
        if !(contact.stuck_stiffness() > 0.0 && contact.bending_stiffness > 0.0) {
            return Err(LawInputError { key: Some(InterfaceKey::SlipMoment), message: "the fit's rings give no contact stiffness at this interface".into() });
        }
        let (slices, slices_converged) = contact.converged_slices();
        Ok(std::sync::Arc::new(MicroSlipInterface {
            slices,
            slices_converged,
            friction_moment: p.slip_moment.clone().unwrap_or_default(),
            contact: Some(contact),
            translational_stiffness: p.translational_stiffness,
            translational_damping: p.translational_damping,
        }))
    },
};

impl MicroSlipInterface {
    /// The stuck joint's moment stiffness `K₀ = Σ k_i g_i`, N·m/rad.
    pub fn stuck_stiffness(&self) -> f64 {
        self.slices.iter().map(|s| s.stiffness * s.gain).sum()
    }

    /// The steady moments `(radial, tangential)` of a circular relative whirl of amplitude a
    /// with slip moment `ms` (module docs).
    pub fn circle(&self, a: f64, ms: f64) -> (f64, f64) {
        self.slices.iter().fold((0.0, 0.0), |(r, t), s| {
            let (ri, ti) = circle_moments(s.stiffness, s.share * ms, s.gain * a);
            (r + ri, t + ti)
        })
    }

    /// The describing function at amplitude a, spin ω and rotating-frame slip rate
    /// `ν = |Ω − ω|`: `(K_eq, C_eq)` (module docs).
    pub fn describing(&self, a: f64, spin: f64, nu: f64) -> (f64, f64) {
        let (radial, tangential) = self.circle(a, self.friction_moment.at(spin));
        (radial / a, tangential / (a * nu))
    }

    /// The relative tilt amplitudes at which the first slice starts to slip and the last one
    /// slips, at spin ω, rad.
    pub fn slip_range(&self, spin: f64) -> (f64, f64) {
        let ms = self.friction_moment.at(spin);
        let a = |s: &Slice| s.share * ms / (s.stiffness * s.gain);
        self.slices.iter().fold((f64::INFINITY, 0.0), |(lo, hi), s| (lo.min(a(s)), hi.max(a(s))))
    }
}

impl ConnectionLaw for MicroSlipInterface {
    fn name(&self) -> &'static str {
        "micro-slip"
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        // a fit that has lost contact holds nothing, stuck or not
        let stuck = if self.friction_moment.at(ctx.spin) > 0.0 { self.stuck_stiffness() } else { 0.0 };
        describing_coefficients(ctx, self.translational_stiffness, self.translational_damping, stuck, |a, spin| self.circle(a, self.friction_moment.at(spin)))
    }

    fn whirl_dependent(&self) -> bool {
        true
    }

    fn amplitude_dependent(&self) -> bool {
        true
    }

    fn internal_states(&self) -> usize {
        // each slice's slider, then the relative tilt in the rotating frame at the last step
        2 * self.slices.len() + 2
    }

    fn circle_moments(&self, a: f64, spin: f64) -> Option<(f64, f64)> {
        Some(self.circle(a, self.friction_moment.at(spin)))
    }

    fn slip_summary(&self, spin: f64) -> Option<SlipSummary> {
        let (first_slip, full_slip) = self.slip_range(spin);
        Some(SlipSummary {
            slip_moment: self.friction_moment.at(spin),
            stuck_stiffness: Some(self.stuck_stiffness()),
            first_slip,
            full_slip,
            slices: Some(self.slices.len()),
            slices_converged: Some(self.slices_converged),
            shear_lag: self.contact.map(|c| c.shear_lag()),
        })
    }

    fn force(&self, ctx: &TimeContext, d: &[f64; 4], v: &[f64; 4], state: &[f64], next: &mut [f64]) -> ForceTangent {
        let mut ft = translational_force(self.translational_stiffness, self.translational_damping, d, v);
        let x = to_rotating_frame(ctx.angle, d);
        let ms = self.friction_moment.at_time(ctx.spin, ctx.time);
        let (mut m, mut t) = ([0.0; 2], [[0.0; 2]; 2]);
        let last = 2 * self.slices.len();
        let x0 = [state[last], state[last + 1]];
        next[last..last + 2].copy_from_slice(&x);
        for (i, s) in self.slices.iter().enumerate() {
            let (mi, slider, ti) =
                jenkins_step(s.stiffness, s.share * ms, [s.gain * x0[0], s.gain * x0[1]], [s.gain * x[0], s.gain * x[1]], [state[2 * i], state[2 * i + 1]]);
            next[2 * i..2 * i + 2].copy_from_slice(&slider);
            for p in 0..2 {
                m[p] += mi[p];
                for q in 0..2 {
                    t[p][q] += s.gain * ti[p][q];
                }
            }
        }
        moment_to_fixed_frame(ctx.angle, m, t, &mut ft);
        ft
    }
}

#[cfg(test)]
mod tests {
    use super::super::StickSlipInterface;
    use super::*;

    fn contact(shear_lag: f64) -> Contact {
        // R = 0.02 m, L = 0.06 m, k_t = 5e12 Pa/m; EI set for the shear lag asked for
        let (r, l, kt) = (0.02, 0.06, 5e12);
        let ei = if shear_lag == 0.0 { f64::INFINITY } else { PI * r * r * r * kt * l * l / (shear_lag * shear_lag) };
        Contact { radius: r, length: l, tangential_stiffness: kt, bending_stiffness: ei }
    }

    /// A contact without shear lag (λL → 0) is one stick–slip element with the totals, exactly:
    /// the same describing function and, driven through the same motion in time, the same
    /// moments and tangents at every step.
    #[test]
    fn without_shear_lag_it_is_one_stick_slip_element() {
        let c = contact(0.0);
        let (slices, converged) = c.converged_slices();
        assert!(converged);
        assert_eq!(slices.len(), 4, "uniform slices converge at once");
        let ms = 40.0;
        let micro = MicroSlipInterface { slices, friction_moment: SlipMoment::Constant(ms), contact: Some(c), ..Default::default() };
        let jenkins = StickSlipInterface { moment_stiffness: c.stuck_stiffness(), friction_moment: SlipMoment::Constant(ms), ..Default::default() };
        let a_s = ms / c.stuck_stiffness();
        for a in [0.3 * a_s, a_s, 1.01 * a_s, 3.0 * a_s, 100.0 * a_s] {
            let (m, j) = (micro.describing(a, 100.0, 30.0), jenkins.describing(a, 100.0, 30.0));
            assert!((m.0 - j.0).abs() <= 1e-12 * j.0 && (m.1 - j.1).abs() <= 1e-12 * j.1.max(1e-300), "a/a_s = {}: {m:?} vs {j:?}", a / a_s);
        }
        let (mut sm, mut sj) = (vec![0.0; micro.internal_states()], [0.0; 4]);
        for k in 0..2000 {
            let t = k as f64 * 1e-4;
            // an elliptical, growing relative tilt that slips and sticks again
            let d = [0.0, 0.0, 3.0 * a_s * (t * 60.0).sin() * (t * 7.0).sin(), 1.5 * a_s * (t * 45.0).cos()];
            let ctx = TimeContext { rpm: 0.0, spin: 80.0, angle: 80.0 * t, time: t };
            let (mut nm, mut nj) = (vec![0.0; sm.len()], [0.0; 4]);
            let (fm, fj) = (micro.force(&ctx, &d, &[0.0; 4], &sm, &mut nm), jenkins.force(&ctx, &d, &[0.0; 4], &sj, &mut nj));
            for a in 2..4 {
                assert!((fm.force[a] - fj.force[a]).abs() <= 1e-9 * ms, "step {k}: {:?} vs {:?}", fm.force, fj.force);
                for b in 2..4 {
                    assert!((fm.stiffness[a][b] - fj.stiffness[a][b]).abs() <= 1e-9 * c.stuck_stiffness());
                }
            }
            (sm, sj) = (nm, nj);
        }
    }

    /// Iwan (1966): parallel Jenkins elements of one spring k/n whose slip amplitudes are spread
    /// evenly over (0, A] have, on a circle of radius a, the tangential moment
    /// `(k/A) ∫₀^m s √(1 − s²/a²) ds = (k a²/(3A)) (1 − (1 − m²/a²)^{3/2})`, m = min(a, A), and
    /// the in-phase one `k a − (k/(2A)) (…)`: below A the energy per cycle `2π a M_tan` is
    /// `2π k a³/(3A)`, the cube law; above it the joint tends to the slip moment `k A/2`.
    #[test]
    fn evenly_spread_slip_amplitudes_give_iwans_cube_law() {
        let (k, big_a, n) = (1e4, 1e-3, 2000);
        let slices: Vec<Slice> =
            (0..n).map(|i| Slice { stiffness: k / n as f64, share: (i as f64 + 0.5) / n as f64 * k * big_a / n as f64, gain: 1.0 }).collect();
        let ms = slices.iter().map(|s| s.share).sum::<f64>();
        let slices: Vec<Slice> = slices.into_iter().map(|s| Slice { share: s.share / ms, ..s }).collect();
        assert!((ms - k * big_a / 2.0).abs() < 1e-9 * ms);
        let joint = MicroSlipInterface { slices, friction_moment: SlipMoment::Constant(ms), ..Default::default() };
        for a in [0.05 * big_a, 0.2 * big_a, 0.7 * big_a, big_a, 2.0 * big_a, 20.0 * big_a] {
            let m = a.min(big_a);
            let tangential = k * a * a / (3.0 * big_a) * (1.0 - (1.0 - m * m / (a * a)).powf(1.5));
            let (_, t) = joint.circle(a, ms);
            // the midpoint sum differs from the integral by O(1/n^1.5) of M_s near s = a
            assert!((t - tangential).abs() <= 2e-4 * ms, "a/A = {}: {t} vs {tangential}", a / big_a);
            if a < big_a {
                let w = 2.0 * PI * a * t;
                assert!((w / (2.0 * PI * k * a.powi(3) / (3.0 * big_a)) - 1.0).abs() < 5e-3, "cube law at a/A = {}", a / big_a);
            }
        }
        assert!((joint.circle(1e3 * big_a, ms).1 / ms - 1.0).abs() < 1e-6, "full slip: the slip moment");
    }

    /// A fit with shear lag: stuck it is K₀ = π R³ k_t L whatever the slices (their gains have
    /// mean 1), the first slice slips at `a_s tanh(λL/2)/(λL/2)` and the last at
    /// `a_s sinh(λL/2)/(λL/2)` (the end and middle gains, to the midpoints' O(1/n²)), the
    /// tangential moment grows monotonically between them toward M_s, and the slices converge.
    #[test]
    fn shear_lag_lets_the_ends_slip_first() {
        for lag in [0.5, 3.0, 8.0] {
            let c = contact(lag);
            assert!((c.shear_lag() / lag - 1.0).abs() < 1e-12);
            let (slices, converged) = c.converged_slices();
            assert!(converged, "λL = {lag}: {} slices", slices.len());
            let ms = 40.0;
            let j = MicroSlipInterface { slices, friction_moment: SlipMoment::Constant(ms), contact: Some(c), ..Default::default() };
            assert!((j.stuck_stiffness() / c.stuck_stiffness() - 1.0).abs() < 1e-12);
            let a_s = ms / c.stuck_stiffness();
            let h = lag / 2.0;
            let (first, last) = j.slip_range(0.0);
            let n = j.slices.len() as f64;
            let tol = 2.0 * lag * lag / (n * n) + 1e-12;
            assert!((first / (a_s * h.tanh() / h) - 1.0).abs() < tol + lag / n, "λL = {lag}: first slip {first:e}");
            assert!((last / (a_s * h.sinh() / h) - 1.0).abs() < tol + lag / n, "λL = {lag}: last slip {last:e}");
            assert_eq!(j.circle(0.99 * first, ms).1, 0.0, "nothing slips below the first slip");
            let mut before = 0.0;
            for i in 0..200 {
                let a = first * (10.0 * last / first).powf(i as f64 / 199.0);
                let (r, t) = j.circle(a, ms);
                assert!(t >= before && t <= ms * (1.0 + 1e-12) && r <= c.stuck_stiffness() * a * (1.0 + 1e-12));
                before = t;
            }
        }
    }

    /// In time, the joint driven around a steady circular relative whirl settles to its
    /// describing function's moments (the slices each reach their steady circle).
    #[test]
    fn steady_circular_whirl_in_time_gives_the_describing_function() {
        let c = contact(4.0);
        let (slices, _) = c.converged_slices();
        let ms = 40.0;
        let j = MicroSlipInterface { slices, friction_moment: SlipMoment::Constant(ms), contact: Some(c), ..Default::default() };
        let (first, last) = j.slip_range(0.0);
        for a in [0.5 * first, (first * last).sqrt(), 1.5 * last] {
            let (radial, tangential) = super::super::steady_circle(&j, a, 100.0, 40.0);
            let (want_r, want_t) = j.circle(a, ms);
            assert!((tangential - want_t).abs() <= 2e-3 * ms, "a = {a:e}: tangential {tangential} vs {want_t}");
            assert!((radial - want_r).abs() <= 2e-3 * ms.max(want_r), "a = {a:e}: radial {radial} vs {want_r}");
        }
    }
}
