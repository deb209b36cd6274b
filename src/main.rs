//! `whirl` command line: a thin shell over the library. Each subcommand loads a model, calls
//! one analysis and prints its table (or JSON with `--json`); `--svg` writes a plot.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use serde::Serialize;

use whirl::Error;
use whirl::analysis::modes::ModalOptions;
use whirl::analysis::threshold::ThresholdSettings;
use whirl::analysis::{campbell, critical_map, free_free, modes, threshold};
use whirl::assembly::System;
use whirl::io::speeds::{parse_range, parse_span};
use whirl::io::write::{write_all, write_atomic};
use whirl::io::{fit_file, model_file};
use whirl::output::{svg as plot, table as report};
use whirl::units::Quantity;

#[derive(Parser)]
#[command(name = "whirl", version, about = "Rotordynamic stability of built-up rotors with slipping shrink fits")]
struct Cli {
    /// no progress bar on stderr (there is none either when stderr is not a terminal)
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    cmd: Cmd,
}

/// The progress bar of long analyses on a terminal's stderr: task, bar, percent, and the time
/// left extrapolated from the time so far; drawn at most every 0.2 s and only once a task has
/// run for half a second, erased when it ends.
struct Bar {
    last: std::sync::Mutex<f64>,
}

impl whirl::progress::Reporter for Bar {
    fn report(&self, task: &str, done: usize, total: usize, elapsed: f64) {
        let Ok(mut last) = self.last.lock() else { return };
        if elapsed < 0.5 || elapsed - *last < 0.2 {
            return;
        }
        *last = elapsed;
        let frac = done as f64 / total as f64;
        let width = 30;
        let fill = (frac * width as f64).round() as usize;
        let left = if frac > 0.0 { format!("about {:.0} s left", elapsed * (1.0 - frac) / frac) } else { "…".into() };
        eprint!("\r\x1b[K{task} [{}{}] {:>3.0}%  {elapsed:.0} s, {left}", "#".repeat(fill), ".".repeat(width - fill.min(width)), 100.0 * frac);
    }
    fn finish(&self, _task: &str) {
        if let Ok(mut last) = self.last.lock() {
            if *last > 0.0 {
                eprint!("\r\x1b[K");
            }
            *last = 0.0;
        }
    }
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
        /// report as "least stable" of a stable range only modes below this frequency, Hz
        /// (default: ten times the top speed's running frequency)
        #[arg(long)]
        max_frequency: Option<f64>,
        /// threshold versus amplitude: friction interfaces linearized by their describing
        /// function at each relative tilt amplitude A1,A2,… (rad)
        #[arg(long)]
        amplitude: Option<String>,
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
    /// contact loss, stresses, yield (Jafri 2007, App. A)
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
        /// bounds of the moment damping, in the model's units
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
    /// Limit cycle of a friction (coulomb or stick-slip) interface by its describing function:
    /// the steady whirl amplitude and frequency at one speed
    LimitCycle {
        model: PathBuf,
        #[arg(long)]
        speed: f64,
        /// relative tilt amplitudes searched, rad, LOW:HIGH
        #[arg(long, default_value = "1e-9:0.1")]
        amplitudes: String,
        #[arg(long)]
        json: bool,
    },
    /// Time integration with the nonlinear (friction) interface laws at constant speed: the
    /// relative tilt across each friction interface and the steady whirl it settles at
    Simulate {
        model: PathBuf,
        #[arg(long)]
        speed: Option<f64>,
        /// simulated time, s
        #[arg(long)]
        duration: f64,
        /// the largest time step, s (the fixed step with --tolerance 0)
        #[arg(long, default_value_t = 1e-4)]
        dt: f64,
        /// relative local error per step for the step control; 0: fixed steps of --dt
        #[arg(long, default_value_t = 1e-6)]
        tolerance: f64,
        /// run up (or coast down) linearly from A to B rpm over the duration, A:B (replaces --speed)
        #[arg(long)]
        run_up: Option<String>,
        /// initial displacement STATION:DOF=VALUE (DOF x, y, ax, ay; model length unit or rad), repeatable
        #[arg(long)]
        initial: Vec<String>,
        /// initial velocity STATION:DOF=VALUE (length unit/s or rad/s), repeatable
        #[arg(long)]
        initial_velocity: Vec<String>,
        /// unbalance STATION:MAGNITUDE:PHASE (kg·m or oz·in as the model's units; degrees), repeatable
        #[arg(long)]
        unbalance: Vec<String>,
        /// gravity in −y
        #[arg(long)]
        gravity: bool,
        /// the generalized-α method's spectral radius at infinite frequency (1: no numerical damping)
        #[arg(long, default_value_t = 0.8)]
        rho_inf: f64,
        /// stations to record, S1,S2,… (default: the disks)
        #[arg(long)]
        probes: Option<String>,
        #[arg(long)]
        json: bool,
        /// relative tilt versus time, its orbit and the probes' orbits, SVG
        #[arg(long)]
        svg: Option<PathBuf>,
        /// spectra of the steady part (last half) of the probes and interfaces, SVG
        #[arg(long)]
        spectrum_svg: Option<PathBuf>,
        /// waterfall of the first probe's x over the run (for a run-up or coast-down), SVG
        #[arg(long)]
        waterfall_svg: Option<PathBuf>,
    },
    /// Steady unbalance response: Bode, polar, deflected shape, amplification factors
    Response {
        model: PathBuf,
        /// unbalance STATION:MAGNITUDE:PHASE (kg·m or oz·in as the model's units; degrees), repeatable
        #[arg(long, required = true)]
        unbalance: Vec<String>,
        /// START:STOP:STEP in rpm
        #[arg(long, default_value = "0:10000:50")]
        speeds: String,
        /// stations to report, S1,S2,… (default: every station)
        #[arg(long)]
        probes: Option<String>,
        /// operating speed range A:B in rpm, for API 684 separation margins
        #[arg(long)]
        operating: Option<String>,
        #[arg(long)]
        json: bool,
        /// Bode plot (amplitude and phase versus speed) of the probes, SVG
        #[arg(long)]
        svg: Option<PathBuf>,
        /// polar plot of the probes' x response, SVG
        #[arg(long)]
        polar_svg: Option<PathBuf>,
        /// the rotor's deflected shape (orbit semi-major axis along the rotor) at --shape-speed, SVG
        #[arg(long)]
        shape_svg: Option<PathBuf>,
        /// speed of the deflected shape, rpm (default: the largest peak's)
        #[arg(long)]
        shape_speed: Option<f64>,
        /// the probes' orbits at --orbit-speeds, SVG
        #[arg(long)]
        orbit_svg: Option<PathBuf>,
        /// speeds of the orbits, rpm, R1,R2,… (the nearest grid speeds; default: each peak's)
        #[arg(long)]
        orbit_speeds: Option<String>,
    },
    /// Static deflection under gravity versus speed, turned sideways by rotating damping
    Deflection {
        model: PathBuf,
        /// START:STOP:STEP in rpm
        #[arg(long, default_value = "0:10000:1000")]
        speeds: String,
        /// stations to report, S1,S2,… (default: every station)
        #[arg(long)]
        stations: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// API Level I stability screen: anticipated cross-coupling Q_A, log dec versus applied Q, Q_0
    Level1 {
        model: PathBuf,
        /// maximum continuous speed, rpm
        #[arg(long)]
        speed: f64,
        /// a stage STATION:POWER:DIAMETER:HEIGHT[:DENSITY_RATIO] (power in kW or hp, lengths in
        /// the model's unit; density ratio discharge/suction, default 1), repeatable
        #[arg(long, required = true)]
        stage: Vec<String>,
        /// the stages are axial (B = 1.5) rather than centrifugal (B = 3)
        #[arg(long)]
        axial: bool,
        #[arg(long)]
        json: bool,
        /// log decrement versus applied cross-coupling, SVG
        #[arg(long)]
        svg: Option<PathBuf>,
    },
    /// One self-contained HTML report: model, Campbell, stability and threshold, mode shape,
    /// critical speed map, unbalance response, fit versus speed, warnings
    Report {
        model: PathBuf,
        /// folder to write report.html into (it must exist)
        #[arg(long)]
        out: PathBuf,
        /// START:STOP:STEP in rpm
        #[arg(long, default_value = "0:10000:100")]
        speeds: String,
        /// unbalance of the response section STATION:MAGNITUDE:PHASE (default 1e-4 kg·m at the heaviest disk), repeatable
        #[arg(long)]
        unbalance: Vec<String>,
        /// a fit file for the fit-versus-speed section
        #[arg(long)]
        fit: Option<PathBuf>,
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
    /// the model's unit system (JSON values are SI whatever it is)
    units: whirl::units::UnitSystem,
    #[serde(flatten)]
    result: T,
}

/// Print to stdout; a closed pipe (`whirl … | head`) ends the program quietly, as Unix tools
/// do, and any other write error is an error.
fn print_out(text: &str) -> Result<(), Error> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(Error::Io { path: "standard output".into(), source: e }),
    }
}

