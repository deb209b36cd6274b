//! Results a user can trust: each case here was wrong on an earlier whirl (a false
//! instability, a hang, a panic, a NaN, a dropped mode, a broken promise of the command line)
//! and is checked against what is true: an undamped rotor is neutral, a soft bearing keeps its
//! mode, bad input is exit code 2 with a message, and so on.
mod common;
use common::{Scratch, stderr, whirl};
use std::path::Path;
use std::process::{Command, Stdio};

/// An undamped rotor (Friswell Ex. 5.9.2: anisotropic bearings, no damping) is conservative:
/// neutral at every speed, never a threshold (round-off once put ζ ≈ −1.2e-9 past the cut and
/// reported a backward "threshold" at 1000 rpm).
#[test]
fn an_undamped_rotor_is_neutral_and_has_no_threshold() {
    let m = common::load("examples/friswell_5_9_2.toml");
    let sys = whirl::assembly::System::new(&m).unwrap();
    let set = whirl::analysis::threshold::ThresholdSettings::new(0.0, 4000.0);
    let t = whirl::analysis::threshold::threshold(&sys, &set).unwrap();
    assert_eq!(t.threshold_rpm, None);
    assert!(t.neutral);
    for rpm in [0.0, 1000.0, 4000.0] {
        let r = common::modes_at(&m, rpm);
        assert!(r.neutral && r.stable && r.modes.iter().all(|m| m.damping_ratio == 0.0 && m.stable), "{rpm}");
    }
    // one damper makes it an ordinary, damped (stable) model again
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_2.toml")).unwrap();
    let damped = common::parse(&text.replacen("\nkxx = ", "\ncxx = 100.0\nkxx = ", 1));
    let r = common::modes_at(&damped, 1000.0);
    assert!(!r.neutral && r.stable);
}

/// A rotor with isotropic supports at exactly 0 rpm (repeated eigenvalues) returned from the
/// dense eigen-solver only at 0.001 rpm; it must return at 0 and agree with 0.001 rpm.
#[test]
fn repeated_eigenvalues_at_rest_do_not_hang_the_solver() {
    let text = std::fs::read_to_string(common::root().join("examples/jafri/single_disk_loose.toml")).unwrap();
    let iso = text
        .replace("ky = 1233333.3333333333", "ky = 98333.33333333333")
        .replace("cy = 450.0", "cy = 21.833333333333333")
        .replace("my = 2.1333333333333333", "my = 0.16");
    assert_ne!(iso, text);
    let m = common::parse(&iso);
    let (a, b) = common::within(60, move || (common::modes_at(&m, 0.0), common::modes_at(&m, 0.001)));
    for (x, y) in a.modes.iter().zip(&b.modes).take(8) {
        common::assert_rel(x.frequency_hz, y.frequency_hz, 1e-5, "frequency at 0 and 0.001 rpm");
    }
}

/// A soft bearing (kyy = 1 N/m on the 48-element rotor) passes the load-time constraint check, so its modes are real
/// modes and must be reported (the relative rigid-body cut once dropped them and called the
/// model stable). Only a model with rigid-body modes (free-free) leaves eigenvalues out.
#[test]
fn a_soft_bearing_keeps_its_modes() {
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_2.toml")).unwrap();
    let soft = common::parse(&text.replace("kyy = 0.8e6", "kyy = 1.0"));
    assert_ne!(
        soft.connections[0].coefficients(&whirl::model::law::LinearContext { rpm: 0.0, spin: 0.0, whirl: None, undamped: true, amplitude: None }).k[1][1],
        0.8e6
    );
    let stiff = common::parse(&text);
    let (a, b) = (common::modes_at(&soft, 1000.0), common::modes_at(&stiff, 1000.0));
    assert_eq!(a.rigid_body_modes, 0);
    assert_eq!(a.modes.len(), b.modes.len());
    // the lowest soft mode: nearly a rigid bounce of the whole rotor on 2 × 1 N/m, ω ≈ √(2/m)
    // (the disks sit off centre, so bounce and rock couple: 0.2 % lower)
    let mass: f64 = soft.elements.iter().map(|e| e.section.rho_a * e.length).sum::<f64>() + soft.disks.iter().map(|d| d.mass).sum::<f64>();
    let w0 = a.modes[0].eigenvalue[1];
    common::assert_rel(w0, (2.0 / mass).sqrt(), 1e-2, "rigid bounce on the soft bearings");
    assert!(w0 < 1e-2 * b.modes[0].eigenvalue[1]);
    // a soft, heavily damped foundation direction (ky = 1 lbf/in with its 450 lbf·s/in) gives
    // overdamped roots near zero: they are roots of the model, not rigid-body modes (the
    // relative cut once dropped two of them)
    let sd = std::fs::read_to_string(common::root().join("examples/jafri/single_disk_loose.toml")).unwrap();
    let soft_sd = common::parse(&sd.replace("ky = 1233333.3333333333", "ky = 1.0"));
    let (c, d) = (common::modes_at(&soft_sd, 0.0), common::modes_at(&common::parse(&sd), 0.0));
    assert_eq!(c.rigid_body_modes, 0);
    // every eigenvalue is accounted for: a mode or complex root is a conjugate pair, a real root one
    let count = |r: &whirl::analysis::modes::ModalResult| 2 * r.modes.len() + r.overdamped_roots.iter().map(|x| if x[1] > 0.0 { 2 } else { 1 }).sum::<usize>();
    assert_eq!(count(&c), count(&d));
    // free-free: the rigid-body modes are counted, not reported
    let ff = whirl::analysis::free_free::free_free(&stiff, 0.0, Default::default()).unwrap();
    assert!(ff.rigid_body_modes >= 2 && ff.modes[0].frequency_hz > 1.0);
}

