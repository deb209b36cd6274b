//! Benchmarks of the analyses on the Friswell 5.9.1 model (6 and 48 elements) and the dissertation's
//! single-disk rotor, and the scale table's Campbell diagrams of uniform shafts of 100 to 20 000
//! coordinates: `cargo bench`. Figures in the README are ratios against ROSS measured by
//! `bench/ross_compare.py` in the same session.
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
