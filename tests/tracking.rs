//! Campbell mode tracking through a frequency crossing, against the analytic frequencies of
//! two uncoupled systems on one station: a rigid disk translating on anisotropic bearings
//! (ω = √(k/m), constant) and the same disk tilting on anisotropic moment springs with
//! gyroscopic coupling, whose roots solve
//! `It² ω⁴ − (It (kθx + kθy) + Ip² Ω²) ω² + kθx kθy = 0` (Friswell et al. 2010, §3.5).
//! The forward tilt mode rises through both translation frequencies: matching modes by nearest
//! frequency (or by sorted order) swaps them there; matching by shape (MAC) must not.
mod common;

const MODEL: &str = r#"
units = "si"
[[material]]
name = "void"
density = 0
e = 2e11
nu = 0.3
[[shaft]]
  [[shaft.element]]
  length = 0.1
  od = 0.05
  material = "void"
[[disk]]
station = 1
mass = 10.0
ip = 0.2
it = 0.1
[[tie]]
stations = [2, 1]
[[bearing]]
stations = [1, 0]
kxx = 1.0e6
kyy = 1.44e6
[[connection]]
stations = [1, 0]
k = { axax = 2.0e3, ayay = 3.0e3 }
"#;

/// The two tilt frequencies (rad/s) at spin Ω (rad/s): (backward, forward).
fn tilt(omega: f64) -> (f64, f64) {
    let (it, ip, kx, ky) = (0.1, 0.2, 2.0e3, 3.0e3);
    let b = it * (kx + ky) + ip * ip * omega * omega;
    let d = (b * b - 4.0 * it * it * kx * ky).sqrt();
    (((b - d) / (2.0 * it * it)).sqrt(), ((b + d) / (2.0 * it * it)).sqrt())
}

#[test]
fn mac_tracking_follows_each_mode_through_the_crossings() {
    let m = common::parse(MODEL);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let speeds: Vec<f64> = (0..=80).map(|k| 50.0 * k as f64).collect();
    let c = whirl::analysis::campbell::campbell(&sys, &speeds, 4, Default::default()).unwrap();
    let hz = |w: f64| w / (2.0 * std::f64::consts::PI);
    let (wx, wy) = ((1.0e6f64 / 10.0).sqrt(), (1.44e6f64 / 10.0).sqrt());
    // at 0 rpm, by frequency: tilt about x, tilt about y, translation x, translation y
    let mut crossed = 0;
    for (k, &rpm) in speeds.iter().enumerate() {
        let om = whirl::units::rpm_to_rad(rpm);
        let (b, f) = tilt(om);
        common::assert_rel(c.modes[0].frequency_hz[k], hz(b), 1e-6, &format!("backward tilt at {rpm} rpm"));
        common::assert_rel(c.modes[1].frequency_hz[k], hz(f), 1e-6, &format!("forward tilt at {rpm} rpm"));
        common::assert_rel(c.modes[2].frequency_hz[k], hz(wx), 1e-6, &format!("x translation at {rpm} rpm"));
        common::assert_rel(c.modes[3].frequency_hz[k], hz(wy), 1e-6, &format!("y translation at {rpm} rpm"));
        if f > wy {
            crossed += 1;
        }
    }
    // the forward tilt really does pass both translation frequencies in the sweep
    assert!(crossed > 10, "the test rotor must cross: {crossed} speeds above ω_y");
    assert_eq!(c.modes[1].whirl.last(), Some(&whirl::analysis::modes::Whirl::Forward));
    assert_eq!(c.modes[0].whirl.last(), Some(&whirl::analysis::modes::Whirl::Backward));
}
