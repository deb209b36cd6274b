//! The speed profile, the external loads and the initial state of a run (theory manual §4.7).
//!
//! Over a run-up the speed is `Ω(t) = Ω_a + α t` with `α = (Ω_b − Ω_a)/T`, so the reference
//! shaft has turned through `φ = Ω_a t + α t²/2`. An unbalance `m e` at phase ψ on a shaft of
//! spin ratio r turns with `ϑ = r φ + ψ`: `f_x = m e (ϑ̇² cos ϑ + ϑ̈ sin ϑ)`,
//! `f_y = m e (ϑ̇² sin ϑ − ϑ̈ cos ϑ)` (Friswell et al. 2010, §6.2, with the angular acceleration
//! of a run-up). Gravity is `−g M e_y` (Y vertical; [`System::gravity_load`]).

use super::{Initial, SimulationSettings, Unbalance};
use crate::assembly::System;
use crate::units::rpm_to_rad;

/// The speed of the reference shaft over a run: `Ω(t) = w0 + alpha·t`, rad/s.
#[derive(Clone, Copy, Debug)]
pub(super) struct Profile {
    pub w0: f64,
    pub alpha: f64,
}

impl Profile {
    /// The profile from `rpm` at t = 0 to `end_rpm` at `duration`.
    pub fn new(rpm: f64, end_rpm: f64, duration: f64) -> Profile {
        Profile { w0: rpm_to_rad(rpm), alpha: rpm_to_rad(end_rpm - rpm) / duration }
    }
    /// Ω(t), rad/s
    pub fn speed(&self, t: f64) -> f64 {
        self.w0 + self.alpha * t
    }
    /// φ(t) = ∫₀ᵗ Ω dt, rad
    pub fn angle(&self, t: f64) -> f64 {
        self.w0 * t + 0.5 * self.alpha * t * t
    }
    /// Ω(t), rpm
    pub fn rpm(&self, t: f64) -> f64 {
        crate::units::rad_to_rpm(self.speed(t))
    }
}

/// The external load of a run: gravity and the unbalances (module docs).
pub(super) struct Loads<'a> {
    sys: &'a System,
    profile: Profile,
    /// the reduced gravity load (zeros without gravity)
    pub gravity: Vec<f64>,
    /// each unbalance with its shaft's spin ratio
    pub unbalance: Vec<(Unbalance, f64)>,
}

impl<'a> Loads<'a> {
    pub fn new(sys: &'a System, set: &SimulationSettings, profile: Profile) -> Loads<'a> {
        let model = sys.model();
        let gravity = if set.gravity { sys.gravity_load(crate::units::G0) } else { vec![0.0; sys.n] };
        let unbalance = set.unbalance.iter().map(|u| (*u, model.shafts[model.shaft_of_station(u.station)].spin_ratio)).collect();
        Loads { sys, profile, gravity, unbalance }
    }

    /// The physical force (x, y, θx, θy) of unbalance `u` on a shaft of spin ratio `r` at time t.
    pub fn unbalance_force(&self, u: &Unbalance, r: f64, t: f64) -> [f64; 4] {
        let (th, w, a) = (r * self.profile.angle(t) + u.phase, r * self.profile.speed(t), r * self.profile.alpha);
        let (s, c) = th.sin_cos();
        [u.magnitude * (w * w * c + a * s), u.magnitude * (w * w * s - a * c), 0.0, 0.0]
    }

    /// The reduced external load at time t into `f`.
    pub fn at(&self, t: f64, f: &mut [f64]) {
        f.copy_from_slice(&self.gravity);
        for (u, r) in &self.unbalance {
            // Pᵀ f_u at the station's reduced coordinates
            self.sys.add_connection_force(f, u.station, 0, &self.unbalance_force(u, *r, t));
        }
    }
}

/// The reduced initial displacements and velocities of `initial` (the rest at rest).
pub(super) fn initial_state(sys: &System, initial: &[Initial]) -> crate::Result<(Vec<f64>, Vec<f64>)> {
    let model = sys.model();
    let n_st = model.n_stations();
    let (mut q, mut v) = (vec![0.0; sys.n], vec![0.0; sys.n]);
    for ic in initial {
        if ic.station == 0 || ic.station > n_st || ic.dof > 3 {
            return Err(crate::Error::invalid("initial", format!("{}:{}", ic.station, ic.dof), format!("a station 1..{n_st} and a coordinate x, y, ax or ay")));
        }
        let nd = model.node_of_station(ic.station);
        // physical (x, y, θx, θy) → internal (x, y, sx, sy): θx = −sy, θy = sx
        let (k, sign) = [(0, 1.0), (1, 1.0), (3, -1.0), (2, 1.0)][ic.dof];
        let row = &sys.reduction.map[4 * nd + k];
        let [(r, t)] = row[..] else {
            return Err(crate::Error::invalid(
                "initial",
                format!("station {}", ic.station),
                "a station whose coordinates are its own (not tied to another, not clamped)",
            ));
        };
        let target = if ic.velocity { &mut v } else { &mut q };
        target[r] = sign * ic.value / t;
    }
    Ok((q, v))
}
