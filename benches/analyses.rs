//! Benchmarks of the analyses on the Friswell 5.9.1 model (6 and 48 elements) and the dissertation's
//! single-disk rotor, and the scale table's Campbell diagrams of uniform shafts of 100 to 20 000
//! coordinates: `cargo bench`. The figures are in docs/benchmarks.md; its ratios against ROSS
//! come from `bench/ross_compare.py`, which times ROSS and whirl in the same run.
use std::path::Path;

use whirl::analysis::modes::ModalOptions;
use whirl::assembly::{AssemblyOptions, System};

fn main() {
    // as the CLI does: parallel across speeds, sequential inside one solve
    faer::set_global_parallelism(faer::Par::Seq);
    divan::main();
}

const MODELS: [&str; 3] = ["examples/friswell_5_9_1.toml", "examples/friswell_5_9_2.toml", "examples/jafri/single_disk_loose.toml"];

fn system(path: &str) -> System {
    let m = whirl::io::model_file::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    System::new(&m).unwrap()
}

/// Campbell diagram, 101 speeds from 0 to 10 000 rpm, 8 tracked modes.
#[divan::bench(args = MODELS, sample_count = 5)]
fn campbell_101_speeds(b: divan::Bencher, path: &str) {
    let sys = system(path);
    let speeds: Vec<f64> = (0..=100).map(|k| k as f64 * 100.0).collect();
    b.bench(|| whirl::analysis::campbell::campbell(&sys, &speeds, 8, ModalOptions::default()).unwrap());
}

/// Threshold speed search over 0–15 000 rpm with a 100 rpm scan.
#[divan::bench(args = MODELS, sample_count = 5)]
fn threshold_0_15000(b: divan::Bencher, path: &str) {
    let sys = system(path);
    b.bench(|| {
        whirl::analysis::threshold::threshold(
            &sys,
            &whirl::analysis::threshold::ThresholdSettings { step: 100.0, ..whirl::analysis::threshold::ThresholdSettings::new(0.0, 15000.0) },
        )
        .unwrap()
    });
}

/// The pieces of one speed: assembly, full eigen-solve, partial eigen-solve (20 modes).
#[divan::bench(args = MODELS)]
fn assemble(b: divan::Bencher, path: &str) {
    let sys = system(path);
    b.bench(|| sys.at(3000.0, AssemblyOptions::default()));
}

#[divan::bench(args = MODELS, sample_count = 10)]
fn solve_full(b: divan::Bencher, path: &str) {
    let sys = system(path);
    let mats = sys.at(3000.0, AssemblyOptions::default());
    b.bench(|| whirl::solver::solve(&mats, true).unwrap());
}

/// Every eigenvalue, no vectors, of the state matrix at 8000 rpm: whirl's path (faer's Hessenberg
/// reduction and `solver::hqr`, up to `SolverParams::hqr_up_to` states) …
#[divan::bench(args = MODELS, sample_count = 20)]
fn eigenvalues_whirl(b: divan::Bencher, path: &str) {
    let a = state_matrix(path);
    b.bench(|| whirl::solver::dense::eigen(&a, false).unwrap());
}

/// … and faer's whole unblocked solver on the same matrix.
#[divan::bench(args = MODELS, sample_count = 20)]
fn eigenvalues_faer(b: divan::Bencher, path: &str) {
    let a = state_matrix(path);
    let auto = <faer::linalg::evd::EvdParams as faer::Auto<f64>>::auto();
    let schur = faer::linalg::evd::SchurParams { blocking_threshold: usize::MAX, ..<faer::linalg::evd::SchurParams as faer::Auto<f64>>::auto() };
    b.bench(|| faer_eigenvalues(&a, faer::linalg::evd::EvdParams { schur, ..auto }));
}

/// Every eigenvalue of `a` by faer's `evd_real` with `params`, no vectors.
fn faer_eigenvalues(a: &faer::Mat<f64>, params: faer::linalg::evd::EvdParams) {
    let n = a.nrows();
    let (mut re, mut im) = (faer::diag::Diag::<f64>::zeros(n), faer::diag::Diag::<f64>::zeros(n));
    let par = faer::Par::Seq;
    let params = params.into();
    let no = faer::linalg::evd::ComputeEigenvectors::No;
    let mut mem = faer::dyn_stack::MemBuffer::new(faer::linalg::evd::evd_scratch::<f64>(n, no, no, par, params));
    faer::linalg::evd::evd_real(a.as_ref(), re.as_mut(), im.as_mut(), None, None, par, faer::dyn_stack::MemStack::new(&mut mem), params).unwrap();
}

