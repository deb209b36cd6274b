//! The sparse (fast) paths against the dense reference, on every shipped example model and on
//! uniform shafts larger than the examples: the sparse shift-invert solver's lowest eigenvalues
//! equal the dense solver's to 1e-8 (relative), its mode shapes agree (MAC), the Campbell
//! diagram on a model large enough to take the sparse path tracks the same modes as the dense
//! solve, and the threshold search's fast path finds the full-spectrum search's threshold.
mod common;

use whirl::analysis::modes::{self, ModalOptions};
use whirl::analysis::threshold::{self, ThresholdSettings};
use whirl::assembly::{AssemblyOptions, System};
use whirl::solver;

/// Every shipped model file (the fit and study files are other formats), with the amplitude its
/// friction laws are linearized at (a Coulomb joint has no small-amplitude linearization).
const EXAMPLES: [(&str, Option<f64>); 17] = [
    ("examples/friswell_5_9_1.toml", None),
    ("examples/friswell_5_9_2.toml", None),
    ("examples/friswell_5_9_5.toml", None),
    ("examples/friswell_5_9_9.toml", None),
    ("examples/jafri/single_disk_loose.toml", None),
    ("examples/jafri/single_disk_tight.toml", None),
    ("examples/jafri/single_disk_loose_microslip.toml", Some(3e-4)),
    ("examples/jafri/single_disk_tight_microslip.toml", Some(3e-4)),
    ("examples/jafri/two_disk_config3.toml", None),
    ("examples/jafri/two_disk_same_fit.toml", None),
    ("examples/jafri/vance_ying.toml", None),
    ("examples/friction/coulomb_tilting_disk.toml", Some(1e-4)),
    ("examples/friction/elliptical_whirl.toml", Some(1e-4)),
    ("examples/friction/gravity_slipping_fit.toml", Some(1e-4)),
    ("examples/friction/runup_through_fit.toml", Some(1e-4)),
    ("examples/friction/seed_single_disk_fit.toml", Some(1e-4)),
    ("examples/friction/seed_two_disk_fit.toml", Some(1e-4)),
];

/// The list above is every model file under examples/ (so a new example is not left out).
#[test]
fn the_list_is_every_shipped_model() {
    let mut found = Vec::new();
    for dir in ["examples", "examples/jafri", "examples/friction"] {
        for e in std::fs::read_dir(common::root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                found.push(format!("{dir}/{}", p.file_name().unwrap().to_string_lossy()));
            }
        }
    }
    found.sort();
    let mut listed: Vec<String> = EXAMPLES.iter().map(|e| e.0.to_string()).collect();
    listed.sort();
    assert_eq!(found, listed);
}

/// The `k` eigenvalues (Im ≥ 0) of smallest |λ|, sorted by |λ| then Im.
fn lowest(mut l: Vec<faer::c64>, k: usize) -> Vec<faer::c64> {
    l.retain(|x| x.im >= 0.0);
    l.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(a.im.total_cmp(&b.im)));
    l.truncate(k);
    l
}

/// Whether an eigenvalue is a vibration mode (ζ below `modes::OVERDAMPED`), not a real root.
fn vibrates(l: faer::c64) -> bool {
    modes::damping_ratio(l.re, l.im) < modes::OVERDAMPED && l.im > 1e-3 * l.norm()
}

#[test]
fn sparse_lowest_eigenvalues_equal_the_dense_ones_on_every_example() {
    for (path, amplitude) in EXAMPLES {
        let sys = System::new(&common::load(path)).unwrap();
        for rpm in [0.0, 3000.0, 9000.0] {
            let opt = AssemblyOptions { undamped: false, amplitude };
            let dense = solver::solve(&sys.at(rpm, opt), false).unwrap();
            let want = lowest(dense.pairs.iter().map(|p| p.lambda).collect(), 8);
            // straight to the sparse solver, whatever the model's size (but a Krylov space of
            // the 20 wanted and as many more needs 40 states)
            if sys.n < 24 {
                continue;
            }
            let (l, _) = solver::sparse::lowest(&sys.sparse_at(rpm, opt), 2 * 8 + 4).unwrap_or_else(|| panic!("{path} at {rpm} rpm: no convergence"));
            // each of the dense solver's lowest eigenvalues has its sparse counterpart: to 1e-8
            // for a vibration mode of a model that takes the sparse path (more than 80
            // coordinates); to 1e-6 for a real (overdamped) root, where a double real root of a
            // damper comes out of the Krylov solve split by about 1e-7 into a complex pair, and
            // for the small models, which the analyses solve densely: on the Vance–Ying rotor
            // (72 coordinates, its fits 8.5e8 lbf/in and 1000 lbf·s/in stiff and damped) the
            // sparse solver alone is 4e-7 off on the 11 600 rad/s pair
            for w in &want {
                let r = l.iter().map(|g| (g - w).norm()).fold(f64::INFINITY, f64::min) / w.norm();
                let tol = if vibrates(*w) && sys.n > 80 { 1e-8 } else { 1e-6 };
                assert!(r < tol, "{path} at {rpm} rpm: dense {w}, nearest sparse at relative {r:.1e}");
            }
            assert!(lowest(l, 8).len() == 8);
            // and what the analyses use (`solve_lowest`: dense up to 80 coordinates) to 1e-8
            let used = solver::solve_lowest(&sys.sparse_at(rpm, opt), 8).unwrap();
            for w in want.iter().filter(|w| vibrates(**w)) {
                let r = used.pairs.iter().map(|g| (g.lambda - w).norm()).fold(f64::INFINITY, f64::min) / w.norm();
                assert!(r < 1e-8, "{path} at {rpm} rpm (solve_lowest): dense {w}, nearest at relative {r:.1e}");
            }
        }
    }
}

