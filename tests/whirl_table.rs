//! Coefficients tabulated over the whirl frequency (`whirl_cpm`), against a one-mass rotor: the
//! Jeffcott disk (mass M on a massless clamped shaft, k_s = 192EI/L³, its tilt uncoupled) on a
//! bearing whose stiffness and damping are linear in the whirl frequency, k(ω) = k₀ + k₁ω and
//! c(ω) = c₀ + c₁ω (linear tables read exactly). Each translational mode is the root λ of
//! `M λ² + c(|Im λ|) λ + k_s + k(|Im λ|) = 0` that is its own whirl: found here by a scalar
//! fixed point on the closed-form quadratic, independently of whirl's per-mode iteration
//! (theory manual §5.3). The bearing's speed axis, when it has one, is read at the speed.
mod common;
use common::jeffcott::{self, M};
use common::*;
use std::f64::consts::PI;

/// k(ω) in N/m per rad/s of whirl, c(ω) in N·s/m per rad/s.
const K0: f64 = 2.0e5;
const K1: f64 = 150.0;
const C0: f64 = 40.0;
const C1: f64 = 0.05;

fn shaft_stiffness() -> f64 {
    192.0 * jeffcott::ei() / jeffcott::L.powi(3)
}

/// The bearing at the disk: k and c over whirl frequencies 0, 3000, 20 000 cpm (linear, end
/// slopes continued); with `speed_factor`, a second row at 6000 rpm whose k₀ is that many times
/// the first's.
fn bearing(speed_factor: Option<f64>) -> String {
    let cpm = [0.0, 3000.0, 20_000.0];
    let w = |c: f64| c * PI / 30.0;
    let row = |f: &dyn Fn(f64) -> f64| format!("[{}]", cpm.iter().map(|&x| format!("{:e}", f(x))).collect::<Vec<_>>().join(", "));
    let k = |k0: f64| move |x: f64| k0 + K1 * w(x);
    let c = |x: f64| C0 + C1 * w(x);
    let axis = format!("whirl_cpm = [{}]", cpm.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(", "));
    match speed_factor {
        None => format!("[[bearing]]\nname = \"pads\"\nstations = [2, 0]\n{axis}\nextrapolate = \"linear\"\nkxx = {}\ncxx = {}\n", row(&k(K0)), row(&c)),
        Some(f) => format!(
            "[[bearing]]\nname = \"pads\"\nstations = [2, 0]\nspeeds_rpm = [0, 6000]\n{axis}\nextrapolate = \"linear\"\nkxx = [{}, {}]\ncxx = [{}, {}]\n",
            row(&k(K0)),
            row(&k(f * K0)),
            row(&c),
            row(&c)
        ),
    }
}

/// The translational root (rad/s, `[re, im]`) of the closed-form quadratic with the bearing's
/// k₀ = `k0`, iterated on its own |Im λ| to round-off.
fn expected_root(k0: f64) -> [f64; 2] {
    let mut w = (shaft_stiffness() / M).sqrt();
    let mut lam = [0.0, w];
    for _ in 0..200 {
        let (k, c) = (shaft_stiffness() + k0 + K1 * w, C0 + C1 * w);
        let re = -c / (2.0 * M);
        let im = (k / M - re * re).sqrt();
        lam = [re, im];
        if (im - w).abs() < 1e-15 * im {
            break;
        }
        w = im;
    }
    lam
}

fn translational_root(m: &whirl::Model, rpm: f64) -> [f64; 2] {
    let r = modes_at(m, rpm);
    // the disk's translation: the mode whose shape at station 2 is all translation
    let md =
        r.modes.iter().find(|md| md.shape.iter().any(|s| s.station == 2 && s.x[0].hypot(s.x[1]) + s.y[0].hypot(s.y[1]) > 0.5)).expect("a translational mode");
    md.eigenvalue
}

#[test]
fn each_mode_sees_its_own_whirl_frequency() {
    let m = jeffcott::jeffcott(jeffcott::ID, 0.0, &bearing(None));
    let want = expected_root(K0);
    let got = translational_root(&m, 0.0);
    assert_rel(got[1], want[1], 1e-8, "damped frequency (rad/s)");
    assert_rel(got[0], want[0], 1e-7, "decay rate (1/s)");
    // the table read at the synchronous whirl (zero at rest) gives another root: the test can tell
    let synchronous = ((shaft_stiffness() + K0) / M).sqrt();
    assert!((got[1] - synchronous).abs() > 0.02 * synchronous, "{} vs {synchronous}", got[1]);
}

#[test]
fn a_table_over_speed_and_whirl_is_read_at_both() {
    let m = jeffcott::jeffcott(jeffcott::ID, 0.0, &bearing(Some(3.0)));
    // at 3000 rpm, half way along the speed axis: k₀ is 2 K0
    let want = expected_root(2.0 * K0);
    let got = translational_root(&m, 3000.0);
    assert_rel(got[1], want[1], 1e-8, "damped frequency at 3000 rpm (rad/s)");
    assert_rel(got[0], want[0], 1e-7, "decay rate at 3000 rpm (1/s)");
}

#[test]
fn simulate_refuses_a_whirl_table() {
    let m = jeffcott::jeffcott(jeffcott::ID, 0.0, &bearing(None));
    let sys = whirl::assembly::System::new(&m).unwrap();
    let set = whirl::analysis::simulate::SimulationSettings::new(1000.0, 0.1, 1e-4);
    let Err(err) = whirl::analysis::simulate::simulate(&sys, &set) else { panic!("a whirl table has no law in time") };
    let err = err.to_string();
    assert!(err.contains("bearing 'pads'") && err.contains("whirl_cpm"), "{err}");
}

#[test]
fn a_whirl_outside_the_table_is_reported() {
    // the same bearing tabulated from 5000 cpm up: the mode near 2100 cpm reads it extended
    let text = bearing(None).replace("whirl_cpm = [0e0, 3e3, 2e4]", "whirl_cpm = [5e3, 1e4, 2e4]");
    assert!(text.contains("5e3"), "test setup: {text}");
    let m = jeffcott::jeffcott(jeffcott::ID, 0.0, &text);
    let r = modes_at(&m, 0.0);
    assert!(
        r.warnings.iter().any(|w| w.contains("bearing 'pads': kxx extended along its end slope outside its whirl frequencies 5000..20000 cpm")),
        "{:?}",
        r.warnings
    );
    // inside the table, nothing is said
    let inside = modes_at(&jeffcott::jeffcott(jeffcott::ID, 0.0, &bearing(None)), 0.0);
    assert!(!inside.warnings.iter().any(|w| w.contains("whirl frequencies")), "{:?}", inside.warnings);
}
