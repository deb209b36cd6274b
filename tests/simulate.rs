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

/// The times of the upward zero crossings of `x` (linear interpolation between samples).
fn upward_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len()).filter(|&k| x[k - 1] < 0.0 && x[k] >= 0.0).map(|k| t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k])).collect()
}

/// A free decay from the Jeffcott rotor's translational mode shape (the disk displaced in x)
/// decays at that mode's eigenvalue `λ = −ζω_n + iω_n√(1 − ζ²)`, `ω_n² = k/M`, `ζ = c/(2Mω_n)`:
/// the frequency of the zero crossings within 1e-3 and the decay rate of the peaks within 1e-2,
/// by both methods (the exact one and generalized-α with its default step control).
#[test]
fn a_free_decay_decays_at_the_modes_eigenvalue_by_both_methods() {
    let k = 192.0 * ei() / L.powi(3);
    let wn = (k / M).sqrt();
    let zeta = C / (2.0 * M * wn);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let sys = whirl::assembly::System::new(&rotor()).unwrap();
    let period = 2.0 * PI / wd;
    for method in [whirl::analysis::simulate::Method::Exact, whirl::analysis::simulate::Method::GeneralizedAlpha] {
        let set = whirl::analysis::simulate::SimulationSettings {
            initial: vec![whirl::analysis::simulate::Initial { station: 2, dof: 0, value: 1e-4, velocity: false }],
            tolerance: Some(1e-6),
            method,
            ..whirl::analysis::simulate::SimulationSettings::new(3000.0, 8.0 * period, period / 100.0)
        };
        let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
        assert_eq!(s.method, method);
        let x = &s.probes[0].x;
        let up = upward_crossings(&s.time, x);
        let f = (up.len() - 1) as f64 / (up[up.len() - 1] - up[0]);
        common::assert_rel(2.0 * PI * f, wd, 1e-3, &format!("{method:?}: damped frequency"));
        // the peaks: the largest |x| between successive crossings, their log against time
        let peaks: Vec<(f64, f64)> = up
            .windows(2)
            .map(|w| {
                let (a, b) = (s.time.partition_point(|&t| t < w[0]), s.time.partition_point(|&t| t < w[1]));
                let k = (a..b).max_by(|&i, &j| x[i].total_cmp(&x[j])).unwrap();
                (s.time[k], x[k].ln())
            })
            .collect();
        let rate = -(peaks[peaks.len() - 1].1 - peaks[0].1) / (peaks[peaks.len() - 1].0 - peaks[0].0);
        common::assert_rel(rate, zeta * wn, 1e-2, &format!("{method:?}: decay rate"));
    }
}

/// The steady unbalance response in time equals `whirl response` at the same speed within 1 %,
/// by both methods, on the seed's single-disk rotor (linear: Table 1's viscous interface) at
/// 2000 rpm: the largest x and y over the last tenth of 4 s (the transient has decayed) against
/// the response's amplitudes at the disk's fit station.
#[test]
fn the_steady_unbalance_response_in_time_equals_the_frequency_response() {
    let path = common::root().join("examples/jafri/single_disk_loose.toml");
    let model = whirl::io::model_file::load(&path).unwrap();
    let sys = whirl::assembly::System::new(&model).unwrap();
    let u = whirl::analysis::simulate::Unbalance { station: 15, magnitude: 1e-4, phase: 0.3 };
    let rpm = 2000.0;
    let r = whirl::analysis::response::response(&sys, &[u], &[rpm], &[6], None).unwrap();
    let (ax, ay) = (r.probes[0].x_amplitude[0], r.probes[0].y_amplitude[0]);
    for method in [whirl::analysis::simulate::Method::Exact, whirl::analysis::simulate::Method::GeneralizedAlpha] {
        let set = whirl::analysis::simulate::SimulationSettings {
            unbalance: vec![u],
            probes: vec![6],
            tolerance: Some(1e-6),
            method,
            ..whirl::analysis::simulate::SimulationSettings::new(rpm, 4.0, 1e-4)
        };
        let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
        let from = 9 * s.time.len() / 10;
        let peak = |v: &[f64]| v[from..].iter().fold(0.0f64, |a, &x| a.max(x.abs()));
        common::assert_rel(peak(&s.probes[0].x), ax, 1e-2, &format!("{method:?}: x amplitude"));
        common::assert_rel(peak(&s.probes[0].y), ay, 1e-2, &format!("{method:?}: y amplitude"));
    }
}

