//! Reproduction workflow on the dissertation's rotors: calibration to a measured threshold (Jafri 2007,
//! ch. VII: single-disk loose fit unstable at 5800 rpm), its independent re-check, the
//! unreachable case, and the shipped App. C study files.
mod common;
use common::{Scratch, json, stderr, stdout, whirl};

#[test]
fn calibrate_single_disk_loose_to_5800_rpm() {
    let v = json(&whirl(&["calibrate", "examples/jafri/single_disk_loose.toml", "--connection", "6-14", "--target-threshold", "5800", "--json"]));
    for key in ["moment_damping", "moment_stiffness", "threshold_rpm", "frequency_cpm"] {
        assert!(v.get(key).is_some(), "calibrate JSON lacks {key}");
    }
    let c = v["moment_damping"].as_f64().unwrap();
    let t = v["threshold_rpm"].as_f64().unwrap();
    assert!((t - 5800.0).abs() <= 10.0, "threshold {t}");
    // independent check: the model with that C, through the ordinary threshold command
    let text = std::fs::read_to_string(common::root().join("examples/jafri/single_disk_loose.toml")).unwrap();
    // JSON is SI; the model file is in US units (lbf·in·s/rad)
    let c_us = whirl::units::UnitSystem::Us.from_si(whirl::units::Quantity::MomentDamping, c);
    assert!(text.contains("moment_damping = 6923.2 "));
    let text = text.replace("moment_damping = 6923.2 ", &format!("moment_damping = {c_us:e} "));
    let m = common::parse(&text);
    let sys = whirl::assembly::System::new(&m).unwrap();
    let th = whirl::analysis::threshold::threshold(
        &sys,
        &whirl::analysis::threshold::ThresholdSettings { step: 100.0, ..whirl::analysis::threshold::ThresholdSettings::new(0.0, 20000.0) },
    )
    .unwrap();
    assert!((th.threshold_rpm.unwrap() - 5800.0).abs() <= 10.0);
    // more damping, lower threshold (the sensitivity's sign)
    assert!(v["threshold_sensitivity"].as_f64().unwrap() < 0.0);
    // the README's figure: 149 461 lbf·in·s/rad (the root stops within 0.5 rpm of 5800)
    assert!((c_us - 149_461.0).abs() < 0.002 * 149_461.0, "{c_us}");
}

