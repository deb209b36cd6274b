//! Every shipped example model runs through `whirl campbell` and `whirl threshold` (the CLI,
//! JSON output), and the JSON carries the documented keys (docs/json-schema.md).
mod common;

fn examples() -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![common::root().join("examples")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            // fit, study and updating files are other formats; friction examples need an amplitude (tests/limit_cycle.rs runs them)
            } else if p.extension().is_some_and(|x| x == "toml")
                && !["/fit/", "/studies/", "/updates/", "/friction/"].iter().any(|d| p.to_string_lossy().contains(d))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn run_json(args: &[&str]) -> serde_json::Value {
    let out = common::whirl(args);
    assert!(out.status.success(), "whirl {args:?} failed: {}", common::stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("whirl {args:?}: bad JSON: {e}"))
}

#[test]
fn every_example_runs_campbell_and_threshold() {
    let ex = examples();
    assert!(ex.len() >= 6, "examples found: {ex:?}");
    for p in ex {
        let f = p.to_str().unwrap();
        // journal bearings carry nothing at rest: their rotors' sweeps start at 1000 rpm
        let journal = p.to_string_lossy().contains("/bearings/");
        let (lo, n) = if journal { (1000.0, 12) } else { (0.0, 13) };
        let c = run_json(&["campbell", f, "--speeds", &format!("{lo}:12000:1000"), "--modes", "6", "--json"]);
        assert_eq!(c["speeds_rpm"].as_array().unwrap().len(), n, "{f}");
        let m0 = &c["modes"][0];
        for key in ["frequency_cpm", "log_dec", "whirl"] {
            assert_eq!(m0[key].as_array().unwrap().len(), n, "{f}: modes[0].{key}");
        }
        assert!(c["critical_speeds_rpm"].is_array(), "{f}");
        if journal {
            let b = run_json(&["bearing", f, "--name", "left", "--speeds", "1000:12000:1000", "--json"]);
            for key in ["eccentricity", "attitude_deg", "sommerfeld", "min_film", "peak_pressure", "kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"] {
                assert_eq!(b[key].as_array().unwrap().len(), 12, "{f}: bearing {key}");
            }
            let dir = common::Scratch::new("bearing-svg");
            let svg = dir.join("bearing.svg");
            let out = common::whirl(&["bearing", f, "--name", "left", "--speeds", "1000:12000:1000", "--svg", svg.to_str().unwrap()]);
            assert!(out.status.success(), "{}", common::stderr(&out));
            let text = std::fs::read_to_string(&svg).unwrap();
            assert!(text.starts_with("<svg") && text.contains("journal locus") && text.contains("kxy"), "{f}: bearing svg");
        }
        let text = std::fs::read_to_string(&p).unwrap();
        if text.contains("[bearing.labyrinth]") {
            let s = run_json(&["bearing", f, "--name", "piston", "--speeds", "0:12000:1000", "--json"]);
            for key in ["leakage", "choked", "k_direct", "k_cross", "c_direct", "c_cross", "whirl_frequency_ratio", "pressure", "swirl"] {
                assert_eq!(s[key].as_array().unwrap().len(), 13, "{f}: labyrinth {key}");
            }
            assert!(s["whirl_frequency_ratio"][0].is_null() && s["k_cross"][6].as_f64().unwrap() > 0.0, "{f}");
            let dir = common::Scratch::new("labyrinth-svg");
            let svg = dir.join("seal.svg");
            let out = common::whirl(&["bearing", f, "--name", "piston", "--speeds", "0:12000:1000", "--svg", svg.to_str().unwrap()]);
            assert!(out.status.success(), "{}", common::stderr(&out));
            let svg = std::fs::read_to_string(&svg).unwrap();
            assert!(svg.starts_with("<svg") && svg.contains("pressure at 12000 rpm") && svg.contains("k cross-coupled"), "{f}: labyrinth svg");
            let out = common::whirl(&["report", f, "--out", dir.path().to_str().unwrap(), "--speeds", "0:12000:1000"]);
            assert!(out.status.success(), "{}", common::stderr(&out));
            let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
            assert!(page.contains("id=\"bearing-piston\"") && page.contains("pressure at 12000 rpm"), "{f}: report");
        }
        if text.contains("[bearing.seal]") {
            let s = run_json(&["bearing", f, "--name", "eye1", "--speeds", "0:12000:1000", "--json"]);
            for key in ["leakage", "axial_reynolds", "friction_factor", "k_direct", "k_cross", "c_direct", "c_cross", "mass", "whirl_frequency_ratio"] {
                assert_eq!(s[key].as_array().unwrap().len(), 13, "{f}: seal {key}");
            }
            assert!(s["whirl_frequency_ratio"][0].is_null() && (s["whirl_frequency_ratio"][3].as_f64().unwrap() - 0.5).abs() < 1e-12, "{f}");
            let dir = common::Scratch::new("seal-svg");
            let svg = dir.join("seal.svg");
            let out = common::whirl(&["bearing", f, "--name", "eye1", "--speeds", "0:12000:1000", "--svg", svg.to_str().unwrap()]);
            assert!(out.status.success(), "{}", common::stderr(&out));
            let text = std::fs::read_to_string(&svg).unwrap();
            assert!(text.starts_with("<svg") && text.contains("added mass") && text.contains("k cross-coupled"), "{f}: seal svg");
            // the report shows each seal computed from its geometry
            let out = common::whirl(&["report", f, "--out", dir.path().to_str().unwrap(), "--speeds", "0:12000:1000"]);
            assert!(out.status.success(), "{}", common::stderr(&out));
            let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
            assert!(page.contains("id=\"bearing-eye1\"") && page.contains("id=\"bearing-eye2\"") && page.contains("added mass"), "{f}: report");
        }
        if std::fs::read_to_string(&p).unwrap().contains("model = \"micro-slip\"") {
            // a micro-slip fit describes itself: its slices converged, its describing function
            // rising from stuck (no dissipation below the first slip) to the slip moment
            let dir = common::Scratch::new("friction-svg");
            let svg = dir.join("friction.svg");
            let fr = run_json(&["friction", f, "--name", "fit", "--speed", "6000", "--json", "--svg", svg.to_str().unwrap()]);
            let r = &fr;
            assert_eq!(r["summary"]["slices_converged"], serde_json::Value::Bool(true), "{f}");
            let (a, t) = (r["amplitude"].as_array().unwrap(), r["tangential_moment"].as_array().unwrap());
            let first = r["summary"]["first_slip"].as_f64().unwrap();
            for (a, t) in a.iter().zip(t) {
                if a.as_f64().unwrap() < first {
                    assert_eq!(t.as_f64(), Some(0.0), "{f}: dissipation below the first slip");
                }
            }
            assert!(t.last().unwrap().as_f64().unwrap() > 0.99 * r["summary"]["slip_moment"].as_f64().unwrap(), "{f}");
            assert!(std::fs::read_to_string(&svg).unwrap().contains("energy dissipated per cycle"), "{f}: friction svg");
        }
        let t = run_json(&["threshold", f, "--range", &format!("{lo}:15000"), "--step", "500", "--json"]);
        // the command line gives what the library gives
        let sys = whirl::assembly::System::new(&whirl::io::model_file::load(&p).unwrap()).unwrap();
        let set = whirl::analysis::threshold::ThresholdSettings { step: 500.0, ..whirl::analysis::threshold::ThresholdSettings::new(lo, 15000.0) };
        let lib = whirl::analysis::threshold::threshold(&sys, &set).unwrap();
        match lib.threshold_rpm {
            Some(at) => {
                assert!((t["threshold_rpm"].as_f64().unwrap() - at).abs() < 1e-6, "{f}");
                let um = &t["unstable_mode"];
                assert!(um["frequency_cpm"].as_f64().unwrap() > 0.0, "{f}: {um}");
                assert!(["forward", "backward", "planar"].contains(&um["whirl"].as_str().unwrap()), "{f}");
                assert!(!um["mode"]["shape"].as_array().unwrap().is_empty(), "{f}");
            }
            None => {
                assert!(t["threshold_rpm"].is_null() && t["unstable_mode"].is_null(), "{f}");
                assert!(t["least_stable_at_end"]["frequency_cpm"].as_f64().unwrap() > 0.0, "{f}");
            }
        }
        let m = run_json(&["modes", f, "--speed", "3000", "--json"]);
        let md = &m["modes"][0];
        for key in ["frequency_hz", "frequency_cpm", "damping_ratio", "log_dec", "whirl", "stable", "shape"] {
            assert!(md.get(key).is_some(), "{f}: modes[0] lacks {key}");
        }
    }
}