/// Rotating (internal) damping β puts a root near −1/β + iΩ (Ω the spin) for every shaft mode
/// far above 1/β rad/s: an accumulation of roots that the wanted set of 14 modes reaches on
/// Friswell 5.9.2 with damped bearings at 3000 rpm, and that no Krylov space resolves. What the
/// analyses get there (`solve_lowest`, the dense solver after the sparse one declines) is still
/// the dense solve's lowest roots, to 1e-8.
#[test]
fn lowest_modes_at_an_accumulation_of_roots_equal_the_dense_ones() {
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_2.toml"))
        .unwrap()
        .replace("name = \"rotor\"", "name = \"rotor\"\nrotating_damping = 2e-4")
        .replace("kyy = 0.8e6", "kyy = 0.8e6\ncxx = 200\ncyy = 200");
    let sys = System::new(&common::parse(&text)).unwrap();
    let opt = AssemblyOptions { undamped: false, amplitude: None };
    let dense = solver::solve(&sys.at(3000.0, opt), false).unwrap();
    let mut want: Vec<faer::c64> = dense.pairs.iter().map(|p| p.lambda).collect();
    want.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    // the accumulation, inside the 14 lowest
    let point = faer::c64::new(-1.0 / 2e-4, whirl::units::rpm_to_rad(3000.0));
    assert!(want.iter().filter(|l| (*l - point).norm() < 10.0).count() > 20);
    assert!((want[13] - point).norm() < 10.0);
    let used = solver::solve_lowest(&sys.sparse_at(3000.0, opt), 14).unwrap();
    for w in &want[..14] {
        let r = used.pairs.iter().map(|g| (g.lambda - w).norm()).fold(f64::INFINITY, f64::min) / w.norm();
        assert!(r < 1e-8, "dense {w}, nearest at relative {r:.1e}");
    }
}

fn uniform(n: usize) -> whirl::Model {
    whirl::model::reference::uniform_shaft(n).unwrap()
}

/// On a 40-element shaft (164 coordinates: the sparse path), the lowest ten modes of
/// `analyze` with a mode count (sparse) and without (dense) agree in eigenvalue to 1e-8 and in
/// shape (MAC > 0.999 999), and the Campbell diagrams built each way agree to 1e-8.
#[test]
fn sparse_modes_and_campbell_match_the_dense_solve() {
    let sys = System::new(&uniform(40)).unwrap();
    assert!(sys.n > 80);
    for rpm in [0.0, 4000.0] {
        let fast = modes::analyze(&sys, rpm, ModalOptions { lowest: Some(10), ..Default::default() }).unwrap();
        let full = modes::analyze(&sys, rpm, ModalOptions::default()).unwrap();
        for (a, b) in fast.modes.iter().zip(&full.modes).take(10) {
            let (la, lb) = (a.eigenvalue[0].hypot(a.eigenvalue[1]), b.eigenvalue[0].hypot(b.eigenvalue[1]));
            assert!((a.eigenvalue[1] - b.eigenvalue[1]).abs() < 1e-8 * lb && (a.eigenvalue[0] - b.eigenvalue[0]).abs() < 1e-8 * lb, "{rpm} rpm: {la} vs {lb}");
            assert!(modes::mac(&a.vector, &b.vector) > 0.999_999, "{rpm} rpm: MAC {}", modes::mac(&a.vector, &b.vector));
        }
    }
    let speeds: Vec<f64> = (0..=10).map(|k| k as f64 * 400.0).collect();
    let camp = whirl::analysis::campbell::campbell(&sys, &speeds, 6, ModalOptions::default()).unwrap();
    let results: Vec<_> = speeds.iter().map(|&r| modes::analyze(&sys, r, ModalOptions::default()).unwrap()).collect();
    let dense = whirl::analysis::campbell::track(&speeds, &results, 6, Vec::new());
    for (a, b) in camp.modes.iter().zip(&dense.modes) {
        for (fa, fb) in a.frequency_hz.iter().zip(&b.frequency_hz) {
            assert!((fa - fb).abs() < 1e-8 * fb, "mode {}: {fa} vs {fb} Hz", a.index);
        }
    }
}

