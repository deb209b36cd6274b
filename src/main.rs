//! `whirl` command line: a thin shell over the library. Each subcommand loads a model, calls
//! one analysis and prints its table (or JSON with `--json`); `--svg` writes a plot.
//!
//! This file is the command line's definition (clap) and its dispatch; the handlers, one a
//! subcommand, are in `cli`.

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use whirl::Error;

use cli::output::Bar;
use cli::{fit, modal, nonlinear, overview, response, stability, study, test_data};

#[derive(Parser)]
#[command(name = "whirl", version, about = "Rotordynamic stability of built-up rotors with slipping shrink fits")]
struct Cli {
    /// no progress bar on stderr (there is none either when stderr is not a terminal)
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Damped eigenvalues, log decrement, whirl and mode shapes at one speed
    Modes(ModesArgs),
    /// Campbell diagram with mode tracking and damped critical speeds
    Campbell(CampbellArgs),
    /// Threshold speed of instability
    Threshold(ThresholdArgs),
    /// Undamped critical speeds versus bearing stiffness
    CriticalMap(CriticalMapArgs),
    /// Free-free modes (ground connections and non-rotating shafts removed), as in a rap test
    FreeFree(FreeFreeArgs),
    /// Interference fits of concentric rotating rings: pressure and fit versus speed,
    /// contact loss, stresses, yield (Jafri 2007, App. A)
    Fit(FitArgs),
    /// Calibrate an interface's moment damping (and stiffness) to a measured threshold
    /// (and unstable-mode frequency)
    Calibrate(CalibrateArgs),
    /// An interface's moment damping from a measured modal damping (a rap test's ζ; App. B
    /// eq. 1), to first order and exactly, or the most damping the interface can give the mode
    ModalDamping(ModalDampingArgs),
    /// Parametric study: first critical and threshold for every case of a study file
    Study(StudyArgs),
    /// Model updating: parameters and discrete choices fitted to measured values (frequencies,
    /// damping, critical speeds, thresholds) by weighted least squares, with what the data
    /// cannot determine; the updated model file
    Update(UpdateArgs),
    /// Limit cycle of an amplitude-dependent (friction) interface by its describing function:
    /// the steady whirl amplitude and frequency at one speed
    LimitCycle(LimitCycleArgs),
    /// The periodic steady state of a rotor with friction joints by harmonic balance: the
    /// response to unbalance and gravity (harmonics of the speed), or with --self-excited the
    /// friction whirl (harmonics of its frequency); each joint's work on the rotor
    HarmonicBalance(HarmonicArgs),
    /// A friction interface's describing function over relative tilt amplitudes: in-phase
    /// stiffness, dissipating moment and energy per cycle, and where it starts and ends slipping
    /// (a micro-slip fit's slices, first and full slip)
    Friction(FrictionArgs),
    /// Time integration with the nonlinear (friction) interface laws at constant speed: the
    /// relative tilt across each friction interface and the steady whirl it settles at
    Simulate(SimulateArgs),
    /// Steady unbalance response: Bode, polar, deflected shape, amplification factors
    Response(ResponseArgs),
    /// Static deflection under gravity versus speed, turned sideways by rotating damping
    Deflection(DeflectionArgs),
    /// API Level I stability screen: anticipated cross-coupling Q_A, log dec versus applied Q, Q_0
    Level1(Level1Args),
    /// One self-contained HTML report: model, Campbell, stability and threshold, mode shape,
    /// critical speed map, unbalance response, fit versus speed, warnings
    Report(ReportArgs),
    /// Station table and a geometry plot of the model
    Geometry(GeometryArgs),
    /// A journal bearing computed from its geometry versus speed: eccentricity, attitude,
    /// Sommerfeld number, minimum film, peak pressure and its eight coefficients; or an annular
    /// seal's leakage and its K, k, C, c, M and whirl-frequency ratio
    Bearing(BearingArgs),
    /// A mode's damped frequency, damping ratio and log decrement from a measured free decay
    /// (a rap test): CSV with a time column and the signals
    Decay(DecayArgs),
    /// A one-degree-of-freedom K, C, M fitted to a measured frequency response (eq. D2): CSV with
    /// a frequency column and real and imaginary (or magnitude and phase) columns
    Frf(FrfArgs),
    /// A measured run-up or coast-down: the speed from a keyphasor, each probe's 1X amplitude and
    /// phase versus speed, the waterfall, and where a sub-synchronous whirl starts and stops
    Runup(RunupArgs),
}

#[derive(Args)]
struct ModesArgs {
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
}

#[derive(Args)]
struct CampbellArgs {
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
}

#[derive(Args)]
struct ThresholdArgs {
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
    /// the threshold as the rotor's own unbalance sets the friction's amplitude: the friction
    /// interface linearized at the slip the unbalance response puts across it at each speed;
    /// STATION:MAGNITUDE:PHASE (kg·m or oz·in as the model's units; degrees), repeatable
    #[arg(long, conflicts_with = "amplitude")]
    unbalance: Vec<String>,
}

#[derive(Args)]
struct CriticalMapArgs {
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
}

