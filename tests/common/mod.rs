#![allow(dead_code)]
use std::path::Path;

use whirl::Model;
use whirl::analysis::modes::{self, ModalResult};
use whirl::assembly::System;

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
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

pub fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let r = (got - want).abs() / want.abs();
    assert!(r <= tol, "{what}: got {got}, expected {want} (relative error {r:.2e} > {tol:.0e})");
}
