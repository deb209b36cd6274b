//! Input and output files: the model file ([`model_file`]), fit files ([`fit_file`]), study
//! files ([`study_file`]), measured traces ([`test_data`]), speed ranges of the command line and
//! study files ([`speeds`]), source positions for errors ([`source`]) and safe writes of results
//! ([`mod@write`]).

pub mod fit_file;
pub mod model_file;
pub mod source;
pub mod speeds;
pub mod study_file;
pub mod test_data;
pub mod update_file;
pub mod write;

use std::path::Path;

use crate::error::InputError;

/// The largest input file whirl reads (a model file is a few kB).
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The largest file of measured traces whirl reads (a few channels of a long, fast record).
pub const MAX_DATA_BYTES: u64 = 1 << 30;

/// The text of an input file, refused with a clear error when it cannot be read, is not a
/// regular file (a FIFO or a device would block or never end) or is larger than
/// [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path, what: &str) -> Result<String, InputError> {
    read_text_up_to(path, what, MAX_INPUT_BYTES)
}

/// [`read_text`] with the size limit `limit` bytes.
pub fn read_text_up_to(path: &Path, what: &str, limit: u64) -> Result<String, InputError> {
    let fail = |message: String| InputError { file: path.to_path_buf(), line: 0, col: 0, message };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read the {what}: {e}")))?;
    if !meta.is_file() {
        return Err(fail(format!("cannot read the {what}: not a regular file")));
    }
    if meta.len() > limit {
        return Err(fail(format!("the {what} has {} bytes; whirl reads at most {limit}", meta.len())));
    }
    std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read the {what}: {e}")))
}

pub use crate::error::num;
