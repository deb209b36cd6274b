//! `friction`, `limit-cycle`, `harmonic-balance` and `simulate`: the friction interfaces'
//! nonlinear laws, by their describing function, by harmonic balance and in the time domain.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

use whirl::Error;
use whirl::analysis::limit_cycle::{InterfaceAmplitude, LimitCycle, LimitCycleSettings};
use whirl::analysis::simulate::{Initial, SimulationSettings};
use whirl::assembly::System;
use whirl::output::{svg as plot, table as report};

use super::args::{arg_err, initial_arg, pair, speed_arg, station_list, unbalances};
use super::output::{emit, load, svg_out, title_or};
use crate::{FrictionArgs, HarmonicArgs, LimitCycleArgs, SimulateArgs};

pub fn friction(a: FrictionArgs) -> Result<(), Error> {
    let FrictionArgs { model, name, speed, amplitudes, json, svg } = a;
    if !(speed >= 0.0 && speed.is_finite()) {
        return Err(arg_err("--speed", speed, "must be a speed in rpm, 0 or more"));
    }
    let range = match &amplitudes {
        None => None,
        Some(text) => {
            let bad = || arg_err("--amplitudes", text, "must be LOW:HIGH:N in rad with 0 < LOW < HIGH and N ≥ 2 points");
            let parts: Vec<&str> = text.split(':').collect();
            let [lo, hi, n] = parts[..] else { return Err(bad()) };
            let (lo, hi, n): (f64, f64, usize) =
                (lo.trim().parse().map_err(|_| bad())?, hi.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
            if !(lo > 0.0 && hi > lo && hi.is_finite() && n >= 2) {
                return Err(bad());
            }
            Some((lo, hi, n))
        }
    };
    let m = load(&model)?;
    let curve = whirl::analysis::friction::friction_curve(&m, &name, speed, range)?;
    emit(json, &model, m.units, &curve, || report::friction_table(&curve, m.units))?;
    svg_out(&svg, || plot::friction_svg(&curve, m.units, title_or(&m, &model.display().to_string())))
}

pub fn limit_cycle(a: LimitCycleArgs) -> Result<(), Error> {
    let LimitCycleArgs { model, speed, amplitudes, json } = a;
    let speed = speed_arg("--speed", speed)?;
    let bad = || arg_err("--amplitudes", &amplitudes, "must be LOW:HIGH in rad with 0 < LOW < HIGH");
    let (lo, hi) = pair(&amplitudes, bad)?;
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(bad());
    }
    let m = load(&model)?;
    let sys = System::new(&m)?;
    let set = LimitCycleSettings { a_range: (lo, hi), ..LimitCycleSettings::new(speed) };
    let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &set)?;
    #[derive(Serialize)]
    struct Out<'a> {
        frequency_hz: Option<f64>,
        interfaces: Vec<InterfaceAmplitude>,
        #[serde(flatten)]
        result: &'a LimitCycle,
    }
    let out = Out {
        frequency_hz: lc.limit_cycle.as_ref().map(|c| c.frequency_hz),
        interfaces: lc.limit_cycle.as_ref().map(|c| c.interfaces.clone()).unwrap_or_default(),
        result: &lc,
    };
    emit(json, &model, m.units, &out, || report::limit_cycle_table(&lc))
}

pub fn harmonic_balance(a: HarmonicArgs) -> Result<(), Error> {
    let m = load(&a.model)?;
    let set = whirl::analysis::harmonic_balance::HarmonicSettings {
        samples: a.samples,
        unbalance: unbalances(&a.unbalance, &m)?,
        gravity: a.gravity,
        probes: station_list("--probes", a.probes.as_deref(), &m)?,
        self_excited: a.self_excited,
        ..whirl::analysis::harmonic_balance::HarmonicSettings::new(a.speed, a.harmonics)
    };
    let hb = whirl::analysis::harmonic_balance::harmonic_balance(&System::new(&m)?, &set)?;
    emit(a.json, &a.model, m.units, &hb, || report::harmonic_balance_table(&hb, m.units))?;
    svg_out(&a.svg, || plot::harmonic_balance_svg(&hb, m.units, title_or(&m, "harmonic balance")))
}

pub fn simulate(a: SimulateArgs) -> Result<(), Error> {
    let (speed, end_rpm) = speeds(&a)?;
    if !(0.0..1.0).contains(&a.tolerance) {
        return Err(arg_err("--tolerance", whirl::io::num(a.tolerance), "must be 0 (fixed steps) or a relative error per step below 1"));
    }
    if let Some(b) = a.band
        && !(b > 0.0 && b.is_finite())
    {
        return Err(arg_err("--band", whirl::io::num(b), "must be a finite cutoff frequency > 0 Hz"));
    }
    let m = load(&a.model)?;
    let unbalance = unbalances(&a.unbalance, &m)?;
    let probes = station_list("--probes", a.probes.as_deref(), &m)?;
    let initial = initials(&a, &m)?;
    let sys = System::new(&m)?;
    let set = SimulationSettings {
        end_rpm,
        tolerance: (a.tolerance > 0.0).then_some(a.tolerance),
        initial,
        unbalance,
        gravity: a.gravity,
        probes,
        rho_inf: a.rho_inf,
        method: a.method.into(),
        band_hz: a.band,
        ..SimulationSettings::new(speed, a.duration, a.dt)
    };
    let s = whirl::analysis::simulate::simulate(&sys, &set)?;
    emit(a.json, &a.model, m.units, &s, || report::simulation_table(&s, m.units))?;
    let title = title_or(&m, "simulation");
    svg_out(&a.svg, || plot::simulation_svg(&s, m.units, title))?;
    svg_out(&a.spectrum_svg, || plot::spectrum_svg(&s, m.units, title))?;
    svg_out(&a.waterfall_svg, || plot::waterfall_svg(&s, m.units, title))?;
    svg_out(&a.csv, || {
        let (unit, _) = m.units.vibration();
        let what = format!("{title}: whirl simulate {}\nspeed in rpm, keyphasor once per revolution, x and y of each probe in {unit}", a.model.display());
        whirl::io::test_data::to_csv(&whirl::io::test_data::from_simulation(&s, m.units), &what)
    })
}

/// The speed at the start, rpm, and at the end of a run-up or coast-down (`--run-up A:B`;
/// none at constant `--speed`).
fn speeds(a: &SimulateArgs) -> Result<(f64, Option<f64>), Error> {
    Ok(match &a.run_up {
        Some(r) => {
            let bad = || arg_err("--run-up", r, "must be A:B in rpm, the speeds at the start and the end (B < A for a coast-down)");
            let (a, b) = pair(r, bad)?;
            (speed_arg("--run-up", a)?, Some(speed_arg("--run-up", b)?))
        }
        None => (speed_arg("--speed", a.speed.ok_or_else(|| arg_err("--speed", "missing", "is needed unless --run-up A:B is given"))?)?, None),
    })
}

/// Every `--initial` displacement, then every `--initial-velocity`.
fn initials(a: &SimulateArgs, m: &whirl::Model) -> Result<Vec<Initial>, Error> {
    let mut ics = Vec::new();
    for (list, velocity) in [(&a.initial, false), (&a.initial_velocity, true)] {
        for s in list {
            ics.push(initial_arg(s, velocity, m)?);
        }
    }
    Ok(ics)
}
