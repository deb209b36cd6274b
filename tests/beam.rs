//! Beam elements with and without their effects, against closed forms of the simply supported
//! uniform beam (Rao, *Vibration of Continuous Systems*, 2nd ed., 2019, §11.5 axial force and
//! §11.6 rotary inertia): with mode shape `sin(nπz/L)` and `k = nπ/L`,
//! `ω² (ρA + ρI k²) = EI k⁴ + P k²` (P tension positive; the rotary-inertia term is Rayleigh's
//! beam); and the switches and element damping against whole-model equivalents.
mod common;
use common::*;
use std::f64::consts::PI;

const L: f64 = 1.2;
const D: f64 = 0.03;
const E: f64 = 2.0e11;
const RHO: f64 = 7800.0;

fn area() -> f64 {
    PI * D * D / 4.0
}

fn inertia() -> f64 {
    PI * D.powi(4) / 64.0
}

/// Euler's buckling load of the pinned–pinned beam, `π² EI/L²`.
fn euler_load() -> f64 {
    PI * PI * E * inertia() / (L * L)
}

/// A simply supported beam (stiff translational supports at both ends, free slopes) of 40
/// elements, each with the extra keys `element`.
fn beam(shaft: &str, element: &str) -> whirl::Model {
    parse(&beam_text(shaft, element))
}

fn beam_text(shaft: &str, element: &str) -> String {
    format!(
        r#"units = "si"
[[material]]
name = "steel"
density = {RHO}
e = {E}
nu = 0.3
[[shaft]]
{shaft}
  [[shaft.element]]
  length = {}
  od = {D}
  material = "steel"
  repeat = 40
  {element}
[[bearing]]
name = "left"
stations = [1, 0]
kxx = 1e14
kyy = 1e14
[[bearing]]
name = "right"
stations = [41, 0]
kxx = 1e14
kyy = 1e14
"#,
        L / 40.0
    )
}

/// The closed form ω_n (rad/s) above.
fn exact(n: usize, p: f64, rotary: bool) -> f64 {
    let k = n as f64 * PI / L;
    let mass = RHO * area() + if rotary { RHO * inertia() * k * k } else { 0.0 };
    ((E * inertia() * k.powi(4) + p * k * k) / mass).sqrt()
}

/// The distinct natural frequencies (rad/s) of the planar pairs at rest, ascending.
fn frequencies(m: &whirl::Model) -> Vec<f64> {
    abs_lambda(m, 0.0).chunks(2).map(|p| p[0]).collect()
}

#[test]
fn axial_force_tension_and_compression_shift_the_frequencies() {
    for ratio in [0.0, 0.5, -0.5, 2.0] {
        let p = ratio * euler_load();
        let m = beam(r#"beam = "euler-bernoulli""#, &format!("rotary_inertia = false\n  axial_force = {p}"));
        let got = frequencies(&m);
        for n in 1..=3 {
            // 40 cubic elements: the discretization error of mode 3 is about 1e-6
            assert_rel(got[n - 1], exact(n, p, false), 1e-5, &format!("P/Pcr = {ratio}, mode {n}"));
        }
    }
}

#[test]
fn compression_beyond_euler_load_is_unstable() {
    let m = beam(r#"beam = "euler-bernoulli""#, &format!("axial_force = {}", -1.05 * euler_load()));
    let r = modes_at(&m, 0.0);
    // the buckled beam diverges: a real eigenvalue with a positive real part
    assert!(!r.stable, "a beam past its buckling load must not be reported stable");
    assert!(r.overdamped_roots.iter().any(|z| z[0] > 0.0 && z[1] == 0.0), "no divergent real root in {:?}", r.overdamped_roots);
    // and below it, a damped beam is stable
    let m = beam(r#"beam = "euler-bernoulli""#, &format!("axial_force = {}\n  rayleigh = {{ beta = 1e-5 }}", -0.95 * euler_load()));
    assert!(modes_at(&m, 0.0).stable);
}

#[test]
fn rotary_inertia_gives_rayleigh_beam_frequencies() {
    let with = frequencies(&beam(r#"beam = "euler-bernoulli""#, ""));
    let without = frequencies(&beam(r#"beam = "euler-bernoulli""#, "rotary_inertia = false"));
    for n in 1..=4 {
        assert_rel(with[n - 1], exact(n, 0.0, true), 1e-5, &format!("Rayleigh beam mode {n}"));
        assert_rel(without[n - 1], exact(n, 0.0, false), 1e-5, &format!("Euler–Bernoulli beam mode {n}"));
        assert!(with[n - 1] < without[n - 1]);
    }
}

#[test]
fn element_beam_theory_equals_the_shafts() {
    let per_shaft = abs_lambda(&beam(r#"beam = "euler-bernoulli""#, ""), 3000.0);
    let per_element = abs_lambda(&beam("", r#"beam = "euler-bernoulli""#), 3000.0);
    let timoshenko = abs_lambda(&beam("", ""), 3000.0);
    for k in 0..8 {
        assert_rel(per_element[k], per_shaft[k], 1e-12, &format!("|λ{}|", k + 1));
    }
    // and it is not the Timoshenko beam's (shear lowers every frequency)
    assert!(timoshenko[6] < per_shaft[6] * (1.0 - 1e-4));
}

#[test]
fn without_gyroscopic_moments_the_pairs_do_not_split() {
    let m = beam("", "gyroscopic = false");
    let spinning = abs_lambda(&m, 20_000.0);
    let rest = abs_lambda(&m, 0.0);
    for k in 0..8 {
        assert_rel(spinning[k], rest[k], 1e-9, &format!("|λ{}| at 20 000 rpm", k + 1));
    }
    // with them, the backward and forward frequencies of the second pair split
    let g = abs_lambda(&beam("", ""), 20_000.0);
    assert!((g[3] - g[2]) / g[2] > 1e-4, "{} {}", g[2], g[3]);
}

#[test]
fn element_rayleigh_damping_on_every_element_equals_the_structures() {
    // no disk and no support mass: the structure's α M + β K is the elements' sum
    let (alpha, beta) = (3.0, 2e-5);
    let per_element = modes_at(&beam("", &format!("rayleigh = {{ alpha = {alpha}, beta = {beta} }}")), 5000.0);
    let whole = parse(&format!("{}\n[rayleigh]\nalpha = {alpha}\nbeta = {beta}\n", beam_text("", "")));
    let whole = modes_at(&whole, 5000.0);
    for k in 0..8 {
        let (a, b) = (per_element.modes[k].eigenvalue, whole.modes[k].eigenvalue);
        let scale = b[0].hypot(b[1]);
        assert!((a[0] - b[0]).abs() < 1e-9 * scale && (a[1] - b[1]).abs() < 1e-9 * scale, "mode {k}: {a:?} vs {b:?}");
    }
    // and each mode has ζ = α/(2ω) + βω/2 for the undamped ω (no gyroscopic split at rest), to
    // the 1e-6 by which the stiff supports, undamped, make the damping not quite proportional
    let at_rest = modes_at(&beam("", &format!("rayleigh = {{ alpha = {alpha}, beta = {beta} }}")), 0.0);
    let undamped = abs_lambda(&beam("", ""), 0.0);
    for k in [0, 2, 4] {
        let w = undamped[k];
        assert_rel(at_rest.modes[k].damping_ratio, alpha / (2.0 * w) + beta * w / 2.0, 1e-5, &format!("ζ of mode {k}"));
    }
}
