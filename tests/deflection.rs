//! Static deflection under gravity with rotating damping against the Jeffcott closed form
//! (Kimball's sideways deflection; Friswell et al. 2010, §3.6): `(k − i c Ω) z = −i m g`, so
//! `|z| = m g/√(k² + c²Ω²)` at `atan(cΩ/k)` from the vertical towards the direction of
//! rotation; viscous shaft damping `C_r = β K` gives `c = β k`, a loss factor η gives `c Ω = η k`.
mod common;

use common::jeffcott::{ID as IT, L, M, ei, jeffcott};

fn check(m: &whirl::Model, angle: impl Fn(f64) -> f64) {
    let k = 192.0 * ei() / L.powi(3);
    let sys = whirl::assembly::System::new(m).unwrap();
    let speeds = [0.0, 1000.0, 5000.0, 20000.0];
    let d = whirl::analysis::deflection::deflection(&sys, &speeds, &[2]).unwrap();
    let s = &d.stations[0];
    for (i, rpm) in speeds.iter().enumerate() {
        let w = whirl::units::rpm_to_rad(*rpm);
        let a = angle(w);
        let mag = M * whirl::units::G0 / k * a.cos();
        common::assert_rel(s.magnitude[i], mag, 1e-9, &format!("magnitude at {rpm} rpm"));
        assert!((s.angle_deg[i] - a.to_degrees()).abs() < 1e-7, "angle at {rpm} rpm: {} vs {}", s.angle_deg[i], a.to_degrees());
    }
}

#[test]
fn viscous_rotating_damping_turns_the_sag_by_atan_beta_omega() {
    let beta = 2e-4;
    check(&jeffcott(IT, beta, ""), |w| (beta * w).atan());
}

#[test]
fn a_loss_factor_turns_the_sag_by_atan_eta_at_every_speed() {
    let eta: f64 = 0.1;
    let text = common::jeffcott::jeffcott_text(IT, 0.0, "").replace("rotating_damping = 0e0", &format!("loss_factor = {eta}"));
    assert!(text.contains("loss_factor"));
    // at rest the shaft does not turn, so the loss factor has no static effect
    check(&common::parse(&text), |w| if w == 0.0 { 0.0 } else { eta.atan() });
}

/// On the command line, with the angle and the sag in the model's units.
#[test]
fn deflection_command() {
    let dir = common::Scratch::new("defl");
    let f = dir.join("j.toml");
    std::fs::write(&f, common::jeffcott::jeffcott_text(IT, 2e-4, "")).unwrap();
    let v = common::json(&common::whirl(&["deflection", f.to_str().unwrap(), "--speeds", "0:10000:2500", "--json"]));
    let a = v["stations"][1]["angle_deg"].as_array().unwrap();
    assert_eq!(a.len(), 5);
    assert!(a[4].as_f64().unwrap() > a[1].as_f64().unwrap(), "the sideways angle grows with speed");
}
