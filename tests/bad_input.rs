//! Every kind of bad input gives an error that names the file, the line and column, and what
//! would be valid — never a panic. Each case mutates a valid model.
mod common;
use std::path::Path;

const BASE: &str = include_str!("../examples/friswell_5_9_1.toml");

/// Apply `from → to` to the base model, parse, and check the error's line and message.
fn bad(from: &str, to: &str, line_of: &str, needle: &str) {
    assert!(BASE.contains(from), "test setup: '{from}' not in the base model");
    let text = BASE.replacen(from, to, 1);
    let err = whirl::io::model_file::parse(Path::new("model.toml"), &text).expect_err(&format!("'{to}' must be refused"));
    let want_line = text.lines().position(|l| l.contains(line_of)).expect("line marker") + 1;
    let msg = err.to_string();
    assert!(msg.starts_with(&format!("model.toml:{want_line}:")), "expected line {want_line}: {msg}");
    assert!(msg.contains(needle), "message should mention '{needle}': {msg}");
}

#[test]
fn unknown_key() {
    bad("od = 0.05\n", "od = 0.05\n  diameter = 3\n", "diameter = 3", "unknown field `diameter`");
}

#[test]
fn wrong_type() {
    bad("length = 0.25", "length = \"long\"", "length = \"long\"", "invalid type");
}

#[test]
fn missing_field() {
    bad("  length = 0.25\n", "", "[[shaft.element]]", "missing field `length`");
}

#[test]
fn station_that_does_not_exist() {
    bad("stations = [7, 0]", "stations = [9, 0]", "stations = [9, 0]", "station 9 does not exist; valid stations are 1..7");
}

#[test]
fn connection_to_itself() {
    bad("stations = [7, 0]", "stations = [7, 7]", "stations = [7, 7]", "from station 7 to itself");
}

#[test]
fn non_positive_length() {
    bad("length = 0.25", "length = -0.25", "length = -0.25", "must be a positive number");
}

#[test]
fn non_positive_diameter() {
    bad("od = 0.05", "od = 0.0", "od = 0.0", "must be a positive number");
}

#[test]
fn inner_diameter_not_below_outer() {
    bad("od = 0.05\n", "od = 0.05\n  bore = 0.06\n", "[[shaft.element]]", "bore must be smaller than the outer diameter");
    // the deprecated spelling is read the same way
    bad("od = 0.05\n", "od = 0.05\n  id = 0.06\n", "[[shaft.element]]", "bore must be smaller than the outer diameter");
    bad("od = 0.05\n", "od = 0.05\n  id = 0.01\n  bore = 0.01\n", "id = 0.01", "not both bore and its old name id");
}

/// Renamed keys still work, leave a note that names the line, and give the same model.
#[test]
fn deprecated_keys_are_read_with_a_note() {
    let new = BASE.replacen("od = 0.05\n", "od = 0.05\n  bore = 0.01\n", 1);
    let old = BASE.replacen("od = 0.05\n", "od = 0.05\n  id = 0.01\n", 1);
    let a = whirl::io::model_file::parse(Path::new("model.toml"), &new).unwrap();
    let b = whirl::io::model_file::parse(Path::new("model.toml"), &old).unwrap();
    assert!(a.notes.is_empty());
    let line = old.lines().position(|l| l.contains("id = 0.01")).unwrap() + 1;
    assert_eq!(b.notes.len(), 1);
    assert!(b.notes[0].contains(&format!("model.toml:{line}:")) && b.notes[0].contains("write `bore`"), "{}", b.notes[0]);
    assert_eq!(a.elements[0].bore, b.elements[0].bore);
    assert_eq!(a.elements[0].bore.0, 0.01);
}

#[test]
fn speed_table_not_increasing() {
    bad(
        "kxx = 1e6\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "speeds_rpm = [0, 3000, 2000]\nkxx = [1e6, 1e6, 1e6]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "speeds_rpm = [0, 3000, 2000]",
        "strictly increasing",
    );
}

#[test]
fn table_length_mismatch() {
    bad(
        "kxx = 1e6\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "speeds_rpm = [0, 3000]\nkxx = [1e6]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "kxx = [1e6]",
        "one value per speed",
    );
}

#[test]
fn unconstrained_rigid_body_mode() {
    // without the right bearing the rotor can pivot about the left one
    bad("[[bearing]]\nname = \"right\"\nstations = [7, 0]\nkxx = 1e6\nkyy = 1e6\n", "", "[[shaft]]", "unconstrained rigid-body mode");
}

