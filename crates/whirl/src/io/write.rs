//! Writing result files so that a result is never lost or half-written.
//!
//! A regular file is written to a temporary file with a unique name beside the target, flushed
//! to disk (fsync), then renamed over the target; on any failure the temporary file is removed
//! and the error names the target. A target that exists and is not a regular file (a device, a
//! FIFO) is written to directly, and `-` means standard output. A missing directory is an error,
//! never created silently. [`write_all`] writes a set of files all or none.

use std::io::Write;
use std::path::{Path, PathBuf};

fn io_err(path: &Path, e: std::io::Error) -> crate::Error {
    crate::Error::Io { path: path.to_path_buf(), source: e }
}

/// Whether `path` should be written in place (stdout, a device, a FIFO) rather than replaced.
fn in_place(path: &Path) -> bool {
    path.as_os_str() == "-" || std::fs::metadata(path).is_ok_and(|m| !m.is_file())
}

/// The folder a file goes in; it must exist.
fn folder(path: &Path) -> crate::Result<PathBuf> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(crate::Error::io(path, std::io::ErrorKind::NotFound, format!("the folder {} does not exist; create it first", dir.display())));
    }
    Ok(dir)
}

/// A temporary file beside `path`, written and synced, not yet renamed.
struct Staged {
    tmp: PathBuf,
    target: PathBuf,
}

impl Drop for Staged {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}

fn stage(path: &Path, text: &str) -> crate::Result<Staged> {
    let dir = folder(path)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0);
    for attempt in 0..100u32 {
        let tmp = dir.join(format!(".{name}.{}.{stamp}.{attempt}.tmp", std::process::id()));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(mut f) => {
                let staged = Staged { tmp, target: path.to_path_buf() };
                f.write_all(text.as_bytes()).and_then(|_| f.sync_all()).map_err(|e| io_err(path, e))?;
                return Ok(staged);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(io_err(path, e)),
        }
    }
    Err(crate::Error::io(path, std::io::ErrorKind::AlreadyExists, "could not create a unique temporary file beside it"))
}

fn commit(s: Staged) -> crate::Result<()> {
    std::fs::rename(&s.tmp, &s.target).map_err(|e| io_err(&s.target, e))?;
    std::mem::forget(s);
    Ok(())
}

fn write_plain(path: &Path, text: &str) -> crate::Result<()> {
    if path.as_os_str() == "-" {
        let mut out = std::io::stdout().lock();
        return out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(|e| io_err(path, e));
    }
    std::fs::OpenOptions::new().write(true).open(path).and_then(|mut f| f.write_all(text.as_bytes())).map_err(|e| io_err(path, e))
}

/// Write `text` to `path` (module docs).
pub fn write_atomic(path: &Path, text: &str) -> crate::Result<()> {
    if in_place(path) {
        return write_plain(path, text);
    }
    commit(stage(path, text)?)
}

/// Write every `(path, text)` or none: all are staged first, and only when each is on disk are
/// they renamed into place.
pub fn write_all(files: &[(PathBuf, String)]) -> crate::Result<()> {
    let mut staged = Vec::new();
    for (p, t) in files {
        if !in_place(p) {
            staged.push(stage(p, t)?);
        }
    }
    for s in staged {
        commit(s)?;
    }
    for (p, t) in files.iter().filter(|(p, _)| in_place(p)) {
        write_plain(p, t)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("whirl-write-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn replaces_the_target_and_leaves_no_temporary_file() {
        let d = scratch("replace");
        let p = d.join("a.csv");
        std::fs::write(&p, "old").unwrap();
        write_atomic(&p, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_the_target() {
        let d = scratch("missing");
        let p = d.join("no/such/a.svg");
        let e = write_atomic(&p, "x").unwrap_err().to_string();
        assert!(e.contains("a.svg") && e.contains("does not exist"), "{e}");
        assert!(!d.join("no").exists());
    }

    #[test]
    fn all_or_none() {
        let d = scratch("all");
        let good = d.join("a.md");
        let bad = d.join("missing/b.md");
        assert!(write_all(&[(good.clone(), "a".into()), (bad, "b".into())]).is_err());
        assert!(!good.exists());
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
    }
}
