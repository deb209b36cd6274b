//! `whirl runup` on run-ups with known answers: a synthetic run-up (a keyphasor, the Jeffcott
//! rotor's steady unbalance response at the instantaneous speed, a sub-synchronous whirl
//! switched on and off at known times, noise), and run-ups that whirl's own `simulate`
//! integrates — a damped linear rotor through its critical against `whirl response`, a slipping
//! fit's friction whirl against `whirl limit-cycle`, and oil whip against `whirl threshold`.
mod common;

use std::f64::consts::{PI, TAU};

use whirl::analysis::runup::{Direction, RunUp, RunUpSettings, runup};
use whirl::analysis::simulate::{SimulationSettings, Unbalance, simulate};
use whirl::assembly::System;
use whirl::io::test_data::{Traces, from_simulation};
use whirl::units::UnitSystem;

/// The Jeffcott rotor's natural frequency (rad/s), damping ratio and unbalance eccentricity.
const WN: f64 = 2.0 * PI * 50.0;
const ZETA: f64 = 0.05;
const E: f64 = 0.5;

/// The steady synchronous response `e r²/(1 − r² + 2iζr)` at `w` rad/s as (amplitude, phase
/// lag in degrees 0–360).
fn jeffcott(w: f64) -> (f64, f64) {
    let r = w / WN;
    let (re, im) = (1.0 - r * r, 2.0 * ZETA * r);
    (E * r * r / re.hypot(im), im.atan2(re).to_degrees().rem_euclid(360.0))
}

/// A run-up from 1000 to 6000 rpm in 20 s sampled at 10 kHz: a keyphasor pulse (1 rad wide,
/// edges 0.1 rad wide, about two samples at the top speed) where the shaft angle passes 2πk, probes x and y 90° apart carrying the
/// forward 1X response, and from 12 to 17 s a circular whirl of 0.3 at 42 Hz turning `whirl`
/// (+1 forward, −1 backward), rising and falling over 0.5 s (half-way at 12 and 17 s); plus Gaussian noise of 0.005.
fn synthetic(whirl: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (w0, alpha, fs) = (1000.0 * TAU / 60.0, 5000.0 * TAU / 60.0 / 20.0, 10_000.0);
    let mut gauss = common::gaussian(0x51f1_5eed);
    let (mut t, mut kp, mut x, mut y) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..(20.0 * fs) as usize {
        let ti = i as f64 / fs;
        let th = w0 * ti + 0.5 * alpha * ti * ti;
        // the angle since the last event, in (−π, π]
        let ph = (th + PI).rem_euclid(TAU) - PI;
        kp.push(0.25 * (1.0 + (ph / 0.1).tanh()) * (1.0 - ((ph - 1.0) / 0.1).tanh()));
        let (a, lag) = jeffcott(w0 + alpha * ti);
        let ramp = |s: f64| {
            if s <= -0.25 {
                0.0
            } else if s >= 0.25 {
                1.0
            } else {
                0.5 + 0.5 * (PI * s / 0.5).sin()
            }
        };
        let b = 0.3 * ramp(ti - 12.0) * ramp(17.0 - ti);
        let ws = TAU * 42.0 * ti;
        t.push(ti);
        x.push(a * (th - lag.to_radians()).cos() + b * ws.cos() + 0.005 * gauss());
        y.push(a * (th - lag.to_radians() - 0.5 * PI).cos() + b * (whirl * ws).sin() + 0.005 * gauss());
    }
    (t, kp, x, y)
}

fn read(t: &[f64], kp: &[f64], probes: &[(&str, &[f64])]) -> RunUp {
    runup(("kp", kp), probes, t[0], t[1] - t[0], &RunUpSettings::default()).unwrap()
}