/// The Campbell sweep's mode following (each tracked mode carried from one speed to the next
/// by inverse iteration) against fresh solves of the lowest 12 modes at every speed tracked by
/// MAC (the sweep without following: dense up to 80 coordinates, the sparse Arnoldi run above),
/// on every shipped example that follows (no hysteretic terms, a narrow band) and on an unstable
/// one: every tracked frequency to 1e-8 relative, every damping ratio to 1e-8, the same whirl
/// directions — on a 200 rpm grid, coarser than the CLI's usual, so that each step really has
/// to be followed. (The reference is not the dense solve of every eigenvalue: on 5.9.2's 392
/// states at 800 rpm that one is 2e-8 off the first mode, whose followed and Arnoldi values
/// agree to 1e-11.)
#[test]
fn followed_campbell_equals_fresh_dense_solves() {
    let mut models: Vec<(String, whirl::Model, Option<f64>)> = EXAMPLES.iter().map(|e| (e.0.to_string(), common::load(e.0), e.1)).collect();
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_2.toml"))
        .unwrap()
        .replace("name = \"rotor\"", "name = \"rotor\"\nrotating_damping = 2e-4")
        .replace("kyy = 0.8e6", "kyy = 0.8e6\ncxx = 200\ncyy = 200");
    models.push(("5.9.2 with rotating damping".into(), common::parse(&text), None));
    let speeds: Vec<f64> = (0..=30).map(|k| k as f64 * 200.0).collect();
    let mut followed = 0;
    for (name, m, amplitude) in models {
        let sys = System::new(&m).unwrap();
        if sys.whirl_dependent() {
            continue;
        }
        let opt = ModalOptions { assembly: AssemblyOptions { undamped: false, amplitude }, ..Default::default() };
        let camp = whirl::analysis::campbell::campbell(&sys, &speeds, 6, opt).unwrap();
        followed += camp.followed_speeds;
        let fresh = ModalOptions { lowest: Some(12), ..opt };
        let results: Vec<_> = speeds.iter().map(|&r| modes::analyze(&sys, r, fresh).unwrap()).collect();
        let dense = whirl::analysis::campbell::track(&speeds, &results, 6, Vec::new());
        assert_eq!(camp.modes.len(), dense.modes.len(), "{name}");
        for (a, b) in camp.modes.iter().zip(&dense.modes) {
            for (k, rpm) in speeds.iter().enumerate() {
                let (fa, fb) = (a.frequency_hz[k], b.frequency_hz[k]);
                assert!((fa - fb).abs() < 1e-8 * fb, "{name}, mode {} at {} rpm: {fa} vs {fb} Hz", a.index, rpm);
                assert!(
                    (a.damping_ratio[k] - b.damping_ratio[k]).abs() < 1e-8,
                    "{name}, mode {} at {} rpm: ζ {} vs {}",
                    a.index,
                    rpm,
                    a.damping_ratio[k],
                    b.damping_ratio[k]
                );
                assert_eq!(a.whirl[k], b.whirl[k], "{name}, mode {} at {} rpm", a.index, rpm);
            }
        }
    }
    // most speeds of most models were followed (the comparison is not of two fresh solves)
    assert!(followed > 200, "{followed} speeds followed");
}

