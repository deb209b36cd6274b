//! Friction as friction: the Coulomb interface's steady whirl against the closed form.
//!
//! A disk tilting on a massless clamped–clamped shaft (tilt stiffness 16EI/L, transverse inertia
//! It, tilt natural frequency ω_n = √(16EI/(L It))), external moment damping c_e, and a
//! Coulomb interface of slip moment M_s between the disk and ground. For a circular forward
//! whirl of amplitude a at ω_n the interface acts as a rotating damping M_s/(a(ω − ω_n))
//! (its describing function, exact for a circle), and the rotor whirls steadily where that
//! equals the Jeffcott threshold's rotating damping c_e ω_n/(ω − ω_n): at
//! `a* = M_s / (c_e ω_n)`, the same at every speed above ω_n (the amplitude grows below a* and
//! decays above it). Below ω_n the interface only damps: no limit cycle.
mod common;
use std::f64::consts::PI;

use common::jeffcott::{ID as IT, jeffcott, tilt_stiffness};

/// A forward circular whirl of the disk's tilt, radius `a` (rad) at `w` (rad/s): θx = a, θ̇y = a w.
fn circular_whirl(a: f64, w: f64) -> Vec<whirl::analysis::simulate::Initial> {
    vec![
        whirl::analysis::simulate::Initial { station: 2, dof: 2, value: a, velocity: false },
        whirl::analysis::simulate::Initial { station: 2, dof: 3, value: a * w, velocity: true },
    ]
}

fn model(ms: f64, ce: f64) -> whirl::Model {
    jeffcott(
        IT,
        0.0,
        &format!(
            r#"
[[interface]]
name = "fit"
stations = [2, 0]
model = "coulomb"
friction_moment = {ms:e}
[[connection]]
name = "external"
stations = [2, 0]
c = {{ axax = {ce:e}, ayay = {ce:e}, xx = 50.0, yy = 50.0 }}
"#
        ),
    )
}

#[test]
fn coulomb_interface_whirls_steadily_at_ms_over_ce_omega_n() {
    let (ms, ce) = (2.0, 3.0);
    let kt = tilt_stiffness();
    let wn = (kt / IT).sqrt();
    let want = ms / (ce * wn);
    let m = model(ms, ce);
    let sys = whirl::assembly::System::new(&m).unwrap();
    for factor in [1.5, 2.5, 4.0] {
        let rpm = whirl::units::rad_to_rpm(factor * wn);
        let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &whirl::analysis::limit_cycle::LimitCycleSettings::new(rpm)).unwrap();
        let c = lc.limit_cycle.unwrap_or_else(|| panic!("a limit cycle at {factor} ω_n: {:?}", lc.notes));
        common::assert_rel(c.interfaces[0].tilt_amplitude, want, 1e-6, &format!("a* at {factor} ω_n"));
        common::assert_rel(c.frequency_hz * 2.0 * PI, wn, 1e-6, "whirl at ω_n");
        assert_eq!(c.whirl, whirl::analysis::modes::Whirl::Forward);
    }
    // below the critical speed the interface only damps
    let lc =
        whirl::analysis::limit_cycle::limit_cycle(&sys, &whirl::analysis::limit_cycle::LimitCycleSettings::new(whirl::units::rad_to_rpm(0.5 * wn))).unwrap();
    assert!(lc.limit_cycle.is_none(), "{:?}", lc.limit_cycle);
    // the linear analyses refuse a Coulomb joint without an amplitude (it sticks)
    let e = whirl::analysis::modes::analyze(&sys, 1000.0, Default::default()).unwrap_err().to_string();
    assert!(e.contains("no small-amplitude linearization"), "{e}");
}

/// The command line gives the same, with the keys a user scripts against.
#[test]
fn limit_cycle_command_reports_frequency_and_amplitudes() {
    let dir = common::Scratch::new("lc");
    let f = dir.join("coulomb.toml");
    let text = std::fs::read_to_string(common::root().join("examples/friction/coulomb_tilting_disk.toml")).unwrap();
    std::fs::write(&f, text).unwrap();
    let v = common::json(&common::whirl(&["limit-cycle", f.to_str().unwrap(), "--speed", "12000", "--json"]));
    assert!(v["frequency_hz"].as_f64().unwrap() > 0.0);
    assert!(v["interfaces"][0]["tilt_amplitude"].as_f64().unwrap() > 0.0);
    assert_eq!(v["interfaces"][0]["id"], "fit");
    assert!(v["limit_cycle"].is_object());
}