#[test]
fn unknown_material() {
    bad("material = \"steel\"\n  repeat", "material = \"stel\"\n  repeat", "material = \"stel\"", "defined materials: [steel]");
}

#[test]
fn poisson_out_of_range() {
    bad("g = 81.2e9", "nu = 0.6", "nu = 0.6", "(−1, 0.5)");
}

#[test]
fn unknown_units() {
    bad("units = \"si\"", "units = \"metric\"", "units = \"metric\"", "\"si\" and \"us\"");
}

#[test]
fn cli_exits_nonzero_with_the_place() {
    let dir = common::Scratch::new("bad");
    let f = dir.join("bad.toml");
    std::fs::write(&f, BASE.replacen("stations = [7, 0]", "stations = [70, 0]", 1)).unwrap();
    let out = common::whirl(&["modes", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = common::stderr(&out);
    assert!(err.contains("bad.toml:") && err.contains("station 70 does not exist"), "{err}");
    let out = common::whirl(&["modes", "/nonexistent/model.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("cannot read the model file"));
}

#[test]
fn negative_loss_factor_and_interface_models() {
    bad("name = \"rotor\"\n", "name = \"rotor\"\nloss_factor = -0.1\n", "loss_factor = -0.1", "must be zero or positive");
    let with_fit = BASE.to_string() + "\n[[interface]]\nstations = [3, 4]\nmodel = \"coulomb\"\nfriction_moment = 2.0\nmoment_damping = 1.0\n";
    let e = whirl::io::model_file::parse(Path::new("model.toml"), &with_fit).unwrap_err().to_string();
    let line = with_fit.lines().position(|l| l.contains("moment_damping")).unwrap() + 1;
    assert!(e.contains("moment_damping does not belong to model = \"coulomb\"") && e.starts_with(&format!("model.toml:{line}:")), "{e}");
    let slip = BASE.to_string() + "\n[[interface]]\nstations = [3, 4]\nmodel = \"stick-slip\"\nfriction_moment = 2.0\n";
    let e = whirl::io::model_file::parse(Path::new("model.toml"), &slip).unwrap_err().to_string();
    assert!(e.contains("needs a positive moment_stiffness"), "{e}");
    // a micro-slip joint is built from a fit's rings, never from a typed slip moment or spring
    let micro = BASE.to_string() + "\n[[interface]]\nstations = [3, 4]\nmodel = \"micro-slip\"\nfriction_moment = 2.0\n";
    let e = whirl::io::model_file::parse(Path::new("model.toml"), &micro).unwrap_err().to_string();
    let line = micro.lines().position(|l| l.contains("friction_moment")).unwrap() + 1;
    assert!(e.contains("takes its contact from an interference fit") && e.starts_with(&format!("model.toml:{line}:")), "{e}");
    let micro = BASE.to_string() + "\n[[interface]]\nstations = [3, 4]\nmodel = \"micro-slip\"\nmoment_stiffness = 2.0\n";
    let e = whirl::io::model_file::parse(Path::new("model.toml"), &micro).unwrap_err().to_string();
    assert!(e.contains("moment_stiffness does not belong to model = \"micro-slip\""), "{e}");
    let hyst = BASE.to_string() + "\n[[interface]]\nstations = [3, 4]\nmodel = \"hysteretic\"\nmoment_damping = 1.0\n";
    let e = whirl::io::model_file::parse(Path::new("model.toml"), &hyst).unwrap_err().to_string();
    assert!(e.contains("needs hysteretic_damping"), "{e}");
    // and a good one parses, with the loss factor read from the file
    let ok = BASE.replacen("name = \"rotor\"\n", "name = \"rotor\"\nloss_factor = 0.002\n", 1)
        + "\n[[interface]]\nstations = [3, 4]\nmodel = \"hysteretic\"\nhysteretic_damping = 50.0\n";
    let m = whirl::io::model_file::parse(Path::new("model.toml"), &ok).unwrap();
    assert_eq!(m.shafts[0].loss_factor, 0.002);
    let law = &m.connections[2].law;
    assert_eq!(law.name(), "hysteretic");
    // a mode whirling at 2 rad/s on a shaft at rest sees the equivalent moment damping C/|Ω| = 25
    let co = law.linear(&whirl::model::law::LinearContext { rpm: 0.0, spin: 0.0, whirl: Some(2.0), undamped: false, amplitude: None });
    assert_eq!(co.c[2][2], 25.0);
}

/// A newcomer's first model. A bearing's `kyy` left out is its `kxx` (and `cyy` its `cxx`), as
/// in ROSS: the same eigenvalues as the file that writes both.
#[test]
fn an_isotropic_bearing_is_written_once() {
    let both = BASE.replace("kxx = 1e6\nkyy = 1e6", "kxx = 1e6\nkyy = 1e6\ncxx = 300.0\ncyy = 300.0");
    let once = BASE.replace("kxx = 1e6\nkyy = 1e6", "kxx = 1e6\ncxx = 300.0");
    let only_y = BASE.replace("kxx = 1e6\nkyy = 1e6", "kyy = 1e6\ncyy = 300.0");
    assert!(both != BASE && once != BASE);
    let want = common::abs_lambda(&common::parse(&both), 3000.0);
    for text in [&once, &only_y] {
        assert_eq!(common::abs_lambda(&common::parse(text), 3000.0), want);
    }
}

/// A disk may be placed by its axial position: `z = 0.5` is station 3 of Example 5.9.1 (the
/// same model); a position with no station, or one several shafts have a station at, is refused
/// with the nearest station or the candidates and the way out.
#[test]
fn a_disk_is_placed_by_its_axial_position() {
    let by_z = BASE.replacen("station = 3\n", "z = 0.5\n", 1);
    assert_eq!(common::abs_lambda(&common::parse(&by_z), 3000.0), common::abs_lambda(&common::parse(BASE), 3000.0));
    bad("station = 3\n", "z = 0.6\n", "z = 0.6", "no station at z = 0.6; the nearest is station 3 at z = 0.5");
    bad("station = 3\n", "station = 3\nz = 0.5\n", "station = 3", "either as station = N or as z");
    let two_shafts = format!(
        "{BASE}\n[[shaft]]\nname = \"casing\"\nspin_ratio = 0.0\n  [[shaft.element]]\n  length = 1.0\n  od = 0.3\n  bore = 0.2\n  material = \"steel\"\n[[tie]]\nstations = [8, 0]\n[[tie]]\nstations = [9, 0]\n"
    );
    let ambiguous =
        two_shafts.replacen("station = 3\n", "z = 0.0\nmass = 1.0\n", 1).replacen("od = 0.28\nbore = 0.05\nwidth = 0.07\nmaterial = \"steel\"\n", "", 1);
    let err = whirl::io::model_file::parse(Path::new("model.toml"), &ambiguous).expect_err("ambiguous z").to_string();
    assert!(err.contains("z = 0 is station 1 (shaft 'rotor') and 8 (shaft 'casing'); add shaft = \"NAME\""), "{err}");
    let chosen = ambiguous.replacen("z = 0.0\n", "z = 0.0\nshaft = \"casing\"\n", 1);
    let m = common::parse(&chosen);
    assert_eq!(m.disks[0].station, 8);
}

/// A disk's `id` is the old name of `it` (its diametral inertia): beside a disk by geometry it
/// is refused with that meaning and the key for a bore; a disk with a mass only is a point mass,
/// and the note says so.
#[test]
fn a_disk_says_what_its_keys_mean() {
    bad("bore = 0.05\nwidth = 0.07", "id = 0.05\nwidth = 0.07", "id = 0.05", "the old name of `it`, not an inner diameter");
    let point = BASE.replacen("od = 0.28\nbore = 0.05\nwidth = 0.07\nmaterial = \"steel\"\n", "mass = 10.0\n", 1);
    let m = common::parse(&point);
    assert!(m.notes.iter().any(|n| n.contains("a point mass, without rotary inertia or gyroscopic moments")), "{:?}", m.notes);
    assert!(common::parse(BASE).notes.is_empty());
}

/// At rest an isotropic rotor's modes come in pairs of one repeated eigenvalue, whose whirl
/// direction is not defined: both are "unresolved"; at speed the gyroscopic split resolves them.
#[test]
fn repeated_modes_at_rest_have_no_whirl_direction() {
    use whirl::analysis::modes::Whirl;
    let m = common::parse(BASE);
    let rest = common::modes_at(&m, 0.0);
    assert!(rest.modes.len() >= 6);
    assert!(rest.modes.iter().all(|md| md.whirl == Whirl::Unresolved), "{:?}", rest.modes.iter().map(|m| m.whirl).collect::<Vec<_>>());
    let running = common::modes_at(&m, 3000.0);
    assert!(running.modes.iter().all(|md| md.whirl == Whirl::Forward || md.whirl == Whirl::Backward));
}

/// A bearing to ground may be placed by the axial position of its station: `z = 0.0` and
/// `z = 1.5` are Example 5.9.1's stations 1 and 7 (the same model); both forms at once, or
/// neither, are refused.
#[test]
fn a_bearing_is_placed_by_its_axial_position() {
    let by_z = BASE.replacen("stations = [1, 0]", "z = 0.0", 1).replacen("stations = [7, 0]", "z = 1.5", 1);
    assert_eq!(common::abs_lambda(&common::parse(&by_z), 3000.0), common::abs_lambda(&common::parse(BASE), 3000.0));
    bad("stations = [7, 0]", "stations = [7, 0]\nz = 1.5", "stations = [7, 0]", "not both");
    let none = BASE.replacen("stations = [7, 0]\n", "", 1);
    let e = whirl::io::model_file::parse(Path::new("model.toml"), &none).unwrap_err().to_string();
    let line = none.lines().position(|l| l.contains("name = \"right\"")).unwrap(); // the [[bearing]] line before it
    assert!(e.starts_with(&format!("model.toml:{line}:")) && e.contains("a bearing needs stations = [i, j]"), "{e}");
    bad("stations = [7, 0]", "z = 1.4", "z = 1.4", "no station at z = 1.4; the nearest is station 7 at z = 1.5");
}

#[test]
fn unknown_interpolation() {
    bad(
        "stations = [1, 0]\n",
        "stations = [1, 0]\ninterpolation = \"cubic\"\n",
        "interpolation = \"cubic\"",
        "valid values are \"linear\" (default) and \"pchip\"",
    );
}

#[test]
fn element_options() {
    bad("od = 0.05\n", "od = 0.05\n  beam = \"bernoulli\"\n", "beam = \"bernoulli\"", "valid values are \"timoshenko\" and \"euler-bernoulli\"");
    bad("od = 0.05\n", "od = 0.05\n  axial_force = nan\n", "axial_force = nan", "axial_force");
    bad("od = 0.05\n", "od = 0.05\n  rayleigh = { beta = -1e-5 }\n", "rayleigh = {", "beta");
    bad("od = 0.05\n", "od = 0.05\n  gyroscopic = \"no\"\n", "gyroscopic = \"no\"", "invalid type");
}

#[test]
fn whirl_tables() {
    let right = "kxx = 1e6\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"";
    // a whirl table must say what happens beyond its frequencies
    bad(
        right,
        "whirl_cpm = [0, 5000]\nkxx = [1e6, 2e6]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "whirl_cpm = [0, 5000]",
        "extrapolate = \"hold\" or \"linear\"",
    );
    bad(
        right,
        "whirl_cpm = [0, 5000]\nextrapolate = \"hold\"\nkxx = [1e6, 2e6, 3e6]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "kxx = [1e6, 2e6, 3e6]",
        "one value per whirl frequency",
    );
    bad(
        right,
        "speeds_rpm = [0, 3000]\nwhirl_cpm = [0, 5000]\nextrapolate = \"hold\"\nkxx = [[1e6, 2e6], [1e6]]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "kxx = [[1e6, 2e6], [1e6]]",
        "a row of kxx has 1 values but whirl_cpm has 2",
    );
    bad(
        right,
        "speeds_rpm = [0, 3000]\nwhirl_cpm = [0, 5000]\nextrapolate = \"hold\"\nkxx = [1e6, 2e6]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "kxx = [1e6, 2e6]",
        "give 2 rows (one per speed) of 2 values",
    );
    bad(
        right,
        "speeds_rpm = [0, 3000]\nkxx = [[1e6, 2e6], [1e6, 2e6]]\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "kxx = [[",
        "needs both speeds_rpm and whirl_cpm",
    );
    bad(
        right,
        "whirl_cpm = [5000, 0]\nextrapolate = \"hold\"\nkxx = 1e6\nkyy = 1e6\n\n[[bearing]]\nname = \"right\"",
        "whirl_cpm = [5000, 0]",
        "whirl_cpm must be strictly increasing",
    );
}
