//! The labyrinth gas seal from its geometry (Childs & Scharrer 1986's one-control-volume model;
//! theory manual §3.6).
//!
//! - Against ROSS 3.1.0's `LabyrinthSeal` (an independent implementation of the same model),
//!   side by side on ROSS's own test case (`bench/ross_labyrinth.py` writes the references):
//!   leakage, cavity pressures and the four coefficients at synchronous whirl and at 0.5 and 2
//!   times the speed, teeth interlocking, on the rotor and on the stator. whirl reproduces ROSS's
//!   choices there — cavities at their throats' isentropic temperature, the perturbed shear at
//!   a fixed kinematic viscosity — and its default (cavities back at the inlet's temperature, the
//!   shear at the gas's own viscosity) is compared and its difference stated.
//! - A rigid rotor on the seal alone with its coefficients taken at each mode's own whirl
//!   frequency: the forward mode's eigenvalue solves the characteristic equation with the seal's
//!   impedance at that frequency.
//! - The same seal written in US customary units (psi, °F, in, reyn) gives the same seal.

use std::path::Path;

use whirl::model::law::{CavityTemperature, Gas, LabyrinthSeal, Teeth};

/// ROSS's test seal (`bench/ross_labyrinth.py`): 16 teeth, D 145 mm, Cr 0.3 mm, pitch and tooth
/// height 3.175 mm, tip 0.1524 mm, 308 → 94.3 kPa at 283.15 K, preswirl 0.98; air of M 28.96807
/// (R = 8314/M), γ 1.41, and ROSS's Sutherland fit through its two reference states.
fn ross_seal(teeth_on: Teeth) -> LabyrinthSeal {
    let (t1, t2, m1, m2) = (283.15, 282.60903080958565, 1.7746561138374613e-05, 1.7687886306966975e-05);
    // μ = B T^{3/2}/(T + S) through both points: S = B φ₁ − T₁ with φ = T^{3/2}/μ
    let (p1, p2) = (f64::powf(t1, 1.5) / m1, f64::powf(t2, 1.5) / m2);
    let sutherland = (t2 - t1) / (p2 - p1) * p1 - t1;
    let gas = Gas { gas_constant: 8314.0 / 28.96807, gamma: 1.41, viscosity: m1, reference_temperature: t1, sutherland };
    let mut s = LabyrinthSeal::new(0.0725, 3e-4, 16, (3.175e-3, 3.175e-3, 1.524e-4), teeth_on, (308000.0, 94300.0, 283.15), 0.98, gas);
    s.cavity_temperature = CavityTemperature::Isentropic;
    s.fixed_kinematic_viscosity = true;
    s
}

const SPEED: f64 = 8000.0 * std::f64::consts::PI / 30.0;

/// ROSS 3.1.0 (`bench/ross_labyrinth.py`): (teeth, whirl over speed, kxx, kxy, cxx, cxy).
const ROSS: [(Teeth, f64, [f64; 4]); 5] = [
    (Teeth::Interlocking, 0.5, [-22876.023832162537, 30131.872808882654, 20.49113461643212, 52.478741073183784]),
    (Teeth::Interlocking, 1.0, [-50456.58797187634, 35541.60651449606, 23.825112375903597, 56.255683485760905]),
    (Teeth::Interlocking, 2.0, [-187332.2034051295, 71989.48240038594, 43.664978081706636, 76.84750106163811]),
    (Teeth::Rotor, 1.0, [-61139.27802927179, 33105.783592665946, 25.24697662060232, 71.84804814992168]),
    (Teeth::Stator, 1.0, [-47380.56412728839, 47444.63992742685, 27.0313917351087, 51.29733483526752]),
];

/// ROSS's leakage, kg/s: interlocking, see-through (rotor and stator teeth alike).
const ROSS_LEAKAGE: [f64; 2] = [0.023719116584285112, 0.03101387761855259];

/// ROSS's pressures, Pa, interlocking (its bisection on the flux stops when the outlet's is
/// within 1e-5 of the given one: 94300.57 Pa).
const ROSS_PRESSURE: [f64; 17] = [
    308000.0,
    298424.97428791417,
    288613.7522952778,
    278544.8177379109,
    268193.0374355028,
    257528.72907547664,
    246516.39048360987,
    235112.92504835487,
    223265.09209551223,
    210905.71760112874,
    197947.82653050506,
    184275.0823665056,
    169725.16426436283,
    154058.2648538574,
    136889.73630533845,
    117516.98806881437,
    94300.56972351352,
];