fn to_json<T: Serialize>(v: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(v).map(|s| s + "\n").map_err(|e| Error::Serialize { what: "JSON output", message: e.to_string() })
}

/// JSON (SI values, speeds in rpm, frequencies in Hz and cpm) or the text table.
fn emit<T: Serialize>(json: bool, model_path: &Path, units: whirl::units::UnitSystem, result: &T, table: impl FnOnce() -> String) -> Result<(), Error> {
    if json {
        let env = Envelope { whirl_version: env!("CARGO_PKG_VERSION"), model: model_path.display().to_string(), units, result };
        print_out(&to_json(&env)?)
    } else {
        print_out(&table())
    }
}

fn svg_out(path: &Option<PathBuf>, text: impl FnOnce() -> String) -> Result<(), Error> {
    if let Some(p) = path {
        write_atomic(p, &text())?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// Load a model, printing its notes (deprecated keys) to stderr.
fn load(path: &Path) -> Result<whirl::Model, Error> {
    let m = model_file::load(path)?;
    for n in &m.notes {
        eprintln!("warning: {n}");
    }
    Ok(m)
}

fn arg_err(name: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> Error {
    Error::InvalidArgument { name: name.into(), value: value.to_string(), expected: expected.into() }
}

/// A speed given on the command line: finite and ≥ 0 rpm.
fn speed_arg(name: &str, v: f64) -> Result<f64, Error> {
    if v.is_finite() && (0.0..=1e7).contains(&v) { Ok(v) } else { Err(arg_err(name, whirl::io::num(v), "must be a speed from 0 to 1e7 rpm")) }
}

/// `STATION:DOF=VALUE` with DOF one of x, y, ax, ay, the value in the model's units (length or
/// rad, or per second for a velocity).
fn initial_arg(s: &str, velocity: bool, m: &whirl::Model) -> Result<whirl::analysis::simulate::Initial, Error> {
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
fn unbalance_arg(s: &str, m: &whirl::Model) -> Result<whirl::analysis::response::Unbalance, Error> {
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

/// `STATION:POWER:DIAMETER:HEIGHT[:DENSITY_RATIO]`: a stage in the model's units (kW or hp;
/// m or in).
fn stage_arg(s: &str, axial: bool, m: &whirl::Model) -> Result<whirl::analysis::level1::Stage, Error> {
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

/// `S1,S2,…`: stations of the model.
fn station_list(name: &str, s: &str, m: &whirl::Model) -> Result<Vec<usize>, Error> {
    s.split(',')
        .map(|p| match p.trim().parse::<usize>() {
            Ok(k) if (1..=m.n_stations()).contains(&k) => Ok(k),
            _ => Err(arg_err(name, s, format!("must be a comma-separated list of stations 1 to {}", m.n_stations()))),
        })
        .collect()
}

/// A count given on the command line.
fn count_arg(name: &str, v: usize, lo: usize, hi: usize) -> Result<usize, Error> {
    if (lo..=hi).contains(&v) { Ok(v) } else { Err(arg_err(name, v, format!("must be from {lo} to {hi}"))) }
}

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

fn run(cli: Cli) -> Result<(), Error> {
    use std::io::IsTerminal;
    if !cli.quiet && std::io::stderr().is_terminal() {
        whirl::progress::set_reporter(Some(std::sync::Arc::new(Bar { last: std::sync::Mutex::new(0.0) })));
    }
    let span = |s: &str| parse_span(s).map_err(|e| arg_err("range", s, e));
    let grid = |s: &str| parse_range(s).map_err(|e| arg_err("speeds", s, e));
    match cli.cmd {
        Cmd::Modes { model, speed, modes: n, json, svg, mode } => {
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
        }
        Cmd::Campbell { model, speeds, modes: n, json, svg, stability_svg } => {
            let n = count_arg("--modes", n, 1, 1000)?;
            let sp = grid(&speeds)?;
            let m = load(&model)?;
            let sys = System::new(&m)?;
            let c = campbell::campbell(&sys, &sp, n, ModalOptions::default())?;
            emit(json, &model, m.units, &c, || report::campbell_table(&c))?;
            let title = format!("Campbell diagram: {}", if m.title.is_empty() { model.display().to_string() } else { m.title.clone() });
            svg_out(&svg, || plot::campbell_svg(&c, &title))?;
            svg_out(&stability_svg, || plot::stability_svg(&c, None, "stability map"))?;
        }
        Cmd::Threshold { model, range, step, json, svg, mode_svg, max_frequency, amplitude: Some(list) } => {
            let (lo, hi) = span(&range)?;
            if svg.is_some() || mode_svg.is_some() {
                return Err(arg_err("--svg", "with --amplitude", "is drawn for one linearization; leave out --amplitude to draw it"));
            }
            let amps =
                list.split(',').map(|a| a.trim().parse::<f64>().ok().filter(|v| *v > 0.0 && v.is_finite())).collect::<Option<Vec<f64>>>().ok_or_else(|| {
                    arg_err("--amplitude", &list, "must be a comma-separated list of positive relative tilt amplitudes in rad, e.g. 1e-5,1e-4")
                })?;
            let m = load(&model)?;
            let sys = System::new(&m)?;
            let t = threshold::versus_amplitude(&sys, &ThresholdSettings { step, max_frequency_hz: max_frequency, ..ThresholdSettings::new(lo, hi) }, &amps)?;
            emit(json, &model, m.units, &serde_json::json!({ "range_rpm": [lo, hi], "threshold_vs_amplitude": t }), || {
                report::amplitude_threshold_table(&t, lo, hi)
            })?;
        }
        Cmd::Threshold { model, range, step, json, svg, mode_svg, max_frequency, amplitude: None } => {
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
        }
        Cmd::CriticalMap { model, kmin, kmax, points, modes: n, bearings, json, svg } => {
            let m = load(&model)?;
            let f = m.units.to_si(Quantity::Stiffness);
            let (dlo, dhi) = critical_map::default_range(&m);
            let (lo, hi) = (kmin.map_or(dlo, |k| k * f), kmax.map_or(dhi, |k| k * f));
            let c = critical_map::critical_map(&m, &bearings, lo, hi, points, count_arg("--modes", n, 1, 100)?)?;
            for w in &c.warnings {
                eprintln!("warning: {w}");
            }
            emit(json, &model, m.units, &c, || report::critical_map_table(&c, m.units))?;
            svg_out(&svg, || plot::critical_map_svg(&c, m.units))?;
        }
        Cmd::FreeFree { model, speed, modes: n, json } => {
            let speed = speed_arg("--speed", speed)?;
            let n = count_arg("--modes", n, 1, 10_000)?;
            let m = load(&model)?;
            let r = free_free::free_free(&m, speed, ModalOptions::default())?;
            let out = ModesOut::of(&r, n);
            emit(json, &model, m.units, &out, || {
                format!("free-free (ground connections and non-rotating shafts removed)\n{}", report::modes_table(&r, n, m.units))
            })?;
        }
        Cmd::Fit { file, speeds, fit_target, stress_speed, json, svg, stress_svg, yield_svg, compare, mark, compare_svg } => {
            let sp = grid(&speeds)?;
            let stress_speed = speed_arg("--stress-speed", stress_speed)?;
            for &v in &mark {
                speed_arg("--mark", v)?;
            }
            let (fm, units, title) = fit_file::load_fit(&file)?;
            let l = units.to_si(Quantity::Length);
            if let Some(t) = fit_target.filter(|t| !(t.is_finite() && *t >= 0.0)) {
                return Err(arg_err("--fit-target", t, "must be a radial fit ≥ 0 in the file's length unit"));
            }
            let r = whirl::fit::report(&fm, &sp, fit_target.map(|t| t * l), stress_speed)?;
            emit(json, &file, units, &r, || report::fit_table(&r, units, &title))?;
            svg_out(&svg, || plot::fit_svg(&r, units, &title))?;
            svg_out(&stress_svg, || plot::fit_stress_svg(&r, units, &title))?;
            svg_out(&yield_svg, || plot::fit_yield_svg(&fm, units, fm.interfaces.len() - 1, &title))?;
            if compare_svg.is_some() {
                let mut others = Vec::new();
                for f in &compare {
                    let (m2, _, t2) = fit_file::load_fit(f)?;
                    others.push((t2, whirl::fit::report(&m2, &sp, None, 0.0)?));
                }
                let mut curves = vec![(title.clone(), &r)];
                curves.extend(others.iter().map(|(t, rr)| (t.clone(), rr)));
                svg_out(&compare_svg, || plot::fit_compare_svg(&curves, &mark, fit_target.map(|t| t * l), units))?;
            }
        }
        Cmd::Calibrate { model, connection, target_threshold, target_frequency, range, step, c_min, c_max, json } => {
            let (lo, hi) = span(&range)?;
            let m = load(&model)?;
            let fc = m.units.to_si(Quantity::MomentDamping);
            let s = whirl::calibrate::Settings { range: (lo, hi), step, c_min: c_min * fc, c_max: c_max * fc, tol_rpm: 0.5 };
            let c = whirl::calibrate::calibrate(&m, &connection, target_threshold, target_frequency, s)?;
            emit(json, &model, m.units, &c, || report::calibration_table(&c, m.units))?;
        }
        Cmd::Study { base, study, out, jobs, json } => {
            let jobs = count_arg("--jobs", jobs, 1, 256)?;
            let st = whirl::io::study_file::load(&base, &study)?;
            if let Some(dir) = &out {
                if !dir.is_dir() {
                    return Err(Error::io(dir.clone(), std::io::ErrorKind::NotFound, "the output folder does not exist; create it first"));
                }
                // a folder we cannot write to is found now, not after the whole study has run
                write_atomic(&dir.join(".whirl-write-check"), "")
                    .and_then(|_| std::fs::remove_file(dir.join(".whirl-write-check")).map_err(|e| Error::Io { path: dir.clone(), source: e }))?;
            }
            let n = st.cases.len();
            eprintln!("running {n} cases");
            let progress = |d: usize, n: usize, name: &str| {
                let w = 30 * d / n;
                eprintln!("[{}{}] {d}/{n} {name}", "#".repeat(w), " ".repeat(30 - w));
            };
            let rs = whirl::study::run(&st, jobs, &progress);
            let md = whirl::output::study::markdown(&rs);
            if json {
                print_out(&to_json(&serde_json::json!({ "base": base.display().to_string(), "study": study.display().to_string(), "cases": rs }))?)?;
            } else {
                print_out(&md)?;
            }
            if let Some(dir) = out {
                let mut files =
                    vec![(dir.join("study.md"), md.clone()), (dir.join("study.csv"), whirl::output::study::csv(&rs)), (dir.join("study.json"), to_json(&rs)?)];
                if st.analysis == whirl::study::Analysis::Stability {
                    files.push((dir.join("study.svg"), plot::study_svg(&rs, st.range.1)));
                }
                write_all(&files)?;
                eprintln!("wrote the study's files in {}", dir.display());
            }
        }
        Cmd::LimitCycle { model, speed, amplitudes, json } => {
            let speed = speed_arg("--speed", speed)?;
            let bad = || arg_err("--amplitudes", &amplitudes, "must be LOW:HIGH in rad with 0 < LOW < HIGH");
            let (lo, hi) = amplitudes.split_once(':').ok_or_else(bad)?;
            let (lo, hi): (f64, f64) = (lo.trim().parse().map_err(|_| bad())?, hi.trim().parse().map_err(|_| bad())?);
            if !(lo > 0.0 && hi > lo && hi.is_finite()) {
                return Err(bad());
            }
            let m = load(&model)?;
            let sys = System::new(&m)?;
            let set = whirl::analysis::limit_cycle::LimitCycleSettings { a_range: (lo, hi), ..whirl::analysis::limit_cycle::LimitCycleSettings::new(speed) };
            let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &set)?;
            #[derive(Serialize)]
            struct Out<'a> {
                frequency_hz: Option<f64>,
                interfaces: Vec<whirl::analysis::limit_cycle::InterfaceAmplitude>,
                #[serde(flatten)]
                result: &'a whirl::analysis::limit_cycle::LimitCycle,
            }
            let out = Out {
                frequency_hz: lc.limit_cycle.as_ref().map(|c| c.frequency_hz),
                interfaces: lc.limit_cycle.as_ref().map(|c| c.interfaces.clone()).unwrap_or_default(),
                result: &lc,
            };
            emit(json, &model, m.units, &out, || report::limit_cycle_table(&lc))?;
        }
        Cmd::Simulate {
            model,
            speed,
            duration,
            dt,
            tolerance,
            run_up,
            initial,
            initial_velocity,
            unbalance,
            gravity,
            rho_inf,
            probes,
            json,
            svg,
            spectrum_svg,
            waterfall_svg,
        } => {
            let (speed, end_rpm) = match &run_up {
                Some(r) => {
                    let bad = || arg_err("--run-up", r, "must be A:B in rpm, the speeds at the start and the end (B < A for a coast-down)");
                    let (a, b) = r.split_once(':').ok_or_else(bad)?;
                    let (a, b): (f64, f64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
                    (speed_arg("--run-up", a)?, Some(speed_arg("--run-up", b)?))
                }
                None => (speed_arg("--speed", speed.ok_or_else(|| arg_err("--speed", "missing", "is needed unless --run-up A:B is given"))?)?, None),
            };
            if !(0.0..1.0).contains(&tolerance) {
                return Err(arg_err("--tolerance", whirl::io::num(tolerance), "must be 0 (fixed steps) or a relative error per step below 1"));
            }
            let m = load(&model)?;
            let unbalance = unbalance.iter().map(|s| unbalance_arg(s, &m)).collect::<Result<Vec<_>, _>>()?;
            let probes = match &probes {
                Some(p) => station_list("--probes", p, &m)?,
                None => Vec::new(),
            };
            let mut ics = Vec::new();
            for (list, velocity) in [(&initial, false), (&initial_velocity, true)] {
                for s in list {
                    ics.push(initial_arg(s, velocity, &m)?);
                }
            }
            let sys = System::new(&m)?;
            let set = whirl::analysis::simulate::SimulationSettings {
                end_rpm,
                tolerance: (tolerance > 0.0).then_some(tolerance),
                initial: ics,
                unbalance,
                gravity,
                probes,
                rho_inf,
                ..whirl::analysis::simulate::SimulationSettings::new(speed, duration, dt)
            };
            let s = whirl::analysis::simulate::simulate(&sys, &set)?;
            emit(json, &model, m.units, &s, || report::simulation_table(&s, m.units))?;
            let title = if m.title.is_empty() { "simulation" } else { &m.title };
            svg_out(&svg, || plot::simulation_svg(&s, m.units, title))?;
            svg_out(&spectrum_svg, || plot::spectrum_svg(&s, m.units, title))?;
            svg_out(&waterfall_svg, || plot::waterfall_svg(&s, m.units, title))?;
        }
        Cmd::Response { model, unbalance, speeds, probes, operating, json, svg, polar_svg, shape_svg, shape_speed, orbit_svg, orbit_speeds } => {
            let sp = grid(&speeds)?;
            let operating = operating.as_deref().map(span).transpose()?;
            let m = load(&model)?;
            let unbalance = unbalance.iter().map(|s| unbalance_arg(s, &m)).collect::<Result<Vec<_>, _>>()?;
            let probes = match &probes {
                Some(p) => station_list("--probes", p, &m)?,
                None => Vec::new(),
            };
            let sys = System::new(&m)?;
            let r = whirl::analysis::response::response(&sys, &unbalance, &sp, &probes, operating)?;
            for w in &r.warnings {
                eprintln!("warning: {w}");
            }
            emit(json, &model, m.units, &r, || report::response_table(&r, m.units))?;
            let title = if m.title.is_empty() { "unbalance response" } else { &m.title };
            svg_out(&svg, || plot::bode_svg(&r, m.units, title))?;
            svg_out(&polar_svg, || plot::polar_svg(&r, m.units, title))?;
            if shape_svg.is_some() {
                let at = match shape_speed {
                    Some(v) => speed_arg("--shape-speed", v)?,
                    None => r.peaks.iter().max_by(|a, b| a.major_axis.total_cmp(&b.major_axis)).map_or(sp[sp.len() / 2], |p| p.speed_rpm),
                };
                let k = (0..sp.len()).min_by(|&a, &b| (sp[a] - at).abs().total_cmp(&(sp[b] - at).abs())).unwrap_or(0);
                svg_out(&shape_svg, || plot::deflected_shape_svg(&m, &r, k, title))?;
            }
            if orbit_svg.is_some() {
                let nearest = |at: f64| (0..sp.len()).min_by(|&a, &b| (sp[a] - at).abs().total_cmp(&(sp[b] - at).abs())).unwrap_or(0);
                let mut ks: Vec<usize> = match &orbit_speeds {
                    Some(list) => list
                        .split(',')
                        .map(|v| v.trim().parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0).map(nearest))
                        .collect::<Option<Vec<_>>>()
                        .ok_or_else(|| arg_err("--orbit-speeds", list, "must be a comma-separated list of speeds in rpm"))?,
                    None => r.peaks.iter().map(|p| nearest(p.speed_rpm)).collect(),
                };
                ks.sort_unstable();
                ks.dedup();
                svg_out(&orbit_svg, || plot::response_orbits_svg(&r, m.units, &ks, title))?;
            }
        }
        Cmd::Deflection { model, speeds, stations, json } => {
            let sp = grid(&speeds)?;
            let m = load(&model)?;
            let st = match &stations {
                Some(p) => station_list("--stations", p, &m)?,
                None => Vec::new(),
            };
            let sys = System::new(&m)?;
            let d = whirl::analysis::deflection::deflection(&sys, &sp, &st)?;
            for w in &d.warnings {
                eprintln!("warning: {w}");
            }
            emit(json, &model, m.units, &d, || report::deflection_table(&d, m.units))?;
        }
        Cmd::Level1 { model, speed, stage, axial, json, svg } => {
            let speed = speed_arg("--speed", speed)?;
            let m = load(&model)?;
            let stages = stage.iter().map(|s| stage_arg(s, axial, &m)).collect::<Result<Vec<_>, _>>()?;
            let r = whirl::analysis::level1::level1(&m, speed, &stages)?;
            emit(json, &model, m.units, &r, || report::level1_table(&r, m.units))?;
            svg_out(&svg, || plot::level1_svg(&r, m.units, if m.title.is_empty() { "Level I" } else { &m.title }))?;
        }
        Cmd::Report { model, out, speeds, unbalance, fit } => {
            let sp = grid(&speeds)?;
            let m = load(&model)?;
            let unbalance = unbalance.iter().map(|s| unbalance_arg(s, &m)).collect::<Result<Vec<_>, _>>()?;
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
        }
        Cmd::Geometry { model, svg, json } => {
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
            svg_out(&svg, || plot::geometry_svg(&m))?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version print and succeed; a bad command line is bad input (2)
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    // whirl's parallelism is over speeds and cases (`analysis::sweep`), and its solvers call faer
    // sequentially; faer's default would start a thread pool at its first sparse LU (the model
    // check), whose idle threads spin beside the sweep's on a small machine
    faer::set_global_parallelism(faer::Par::Seq);
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_input() { 2 } else { 1 })
        }
    }
}
