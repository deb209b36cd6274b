//! `whirl update` against closed forms: the Jeffcott rotor of the analytic tests (a disk at the
//! middle of a massless clamped Euler–Bernoulli shaft, k = 192EI/L³, kθ = 16EI/L) on a bearing
//! at the disk, whose x and y modes are `ω = √((k + k_b)/M)`, `ζ = c_b/(2√((k + k_b)M))` and whose
//! tilt mode is `√(kθ/I_d)` (the damped frequencies `ω√(1 − ζ²)`): measured values made from chosen bearing coefficients are fitted
//! back from other starting values; two bearings in parallel that only their sum can tell
//! apart are reported undetermined; the beam theory the data were made with is chosen.
mod common;

use std::f64::consts::PI;
use std::path::Path;

use common::jeffcott::{ID, M, ei, jeffcott_text, tilt_stiffness};
use whirl::update::update;

const KXX: f64 = 2.0e5;
const KYY: f64 = 5.0e5;
const CXX: f64 = 300.0;

fn k_shaft() -> f64 {
    192.0 * ei() / common::jeffcott::L.powi(3)
}

/// The x mode's damped frequency (Hz) and ζ, the y mode's damped frequency (a bearing's `cyy`
/// left out is its `cxx`), the tilt mode's frequency.
fn measured() -> (f64, f64, f64, f64) {
    let damped = |k: f64| {
        let z = CXX / (2.0 * (k * M).sqrt());
        ((k / M).sqrt() * (1.0 - z * z).sqrt() / (2.0 * PI), z)
    };
    let ((fx, zx), (fy, _)) = (damped(k_shaft() + KXX), damped(k_shaft() + KYY));
    (fx, zx, fy, (tilt_stiffness() / ID).sqrt() / (2.0 * PI))
}

/// The model with a bearing of `kxx, kyy, cxx` at the disk (and `extra`), as a file's text.
fn model(kxx: f64, kyy: f64, cxx: f64, extra: &str) -> String {
    jeffcott_text(
        ID,
        0.0,
        &format!("[[bearing]]\nname = \"at the disk\"   # the bearing\nstations = [2, 0]\nkxx = {kxx:e}\nkyy = {kyy:e}\ncxx = {cxx:e}\n{extra}"),
    )
}

fn targets() -> String {
    let (fx, zx, fy, ft) = measured();
    format!(
        r#"
[[target]]
kind = "frequency"
name = "x mode"
value = {fx:e}
uncertainty = 1e-4
[[target]]
kind = "damping_ratio"
name = "x mode damping"
value = {zx:e}
uncertainty = 1e-5
near_hz = {fx:e}
[[target]]
kind = "frequency"
name = "y mode"
value = {fy:e}
uncertainty = 1e-4
[[target]]
kind = "frequency"
name = "tilt mode"
value = {ft:e}
uncertainty = 1e-4
"#
    )
}

/// The bearing's kxx, kyy and cxx as parameters.
const BEARING: &str = "[[parameter]]\npath = \"bearing.0.kxx\"\nmin = 1e4\nmax = 1e7\n[[parameter]]\npath = \"bearing.0.kyy\"\nmin = 1e4\nmax = 1e7\n[[parameter]]\npath = \"bearing.0.cxx\"\nmin = 1.0\nmax = 1e4\n";

fn problem(base: &str, file: &str) -> whirl::update::Problem {
    whirl::io::update_file::parse(Path::new("base.toml"), base, Path::new("update.toml"), file).unwrap()
}

#[test]
fn bearing_coefficients_are_fitted_back() {
    let base = model(1e5, 1e6, 100.0, "");
    let file = format!("[update]\nstarts = 2\n{BEARING}{}", targets());
    let r = update(&problem(&base, &file)).unwrap();
    for (p, want) in r.parameters.iter().zip([KXX, KYY, CXX]) {
        common::assert_rel(p.value, want, 1e-5, &p.name);
        assert!(p.std > 0.0 && p.std < 1e-3 * want, "{}: std {}", p.name, p.std);
    }
    assert!(r.chi2 < 1e-6 && r.undetermined.is_empty(), "{r:#?}");
    assert_eq!(r.degrees_of_freedom, 1);
}

#[test]
fn two_bearings_in_parallel_are_undetermined_apart() {
    // a second bearing at the disk: only kxx + kxx₂ is measured
    let base = model(1e5, KYY, CXX, "[[bearing]]\nname = \"twin\"\nstations = [2, 0]\nkxx = 5e4\nkyy = 0.0\n");
    let file = format!(
        "[[parameter]]\npath = \"bearing.0.kxx\"\nmin = 1e4\nmax = 1e6\n[[parameter]]\npath = \"bearing.1.kxx\"\nmin = 1e4\nmax = 1e6\nscale = \"linear\"\n{}",
        targets()
    );
    let r = update(&problem(&base, &file)).unwrap();
    let sum = r.parameters[0].value + r.parameters[1].value;
    common::assert_rel(sum, KXX, 1e-5, "the sum of the twins");
    assert_eq!(r.undetermined.len(), 1, "{r:#?}");
    let u = &r.undetermined[0];
    assert_eq!(u.combination.len(), 2, "both twins in the undetermined direction: {u:?}");
    assert!(r.correlation[0][1] < -0.99, "the twins trade off: {:?}", r.correlation);
}