/// The same rotor integrated in time (Newmark, the Coulomb law's own force) settles at the
/// same steady whirl, a* = M_s/(c_e ω_n), from below and from above, at the tilt frequency.
#[test]
fn coulomb_interface_settles_at_the_same_whirl_in_time() {
    let (ms, ce) = (2.0, 3.0);
    let kt = tilt_stiffness();
    let wn = (kt / IT).sqrt();
    let want = ms / (ce * wn);
    let m = model(ms, ce);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let rpm = whirl::units::rad_to_rpm(2.0 * wn);
    for start in [0.3 * want, 3.0 * want] {
        let initial = circular_whirl(start, wn);
        let set =
            whirl::analysis::simulate::SimulationSettings { initial, ..whirl::analysis::simulate::SimulationSettings::new(rpm, 1.5, 2.0 * PI / wn / 80.0) };
        let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
        let lc = s.limit_cycle.unwrap_or_else(|| panic!("from {start}: {:?}", s.notes));
        println!("from {:.2} a*: a = {:.6e} (a* = {want:.6e}), {:.4} Hz, {} steps", start / want, lc.interfaces[0].tilt_amplitude, lc.frequency_hz, s.steps);
        common::assert_rel(lc.interfaces[0].tilt_amplitude, want, 0.02, &format!("a* in time from {:.2} a*", start / want));
        common::assert_rel(lc.frequency_hz * 2.0 * PI, wn, 0.02, "whirl frequency in time");
    }
}

