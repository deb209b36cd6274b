//! whirl — rotordynamics of built-up rotors, with friction at shrink and interference fits.
//!
//! The pipeline, one module per job:
//!
//! | step | module |
//! |---|---|
//! | model input: model, fit, study and updating files, speed ranges, safe writes | [`io`] |
//! | the model: shafts of beam elements, disks, connections and their laws, speed tables; built in code with [`model::ModelBuilder`] | [`model`] |
//! | assembly at a speed (and whirl frequency), rigid ties eliminated exactly | [`assembly`] |
//! | the eigen-solve: state form with exact condensation, dense and partial solvers | [`solver`] |
//! | analyses: modes, Campbell, threshold, critical-speed map, free-free, parallel sweeps | [`analysis`] |
//! | the one parallel loop (speeds, cases, a speed's mode clusters) | [`parallel`] |
//! | interference fits of rotating rings | [`fit`] |
//! | calibration of interface coefficients to a measured threshold or modal damping | [`calibrate`] |
//! | parametric studies | [`study`] |
//! | model updating: parameters and choices fitted to measured values | [`update`] |
//! | tables and SVG plots, in the model's units | [`output`] |
//!
//! A new interface (friction) law is a file in [`model::law`] (one impl of
//! [`model::law::ConnectionLaw`] and its [`model::law::InterfaceLaw`]) plus its line in
//! [`model::law::INTERFACE_LAWS`]; a new analysis is a module in [`analysis`]; a new output
//! format is a module in [`output`].
//!
//! ```
//! // the threshold speed of instability of a shipped example, from its file
//! # let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
//! let model = whirl::io::model_file::load(&examples.join("jafri/single_disk_loose.toml")).unwrap();
//! let sys = whirl::assembly::System::new(&model).unwrap();
//! let set = whirl::analysis::threshold::ThresholdSettings { step: 500.0, ..whirl::analysis::threshold::ThresholdSettings::new(0.0, 6000.0) };
//! let t = whirl::analysis::threshold::threshold(&sys, &set).unwrap();
//! assert!(t.threshold_rpm.is_none()); // stable to 6000 rpm with the dissertation's coefficients
//! ```
//!
//! Theory, sign conventions and sources: `docs/theory.md`.

#![warn(missing_docs)]
// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod assembly;
pub mod calibrate;
pub mod error;
pub mod fit;
pub mod io;
pub mod model;
pub mod output;
pub mod parallel;
pub mod progress;
pub mod root;
pub mod solver;
pub mod study;
pub mod units;
pub mod update;

pub use error::{CalibrationFailure, Error, InputError, Result, SimulationFailure};
pub use model::Model;