/// With ROSS's modelling choices whirl gives ROSS's leakage and pressures to 1e-5 (the tolerance
/// ROSS stops its flux at) and its coefficients to 2e-6, teeth anywhere and whirl at 0.5, 1 and 2
/// times the speed.
#[test]
fn ross_test_seal_side_by_side() {
    for (teeth, ratio, want) in ROSS {
        let st = ross_seal(teeth).state_at(SPEED, ratio * SPEED).unwrap();
        let got = [st.k_direct, st.k_cross, st.c_direct, st.c_cross];
        for (name, (g, w)) in ["kxx", "kxy", "cxx", "cxy"].iter().zip(got.iter().zip(want)) {
            assert!((g / w - 1.0).abs() < 2e-6, "{teeth:?} at {ratio}× speed: {name} {g} against ROSS {w}");
        }
        let leak = ROSS_LEAKAGE[usize::from(teeth != Teeth::Interlocking)];
        assert!((st.leakage / leak - 1.0).abs() < 1e-5, "{teeth:?}: leakage {} against {leak}", st.leakage);
        assert!(!st.flow.choked);
    }
    let f = ross_seal(Teeth::Interlocking).flow(SPEED).unwrap();
    for (i, (g, w)) in f.pressure.iter().zip(ROSS_PRESSURE).enumerate() {
        assert!((g / w - 1.0).abs() < 1e-5, "station {i}: {g} against {w}");
    }
}

/// whirl's default model against ROSS's choices on the same seal: the shear's density dependence
/// alone moves the coefficients by 0.04–0.13 % (the leakage not at all); with the cavities back
/// at the inlet's temperature as well (whirl's default) K, k, C, c are 8.5, 5.3, 6.0 and 8.8 %
/// smaller and the leakage 5.0 % (the gas warmer, so lighter), as docs/validation.md states.
#[test]
fn the_default_model_against_ross_choices() {
    let ross = ross_seal(Teeth::Interlocking).state(SPEED).unwrap();
    let rel = |a: &whirl::model::law::LabyrinthState, b: &whirl::model::law::LabyrinthState| {
        [(a.k_direct, b.k_direct), (a.k_cross, b.k_cross), (a.c_direct, b.c_direct), (a.c_cross, b.c_cross)].map(|(x, y)| (x / y - 1.0).abs())
    };
    let mut seal = ross_seal(Teeth::Interlocking);
    seal.fixed_kinematic_viscosity = false;
    let shear = seal.state(SPEED).unwrap();
    let d = rel(&shear, &ross);
    assert!(d.iter().all(|x| (3e-4..2e-3).contains(x)), "{d:?}");
    assert!((shear.leakage / ross.leakage - 1.0).abs() < 1e-12);
    seal.cavity_temperature = CavityTemperature::Inlet;
    let inlet = seal.state(SPEED).unwrap();
    let d = rel(&inlet, &ross);
    assert!(d.iter().all(|x| (0.03..0.12).contains(x)), "{d:?}");
    let leak = 1.0 - inlet.leakage / ross.leakage;
    assert!((0.03..0.08).contains(&leak), "{leak}");
    assert!(inlet.flow.temperature.iter().all(|t| *t == 283.15));
}

