//! `whirl` command line: a thin shell over the library. Each subcommand loads a model, calls
//! one analysis and prints its table (or JSON with `--json`); `--svg` writes a plot.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use serde::Serialize;

use whirl::assembly::System;
use whirl::modes::ModalOptions;
use whirl::{campbell, critical_map, input, modes, plot, report, threshold, Error};

#[derive(Parser)]
#[command(name = "whirl", version, about = "Rotordynamic stability of built-up rotors with slipping shrink fits")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Damped eigenvalues, log decrement, whirl and mode shapes at one speed
    Modes {
        model: PathBuf,
        #[arg(long, default_value_t = 0.0)]
        speed: f64,
        /// number of modes to report
        #[arg(long, default_value_t = 10)]
        modes: usize,
        #[arg(long)]
        json: bool,
        /// write the mode shape of mode --mode to this SVG file
        #[arg(long)]
        svg: Option<PathBuf>,
        /// which mode (1-based) to draw with --svg
        #[arg(long, default_value_t = 1)]
        mode: usize,
    },
    /// Campbell diagram with mode tracking and damped critical speeds
    Campbell {
        model: PathBuf,
        /// START:STOP:STEP in rpm
        #[arg(long, default_value = "0:10000:100")]
        speeds: String,
        #[arg(long, default_value_t = 8)]
        modes: usize,
        #[arg(long)]
        json: bool,
        /// Campbell diagram SVG
        #[arg(long)]
        svg: Option<PathBuf>,
        /// stability map (log dec vs speed) SVG
        #[arg(long)]
        stability_svg: Option<PathBuf>,
    },
    /// Threshold speed of instability
    Threshold {
        model: PathBuf,
        /// START:STOP in rpm
        #[arg(long, default_value = "0:20000")]
        range: String,
        /// scan step in rpm before root finding
        #[arg(long, default_value_t = 100.0)]
        step: f64,
        #[arg(long)]
        json: bool,
        /// stability map SVG with the threshold marked
        #[arg(long)]
        svg: Option<PathBuf>,
        /// mode shape of the unstable mode, SVG
        #[arg(long)]
        mode_svg: Option<PathBuf>,
    },
    /// Undamped critical speeds versus bearing stiffness
    CriticalMap {
        model: PathBuf,
        /// lowest stiffness, in the model's units (default: 1e-2 × the mean bearing kxx)
        #[arg(long)]
        kmin: Option<f64>,
        /// highest stiffness (default: 1e2 × the mean bearing kxx)
        #[arg(long)]
        kmax: Option<f64>,
        #[arg(long, default_value_t = 25)]
        points: usize,
        #[arg(long, default_value_t = 4)]
        modes: usize,
        /// connections to sweep (ids or i-j), comma separated; default every [[bearing]]
        #[arg(long, value_delimiter = ',')]
        bearings: Vec<String>,
        #[arg(long)]
        json: bool,
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// Free-free modes (ground connections and non-rotating shafts removed), as in a rap test
    FreeFree {
        model: PathBuf,
        #[arg(long, default_value_t = 0.0)]
        speed: f64,
        #[arg(long, default_value_t = 6)]
        modes: usize,
        #[arg(long)]
        json: bool,
    },
    /// Interference fits of concentric rotating rings: pressure and fit versus speed,
    /// contact loss, stresses, yield (seed App. A)
    Fit {
        file: PathBuf,
        /// START:STOP:STEP in rpm
        #[arg(long, default_value = "0:15000:1000")]
        speeds: String,
        /// report the speed at which each fit is down to this radial fit (file's length unit)
        #[arg(long)]
        fit_target: Option<f64>,
        /// speed (rpm) of the stress distribution
        #[arg(long, default_value_t = 0.0)]
        stress_speed: f64,
        #[arg(long)]
        json: bool,
        /// pressure and fit versus speed, SVG
        #[arg(long)]
        svg: Option<PathBuf>,
        /// stress distribution across the rings at --stress-speed, SVG
        #[arg(long)]
        stress_svg: Option<PathBuf>,
        /// normalised stresses at rest versus the fit of the outermost interface, SVG
        #[arg(long)]
        yield_svg: Option<PathBuf>,
        /// more fit files whose first interface's fit at speed is drawn with this one in
        /// --compare-svg
        #[arg(long)]
        compare: Vec<PathBuf>,
        /// speeds (rpm) marked on --compare-svg, e.g. measured thresholds
        #[arg(long)]
        mark: Vec<f64>,
        #[arg(long)]
        compare_svg: Option<PathBuf>,
    },
    /// Calibrate an interface's moment damping (and stiffness) to a measured threshold
    /// (and unstable-mode frequency)
    Calibrate {
        model: PathBuf,
        /// the interface: its id, or its stations as i-j
        #[arg(long)]
        connection: String,
        #[arg(long)]
        target_threshold: f64,
        #[arg(long)]
        target_frequency: Option<f64>,
        /// threshold search range START:STOP (rpm)
        #[arg(long, default_value = "0:20000")]
        range: String,
        #[arg(long, default_value_t = 100.0)]
        step: f64,
        /// bounds of the moment damping, model units
        #[arg(long, default_value_t = 1e-3)]
        c_min: f64,
        #[arg(long, default_value_t = 1e9)]
        c_max: f64,
        #[arg(long)]
        json: bool,
    },
    /// Parametric study: first critical and threshold for every case of a study file
    Study {
        base: PathBuf,
        study: PathBuf,
        /// directory for study.csv, study.json, study.md and study.svg
        #[arg(long)]
        out: Option<PathBuf>,
        /// cases run at the same time
        #[arg(long, default_value_t = 2)]
        jobs: usize,
        #[arg(long)]
        json: bool,
    },
    /// Station table and a geometry plot of the model
    Geometry {
        model: PathBuf,
        #[arg(long)]
        svg: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Serialize)]
