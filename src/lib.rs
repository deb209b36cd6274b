//! whirl — rotordynamics of built-up rotors, with friction at shrink and interference fits.
//!
//! The pipeline, one module per job:
//! model input ([`input`]) → the validated model ([`model`]) with elements ([`element`]) and
//! connections ([`table`] for their speed tables) → assembly ([`assembly`]) → the eigen
//! solver ([`solver`]) → analyses ([`modes`], [`campbell`], [`threshold`], [`critical_map`])
//! → plots ([`plot`]) and reports ([`report`]).

pub mod assembly;
pub mod calibrate;
pub mod campbell;
pub mod critical_map;
pub mod element;
pub mod error;
pub mod fit;
pub mod input;
pub mod model;
pub mod modes;
pub mod plot;
pub mod report;
pub mod root;
pub mod solver;
pub mod study;
pub mod table;
pub mod threshold;
pub mod units;

pub use error::{Error, InputError, Result};
pub use model::Model;