/// The threshold search's fast path (tracked modes, full checks) finds the full-spectrum
/// search's threshold on every example and on a rotor made unstable by cross-coupling, to the
/// root finder's 1e-3 rpm.
#[test]
fn fast_threshold_equals_the_full_spectrum_search() {
    let mut models: Vec<(String, whirl::Model)> = EXAMPLES.iter().filter(|e| e.1.is_none()).map(|e| (e.0.to_string(), common::load(e.0))).collect();
    // rotating (internal) damping on damped bearings: the first forward mode goes unstable
    // above the first critical speed
    let text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_2.toml"))
        .unwrap()
        .replace("name = \"rotor\"", "name = \"rotor\"\nrotating_damping = 2e-4")
        .replace("kyy = 0.8e6", "kyy = 0.8e6\ncxx = 200\ncyy = 200");
    models.push(("5.9.2 with rotating damping".into(), common::parse(&text)));
    for (name, m) in models {
        let sys = System::new(&m).unwrap();
        let set = ThresholdSettings::new(0.0, 15000.0);
        let fast = threshold::threshold(&sys, &set).unwrap();
        let full = threshold::threshold_full_spectrum(&sys, &set).unwrap();
        match (fast.threshold_rpm, full.threshold_rpm) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 2e-3, "{name}: {a} vs {b} rpm"),
            (a, b) => assert_eq!(a, b, "{name}"),
        }
        assert_eq!(fast.scan_speeds_rpm, full.scan_speeds_rpm);
        // the reported mode: the fast path's comes from the tracked modes' solve (unstable mode)
        // or from inverse iteration at a full check's eigenvalue (least stable at the end); the
        // same mode as the full search's, its eigenvalue to 1e-8 (1e-6 just above a threshold,
        // whose speed differs by up to the root finder's 1e-3 rpm) and its shape to a MAC of
        // 1 − 1e-8
        let pick = |t: &threshold::Threshold| t.unstable_mode.as_ref().map(|u| (u.mode.clone(), 1e-6)).or(t.least_stable_at_end.clone().map(|m| (m, 1e-8)));
        match (pick(&fast), pick(&full)) {
            (Some((a, tol)), Some((b, _))) => {
                let d = (a.eigenvalue[0] - b.eigenvalue[0]).hypot(a.eigenvalue[1] - b.eigenvalue[1]);
                assert!(d <= tol * b.eigenvalue[0].hypot(b.eigenvalue[1]), "{name}: {:?} vs {:?}", a.eigenvalue, b.eigenvalue);
                assert!(whirl::analysis::modes::mac(&a.vector, &b.vector) > 1.0 - 1e-8, "{name}: shapes differ");
                assert_eq!(a.whirl, b.whirl, "{name}");
            }
            (a, b) => assert_eq!(a.is_some(), b.is_some(), "{name}"),
        }
    }
}

/// Above `FULL_CHECK_LIMIT` coordinates the threshold follows the tracked modes alone, and says
/// so: on the uniform shaft with rotating (internal) damping, 162 elements (652 coordinates,
/// unchecked) give the threshold that 141 elements (568, with the full-spectrum checks) give, to
/// 1e-6 (both meshes put the disks at 0.5 and 1.0 m; their thresholds differ by 3e-8, and the
/// eigenvalues' own round-off in ζ is worth about 1e-3 rpm).
#[test]
fn unchecked_threshold_of_a_large_model_matches_a_checked_one() {
    let with_damping = |n: usize| {
        let mut m = uniform(n);
        m.shafts[0].rotating_damping = 2e-4;
        System::new(&m).unwrap()
    };
    let (big, small) = (with_damping(162), with_damping(141));
    assert!(big.n > threshold::FULL_CHECK_LIMIT && small.n <= threshold::FULL_CHECK_LIMIT);
    let set = ThresholdSettings::new(0.0, 6000.0);
    let (tb, ts) = (threshold::threshold(&big, &set).unwrap(), threshold::threshold(&small, &set).unwrap());
    let (a, b) = (tb.threshold_rpm.unwrap(), ts.threshold_rpm.unwrap());
    assert!((a - b).abs() < 1e-6 * b, "{a} vs {b} rpm");
    assert!(tb.warnings.iter().any(|w| w.contains("without the full-spectrum checks")));
    assert!(!ts.warnings.iter().any(|w| w.contains("without the full-spectrum checks")));
}

/// Asked for the `k` lowest modes, the sparse path gives `k` vibration modes even where
/// overdamped roots crowd the roots of smallest |λ|: Friswell 5.9.2 with three heavy dampers on
/// the shaft (3e6 N·s/m on 1e3 N/m; six real roots below its first mode) has the same 6 lowest
/// modes as the dense solve of every root, to 1e-8.
#[test]
fn lowest_modes_are_counted_in_vibration_modes_not_roots() {
    let mut text = std::fs::read_to_string(common::root().join("examples/friswell_5_9_2.toml")).unwrap();
    for st in [2, 4, 6] {
        text.push_str(&format!("\n[[bearing]]\nstations = [{st}, 0]\nkxx = 1e3\nkyy = 1e3\ncxx = 3e6\ncyy = 3e6\n"));
    }
    let sys = System::new(&common::parse(&text)).unwrap();
    assert!(modes::sparse_path(&sys));
    let sparse = modes::analyze(&sys, 4000.0, ModalOptions { lowest: Some(6), ..Default::default() }).unwrap();
    let dense = modes::analyze(&sys, 4000.0, ModalOptions::default()).unwrap();
    assert!(dense.overdamped_roots.len() >= 6, "the test needs overdamped roots: {:?}", dense.overdamped_roots);
    assert_eq!(sparse.modes.len(), 6);
    for (s, d) in sparse.modes.iter().zip(&dense.modes) {
        let err = (s.eigenvalue[0] - d.eigenvalue[0]).hypot(s.eigenvalue[1] - d.eigenvalue[1]) / d.eigenvalue[1].hypot(d.eigenvalue[0]);
        assert!(err < 1e-8, "sparse {:?}, dense {:?}", s.eigenvalue, d.eigenvalue);
    }
}
