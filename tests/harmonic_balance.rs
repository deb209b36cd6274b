//! The periodic steady forced response by harmonic balance (`analysis::harmonic_balance`,
//! theory manual §4.10), on the shipped `examples/friction/gravity_slipping_fit.toml`: a 10 kg
//! disk at a third of a shaft on anisotropic damped bearings (and mass-proportional damping,
//! so that a run in time settles in a second) whose tilt is held by a stick–slip joint.
//! - A joint that never slips: the steady state is the linear response of the rotor with the
//!   joint held (`whirl response` with a linear moment spring of the joint's stiffness), and the
//!   static deflection under gravity, to round-off; no harmonic above the first.
//! - A slipping joint: the harmonics equal those of a long `simulate` run's last revolutions
//!   (an independent computation in time), and the energy the joint dissipates equals the
//!   run's.
mod common;
use common::*;
use std::f64::consts::PI;
use whirl::analysis::harmonic_balance::{HarmonicSettings, harmonic_balance};
use whirl::analysis::response::Unbalance;

/// The shipped example `examples/friction/gravity_slipping_fit.toml` with its joint's law
/// replaced by `joint` (the keys of its `[[interface]]` table after `stations`).
fn rotor(joint: &str) -> String {
    let text = std::fs::read_to_string(root().join("examples/friction/gravity_slipping_fit.toml")).unwrap();
    let at = text.find("model = \"stick-slip\"").expect("the example's joint");
    format!("{}{joint}\n", &text[..at])
}

const K_JOINT: f64 = 3.0e3;
const RPM: f64 = 1000.0;

fn unbalance() -> Vec<Unbalance> {
    vec![Unbalance { station: 2, magnitude: 2e-4, phase: 0.3 }]
}

#[test]
fn a_joint_that_never_slips_gives_the_linear_response() {
    let held = parse(&rotor(&format!("model = \"stick-slip\"\nmoment_stiffness = {K_JOINT}\nfriction_moment = 1e6")));
    let linear = parse(&rotor(&format!("model = \"viscous\"\nmoment_stiffness = {K_JOINT}\nmoment_damping = 0.0")));
    let sys = whirl::assembly::System::new(&held).unwrap();
    let set = HarmonicSettings { unbalance: unbalance(), probes: vec![2, 3], ..HarmonicSettings::new(RPM, 5) };
    let hb = harmonic_balance(&sys, &set).unwrap();
    let lin = whirl::analysis::response::response(&whirl::assembly::System::new(&linear).unwrap(), &unbalance(), &[RPM], &[2, 3], None).unwrap();
    for (p, l) in hb.probes.iter().zip(&lin.probes) {
        for (z, amp, deg) in [(&p.x, l.x_amplitude[0], l.x_phase_deg[0]), (&p.y, l.y_amplitude[0], l.y_phase_deg[0])] {
            let want = [amp * deg.to_radians().cos(), amp * deg.to_radians().sin()];
            assert!((z[1][0] - want[0]).abs() + (z[1][1] - want[1]).abs() <= 1e-9 * amp, "station {}: {:?} vs {want:?}", p.station, z[1]);
            for k in [0, 2, 3, 4, 5] {
                assert!(z[k][0].hypot(z[k][1]) <= 1e-12 * amp, "harmonic {k} of a linear response");
            }
        }
    }
    assert!(hb.joints[0].work_per_period.abs() <= 1e-12);
}

#[test]
fn gravity_on_a_joint_that_never_slips_gives_the_static_deflection() {
    let held = parse(&rotor(&format!("model = \"stick-slip\"\nmoment_stiffness = {K_JOINT}\nfriction_moment = 1e6")));
    let linear = parse(&rotor(&format!("model = \"viscous\"\nmoment_stiffness = {K_JOINT}\nmoment_damping = 0.0")));
    let sys = whirl::assembly::System::new(&held).unwrap();
    let set = HarmonicSettings { gravity: true, probes: vec![2], ..HarmonicSettings::new(RPM, 3) };
    let hb = harmonic_balance(&sys, &set).unwrap();
    // K q = F_g on the linear rotor (the static deflection; rotating damping none)
    let ls = whirl::assembly::System::new(&linear).unwrap();
    let k = ls.at(RPM, Default::default()).k;
    let f = ls.gravity_load(whirl::units::G0);
    let q = faer::linalg::solvers::Solve::solve(&k.partial_piv_lu(), &faer::Mat::<f64>::from_fn(ls.n, 1, |i, _| f[i]));
    let q: Vec<f64> = (0..ls.n).map(|i| q[(i, 0)]).collect();
    let want = ls.relative(&q, 2, 0);
    let got = &hb.probes[0];
    assert_rel(got.y[0][0], want[1], 1e-9, "static deflection y at the disk");
    assert!(got.x[0][0].abs() <= 1e-9 * want[1].abs() && got.y[1][0].hypot(got.y[1][1]) <= 1e-12 * want[1].abs());
}

