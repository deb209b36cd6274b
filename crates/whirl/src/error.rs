//! Errors. Every input problem names the file, line, column and field and says what would be
//! valid ([`InputError`]); every other failure is an [`Error`] variant with the data a caller
//! needs (which speed, which connection, which coordinate).

use std::fmt;
use std::path::PathBuf;

/// An error in a model (or other input) file.
#[derive(Debug, Clone)]
pub struct InputError {
    /// the file
    pub file: PathBuf,
    /// 1-based line, 0 when the problem concerns the whole file.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// what is wrong and what would be valid
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}:{}: {}", self.file.display(), self.line, self.col, self.message)
        } else {
            write!(f, "{}: {}", self.file.display(), self.message)
        }
    }
}

impl std::error::Error for InputError {}

/// The part of a model that made a linear system singular.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SingularPart {
    /// the stiffness among massless, undamped coordinates (K_ss)
    MasslessStiffness,
    /// the damping among massless, damped coordinates (C_dd)
    MasslessDamping,
    /// the mass matrix is not positive definite
    Mass,
    /// the dynamic stiffness `K − w²M + iwC` of a forced response (an undamped resonance hit
    /// exactly, or a floating part)
    DynamicStiffness,
    /// the static stiffness K (a static load on a part that nothing holds)
    Stiffness,
}

/// Why a calibration of moment damping cannot reach its target threshold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CalibrationFailure {
    /// more damping lowers the threshold only down to a floor above the target (it then locks
    /// the interface instead of destabilising it)
    FloorAboveTarget {
        /// the lowest threshold found
        lowest_rpm: f64,
        /// the largest moment damping tried, N·m·s/rad
        max_damping: f64,
    },
    /// the model stays stable over the whole range for every damping tried
    StableThroughout {
        /// the range searched
        range_rpm: (f64, f64),
        /// the largest moment damping tried, N·m·s/rad
        max_damping: f64,
    },
    /// even the smallest damping allowed gives a threshold below the target
    BelowTargetAtMinimum {
        /// the threshold at that damping
        threshold_rpm: f64,
        /// the smallest moment damping allowed, N·m·s/rad
        min_damping: f64,
    },
    /// with the threshold held at its target, no moment stiffness tried brings the unstable
    /// mode's frequency within 1 % of its target
    FrequencyOutOfReach {
        /// the frequency asked for, cpm
        target_cpm: f64,
        /// the moment stiffnesses tried, N·m/rad
        stiffness_range: (f64, f64),
        /// the frequencies they gave, cpm
        frequency_range_cpm: (f64, f64),
        /// the closest frequency, cpm
        closest_cpm: f64,
    },
}

/// Why a time integration stopped before its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SimulationFailure {
    /// the step limit (1e7 steps, accepted and rejected) was reached
    TooManySteps {
        /// the steps taken
        steps: usize,
    },
    /// Newton's method did not converge in a step even at the smallest step
    NewtonDiverged {
        /// the step tried last, s
        step_s: f64,
    },
    /// the response overflowed (an unstable linear model run far past its growth)
    Overflow,
    /// the step matrix of generalized-α is singular (a part of the model nothing holds)
    SingularStepMatrix {
        /// the speed of the matrices
        speed_rpm: f64,
    },
    /// the initial acceleration is not finite (a singular mass matrix)
    InitialAcceleration,
}

