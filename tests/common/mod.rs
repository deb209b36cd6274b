#![allow(dead_code)]
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

use whirl::Model;
use whirl::analysis::modes::{self, ModalResult};
use whirl::assembly::System;

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The whirl binary, run from the repository root: for the cases that need pipes, environment
/// variables or a spawned child (the others use [`whirl`]).
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_whirl"));
    c.current_dir(root());
    c
}

/// `whirl ARGS` from the repository root, stdin closed, its output captured.
pub fn whirl(args: &[&str]) -> Output {
    command().args(args).stdin(Stdio::null()).output().unwrap_or_else(|e| panic!("cannot run whirl {args:?}: {e}"))
}

/// What a run printed on stdout (lossy UTF-8).
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// What a run printed on stderr (lossy UTF-8).
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The JSON a successful run printed (a failed run fails the test with its stderr).
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "whirl failed ({}): {}", o.status, stderr(o));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("whirl printed no JSON ({e}): {}", stdout(o)))
}

/// A fresh, empty folder of its own for one test, removed when dropped (also when the test
/// panics).
pub struct Scratch {
    path: PathBuf,
}

static SCRATCH_COUNT: AtomicUsize = AtomicUsize::new(0);

impl Scratch {
    /// `<temp>/whirl-NAME-PID-N`, N counting the folders of this test process.
    pub fn new(name: &str) -> Scratch {
        let n = SCRATCH_COUNT.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!("whirl-{name}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap_or_else(|e| panic!("cannot create {}: {e}", path.display()));
        Scratch { path }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn join(&self, p: impl AsRef<Path>) -> PathBuf {
        self.path.join(p)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// `f()` on a thread of its own, failing the test if no answer comes within `secs` seconds: a
/// watchdog for a hang, not a timing assertion (a hung thread ends with the test process).
pub fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(std::time::Duration::from_secs(secs)) {
        Ok(v) => v,
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => panic!("no answer within {secs} s (a hang)"),
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => panic!("the computation panicked"),
    }
}

pub fn load(rel: &str) -> Model {
    whirl::io::model_file::load(&root().join(rel)).unwrap_or_else(|e| panic!("{e}"))
}

pub fn parse(text: &str) -> Model {
    whirl::io::model_file::parse(Path::new("inline.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

pub fn modes_at(m: &Model, rpm: f64) -> ModalResult {
    let sys = System::new(m).unwrap();
    modes::analyze(&sys, rpm, Default::default()).unwrap()
}

/// |λ| (rad/s) of every oscillatory mode, ascending.
pub fn abs_lambda(m: &Model, rpm: f64) -> Vec<f64> {
    let mut v: Vec<f64> = modes_at(m, rpm).modes.iter().map(|m| m.eigenvalue[0].hypot(m.eigenvalue[1])).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// A reproducible sequence of standard Gaussian numbers from `seed` (Box–Muller on a fixed
/// linear congruential generator), for test signals with noise.
pub fn gaussian(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    let mut uniform = move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    move || (-2.0 * uniform().ln()).sqrt() * (2.0 * std::f64::consts::PI * uniform()).cos()
}

pub fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let r = (got - want).abs() / want.abs();
    assert!(r <= tol, "{what}: got {got}, expected {want} (relative error {r:.2e} > {tol:.0e})");
}

/// The Jeffcott rotor of the analytic friction tests: a disk at the middle of a massless
/// clamped–clamped Euler–Bernoulli shaft, so that translation (k = 192EI/L³) and tilt
/// (kθ = 16EI/L) are exact one-degree-of-freedom systems.
pub mod jeffcott {
    use std::f64::consts::PI;

    /// Young's modulus, Pa
    pub const E: f64 = 2.0e11;
    /// shaft diameter, m
    pub const D: f64 = 0.02;
    /// span, m
    pub const L: f64 = 1.0;
    /// disk mass, kg
    pub const M: f64 = 10.0;
    /// disk transverse inertia, kg·m²
    pub const ID: f64 = 0.05;

    /// The disk's tilt stiffness at mid-span of the clamped span, kθ = 16EI/L.
    pub fn tilt_stiffness() -> f64 {
        16.0 * ei() / L
    }

    /// The shaft's EI.
    pub fn ei() -> f64 {
        E * PI * D.powi(4) / 64.0
    }

    /// The massless clamped–clamped shaft with the disk at station 2 (mass M, transverse inertia
    /// `id`, Ip = 0), shaft rotating damping β, and the connections in `extra`.
    pub fn jeffcott(id: f64, beta: f64, extra: &str) -> whirl::Model {
        super::parse(&jeffcott_text(id, beta, extra))
    }

    /// The model file of [`jeffcott`].
    pub fn jeffcott_text(id: f64, beta: f64, extra: &str) -> String {
        format!(
            r#"
    units = "si"
    [[material]]
    name = "massless"
    density = 0.0
    e = {E:e}
    nu = 0.3
    [[shaft]]
    beam = "euler-bernoulli"
    rotating_damping = {beta:e}
      [[shaft.element]]
      length = {h:e}
      od = {D:e}
      material = "massless"
      repeat = 2
    [[disk]]
    station = 2
    mass = {M:e}
    it = {id:e}
    [[tie]]
    stations = [1, 0]
    [[tie]]
    stations = [3, 0]
    {extra}
    "#,
            h = L / 2.0
        )
    }
}
