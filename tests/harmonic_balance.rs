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
    // the self-excited whirl: its frequency and the describing function's start
    let ex = "examples/friction/elliptical_whirl.toml";
    let o = whirl(&["harmonic-balance", ex, "--speed", "20000", "--self-excited", "--harmonics", "7", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j = json(&o);
    assert_eq!(j["self_excited"], true);
    let (f, df) = (j["frequency_hz"].as_f64().unwrap(), j["describing_function"]["frequency_hz"].as_f64().unwrap());
    assert!((f - df).abs() < 0.01 * df && f != df, "{f} Hz against the describing function's {df}");
    assert!(j["joints"][0]["tilt_amplitude"].as_f64().unwrap() > 0.0 && j["joints"][0]["work_per_period"].as_f64().unwrap() > 0.0);
    for (args, needle) in [
        (vec!["--speed", "20000", "--self-excited", "--unbalance", "2:1e-4:0"], "quasi-periodic"),
        (vec!["--speed", "3000", "--self-excited"], "no limit cycle"),
    ] {
        let mut a = vec!["harmonic-balance", ex];
        a.extend(args);
        let o = whirl(&a);
        assert!(!o.status.success() && stderr(&o).contains(needle), "{a:?}: {}", stderr(&o));
    }
    let two = whirl(&["harmonic-balance", "examples/friction/seed_two_disk_fit.toml", "--speed", "6000", "--self-excited"]);
    assert!(!two.status.success() && stderr(&two).contains("one friction joint"), "{}", stderr(&two));
    let linear = whirl(&["harmonic-balance", "examples/friswell_5_9_1.toml", "--speed", "1000"]);
    assert!(!linear.status.success() && stderr(&linear).contains("whirl response"), "{}", stderr(&linear));
}

// ---- the self-excited whirl ----
//
// The tilting disk of `tests/limit_cycle.rs` (a disk of transverse inertia I_t on a massless
// clamped–clamped shaft, external moment damping c_e) with a friction joint to ground above its
// critical speed. Isotropic, its steady whirl is a circle, which the describing function solves
// exactly: Coulomb `a* = M_s/(c_e ω_n)` at ω_n; Jenkins the upper root of
// `M_s √(1 − (a_s/a)²) = c_e Ω(a) a` at `Ω(a) = √((k_θ + k_j (a_s/a)²)/I_t)`. Made anisotropic
// (a moment stiffness about x alone), the whirl is an ellipse with harmonics, which a long run
// in time gives independently.
// (A self-excited whirl is periodic in the fixed frame even on an anisotropic rotor: every
// friction law is isotropic in its rotating frame, so the equations in the fixed frame are
// autonomous.)

use common::jeffcott::{ID as IT, jeffcott, tilt_stiffness};

fn tilting_disk(joint: &str, ce: f64) -> whirl::Model {
    jeffcott(
        IT,
        0.0,
        &format!(
            "[[interface]]\nname = \"fit\"\nstations = [2, 0]\n{joint}\n[[connection]]\nname = \"external\"\nstations = [2, 0]\nc = {{ axax = {ce:e}, ayay = {ce:e}, xx = 50.0, yy = 50.0 }}\n"
        ),
    )
}

fn self_excited(model: &whirl::Model, rpm: f64, harmonics: usize) -> whirl::analysis::harmonic_balance::HarmonicBalance {
    let sys = whirl::assembly::System::new(model).unwrap();
    let hb = harmonic_balance(&sys, &HarmonicSettings { self_excited: true, ..HarmonicSettings::new(rpm, harmonics) }).unwrap();
    assert!(hb.self_excited && hb.residual <= 1e-9 && hb.warnings.is_empty(), "{hb:?}");
    hb
}

/// The tilt harmonics of the joint other than the first, relative to the first.
fn other_harmonics(j: &whirl::analysis::harmonic_balance::HarmonicJoint) -> f64 {
    let size = |k: usize| (2..4).map(|c| j.relative[k][c][0].hypot(j.relative[k][c][1])).fold(0.0f64, f64::max);
    (0..j.relative.len()).filter(|&k| k != 1).map(size).fold(0.0f64, f64::max) / size(1)
}

#[test]
fn the_self_excited_whirl_of_an_isotropic_rotor_is_the_describing_functions_circle() {
    let wn = (tilt_stiffness() / IT).sqrt();
    let rpm = whirl::units::rad_to_rpm(2.5 * wn);
    // Coulomb: a* = M_s/(c_e ω_n) at ω_n
    let (ms, ce) = (2.0, 3.0);
    let hb = self_excited(&tilting_disk(&format!("model = \"coulomb\"\nfriction_moment = {ms}"), ce), rpm, 5);
    let j = &hb.joints[0];
    assert_rel(j.tilt_amplitude, ms / (ce * wn), 1e-6, "Coulomb circle radius");
    assert_rel(hb.frequency_hz * 2.0 * PI, wn, 1e-6, "Coulomb whirl at ω_n");
    assert!(other_harmonics(j) <= 1e-8, "a circle has one harmonic: {:.2e}", other_harmonics(j));
    // the joint feeds the motion what the external damper takes a period: c_e (ω a)² 2π/ω
    assert_rel(j.work_per_period, ce * wn * (j.tilt_amplitude * j.tilt_amplitude) * 2.0 * PI, 1e-6, "work of the joint a period");
    // the law's tangent averaged over the circle: M_s/|s| across the slip s, none along it, so
    // a damping c = M_s/(2|s|) on each axis and the rotating frame's c Ω J (|s| = a |ω − Ω|)
    let spin = 2.5 * wn;
    let c = ms / (2.0 * j.tilt_amplitude * (spin - wn));
    for (got, want, what) in [
        (j.mean_damping[2][2], c, "C̄ θxθx"),
        (j.mean_damping[3][3], c, "C̄ θyθy"),
        (j.mean_stiffness[2][3], c * spin, "K̄ θxθy"),
        (j.mean_stiffness[3][2], -c * spin, "K̄ θyθx"),
    ] {
        assert_rel(got, want, 1e-6, what);
    }
    assert!(j.mean_damping[2][3].abs() <= 1e-9 * c && j.mean_stiffness[2][2].abs() <= 1e-9 * c * spin);
    // Jenkins: the stable root of the energy balance, stiffened by the spring's in-phase part
    let (ms, kj, ce) = (2.0, 6.0e3, 3.0);
    let kt = tilt_stiffness();
    let a_s = ms / kj;
    let balance = |a: f64| ms * (1.0 - (a_s / a).powi(2)).sqrt() - ce * ((kt + kj * (a_s / a).powi(2)) / IT).sqrt() * a;
    // the limit cycle: the root where the balance turns negative above its peak
    let (mut lo, mut hi) = (a_s * 1.5, a_s * 1e3);
    assert!(balance(lo) > 0.0 && balance(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if balance(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    let a = 0.5 * (lo + hi);
    let w = ((kt + kj * (a_s / a).powi(2)) / IT).sqrt();
    let model = tilting_disk(&format!("model = \"stick-slip\"\nfriction_moment = {ms}\nmoment_stiffness = {kj}"), ce);
    let sys = whirl::assembly::System::new(&model).unwrap();
    let at = |samples: Option<usize>| {
        let hb =
            harmonic_balance(&sys, &HarmonicSettings { self_excited: true, samples, ..HarmonicSettings::new(whirl::units::rad_to_rpm(3.0 * wn), 5) }).unwrap();
        assert!(hb.residual <= 1e-9 && hb.warnings.is_empty() && other_harmonics(&hb.joints[0]) <= 1e-8, "{hb:?}");
        (hb.joints[0].tilt_amplitude, hb.frequency_hz * 2.0 * PI, hb.describing_function.unwrap())
    };
    // the law steps along the sampled circle's chords, second order in the samples (measured
    // 1.7e-4 of a at the default 352 a period, 4.2e-5 at 704, 1.0e-5 at 1408)
    let (a0, w0, df) = at(None);
    assert_rel(df.tilt_amplitude, a, 1e-6, "the describing function's start");
    assert_rel(a0, a, 3e-4, "Jenkins circle radius at the default samples");
    assert_rel(w0, w, 3e-5, "Jenkins whirl frequency at the default samples");
    let (a1, w1, _) = at(Some(704));
    let (a2, w2, _) = at(Some(1408));
    let ratio = (a1 - a) / (a2 - a);
    assert!((3.5..4.5).contains(&ratio), "second order in the samples: the error falls by {ratio:.2} when they double");
    // Richardson's extrapolation of the two removes the step's error
    assert_rel((4.0 * a2 - a1) / 3.0, a, 1e-7, "Jenkins circle radius, extrapolated");
    assert_rel((4.0 * w2 - w1) / 3.0, w, 1e-8, "Jenkins whirl frequency, extrapolated");
}

/// Anisotropic (the shipped `examples/friction/elliptical_whirl.toml`: this Jenkins rotor with a
/// support 10 % stiffer in tilt about x), the steady whirl at 20 000 rpm is an ellipse with odd
/// harmonics: a long run in time settles on the same orbit at the same frequency, which the
/// describing function's circle misses (by 9 %).
#[test]
fn the_self_excited_whirl_of_an_anisotropic_rotor_equals_a_long_run_in_time() {
    let rpm = 20000.0;
    let model = parse(&std::fs::read_to_string(root().join("examples/friction/elliptical_whirl.toml")).unwrap());
    let hb = self_excited(&model, rpm, 7);
    let j = &hb.joints[0];
    let w = hb.frequency_hz * 2.0 * PI;
    // the orbit over a period from its harmonics: the largest θx and θy
    let series =
        |c: usize, t: f64| -> f64 { j.relative.iter().enumerate().map(|(k, z)| z[c][0] * (k as f64 * w * t).cos() - z[c][1] * (k as f64 * w * t).sin()).sum() };
    let peak = |c: usize| (0..2000).map(|i| series(c, i as f64 / 2000.0 * 2.0 * PI / w).abs()).fold(0.0f64, f64::max);
    let (px, py) = (peak(2), peak(3));
    println!("harmonic balance: {:.6} Hz, peaks {px:.6e} {py:.6e}, describing function {:?}", hb.frequency_hz, hb.describing_function);
    assert!((px - py).abs() > 0.03 * px, "an ellipse: {px:.3e} vs {py:.3e}");
    // in time from the describing function's circle
    let df = hb.describing_function.unwrap();
    let wd = df.frequency_hz * 2.0 * PI;
    let initial = vec![
        whirl::analysis::simulate::Initial { station: 2, dof: 2, value: df.tilt_amplitude, velocity: false },
        whirl::analysis::simulate::Initial { station: 2, dof: 3, value: df.tilt_amplitude * wd, velocity: true },
    ];
    let set = whirl::analysis::simulate::SimulationSettings { initial, ..whirl::analysis::simulate::SimulationSettings::new(rpm, 3.0, 2.0 * PI / w / 400.0) };
    let run = whirl::analysis::simulate::simulate(&whirl::assembly::System::new(&model).unwrap(), &set).unwrap();
    let lc = run.limit_cycle.as_ref().unwrap_or_else(|| panic!("{:?}", run.notes));
    let tilt = &run.interface_tilt[0].1;
    let from = run.time.last().unwrap() - 20.0 * 2.0 * PI / w;
    let last = |c: usize| run.time.iter().zip(tilt).filter(|(t, _)| **t > from).map(|(_, v)| v[c].abs()).fold(0.0f64, f64::max);
    let (sx, sy) = (last(0), last(1));
    println!(
        "in time: {:.6} Hz, peaks {sx:.6e} {sy:.6e}, RMS radius {:.6e} (balance {:.6e})",
        lc.frequency_hz, lc.interfaces[0].tilt_amplitude, j.tilt_amplitude
    );
    // measured at steps of T/400: 1.6e-5, 6e-5, 4e-5, 5e-5 (at T/100, 0.3 %: the run's own error)
    assert_rel(lc.frequency_hz, hb.frequency_hz, 1e-4, "whirl frequency in time");
    assert_rel(sx, px, 1e-3, "largest θx in time");
    assert_rel(sy, py, 1e-3, "largest θy in time");
    // the run's RMS radius is the balance's tilt amplitude (its harmonics above the first small)
    assert_rel(lc.interfaces[0].tilt_amplitude, j.tilt_amplitude, 1e-3, "tilt amplitude in time");
    // the describing function's circle is further off
    assert!((df.tilt_amplitude - j.tilt_amplitude).abs() > 3.0 * (lc.interfaces[0].tilt_amplitude - j.tilt_amplitude).abs());
}

/// The shipped run-up rotor (`examples/friction/runup_through_fit.toml`: a massive shaft on
/// anisotropic damped bearings, a disk whose tilt a Coulomb joint holds) at 3000 rpm, above its
/// critical: its self-excited whirl by harmonic balance equals a minute in time from a small
/// forward whirl (the run settles slowly: its RMS radius still moves by 1e-4 over the last
/// five seconds), and converges in the harmonics kept (the Coulomb moment's corners).
#[test]
fn a_real_rotors_self_excited_whirl_equals_a_minute_in_time() {
    let model = parse(&std::fs::read_to_string(root().join("examples/friction/runup_through_fit.toml")).unwrap());
    let (h7, h15) = (self_excited(&model, 3000.0, 7), self_excited(&model, 3000.0, 15));
    let set = whirl::analysis::simulate::SimulationSettings {
        initial: vec![
            whirl::analysis::simulate::Initial { station: 2, dof: 1, value: 3e-4, velocity: false },
            whirl::analysis::simulate::Initial { station: 2, dof: 0, value: 0.04, velocity: true },
        ],
        ..whirl::analysis::simulate::SimulationSettings::new(3000.0, 60.0, 1e-4)
    };
    let run = whirl::analysis::simulate::simulate(&whirl::assembly::System::new(&model).unwrap(), &set).unwrap();
    let lc = run.limit_cycle.as_ref().unwrap_or_else(|| panic!("{:?}", run.notes));
    let (a7, a15, at) = (h7.joints[0].tilt_amplitude, h15.joints[0].tilt_amplitude, lc.interfaces[0].tilt_amplitude);
    println!("H = 7: {a7:.6e} rad {:.6} Hz; H = 15: {a15:.6e} rad {:.6} Hz; in time {at:.6e} rad {:.6} Hz", h7.frequency_hz, h15.frequency_hz, lc.frequency_hz);
    // measured: 4e-5 and 1.5e-5 with 15 harmonics; 7 harmonics are 2.7e-3 short
    assert_rel(a15, at, 1e-3, "tilt amplitude, 15 harmonics, against the run");
    assert_rel(h15.frequency_hz, lc.frequency_hz, 1e-4, "whirl frequency against the run");
    assert!((a7 - a15).abs() > 3.0 * (a15 - at).abs(), "more harmonics come closer to the run");
    // the joint feeds the whirl what the bearings take: its work a period as the run's
    assert_rel(h15.joints[0].work_per_period, lc.interfaces[0].work_per_cycle, 1e-2, "the joint's work a period");
}