fn state_matrix(path: &str) -> faer::Mat<f64> {
    let sys = system(path);
    whirl::solver::state_form(&sys.at(8000.0, AssemblyOptions::default())).unwrap().a
}

#[divan::bench(args = MODELS, sample_count = 10)]
fn solve_lowest_20(b: divan::Bencher, path: &str) {
    let sys = system(path);
    let mats = sys.sparse_at(3000.0, AssemblyOptions::default());
    b.bench(|| whirl::solver::solve_lowest(&mats, 20).unwrap());
}

#[divan::bench(args = MODELS, sample_count = 10)]
fn modes_at_one_speed(b: divan::Bencher, path: &str) {
    let sys = system(path);
    b.bench(|| whirl::analysis::modes::analyze(&sys, 3000.0, ModalOptions { lowest: Some(20), ..Default::default() }).unwrap());
}

/// The README's scale table: the lowest 10 modes over 101 speeds (0–4000 rpm) of the uniform
/// shaft of `whirl::model::reference::uniform_shaft` with 24, 249, 1249 and 4999 elements
/// (100, 1000, 5000 and 20 000 coordinates).
#[divan::bench(args = [24, 249, 1249, 4999], sample_count = 1, sample_size = 1)]
fn campbell_scale(b: divan::Bencher, n_elements: usize) {
    let sys = System::new(&whirl::model::reference::uniform_shaft(n_elements).unwrap()).unwrap();
    let speeds: Vec<f64> = (0..=100).map(|k| k as f64 * 40.0).collect();
    b.bench(|| whirl::analysis::campbell::campbell(&sys, &speeds, 10, ModalOptions::default()).unwrap());
}

/// The small dense kernel of the sparse solver: every eigenvalue of an upper Hessenberg matrix
/// of 30 to 120 rows (the Ritz problem of an Arnoldi space), by whirl's double-shift QR
/// (`solver::hqr`) and by faer's general solver (`evd_real` with its default parameters, which
/// first reduces the already Hessenberg matrix), on the same matrices.
#[divan::bench(args = [30, 60, 120], sample_count = 20)]
fn hessenberg_qr_whirl(b: divan::Bencher, n: usize) {
    let h = hessenberg_test_matrix(n);
    b.bench(|| whirl::solver::hqr::eigenvalues(h.as_ref()).unwrap());
}

/// faer's side of [`hessenberg_qr_whirl`].
#[divan::bench(args = [30, 60, 120], sample_count = 20)]
fn hessenberg_qr_faer(b: divan::Bencher, n: usize) {
    let h = hessenberg_test_matrix(n);
    b.bench(|| faer_eigenvalues(&h, <faer::linalg::evd::EvdParams as faer::Auto<f64>>::auto()));
}

/// The Hessenberg matrix of `n` Arnoldi steps on a shift-invert operator like the sparse
/// solver's: a real block-diagonal S of 200 2×2 blocks whose eigenvalues are θ = 1/λ for the
/// lightly damped λ_k = k² (−0.01 + i), from a fixed start vector (Gram–Schmidt twice).
fn hessenberg_test_matrix(n: usize) -> faer::Mat<f64> {
    let ns = 400;
    let apply = |x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; ns];
        for k in 0..ns / 2 {
            let w = ((k + 1) * (k + 1)) as f64;
            let theta = faer::c64::new(1.0, 0.0) / faer::c64::new(-0.01 * w, w);
            let (a, b) = (theta.re, theta.im);
            y[2 * k] = a * x[2 * k] + b * x[2 * k + 1];
            y[2 * k + 1] = -b * x[2 * k] + a * x[2 * k + 1];
        }
        y
    };
    let mut v: Vec<Vec<f64>> = vec![(0..ns).map(|i| 1.0 + (i % 7) as f64 * 0.1).collect()];
    let nrm = v[0].iter().map(|x| x * x).sum::<f64>().sqrt();
    v[0].iter_mut().for_each(|x| *x /= nrm);
    let mut h = faer::Mat::<f64>::zeros(n, n);
    for j in 0..n {
        let mut w = apply(&v[j]);
        for _ in 0..2 {
            for (i, vi) in v.iter().enumerate() {
                let d: f64 = vi.iter().zip(&w).map(|(a, b)| a * b).sum();
                h[(i, j)] += d;
                w.iter_mut().zip(vi).for_each(|(x, y)| *x -= d * y);
            }
        }
        let beta = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        if j + 1 < n {
            h[(j + 1, j)] = beta;
            v.push(w.into_iter().map(|x| x / beta).collect());
        }
    }
    h
}

