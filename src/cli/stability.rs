//! `threshold`, `calibrate`, `modal-damping` and `level1`: the speed at which the rotor goes
//! unstable, an interface calibrated to a measured threshold or modal damping, and the API
//! Level I screen.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use whirl::Error;
use whirl::analysis::modes::ModalOptions;
use whirl::analysis::threshold::ThresholdSettings;
use whirl::analysis::{campbell, threshold};
use whirl::assembly::System;
use whirl::io::speeds::parse_range;
use whirl::output::{svg as plot, table as report};
use whirl::units::Quantity;

use super::args::{arg_err, span, speed_arg, stage_arg, unbalances};
use super::output::{emit, load, svg_out, title_or};
use crate::{CalibrateArgs, Level1Args, ModalDampingArgs, ThresholdArgs};

pub fn threshold(mut a: ThresholdArgs) -> Result<(), Error> {
    if !a.unbalance.is_empty() {
        return versus_unbalance(a);
    }
    match a.amplitude.take() {
        Some(list) => versus_amplitude(a, &list),
        None => linear(a),
    }
}

/// `threshold --unbalance ST:MAG:DEG …`: the friction interface linearized at the slip the
/// unbalance response puts across it.
fn versus_unbalance(a: ThresholdArgs) -> Result<(), Error> {
    let ThresholdArgs { model, range, step, json, svg, mode_svg, max_frequency, amplitude: _, unbalance } = a;
    let (lo, hi) = span(&range)?;
    if svg.is_some() || mode_svg.is_some() {
        return Err(arg_err("--svg", "with --unbalance", "is drawn for one linearization; leave out --unbalance to draw it"));
    }
    if let Some(f) = max_frequency {
        return Err(arg_err("--max-frequency", f, "chooses the least stable mode of a stable range, which --unbalance does not report; leave it out"));
    }
    let m = load(&model)?;
    let ub = unbalances(&unbalance, &m)?;
    let sys = System::new(&m)?;
    let t = whirl::analysis::disturbance::versus_unbalance(&sys, &ThresholdSettings { step, ..ThresholdSettings::new(lo, hi) }, &ub)?;
    super::output::warn(&t.warnings);
    emit(json, &model, m.units, &t, || report::disturbance_table(&t))
}

