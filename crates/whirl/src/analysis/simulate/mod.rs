//! Time integration of the rotor with its nonlinear (friction) interface laws, at constant
//! speed or over a run-up or coast-down, with unbalance, gravity and initial conditions (theory
//! manual §4.7).
//!
//! `M q̈ + C(Ω) q̇ + K(Ω) q + g(q, q̇, s, t) = f(t)`: the linear part is assembled at the speed
//! without the friction connections, each of which adds its force and tangent from its law's
//! time-domain contract ([`crate::model::law::ConnectionLaw::force`]) with the shaft's angle
//! `φ(t) = ∫ Ω dt` for its rotating frame and its internal state (a slider). The loads are in
//! `loads`. Two methods:
//! - [`Method::Exact`], for a linear model at constant speed: the forced response to gravity
//!   and the unbalances solved in the frequency domain, plus the free transient from the initial
//!   state by the state-transition matrix `e^{A Δt}` (`exact`); exact at the samples.
//! - [`Method::GeneralizedAlpha`], for everything else: the generalized-α rule with Newton's
//!   method on the friction coordinates and a step control on the resolved band (`alpha`,
//!   `resolved`).
//!
//! Samples are written on a uniform grid of at most [`MAX_SAMPLES`] points, so that memory does
//! not grow with the duration; the steady state is read from them (`steady`).

mod alpha;
mod exact;
mod joints;
mod loads;
mod record;
mod resolved;
mod steady;

use serde::Serialize;

use crate::assembly::System;
use crate::error::SimulationFailure;

/// The speed change, rpm, after which a run-up re-assembles its speed-dependent matrices.
pub const SPEED_UPDATE_RPM: f64 = 0.5;

/// The most samples a run records (the sample interval grows with the duration beyond it).
pub const MAX_SAMPLES: usize = 20_000;

/// Steps per period at the resolved band's cutoff with the largest step: the step control
/// measures its error on the modes below `1 / (STEPS_PER_PERIOD · dt)` by default.
pub const STEPS_PER_PERIOD: f64 = 20.0;

/// How a run is integrated (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// the exact method where it applies (a linear model at constant speed), else
    /// generalized-α
    Auto,
    /// the exact response of a linear model at constant speed
    Exact,
    /// the generalized-α rule
    GeneralizedAlpha,
}

/// An initial displacement or velocity of one station coordinate.
#[derive(Clone, Copy, Debug)]
pub struct Initial {
    /// the station
    pub station: usize,
    /// 0 x, 1 y, 2 θx, 3 θy
    pub dof: usize,
    /// m or rad (displacement), m/s or rad/s (velocity)
    pub value: f64,
    /// a velocity rather than a displacement
    pub velocity: bool,
}

pub use crate::analysis::response::Unbalance;

/// What to simulate.
#[derive(Clone, Debug)]
pub struct SimulationSettings {
    /// speed at the start, rpm
    pub rpm: f64,
    /// speed at the end of a run-up or coast-down, rpm (`None`: constant speed)
    pub end_rpm: Option<f64>,
    /// simulated time, s
    pub duration: f64,
    /// the time step (fixed), or the largest step (with a tolerance), s
    pub dt: f64,
    /// relative local error per step for the step control (`None`: fixed steps)
    pub tolerance: Option<f64>,
    /// initial conditions (the rest starts at rest)
    pub initial: Vec<Initial>,
    /// unbalances
    pub unbalance: Vec<Unbalance>,
    /// gravity in −y
    pub gravity: bool,
    /// stations whose x and y are recorded (empty: the disks', else the interfaces')
    pub probes: Vec<usize>,
    /// the generalized-α method's spectral radius at infinite frequency ρ∞ (1: no numerical
    /// dissipation, the average-acceleration rule; smaller damps the chatter of a sticking
    /// friction joint's stiff regularization)
    pub rho_inf: f64,
    /// how to integrate
    pub method: Method,
    /// the resolved band's cutoff for the step control, Hz (`None`: `1/(STEPS_PER_PERIOD · dt)`)
    pub band_hz: Option<f64>,
}