/// Errors of building a model or running an analysis.
#[derive(Debug)]
pub enum Error {
    /// a problem in an input file, with its place
    Input(InputError),
    /// a bad argument of an analysis or a command (a range, a count, a bound)
    InvalidArgument {
        /// the argument (`--speed`, `range`, …)
        name: String,
        /// the value given
        value: String,
        /// what would be valid
        expected: String,
    },
    /// a model built in code that breaks a rule
    InvalidModel {
        /// which part (`element of shaft 'rotor'`, `disk`, …)
        item: String,
        /// what is wrong and what would be valid
        problem: String,
    },
    /// a rigid-body mode that nothing holds
    Unconstrained {
        /// index of the shaft that floats
        shaft: usize,
        /// its name
        shaft_name: String,
        /// the station that moves most in the free mode
        station: usize,
        /// `x`, `y`, `θx` or `θy`
        direction: &'static str,
    },
    /// a speed outside a coefficient table whose policy is `error`
    OutsideTable {
        /// the speed asked for
        speed_rpm: f64,
        /// the connection's name
        connection: String,
        /// its kind (`bearing`, `support`, …: [`crate::model::ConnectionKind::as_str`])
        kind: &'static str,
        /// the coefficient (`kxx`, …)
        coefficient: String,
        /// the table's range
        range_rpm: (f64, f64),
    },
    /// a singular linear system
    Singular {
        /// which part of the model
        part: SingularPart,
        /// the speed, when known
        speed_rpm: Option<f64>,
    },
    /// no coordinate is left free (everything is tied to ground)
    NoFreeDegree,
    /// the eigen-solver failed to converge
    EigenSolver {
        /// the speed, when known
        speed_rpm: Option<f64>,
        /// the solver's own words
        detail: String,
    },
    /// a connection named on the command line or in a study does not exist
    UnknownConnection {
        /// the name or `i-j` given
        key: String,
        /// the model's connections
        valid: Vec<String>,
    },
    /// a connection exists but cannot be used as asked
    WrongConnection {
        /// the name given
        connection: String,
        /// why not
        problem: String,
    },
    /// calibration could not meet its target
    Calibration {
        /// the threshold speed asked for
        target_rpm: f64,
        /// how close it came and why not
        failure: CalibrationFailure,
    },
    /// a time integration that stopped before its end
    Simulation {
        /// the time reached, s
        time_s: f64,
        /// why it stopped
        failure: SimulationFailure,
    },
    /// an analysis that ran but has no answer to give (e.g. no elastic mode)
    NoResult {
        /// the analysis or option
        analysis: &'static str,
        /// why there is no answer
        why: String,
    },
    /// reading or writing a file
    Io {
        /// the file (the target, never a temporary file)
        path: PathBuf,
        /// what went wrong, as the operating system said it ([`std::error::Error::source`])
        source: std::io::Error,
    },
    /// a result that could not be written as JSON
    Serialize {
        /// what was being written
        what: &'static str,
        /// the serializer's words
        message: String,
    },
}

