//! Positions in a source text: byte offsets to line and column, for errors that name the file,
//! line and column.

use std::path::{Path, PathBuf};

use crate::error::InputError;

/// Maps byte offsets of a source text to line and column.
#[derive(Clone)]
pub struct SourceMap {
    /// the file
    pub file: PathBuf,
    line_starts: Vec<usize>,
}

impl SourceMap {
    /// The map of `text`, the contents of `file`.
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