impl SimulationSettings {
    /// Constant speed, fixed steps, no loads, default probes.
    pub fn new(rpm: f64, duration: f64, dt: f64) -> SimulationSettings {
        SimulationSettings {
            rpm,
            end_rpm: None,
            duration,
            dt,
            tolerance: None,
            initial: Vec::new(),
            unbalance: Vec::new(),
            gravity: false,
            probes: Vec::new(),
            rho_inf: 0.8,
            method: Method::Auto,
            band_hz: None,
        }
    }
}

/// One friction interface in the steady whirl.
#[derive(Clone, Debug, Serialize)]
pub struct SteadyInterface {
    /// the interface's name
    pub id: String,
    /// amplitude of the relative tilt across it, rad
    pub tilt_amplitude: f64,
    /// work of its friction moment on the rotor per whirl cycle, J (> 0: feeds the whirl)
    pub work_per_cycle: f64,
}

/// The steady whirl found in time.
#[derive(Clone, Debug, Serialize)]
pub struct SteadyWhirl {
    /// frequency of the relative tilt's zero crossings, Hz
    pub frequency_hz: f64,
    /// the friction interfaces
    pub interfaces: Vec<SteadyInterface>,
}

/// The motion of one station.
#[derive(Clone, Debug, Serialize)]
pub struct Probe {
    /// the station
    pub station: usize,
    /// x at the sample times, m
    pub x: Vec<f64>,
    /// y at the sample times, m
    pub y: Vec<f64>,
}

/// The result of a run.
#[derive(Clone, Debug, Serialize)]
pub struct Simulation {
    /// how the run was integrated (`exact` or `generalized-alpha`)
    pub method: Method,
    /// the step control's resolved band: its cutoff (Hz), the modes below it and in all
    /// (`None`: the whole model, or fixed steps, or the exact method)
    pub resolved_band: Option<ResolvedBandInfo>,
    /// the speed at the start, rpm
    pub speed_rpm: f64,
    /// the speed at the end, rpm (equal to `speed_rpm` at constant speed)
    pub end_speed_rpm: f64,
    /// the largest (or fixed) time step, s
    pub dt: f64,
    /// steps taken (accepted)
    pub steps: usize,
    /// steps redone at a smaller size
    pub rejected_steps: usize,
    /// the smallest step taken, s
    pub min_step: f64,
    /// the sample interval, s
    pub sample_interval: f64,
    /// sample times, s
    pub time: Vec<f64>,
    /// the speed at the sample times, rpm
    pub speed: Vec<f64>,
    /// per interface: its name and the relative tilt (θx, θy) at the sample times, rad
    pub interface_tilt: Vec<(String, Vec<[f64; 2]>)>,
    /// the probes' motion
    pub probes: Vec<Probe>,
    /// per friction interface: the work its moment has done on the rotor since t = 0, J, at the
    /// sample times
    pub friction_work: Vec<(String, Vec<f64>)>,
    /// the steady whirl, `None` (null) when the motion decays or has not settled
    pub limit_cycle: Option<SteadyWhirl>,
    /// what the steady-state check found
    pub notes: Vec<String>,
}

impl Simulation {
    /// The reference shaft's angle at the sample times, rad: `φ = Ω_a t + α t²/2` over a run-up
    /// (theory manual §4.7).
    pub fn shaft_angle(&self) -> Vec<f64> {
        let duration = self.time.last().copied().unwrap_or(0.0);
        let profile = loads::Profile::new(self.speed_rpm, self.end_speed_rpm, duration.max(f64::MIN_POSITIVE));
        self.time.iter().map(|&t| profile.angle(t)).collect()
    }

