//! What the handlers print and write: the text table or the JSON envelope on stdout, SVG
//! files, warnings on stderr, and the progress bar of long analyses.

use std::path::{Path, PathBuf};

use serde::Serialize;

use whirl::Error;
use whirl::io::model_file;
use whirl::io::write::write_atomic;

/// The progress bar of long analyses on a terminal's stderr: task, bar, percent, and the time
/// left extrapolated from the time so far; drawn at most every 0.2 s and only once a task has
/// run for half a second, erased when it ends.
#[derive(Default)]
pub struct Bar {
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
pub fn print_out(text: &str) -> Result<(), Error> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(Error::Io { path: "standard output".into(), source: e }),
    }
}

/// Print `v` as JSON to stdout as it is serialized (a closed pipe as in [`print_out`]).
pub fn print_json<T: Serialize>(v: &T) -> Result<(), Error> {
    use std::io::Write;
    let written = block_stdout().and_then(|out| {
        let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
        whirl::output::json::to_writer(&mut out, v).map_err(std::io::Error::from)?;
        out.flush()
    });
    match written {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(Error::Io { path: "standard output".into(), source: e }),
    }
}

/// Standard output for writing in large blocks: on Unix a duplicate of its descriptor, since
/// stdout's own line buffer would search every block for its last newline and copy the rest;
/// elsewhere stdout itself.
fn block_stdout() -> std::io::Result<Box<dyn std::io::Write>> {
    use std::io::Write;
    let stdout = std::io::stdout();
    stdout.lock().flush()?;
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        Ok(Box::new(std::fs::File::from(stdout.as_fd().try_clone_to_owned()?)))
    }
    #[cfg(not(unix))]
    {
        Ok(Box::new(stdout))
    }
}

pub fn to_json<T: Serialize>(v: &T) -> Result<String, Error> {
    whirl::output::json::to_string(v).map_err(|e| Error::Serialize { what: "JSON output", message: e.to_string() })
}

/// JSON (SI values, speeds in rpm, frequencies in Hz and cpm) or the text table.
pub fn emit<T: Serialize>(json: bool, model_path: &Path, units: whirl::units::UnitSystem, result: &T, table: impl FnOnce() -> String) -> Result<(), Error> {
    if json {
        let env = Envelope { whirl_version: env!("CARGO_PKG_VERSION"), model: model_path.display().to_string(), units, result };
        print_json(&env)
    } else {
        print_out(&table())
    }
}

pub fn svg_out(path: &Option<PathBuf>, text: impl FnOnce() -> String) -> Result<(), Error> {
    if let Some(p) = path {
        write_atomic(p, &text())?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// Each of an analysis's (or a model's) warnings on a line of stderr.
pub fn warn(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Load a model, printing its notes (deprecated keys) to stderr.
pub fn load(path: &Path) -> Result<whirl::Model, Error> {
    let m = model_file::load(path)?;
    warn(&m.notes);
    Ok(m)
}

/// A plot's title: the model's, or `default` when it has none.
pub fn title_or<'a>(m: &'a whirl::Model, default: &'a str) -> &'a str {
    if m.title.is_empty() { default } else { &m.title }
}
