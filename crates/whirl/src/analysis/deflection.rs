//! Static deflection under gravity with rotating damping: the sideways deflection of Kimball's
//! experiment (Kimball 1924, reviewed in Jafri 2007, ch. I; Friswell et al. 2010, §3.6).
//!
//! Gravity is a constant load in the fixed frame, a whirl of frequency zero. Rotating (internal)
//! damping seen from the fixed frame adds the circulatory stiffness `Ω C_r` (x rows, y columns)
//! and its negative (theory manual §2.3), so the static balance
//!
//! `K_s(Ω) q = f_g`, `K_s = K(Ω) + circulatory terms at whirl 0`
//!
//! is not symmetric, and the rotor deflects partly sideways. A hysteretic loss factor η enters
//! at the rotating-frame slip rate `|0 − Ω| = Ω` (§5.3). On a Jeffcott rotor of stiffness k with
//! rotating damping c, `(k − i c Ω) z = −i m g` for `z = x + i y`, so the deflection is
//! `m g / √(k² + c²Ω²)` at `atan(cΩ/k)` from the vertical, towards the direction of rotation
//! (+x for a rotor spinning from +x to +y); with a loss factor, c = ηk/Ω and the angle is the
//! constant `atan η`, the magnitude `m g / (k √(1 + η²))`.
//!
//! The angle is reported from straight down, positive towards +x (the direction of rotation of
//! a positive spin).

use faer::Mat;
use faer::linalg::solvers::Solve;
use serde::Serialize;

use crate::assembly::System;

/// One station's static deflection over the speeds.
#[derive(Clone, Debug, Serialize)]
pub struct StationDeflection {
    /// the station
    pub station: usize,
    /// horizontal deflection at each speed, m
    pub x: Vec<f64>,
    /// vertical deflection, m (negative: down)
    pub y: Vec<f64>,
    /// size of the deflection, m
    pub magnitude: Vec<f64>,
    /// angle from straight down, degrees, positive towards +x (the direction of rotation)
    pub angle_deg: Vec<f64>,
}

/// The static deflection under gravity at each speed.
#[derive(Clone, Debug, Serialize)]
pub struct Deflection {
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// gravity, m/s²
    pub gravity: f64,
    /// each station
    pub stations: Vec<StationDeflection>,
    /// held speed tables and similar notes
    pub warnings: Vec<String>,
}

/// Solve the static balance (module docs) at every speed for `stations` (empty: every one).
pub fn deflection(sys: &System, speeds: &[f64], stations: &[usize]) -> crate::Result<Deflection> {
    let model = sys.model();
    let n_st = model.n_stations();
    model.check_stations("station", stations)?;
    let stations: Vec<usize> = if stations.is_empty() { (1..=n_st).collect() } else { stations.to_vec() };
    crate::analysis::modes::linearizable(model, "its static deflection is `whirl simulate --gravity`")?;
    let (lo, hi) = crate::analysis::modes::check_speed_grid(speeds)?;
    let warnings = model.check_range(lo, hi)?;
    let g = crate::units::G0;
    let load = sys.gravity_load(g);
    let n = sys.n;
    let solve = |rpm: f64| -> crate::Result<Vec<[f64; 2]>> {
        let k = sys.at_whirl(rpm, Default::default(), 0.0).k;
        let q = k.partial_piv_lu().solve(&Mat::<f64>::from_fn(n, 1, |i, _| load[i]));
        let q: Vec<f64> = (0..n).map(|i| q[(i, 0)]).collect();
        if q.iter().any(|v| !v.is_finite()) {
            return Err(crate::Error::Singular { part: crate::error::SingularPart::MasslessStiffness, speed_rpm: Some(rpm) });
        }
        Ok(stations
            .iter()
            .map(|&s| {
                let d = sys.relative(&q, s, 0);
                [d[0], d[1]]
            })
            .collect())
    };
    let all: Vec<Vec<[f64; 2]>> = crate::analysis::sweep::par_map(speeds, |&r| solve(r)).into_iter().collect::<crate::Result<_>>()?;
    let out = stations
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            let xy: Vec<[f64; 2]> = all.iter().map(|a| a[k]).collect();
            StationDeflection {
                station: s,
                x: xy.iter().map(|v| v[0]).collect(),
                y: xy.iter().map(|v| v[1]).collect(),
                magnitude: xy.iter().map(|v| v[0].hypot(v[1])).collect(),
                angle_deg: xy.iter().map(|v| v[0].atan2(-v[1]).to_degrees()).collect(),
            }
        })
        .collect();
    Ok(Deflection { speeds_rpm: speeds.to_vec(), gravity: g, stations: out, warnings })
}