#[test]
fn jafri_threshold_acceptance_command() {
    // the acceptance command of the core-engine issue, with the default scan step
    let f = common::root().join("examples/jafri/single_disk_loose.toml");
    let t = run_json(&["threshold", f.to_str().unwrap(), "--range", "0:15000", "--json"]);
    // the README's headline: with the dissertation's Table 1 coefficients, stable to 15 000 rpm
    assert!(t["threshold_rpm"].is_null(), "{}", t["threshold_rpm"]);
    assert!(t["least_stable_at_end"]["damping_ratio"].as_f64().unwrap() > 0.0);
    // the Table D4 bearing tables end at 10 000 rpm and are held above: reported
    let w = t["warnings"].as_array().unwrap();
    assert!(w.iter().any(|x| x.as_str().unwrap().contains("held at its last value")), "{w:?}");
}

/// The README's model in brief is a whole model a newcomer can copy: it loads, places its disk
/// by axial position on the hub, defaults `kyy` to `kxx`, and has a threshold below 10 000 rpm.
#[test]
fn the_readme_model_loads_and_runs() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let start = readme.find("```toml\nunits = ").expect("the README's model block") + "```toml\n".len();
    let text = &readme[start..start + readme[start..].find("```").unwrap()];
    let m = common::parse(text);
    assert_eq!(m.disks[0].station, 15, "the disk at z on the hub");
    let sys = whirl::assembly::System::new(&m).unwrap();
    let t = whirl::analysis::threshold::threshold(&sys, &whirl::analysis::threshold::ThresholdSettings::new(0.0, 10000.0)).unwrap();
    assert!(t.threshold_rpm.is_some_and(|r| r > 1000.0), "{:?}", t.threshold_rpm);
}
