//! `fit`: interference fits of rotating rings versus speed, from a fit file.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use whirl::Error;
use whirl::io::fit_file;
use whirl::output::{svg as plot, table as report};
use whirl::units::Quantity;

use super::args::{arg_err, grid, speed_arg};
use super::output::{emit, svg_out};
use crate::FitArgs;

pub fn fit(a: FitArgs) -> Result<(), Error> {
    let sp = grid(&a.speeds)?;
    let stress_speed = speed_arg("--stress-speed", a.stress_speed)?;
    for &v in &a.mark {
        speed_arg("--mark", v)?;
    }
    let (fm, units, title) = fit_file::load_fit(&a.file)?;
    let l = units.to_si(Quantity::Length);
    if let Some(t) = a.fit_target.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(arg_err("--fit-target", t, "must be a radial fit ≥ 0 in the file's length unit"));
    }
    let target = a.fit_target.map(|t| t * l);
    let r = whirl::fit::report(&fm, &sp, target, stress_speed)?;
    emit(a.json, &a.file, units, &r, || report::fit_table(&r, units, &title))?;
    svg_out(&a.svg, || plot::fit_svg(&r, units, &title))?;
    svg_out(&a.stress_svg, || plot::fit_stress_svg(&r, units, &title))?;
    svg_out(&a.yield_svg, || plot::fit_yield_svg(&fm, units, fm.interfaces.len() - 1, &title))?;
    if a.compare_svg.is_some() {
        compare_svg(&a, &sp, (title, &r), target, units)?;
    }
    Ok(())
}

/// `--compare-svg`: the first interface's fit at speed of this file (`this`: its title and
/// report) and of each `--compare` file, with the `--mark` speeds and the target fit (SI).
fn compare_svg(a: &FitArgs, sp: &[f64], this: (String, &whirl::fit::FitReport), target: Option<f64>, units: whirl::units::UnitSystem) -> Result<(), Error> {
    let mut others = Vec::new();
    for f in &a.compare {
        let (m2, _, t2) = fit_file::load_fit(f)?;
        others.push((t2, whirl::fit::report(&m2, sp, None, 0.0)?));
    }
    let mut curves = vec![this];
    curves.extend(others.iter().map(|(t, rr)| (t.clone(), rr)));
    svg_out(&a.compare_svg, || plot::fit_compare_svg(&curves, &a.mark, target, units))
}
