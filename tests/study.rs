//! Monte Carlo studies (`whirl study` with `[monte_carlo]`, `crates/whirl/src/study/mod.rs`): on a Jeffcott
//! rotor with rotating damping β K and an external damper c_e, every sample's threshold is the
//! closed form `ω_n (1 + c_e/(β k))`; a seed gives the same samples; a sample that makes an
//! invalid model is reported in its row; the summary's percentiles and rank correlations are
//! those of the sampled closed forms.
mod common;

const JEFFCOTT: &str = r#"units = "si"
[[material]]
name = "steel"
density = 0.0
e = 2.0e11
nu = 0.3
[[shaft]]
name = "rotor"
beam = "euler-bernoulli"
rotating_damping = 2e-4
  [[shaft.element]]
  length = 0.5
  od = 0.04
  material = "steel"
  repeat = 2
[[disk]]
station = 2
mass = 20.0
[[tie]]
stations = [1, 0]
[[tie]]
stations = [3, 0]
[[bearing]]
name = "damper"
stations = [2, 0]
kxx = 0.0
cxx = 150.0
"#;

fn closed_form(beta: f64, ce: f64) -> f64 {
    let ei = 2.0e11 * std::f64::consts::PI * 0.04f64.powi(4) / 64.0;
    let k = 192.0 * ei;
    let wn = (k / 20.0).sqrt();
    whirl::units::rad_to_rpm(wn * (1.0 + ce / (beta * k)))
}

fn study(dir: &common::Scratch, seed: u64, extra: &str) -> whirl::study::Study {
    std::fs::write(dir.join("base.toml"), JEFFCOTT).unwrap();
    std::fs::write(
        dir.join("mc.toml"),
        format!(
            "[study]\nrange = \"0:40000\"\nstep = 500\nspeeds = \"0:6000:500\"\n[monte_carlo]\nsamples = 24\nseed = {seed}\n[[uncertain]]\npath = \"bearing.0.cxx\"\ndistribution = \"uniform\"\nlow = 40.0\nhigh = 200.0\n[[uncertain]]\npath = \"shaft.0.rotating_damping\"\ndistribution = \"lognormal\"\nmedian = 3e-4\nsigma = 0.3\n{extra}"
        ),
    )
    .unwrap();
    whirl::io::study_file::load(&dir.join("base.toml"), &dir.join("mc.toml")).unwrap()
}

#[test]
fn every_sample_is_the_closed_form_and_a_seed_repeats() {
    let dir = common::Scratch::new("mc");
    let st = study(&dir, 11, "");
    let s = st.samples.clone().unwrap();
    assert_eq!(st.cases.len(), 25, "the baseline and 24 samples");
    let rs = whirl::study::run(&st, 2, &|_, _, _| {});
    let mut want = Vec::new();
    for (k, r) in rs.iter().enumerate().skip(1) {
        let (ce, beta) = (s.values[k - 1][0], s.values[k - 1][1]);
        assert!((40.0..=200.0).contains(&ce) && beta > 0.0);
        let w = closed_form(beta, ce);
        common::assert_rel(r.threshold_rpm.unwrap(), w, 1e-4, &r.name);
        want.push(w);
    }
    common::assert_rel(rs[0].threshold_rpm.unwrap(), closed_form(2e-4, 150.0), 1e-4, "baseline");
    // the summary: percentiles without interpolation, all unstable, c_e raising and β lowering it
    let sum = whirl::study::monte_carlo_summary(&st, &rs).unwrap();
    want.sort_by(f64::total_cmp);
    let median = sum.threshold_percentiles_rpm[1].1.unwrap();
    assert!(want.iter().any(|w| (w - median).abs() <= 1e-4 * w) && (sum.probability_unstable - 1.0).abs() < 1e-12);
    let rho: std::collections::HashMap<String, f64> = sum.influence.iter().map(|(p, r)| (p.clone(), r.unwrap())).collect();
    assert!(rho["bearing.0.cxx"] > 0.5 && rho["shaft.0.rotating_damping"] < -0.3, "{rho:?}");
    // the same seed draws the same samples, another seed others
    assert_eq!(study(&dir, 11, "").samples.unwrap().values, s.values);
    assert_ne!(study(&dir, 12, "").samples.unwrap().values, s.values);
}

