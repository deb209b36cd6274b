//! The threshold as the rotor's own unbalance sets the friction's amplitude
//! (`whirl threshold --unbalance`, theory manual §4.9), on the shipped run-up rotor
//! (`examples/friction/runup_through_fit.toml`: a disk off centre on anisotropic bearings, so
//! that its synchronous orbit is an ellipse) with its Coulomb fit, and with the fit a stick–slip
//! joint of spring 2000 N·m/rad; each against runs in time.
mod common;

use whirl::analysis::response::{Unbalance, relative_tilt};
use whirl::analysis::threshold::ThresholdSettings;

fn rotor(ms: f64) -> whirl::Model {
    let text = std::fs::read_to_string(common::root().join("examples/friction/runup_through_fit.toml")).unwrap();
    let joint = format!("model = \"stick-slip\"\nmoment_stiffness = 2000.0\nfriction_moment = {ms:e}\n");
    let changed = text.replace("model = \"coulomb\"\nfriction_moment = 0.2        # M_s, N·m\n", &joint);
    assert_ne!(changed, text);
    common::parse(&changed)
}

const UNBALANCE: [Unbalance; 1] = [Unbalance { station: 2, magnitude: 2e-4, phase: 0.0 }];

/// The relative tilt the response puts across the stuck joint is the one a time integration
/// settles to: the 1X part of the simulated tilt (a Hann-windowed DFT over the last 50
/// revolutions, which leaves out the lightly damped first mode the start rings up, ζ ≈ 1e-3 at
/// 21.5 Hz) has the response's forward and backward circles, each to 1e-3.
#[test]
fn the_slip_of_the_response_is_the_simulated_one() {
    let m = rotor(50.0);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let rpm = 2000.0;
    let o = relative_tilt(&sys, rpm, 1.0, &UNBALANCE, 2, 0).unwrap();
    assert!(o.backward > 0.02 * o.forward, "an elliptical orbit: {o:?}");
    let set = whirl::analysis::simulate::SimulationSettings {
        unbalance: UNBALANCE.to_vec(),
        tolerance: Some(1e-8),
        ..whirl::analysis::simulate::SimulationSettings::new(rpm, 3.0, 1e-4)
    };
    let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
    let tr = &s.interface_tilt[0].1;
    let w = whirl::units::rpm_to_rad(rpm);
    let t0 = 3.0 - 50.0 * std::f64::consts::TAU / w;
    let from = s.time.iter().position(|&t| t >= t0).unwrap();
    // X = 2 Σ h x e^{−iΩt} / Σ h for x = Re(X e^{iΩt}), h the Hann window over [t0, 3]
    let (mut sum, mut x, mut y) = (0.0, [0.0; 2], [0.0; 2]);
    for (&t, p) in s.time[from..].iter().zip(&tr[from..]) {
        let h = 0.5 - 0.5 * (std::f64::consts::TAU * (t - t0) / (3.0 - t0)).cos();
        let (c, sn) = ((w * t).cos(), (w * t).sin());
        sum += h;
        x = [x[0] + h * p[0] * c, x[1] - h * p[0] * sn];
        y = [y[0] + h * p[1] * c, y[1] - h * p[1] * sn];
    }
    let sim = whirl::analysis::modes::Orbit::of([2.0 * x[0] / sum, 2.0 * x[1] / sum], [2.0 * y[0] / sum, 2.0 * y[1] / sum]);
    println!("response {o:?}\nsimulated {sim:?}");
    assert!((sim.forward - o.forward).abs() <= 1e-3 * o.forward, "forward circle");
    assert!((sim.backward - o.backward).abs() <= 1e-3 * o.backward, "backward circle");
}

/// The amplitude of the Hann-windowed spectrum of the relative tilt `θx + iθy` over
/// `[t0, t1]` at `f` Hz (a circle of radius r whirling at f gives r).
fn spectrum_at(s: &whirl::analysis::simulate::Simulation, t0: f64, t1: f64, f: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f;
    let (mut sum, mut re, mut im) = (0.0, 0.0, 0.0);
    for (&t, p) in s.time.iter().zip(&s.interface_tilt[0].1).filter(|(t, _)| **t >= t0 && **t <= t1) {
        let h = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * (t - t0) / (t1 - t0)).cos();
        let (c, sn) = ((w * t).cos(), (w * t).sin());
        // (θx + iθy) e^{−iwt}
        re += h * (p[0] * c + p[1] * sn);
        im += h * (p[1] * c - p[0] * sn);
        sum += h;
    }
    re.hypot(im) / sum
}

/// The largest whirl in the first mode's band (15–25 Hz) away from the 1X (by 1.5 Hz, where the
/// window's leakage of the 1X is below 1e-3 of it), in `[t0, t0 + 5 s]`.
fn first_mode_whirl(s: &whirl::analysis::simulate::Simulation, rpm: f64, t0: f64) -> f64 {
    (0..=200).map(|k| 15.0 + 0.05 * k as f64).filter(|f| (f - rpm / 60.0).abs() > 1.5).map(|f| spectrum_at(s, t0, t0 + 5.0, f)).fold(0.0f64, f64::max)
}