/// The keyphasor gives the speed, the 1X fit the analytic response (1 % of its peak e/2ζ and
/// 1°, also while the whirl runs beside it), the waterfall the whirl's start and stop within
/// half a segment (the time a segment needs to see it), its frequency to 0.05 Hz and its
/// direction.
#[test]
fn a_synthetic_run_up_gives_its_speed_response_and_whirl() {
    let (t, kp, x, y) = synthetic(1.0);
    let r = read(&t, &kp, &[("x", &x), ("y", &y)]);
    // (1000 · 20 + 5000 · 20 / 2) / 60 revolutions; the events where θ = 2πk, k ≥ 1
    let turns = (70_000.0f64 / 60.0).floor() as usize;
    assert_eq!(r.events, turns, "one event a revolution");
    let (w0, alpha) = (1000.0 * TAU / 60.0, 250.0 * TAU / 60.0);
    let rpm_at_turn = |k: usize| 60.0 / TAU * (w0 * w0 + 2.0 * alpha * TAU * k as f64).sqrt();
    common::assert_rel(r.speed_range_rpm[0], rpm_at_turn(1), 1e-4, "speed at the first event");
    common::assert_rel(r.speed_range_rpm[1], rpm_at_turn(turns), 1e-4, "speed at the last event");
    let sy = &r.synchronous;
    assert!(sy.speed_rpm.len() > 250, "{} points", sy.speed_rpm.len());
    let peak = E / (2.0 * ZETA);
    for (i, &rpm) in sy.speed_rpm.iter().enumerate() {
        // the speed the keyphasor gives at the point's mean time
        common::assert_rel(rpm, 1000.0 + 250.0 * sy.time_s[i], 1e-4, "speed");
        let (a, lag) = jeffcott(rpm * TAU / 60.0);
        for (p, extra) in [(0, 0.0), (1, 90.0)] {
            let got = sy.amplitude[p][i];
            assert!((got - a).abs() < 1e-2 * peak, "{} at {rpm:.0} rpm: {got} against {a}", r.probes[p]);
            let d = (sy.phase_lag_deg[p][i] - lag - extra + 540.0).rem_euclid(360.0) - 180.0;
            assert!(d.abs() < 1.0, "{} at {rpm:.0} rpm: lag {} against {}", r.probes[p], sy.phase_lag_deg[p][i], lag + extra);
        }
    }
    assert_eq!(r.whirl.len(), 1, "{:#?}", r.whirl);
    let w = &r.whirl[0];
    let half = 0.5 * r.subsynchronous.segment_s;
    assert!((w.start_s - 12.0).abs() <= half && (w.stop_s - 17.0).abs() <= half, "{} to {} s, half a segment {half} s", w.start_s, w.stop_s);
    assert!((w.start_rpm - (1000.0 + 250.0 * w.start_s)).abs() < 10.0, "the start's speed {}", w.start_rpm);
    assert!(!w.from_record_start && !w.to_record_end);
    assert!((w.frequency_hz - 42.0).abs() < 0.05, "{} Hz", w.frequency_hz);
    assert!((w.peak_amplitude - 0.3).abs() < 0.05, "{} (the Hann window's scalloping loss is at most 15 %)", w.peak_amplitude);
    assert_eq!(w.direction, Some(Direction::Forward));
}

/// The same whirl turning backward reads backward; with one probe there is no direction.
#[test]
fn a_backward_whirl_and_a_single_probe() {
    let (t, kp, x, y) = synthetic(-1.0);
    let r = read(&t, &kp, &[("x", &x), ("y", &y)]);
    assert_eq!(r.whirl.len(), 1, "{:#?}", r.whirl);
    assert_eq!(r.whirl[0].direction, Some(Direction::Backward));
    let one = read(&t, &kp, &[("x", &x)]);
    assert_eq!(one.whirl.len(), 1);
    assert_eq!(one.whirl[0].direction, None);
    assert!((one.whirl[0].frequency_hz - 42.0).abs() < 0.05);
}