/// `simulate`, 0.1 s from rest with an unbalance on the first disk: Friswell 5.9.1 at 4000 rpm
/// (linear: the exact method) and the seed's single-disk rotor with its fit as a Coulomb joint at
/// 6000 rpm (generalized-α with the default step control).
#[divan::bench(args = [("examples/friswell_5_9_1.toml", 3, 4000.0), ("examples/friction/seed_single_disk_fit.toml", 15, 6000.0)], sample_count = 5)]
fn simulate_0_1_s(b: divan::Bencher, (path, station, rpm): (&str, usize, f64)) {
    let sys = system(path);
    let set = whirl::analysis::simulate::SimulationSettings {
        unbalance: vec![whirl::analysis::simulate::Unbalance { station, magnitude: 1e-4, phase: 0.0 }],
        tolerance: Some(1e-6),
        ..whirl::analysis::simulate::SimulationSettings::new(rpm, 0.1, 1e-4)
    };
    b.bench(|| whirl::analysis::simulate::simulate(&sys, &set).unwrap());
}

/// A model with computed bearings (`[bearing.journal]`, `[bearing.seal]`) and the same model with
/// each such bearing's coefficients tabulated at `speeds` (linear between them): the cost of
/// computing them against the tabulated model's.
fn computed_and_tabulated(path: &str, speeds: &[f64]) -> (System, System) {
    use whirl::model::law::{LinearContext, Tabulated};
    use whirl::model::{Interpolation, SpeedTable};
    let m = whirl::io::model_file::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    let mut tab = m.clone();
    for c in tab.connections.iter_mut().filter(|c| c.law.computed_from().is_some()) {
        let spin_ratio = m.shafts[m.shaft_of_station(c.i)].spin_ratio;
        let at: Vec<_> = speeds
            .iter()
            .map(|&rpm| {
                c.law.linear(&LinearContext { rpm, spin: rpm * std::f64::consts::PI / 30.0 * spin_ratio, whirl: None, undamped: false, amplitude: None })
            })
            .collect();
        let mut t = Tabulated::default();
        for a in 0..2 {
            for b in 0..2 {
                let col = |f: &dyn Fn(&whirl::model::law::Coefficients) -> f64| {
                    SpeedTable::table(speeds.to_vec(), at.iter().map(f).collect(), Interpolation::Linear, false)
                };
                t.k[a][b] = Some(col(&|co| co.k[a][b]));
                t.c[a][b] = Some(col(&|co| co.c[a][b]));
                if c.law.has_mass() {
                    t.m[a][b] = Some(col(&|co| co.m[a][b]));
                }
            }
        }
        c.law = std::sync::Arc::new(t);
    }
    (System::new(&m).unwrap(), System::new(&tab).unwrap())
}

const COMPUTED: [&str; 4] = [
    "examples/bearings/flexible_rotor_fitted_hub.toml",
    "examples/seals/pump_rotor_seals.toml",
    "examples/bearings/rigid_rotor_pad_bearings.toml",
    "examples/seals/compressor_labyrinth.toml",
];

/// One speed of a bore of pads from cold: the four nodes of its table around the speed solved,
/// each on its converged grid (theory manual §3.4.3); lemon pads fixed, or the four pads of a
/// tilting-pad bearing. Every sample is a fresh bore (its length changed by a part in 10⁹, so a
/// table of its own).
#[divan::bench(args = [false, true], sample_count = 3, sample_size = 1)]
fn pad_bearing_cold_speed(b: divan::Bencher, tilting: bool) {
    use whirl::model::law::{FilmModel, JournalBearing, Pad};
    let pads: Vec<Pad> = match tilting {
        false => [90.0f64, 270.0].iter().map(|a| Pad { pivot: a.to_radians(), arc: 150f64.to_radians(), preload: 0.5, offset: 0.5 }).collect(),
        true => [45.0f64, 135.0, 225.0, 315.0].iter().map(|a| Pad { pivot: a.to_radians(), arc: 80f64.to_radians(), preload: 0.3, offset: 0.5 }).collect(),
    };
    let n = std::sync::atomic::AtomicU32::new(0);
    b.bench(|| {
        let k = n.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        let bearing = JournalBearing::new(FilmModel::Finite, 0.1, 0.05 * (1.0 + 1e-9 * k as f64), 1e-4, 0.02, 5000.0, -std::f64::consts::FRAC_PI_2);
        bearing.with_pads(pads.clone(), tilting).state(3000.0 * std::f64::consts::PI / 30.0).unwrap()
    });
}