/// `threshold --amplitude A1,A2,…`: the threshold of each describing-function linearization.
fn versus_amplitude(a: ThresholdArgs, list: &str) -> Result<(), Error> {
    let ThresholdArgs { model, range, step, json, svg, mode_svg, max_frequency, amplitude: _, unbalance: _ } = a;
    let (lo, hi) = span(&range)?;
    if svg.is_some() || mode_svg.is_some() {
        return Err(arg_err("--svg", "with --amplitude", "is drawn for one linearization; leave out --amplitude to draw it"));
    }
    let amps = list
        .split(',')
        .map(|a| a.trim().parse::<f64>().ok().filter(|v| *v > 0.0 && v.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(|| arg_err("--amplitude", list, "must be a comma-separated list of positive relative tilt amplitudes in rad, e.g. 1e-5,1e-4"))?;
    let m = load(&model)?;
    let sys = System::new(&m)?;
    let t = threshold::versus_amplitude(&sys, &ThresholdSettings { step, max_frequency_hz: max_frequency, ..ThresholdSettings::new(lo, hi) }, &amps)?;
    emit(json, &model, m.units, &serde_json::json!({ "range_rpm": [lo, hi], "threshold_vs_amplitude": t }), || report::amplitude_threshold_table(&t, lo, hi))
}

/// `threshold` of the linear model, with its stability map and unstable mode.
fn linear(a: ThresholdArgs) -> Result<(), Error> {
    let ThresholdArgs { model, range, step, json, svg, mode_svg, max_frequency, amplitude: _, unbalance: _ } = a;
    let (lo, hi) = span(&range)?;
    let m = load(&model)?;
    let sys = System::new(&m)?;
    let t = threshold::threshold(&sys, &ThresholdSettings { step, max_frequency_hz: max_frequency, ..ThresholdSettings::new(lo, hi) })?;
    emit(json, &model, m.units, &t, || report::threshold_table(&t))?;
    if svg.is_some() {
        let g = parse_range(&format!("{lo}:{hi}:{}", step.max((hi - lo) / 400.0))).map_err(|e| arg_err("--step", step, e))?;
        let c = campbell::campbell(&sys, &g, 8, ModalOptions::default())?;
        svg_out(&svg, || plot::stability_svg(&c, t.threshold_rpm, &format!("stability map: {}", m.title)))?;
    }
    if mode_svg.is_some() {
        let (Some(at), Some(um)) = (t.threshold_rpm, &t.unstable_mode) else {
            return Err(Error::NoResult {
                analysis: "--mode-svg",
                why: format!("the model is stable over {lo}..{hi} rpm, so there is no unstable mode to draw"),
            });
        };
        svg_out(&mode_svg, || plot::mode_shape_svg(&m, &um.mode, at))?;
    }
    Ok(())
}

pub fn calibrate(a: CalibrateArgs) -> Result<(), Error> {
    let CalibrateArgs { model, connection, target_threshold, target_frequency, range, step, c_min, c_max, json } = a;
    let (lo, hi) = span(&range)?;
    let m = load(&model)?;
    let fc = m.units.to_si(Quantity::MomentDamping);
    let s = whirl::calibrate::Settings { range: (lo, hi), step, c_min: c_min * fc, c_max: c_max * fc, tol_rpm: 0.5 };
    let c = whirl::calibrate::calibrate(&m, &connection, target_threshold, target_frequency, s)?;
    emit(json, &model, m.units, &c, || report::calibration_table(&c, m.units))
}

pub fn modal_damping(a: ModalDampingArgs) -> Result<(), Error> {
    let zeta = match (a.damping_ratio, a.log_dec) {
        (Some(z), None) => z,
        // δ = 2πζ/√(1 − ζ²)
        (None, Some(d)) if d > 0.0 && d.is_finite() => d / (4.0 * std::f64::consts::PI.powi(2) + d * d).sqrt(),
        (None, Some(d)) => return Err(arg_err("--log-dec", whirl::io::num(d), "must be a measured logarithmic decrement > 0")),
        _ => return Err(arg_err("--damping-ratio/--log-dec", "both or neither", "give the measured damping as one of them")),
    };
    let speed = speed_arg("--speed", a.speed)?;
    if !(a.c_min > 0.0 && a.c_min.is_finite()) {
        return Err(arg_err("--c-min", whirl::io::num(a.c_min), "must be a finite moment damping > 0 (the model's units)"));
    }
    if !(a.c_max > a.c_min && a.c_max.is_finite()) {
        return Err(arg_err("--c-max", whirl::io::num(a.c_max), "must be a finite moment damping above --c-min"));
    }
    let m = load(&a.model)?;
    let fc = m.units.to_si(Quantity::MomentDamping);
    let t = whirl::calibrate::modal_damping::ModalTarget {
        frequency_hz: a.frequency,
        damping_ratio: zeta,
        speed_rpm: speed,
        free_free: a.free_free,
        c_range: (a.c_min * fc, a.c_max * fc),
    };
    let r = whirl::calibrate::modal_damping::modal_damping(&m, &a.connection, &t)?;
    emit(a.json, &a.model, m.units, &r, || report::modal_damping_table(&r, m.units))?;
    svg_out(&a.svg, || plot::modal_damping_svg(&r, m.units, title_or(&m, "modal damping")))
}

pub fn level1(a: Level1Args) -> Result<(), Error> {
    let Level1Args { model, speed, stage, axial, json, svg } = a;
    let speed = speed_arg("--speed", speed)?;
    let m = load(&model)?;
    let stages = stage.iter().map(|s| stage_arg(s, axial, &m)).collect::<Result<Vec<_>, _>>()?;
    let r = whirl::analysis::level1::level1(&m, speed, &stages)?;
    emit(json, &model, m.units, &r, || report::level1_table(&r, m.units))?;
    svg_out(&svg, || plot::level1_svg(&r, m.units, title_or(&m, "Level I")))
}
