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