#[test]
fn the_beam_theory_the_data_were_made_with_is_chosen() {
    let base = model(1e5, 1e6, 100.0, "");
    let file = format!("[update]\nstarts = 1\n[[choice]]\npath = \"shaft.0.beam\"\nvalues = [\"timoshenko\", \"euler-bernoulli\"]\n{BEARING}{}", targets());
    let r = update(&problem(&base, &file)).unwrap();
    assert_eq!(r.choices, [("shaft.0.beam".to_string(), "\"euler-bernoulli\"".to_string())], "{r:#?}");
    let chi = |v: &str| r.combinations.iter().find(|c| c.choices[0].1.contains(v)).unwrap().chi2.unwrap();
    assert!(chi("euler") < 1e-6 && chi("timoshenko") > 1e2 * chi("euler").max(1e-9), "{:?}", r.combinations);
}

#[test]
fn the_command_line_writes_the_updated_model_with_its_comments() {
    let dir = common::Scratch::new("update");
    let (base, file, out) = (dir.join("base.toml"), dir.join("update.toml"), dir.join("updated.toml"));
    std::fs::write(&base, model(1e5, 1e6, 100.0, "")).unwrap();
    std::fs::write(&file, format!("{BEARING}{}", targets())).unwrap();
    let o = common::whirl(&["update", base.to_str().unwrap(), file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j = common::json(&o);
    common::assert_rel(j["parameters"][0]["value"].as_f64().unwrap(), KXX, 1e-5, "kxx in the JSON");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("# the bearing"), "the base file's comments are kept:\n{text}");
    let m = common::parse(&text);
    let back = whirl::assembly::System::new(&m).unwrap();
    let modes = whirl::analysis::modes::analyze(&back, 0.0, Default::default()).unwrap();
    common::assert_rel(modes.modes[0].frequency_hz, measured().0, 1e-6, "the updated model's x mode");
    // a bad target kind names the file and line
    std::fs::write(&file, "[[parameter]]\npath = \"bearing.0.kxx\"\nmin = 1e4\nmax = 1e7\n[[target]]\nkind = \"mode\"\nvalue = 1.0\nuncertainty = 0.1\n")
        .unwrap();
    let o = common::whirl(&["update", base.to_str().unwrap(), file.to_str().unwrap()]);
    let e = common::stderr(&o);
    assert!(!o.status.success() && e.contains("update.toml:5") && e.contains("valid kinds"), "{e}");
}

#[test]
fn a_choice_of_named_options_picks_the_one_the_data_were_made_with() {
    let base = model(1e5, 1e6, 100.0, "");
    let file = format!(
        "[[choice]]\nname = \"y support\"\noptions = [{{ name = \"soft\", set = {{ \"bearing.0.kyy\" = 1e5 }} }}, {{ name = \"as built\", set = {{ \"bearing.0.kyy\" = {KYY:e} }} }}]\n[[parameter]]\npath = \"bearing.0.kxx\"\nmin = 1e4\nmax = 1e7\n[[parameter]]\npath = \"bearing.0.cxx\"\nmin = 1.0\nmax = 1e4\nstart = 250.0\n{}",
        targets()
    );
    let r = update(&problem(&base, &file)).unwrap();
    assert_eq!(r.choices, [("y support".to_string(), "as built".to_string())], "{:?}", r.combinations);
    assert!(r.chi2 < 1e-6 && r.combinations[0].chi2.unwrap() > 1e3, "{:?}", r.combinations);
    common::assert_rel(r.parameters[0].value, KXX, 1e-5, "kxx");
    let bad = whirl::io::update_file::parse(
        Path::new("b.toml"),
        &base,
        Path::new("u.toml"),
        &format!("[[parameter]]\npath = \"bearing.0.cxx\"\nmin = 1.0\nmax = 10.0\nstart = 50.0\n{}", targets()),
    );
    assert!(bad.unwrap_err().to_string().contains("start = 50"), "a start outside the bounds is refused");
}

/// The unbalance response's peak on an isotropic bearing (its `kyy`, `cyy` left out are `kxx`,
/// `cxx`): at `ω_n/√(1 − 2ζ²)` with the amplitude `m e / (M 2ζ√(1 − ζ²))` (the displacement
/// response to a force `m e ω²`), k and c fitted back from both.
#[test]
fn the_unbalance_response_peak_gives_stiffness_and_damping() {
    let me = 1e-4;
    let k = k_shaft() + KXX;
    let z = CXX / (2.0 * (k * M).sqrt());
    let rpm = 60.0 / (2.0 * PI) * (k / M).sqrt() / (1.0 - 2.0 * z * z).sqrt();
    let amp = me / (M * 2.0 * z * (1.0 - z * z).sqrt());
    let base = jeffcott_text(ID, 0.0, "[[bearing]]\nstations = [2, 0]\nkxx = 1e5\ncxx = 100.0\n");
    let file = format!(
        "[[parameter]]\npath = \"bearing.0.kxx\"\nmin = 1e4\nmax = 1e7\n[[parameter]]\npath = \"bearing.0.cxx\"\nmin = 1.0\nmax = 1e4\n\
         [[target]]\nkind = \"response_peak\"\nvalue = {rpm:e}\nuncertainty = 0.01\nunbalance = [2, {me:e}, 0.0]\nprobe = 2\nspeeds = \"500:4000:20\"\n\
         [[target]]\nkind = \"response_peak_amplitude\"\nvalue = {amp:e}\nuncertainty = {:e}\nunbalance = [2, {me:e}, 0.0]\nprobe = 2\nspeeds = \"500:4000:20\"\n",
        1e-5 * amp
    );
    let r = update(&problem(&base, &file)).unwrap();
    common::assert_rel(r.parameters[0].value, KXX, 1e-5, "kxx from the peak");
    common::assert_rel(r.parameters[1].value, CXX, 1e-4, "cxx from the peak's height");
}

/// One parameter and one target make a root: the bearing's kxx from the x mode's frequency
/// alone, found from another start to a hundredth of the target's uncertainty, with the
/// sensitivity of the closed form `f = √(k/M − c²/4M²)/2π`, `df/dk = 1/(8π²Mf)`.
#[test]
fn one_parameter_and_one_target_is_a_root() {
    let base = model(1e5, 1e6, CXX, "");
    let (fx, ..) = measured();
    let file = format!(
        "[[parameter]]\npath = \"bearing.0.kxx\"\nmin = 1e4\nmax = 1e7\n[[target]]\nkind = \"frequency\"\nname = \"x mode\"\nvalue = {fx:e}\nuncertainty = 1e-3\n"
    );
    let r = update(&problem(&base, &file)).unwrap();
    assert!(r.targets[0].normalized_residual.abs() <= whirl::update::ROOT_TOLERANCE, "{r:#?}");
    common::assert_rel(r.parameters[0].value, KXX, 1e-5, "kxx");
    let dfdk = 1.0 / (8.0 * PI * PI * M * fx);
    common::assert_rel(r.sensitivity[0][0], dfdk, 1e-3, "df/dkxx");
    assert!(r.evaluations < 20, "{} evaluations", r.evaluations);
}

/// A built model's parameters are an interface's moment coefficients; anything else is refused
/// by name.
#[test]
fn a_built_model_takes_moment_coefficients_of_an_interface() {
    use whirl::update::{Base, Parameter, Problem, Scale, Search, Target, TargetKind};
    let m = common::load("examples/jafri/single_disk_loose.toml");
    let p = |path: &str| Problem {
        base: Base::Built(m.clone()),
        units: whirl::units::UnitSystem::Si,
        parameters: vec![Parameter { path: path.into(), name: "C".into(), min: 1e3, max: 1e6, scale: Scale::Log, start: None }],
        choices: Vec::new(),
        targets: vec![Target {
            name: "threshold".into(),
            set: Vec::new(),
            kind: TargetKind::Threshold(Search { range: (0.0, 15000.0), step: 100.0 }),
            value: 5800.0,
            uncertainty: 1.0,
        }],
        starts: 1,
        max_iterations: 40,
        root_tolerance: 0.5,
    };
    let e = update(&p("connection.coupling-end.moment_damping")).unwrap_err().to_string();
    assert!(e.contains("coupling-end") && e.contains("without a moment damping"), "{e}");
    let e = update(&p("bearing.0.kxx")).unwrap_err().to_string();
    assert!(e.contains("connection.KEY.moment_damping"), "{e}");
    // the calibration's own problem: the root C for 5800 rpm, checked by an independent threshold search
    let r = update(&p("connection.6-14.moment_damping")).unwrap();
    let mut fitted = m.clone();
    let i = fitted.connection_index("6-14").unwrap();
    let (_, k) = fitted.connections[i].law.moment_coefficients().unwrap();
    fitted.connections[i].law = fitted.connections[i].law.with_moment_coefficients(r.parameters[0].value, k).unwrap();
    let sys = whirl::assembly::System::new(&fitted).unwrap();
    let t = whirl::analysis::threshold::threshold(&sys, &whirl::analysis::threshold::ThresholdSettings::new(0.0, 15000.0)).unwrap();
    assert!((t.threshold_rpm.unwrap() - 5800.0).abs() <= 0.5, "{:?}", t.threshold_rpm);
}
