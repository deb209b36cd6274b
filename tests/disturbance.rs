//! The threshold as the rotor's own unbalance sets the friction's amplitude
//! (`whirl threshold --unbalance`, theory manual §4.9), on the shipped run-up rotor
//! (`examples/friction/runup_through_fit.toml`: a disk off centre on anisotropic bearings, so
//! that its synchronous orbit is an ellipse) with its fit a stick–slip joint of spring
//! 2000 N·m/rad.
mod common;

use whirl::analysis::response::{Unbalance, relative_tilt};
use whirl::analysis::threshold::{ThresholdSettings, instability, versus_amplitude};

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

/// With a slip moment small enough (a_s = 1e-6 rad) the rotor has a window of amplitudes at
/// which the describing function makes it unstable; the unbalance response's backward slip
/// enters it above the critical. The threshold found is where the rotor, linearized at the slip
/// the response puts across the joint, turns unstable: stable 0.2 rpm below, unstable at it
/// (each checked with the response and the stability margin computed here), and the rotor held
/// at that slip amplitude has its own threshold no higher (`threshold --amplitude`).
#[test]
fn the_threshold_is_where_the_responses_slip_destabilizes() {
    let m = rotor(0.002);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let set = ThresholdSettings { step: 200.0, ..ThresholdSettings::new(200.0, 4000.0) };
    let t = whirl::analysis::disturbance::versus_unbalance(&sys, &set, &UNBALANCE).unwrap();
    let at = t.threshold_rpm.expect("a threshold in the window");
    println!("threshold {at:.2} rpm at slip {:?}", t.slip_amplitude_at_threshold);
    let margin = |rpm: f64| {
        let a = relative_tilt(&sys, rpm, 1.0, &UNBALANCE, 2, 0).unwrap().backward;
        let mut opt = whirl::analysis::modes::ModalOptions::default();
        opt.assembly.amplitude = Some(a);
        (a, instability(&sys, rpm, opt).unwrap().0)
    };
    let (a, u) = margin(at);
    assert!(u > 0.0, "unstable at the threshold: {u}");
    common::assert_rel(a, t.slip_amplitude_at_threshold.unwrap(), 1e-12, "the slip reported");
    assert!(margin(at - 0.2).1 <= 0.0, "stable just below");
    // held at that slip amplitude, the rotor is unstable by the threshold speed too (its own
    // threshold at a fixed amplitude, searched beyond, is no higher)
    let fixed = versus_amplitude(&sys, &ThresholdSettings { step: 50.0, ..ThresholdSettings::new(200.0, at + 500.0) }, &[a]).unwrap();
    assert!(fixed[0].threshold_rpm.is_some_and(|r| r <= at + 0.1), "{fixed:?}");
    // a larger unbalance slips the joint past the window: stable throughout
    let big = [Unbalance { magnitude: 3e-3, ..UNBALANCE[0] }];
    assert!(whirl::analysis::disturbance::versus_unbalance(&sys, &set, &big).unwrap().threshold_rpm.is_none());
}

/// A Coulomb joint has no stuck linearization for the response, and a model without a friction
/// joint has no amplitude to set: both refused with what would be valid.
#[test]
fn what_it_refuses() {
    let text = std::fs::read_to_string(common::root().join("examples/friction/runup_through_fit.toml")).unwrap();
    let sys = whirl::assembly::System::new(&common::parse(&text)).unwrap();
    let e = whirl::analysis::disturbance::versus_unbalance(&sys, &ThresholdSettings::new(200.0, 4000.0), &UNBALANCE).unwrap_err().to_string();
    assert!(e.contains("no stuck linearization") && e.contains("stick-slip or micro-slip"), "{e}");
    let sys = whirl::assembly::System::new(&common::load("examples/friswell_5_9_1.toml")).unwrap();
    let e = whirl::analysis::disturbance::versus_unbalance(&sys, &ThresholdSettings::new(200.0, 4000.0), &[Unbalance { station: 3, ..UNBALANCE[0] }])
        .unwrap_err()
        .to_string();
    assert!(e.contains("one amplitude-dependent (friction) interface"), "{e}");
}
