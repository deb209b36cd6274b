//! `modes`, `free-free`, `campbell` and `critical-map`: eigenvalues at one speed, versus speed
//! and versus bearing stiffness.

use serde::Serialize;

use whirl::Error;
use whirl::analysis::modes::ModalOptions;
use whirl::analysis::{campbell, critical_map, free_free, modes};
use whirl::assembly::System;
use whirl::output::{svg as plot, table as report};
use whirl::units::Quantity;

use super::args::{arg_err, count_arg, grid, speed_arg};
use super::output::{emit, load, svg_out, warn};
use crate::{CampbellArgs, CriticalMapArgs, FreeFreeArgs, ModesArgs};

#[derive(Serialize)]
struct ModesOut<'a> {
    speed_rpm: f64,
    stable: bool,
    modes: &'a [modes::Mode],
    overdamped_roots: &'a [[f64; 2]],
    rigid_body_modes: usize,
    neutral: bool,
    warnings: &'a [String],
}

impl<'a> ModesOut<'a> {
    /// The JSON of a modal result with its `n` lowest modes.
    fn of(r: &'a modes::ModalResult, n: usize) -> Self {
        ModesOut {
            speed_rpm: r.speed_rpm,
            stable: r.stable,
            modes: &r.modes[..n.min(r.modes.len())],
            overdamped_roots: &r.overdamped_roots,
            rigid_body_modes: r.rigid_body_modes,
            neutral: r.neutral,
            warnings: &r.warnings,
        }
    }
}

pub fn modes(a: ModesArgs) -> Result<(), Error> {
    let ModesArgs { model, speed, modes: n, json, svg, mode } = a;
    let speed = speed_arg("--speed", speed)?;
    let n = count_arg("--modes", n, 1, 10_000)?;
    let m = load(&model)?;
    let sys = System::new(&m)?;
    // a large model's lowest modes come from the sparse solver (the verdict then covers
    // them, and the result says so); a small one's from the dense solver, all of them
    let lowest = modes::sparse_path(&sys).then_some(n);
    let r = modes::analyze(&sys, speed, ModalOptions { lowest, ..Default::default() })?;
    let out = ModesOut::of(&r, n);
    emit(json, &model, m.units, &out, || report::modes_table(&r, n, m.units))?;
    if svg.is_some() {
        let md = r
            .modes
            .get(mode.wrapping_sub(1))
            .ok_or_else(|| arg_err("--mode", mode, format!("there are {} modes to draw (1..{})", r.modes.len(), r.modes.len())))?;
        svg_out(&svg, || plot::mode_shape_svg(&m, md, speed))?;
    }
    Ok(())
}

pub fn free_free(a: FreeFreeArgs) -> Result<(), Error> {
    let FreeFreeArgs { model, speed, modes: n, json } = a;
    let speed = speed_arg("--speed", speed)?;
    let n = count_arg("--modes", n, 1, 10_000)?;
    let m = load(&model)?;
    let r = free_free::free_free(&m, speed, ModalOptions::default())?;
    let out = ModesOut::of(&r, n);
    emit(json, &model, m.units, &out, || format!("free-free (ground connections and non-rotating shafts removed)\n{}", report::modes_table(&r, n, m.units)))
}

pub fn campbell(a: CampbellArgs) -> Result<(), Error> {
    let CampbellArgs { model, speeds, modes: n, json, svg, stability_svg } = a;
    let n = count_arg("--modes", n, 1, 1000)?;
    let sp = grid(&speeds)?;
    let m = load(&model)?;
    let sys = System::new(&m)?;
    let c = campbell::campbell(&sys, &sp, n, ModalOptions::default())?;
    emit(json, &model, m.units, &c, || report::campbell_table(&c))?;
    let title = format!("Campbell diagram: {}", if m.title.is_empty() { model.display().to_string() } else { m.title.clone() });
    svg_out(&svg, || plot::campbell_svg(&c, &title))?;
    svg_out(&stability_svg, || plot::stability_svg(&c, None, "stability map"))
}

pub fn critical_map(a: CriticalMapArgs) -> Result<(), Error> {
    let CriticalMapArgs { model, kmin, kmax, points, modes: n, bearings, json, svg } = a;
    let m = load(&model)?;
    let f = m.units.to_si(Quantity::Stiffness);
    let (dlo, dhi) = critical_map::default_range(&m);
    let (lo, hi) = (kmin.map_or(dlo, |k| k * f), kmax.map_or(dhi, |k| k * f));
    let c = critical_map::critical_map(&m, &bearings, lo, hi, points, count_arg("--modes", n, 1, 100)?)?;
    warn(&c.warnings);
    emit(json, &model, m.units, &c, || report::critical_map_table(&c, m.units))?;
    svg_out(&svg, || plot::critical_map_svg(&c, m.units))
}