/// A rigid dumbbell (two 60 kg disks 0.2 m apart on a nearly massless shaft) held by a spring
/// k_b and a labyrinth at each disk, the seals' coefficients taken at each mode's own whirl
/// frequency: its forward translation λ (no tilt, by symmetry) solves
/// `m λ² + (C − ic) λ + K − ik + k_b = 0` per disk, with the law's coefficients at ν = Im λ —
/// the mode sees the seal at its own frequency, not at the running speed.
#[test]
fn a_mode_sees_the_seal_at_its_own_whirl() {
    let seal = |name: &str, station: usize| {
        format!(
            r#"
[[bearing]]
name = "{name}"
stations = [{station}, 0]
[bearing.labyrinth]
diameter = 0.145
radial_clearance = 3e-4
teeth = 16
pitch = 3.175e-3
tooth_height = 3.175e-3
tooth_width = 1.524e-4
teeth_on = "stator"
inlet_pressure = 3.08e6
outlet_pressure = 0.943e6
inlet_temperature = 283.15
preswirl = 0.98
gas = "air"
coefficients = "whirl"
"#
        )
    };
    let mut text = String::from(
        r#"
units = "si"
[[material]]
name = "light"
density = 1e-3
e = 2e11
g = 8e10
[[shaft]]
name = "rotor"
  [[shaft.element]]
  length = 0.2
  od = 0.145
  material = "light"
[[disk]]
station = 1
mass = 60.0
ip = 1.0
it = 1.0
[[disk]]
station = 2
mass = 60.0
ip = 1.0
it = 1.0
[[bearing]]
name = "hold1"
stations = [1, 0]
kxx = 1e6
[[bearing]]
name = "hold2"
stations = [2, 0]
kxx = 1e6
"#,
    );
    text += &seal("seal1", 1);
    text += &seal("seal2", 2);
    let model = whirl::io::model_file::parse(Path::new("dumbbell.toml"), &text).unwrap();
    let sys = whirl::assembly::System::new(&model).unwrap();
    let rpm = 8000.0;
    let res = whirl::analysis::modes::analyze(&sys, rpm, whirl::analysis::modes::ModalOptions::default()).unwrap();
    let law = &model.connections.iter().find(|c| c.name == "seal1").unwrap().law;
    assert!(law.whirl_dependent());
    let shaft_mass = 1e-3 * 0.2 * std::f64::consts::PI * 0.145f64.powi(2) / 4.0;
    let mass = 60.0 + shaft_mass / 2.0;
    let mut checked = 0;
    for m in &res.modes {
        // the translation: station 1's x and y, no tilt
        let (x, tilt) = (m.vector[0][0].hypot(m.vector[0][1]), m.vector[2][0].hypot(m.vector[2][1]));
        if m.whirl != whirl::analysis::modes::Whirl::Forward || tilt > 1e-6 * x {
            continue;
        }
        let lambda = faer::c64::new(m.eigenvalue[0], m.eigenvalue[1]);
        let ctx = whirl::model::law::LinearContext { rpm, spin: SPEED, whirl: Some(lambda.im), undamped: false, amplitude: None };
        let co = law.linear(&ctx);
        let k = faer::c64::new(co.k[0][0] + 1e6, -co.k[0][1]);
        let c = faer::c64::new(co.c[0][0], -co.c[0][1]);
        let residual = lambda * lambda * mass + c * lambda + k;
        assert!(residual.norm() < 1e-6 * k.norm(), "{} Hz: residual {residual:?} of {k:?}", m.frequency_hz);
        // and not at the running speed: the seal's coefficients there would not solve it
        let sync = law.linear(&whirl::model::law::LinearContext { whirl: None, ..ctx });
        let ks = faer::c64::new(sync.k[0][0] + 1e6, -sync.k[0][1]);
        let cs = faer::c64::new(sync.c[0][0], -sync.c[0][1]);
        assert!((lambda * lambda * mass + cs * lambda + ks).norm() > 1e-3 * k.norm());
        checked += 1;
    }
    assert_eq!(checked, 1, "{:?}", res.modes.iter().map(|m| (m.frequency_hz, m.whirl)).collect::<Vec<_>>());
}