/// Out-of-range and non-finite numbers in a model are refused with the line (1e300 once gave
/// modes at 1e152 cpm and 41 "rigid-body" pairs).
#[test]
fn extreme_model_values_are_refused_with_their_line() {
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_1.toml")).unwrap();
    for (from, to) in [
        ("kxx = 1e6", "kxx = 1e300"),
        ("length = 0.25", "length = 1e-300"),
        ("[[shaft]]", "[[shaft]]\nspin_ratio = 1e300"),
        ("density = 7810.0", "density = 1e-300"),
    ] {
        let bad = text.replacen(from, to, 1);
        let e = whirl::io::model_file::parse(Path::new("m.toml"), &bad).unwrap_err().to_string();
        let line = bad.lines().position(|l| l.contains(to.lines().last().unwrap())).unwrap() + 1;
        assert!(e.starts_with(&format!("m.toml:{line}:")), "{to}: {e}");
    }
    // a model too large for whirl is refused, not allocated
    let huge = text.replacen("repeat = 6", "repeat = 10000\nsubelements = 10", 1);
    let e = whirl::io::model_file::parse(Path::new("m.toml"), &huge).unwrap_err().to_string();
    assert!(e.contains("degrees of freedom") && e.contains("at most"), "{e}");
    // one too large for the dense solver loads, and an analysis that needs every eigenvalue
    // refuses it by name instead of allocating gigabytes
    let big_text = text.replacen("repeat = 6", "repeat = 2000", 1).replacen("length = 0.25", "length = 0.00075", 1).replacen(
        "stations = [7, 0]",
        "stations = [2001, 0]",
        1,
    );
    let big = whirl::io::model_file::parse(Path::new("m.toml"), &big_text).unwrap();
    let sys = whirl::assembly::System::new(&big).unwrap();
    let set = whirl::analysis::threshold::ThresholdSettings::new(0.0, 1000.0);
    let e = whirl::analysis::threshold::threshold_full_spectrum(&sys, &set).unwrap_err().to_string();
    assert!(e.contains("8004 degrees of freedom") && e.contains("sparse solver"), "{e}");
    // while the threshold search's fast path answers, on the tracked modes, and says so
    let t = whirl::analysis::threshold::threshold(&sys, &set).unwrap();
    assert!(t.warnings.iter().any(|w| w.contains("8004 coordinates")), "{:?}", t.warnings);
}

/// A FIFO or a device is not read (a FIFO blocked, /dev/zero was read until memory ran out).
#[test]
fn non_regular_input_files_are_refused_at_once() {
    let d = Scratch::new("trust-fifo");
    let fifo = d.join("model.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for p in [fifo.as_path(), Path::new("/dev/zero"), d.path()] {
        let e = whirl::io::model_file::load(p).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
    }
}

