//! Errors with a place: every input problem names the file, line, column and field, and says
//! what would be valid.

use std::fmt;
use std::path::{Path, PathBuf};

/// An error in a model (or other input) file.
#[derive(Debug, Clone)]
pub struct InputError {
    pub file: PathBuf,
    /// 1-based line, 0 when the problem concerns the whole file.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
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

/// Maps byte offsets of a source text to line and column.
#[derive(Clone)]
pub struct SourceMap {
    pub file: PathBuf,
    line_starts: Vec<usize>,
}

impl SourceMap {
    pub fn new(file: &Path, text: &str) -> Self {
        let mut line_starts = vec![0];
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                line_starts.push(i + 1);
            }
        }
        SourceMap { file: file.to_path_buf(), line_starts }
    }

    /// 1-based (line, column) of byte offset `pos`.
    pub fn line_col(&self, pos: usize) -> (usize, usize) {
        let line = match self.line_starts.binary_search(&pos) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        (line + 1, pos - self.line_starts[line] + 1)
    }

    /// An error at byte offset `pos`.
    pub fn error(&self, pos: usize, message: impl Into<String>) -> InputError {
        let (line, col) = self.line_col(pos);
        InputError { file: self.file.clone(), line, col, message: message.into() }
    }

    /// An error about the whole file.
    pub fn whole(&self, message: impl Into<String>) -> InputError {
        InputError { file: self.file.clone(), line: 0, col: 0, message: message.into() }
    }
}

/// Errors of an analysis run: bad input, or a model that cannot be analysed as asked.
#[derive(Debug)]
pub enum Error {
    Input(InputError),
    /// The model is valid as a file but not analysable (e.g. a speed outside a coefficient
    /// table whose policy is "error", or a singular system).
    Model(String),
    Io(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(e) => write!(f, "{e}"),
            Error::Model(m) => write!(f, "{m}"),
            Error::Io(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e)
    }
}

pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        let m = SourceMap::new(Path::new("a.toml"), "ab\ncd\n\nef");
        assert_eq!(m.line_col(0), (1, 1));
        assert_eq!(m.line_col(1), (1, 2));
        assert_eq!(m.line_col(3), (2, 1));
        assert_eq!(m.line_col(7), (4, 1));
        assert_eq!(m.error(4, "x").to_string(), "a.toml:2:2: x");
    }
}