/// A run of `model` from `a` to `b` rpm over `secs` s with `unbalance` (station, kg·m), read
/// from the test data `whirl simulate --csv` writes (µm).
fn simulated(model: &str, a: f64, b: f64, secs: f64, unbalance: (usize, f64)) -> (whirl::Model, Traces, RunUp) {
    let m = common::load(model);
    let sys = System::new(&m).unwrap();
    let set = SimulationSettings {
        end_rpm: Some(b),
        unbalance: vec![Unbalance { station: unbalance.0, magnitude: unbalance.1, phase: 0.0 }],
        probes: vec![unbalance.0],
        ..SimulationSettings::new(a, secs, 1e-4)
    };
    let s = simulate(&sys, &set).unwrap();
    let traces = from_simulation(&s, UnitSystem::Si);
    let (st, dt) = (unbalance.0, traces.x[1] - traces.x[0]);
    let (x, y) = (traces.signal(&format!("x{st}")).unwrap(), traces.signal(&format!("y{st}")).unwrap());
    let r = runup(("keyphasor", traces.signal("keyphasor").unwrap()), &[("x", x), ("y", y)], traces.x[0], dt, &RunUpSettings::default()).unwrap();
    (m, traces, r)
}

/// Friswell's Ex. 5.9.5 rotor (damped bearings) run up slowly from 200 to 4000 rpm through its
/// first critical (838 rpm): once the critical's transient has died away (above 1500 rpm) the 1X
/// amplitude and phase lag equal the steady unbalance response of `whirl response` at the same
/// speeds to 1 % and 1°.
#[test]
fn a_simulated_run_up_has_the_steady_unbalance_response() {
    let (m, _, r) = simulated("examples/friswell_5_9_5.toml", 200.0, 4000.0, 20.0, (3, 1e-4));
    let sy = &r.synchronous;
    let speeds: Vec<f64> = sy.speed_rpm.iter().copied().filter(|&s| s > 1500.0).collect();
    assert!(speeds.len() > 100);
    let sys = System::new(&m).unwrap();
    let u = [whirl::analysis::response::Unbalance { station: 3, magnitude: 1e-4, phase: 0.0 }];
    let resp = whirl::analysis::response::response(&sys, &u, &speeds, &[3], None).unwrap();
    let p = &resp.probes[0];
    let first = sy.speed_rpm.len() - speeds.len();
    for (k, rpm) in speeds.iter().enumerate() {
        for (axis, amp, phase) in [(0, p.x_amplitude[k], p.x_phase_deg[k]), (1, p.y_amplitude[k], p.y_phase_deg[k])] {
            // the response's phase leads the unbalance; the run-up's lags the keyphasor (µm here)
            let (got, lag) = (sy.amplitude[axis][first + k] * 1e-6, sy.phase_lag_deg[axis][first + k]);
            common::assert_rel(got, amp, 1e-2, &format!("1X amplitude of {} at {rpm:.0} rpm", r.probes[axis]));
            let d = (lag + phase + 540.0).rem_euclid(360.0) - 180.0;
            assert!(d.abs() < 1.0, "{} at {rpm:.0} rpm: lag {lag} against the response's phase {phase}", r.probes[axis]);
        }
    }
    // past the critical the rotor rings at its first forward mode for a while; that transient
    // dies away and is all the sub-synchronous motion there is
    for w in &r.whirl {
        let f = common::modes_at(&m, w.start_rpm).modes.iter().filter(|m| m.frequency_hz > 5.0).map(|m| m.frequency_hz).fold(f64::NAN, f64::min);
        assert!(w.growth_per_s < 0.0 && w.stop_s - w.start_s < 1.0, "{w:#?}");
        common::assert_rel(w.frequency_hz, f, 1e-2, "the transient's frequency against the first mode's");
    }
}

/// The slipping fit of `examples/friction/runup_through_fit.toml` run up from 500 to 4000 rpm:
/// past the critical a forward whirl grows and stays to the run's end, at the frequency of the
/// limit cycle `whirl limit-cycle` finds by the describing function (1 %).
#[test]
fn a_simulated_friction_whirl_has_the_limit_cycles_frequency() {
    let (m, _, r) = simulated("examples/friction/runup_through_fit.toml", 500.0, 4000.0, 6.0, (2, 2e-4));
    let w = r.whirl.last().expect("a friction whirl");
    assert!(w.to_record_end && w.direction == Some(Direction::Forward) && w.start_rpm > 1270.0, "{w:#?}");
    let sys = System::new(&m).unwrap();
    let sub = &r.subsynchronous;
    for rpm in [2500.0, 3000.0, 3500.0] {
        let set = whirl::analysis::limit_cycle::LimitCycleSettings { a_range: (1e-6, 1e-1), ..whirl::analysis::limit_cycle::LimitCycleSettings::new(rpm) };
        let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &set).unwrap().limit_cycle.expect("a limit cycle");
        let k = (0..sub.speed_rpm.len()).min_by(|&a, &b| (sub.speed_rpm[a] - rpm).abs().total_cmp(&(sub.speed_rpm[b] - rpm).abs())).unwrap();
        let f = sub.frequency_hz[k].expect("the whirl in the line");
        common::assert_rel(f, lc.frequency_hz, 1e-2, &format!("the whirl's frequency at {:.0} rpm against the limit cycle's at {rpm}", sub.speed_rpm[k]));
    }
}