    /// A once-per-revolution keyphasor at the sample times: a pulse of height 1 whose rising
    /// edge climbs linearly over an angle r centred on each multiple of 2π and which falls
    /// likewise a pulse width w later, so that its mid-level crossing, read by linear
    /// interpolation between the two samples on the edge, marks φ = 2πk. The edge spans 2.5
    /// samples at the top speed (at least 0.05 rad, at most π/4), the pulse
    /// `w = max(0.3 rad, 2r)`, at most `π − r`, so that the pulse stays shorter than the gap and
    /// its baseline is the low level.
    pub fn keyphasor(&self) -> Vec<f64> {
        use std::f64::consts::{PI, TAU};
        let top = crate::units::rpm_to_rad(self.speed_rpm.abs().max(self.end_speed_rpm.abs()));
        let r = (2.5 * self.sample_interval * top).clamp(0.05, 0.25 * PI);
        let w = (2.0 * r).max(0.3).min(PI - r);
        self.shaft_angle()
            .iter()
            .map(|phi| {
                // the angle from the nearest multiple of 2π, in [−π, π)
                let psi = (phi + PI).rem_euclid(TAU) - PI;
                (0.5 + psi / r).clamp(0.0, 1.0).min((0.5 - (psi - w) / r).clamp(0.0, 1.0))
            })
            .collect()
    }
}

/// The step control's resolved band of a run.
#[derive(Clone, Debug, Serialize)]
pub struct ResolvedBandInfo {
    /// the cutoff, Hz
    pub cutoff_hz: f64,
    /// modes below it (of the massive coordinates' undamped problem)
    pub modes: usize,
    /// modes in all
    pub of: usize,
}

/// Check the settings (each bad value named with what would be valid).
fn check(set: &SimulationSettings, model: &crate::model::Model) -> crate::Result<()> {
    let bad = crate::Error::invalid;
    if !(set.dt > 0.0 && set.dt.is_finite() && set.duration > 0.0 && set.duration.is_finite()) || set.duration / set.dt > 1e7 {
        return Err(bad("duration / dt", crate::error::num(set.duration / set.dt), "need a finite dt > 0, a finite duration > 0 and at most 1e7 steps"));
    }
    for (name, v) in [("speed", Some(set.rpm)), ("end speed", set.end_rpm)] {
        if let Some(v) = v
            && !(0.0..=crate::units::MAX_RPM).contains(&v)
        {
            return Err(bad(name, crate::error::num(v), "a finite speed ≥ 0 rpm"));
        }
    }
    if let Some(tol) = set.tolerance
        && !(tol > 1e-14 && tol < 1.0)
    {
        return Err(bad("tolerance", crate::error::num(tol), "a relative error per step between 1e-14 and 1"));
    }
    if !(0.0..=1.0).contains(&set.rho_inf) {
        return Err(bad("rho_inf", crate::error::num(set.rho_inf), "a spectral radius at infinite frequency from 0 to 1"));
    }
    if let Some(b) = set.band_hz
        && !(b > 0.0 && b.is_finite())
    {
        return Err(bad("band", crate::error::num(b), "a finite cutoff frequency > 0 Hz"));
    }
    for u in &set.unbalance {
        u.check(model.n_stations())?;
    }
    // the ideal hysteretic damping and coefficients tabulated over the whirl frequency are
    // defined per frequency, not in time (a run has no single whirl frequency; the hysteretic
    // impulse response is not even causal): refused rather than left out
    // (the friction laws, Coulomb and stick–slip, depend on the whirl through their describing
    // functions only; in time they have their sliders)
    if let Some(c) = model.connections.iter().find(|c| c.law.whirl_dependent() && !c.law.amplitude_dependent()) {
        let problem = if c.law.name() == "table" {
            "its coefficients depend on the whirl frequency (whirl_cpm), which a run in time does not have; simulate it with its coefficients at the whirl of interest, versus speed only".to_string()
        } else if c.law.computed_from() == Some(crate::model::law::Geometry::JournalBearing) {
            "its tilting pads are reduced at each mode's whirl frequency (tilt_reduction = \"whirl\"), which a run in time does not have; simulate it with the synchronous reduction (the default)".to_string()
        } else if c.law.computed_from() == Some(crate::model::law::Geometry::LabyrinthSeal) {
            "its coefficients are taken at each mode's whirl frequency (coefficients = \"whirl\"), which a run in time does not have; simulate it with the synchronous ones (the default)".to_string()
        } else {
            format!(
                "its {} law has no law in time (hysteretic damping is defined per frequency); simulate it with model = \"viscous\" and the moment damping C/|Ω − ω| at the whirl of interest, or with the stick–slip law",
                c.law.name()
            )
        };
        return Err(crate::Error::InvalidModel { item: format!("{} '{}'", c.kind.as_str(), c.name), problem });
    }
    if let Some(sh) = model.shafts.iter().find(|sh| sh.loss_factor > 0.0) {
        return Err(crate::Error::InvalidModel {
            item: format!("shaft '{}'", sh.name),
            problem: "its loss_factor has no law in time (hysteretic damping is defined per frequency); simulate it with rotating_damping β = η/Ω at the frequency of interest".into(),
        });
    }
    model.check_stations("probe", &set.probes)
}