/// The seed's single-disk rotor with its fit as a Coulomb joint (slip moment from the fit,
/// `examples/friction/seed_single_disk_fit.toml`), at 6000 rpm with an unbalance on the disk:
/// the step control on the resolved band (default, modes below 500 Hz) against the same run
/// measuring its error on every mode (band above the model's highest mode), and against a run
/// with a 4× smaller dt and a 100× tighter tolerance: the disk's fit-station response over the
/// last half of 0.05 s within 0.5 % of its amplitude. The resolved band takes far fewer steps.
#[test]
fn the_step_control_on_the_resolved_band_converges_to_the_whole_model() {
    let path = common::root().join("examples/friction/seed_single_disk_fit.toml");
    let sys = whirl::assembly::System::new(&whirl::io::model_file::load(&path).unwrap()).unwrap();
    let run = |band: Option<f64>, dt: f64, tol: f64| {
        let set = whirl::analysis::simulate::SimulationSettings {
            unbalance: vec![whirl::analysis::simulate::Unbalance { station: 15, magnitude: 7.06e-4, phase: 0.0 }],
            tolerance: Some(tol),
            band_hz: band,
            ..whirl::analysis::simulate::SimulationSettings::new(6000.0, 0.05, dt)
        };
        whirl::analysis::simulate::simulate(&sys, &set).unwrap()
    };
    let banded = run(None, 1e-4, 1e-6);
    assert_eq!(banded.method, whirl::analysis::simulate::Method::GeneralizedAlpha);
    let band = banded.resolved_band.as_ref().expect("a resolved band");
    assert!(band.cutoff_hz == 500.0 && band.modes < band.of, "{band:?}");
    let whole = run(Some(1e7), 1e-4, 1e-6);
    assert!(whole.resolved_band.is_none(), "every mode below 10 MHz: the whole estimate counts");
    let fine = run(None, 2.5e-5, 1e-8);
    let x = |s: &whirl::analysis::simulate::Simulation| s.probes[0].x.clone();
    let (xb, xw, xf) = (x(&banded), x(&whole), x(&fine));
    assert_eq!(xb.len(), xw.len());
    let h = xb.len() / 2;
    let amp = xw[h..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let diff = |a: &[f64], b: &[f64]| a[h..].iter().zip(&b[h..]).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max) / amp;
    println!("steps: banded {} whole {} fine {}", banded.steps, whole.steps, fine.steps);
    assert!(diff(&xb, &xw) < 5e-3, "banded vs whole model: {}", diff(&xb, &xw));
    // the fine run samples every 2.5e-5 s: compare at the banded run's sample times
    let xf4: Vec<f64> = xf.iter().step_by(4).copied().collect();
    assert_eq!(xf4.len(), xb.len());
    assert!(diff(&xb, &xf4) < 5e-3, "banded vs fine: {}", diff(&xb, &xf4));
    assert!(banded.steps * 5 < whole.steps, "the resolved band takes fewer steps: {} vs {}", banded.steps, whole.steps);
}

