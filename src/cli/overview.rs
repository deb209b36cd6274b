//! `report` and `geometry`: the model as a whole, in one HTML page or as its station table.

use serde::Serialize;

use whirl::Error;
use whirl::io::fit_file;
use whirl::io::write::write_atomic;
use whirl::output::{svg as plot, table as report};

use super::args::{grid, unbalances};
use super::output::{emit, load, svg_out};
use crate::{BearingArgs, GeometryArgs, ReportArgs};

pub fn report(a: ReportArgs) -> Result<(), Error> {
    let ReportArgs { model, out, speeds, unbalance, fit } = a;
    let sp = grid(&speeds)?;
    let m = load(&model)?;
    let unbalance = unbalances(&unbalance, &m)?;
    let fit = match &fit {
        Some(f) => {
            let (fm, fu, _) = fit_file::load_fit(f)?;
            Some((fm, fu))
        }
        None => None,
    };
    let set = whirl::output::report::ReportSettings { speeds: sp, unbalance, fit, source: model.display().to_string() };
    let page = whirl::output::report::html(&m, &set)?;
    let path = out.join("report.html");
    write_atomic(&path, &page)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

use whirl::analysis::bearing::Sweep;

pub fn bearing(a: BearingArgs) -> Result<(), Error> {
    let BearingArgs { model, name, speeds, json, svg } = a;
    let sp = grid(&speeds)?;
    let m = load(&model)?;
    let title = if m.title.is_empty() { model.display().to_string() } else { m.title.clone() };
    match whirl::analysis::bearing::sweep(&m, &name, &sp)? {
        Sweep::Journal(b) => {
            emit(json, &model, m.units, &b, || report::bearing_table(&b, m.units))?;
            svg_out(&svg, || plot::bearing_svg(&b, m.units, &title))
        }
        Sweep::Seal(s) => {
            emit(json, &model, m.units, &s, || report::seal_table(&s, m.units))?;
            svg_out(&svg, || plot::seal_svg(&s, m.units, &title))
        }
        Sweep::Labyrinth(s) => {
            emit(json, &model, m.units, &s, || report::labyrinth_table(&s, m.units))?;
            svg_out(&svg, || plot::labyrinth_svg(&s, m.units, &title))
        }
    }
}

pub fn geometry(a: GeometryArgs) -> Result<(), Error> {
    let GeometryArgs { model, svg, json } = a;
    let m = load(&model)?;
    #[derive(Serialize)]
    struct Station {
        station: usize,
        /// axial position, m
        z: f64,
        shaft: usize,
    }
    let st: Vec<Station> = (1..=m.n_stations()).map(|s| Station { station: s, z: m.station_z(s), shaft: m.shaft_of_station(s) + 1 }).collect();
    emit(json, &model, m.units, &serde_json::json!({ "stations": st }), || report::geometry_table(&m))?;
    svg_out(&svg, || plot::geometry_svg(&m))
}