#[test]
fn an_invalid_sample_is_reported_in_its_row() {
    let dir = common::Scratch::new("mc-bad");
    // a normal disk mass straddling zero: the negative samples are no valid model
    let st = study(&dir, 5, "[[uncertain]]\npath = \"disk.0.mass\"\ndistribution = \"normal\"\nmean = 20.0\nstd = 30.0\n");
    let rs = whirl::study::run(&st, 2, &|_, _, _| {});
    let bad: Vec<&whirl::study::CaseResult> = rs.iter().filter(|r| r.error.is_some()).collect();
    assert!(!bad.is_empty() && bad.len() < 24, "{} failed", bad.len());
    assert!(bad.iter().all(|r| r.error.as_ref().unwrap().contains("invalid model") && r.note.contains("disk.0.mass = -")), "{:?}", bad[0]);
    let sum = whirl::study::monte_carlo_summary(&st, &rs).unwrap();
    assert_eq!(sum.failed, bad.len());
}

#[test]
fn what_a_monte_carlo_study_file_refuses() {
    let dir = common::Scratch::new("mc-refuse");
    std::fs::write(dir.join("base.toml"), JEFFCOTT).unwrap();
    let refused = |text: &str, what: &str| {
        std::fs::write(dir.join("s.toml"), text).unwrap();
        let e = whirl::io::study_file::load(&dir.join("base.toml"), &dir.join("s.toml")).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains(what) && e.contains("s.toml:"), "{e}");
    };
    let u = "[[uncertain]]\npath = \"bearing.0.cxx\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n";
    refused(&format!("[monte_carlo]\nsamples = 0\n{u}"), "samples = 0: give 1 to");
    refused("[monte_carlo]\nsamples = 4\n", "at least one [[uncertain]]");
    refused(&format!("[monte_carlo]\nsamples = 4\n[[case]]\nname = \"a\"\n{u}"), "leave out [[case]]");
    refused(u, "go with a [monte_carlo] table");
    refused("[monte_carlo]\nsamples = 4\n[[uncertain]]\npath = \"bearing.0.cxx\"\ndistribution = \"beta\"\nlow = 1.0\nhigh = 2.0\n", "valid values are");
    refused("[monte_carlo]\nsamples = 4\n[[uncertain]]\npath = \"bearing.0.cxx\"\ndistribution = \"uniform\"\nlow = 2.0\nhigh = 1.0\n", "must be above low");
    refused(
        "[monte_carlo]\nsamples = 4\n[[uncertain]]\npath = \"bearing.0.cxx\"\ndistribution = \"normal\"\nmean = 1.0\nstd = 1.0\nlow = 0.0\n",
        "low does not belong",
    );
    refused("[monte_carlo]\nsamples = 4\n[[uncertain]]\npath = \"bearing.7.cxx\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n", "bearing.7.cxx");
}

/// The shipped Monte Carlo study runs from the command line: its summary in the JSON agrees
/// with its own cases (the fraction with a threshold, the median among them).
#[test]
fn the_shipped_monte_carlo_study_runs() {
    let out = common::whirl(&["study", "examples/jafri/single_disk_tight.toml", "examples/studies/single_disk_monte_carlo.toml", "--json"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let j = common::json(&out);
    let (cases, mc) = (j["cases"].as_array().unwrap(), &j["monte_carlo"]);
    assert_eq!(cases.len(), 33);
    assert_eq!(mc["samples"], 32);
    assert_eq!(mc["failed"], 0);
    let unstable = cases[1..].iter().filter(|c| c["threshold_rpm"].is_number()).count();
    assert!((mc["probability_unstable"].as_f64().unwrap() - unstable as f64 / 32.0).abs() < 1e-12);
}