/// Friswell et al. (2010) Example 5.9.1 at 4000 rpm from rest with an unbalance on its first
/// disk (undamped: the transient never decays): the exact method against generalized-α with a
/// step 20× smaller than the sample interval and a tight tolerance, over 0.2 s, within 1e-3 of
/// the amplitude — two independent computations of one response.
#[test]
fn the_exact_method_agrees_with_a_fine_generalized_alpha_run() {
    let path = common::root().join("examples/friswell_5_9_1.toml");
    let sys = whirl::assembly::System::new(&whirl::io::model_file::load(&path).unwrap()).unwrap();
    let base = whirl::analysis::simulate::SimulationSettings {
        unbalance: vec![whirl::analysis::simulate::Unbalance { station: 3, magnitude: 1e-4, phase: 0.0 }],
        ..whirl::analysis::simulate::SimulationSettings::new(4000.0, 0.2, 1e-4)
    };
    let exact = whirl::analysis::simulate::simulate(&sys, &base).unwrap();
    assert_eq!(exact.method, whirl::analysis::simulate::Method::Exact);
    let set = whirl::analysis::simulate::SimulationSettings {
        method: whirl::analysis::simulate::Method::GeneralizedAlpha,
        rho_inf: 1.0,
        tolerance: Some(1e-9),
        band_hz: Some(1e7),
        ..base.clone()
    };
    let stepped = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
    for k in 0..2 {
        let (a, b) = (&exact.probes[k].x, &stepped.probes[k].x);
        let amp = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d = a.iter().zip(b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        assert!(d < 1e-3 * amp, "station {}: {d:e} of {amp:e}", exact.probes[k].station);
    }
}

/// The hysteretic laws have no law in time: a simulation of a model with a hysteretic interface
/// or a shaft loss factor is refused, naming it, rather than run without them.
#[test]
fn hysteretic_damping_is_refused_in_time_by_name() {
    let set = whirl::analysis::simulate::SimulationSettings::new(1000.0, 0.01, 1e-4);
    let m = jeffcott(IT, 0.0, "[[interface]]\nname = \"fit\"\nstations = [2, 0]\nmodel = \"hysteretic\"\nhysteretic_damping = 10.0\n");
    let e = whirl::analysis::simulate::simulate(&whirl::assembly::System::new(&m).unwrap(), &set).unwrap_err().to_string();
    assert!(e.contains("'fit'") && e.contains("no law in time"), "{e}");
    let mut m = rotor();
    m.shafts[0].loss_factor = 0.01;
    let e = whirl::analysis::simulate::simulate(&whirl::assembly::System::new(&m).unwrap(), &set).unwrap_err().to_string();
    assert!(e.contains("loss_factor") && e.contains("no law in time"), "{e}");
}

/// A fit loosening in time (the dissertation's heat-gun test): the rotor of
/// `examples/friction/runup_through_fit.toml` below its critical at 1000 rpm, its disk held by a
/// stick–slip joint (k_j = 2000 N·m/rad) whose slip moment comes from a shaft-in-hub fit whose hub
/// is heated so that M_s falls nearly linearly to zero by t_loss = 2 s. While M_s stays above
/// the moment the stuck joint carries, k_j a (a from the same run unheated), the joint stays
/// stuck and the run is the unheated one (to 1e-4 of a); the relative tilt first departs from it
/// within a cycle and a half after M_s has fallen to k_j a, at t* (from the fit at that
/// temperature) — at the next passage of the orbit's major axis, where the joint carries most.
#[test]
fn a_heated_fit_starts_to_slip_when_its_slip_moment_falls_to_the_moment_it_carries() {
    let dir = common::Scratch::new("heat");
    // the hub's free growth α ΔT b reaches the interference δ after t_loss
    let (b, c, e, delta, alpha, mu, l, t_loss) = (0.0125, 0.05, 2.0e11, 6e-8, 1.2e-5, 0.2, 0.02, 2.0);
    let rate = delta / (alpha * b) / t_loss;
    std::fs::write(
        dir.join("hub.toml"),
        format!(
            "units = \"si\"\nplane = \"stress\"\n[[ring]]\nname = \"shaft\"\ninner_radius = 0.0\nouter_radius = {b:e}\ne = {e:e}\nnu = 0.3\ndensity = 7800.0\nyield = 3.5e8\n[[ring]]\nname = \"hub\"\ninner_radius = {b:e}\nouter_radius = {c:e}\ne = {e:e}\nnu = 0.3\ndensity = 7800.0\nyield = 3.5e8\nthermal_expansion = {alpha:e}\n[[interface]]\ninterference = {delta:e}\nfriction = {mu}\ncontact_length = {l}\n"
        ),
    )
    .unwrap();
    // M_s(t) from the fit at 1000 rpm with the hub ΔT(t) = rate t warmer (the fit module's own
    // solve; the slip moment's closed form is checked in slip_moment::tests)
    let (fit, _, _) = whirl::io::fit_file::load_fit(&dir.join("hub.toml")).unwrap();
    let w = whirl::units::rpm_to_rad(1000.0);
    let ms_at = |t: f64| {
        let mut f = fit.clone();
        f.rings[1].temperature_rise += rate * t;
        whirl::fit::friction_moment_capacity(mu, f.state(w).pressure[0], l, b)
    };
    let ms0 = ms_at(0.0);
    let kj = 2000.0;
    let base = std::fs::read_to_string(common::root().join("examples/friction/runup_through_fit.toml")).unwrap();
    let joint = |rate: f64| format!("model = \"stick-slip\"\nmoment_stiffness = {kj:e}\nfit = \"hub.toml\"\nheating_ring = 2\nheating_rate = {rate:e}\n");
    let run = |rate: f64| {
        let text = base.replace("model = \"coulomb\"\nfriction_moment = 0.2        # M_s, N·m\n", &joint(rate));
        assert_ne!(text, base);
        let path = dir.join(format!("rotor-{rate}.toml"));
        std::fs::write(&path, text).unwrap();
        let m = whirl::io::model_file::load(&path).unwrap();
        let sys = whirl::assembly::System::new(&m).unwrap();
        let set = whirl::analysis::simulate::SimulationSettings {
            tolerance: Some(1e-6),
            unbalance: vec![whirl::analysis::simulate::Unbalance { station: 2, magnitude: 2e-4, phase: 0.0 }],
            ..whirl::analysis::simulate::SimulationSettings::new(1000.0, 2.0, 1e-4)
        };
        whirl::analysis::simulate::simulate(&sys, &set).unwrap()
    };
    let (cold, warm) = (run(0.0), run(rate));
    let tilt = |s: &whirl::analysis::simulate::Simulation| -> Vec<f64> { s.interface_tilt[0].1.iter().map(|t| t[0].hypot(t[1])).collect() };
    let (tc, tw) = (tilt(&cold), tilt(&warm));
    // the stuck joint's steady tilt over the last half second of the cold run
    let n = tc.len();
    let a = tc[3 * n / 4..].iter().fold(0.0f64, |m, &v| m.max(v));
    let mc = kj * a;
    assert!(mc < 0.5 * ms0, "the cold fit holds with a margin: carries {mc} of {ms0} N·m");
    // M_s(t) falls monotonically: bisection for M_s(t*) = the carried moment
    let (mut lo, mut hi) = (0.0, t_loss);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ms_at(mid) > mc { lo = mid } else { hi = mid }
    }
    let t_star = 0.5 * (lo + hi);
    // the first sample after the start-up (0.5 s) where the warm run departs by 1e-4 of a
    let dt = cold.sample_interval;
    let first = (n / 4..n).find(|&i| (tw[i] - tc[i]).abs() > 1e-4 * a).map(|i| i as f64 * dt);
    let period = 60.0 / 1000.0;
    let t1 = first.expect("the heated joint slips before the fit is lost");
    println!("M_s0 = {ms0:.4} N·m, carried {mc:.4} N·m, t* = {t_star:.3} s, departs at {t1:.3} s");
    assert!(t1 >= t_star - 0.01 && t1 <= t_star + 1.5 * period, "departs at {t1} s, M_s reaches the carried moment at {t_star} s");
}
