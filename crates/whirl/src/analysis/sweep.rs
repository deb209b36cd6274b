//! The speed sweeps' parallel loop: the library's one loop ([`crate::parallel::map`]) with the
//! sweep's progress.

use crate::analysis::modes::{self, ModalOptions, ModalResult};
use crate::assembly::System;

/// `f` over `items` on all cores, in order.
pub fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    par_map_with(items, crate::solver::cores(), f)
}

/// `f` over `items` with at most `workers` threads, in order ([`crate::parallel::map`]), the
/// progress counted in items.
pub fn par_map_with<T: Sync, R: Send>(items: &[T], workers: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let task = crate::progress::Task::start("sweep", items.len());
    crate::parallel::map(items, workers, |x: &T| {
        let r = f(x);
        task.tick();
        r
    })
}

/// Modal results at every speed, computed on all cores (the order is preserved).
pub fn sweep(sys: &System, speeds: &[f64], opt: ModalOptions) -> crate::Result<Vec<ModalResult>> {
    par_map(speeds, |&rpm| modes::analyze(sys, rpm, opt)).into_iter().collect()
}