struct Envelope<'a, T: Serialize> {
    whirl_version: &'a str,
    model: String,
    units: whirl::units::UnitSystem,
    #[serde(flatten)]
    result: T,
}

fn emit<T: Serialize>(json: bool, model_path: &Path, m: &whirl::Model, result: &T, table: impl FnOnce() -> String) -> Result<(), Error> {
    if json {
        let env = Envelope { whirl_version: env!("CARGO_PKG_VERSION"), model: model_path.display().to_string(), units: m.units, result };
        let s = serde_json::to_string_pretty(&env).map_err(|e| Error::Io(e.to_string()))?;
        println!("{s}");
    } else {
        print!("{}", table());
    }
    Ok(())
}

fn svg_out(path: &Option<PathBuf>, text: impl FnOnce() -> String) -> Result<(), Error> {
    if let Some(p) = path {
        plot::write_atomic(p, &text())?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

#[derive(Serialize)]
struct ModesOut<'a> {
    speed_rpm: f64,
    stable: bool,
    modes: &'a [modes::Mode],
    real_roots: &'a [f64],
    rigid_body_modes: usize,
    warnings: &'a [String],
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.cmd {
        Cmd::Modes { model, speed, modes: n, json, svg, mode } => {
            let m = input::load(&model)?;
            let sys = System::new(&m)?;
            let r = modes::analyze(&sys, speed, ModalOptions::default())?;
            let out = ModesOut { speed_rpm: speed, stable: r.stable, modes: &r.modes[..n.min(r.modes.len())], real_roots: &r.real_roots, rigid_body_modes: r.rigid_body_modes, warnings: &r.warnings };
            emit(json, &model, &m, &out, || report::modes_table(&r, n))?;
            if let Some(md) = r.modes.get(mode.saturating_sub(1)) {
                svg_out(&svg, || plot::mode_shape_svg(&m, md, speed))?;
            }
        }
        Cmd::Campbell { model, speeds, modes: n, json, svg, stability_svg } => {
            let m = input::load(&model)?;
            let sys = System::new(&m)?;
            let sp = campbell::parse_range(&speeds).map_err(Error::Model)?;
            let c = campbell::campbell(&sys, &sp, n, ModalOptions::default())?;
            emit(json, &model, &m, &c, || report::campbell_table(&c))?;
            let title = format!("Campbell diagram: {}", if m.title.is_empty() { model.display().to_string() } else { m.title.clone() });
            svg_out(&svg, || plot::campbell_svg(&c, &title))?;
            svg_out(&stability_svg, || plot::stability_svg(&c, None, "stability map"))?;
        }
        Cmd::Threshold { model, range, step, json, svg, mode_svg } => {
            let m = input::load(&model)?;
            let sys = System::new(&m)?;
            let (lo, hi) = campbell::parse_span(&range).map_err(Error::Model)?;
            let t = threshold::threshold(&sys, lo, hi, step, ModalOptions::default())?;
            emit(json, &model, &m, &t, || report::threshold_table(&t))?;
            if svg.is_some() {
                let grid = campbell::parse_range(&format!("{lo}:{hi}:{}", step.max((hi - lo) / 400.0))).map_err(Error::Model)?;
                let c = campbell::campbell(&sys, &grid, 8, ModalOptions::default())?;
                svg_out(&svg, || plot::stability_svg(&c, t.threshold_rpm, &format!("stability map: {}", m.title)))?;
            }
            if let (Some(_), Some(at)) = (&mode_svg, t.threshold_rpm) {
                let r = modes::analyze(&sys, (at + 1.0).min(hi), ModalOptions::default())?;
                if let Some(md) = r.modes.iter().min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio)) {
                    svg_out(&mode_svg, || plot::mode_shape_svg(&m, md, at))?;
                }
            }
        }
        Cmd::CriticalMap { model, kmin, kmax, points, modes: n, bearings, json, svg } => {
            let m = input::load(&model)?;
            let f = m.units.to_si(whirl::units::Quantity::Stiffness);
            let ks: Vec<f64> = m
                .connections
                .iter()
                .filter(|c| c.kind == whirl::model::ConnectionKind::Bearing)
                .filter_map(|c| c.k[0][0].as_ref().map(|t| t.at(0.0)))
                .filter(|k| *k > 0.0)
                .collect();
            let mean = if ks.is_empty() { 1e7 } else { ks.iter().sum::<f64>() / ks.len() as f64 };
            let lo = kmin.map(|k| k * f).unwrap_or(mean * 1e-2);
            let hi = kmax.map(|k| k * f).unwrap_or(mean * 1e2);
            let c = critical_map::critical_map(&m, &bearings, lo, hi, points, n)?;
            emit(json, &model, &m, &c, || report::critical_map_table(&c))?;
            svg_out(&svg, || plot::critical_map_svg(&c))?;
        }
        Cmd::FreeFree { model, speed, modes: n, json } => {
            let m = input::load(&model)?;
            let ff = m.free_free();
            let sys = System::new(&ff)?;
            let r = modes::analyze(&sys, speed, ModalOptions::default())?;
            let out = ModesOut { speed_rpm: speed, stable: r.stable, modes: &r.modes[..n.min(r.modes.len())], real_roots: &r.real_roots, rigid_body_modes: r.rigid_body_modes, warnings: &r.warnings };
            emit(json, &model, &m, &out, || format!("free-free (ground connections and non-rotating shafts removed)\n{}", report::modes_table(&r, n)))?;
        }
        Cmd::Fit { file, speeds, fit_target, stress_speed, json, svg, stress_svg, yield_svg, compare, mark, compare_svg } => {
            let (fm, units, title) = input::load_fit(&file)?;
            let sp = campbell::parse_range(&speeds).map_err(Error::Model)?;
            let l = units.to_si(whirl::units::Quantity::Length);
            let r = whirl::fit::report(&fm, units, &sp, fit_target.map(|t| t * l), stress_speed);
            if json {
                let env = Envelope { whirl_version: env!("CARGO_PKG_VERSION"), model: file.display().to_string(), units, result: &r };
                println!("{}", serde_json::to_string_pretty(&env).map_err(|e| Error::Io(e.to_string()))?);
            } else {
                print!("{}", report::fit_table(&r, units, &title));
            }
            svg_out(&svg, || plot::fit_svg(&r, units, &title))?;
            svg_out(&stress_svg, || plot::fit_stress_svg(&r, units, &title))?;
            svg_out(&yield_svg, || plot::fit_yield_svg(&fm, units, fm.interfaces.len() - 1, &title))?;
            if compare_svg.is_some() {
                let mut others = Vec::new();
                for f in &compare {
                    let (m2, u2, t2) = input::load_fit(f)?;
                    if u2 != units {
                        return Err(Error::Model(format!("{} is in {:?} units, {} in {:?}; compare files of one unit system", f.display(), u2, file.display(), units)));
                    }
                    others.push((t2, whirl::fit::report(&m2, u2, &sp, None, 0.0)));
                }
                let mut curves = vec![(title.clone(), &r)];
                curves.extend(others.iter().map(|(t, rr)| (t.clone(), rr)));
                svg_out(&compare_svg, || plot::fit_compare_svg(&curves, &mark, fit_target, units))?;
            }
        }
        Cmd::Calibrate { model, connection, target_threshold, target_frequency, range, step, c_min, c_max, json } => {
            let m = input::load(&model)?;
            let (lo, hi) = campbell::parse_span(&range).map_err(Error::Model)?;
            let s = whirl::calibrate::Settings { range: (lo, hi), step, c_min, c_max, tol_rpm: 0.5 };
            let c = whirl::calibrate::calibrate(&m, &connection, target_threshold, target_frequency, s)?;
            emit(json, &model, &m, &c, || report::calibration_table(&c, m.units))?;
        }
        Cmd::Study { base, study, out, jobs, json } => {
            let st = whirl::study::load(&base, &study)?;
            let n = st.cases.len();
            eprintln!("running {n} cases");
            let progress = |d: usize, n: usize, name: &str| {
                let w = 30 * d / n;
                eprintln!("[{}{}] {d}/{n} {name}", "#".repeat(w), " ".repeat(30 - w));
            };
            let rs = whirl::study::run(&st, jobs, &progress);
            let md = whirl::study::markdown(&rs);
            if json {
                println!("{}", serde_json::to_string_pretty(&serde_json::json!({ "base": base.display().to_string(), "study": study.display().to_string(), "cases": rs })).map_err(|e| Error::Io(e.to_string()))?);
            } else {
                print!("{md}");
            }
            if let Some(dir) = out {
                plot::write_atomic(&dir.join("study.md"), &md)?;
                plot::write_atomic(&dir.join("study.csv"), &whirl::study::csv(&rs))?;
                plot::write_atomic(&dir.join("study.json"), &serde_json::to_string_pretty(&rs).map_err(|e| Error::Io(e.to_string()))?)?;
                if st.analysis == whirl::study::Analysis::Stability {
                    plot::write_atomic(&dir.join("study.svg"), &plot::study_svg(&rs, st.range.1))?;
                }
                eprintln!("wrote the study's files in {}", dir.display());
            }
        }
        Cmd::Geometry { model, svg, json } => {
            let m = input::load(&model)?;
            #[derive(Serialize)]
            struct Station {
                station: usize,
                z: f64,
                shaft: usize,
            }
            let lu = m.units.to_si(whirl::units::Quantity::Length);
            let st: Vec<Station> = (1..=m.n_stations()).map(|s| Station { station: s, z: m.station_z(s) / lu, shaft: m.shaft_of_station(s) + 1 }).collect();
            emit(json, &model, &m, &serde_json::json!({ "stations": st }), || report::geometry_table(&m))?;
            svg_out(&svg, || plot::geometry_svg(&m))?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // whirl runs one eigen-solve per core across speeds; faer's own threads would only
    // compete with those (measured: a 392-state eigen-solve is 2.6x faster sequential)
    faer::set_global_parallelism(faer::Par::Seq);
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            match e {
                Error::Input(_) => ExitCode::from(2),
                _ => ExitCode::from(1),
            }
        }
    }
}