/// Run the simulation (module docs).
pub fn simulate(sys_full: &System, set: &SimulationSettings) -> crate::Result<Simulation> {
    let model = sys_full.model();
    check(set, model)?;
    let mut linear_model = model.clone();
    linear_model.connections.retain(|c| !c.law.amplitude_dependent());
    let sys = System::new(&linear_model)?;
    let end_rpm = set.end_rpm.unwrap_or(set.rpm);
    let profile = loads::Profile::new(set.rpm, end_rpm, set.duration);
    let loads = loads::Loads::new(&sys, set, profile);
    let joints = joints::Joints::new(&sys, model, profile);
    let (q, v) = loads::initial_state(&sys, &set.initial)?;
    let samples = ((set.duration / set.dt).ceil() as usize).clamp(1, MAX_SAMPLES);
    let mut rec = record::Recorder::new(&sys, model, &set.probes, set.duration, samples);
    let linear = joints.len() == 0 && end_rpm == set.rpm;
    let exact = match set.method {
        Method::Exact if !linear => {
            return Err(crate::Error::invalid(
                "method",
                "exact",
                "the exact method needs a linear model (no friction connection) at constant speed; use generalized-alpha",
            ));
        }
        Method::Exact => true,
        Method::Auto => linear && 2 * sys.n <= exact::EXACT_UP_TO,
        Method::GeneralizedAlpha => false,
    };
    let mut out = Simulation {
        method: if exact { Method::Exact } else { Method::GeneralizedAlpha },
        resolved_band: None,
        speed_rpm: set.rpm,
        end_speed_rpm: end_rpm,
        dt: set.dt,
        steps: 0,
        rejected_steps: 0,
        min_step: set.dt,
        sample_interval: rec.ds,
        time: Vec::new(),
        speed: Vec::new(),
        interface_tilt: Vec::new(),
        probes: Vec::new(),
        friction_work: Vec::new(),
        limit_cycle: None,
        notes: Vec::new(),
    };
    if exact {
        exact::run(&sys, &loads, set.rpm, &q, &v, &mut rec)?;
        (out.steps, out.min_step) = (samples, rec.ds);
    } else {
        integrate(&sys, &joints, &loads, profile, set, q, v, &mut rec, &mut out)?;
    }
    out.speed = rec.time.iter().map(|&t| profile.rpm(t)).collect();
    let spin_station = rec.first_traced_station();
    rec.finish(&mut out, joints.names());
    let mut notes = Vec::new();
    let spin_hz = spin_station.map_or(0.0, |s| model.shafts[model.shaft_of_station(s)].spin_ratio.abs() * end_rpm / 60.0);
    out.limit_cycle = steady::steady_whirl(&out, spin_hz, &mut notes);
    out.notes = notes;
    Ok(out)
}

