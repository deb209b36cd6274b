//! `simulate` against closed forms: the steady unbalance response and the static sag of a
//! Jeffcott rotor (Friswell et al. 2010, §6.2 and §3.5), and a run-up on the command line.
//!
//! The rotor: a disk of mass M at mid-span of a massless clamped–clamped shaft, translational
//! stiffness `k = 192 EI/L³`, external damping c in x and y. An unbalance `m e` at phase ψ
//! gives the forward circular orbit `x + i y = m e Ω² e^{i(Ωt + ψ − φ)} / (k − MΩ² + i c Ω)`;
//! gravity the sag `M g / k` downward.
mod common;
use std::f64::consts::PI;

use common::jeffcott::{ID as IT, L, M, ei, jeffcott};

const C: f64 = 500.0;

fn rotor() -> whirl::Model {
    jeffcott(IT, 0.0, &format!("[[connection]]\nname = \"external\"\nstations = [2, 0]\nc = {{ xx = {C:e}, yy = {C:e} }}\n"))
}

#[test]
fn unbalance_response_in_time_matches_the_jeffcott_closed_form() {
    let k = 192.0 * ei() / L.powi(3);
    let wn = (k / M).sqrt();
    let sys = whirl::assembly::System::new(&rotor()).unwrap();
    for ratio in [0.6, 1.0, 1.7] {
        let w = ratio * wn;
        let (me, psi) = (1e-4, 0.7);
        let set = whirl::analysis::simulate::SimulationSettings {
            unbalance: vec![whirl::analysis::simulate::Unbalance { station: 2, magnitude: me, phase: psi }],
            tolerance: Some(1e-8),
            ..whirl::analysis::simulate::SimulationSettings::new(whirl::units::rad_to_rpm(w), 1.0, 2.0 * PI / w / 40.0)
        };
        let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
        let p = &s.probes[0];
        assert_eq!(p.station, 2);
        // the closed form
        let (re, im) = (k - M * w * w, C * w);
        let amp = me * w * w / re.hypot(im);
        let lag = im.atan2(re);
        // over the last tenth (the transient has decayed by e^{-ζ ω_n t} ≈ e^{-14})
        let from = 9 * s.time.len() / 10;
        let peak = |v: &[f64]| v[from..].iter().fold(0.0f64, |a, &x| a.max(x.abs()));
        common::assert_rel(peak(&p.x), amp, 2e-3, &format!("x amplitude at {ratio} ω_n"));
        common::assert_rel(peak(&p.y), amp, 2e-3, &format!("y amplitude at {ratio} ω_n"));
        // the phase at the last sample: x = A cos(Ωt + ψ − φ), y = A sin(…)
        let t = *s.time.last().unwrap();
        let n = p.x.len() - 1;
        let (xw, yw) = (amp * (w * t + psi - lag).cos(), amp * (w * t + psi - lag).sin());
        assert!((p.x[n] - xw).abs() < 5e-3 * amp && (p.y[n] - yw).abs() < 5e-3 * amp, "phase at {ratio} ω_n: ({}, {}) vs ({xw}, {yw})", p.x[n], p.y[n]);
    }
}

#[test]
fn gravity_sags_the_disk_by_mg_over_k() {
    let k = 192.0 * ei() / L.powi(3);
    let sys = whirl::assembly::System::new(&rotor()).unwrap();
    let set = whirl::analysis::simulate::SimulationSettings {
        gravity: true,
        tolerance: Some(1e-8),
        ..whirl::analysis::simulate::SimulationSettings::new(3000.0, 1.0, 1e-4)
    };
    let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
    let p = &s.probes[0];
    let y = *p.y.last().unwrap();
    common::assert_rel(y, -M * whirl::units::G0 / k, 1e-3, "static sag");
    assert!(p.x.last().unwrap().abs() < 1e-6 * y.abs(), "no sideways deflection without rotating damping");
}