#[derive(Args)]
struct FreeFreeArgs {
    model: PathBuf,
    #[arg(long, default_value_t = 0.0)]
    speed: f64,
    #[arg(long, default_value_t = 6)]
    modes: usize,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct FitArgs {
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
}

#[derive(Args)]
struct CalibrateArgs {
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
}

#[derive(Args)]
struct ModalDampingArgs {
    model: PathBuf,
    /// the interface(s): ids, or stations as i-j, comma separated
    #[arg(long)]
    connection: String,
    /// the measured (damped) frequency of the mode, Hz: the model's mode nearest it is the one
    #[arg(long)]
    frequency: f64,
    /// the measured damping ratio (or --log-dec)
    #[arg(long)]
    damping_ratio: Option<f64>,
    /// the measured logarithmic decrement (or --damping-ratio)
    #[arg(long)]
    log_dec: Option<f64>,
    /// the speed of the test, rpm
    #[arg(long, default_value_t = 0.0)]
    speed: f64,
    /// the rotor hung free-free, as in a rap test: ground connections and non-rotating shafts removed
    #[arg(long)]
    free_free: bool,
    /// bounds of the moment damping searched, in the model's units
    #[arg(long, default_value_t = 1e-2)]
    c_min: f64,
    #[arg(long, default_value_t = 1e8)]
    c_max: f64,
    #[arg(long)]
    json: bool,
    /// the mode's damping ratio against the moment damping, with the measured value, SVG
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Args)]
struct UpdateArgs {
    model: PathBuf,
    /// the updating file: [[parameter]], [[choice]] and [[target]] tables
    update: PathBuf,
    /// write the updated model here (its comments kept where only values change)
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct StudyArgs {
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
}

#[derive(Args)]
struct FrictionArgs {
    model: PathBuf,
    /// the interface (its name or i-j)
    #[arg(long)]
    name: String,
    /// the speed, rpm (a slip moment from a fit changes with it)
    #[arg(long, default_value_t = 0.0)]
    speed: f64,
    /// relative tilt amplitudes, rad, LOW:HIGH:N (N points, logarithmic); around the joint's slip
    /// range when left out
    #[arg(long)]
    amplitudes: Option<String>,
    #[arg(long)]
    json: bool,
    /// the describing function and the energy per cycle against the amplitude
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Args)]
struct LimitCycleArgs {
    model: PathBuf,
    #[arg(long)]
    speed: f64,
    /// relative tilt amplitudes searched, rad, LOW:HIGH
    #[arg(long, default_value = "1e-9:0.1")]
    amplitudes: String,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct HarmonicArgs {
    model: PathBuf,
    #[arg(long)]
    speed: f64,
    /// the highest harmonic of the fundamental (the speed, or the self-excited whirl) kept
    #[arg(long, default_value_t = 9)]
    harmonics: usize,
    /// time samples a period for the friction laws (default 32 (2H + 1), at least 256)
    #[arg(long)]
    samples: Option<usize>,
    /// unbalance STATION:MAGNITUDE:PHASE (kg·m or oz·in as the model's units; degrees), repeatable
    #[arg(long)]
    unbalance: Vec<String>,
    /// gravity in −y
    #[arg(long)]
    gravity: bool,
    /// stations reported, comma-separated (default: the disks')
    #[arg(long)]
    probes: Option<String>,
    #[arg(long)]
    json: bool,
    /// the self-excited whirl (its frequency found, started from the describing function's
    /// limit cycle) instead of the response forced at the speed; no --unbalance
    #[arg(long)]
    self_excited: bool,
    /// write the steady state over one period (traces, orbits, the joints' tilt) to this SVG
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Args)]
struct SimulateArgs {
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
    /// auto: exact for a linear model at constant speed, else generalized-alpha
    #[arg(long, value_enum, default_value = "auto")]
    method: cli::args::MethodArg,
    /// the step control's band, Hz: its error is measured on the modes below it (default 1/(20 dt))
    #[arg(long)]
    band: Option<f64>,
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
    /// the run as test data, CSV: time, speed (rpm), a keyphasor, and each probe's x and y (µm or
    /// mils), as `whirl decay` and `whirl runup` read it
    #[arg(long)]
    csv: Option<PathBuf>,
}

#[derive(Args)]
struct ResponseArgs {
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
    /// the forcing frequency over the speed (asynchronous excitation, XLTRC's whirl-to-spin
    /// ratio; negative: a force turning backward) [default: 1, synchronous]
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    excitation_ratio: f64,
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
}