/// `whirl simulate` on the shipped friction example: the JSON key `limit_cycle` holds the
/// frequency and the interfaces' relative tilt amplitudes.
#[test]
fn simulate_command_reports_the_limit_cycle() {
    let f = common::root().join("examples/friction/coulomb_tilting_disk.toml");
    let args =
        ["simulate", f.to_str().unwrap(), "--speed", "13500", "--duration", "1.2", "--initial", "2:ax=3e-4", "--initial-velocity", "2:ay=0.21", "--json"];
    let v = common::json(&common::whirl(&args));
    let lc = &v["limit_cycle"];
    common::assert_rel(lc["interfaces"][0]["tilt_amplitude"].as_f64().unwrap(), 2.0 / (3.0 * 709.0), 0.02, "a* from the command line");
    assert_eq!(lc["interfaces"][0]["id"], "fit");
    assert!(lc["frequency_hz"].as_f64().unwrap() > 100.0);
    // a bad initial condition is bad input
    let out = common::whirl(&["simulate", f.to_str().unwrap(), "--speed", "1000", "--duration", "0.1", "--initial", "2:az=1"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A linear model integrated in time grows at its eigenvalue: the tilting disk with a viscous
/// interface above its threshold, the growth rate and frequency of the relative tilt against
/// the unstable eigenvalue.
#[test]
fn a_linear_model_in_time_follows_its_eigenvalue() {
    let (ci, ce) = (0.3, 0.1);
    let m = jeffcott(
        IT,
        0.0,
        &format!(
            "[[interface]]\nname = \"fit\"\nstations = [2, 0]\nmoment_damping = {ci:e}\n[[connection]]\nname = \"external\"\nstations = [2, 0]\nc = {{ axax = {ce:e}, ayay = {ce:e}, xx = 50.0, yy = 50.0 }}\n"
        ),
    );
    let sys = whirl::assembly::System::new(&m).unwrap();
    let kt = tilt_stiffness();
    let wn = (kt / IT).sqrt();
    let rpm = whirl::units::rad_to_rpm(2.5 * wn);
    let r = common::modes_at(&m, rpm);
    let un = r.modes.iter().find(|m| !m.stable).expect("unstable above ω_n(1 + ce/ci)");
    let (sigma, wd) = (un.eigenvalue[0], un.eigenvalue[1]);
    let initial = vec![whirl::analysis::simulate::Initial { station: 2, dof: 2, value: 1e-4, velocity: false }];
    let set = whirl::analysis::simulate::SimulationSettings { initial, ..whirl::analysis::simulate::SimulationSettings::new(rpm, 1.0, 2.0 * PI / wd / 200.0) };
    let s = whirl::analysis::simulate::simulate(&sys, &set).unwrap();
    let tr = &s.interface_tilt[0].1;
    let amp = |k: usize| tr[k][0].hypot(tr[k][1]);
    let (k1, k2) = (tr.len() / 2, tr.len() - 1);
    let growth = (amp(k2) / amp(k1)).ln() / (s.time[k2] - s.time[k1]);
    common::assert_rel(growth, sigma, 1e-2, "growth rate against Re λ");
    // frequency from the zero crossings of θx over the second half
    let cross: Vec<f64> = (k1 + 1..=k2).filter(|&k| (tr[k - 1][0] < 0.0) != (tr[k][0] < 0.0)).map(|k| s.time[k]).collect();
    let period = 2.0 * (cross[cross.len() - 1] - cross[0]) / (cross.len() - 1) as f64;
    common::assert_rel(2.0 * PI / period, wd, 1e-3, "frequency against Im λ");
}

/// The slip moment from the interference fit at speed, `4 μ p(Ω) L R²` (the fit module's
/// pressure): the limit cycle follows it, a* = M_s(Ω)/(c_e ω_n), and once the fit has lost
/// contact (12 958.6 rpm for the loose single-disk fit) there is no friction left to whirl.
#[test]
fn the_slip_moment_follows_the_fit_at_speed() {
    let fit = common::root().join("examples/fit/single_disk_loose.toml");
    let ce = 30.0;
    let text = std::fs::read_to_string(common::root().join("examples/friction/coulomb_tilting_disk.toml"))
        .unwrap()
        .replace("friction_moment = 2.0        # M_s, N·m", &format!("fit = \"{}\"", fit.display()))
        .replace("axax = 3.0, ayay = 3.0", &format!("axax = {ce:e}, ayay = {ce:e}"));
    let m = common::parse(&text);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let kt = tilt_stiffness();
    let wn = (kt / IT).sqrt();
    let (fm, _, _) = whirl::io::fit_file::load_fit(&fit).unwrap();
    let rpm = whirl::units::rad_to_rpm(1.5 * wn);
    let report = whirl::fit::report(&fm, &[rpm], None, 0.0).unwrap();
    let ms = report.at_speed[0].friction_moment_capacity[0].unwrap();
    let set = whirl::analysis::limit_cycle::LimitCycleSettings { a_range: (1e-9, 10.0), ..whirl::analysis::limit_cycle::LimitCycleSettings::new(rpm) };
    let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &set).unwrap().limit_cycle.unwrap();
    common::assert_rel(lc.interfaces[0].tilt_amplitude, ms / (ce * wn), 1e-6, "a* with M_s from the fit");
    // above the contact-loss speed the fit transmits no friction
    let set = whirl::analysis::limit_cycle::LimitCycleSettings { a_range: (1e-9, 10.0), ..whirl::analysis::limit_cycle::LimitCycleSettings::new(13_500.0) };
    assert!(whirl::analysis::limit_cycle::limit_cycle(&sys, &set).unwrap().limit_cycle.is_none());
}

/// The tilting disk with a stick–slip (Jenkins) interface instead: slipping at a relative tilt
/// a > a_s = M_s/k_j it acts as the stiffness `k_j (a_s/a)²` and the rotating damping
/// `M_s √(1 − (a_s/a)²)/(a (ω − Ω))`, so above the critical speed a circular whirl at
/// `Ω(a) = √((k_θ + k_j (a_s/a)²)/I_t)` is steady where the friction's tangential moment
/// balances the external damping, `M_s √(1 − (a_s/a)²) = c_e Ω(a) a` (energy per cycle). That has
/// two roots when a_s is small enough: the lower is the threshold amplitude of a subcritical
/// instability (a stuck joint is stable; a disturbance that slips it by more grows), the upper
/// the stable limit cycle. Both solved here by bisection on the balance, independently of whirl.
fn jenkins_model(ms: f64, kj: f64, ce: f64) -> whirl::Model {
    jeffcott(
        IT,
        0.0,
        &format!(
            "[[interface]]\nname = \"fit\"\nstations = [2, 0]\nmodel = \"stick-slip\"\nfriction_moment = {ms:e}\nmoment_stiffness = {kj:e}\n[[connection]]\nname = \"external\"\nstations = [2, 0]\nc = {{ axax = {ce:e}, ayay = {ce:e}, xx = 50.0, yy = 50.0 }}\n"
        ),
    )
}

fn jenkins_roots(ms: f64, kj: f64, ce: f64) -> (f64, f64) {
    let kt = tilt_stiffness();
    let a_s = ms / kj;
    let balance = |a: f64| {
        let r = a_s / a;
        let w = ((kt + kj * r * r) / IT).sqrt();
        ms * (1.0 - r * r).sqrt() - ce * w * a
    };
    window_roots(balance, a_s * (1.0 + 1e-12), a_s * 1e3)
}

/// The two roots of an energy balance that is negative at `lo`, positive in between and
/// negative at `hi` (the threshold amplitude and the limit cycle): its maximum on a fine log grid
/// brackets both, each then bisected.
fn window_roots(balance: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    let grid: Vec<f64> = (0..=4000).map(|k| lo * (hi / lo).powf(k as f64 / 4000.0)).collect();
    let top = grid.iter().copied().max_by(|a, b| balance(*a).total_cmp(&balance(*b))).unwrap();
    assert!(balance(top) > 0.0, "no subcritical window for these numbers");
    let bisect = |mut lo: f64, mut hi: f64| {
        // balance(lo) and balance(hi) of opposite signs
        let s = balance(lo).signum();
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if balance(mid).signum() == s { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    (bisect(lo, top), bisect(top, hi))
}

#[test]
fn jenkins_interface_has_a_threshold_amplitude_and_a_limit_cycle() {
    let (ms, kj, ce) = (2.0, 6.0e3, 3.0);
    let (a_threshold, a_cycle) = jenkins_roots(ms, kj, ce);
    println!("a_s = {:.4e}, threshold {a_threshold:.6e}, limit cycle {a_cycle:.6e}", ms / kj);
    let m = jenkins_model(ms, kj, ce);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let wn = (tilt_stiffness() / IT).sqrt();
    let set = whirl::analysis::limit_cycle::LimitCycleSettings {
        points: 161,
        ..whirl::analysis::limit_cycle::LimitCycleSettings::new(whirl::units::rad_to_rpm(3.0 * wn))
    };
    let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &set).unwrap();
    let c = lc.limit_cycle.unwrap_or_else(|| panic!("{:?}", lc.notes));
    common::assert_rel(c.interfaces[0].tilt_amplitude, a_cycle, 1e-6, "Jenkins limit cycle");
    common::assert_rel(c.threshold_amplitude.expect("a subcritical threshold"), a_threshold, 1e-6, "Jenkins threshold amplitude");
    // at the limit cycle the whirl runs at Ω(a), stiffened by the spring's in-phase part
    let r = ms / kj / a_cycle;
    common::assert_rel(c.frequency_hz * 2.0 * PI, ((tilt_stiffness() + kj * r * r) / IT).sqrt(), 1e-6, "whirl frequency at the limit cycle");
}

/// In time the Jenkins rotor is subcritical as predicted: a disturbance below the threshold
/// amplitude decays, one above it (by 30 %: the slider starts at rest, so the first cycles are
/// not yet the describing function's steady circle, and the threshold is an unstable whirl)
/// grows to the limit cycle; and the friction's work per cycle
/// measured in the simulation balances the describing function's `2π a M_s √(1 − (a_s/a)²)`.
#[test]
fn jenkins_interface_in_time_decays_below_and_grows_above_the_threshold() {
    let (ms, kj, ce) = (2.0, 6.0e3, 3.0);
    let (a_threshold, a_cycle) = jenkins_roots(ms, kj, ce);
    let m = jenkins_model(ms, kj, ce);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let wn = (tilt_stiffness() / IT).sqrt();
    let rpm = whirl::units::rad_to_rpm(3.0 * wn);
    let run = |start: f64| {
        let r = ms / kj / start;
        let w = ((tilt_stiffness() + kj * r.min(1.0).powi(2)) / IT).sqrt();
        let initial = circular_whirl(start, w);
        let set = whirl::analysis::simulate::SimulationSettings {
            initial,
            tolerance: Some(1e-7),
            ..whirl::analysis::simulate::SimulationSettings::new(rpm, 2.0, 2.0 * PI / wn / 40.0)
        };
        whirl::analysis::simulate::simulate(&sys, &set).unwrap()
    };
    let below = run(0.97 * a_threshold);
    assert!(below.limit_cycle.is_none(), "{:?}", below.limit_cycle);
    let tr = &below.interface_tilt[0].1;
    let last = tr[tr.len() - 1][0].hypot(tr[tr.len() - 1][1]);
    assert!(last < 0.97 * a_threshold, "below the threshold the slip does not grow: {last:e}");
    let above = run(1.3 * a_threshold);
    let c = above.limit_cycle.unwrap_or_else(|| panic!("{:?}", above.notes));
    let a = c.interfaces[0].tilt_amplitude;
    common::assert_rel(a, a_cycle, 0.02, "Jenkins limit cycle in time");
    let r = ms / kj / a;
    let w_df = 2.0 * PI * a * ms * (1.0 - r * r).sqrt();
    println!("work per cycle: simulated {:.6e} J, describing function {w_df:.6e} J", c.interfaces[0].work_per_cycle);
    common::assert_rel(c.interfaces[0].work_per_cycle, w_df, 0.01, "friction work per cycle against the describing function");
}

/// Energy balance of the Coulomb whirl in time: the friction's work per cycle on the rotor
/// equals the describing function's `2π a M_s` at the simulated amplitude, and what the external
/// damping removes, `2π c_e Ω a²`; the step control converges (a tighter tolerance moves the
/// amplitude by less than 0.2 %).
#[test]
fn coulomb_whirl_in_time_balances_its_energy_and_the_step_control_converges() {
    let (ms, ce) = (2.0, 3.0);
    let wn = (tilt_stiffness() / IT).sqrt();
    let m = model(ms, ce);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let rpm = whirl::units::rad_to_rpm(2.0 * wn);
    let a0 = ms / (ce * wn);
    let run = |tol: f64| {
        let initial = circular_whirl(0.5 * a0, wn);
        let set = whirl::analysis::simulate::SimulationSettings {
            initial,
            tolerance: Some(tol),
            ..whirl::analysis::simulate::SimulationSettings::new(rpm, 1.2, 2.0 * PI / wn / 20.0)
        };
        whirl::analysis::simulate::simulate(&sys, &set).unwrap()
    };
    let (coarse, fine) = (run(1e-5), run(1e-7));
    let (cc, cf) = (coarse.limit_cycle.as_ref().unwrap(), fine.limit_cycle.as_ref().unwrap());
    println!(
        "tol 1e-5: {} steps, a = {:.6e}; tol 1e-7: {} steps, a = {:.6e}",
        coarse.steps, cc.interfaces[0].tilt_amplitude, fine.steps, cf.interfaces[0].tilt_amplitude
    );
    common::assert_rel(cc.interfaces[0].tilt_amplitude, cf.interfaces[0].tilt_amplitude, 2e-3, "amplitude at two tolerances");
    assert!(fine.steps > coarse.steps, "a tighter tolerance takes more steps");
    let a = cf.interfaces[0].tilt_amplitude;
    let w = cf.frequency_hz * 2.0 * PI;
    let work = cf.interfaces[0].work_per_cycle;
    common::assert_rel(work, 2.0 * PI * a * ms, 0.01, "friction work per cycle against 2π a M_s");
    common::assert_rel(work, 2.0 * PI * ce * w * a * a, 0.01, "friction work per cycle against the external damping's");
}

/// The tilting disk held by a micro-slip joint (theory manual §4.8) cut from a shaft-in-hub fit
/// of a soft, light material (E = 2.5 GPa, 1 kg/m³, so that the fit holds at speed, the stuck joint, K₀ = π R³ k_t L ≈ 6e3 N·m/rad, is
/// of the order of the shaft's tilt stiffness, and M_s = 4 μ p L R² ≈ 2 N·m). Its whirl is steady
/// where the joint's tangential moment balances the external damping, `M_tan(a) = c_e Ω(a) a`
/// with `Ω(a)² = (k_θ + K_eq(a))/I_t` (the joint's moments on a circle, validated against Iwan's
/// closed forms in the law's own tests): the describing-function limit cycle and threshold
/// amplitude are those roots (1e-6), and in time a whirl started above the threshold grows to
/// the same limit cycle (2 %) with the friction's work per cycle equal to `2π a M_tan(a)` (1 %).
#[test]
fn micro_slip_fit_has_the_limit_cycle_of_its_describing_function_in_time() {
    let dir = common::Scratch::new("microslip");
    let (b, c, e, delta, mu, l) = (0.01, 0.04, 2.5e9, 1.067e-5, 0.2, 0.02);
    std::fs::write(
        dir.join("fit.toml"),
        format!(
            "units = \"si\"\nplane = \"stress\"\n[[ring]]\nname = \"shaft\"\ninner_radius = 0.0\nouter_radius = {b:e}\ne = {e:e}\nnu = 0.3\ndensity = 1.0\nyield = 1e8\n[[ring]]\nname = \"hub\"\ninner_radius = {b:e}\nouter_radius = {c:e}\ne = {e:e}\nnu = 0.3\ndensity = 1.0\nyield = 1e8\n[[interface]]\ninterference = {delta:e}\nfriction = {mu}\ncontact_length = {l}\n"
        ),
    )
    .unwrap();
    let ce = 3.0;
    let text = common::jeffcott::jeffcott_text(
        IT,
        0.0,
        &format!(
            "[[interface]]\nname = \"fit\"\nstations = [2, 0]\nmodel = \"micro-slip\"\nfit = \"fit.toml\"\n[[connection]]\nname = \"external\"\nstations = [2, 0]\nc = {{ axax = {ce:e}, ayay = {ce:e}, xx = 50.0, yy = 50.0 }}\n"
        ),
    );
    std::fs::write(dir.join("rotor.toml"), text).unwrap();
    let m = whirl::io::model_file::load(&dir.join("rotor.toml")).unwrap();
    let wn = (tilt_stiffness() / IT).sqrt();
    let rpm = whirl::units::rad_to_rpm(3.0 * wn);
    let spin = whirl::units::rpm_to_rad(rpm);
    let law = m.connections.iter().find(|c| c.name == "fit").unwrap().law.clone();
    let summary = law.slip_summary(spin).unwrap();
    println!("{summary:?}");
    assert!(summary.slices_converged == Some(true) && summary.full_slip > summary.first_slip);
    // the energy balance from the joint's own moments on a circle
    let balance = |a: f64| {
        let (r, t) = law.circle_moments(a, spin).unwrap();
        t - ce * ((tilt_stiffness() + r / a) / IT).sqrt() * a
    };
    let (a_threshold, a_cycle) = window_roots(balance, summary.first_slip, 1e4 * summary.first_slip);
    println!("threshold amplitude {a_threshold:.6e}, limit cycle {a_cycle:.6e}");
    let sys = whirl::assembly::System::new(&m).unwrap();
    let set = whirl::analysis::limit_cycle::LimitCycleSettings { points: 161, ..whirl::analysis::limit_cycle::LimitCycleSettings::new(rpm) };
    let lc = whirl::analysis::limit_cycle::limit_cycle(&sys, &set).unwrap();
    let cyc = lc.limit_cycle.unwrap_or_else(|| panic!("{:?}", lc.notes));
    common::assert_rel(cyc.interfaces[0].tilt_amplitude, a_cycle, 1e-6, "micro-slip limit cycle");
    common::assert_rel(cyc.threshold_amplitude.expect("a subcritical threshold"), a_threshold, 1e-6, "micro-slip threshold amplitude");
    // in time, from a circular whirl above the threshold
    let start = 1.3 * a_threshold;
    let (r, _) = law.circle_moments(start, spin).unwrap();
    let w = ((tilt_stiffness() + r / start) / IT).sqrt();
    let sim = whirl::analysis::simulate::SimulationSettings {
        initial: circular_whirl(start, w),
        tolerance: Some(1e-7),
        ..whirl::analysis::simulate::SimulationSettings::new(rpm, 2.0, 2.0 * PI / wn / 40.0)
    };
    let run = whirl::analysis::simulate::simulate(&sys, &sim).unwrap();
    let c = run.limit_cycle.unwrap_or_else(|| panic!("{:?}", run.notes));
    let a = c.interfaces[0].tilt_amplitude;
    common::assert_rel(a, a_cycle, 0.02, "micro-slip limit cycle in time");
    let (_, t) = law.circle_moments(a, spin).unwrap();
    println!("work per cycle: simulated {:.6e} J, describing function {:.6e} J", c.interfaces[0].work_per_cycle, 2.0 * PI * a * t);
    common::assert_rel(c.interfaces[0].work_per_cycle, 2.0 * PI * a * t, 0.01, "friction work per cycle against the describing function");
}

/// On the seed's single-disk rotor the anisotropic foundation makes the modes near 59 Hz nearly
/// planar; with the micro-slip fit linearized at 3e-4 rad, evaluating the describing function
/// forward makes such a mode whirl backward and the other way round. The iteration stops at
/// the first cycle (instead of running out its 40 passes) with a warning naming the mode
/// (theory manual §5.3: it keeps the less stable of the two, which `modes::tests` checks), and
/// the result is the same on a second call.
#[test]
fn a_nearly_planar_mode_that_flips_its_whirl_is_kept_at_its_less_stable() {
    let m = common::load("examples/jafri/single_disk_loose_microslip.toml");
    let sys = whirl::assembly::System::new(&m).unwrap();
    let mut opt = whirl::analysis::modes::ModalOptions::default();
    opt.assembly.amplitude = Some(3e-4);
    let r = whirl::analysis::modes::analyze(&sys, 5800.0, opt).unwrap();
    let flips: Vec<&String> = r.warnings.iter().filter(|w| w.contains("nearly planar")).collect();
    assert!(!flips.is_empty(), "{:?}", r.warnings);
    assert!(!r.warnings.iter().any(|w| w.contains("did not converge")), "{:?}", r.warnings);
    let again = whirl::analysis::modes::analyze(&sys, 5800.0, opt).unwrap();
    for (a, b) in r.modes.iter().zip(&again.modes) {
        assert_eq!(a.eigenvalue, b.eigenvalue);
    }
}

/// A micro-slip fit's `tangential_ratio` (the contact's tangential over normal stiffness, default
/// Mindlin's 4G*/E*) scales its stuck stiffness K₀ = π R³ k_t L in proportion, and moves its first
/// slip to `(M_s/K₀) tanh(λL/2)/(λL/2)` with the shear lag λL ∝ √k_t (theory manual §4.8): the
/// seed's loose fit at 6000 rpm with ratios 0.4 and 1.6.
#[test]
fn a_micro_slip_fits_tangential_ratio_scales_its_contact() {
    let path = common::root().join("examples/jafri/single_disk_loose_microslip.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let summary = |ratio: f64| {
        let t = text.replacen("model = \"micro-slip\"\n", &format!("model = \"micro-slip\"\ntangential_ratio = {ratio}\n"), 1);
        let m = whirl::io::model_file::parse(&path, &t).unwrap();
        let c = m.connections.iter().find(|c| c.name == "fit").unwrap();
        c.law.slip_summary(6000.0 * std::f64::consts::PI / 30.0).unwrap()
    };
    let (a, b) = (summary(0.4), summary(1.6));
    common::assert_rel(b.stuck_stiffness.unwrap() / a.stuck_stiffness.unwrap(), 4.0, 1e-12, "K₀ in proportion to k_t");
    common::assert_rel(b.shear_lag.unwrap() / a.shear_lag.unwrap(), 2.0, 1e-12, "λL ∝ √k_t");
    let first = |s: &whirl::model::law::SlipSummary| {
        let h = s.shear_lag.unwrap() / 2.0;
        s.slip_moment / s.stuck_stiffness.unwrap() * h.tanh() / h
    };
    for s in [&a, &b] {
        // the slices' midpoints put the first slip within λL/n of the continuous end
        common::assert_rel(s.first_slip, first(s), 2.0 * s.shear_lag.unwrap() / s.slices.unwrap() as f64, "first slip");
    }
    // and a ratio out of range, or on another law, is refused at its line
    let bad = text.replacen("model = \"micro-slip\"\n", "model = \"micro-slip\"\ntangential_ratio = -1\n", 1);
    let e = whirl::io::model_file::parse(&path, &bad).unwrap_err().to_string();
    let line = bad.lines().position(|l| l.contains("tangential_ratio")).unwrap() + 1;
    assert!(e.contains("above 0 and at most 10") && e.contains(&format!(":{line}:")), "{e}");
    let other = std::fs::read_to_string(common::root().join("examples/friction/gravity_slipping_fit.toml")).unwrap() + "tangential_ratio = 0.5\n";
    let e = whirl::io::model_file::parse(&path, &other).unwrap_err().to_string();
    assert!(e.contains("tangential_ratio does not belong to model = \"stick-slip\""), "{e}");
}