/// Campbell diagram, 101 speeds 1000–11 000 rpm, 8 modes, with the bearings computed (the finite
/// film's table built before timing, as after a process's first speed) …
#[divan::bench(args = COMPUTED, sample_count = 5)]
fn campbell_computed_bearings(b: divan::Bencher, path: &str) {
    let speeds: Vec<f64> = (0..=100).map(|k| 1000.0 + k as f64 * 100.0).collect();
    let (sys, _) = computed_and_tabulated(path, &speeds);
    whirl::analysis::campbell::campbell(&sys, &speeds, 8, ModalOptions::default()).unwrap();
    b.bench(|| whirl::analysis::campbell::campbell(&sys, &speeds, 8, ModalOptions::default()).unwrap());
}

/// … and with them tabulated at the same speeds.
#[divan::bench(args = COMPUTED, sample_count = 5)]
fn campbell_tabulated_bearings(b: divan::Bencher, path: &str) {
    let speeds: Vec<f64> = (0..=100).map(|k| 1000.0 + k as f64 * 100.0).collect();
    let (_, sys) = computed_and_tabulated(path, &speeds);
    b.bench(|| whirl::analysis::campbell::campbell(&sys, &speeds, 8, ModalOptions::default()).unwrap());
}

/// Threshold search over 1000–11 000 rpm, 100 rpm scan, with the bearings computed …
#[divan::bench(args = COMPUTED, sample_count = 5)]
fn threshold_computed_bearings(b: divan::Bencher, path: &str) {
    let speeds: Vec<f64> = (0..=100).map(|k| 1000.0 + k as f64 * 100.0).collect();
    let (sys, _) = computed_and_tabulated(path, &speeds);
    let set = whirl::analysis::threshold::ThresholdSettings { step: 100.0, ..whirl::analysis::threshold::ThresholdSettings::new(1000.0, 11000.0) };
    whirl::analysis::threshold::threshold(&sys, &set).unwrap();
    b.bench(|| whirl::analysis::threshold::threshold(&sys, &set).unwrap());
}

/// … and with them tabulated every 100 rpm (linear between: the root lands within the
/// interpolation's error of the computed one).
#[divan::bench(args = COMPUTED, sample_count = 5)]
fn threshold_tabulated_bearings(b: divan::Bencher, path: &str) {
    let speeds: Vec<f64> = (0..=100).map(|k| 1000.0 + k as f64 * 100.0).collect();
    let (_, sys) = computed_and_tabulated(path, &speeds);
    let set = whirl::analysis::threshold::ThresholdSettings { step: 100.0, ..whirl::analysis::threshold::ThresholdSettings::new(1000.0, 11000.0) };
    b.bench(|| whirl::analysis::threshold::threshold(&sys, &set).unwrap());
}

/// Threshold search over 1000–15 000 rpm, 100 rpm scan, of the compressor rotor with its
/// labyrinth's coefficients at the running speed (`false`) and at each mode's own whirl
/// (`true`: every mode iterated on its whirl at every speed, theory manual §5.3).
#[divan::bench(args = [false, true], sample_count = 5)]
fn threshold_labyrinth_at_whirl(b: divan::Bencher, at_whirl: bool) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/seals/compressor_labyrinth.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if at_whirl {
        text = text.replacen("\n[bearing.labyrinth]\n", "\n[bearing.labyrinth]\ncoefficients = \"whirl\"\n", 1);
        assert!(text.contains("coefficients = \"whirl\"\n"));
    }
    let sys = System::new(&whirl::io::model_file::parse(&path, &text).unwrap()).unwrap();
    let set = whirl::analysis::threshold::ThresholdSettings { step: 100.0, ..whirl::analysis::threshold::ThresholdSettings::new(1000.0, 15000.0) };
    b.bench(|| whirl::analysis::threshold::threshold(&sys, &set).unwrap());
}

/// The periodic steady state with a slipping friction joint, by harmonic balance (9 harmonics)
/// and by a run in time long enough to settle (4 s from rest at T/400 fixed steps, the run
/// `tests/harmonic_balance.rs` compares with): `examples/friction/gravity_slipping_fit.toml` at
/// 1000 rpm under gravity and unbalance; and the seed's single-disk rotor with its Coulomb fit
/// at 6000 rpm (2 s in time), whose fit holds.
const STEADY: [(&str, usize, f64, f64); 2] =
    [("examples/friction/gravity_slipping_fit.toml", 2, 1000.0, 4.0), ("examples/friction/seed_single_disk_fit.toml", 15, 6000.0, 2.0)];

