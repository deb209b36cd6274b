//! `whirl modal-damping` (Jafri 2007, App. B eq. 1) against closed forms: a disk tilting on a
//! massless clamped shaft, its interface (i) beside the shaft's tilt stiffness, where
//! `ζ = C / (2√((kθ + K) I_d))` is linear in C, so eq. 1 is exact, and (ii) between the disk
//! and the shaft, in series with the shaft's tilt stiffness, where the mode's eigenvalue is a
//! root of the cubic `C I_d λ³ + I_d (kθ + K) λ² + kθ C λ + kθ K = 0` and ζ(C) rises to a
//! maximum and falls as the interface locks.
mod common;

use faer::c64;
use whirl::calibrate::modal_damping::{ModalTarget, modal_damping};

use common::jeffcott::{D, ID, L, jeffcott, tilt_stiffness};

/// The interface's moment stiffness, N·m/rad.
const K: f64 = 2.0e4;

fn target(f: f64, zeta: f64) -> ModalTarget {
    ModalTarget { frequency_hz: f, damping_ratio: zeta, speed_rpm: 0.0, free_free: false, c_range: (1e-3, 1e6) }
}

#[test]
fn an_interface_beside_the_shaft_is_eq_1_exactly() {
    let m = jeffcott(ID, 0.0, &format!("[[interface]]\nname = \"fit\"\nstations = [2, 0]\nmoment_stiffness = {K:e}\nmoment_damping = 0.0\n"));
    let k = tilt_stiffness() + K;
    let f = (k / ID).sqrt() / (2.0 * std::f64::consts::PI);
    for zeta in [0.004, 0.05, 0.3] {
        let r = modal_damping(&m, "fit", &target(f, zeta)).unwrap();
        let want = 2.0 * zeta * (k * ID).sqrt();
        common::assert_rel(r.mode_frequency_hz, f, 1e-9, "the undamped tilt mode");
        common::assert_rel(r.first_order.unwrap(), want, 1e-6, "eq. 1");
        assert_eq!(r.solutions.len(), 1, "{r:#?}");
        common::assert_rel(r.solutions[0].moment_damping, want, 1e-5, "the exact C");
    }
}

/// The tilt mode's eigenvalue of the series disk–interface–shaft at moment damping `c`: the
/// root of the cubic (module docs) with the largest imaginary part, by Newton from the
/// undamped series stiffness's frequency, continued in small steps of C.
fn series_root(c: f64) -> c64 {
    let kt = tilt_stiffness();
    let p = |l: c64, c: f64| l * l * l * (c * ID) + l * l * (ID * (kt + K)) + l * (kt * c) + c64::new(kt * K, 0.0);
    let dp = |l: c64, c: f64| l * l * (3.0 * c * ID) + l * (2.0 * ID * (kt + K)) + c64::new(kt * c, 0.0);
    let mut l = c64::new(0.0, (kt * K / (kt + K) / ID).sqrt());
    let steps = 400;
    for s in 1..=steps {
        let ci = c * (s as f64 / steps as f64).powi(3);
        for _ in 0..50 {
            let d = p(l, ci) / dp(l, ci);
            l -= d;
            if d.norm() < 1e-14 * l.norm() {
                break;
            }
        }
    }
    l
}

fn series_zeta(c: f64) -> f64 {
    let l = series_root(c);
    -l.re / l.norm()
}

#[test]
fn an_interface_in_series_has_the_cubics_damping_and_its_maximum() {
    // the disk on a hub of its own (a short massless shaft), tied in translation to the shaft
    // and in tilt through the interface
    let extra = format!(
        r#"
[[shaft]]
start = {mid:e}
  [[shaft.element]]
  length = 0.01
  od = {D:e}
  material = "massless"
[[interface]]
name = "fit"
stations = [2, 4]
moment_stiffness = {K:e}
moment_damping = 0.0
translational_stiffness = 1e13
"#,
        mid = L / 2.0
    );
    let text = common::jeffcott::jeffcott_text(0.0, 0.0, &extra)
        .replace("station = 2\n    mass", "station = 4\n    mass")
        .replace(&format!("it = {:e}", 0.0), &format!("it = {ID:e}"));
    let m = common::parse(&text);
    assert_eq!(m.disks[0].station, 4);
    // the maximum of the closed form, by a fine scan in log C
    let (mut zmax, mut cmax) = (0.0, 0.0);
    for i in 0..=4000 {
        let c = 10f64.powf(-1.0 + 6.0 * i as f64 / 4000.0);
        let z = series_zeta(c);
        if z > zmax {
            (zmax, cmax) = (z, c);
        }
    }
    let f0 = (tilt_stiffness() * K / (tilt_stiffness() + K) / ID).sqrt() / (2.0 * std::f64::consts::PI);
    let r = modal_damping(&m, "fit", &target(f0, 0.5 * zmax)).unwrap();
    common::assert_rel(r.mode_frequency_hz, f0, 1e-6, "the undamped series tilt mode");
    common::assert_rel(r.max_damping_ratio, zmax, 1e-5, "the largest ζ");
    common::assert_rel(r.max_at, cmax, 2e-2, "where it is (the scan's step is 0.35 %, ζ flat there)");
    assert_eq!(r.solutions.len(), 2, "one on each side of the maximum: {r:#?}");
    for s in &r.solutions {
        common::assert_rel(series_zeta(s.moment_damping), 0.5 * zmax, 1e-5, &format!("ζ of the closed form at C = {}", s.moment_damping));
        let l = series_root(s.moment_damping);
        common::assert_rel(s.frequency_hz, l.im / (2.0 * std::f64::consts::PI), 1e-6, "the damped frequency");
    }
    // eq. 1's first order is the slope at C = 0: exact for small ζ, low by the curve's bend
    let small = modal_damping(&m, "fit", &target(f0, 1e-3 * zmax)).unwrap();
    common::assert_rel(small.first_order.unwrap(), small.solutions[0].moment_damping, 1e-2, "eq. 1 for a small ζ");
    // out of reach: the most the interface can give, and no solution
    let far = modal_damping(&m, "fit", &target(f0, 1.5 * zmax)).unwrap();
    assert!(far.solutions.is_empty() && far.notes.iter().any(|n| n.contains("the most this interface gives")), "{far:#?}");
}

#[test]
fn the_command_line_takes_a_log_dec_and_refuses_both() {
    let args = ["modal-damping", "examples/jafri/single_disk_loose.toml", "--connection", "fit", "--frequency", "128", "--free-free", "--json"];
    let with = |extra: &[&str]| common::whirl(&[&args[..], extra].concat());
    let z = with(&["--damping-ratio", "0.016"]);
    let d = with(&["--log-dec", &format!("{}", whirl::analysis::modes::log_dec(0.016))]);
    assert!(z.status.success() && d.status.success(), "{}", common::stderr(&z));
    let (jz, jd) = (common::json(&z), common::json(&d));
    let c = |j: &serde_json::Value| j["solutions"][0]["moment_damping"].as_f64().unwrap();
    common::assert_rel(c(&jd), c(&jz), 1e-9, "the same C from ζ and from its log dec");
    let both = with(&["--damping-ratio", "0.016", "--log-dec", "0.1"]);
    assert!(!both.status.success() && common::stderr(&both).contains("--damping-ratio/--log-dec"), "{}", common::stderr(&both));
    let wrong =
        common::whirl(&["modal-damping", "examples/jafri/single_disk_loose.toml", "--connection", "free-end", "--frequency", "128", "--damping-ratio", "0.01"]);
    assert!(!wrong.status.success() && common::stderr(&wrong).contains("free-end"), "{}", common::stderr(&wrong));
}
