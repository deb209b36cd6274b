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
        /// how close it came and why
        message: String,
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
                 extend the table or set extrapolate = \"hold\" on that connection",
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
            Error::Calibration { message } => write!(f, "{message}"),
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