#[derive(Args)]
struct DeflectionArgs {
    model: PathBuf,
    /// START:STOP:STEP in rpm
    #[arg(long, default_value = "0:10000:1000")]
    speeds: String,
    /// stations to report, S1,S2,… (default: every station)
    #[arg(long)]
    stations: Option<String>,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct Level1Args {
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
}

#[derive(Args)]
struct ReportArgs {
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
}

#[derive(Args)]
struct GeometryArgs {
    model: PathBuf,
    #[arg(long)]
    svg: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct DecayArgs {
    /// the test-data file: a header row, `time` (s) first, then the signals
    data: PathBuf,
    /// the signal to read (default: the first after time)
    #[arg(long)]
    signal: Option<String>,
    /// a band LO:HI (Hz) around one mode, repeatable (default: around the spectrum's largest peak)
    #[arg(long)]
    band: Vec<String>,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct FrfArgs {
    /// the test-data file: a header row, `frequency` (Hz) first, then the response's columns
    data: PathBuf,
    /// what the response is per unit force: accelerance (default), mobility or receptance
    #[arg(long, default_value = "accelerance")]
    kind: String,
    /// the column of the real part (with --imag)
    #[arg(long)]
    real: Option<String>,
    /// the column of the imaginary part (with --real)
    #[arg(long)]
    imag: Option<String>,
    /// the column of the magnitude (alone, or with --phase)
    #[arg(long)]
    magnitude: Option<String>,
    /// the column of the phase, degrees (with --magnitude)
    #[arg(long)]
    phase: Option<String>,
    /// the data's units: si (m and N: (m/s²)/N, (m/s)/N, m/N) or us (in and lbf)
    #[arg(long, default_value = "si")]
    units: String,
    #[arg(long)]
    json: bool,
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Args)]
struct RunupArgs {
    /// the test-data file: a header row, `time` (s) first, then the keyphasor and the probes
    data: PathBuf,
    /// the once-per-revolution keyphasor signal
    #[arg(long)]
    keyphasor: String,
    /// the probe signals A,B,… (two probes 90° apart, B ahead of A in the direction of rotation,
    /// also give the whirl's direction)
    #[arg(long)]
    probes: String,
    /// revolutions per 1X point
    #[arg(long, default_value_t = 4)]
    revolutions: usize,
    /// waterfall lines
    #[arg(long, default_value_t = 60)]
    lines: usize,
    /// the spectra's frequency resolution, Hz [default: segments an eighth of the record long]
    #[arg(long)]
    resolution: Option<f64>,
    /// the sub-synchronous band's top, a fraction of the running speed
    #[arg(long, default_value_t = 0.95)]
    max_ratio: f64,
    /// the smallest sub-synchronous amplitude that counts, in the probes' unit
    #[arg(long, default_value_t = 0.0)]
    min_amplitude: f64,
    /// the probes' unit, for the table and the plot (e.g. mils, µm, V)
    #[arg(long, default_value = "")]
    unit: String,
    #[arg(long)]
    json: bool,
    /// Bode plot of the probes' 1X and the waterfall of the first probe with the tracked
    /// sub-synchronous component, SVG
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Args)]
struct BearingArgs {
    model: PathBuf,
    /// the bearing (its name or i-j)
    #[arg(long)]
    name: String,
    /// speeds START:STOP:STEP, rpm (above 0: a journal bearing carries nothing at rest)
    #[arg(long, default_value = "1000:10000:1000")]
    speeds: String,
    #[arg(long)]
    json: bool,
    /// the coefficients and the journal locus
    #[arg(long)]
    svg: Option<PathBuf>,
}

fn run(cli: Cli) -> Result<(), Error> {
    use std::io::IsTerminal;
    if !cli.quiet && std::io::stderr().is_terminal() {
        whirl::progress::set_reporter(Some(std::sync::Arc::new(Bar::default())));
    }
    match cli.cmd {
        Cmd::Modes(a) => modal::modes(a),
        Cmd::Campbell(a) => modal::campbell(a),
        Cmd::Threshold(a) => stability::threshold(a),
        Cmd::CriticalMap(a) => modal::critical_map(a),
        Cmd::FreeFree(a) => modal::free_free(a),
        Cmd::Fit(a) => fit::fit(a),
        Cmd::Calibrate(a) => stability::calibrate(a),
        Cmd::Study(a) => study::study(a),
        Cmd::LimitCycle(a) => nonlinear::limit_cycle(a),
        Cmd::HarmonicBalance(a) => nonlinear::harmonic_balance(a),
        Cmd::Friction(a) => nonlinear::friction(a),
        Cmd::Simulate(a) => nonlinear::simulate(a),
        Cmd::Response(a) => response::response(a),
        Cmd::Deflection(a) => response::deflection(a),
        Cmd::Level1(a) => stability::level1(a),
        Cmd::Report(a) => overview::report(a),
        Cmd::Geometry(a) => overview::geometry(a),
        Cmd::Bearing(a) => overview::bearing(a),
        Cmd::Decay(a) => test_data::decay(a),
        Cmd::Frf(a) => test_data::frf(a),
        Cmd::Runup(a) => test_data::runup(a),
        Cmd::ModalDamping(a) => stability::modal_damping(a),
        Cmd::Update(a) => study::update(a),
    }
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
    // whirl's parallelism is over speeds and cases (`whirl::parallel`); faer's high-level calls
    // (which read faer's global setting) run sequentially inside them
    faer::set_global_parallelism(faer::Par::Seq);
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_input() { 2 } else { 1 })
        }
    }
}