impl Error {
    /// A bad argument: its name, the value given and what would be valid.
    pub fn invalid(name: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> Error {
        Error::InvalidArgument { name: name.into(), value: value.to_string(), expected: expected.into() }
    }

    /// The same error with the speed at which it happened, where it has a place for one.
    pub fn at_speed(self, rpm: f64) -> Error {
        match self {
            Error::Singular { part, speed_rpm: None } => Error::Singular { part, speed_rpm: Some(rpm) },
            Error::EigenSolver { speed_rpm: None, detail } => Error::EigenSolver { speed_rpm: Some(rpm), detail },
            e => e,
        }
    }

    /// Whether the error is the user's input (exit code 2 on the command line) rather than a
    /// model that cannot be analysed as asked (exit code 1).
    pub fn is_input(&self) -> bool {
        matches!(self, Error::Input(_) | Error::InvalidArgument { .. } | Error::UnknownConnection { .. })
    }
}

fn at(speed: &Option<f64>) -> String {
    speed.map(|s| format!(" at {s} rpm")).unwrap_or_default()
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(e) => write!(f, "{e}"),
            Error::InvalidArgument { name, value, expected } => write!(f, "{name} = {value}: {expected}"),
            Error::InvalidModel { item, problem } => write!(f, "{item}: {problem}"),
            Error::Unconstrained { shaft_name, station, direction, .. } => write!(
                f,
                "the model has an unconstrained rigid-body mode: shaft '{shaft_name}' can move freely in {direction} (largest at station {station}); \
                 add a bearing, support, connection or tie that holds it"
            ),
            Error::OutsideTable { speed_rpm, connection, kind, coefficient, range_rpm: (lo, hi) } => write!(
                f,
                "speed {speed_rpm} rpm is outside the table of {coefficient} of {} '{connection}' ({lo}..{hi} rpm); \
                 extend the table or set extrapolate = \"hold\" (or \"linear\") on that connection",
                kind
            ),
            Error::Singular { part, speed_rpm } => match part {
                SingularPart::MasslessStiffness => write!(
                    f,
                    "a massless, undamped part of the model has no stiffness to hold it (singular K_ss){}: \
                     a station with nothing attached but a zero coefficient, or a massless shaft that floats",
                    at(speed_rpm)
                ),
                SingularPart::MasslessDamping => write!(f, "the damping among massless, damped coordinates is singular (C_dd){}", at(speed_rpm)),
                SingularPart::Mass => write!(f, "the mass matrix is not positive definite{}", at(speed_rpm)),
                SingularPart::Stiffness => write!(f, "the stiffness matrix is singular{}: a static load on a part that nothing holds", at(speed_rpm)),
                SingularPart::DynamicStiffness => write!(
                    f,
                    "the dynamic stiffness K − w²M + iwC is singular{}: an undamped resonance hit exactly, or a part with nothing to hold it; add damping or move the speed",
                    at(speed_rpm)
                ),
            },
            Error::NoFreeDegree => write!(f, "the model has no free degree of freedom: every station is tied to ground"),
            Error::EigenSolver { speed_rpm, detail } => write!(f, "the eigen-solver failed{}: {detail}", at(speed_rpm)),
            Error::UnknownConnection { key, valid } => write!(f, "no connection '{key}'; the model's connections are: {}", valid.join(", ")),
            Error::WrongConnection { connection, problem } => write!(f, "connection '{connection}': {problem}"),
            Error::Simulation { time_s, failure } => match *failure {
                SimulationFailure::TooManySteps { steps } => {
                    write!(f, "simulate: {steps} steps before t = {time_s:.6} s (the limit is 1e7); loosen the tolerance")
                }
                SimulationFailure::NewtonDiverged { step_s } => {
                    write!(f, "simulate: Newton's method did not converge in the step from t = {time_s:.6} s even at dt = {step_s:.3e} s")
                }
                SimulationFailure::Overflow => write!(f, "simulate: the free response overflowed at t = {time_s:.6} s"),
                SimulationFailure::SingularStepMatrix { speed_rpm } => {
                    write!(f, "simulate: the step matrix is singular at {speed_rpm:.1} rpm (a part of the model that nothing holds)")
                }
                SimulationFailure::InitialAcceleration => write!(f, "simulate: the initial acceleration is not finite (a singular mass matrix)"),
            },
            Error::Calibration { target_rpm, failure } => match *failure {
                CalibrationFailure::FloorAboveTarget { lowest_rpm, max_damping } => write!(
                    f,
                    "no moment damping up to {max_damping:.4e} N·m·s/rad reaches a threshold of {target_rpm} rpm: the lowest threshold found is {lowest_rpm:.0} rpm. \
                     More friction locks the interface instead of destabilising it; the floor lies near the first forward critical \
                     speed, and external damping (bearings, foundation) raises it"
                ),
                CalibrationFailure::StableThroughout { range_rpm: (_, hi), max_damping } => write!(
                    f,
                    "the model stays stable up to {hi:.0} rpm for every moment damping up to {max_damping:.4e} N·m·s/rad: the interface cannot \
                     destabilise it within the range (external damping too high, or the interface's relative rotation too small \
                     in the unstable mode); widen --range or check the model"
                ),
                CalibrationFailure::BelowTargetAtMinimum { threshold_rpm, min_damping } => write!(
                    f,
                    "even a moment damping of {min_damping:.4e} N·m·s/rad gives a threshold of {threshold_rpm:.0} rpm, below the target {target_rpm} rpm; \
                     the instability is not caused by this interface alone"
                ),
                CalibrationFailure::FrequencyOutOfReach { target_cpm, stiffness_range: (klo, khi), frequency_range_cpm: (lo, hi), closest_cpm } => write!(
                    f,
                    "frequency target {target_cpm} cpm not reached (within 1 %): with the threshold held at {target_rpm} rpm, moment stiffness from {klo:.3e} to {khi:.3e} N·m/rad \
                     moves the unstable mode only between {lo:.1} and {hi:.1} cpm (closest {closest_cpm:.1} cpm); the frequency is set by the rest of the model, not by this interface"
                ),
            },
            Error::NoResult { analysis, why } => write!(f, "{analysis}: {why}"),
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Serialize { what, message } => write!(f, "{what}: {message}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Input(e) => Some(e),
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl Error {
    /// An error reading or writing `path` that the operating system did not report itself (a
    /// missing folder found by a check, a name that cannot be made): `kind` and what went wrong.
    pub fn io(path: impl Into<PathBuf>, kind: std::io::ErrorKind, what: impl Into<String>) -> Error {
        Error::Io { path: path.into(), source: std::io::Error::new(kind, what.into()) }
    }
}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e)
    }
}

/// A number as a person reads it in a message: `1e300`, `2.5e-17`, `0.25`, `15000`.
pub fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e7).contains(&x.abs()) { format!("{x:e}") } else { format!("{x}") }
}

/// whirl's result type.
pub type Result<T> = std::result::Result<T, Error>;
