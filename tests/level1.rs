//! API Level I screen against the Jeffcott rotor with applied cross-coupling, where everything is
//! in closed form: the forward root of `m s² + c s + k − i Q = 0`, its log decrement
//! `δ = −2π Re s/Im s`, and the zero-log-dec cross-coupling `Q_0 = c √(k/m)`.
mod common;

use common::jeffcott::{ID as IT, L, M, ei, jeffcott};

#[test]
fn level1_on_the_jeffcott_rotor_matches_the_closed_form() {
    let c = 80.0;
    let m = jeffcott(IT, 0.0, &format!("[[connection]]\nname = \"external\"\nstations = [2, 0]\nc = {{ xx = {c:e}, yy = {c:e}, axax = 5.0, ayay = 5.0 }}\n"));
    let k = 192.0 * ei() / L.powi(3);
    let stage = whirl::analysis::level1::Stage {
        station: 2,
        power: 2.0e5,
        diameter: 0.25,
        height: 0.01,
        density_ratio: 1.3,
        kind: whirl::analysis::level1::StageKind::Centrifugal,
    };
    let rpm = 3000.0;
    let r = whirl::analysis::level1::level1(&m, rpm, &[stage]).unwrap();
    // the anticipated cross-coupling of the formula, in its own SI units (kW, mm, kN/mm)
    let qa = 200.0 * 3.0 * 9.55 / (250.0 * 10.0 * rpm) * 1.3 * 1e6;
    common::assert_rel(r.q_a, qa, 1e-12, "Q_A");
    let delta = |q: f64| {
        // forward root: s = (−c + √(c² − 4M(k − iQ)))/(2M), the one with Im s > 0
        let (re, im) = (c * c - 4.0 * M * k, 4.0 * M * q);
        let (mag, arg) = (re.hypot(im).sqrt(), 0.5 * im.atan2(re));
        let (sr, si) = (mag * arg.cos(), mag * arg.sin());
        let (s_re, s_im) = ((-c + sr) / (2.0 * M), si / (2.0 * M));
        -2.0 * std::f64::consts::PI * s_re / s_im
    };
    common::assert_rel(r.log_dec_0, delta(0.0), 1e-6, "log dec without cross-coupling");
    common::assert_rel(r.log_dec_a, delta(qa), 1e-6, "log dec at Q_A");
    common::assert_rel(r.q_0.unwrap(), c * (k / M).sqrt(), 1e-6, "Q_0 = c ω_n");
    assert_eq!(r.passes, delta(qa) >= 0.1 && c * (k / M).sqrt() / qa >= 2.0);
}

#[test]
fn level1_command() {
    let f = common::root().join("examples/friswell_5_9_5.toml");
    let v = common::json(&common::whirl(&["level1", f.to_str().unwrap(), "--speed", "4000", "--stage", "3:2000:0.3:0.02:1.5", "--json"]));
    assert!(v["q_a"].as_f64().unwrap() > 0.0);
    assert!(v["q_0"].as_f64().unwrap() > v["q_a"].as_f64().unwrap());
    assert!(v["passes"].is_boolean());
    let out = common::whirl(&["level1", f.to_str().unwrap(), "--speed", "4000", "--stage", "3:2000:0.3"]);
    assert_eq!(out.status.code(), Some(2));
}
