//! The command line's values parsed and checked: speeds, counts, ranges, station lists and the
//! repeatable `STATION:…` options, each error naming its option.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use whirl::Error;
use whirl::io::speeds::{parse_range, parse_span};
use whirl::units::Quantity;

pub fn arg_err(name: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> Error {
    Error::InvalidArgument { name: name.into(), value: value.to_string(), expected: expected.into() }
}

/// A speed given on the command line: finite and ≥ 0 rpm.
pub fn speed_arg(name: &str, v: f64) -> Result<f64, Error> {
    whirl::units::speed(name, v)
}

/// `STATION:DOF=VALUE` with DOF one of x, y, ax, ay, the value in the model's units (length or
/// rad, or per second for a velocity).
pub fn initial_arg(s: &str, velocity: bool, m: &whirl::Model) -> Result<whirl::analysis::simulate::Initial, Error> {
    let name = if velocity { "--initial-velocity" } else { "--initial" };
    let bad = || arg_err(name, s, "must be STATION:DOF=VALUE with DOF one of x, y, ax, ay, e.g. 2:ax=1e-4");
    let (st, rest) = s.split_once(':').ok_or_else(bad)?;
    let (dof, val) = rest.split_once('=').ok_or_else(bad)?;
    let station: usize = st.trim().parse().map_err(|_| bad())?;
    let dof = ["x", "y", "ax", "ay"].iter().position(|d| *d == dof.trim()).ok_or_else(bad)?;
    let value: f64 = val.trim().parse().map_err(|_| bad())?;
    if !value.is_finite() {
        return Err(bad());
    }
    // translations in the model's length unit, rotations in rad
    let f = if dof < 2 { m.units.to_si(Quantity::Length) } else { 1.0 };
    Ok(whirl::analysis::simulate::Initial { station, dof, value: value * f, velocity })
}

/// `STATION:MAGNITUDE:PHASE`: an unbalance in the model's unit (kg·m or oz·in), phase in
/// degrees from x in the direction of rotation.
pub fn unbalance_arg(s: &str, m: &whirl::Model) -> Result<whirl::analysis::response::Unbalance, Error> {
    let unit = m.units.label(Quantity::Unbalance);
    let bad = || arg_err("--unbalance", s, format!("must be STATION:MAGNITUDE:PHASE (magnitude in {unit}, phase in degrees), e.g. 3:1e-4:0"));
    let parts: Vec<&str> = s.split(':').map(str::trim).collect();
    let [st, mag, ph] = parts[..] else { return Err(bad()) };
    let station: usize = st.parse().map_err(|_| bad())?;
    let (mag, ph): (f64, f64) = (mag.parse().map_err(|_| bad())?, ph.parse().map_err(|_| bad())?);
    if station == 0 || station > m.n_stations() {
        return Err(arg_err("--unbalance", s, format!("names station {station}; the model has stations 1 to {}", m.n_stations())));
    }
    if !(mag.is_finite() && mag >= 0.0 && ph.is_finite()) {
        return Err(bad());
    }
    let u = whirl::analysis::response::Unbalance { station, magnitude: mag * m.units.to_si(Quantity::Unbalance), phase: ph.to_radians() };
    u.check(m.n_stations()).map_err(|_| {
        let top = m.units.from_si(Quantity::Unbalance, whirl::analysis::response::MAX_UNBALANCE);
        arg_err("--unbalance", s, format!("magnitude must be from 0 to {} {unit}", whirl::io::num(top)))
    })?;
    Ok(u)
}

/// Every `--unbalance` given, in order.
pub fn unbalances(list: &[String], m: &whirl::Model) -> Result<Vec<whirl::analysis::response::Unbalance>, Error> {
    list.iter().map(|s| unbalance_arg(s, m)).collect()
}

/// `STATION:POWER:DIAMETER:HEIGHT[:DENSITY_RATIO]`: a stage in the model's units (kW or hp;
/// m or in).
pub fn stage_arg(s: &str, axial: bool, m: &whirl::Model) -> Result<whirl::analysis::level1::Stage, Error> {
    let (pw, len) = match m.units {
        whirl::units::UnitSystem::Si => ("kW", "m"),
        whirl::units::UnitSystem::Us => ("hp", "in"),
    };
    let bad =
        || arg_err("--stage", s, format!("must be STATION:POWER:DIAMETER:HEIGHT[:DENSITY_RATIO] (power in {pw}, lengths in {len}), e.g. 3:1500:0.3:0.02:1.4"));
    let parts: Vec<&str> = s.split(':').map(str::trim).collect();
    if !(4..=5).contains(&parts.len()) {
        return Err(bad());
    }
    let station: usize = parts[0].parse().map_err(|_| bad())?;
    let v: Vec<f64> = parts[1..].iter().map(|p| p.parse::<f64>().map_err(|_| bad())).collect::<Result<_, _>>()?;
    if station == 0 || station > m.n_stations() {
        return Err(arg_err("--stage", s, format!("names station {station}; the model has stations 1 to {}", m.n_stations())));
    }
    let watt = match m.units {
        whirl::units::UnitSystem::Si => 1e3,
        whirl::units::UnitSystem::Us => 745.699_871_582_270_2,
    };
    let lf = m.units.to_si(Quantity::Length);
    Ok(whirl::analysis::level1::Stage {
        station,
        power: v[0] * watt,
        diameter: v[1] * lf,
        height: v[2] * lf,
        density_ratio: v.get(3).copied().unwrap_or(1.0),
        kind: if axial { whirl::analysis::level1::StageKind::Axial } else { whirl::analysis::level1::StageKind::Centrifugal },
    })
}

/// `S1,S2,…`: stations of the model; none when the option is left out.
pub fn station_list(name: &str, s: Option<&str>, m: &whirl::Model) -> Result<Vec<usize>, Error> {
    let Some(s) = s else { return Ok(Vec::new()) };
    s.split(',')
        .map(|p| match p.trim().parse::<usize>() {
            Ok(k) if (1..=m.n_stations()).contains(&k) => Ok(k),
            _ => Err(arg_err(name, s, format!("must be a comma-separated list of stations 1 to {}", m.n_stations()))),
        })
        .collect()
}

/// A count given on the command line.
pub fn count_arg(name: &str, v: usize, lo: usize, hi: usize) -> Result<usize, Error> {
    if (lo..=hi).contains(&v) { Ok(v) } else { Err(arg_err(name, v, format!("must be from {lo} to {hi}"))) }
}

/// `START:STOP` in rpm.
pub fn span(s: &str) -> Result<(f64, f64), Error> {
    parse_span(s).map_err(|e| arg_err("range", s, e))
}

/// `START:STOP:STEP` in rpm: the speeds of a sweep.
pub fn grid(s: &str) -> Result<Vec<f64>, Error> {
    parse_range(s).map_err(|e| arg_err("speeds", s, e))
}

/// `A:B`, two numbers; `bad` is the error when it is not.
pub fn pair(s: &str, bad: impl Fn() -> Error) -> Result<(f64, f64), Error> {
    let (a, b) = s.split_once(':').ok_or_else(&bad)?;
    Ok((a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?))
}

/// `--method` of `simulate`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum MethodArg {
    /// exact for a linear model at constant speed, generalized-alpha otherwise
    Auto,
    /// the exact response of a linear model at constant speed
    Exact,
    /// the generalized-alpha rule with its step control
    GeneralizedAlpha,
}

impl From<MethodArg> for whirl::analysis::simulate::Method {
    fn from(m: MethodArg) -> Self {
        use whirl::analysis::simulate::Method;
        match m {
            MethodArg::Auto => Method::Auto,
            MethodArg::Exact => Method::Exact,
            MethodArg::GeneralizedAlpha => Method::GeneralizedAlpha,
        }
    }
}