/// The rigid rotor on two short journal bearings run up from 9000 to 13 000 rpm in 4 s: the
/// start's transient dies away, and the oil whip that `whirl threshold` puts at 11 472 rpm grows
/// out of the run only above that speed (its start lags by the time it takes to grow out of the
/// spectrum's floor), at the unstable mode's frequency at its start (2 %), forward.
#[test]
fn a_simulated_oil_whip_starts_above_the_threshold_at_the_unstable_modes_frequency() {
    let (m, _, r) = simulated("examples/bearings/rigid_rotor_short_bearings.toml", 9000.0, 13_000.0, 4.0, (2, 1e-5));
    let sys = System::new(&m).unwrap();
    let th = whirl::analysis::threshold::threshold(&sys, &whirl::analysis::threshold::ThresholdSettings::new(5000.0, 20_000.0)).unwrap();
    let at = th.threshold_rpm.expect("a threshold");
    let w = r.whirl.last().expect("the oil whip");
    assert!(w.growth_per_s > 0.0 && w.to_record_end && w.direction == Some(Direction::Forward), "{w:#?}");
    assert!(w.start_rpm > at && w.start_rpm < at + 1000.0, "the whip starts at {} rpm, the threshold is {at}", w.start_rpm);
    let unstable = common::modes_at(&m, w.start_rpm).modes.iter().filter(|m| m.damping_ratio < 0.0).map(|m| m.frequency_hz).fold(f64::NAN, f64::min);
    let first = r.subsynchronous.speed_rpm.iter().position(|&s| s >= w.start_rpm).unwrap();
    common::assert_rel(r.subsynchronous.frequency_hz[first].unwrap(), unstable, 2e-2, "the whip's frequency at its start against the unstable mode's");
}

/// From the command line: `whirl simulate --csv` writes the run as test data that `whirl runup`
/// reads (JSON, plot), and bad arguments are refused by name.
#[test]
fn simulate_csv_to_runup_on_the_command_line() {
    let dir = common::Scratch::new("runup");
    let csv = dir.join("run.csv");
    let o = common::whirl(&[
        "simulate",
        "examples/friction/runup_through_fit.toml",
        "--run-up",
        "500:4000",
        "--duration",
        "6",
        "--unbalance",
        "2:2e-4:0",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let svg = dir.join("run.svg");
    let o = common::whirl(&["runup", csv.to_str().unwrap(), "--keyphasor", "keyphasor", "--probes", "x2,y2", "--json", "--svg", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j = common::json(&o);
    let w = &j["whirl"];
    let last = &w[w.as_array().unwrap().len() - 1];
    assert_eq!(last["direction"], "forward");
    assert!(last["to_record_end"].as_bool().unwrap());
    assert_eq!(j["synchronous"]["amplitude"].as_array().unwrap().len(), 2);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("waterfall of x2"));
    let o = common::whirl(&["runup", csv.to_str().unwrap(), "--keyphasor", "keyphasor", "--probes", "x2,z9"]);
    assert!(!o.status.success() && common::stderr(&o).contains("--probes") && common::stderr(&o).contains("x2, y2"), "{}", common::stderr(&o));
    let o = common::whirl(&["runup", csv.to_str().unwrap(), "--keyphasor", "speed", "--probes", "x2"]);
    assert!(!o.status.success() && common::stderr(&o).contains("events"), "{}", common::stderr(&o));
}