/// Bad command-line values exit with 2 and a message, like bad input in a file.
#[test]
fn bad_command_line_values_exit_with_2() {
    let f = "examples/friswell_5_9_1.toml";
    for args in [
        vec!["modes", f, "--speed", "nan"],
        vec!["modes", f, "--speed=-1"],
        vec!["modes", f, "--speed", "1e200"],
        vec!["modes", f, "--modes", "99999999999"],
        vec!["modes", f, "--modes", "18446744073709551615"],
        vec!["threshold", f, "--step", "1e-17"],
        vec!["threshold", f, "--range", "0:1e300"],
        vec!["threshold", f, "--range", "0:inf"],
        vec!["campbell", f, "--speeds", "0:10:1e-300"],
        vec!["calibrate", "examples/jafri/single_disk_loose.toml", "--connection", "6-14", "--target-threshold", "5800", "--c-max=0"],
        vec!["fit", "examples/fit/single_disk_loose.toml", "--stress-speed", "nan"],
        vec!["modes", f, "--svg", "/tmp/never.svg", "--mode", "99"],
        vec!["modes", f, "--no-such-flag"],
        // non-finite values of every option that takes a number
        vec!["threshold", f, "--step", "inf"],
        vec!["threshold", f, "--step", "nan"],
        vec!["calibrate", "examples/jafri/single_disk_loose.toml", "--connection", "6-14", "--target-threshold", "5800", "--step", "inf"],
        vec!["simulate", f, "--speed", "100", "--duration", "0.01", "--dt", "inf"],
        vec!["simulate", f, "--speed", "100", "--duration", "inf"],
        vec!["fit", "examples/fit/single_disk_loose.toml", "--mark", "inf", "--compare-svg", "/tmp/whirl-never.svg"],
        vec!["fit", "examples/fit/single_disk_loose.toml", "--mark", "nan", "--compare-svg", "/tmp/whirl-never.svg"],
        vec!["critical-map", f, "--kmax", "inf"],
        vec!["threshold", f, "--max-frequency", "inf"],
        vec!["level1", f, "--speed", "3000", "--stage", "3:inf:0.3:0.02"],
    ] {
        let o = whirl(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}");
    }
    // a plot that cannot be drawn is an error, not silence
    let o = whirl(&["threshold", "examples/friswell_5_9_5.toml", "--range", "0:4000", "--mode-svg", "/tmp/whirl-never.svg"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no unstable mode to draw"), "{}", stderr(&o));
}

/// A closed stdout (`whirl … | head -1`) ends quietly, as Unix tools do.
#[test]
fn a_closed_pipe_ends_quietly() {
    let mut child = common::command()
        .args(["campbell", "examples/friswell_5_9_1.toml", "--speeds", "0:10000:10"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert_eq!(o.status.code(), Some(0));
}

/// Study settings are checked at load and a missing or read-only output folder before the
/// study runs; the files are written all or none.
#[test]
fn study_settings_and_output_folder_are_checked_first() {
    let d = Scratch::new("trust-study");
    let st = d.join("s.toml");
    std::fs::write(&st, "[study]\nstep = 1e-300\n[[case]]\nname = \"a\"\n").unwrap();
    let o = whirl(&["study", "examples/jafri/single_disk_loose.toml", st.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("step = 1e-300"), "{}", stderr(&o));
    std::fs::write(&st, "[study]\nrange = \"0:3000\"\nspeeds = \"0:3000:1000\"\n[[case]]\nname = \"a\"\n").unwrap();
    let missing = d.join("no-such-folder");
    let o = whirl(&["study", "examples/jafri/single_disk_loose.toml", st.to_str().unwrap(), "--out", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("does not exist") && !stderr(&o).contains("running"), "{}", stderr(&o));
    assert!(!missing.exists());
}

/// A stable range names as least stable a mode below the frequency limit, not a stiff
/// interface's mode at tens of kHz; overdamped roots are never numbered as modes, so `modes`
/// and `campbell` number modes alike.
#[test]
fn least_stable_and_mode_numbering_mean_what_they_say() {
    let m = common::load("examples/jafri/single_disk_loose.toml");
    let sys = whirl::assembly::System::new(&m).unwrap();
    let set = whirl::analysis::threshold::ThresholdSettings { step: 500.0, ..whirl::analysis::threshold::ThresholdSettings::new(0.0, 15000.0) };
    let t = whirl::analysis::threshold::threshold(&sys, &set).unwrap();
    let ls = t.least_stable_at_end.unwrap();
    assert!(ls.frequency_hz <= t.max_frequency_hz && t.max_frequency_hz == 2500.0, "{} Hz", ls.frequency_hz);
    let r = common::modes_at(&m, 3000.0);
    assert!(r.modes.iter().all(|m| m.damping_ratio <= whirl::analysis::modes::OVERDAMPED));
    assert!(!r.overdamped_roots.is_empty());
    let c = whirl::analysis::campbell::campbell(&sys, &[3000.0, 3100.0], 6, Default::default()).unwrap();
    for k in 0..6 {
        common::assert_rel(c.modes[k].frequency_hz[0], r.modes[k].frequency_hz, 1e-9, &format!("mode {}", k + 1));
    }
}

/// The library refuses a NaN or negative speed instead of indexing a speed table with it.
#[test]
fn the_library_refuses_non_finite_speeds() {
    let m = common::load("examples/jafri/single_disk_loose.toml");
    let sys = whirl::assembly::System::new(&m).unwrap();
    for rpm in [f64::NAN, -1.0, f64::INFINITY] {
        let e = whirl::analysis::modes::analyze(&sys, rpm, Default::default()).unwrap_err();
        assert!(e.is_input(), "{e}");
    }
}

/// The critical-speed map follows each mode by its shape: a line is one mode, so it rises
/// with the bearing stiffness (a stiffer support cannot lower a mode's critical speed), no
/// faster than the square root of the stiffness, and never jumps to another branch (on the
/// single-disk rotor two lines veer near 1e7 and 4.6e7 N/m, where the sweep refines its step);
/// the bearings' own stiffness curves come with it.
#[test]
fn the_critical_map_follows_modes() {
    let m = common::load("examples/jafri/single_disk_loose.toml");
    let (lo, hi) = whirl::analysis::critical_map::default_range(&m);
    let c = whirl::analysis::critical_map::critical_map(&m, &[], lo, hi, 25, 4).unwrap();
    // along one mode Ω² grows with the bearing stiffness, and at most in proportion (the module
    // docs' bound): each line keeps 1 ≤ Ω₁/Ω₀ ≤ √(k₁/k₀) at every step of the sweep
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    assert!(c.stiffness.len() >= 25);
    for k in 0..4 {
        for p in 1..c.stiffness.len() {
            let (w0, w1) = (c.forward_rpm[p - 1][k].expect("followed"), c.forward_rpm[p][k].expect("followed"));
            let bound = (c.stiffness[p] / c.stiffness[p - 1]).sqrt();
            assert!(w1 >= w0 * (1.0 - 1e-6) && w1 <= w0 * bound * (1.0 + 1e-6), "mode {}: {w0} then {w1} rpm, bound ×{bound}", k + 1);
        }
    }
    assert_eq!(c.bearing_curves.len(), 2);
    let b = &c.bearing_curves[0];
    assert_eq!(b.speeds_rpm.len(), 6);
    let lbf_in = whirl::units::UnitSystem::Us.to_si(whirl::units::Quantity::Stiffness);
    common::assert_rel(b.kxx[0], 5.6e5 * lbf_in, 1e-12, "Table D4 kxx at 0 rpm");
}

/// A stiffness contrast from one absurdly long element (10 001 m among 0.25 m ones) once kept
/// the eigen-solver busy for minutes; the model is undamped, so the answer is neutral (a watchdog fails a hang).
#[test]
fn an_extreme_element_length_returns_a_verdict() {
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_1.toml")).unwrap();
    let long = common::parse(&text.replacen("length = 0.25", "length = 10001", 1));
    let r = common::within(120, move || common::modes_at(&long, 100.0));
    assert!(r.neutral && r.stable && r.modes.iter().all(|m| m.frequency_hz.is_finite()));
}

/// The mode-shape plot draws both planes, real and imaginary: a circular backward mode is not
/// shown as planar.
#[test]
fn mode_shape_plots_show_both_planes() {
    let m = common::load("examples/friswell_5_9_5.toml");
    let r = common::modes_at(&m, 3000.0);
    let svg = whirl::output::svg::mode_shape_svg(&m, &r.modes[0], 3000.0);
    for label in ["Re x", "Im x", "Re y", "Im y"] {
        assert!(svg.contains(label), "{label}");
    }
}

/// A write to a device goes to the device (it is not replaced by a regular file).
#[test]
fn writes_to_devices_stay_devices() {
    use std::os::unix::fs::FileTypeExt;
    whirl::io::write::write_atomic(Path::new("/dev/null"), "x").unwrap();
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
}