/// The same seal in US customary units: psi, °F, in, reyn.
#[test]
fn us_units_give_the_same_seal() {
    let si = r#"
units = "si"
[[material]]
name = "steel"
density = 7800.0
e = 2e11
g = 8e10
[[shaft]]
name = "rotor"
  [[shaft.element]]
  length = 0.5
  od = 0.1
  material = "steel"
[[bearing]]
name = "a"
stations = [1, 0]
kxx = 1e7
[[bearing]]
name = "b"
stations = [2, 0]
kxx = 1e7
[[bearing]]
name = "seal"
stations = [2, 0]
[bearing.labyrinth]
diameter = 0.145
radial_clearance = 3e-4
teeth = 12
pitch = 3.175e-3
tooth_height = 3.175e-3
tooth_width = 1.524e-4
teeth_on = "rotor"
inlet_pressure = 1.0e6
outlet_pressure = 3.0e5
inlet_temperature = 300.0
preswirl = 0.5
molar_mass = 28.97
gamma = 1.4
viscosity = 1.85e-5
sutherland = 110.4
cavity_temperature = "isentropic"
"#;
    let inch: f64 = 0.0254;
    let psi = 4.448_221_615_260_5 / (inch * inch);
    let reyn = psi;
    let us = si
        .replace("units = \"si\"", "units = \"us\"")
        .replace("e = 2e11", &format!("e = {}", 2e11 / psi))
        .replace("g = 8e10", &format!("g = {}", 8e10 / psi))
        .replace("density = 7800.0", &format!("density = {}", 7800.0 / (4.448_221_615_260_5 / inch / inch.powi(3))))
        .replace("length = 0.5", &format!("length = {}", 0.5 / inch))
        .replace("od = 0.1", &format!("od = {}", 0.1 / inch))
        .replace("kxx = 1e7", &format!("kxx = {}", 1e7 / (4.448_221_615_260_5 / inch)))
        .replace("diameter = 0.145", &format!("diameter = {}", 0.145 / inch))
        .replace("radial_clearance = 3e-4", &format!("radial_clearance = {}", 3e-4 / inch))
        .replace("pitch = 3.175e-3", "pitch = 0.125")
        .replace("tooth_height = 3.175e-3", "tooth_height = 0.125")
        .replace("tooth_width = 1.524e-4", "tooth_width = 0.006")
        .replace("inlet_pressure = 1.0e6", &format!("inlet_pressure = {}", 1.0e6 / psi))
        .replace("outlet_pressure = 3.0e5", &format!("outlet_pressure = {}", 3.0e5 / psi))
        .replace("inlet_temperature = 300.0", &format!("inlet_temperature = {}", (300.0 - 273.15) * 1.8 + 32.0))
        .replace("viscosity = 1.85e-5", &format!("viscosity = {}", 1.85e-5 / reyn))
        .replace("sutherland = 110.4", &format!("sutherland = {}", 110.4 * 1.8));
    let a = whirl::io::model_file::parse(Path::new("si.toml"), si).unwrap();
    let b = whirl::io::model_file::parse(Path::new("us.toml"), &us).unwrap();
    let state = |m: &whirl::Model| {
        let c = m.connections.iter().find(|c| c.name == "seal").unwrap();
        c.law.labyrinth_state(SPEED).unwrap().unwrap()
    };
    let (x, y) = (state(&a), state(&b));
    for (p, q) in [(x.k_direct, y.k_direct), (x.k_cross, y.k_cross), (x.c_direct, y.c_direct), (x.c_cross, y.c_cross), (x.leakage, y.leakage)] {
        assert!((p / q - 1.0).abs() < 1e-9, "{p} {q}");
    }
    assert!(x.flow.temperature.last().unwrap() < &300.0);
}

/// A bad labyrinth is refused naming the file, the line and what would be valid.
#[test]
fn bad_labyrinths_are_refused_by_line() {
    const BASE: &str = include_str!("../examples/seals/compressor_labyrinth.toml");
    let cases = [
        ("teeth_on = \"stator\"", "teeth_on = \"casing\"", "teeth_on", "\"stator\", \"rotor\" and \"both\""),
        ("teeth = 20", "teeth = 1", "teeth = 1", "at least 2 teeth"),
        ("outlet_pressure = 4e6", "outlet_pressure = 13e6", "outlet_pressure", "below inlet_pressure"),
        ("tooth_width = 2e-4", "tooth_width = 5e-3", "tooth_width", "less than the pitch"),
        ("gamma = 1.3", "gamma = 0.9", "gamma", "(1, 5/3]"),
        ("molar_mass = 18.0           # a natural gas, kg/kmol", "", "[bearing.labyrinth]", "needs molar_mass"),
        (
            "viscosity = 1.2e-5          # at the inlet temperature, Pa·s",
            "viscosity = 1.2e-5\ncavity_temperature = \"isentropic\"",
            "cavity_temperature",
            "sutherland",
        ),
        ("viscosity = 1.2e-5          # at the inlet temperature, Pa·s", "viscosity = 1.2e-5\ngas = \"air\"", "molar_mass", "leave them out"),
        ("viscosity = 1.2e-5          # at the inlet temperature, Pa·s", "viscosity = 1.2e-5\ncoefficients = \"mode\"", "coefficients", "\"synchronous\""),
        ("inlet_temperature = 350.0", "inlet_temperature = -3.0", "inlet_temperature", "absolute zero"),
        ("stations = [7, 0]", "stations = [7, 0]\nkxx = 1e6", "[bearing.labyrinth]", "leave out kxx"),
    ];
    for (from, to, line_of, needle) in cases {
        assert!(BASE.contains(from), "test setup: '{from}' not in the example");
        let text = BASE.replacen(from, to, 1);
        let err = whirl::io::model_file::parse(Path::new("model.toml"), &text).expect_err(&format!("'{to}' must be refused"));
        let want = text.lines().position(|l| l.contains(line_of)).expect("line marker") + 1;
        let msg = err.to_string();
        assert!(msg.starts_with(&format!("model.toml:{want}:")), "{to}: expected line {want}: {msg}");
        assert!(msg.contains(needle), "{to}: message should mention '{needle}': {msg}");
    }
}