/// A frequency target the interface cannot reach is an error that says how close it came.
#[test]
fn calibrate_with_an_unreachable_frequency_target_fails_and_says_why() {
    let out =
        whirl(&["calibrate", "examples/jafri/single_disk_loose.toml", "--connection", "6-14", "--target-threshold", "5800", "--target-frequency", "3100"]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    let e = stderr(&out);
    assert!(e.contains("frequency target 3100 cpm not reached") && e.contains("closest"), "{e}");
    assert!(out.stdout.is_empty());
}

/// A reachable frequency target: C and K together put the threshold at 5800 rpm and its mode at
/// 3530 cpm, checked by an independent threshold search on the calibrated model.
#[test]
fn calibrate_to_a_threshold_and_its_frequency() {
    let m = common::load("examples/jafri/single_disk_loose.toml");
    let s = whirl::calibrate::Settings { range: (0.0, 20000.0), step: 100.0, c_min: 1e-3, c_max: 1e9, tol_rpm: 0.5 };
    let c = whirl::calibrate::calibrate(&m, "6-14", 5800.0, Some(3530.0), s).unwrap();
    let mut fitted = m.clone();
    let i = fitted.connection_index("6-14").unwrap();
    fitted.connections[i].law = fitted.connections[i].law.with_moment_coefficients(c.moment_damping, c.moment_stiffness).unwrap();
    let sys = whirl::assembly::System::new(&fitted).unwrap();
    let t = whirl::analysis::threshold::threshold(&sys, &whirl::analysis::threshold::ThresholdSettings::new(0.0, 20000.0)).unwrap();
    assert!((t.threshold_rpm.unwrap() - 5800.0).abs() <= 1.0, "{:?}", t.threshold_rpm);
    let f = t.unstable_mode.unwrap().frequency_cpm;
    assert!((f - 3530.0).abs() <= 1.0, "{f} cpm");
}

/// The floor of the threshold over C is the lowest threshold any C gives, not the locked
/// interface's (stable) rotor: the Vance–Ying rotor's own C gives 4465 rpm, so no C reaching
/// 3000 rpm is reported with a floor at or below that.
#[test]
fn calibrate_reports_the_floor_below_the_models_own_threshold() {
    let m = common::load("examples/jafri/vance_ying.toml");
    let own =
        whirl::analysis::threshold::threshold(&whirl::assembly::System::new(&m).unwrap(), &whirl::analysis::threshold::ThresholdSettings::new(0.0, 10000.0))
            .unwrap()
            .threshold_rpm
            .unwrap();
    let s = whirl::calibrate::Settings { range: (0.0, 10000.0), step: 100.0, c_min: 1e-3, c_max: 1e8, tol_rpm: 0.5 };
    let e = whirl::calibrate::calibrate(&m, "fit-3-12,fit-4-13,fit-8-17,fit-9-18", 3000.0, None, s).unwrap_err();
    let whirl::Error::Calibration { failure: whirl::error::CalibrationFailure::FloorAboveTarget { lowest_rpm, .. }, .. } = e else { panic!("{e}") };
    assert!(lowest_rpm > 3000.0 && lowest_rpm <= own + 1e-6, "floor {lowest_rpm}, the model's own threshold {own}");
}

#[test]
fn calibrate_says_why_a_target_is_out_of_reach() {
    // the two-disk configuration-3 model stays stable to 15 000 rpm for any undercut-end C
    let out = whirl(&[
        "calibrate",
        "examples/jafri/two_disk_config3.toml",
        "--connection",
        "22-44,24-46",
        "--target-threshold",
        "9600",
        "--range",
        "0:15000",
        "--step",
        "500",
        "--c-max",
        "1e7",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("stays stable") && e.contains("external damping"), "{e}");
    // a bearing is not an interface
    let out = whirl(&["calibrate", "examples/jafri/single_disk_loose.toml", "--connection", "coupling-end", "--target-threshold", "5800"]);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("it is a bearing") && e.contains("viscous [[interface]]"), "{e}");
}

#[test]
fn app_c_study_files_run() {
    let root = Scratch::new("study");
    for (k, (base, study, n)) in [
        ("examples/jafri/single_disk_loose.toml", "examples/studies/single_disk_app_c.toml", 13),
        ("examples/jafri/two_disk_config3.toml", "examples/studies/two_disk_app_c.toml", 10),
        ("examples/jafri/single_disk_loose.toml", "examples/studies/single_disk_app_b.toml", 7),
        ("examples/jafri/single_disk_loose.toml", "examples/studies/single_disk_assumptions.toml", 7),
    ]
    .into_iter()
    .enumerate()
    {
        // a fresh folder per study, so that each study's files are its own
        let dir = root.join(k.to_string());
        std::fs::create_dir_all(&dir).unwrap();
        let v = json(&whirl(&["study", base, study, "--json", "--out", dir.to_str().unwrap()]));
        let cases = v["cases"].as_array().unwrap();
        assert_eq!(cases.len(), n);
        if study.contains("app_b") {
            for c in cases {
                assert!(c["error"].is_null() && c["free_free_hz"].is_number(), "{c}");
            }
            continue;
        }
        for c in cases {
            assert!(c["error"].is_null(), "{c}");
            assert!(c["first_critical_rpm"].is_number(), "{c}");
        }
        for f in ["study.md", "study.csv", "study.json"] {
            assert!(dir.join(f).exists());
        }
    }
}

#[test]
fn study_errors_name_the_case() {
    let dir = Scratch::new("study-bad");
    let f = dir.join("bad.toml");
    std::fs::write(&f, "[[case]]\nname = \"base\"\n\n[[case]]\nname = \"typo\"\nset = { \"shaft.0.elemnt.1.length\" = 2.0 }\n").unwrap();
    let out = whirl(&["study", "examples/jafri/single_disk_loose.toml", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("bad.toml:4:") && e.contains("case 'typo'") && e.contains("no key 'elemnt'"), "{e}");
}

/// The threshold is the root of ζ = 0, to the 1e-3 rpm the search promises — not of the round-off
/// allowance the stability verdict uses, which on the single-disk rotor lies a few hundredths of
/// an rpm higher. Checked against the least damping ratio of the full spectrum (every mode, the
/// dense solver) on either side of the reported root, for three moment dampings that put the
/// threshold across the range.
#[test]
fn threshold_is_the_root_of_zero_damping_on_the_single_disk_rotor() {
    let text = std::fs::read_to_string(common::root().join("examples/jafri/single_disk_loose.toml")).unwrap();
    assert!(text.contains("moment_damping = 6923.2 "));
    for c in [6e4, 1.5e5, 3e5] {
        let m = common::parse(&text.replace("moment_damping = 6923.2 ", &format!("moment_damping = {c:e} ")));
        let sys = whirl::assembly::System::new(&m).unwrap();
        let t = whirl::analysis::threshold::threshold(&sys, &whirl::analysis::threshold::ThresholdSettings::new(0.0, 15000.0)).unwrap();
        let root = t.threshold_rpm.expect("unstable below 15 000 rpm");
        let least = |rpm: f64| {
            let r = whirl::analysis::modes::analyze(&sys, rpm, Default::default()).unwrap();
            r.modes.iter().map(|m| m.damping_ratio).fold(f64::INFINITY, f64::min)
        };
        // ζ is stable 1e-3 rpm below the root and unstable 1e-3 rpm above it
        let (below, above) = (least(root - 1e-3), least(root + 1e-3));
        assert!(below > 0.0 && above < 0.0, "C = {c}: threshold {root} rpm, least ζ {below:e} 1e-3 rpm below, {above:e} above");
    }
}

/// App. B's rap tests through `whirl modal-damping`: the disk at each of the seven positions
/// (the study file's changes), the moment damping that gives the measured first free-free mode's
/// ζ in whirl's model, against the dissertation's from eq. 1 (the table of docs/reproduction.md).
#[test]
fn app_b_moment_damping_from_the_measured_modal_damping() {
    let path = std::path::Path::new("examples/jafri/single_disk_loose.toml");
    let text = std::fs::read_to_string(common::root().join(path)).unwrap();
    let study: toml::Value = toml::from_str(&std::fs::read_to_string(common::root().join("examples/studies/single_disk_app_b.toml")).unwrap()).unwrap();
    let fc = whirl::units::UnitSystem::Us.to_si(whirl::units::Quantity::MomentDamping);
    // (measured Hz, ζ) (App. B Table B1), and whirl's lower C (lbf·in·s) or, where the
    // measured ζ is out of reach, the most damping the fit gives the mode (docs/reproduction.md)
    let cases = [
        (128.0, 0.016, Ok(19452.0)),
        (136.0, 0.0138, Ok(22067.0)),
        (148.0, 0.0086, Ok(26555.0)),
        (152.0, 0.014, Err(0.0029)),
        (132.0, 0.0109, Ok(11463.0)),
        (148.0, 0.041, Err(0.0176)),
        (152.0, 0.0205, Err(0.0097)),
    ];
    for (case, (f, zeta, want)) in study["case"].as_array().unwrap().iter().zip(cases) {
        let name = case["name"].as_str().unwrap();
        let changes: Vec<(String, toml::Value)> =
            case["set"].as_table().unwrap().iter().filter(|(k, _)| !k.contains("moment_damping")).map(|(k, v)| (k.clone(), v.clone())).collect();
        let (_, m) = whirl::io::study_file::changed(path, &text, &changes).unwrap();
        let t = whirl::calibrate::modal_damping::ModalTarget {
            frequency_hz: f,
            damping_ratio: zeta,
            speed_rpm: 0.0,
            free_free: true,
            c_range: (1e-2 * fc, 1e8 * fc),
        };
        let r = whirl::calibrate::modal_damping::modal_damping(&m, "fit", &t).unwrap();
        match want {
            Ok(c) => common::assert_rel(r.solutions[0].moment_damping / fc, c, 1e-3, &format!("{name}: the C for the measured ζ")),
            Err(zmax) => {
                assert!(r.solutions.is_empty(), "{name}: {r:#?}");
                assert!((r.max_damping_ratio - zmax).abs() < 1e-4, "{name}: the most damping {} against {zmax}", r.max_damping_ratio);
            }
        }
    }
}

/// `examples/updates/single_disk_loose.toml`: the loose-fit rotor's interface updated against
/// the first critical, the threshold and the seven App. B rap tests at once, over the beam
/// theory and the foundation's placement (docs/reproduction.md). About a minute: run by
/// `.ci/run` (`cargo test --release --test reproduction -- --ignored`).
#[test]
#[ignore = "about a minute; .ci/run runs it"]
fn the_seed_update_fits_the_threshold_and_the_rap_tests_damping_with_one_c() {
    let p = whirl::io::update_file::load(
        &common::root().join("examples/jafri/single_disk_loose.toml"),
        &common::root().join("examples/updates/single_disk_loose.toml"),
    )
    .unwrap();
    let r = whirl::update::update(&p).unwrap();
    assert_eq!(r.choices[0].1, "\"timoshenko\"", "{:?}", r.combinations);
    common::assert_rel(r.parameters[0].value, 1.465e5, 1e-2, "the interface's C, lbf·in·s");
    assert!(r.undetermined.iter().any(|u| u.combination.iter().any(|(n, _)| n.contains("interface K"))), "K undetermined: {r:#?}");
    let res = |name: &str| r.targets.iter().find(|t| t.name.contains(name)).unwrap().normalized_residual;
    assert!(res("threshold").abs() < 1.0 && res("centre: zeta").abs() < 0.5, "the threshold and the centre rap test's damping met: {:?}", r.targets);
    assert!(res("11 in right: zeta") < -5.0 && res("centre: frequency") > 4.0, "what the model cannot give: {:?}", r.targets);
    assert!((r.chi2 - 140.9).abs() < 0.5, "χ² {}", r.chi2);
    // the foundation's placement is not told apart by these data
    let chi = |found: &str| r.combinations.iter().find(|c| c.choices[0].1.contains("timoshenko") && c.choices[1].1.contains(found)).unwrap().chi2.unwrap();
    assert!((chi("thirds") - chi("halved")).abs() < 0.05, "{:?}", r.combinations);
}