/// The generalized-α run with its step control (theory manual §4.7): with a tolerance, a step
/// whose error on the resolved band ([`resolved`]) exceeds `tol · max|q|` is redone at half the
/// size, and after a step under an eighth of it the size doubles (the error scales as h³),
/// never above dt; a step whose Newton iteration fails is halved too, down to `dt / 2²⁰`.
#[allow(clippy::too_many_arguments)]
fn integrate(
    sys: &System,
    joints: &joints::Joints,
    loads: &loads::Loads,
    profile: loads::Profile,
    set: &SimulationSettings,
    q: Vec<f64>,
    v: Vec<f64>,
    rec: &mut record::Recorder,
    out: &mut Simulation,
) -> crate::Result<()> {
    let band = crate::solver::band::Band::new(sys.m.pattern());
    let mut ga = alpha::GeneralizedAlpha::new(sys, &band, joints, loads, profile, set.rho_inf, set.dt, q, v)?;
    let massive = alpha::massive(sys);
    let resolved = set.tolerance.and_then(|_| {
        let cutoff = set.band_hz.unwrap_or(1.0 / (STEPS_PER_PERIOD * set.dt));
        let r = resolved::ResolvedBand::new(&sys.at(set.rpm, Default::default()), &massive, cutoff)?;
        out.resolved_band = Some(ResolvedBandInfo { cutoff_hz: cutoff, modes: r.kept, of: r.total });
        Some(r)
    });
    let (h_max, h_min) = (set.dt, set.dt / f64::from(1u32 << 20));
    let mut h = if set.tolerance.is_some() { h_max / 4.0 } else { h_max };
    let mut t = 0.0;
    // the displacement scale: the largest met so far, at least what the loads at t = 0 move in
    // one largest step (a run from rest would otherwise measure its first steps against their own
    // h²-small displacements, and halve them down to dt / 2²⁰)
    let a0 = massive.iter().map(|&i| ga.now.a[i].abs()).fold(0.0, f64::max);
    let mut qscale = ga.now.q.iter().fold(0.5 * h_max * h_max * a0, |a, x| a.max(x.abs()));
    let nl = joints.len();
    let (mut work, mut work1) = (vec![0.0; nl], vec![0.0; nl]);
    let mut x0 = rec.values(&ga.now.q);
    let mut d0 = rec.values(&ga.now.v);
    rec.push(&x0, &work);
    let mut e = vec![0.0; sys.n];
    let task = crate::progress::Task::start("simulate", 1000);
    while set.duration - t > 1e-12 * set.duration {
        task.set((1000.0 * t / set.duration) as usize);
        if out.steps + out.rejected_steps >= 10_000_000 {
            return Err(crate::Error::Simulation { time_s: t, failure: SimulationFailure::TooManySteps { steps: out.steps + out.rejected_steps } });
        }
        let h_step = h.min(set.duration - t);
        if !ga.attempt(t, h_step)? {
            if h_step > h_min {
                h = h_step / 2.0;
                out.rejected_steps += 1;
                continue;
            }
            return Err(crate::Error::Simulation { time_s: t, failure: SimulationFailure::NewtonDiverged { step_s: h_step } });
        }
        let mut ratio = 0.0;
        if let Some(tol) = set.tolerance {
            ga.error(h_step, &mut e);
            let scale = ga.trial.q.iter().fold(qscale, |a, x| a.max(x.abs())).max(1e-300);
            let err = match &resolved {
                Some(r) => r.norm(&e),
                None => massive.iter().map(|&i| e[i].abs()).fold(0.0, f64::max),
            };
            ratio = err / (tol * scale);
            if ratio > 1.0 && h_step > h_min {
                h = h_step / 2.0;
                out.rejected_steps += 1;
                continue;
            }
        }
        for k in 0..nl {
            work1[k] = work[k] + 0.5 * h_step * (ga.now.power[k] + ga.trial.power[k]);
        }
        let (x1, d1) = (rec.values(&ga.trial.q), rec.values(&ga.trial.v));
        rec.interpolate(t, t + h_step, &x0, &d0, &x1, &d1, &work, &work1);
        ga.accept();
        std::mem::swap(&mut work, &mut work1);
        qscale = ga.now.q.iter().fold(qscale, |a, x| a.max(x.abs()));
        (x0, d0) = (x1, d1);
        t += h_step;
        out.steps += 1;
        out.min_step = out.min_step.min(h_step);
        // grow after an easy step (with the step control) or back towards dt after a halving
        // for Newton's sake (fixed steps); a last step shortened to land on the end changes nothing
        if (set.tolerance.is_none() || ratio < 0.125) && h_step == h && h < h_max {
            h = (2.0 * h).min(h_max);
        }
    }
    Ok(())
}