#[test]
fn a_slipping_joint_equals_a_long_run_in_time() {
    // gravity's sag tilts the disk by about 7e-4 rad: a circle of that radius in the joint's
    // rotating frame, once a revolution; a slip moment of a third of K times it makes the joint
    // slip all the way round (a unique steady state: a joint that only slips in a transient
    // keeps the offset its history left, as any hysteretic joint does)
    let ms = 0.7;
    let model = parse(&rotor(&format!("model = \"stick-slip\"\nmoment_stiffness = {K_JOINT}\nfriction_moment = {ms}")));
    let sys = whirl::assembly::System::new(&model).unwrap();
    let set = HarmonicSettings { unbalance: unbalance(), gravity: true, probes: vec![2], ..HarmonicSettings::new(RPM, 9) };
    let hb = harmonic_balance(&sys, &set).unwrap();
    assert!(hb.residual <= 1e-9 && hb.warnings.is_empty(), "{hb:?}");
    let joint = &hb.joints[0];
    assert!((joint.peak_moment - ms).abs() <= 1e-9 * ms, "the joint slips: its moment reaches the slip moment");
    // in time: 4 s (67 revolutions; the transient decays as e^{−αt/2}, α = 20/s), the last 10
    let w = RPM * PI / 30.0;
    let period = 2.0 * PI / w;
    let sim_set = whirl::analysis::simulate::SimulationSettings {
        unbalance: unbalance(),
        gravity: true,
        probes: vec![2],
        tolerance: None,
        ..whirl::analysis::simulate::SimulationSettings::new(RPM, 4.0, period / 400.0)
    };
    let run = whirl::analysis::simulate::simulate(&sys, &sim_set).unwrap();
    let t = &run.time;
    let from = t.last().unwrap() - 10.0 * period;
    let keep: Vec<usize> = (0..t.len()).filter(|&i| t[i] > from + 1e-12).collect();
    let harmonic = |x: &[f64], k: usize| -> [f64; 2] {
        // X_k of Re(X_k e^{ikwt}) over whole periods: (2/N) Σ x e^{−ikwt} (the mean for k = 0)
        let f = if k == 0 { 1.0 } else { 2.0 } / keep.len() as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for &i in &keep {
            let (s, c) = (k as f64 * w * t[i]).sin_cos();
            re += x[i] * c;
            im -= x[i] * s;
        }
        [re * f, im * f]
    };
    let (probe, got) = (&run.probes[0], &hb.probes[0]);
    let one = got.x[1][0].hypot(got.x[1][1]).max(got.y[1][0].hypot(got.y[1][1]));
    for k in 0..=3 {
        for (series, hbk, axis) in [(&probe.x, got.x[k], "x"), (&probe.y, got.y[k], "y")] {
            let tk = harmonic(series, k);
            let d = (tk[0] - hbk[0]).hypot(tk[1] - hbk[1]);
            // measured: 4e-4 of the 1X at most (the 1X is 20 times smaller than the sag)
            assert!(d <= 1e-2 * one, "harmonic {k} of {axis}: in time {tk:?}, by harmonic balance {hbk:?} ({:.2e} of the 1X)", d / one);
        }
    }
    // the work of the joint on the rotor per revolution over the run's last revolutions: the
    // sag's rotating bending slipping the joint feeds the motion
    let work = &run.friction_work[0].1;
    let (i0, i1) = (keep[0] - 1, *keep.last().unwrap());
    let per_rev = (work[i1] - work[i0]) / ((t[i1] - t[i0]) / period);
    assert!(per_rev > 0.0);
    assert_rel(joint.work_per_period, per_rev, 1e-2, "work of the joint on the rotor per revolution (J)");
}

#[test]
fn the_command_line_gives_the_steady_state_and_refuses_what_has_none() {
    let ok = whirl(&[
        "harmonic-balance",
        "examples/friction/runup_through_fit.toml",
        "--speed",
        "1000",
        "--gravity",
        "--unbalance",
        "2:2e-4:0",
        "--harmonics",
        "5",
        "--json",
    ]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    let j = json(&ok);
    assert_eq!(j["harmonics"], 5);
    assert_eq!(j["probes"][0]["x"].as_array().unwrap().len(), 6);
    assert!(j["joints"][0]["work_per_period"].as_f64().unwrap().is_finite());
    // the Coulomb joint slips: its moment reaches the slip moment 0.2 N·m
    assert!((j["joints"][0]["peak_moment"].as_f64().unwrap() - 0.2).abs() < 1e-9);
    for (args, needle) in [
        (vec!["--speed", "0"], "a positive speed"),
        (vec!["--speed", "1000", "--harmonics", "0"], "from 1 to 50"),
        (vec!["--speed", "1000", "--samples", "4"], "samples"),
    ] {
        let mut a = vec!["harmonic-balance", "examples/friction/runup_through_fit.toml"];
        a.extend(args);
        let o = whirl(&a);
        assert!(!o.status.success() && stderr(&o).contains(needle), "{a:?}: {}", stderr(&o));
    }
    // and draws itself: the revolution's traces and orbits
    let dir = Scratch::new("harmonic-balance-svg");
    let svg = dir.join("steady.svg");
    let o = whirl(&["harmonic-balance", "examples/friction/gravity_slipping_fit.toml", "--speed", "1000", "--gravity", "--svg", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("shaft angle (deg)") && text.contains("about its static value"), "the plot");
    let linear = whirl(&["harmonic-balance", "examples/friswell_5_9_1.toml", "--speed", "1000"]);
    assert!(!linear.status.success() && stderr(&linear).contains("whirl response"), "{}", stderr(&linear));
}