/// That whirl at 5–10 s and at 25–30 s of a 30 s run from rest with the unbalance, and the 1X
/// at 25–30 s.
fn whirl_in_time(sys: &whirl::assembly::System, rpm: f64) -> (f64, f64, f64) {
    let set =
        whirl::analysis::simulate::SimulationSettings { unbalance: UNBALANCE.to_vec(), ..whirl::analysis::simulate::SimulationSettings::new(rpm, 30.0, 1e-4) };
    let s = whirl::analysis::simulate::simulate(sys, &set).unwrap();
    (first_mode_whirl(&s, rpm, 5.0), first_mode_whirl(&s, rpm, 25.0), spectrum_at(&s, 25.0, 30.0, rpm / 60.0))
}

/// The shipped run-up rotor with its Coulomb fit: the joint slips in the unbalance response at
/// every speed (a Coulomb joint has no stuck state to respond with), the response is harmonic
/// balance's, and the rotor is unstable where, with the joint its tangent averaged over the
/// response's period, a mode's damping is negative. Independently, runs in time from rest with
/// the unbalance: 30 rpm below the threshold found the first mode's whirl the start rang up
/// decays to nothing; 30 rpm above, it grows to a whirl as large as the 1X, and at 1600 rpm too;
/// at 1000 rpm there is none. The slip reported is harmonic balance's at that speed.
#[test]
fn a_coulomb_fits_threshold_is_where_a_whirl_grows_in_time() {
    let text = std::fs::read_to_string(common::root().join("examples/friction/runup_through_fit.toml")).unwrap();
    let sys = whirl::assembly::System::new(&common::parse(&text)).unwrap();
    let set = ThresholdSettings { step: 200.0, ..ThresholdSettings::new(200.0, 4000.0) };
    let t = whirl::analysis::disturbance::versus_unbalance(&sys, &set, &UNBALANCE).unwrap();
    assert!(t.slipping.iter().all(|&s| s), "a Coulomb joint slips in every response");
    let at = t.threshold_rpm.expect("a threshold above the critical");
    println!("threshold {at:.2} rpm at slip {:?}", t.slip_amplitude_at_threshold);
    assert!((1300.0..1600.0).contains(&at), "{at}");
    let hb = whirl::analysis::harmonic_balance::harmonic_balance(
        &sys,
        &whirl::analysis::harmonic_balance::HarmonicSettings {
            unbalance: UNBALANCE.to_vec(),
            ..whirl::analysis::harmonic_balance::HarmonicSettings::new(at, whirl::analysis::disturbance::RESPONSE_HARMONICS)
        },
    )
    .unwrap();
    let r = &hb.joints[0].relative[1];
    common::assert_rel(t.slip_amplitude_at_threshold.unwrap(), whirl::analysis::modes::Orbit::of(r[2], r[3]).backward, 1e-12, "the slip reported");
    for (rpm, grows) in [(1000.0, false), (at - 30.0, false), (at + 30.0, true), (1600.0, true)] {
        let (early, late, one) = whirl_in_time(&sys, rpm);
        println!("{rpm:.1} rpm: the first mode's whirl {early:.3e} at 5–10 s, {late:.3e} at 25–30 s; 1X {one:.3e}");
        if grows {
            assert!(late > 0.3 * one && late >= 0.9 * early, "{rpm} rpm: a whirl grows ({early:.3e}, then {late:.3e}, against the 1X {one:.3e})");
        } else {
            // decaying, or already gone (below 1e-3 of the 1X: the window's leakage)
            assert!(late < 0.2 * early || late < 1e-3 * one, "{rpm} rpm: the whirl decays ({early:.3e}, then {late:.3e}; 1X {one:.3e})");
        }
    }
}

/// The same rotor with a stick–slip fit of small slip moment (a_s = 1e-6 rad) slips in the
/// response around the critical and is stable throughout: in time, at 2000 rpm, the whirl the
/// start rang up decays (halving in ten seconds).
#[test]
fn a_slipping_stick_slip_fit_is_stable_as_in_time() {
    let m = rotor(0.002);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let set = ThresholdSettings { step: 200.0, ..ThresholdSettings::new(200.0, 4000.0) };
    let t = whirl::analysis::disturbance::versus_unbalance(&sys, &set, &UNBALANCE).unwrap();
    assert!(t.slipping.iter().any(|&s| s) && t.slipping.iter().any(|&s| !s), "{:?}", t.slipping);
    assert!(t.threshold_rpm.is_none(), "{:?}", t.threshold_rpm);
    let set = whirl::analysis::simulate::SimulationSettings {
        unbalance: UNBALANCE.to_vec(),
        ..whirl::analysis::simulate::SimulationSettings::new(2000.0, 30.0, 1e-4)
    };
    let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
    let (early, late) = (first_mode_whirl(&s, 2000.0, 10.0), first_mode_whirl(&s, 2000.0, 25.0));
    println!("sub-synchronous whirl at 2000 rpm: {early:.3e} at 10–15 s, {late:.3e} at 25–30 s");
    assert!(late < 0.7 * early, "it decays");
}

/// A model without a friction joint has no amplitude to set: refused with what would be valid.
#[test]
fn what_it_refuses() {
    let sys = whirl::assembly::System::new(&common::load("examples/friswell_5_9_1.toml")).unwrap();
    let e = whirl::analysis::disturbance::versus_unbalance(&sys, &ThresholdSettings::new(200.0, 4000.0), &[Unbalance { station: 3, ..UNBALANCE[0] }])
        .unwrap_err()
        .to_string();
    assert!(e.contains("one amplitude-dependent (friction) interface"), "{e}");
}