fn steady_loads(station: usize) -> Vec<whirl::analysis::response::Unbalance> {
    vec![whirl::analysis::response::Unbalance { station, magnitude: 2e-4, phase: 0.3 }]
}

#[divan::bench(args = STEADY, sample_count = 5)]
fn steady_state_harmonic_balance(b: divan::Bencher, (path, station, rpm, _): (&str, usize, f64, f64)) {
    let sys = system(path);
    let set = whirl::analysis::harmonic_balance::HarmonicSettings {
        unbalance: steady_loads(station),
        gravity: true,
        ..whirl::analysis::harmonic_balance::HarmonicSettings::new(rpm, 9)
    };
    b.bench(|| whirl::analysis::harmonic_balance::harmonic_balance(&sys, &set).unwrap());
}

#[divan::bench(args = STEADY, sample_count = 3)]
fn steady_state_in_time(b: divan::Bencher, (path, station, rpm, duration): (&str, usize, f64, f64)) {
    let sys = system(path);
    let period = 60.0 / rpm;
    let set = whirl::analysis::simulate::SimulationSettings {
        unbalance: steady_loads(station),
        gravity: true,
        tolerance: None,
        ..whirl::analysis::simulate::SimulationSettings::new(rpm, duration, period / 400.0)
    };
    b.bench(|| whirl::analysis::simulate::simulate(&sys, &set).unwrap());
}

/// The self-excited friction whirl by harmonic balance (from the describing function's limit
/// cycle, its search included) and by a run in time from a small forward whirl long enough to
/// settle: the tilting disk of
/// `examples/friction/elliptical_whirl.toml` at 20 000 rpm (an ellipse: a stick–slip joint, an
/// anisotropic support; 7 harmonics; 0.5 s at T/400 fixed steps, settled to 1e-4 by 0.3 s), and
/// the run-up rotor `examples/friction/runup_through_fit.toml` at 3000 rpm (a massive shaft on
/// anisotropic bearings, a Coulomb joint; 15 harmonics; 60 s at fixed steps of 1e-4 s, the run
/// `tests/harmonic_balance.rs` compares with).
const WHIRLS: [(&str, f64, usize); 2] = [("examples/friction/elliptical_whirl.toml", 20000.0, 7), ("examples/friction/runup_through_fit.toml", 3000.0, 15)];

#[divan::bench(args = WHIRLS, sample_count = 5)]
fn steady_whirl_harmonic_balance(b: divan::Bencher, (path, rpm, harmonics): (&str, f64, usize)) {
    let sys = system(path);
    let set =
        whirl::analysis::harmonic_balance::HarmonicSettings { self_excited: true, ..whirl::analysis::harmonic_balance::HarmonicSettings::new(rpm, harmonics) };
    b.bench(|| whirl::analysis::harmonic_balance::harmonic_balance(&sys, &set).unwrap());
}

#[divan::bench(args = WHIRLS, sample_count = 3)]
fn steady_whirl_in_time(b: divan::Bencher, (path, rpm, _): (&str, f64, usize)) {
    let sys = system(path);
    let set = if path.contains("elliptical") {
        let (a, w) = (7.27e-4, 2.0 * std::f64::consts::PI * 118.36);
        whirl::analysis::simulate::SimulationSettings {
            initial: vec![
                whirl::analysis::simulate::Initial { station: 2, dof: 2, value: a, velocity: false },
                whirl::analysis::simulate::Initial { station: 2, dof: 3, value: a * w, velocity: true },
            ],
            tolerance: None,
            ..whirl::analysis::simulate::SimulationSettings::new(rpm, 0.5, 1.0 / 118.49 / 400.0)
        }
    } else {
        whirl::analysis::simulate::SimulationSettings {
            initial: vec![
                whirl::analysis::simulate::Initial { station: 2, dof: 1, value: 3e-4, velocity: false },
                whirl::analysis::simulate::Initial { station: 2, dof: 0, value: 0.04, velocity: true },
            ],
            ..whirl::analysis::simulate::SimulationSettings::new(rpm, 60.0, 1e-4)
        }
    };
    b.bench(|| whirl::analysis::simulate::simulate(&sys, &set).unwrap());
}