/// `whirl simulate --run-up` on the shipped friction example: the speed runs from A to B, the
/// JSON has the speed per sample and the probes, and the waterfall is written.
#[test]
fn run_up_on_the_command_line() {
    let dir = common::Scratch::new("sim");
    let f = common::root().join("examples/friction/coulomb_tilting_disk.toml");
    let w = dir.join("waterfall.svg");
    let out = common::whirl(&[
        "simulate",
        f.to_str().unwrap(),
        "--run-up",
        "1000:9000",
        "--duration",
        "1",
        "--unbalance",
        "2:1e-4:0",
        "--gravity",
        "--json",
        "--waterfall-svg",
        w.to_str().unwrap(),
    ]);
    let v = common::json(&out);
    // stderr is a pipe here, not a terminal: no progress bar
    assert!(!common::stderr(&out).contains('\r'), "no progress bar off a terminal");
    let speed = v["speed"].as_array().unwrap();
    common::assert_rel(speed[0].as_f64().unwrap(), 1000.0, 1e-12, "start speed");
    common::assert_rel(speed[speed.len() - 1].as_f64().unwrap(), 9000.0, 1e-9, "end speed");
    assert_eq!(v["probes"][0]["station"], 2);
    assert_eq!(v["probes"][0]["x"].as_array().unwrap().len(), speed.len());
    let svg = std::fs::read_to_string(&w).unwrap();
    assert!(svg.contains("<polyline") && svg.contains("waterfall"));
    // a bad unbalance is bad input naming the flag
    let out = common::whirl(&["simulate", f.to_str().unwrap(), "--speed", "1000", "--duration", "0.1", "--unbalance", "9:1e-4:0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("--unbalance"));
}

/// The README's worked example: the rotor run up through its first critical with an unbalance.
/// With the fit slipping (M_s = 0.2 N·m) a forward whirl at the first natural frequency stays
/// after the critical, far above the unbalance response; with the joint held (M_s = 50 N·m)
/// only the critical's transient rings down. Read from the spectrum of the last quarter.
#[test]
fn worked_example_whirls_through_its_fit_and_not_when_held() {
    let path = common::root().join("examples/friction/runup_through_fit.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let run = |text: &str| {
        let m = common::parse(text);
        let sys = whirl::assembly::System::new(&m).unwrap();
        let set = whirl::analysis::simulate::SimulationSettings {
            end_rpm: Some(4000.0),
            tolerance: Some(1e-6),
            unbalance: vec![whirl::analysis::simulate::Unbalance { station: 2, magnitude: 2e-4, phase: 0.0 }],
            ..whirl::analysis::simulate::SimulationSettings::new(500.0, 6.0, 1e-4)
        };
        let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
        let x = &s.probes[0].x;
        let sp = whirl::analysis::spectrum::amplitude_spectrum(&x[3 * x.len() / 4..], s.sample_interval).unwrap();
        // the largest sub-synchronous line (below 3000 cpm; the speed is 3600-4000 rpm here)
        let sub = sp
            .frequency_hz
            .iter()
            .zip(&sp.amplitude)
            .filter(|(f, _)| **f > 5.0 && **f < 50.0)
            .fold((0.0, 0.0f64), |a, (f, v)| if *v > a.1 { (*f, *v) } else { a });
        let one_x = sp.frequency_hz.iter().zip(&sp.amplitude).filter(|(f, _)| **f > 58.0 && **f < 68.0).fold(0.0f64, |a, (_, v)| a.max(*v));
        (sub, one_x)
    };
    let ((f, whirl_amp), one_x) = run(&text);
    println!("slipping: whirl {:.0} cpm at {:.2} µm, 1X {:.2} µm", 60.0 * f, whirl_amp * 1e6, one_x * 1e6);
    assert!((1100.0..1400.0).contains(&(60.0 * f)), "the whirl at the first natural frequency: {} cpm", 60.0 * f);
    assert!(whirl_amp > 5.0 * one_x, "the sub-synchronous whirl dominates the 1X response");
    let held = text.replace("friction_moment = 0.2 ", "friction_moment = 50 ");
    assert_ne!(held, text);
    let ((_, held_amp), held_1x) = run(&held);
    println!("held: sub-synchronous {:.3} µm, 1X {:.2} µm", held_amp * 1e6, held_1x * 1e6);
    // held, what is left below 1X is the critical's transient ringing down (ζ ≈ 0.002)
    assert!(held_amp < 0.1 * whirl_amp, "held, no self-excited whirl");
}
