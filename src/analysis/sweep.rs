//! The one parallel loop of the speed sweeps, and the library's choice of inner parallelism.
//!
//! A sweep runs one eigen-solve per speed on every core. faer's own
//! threads inside those solves would only compete with the sweep's (a solve in a nested pool is
//! slower than the same solve run sequentially), so while
//! a sweep runs several workers it sets faer to sequential and restores the caller's setting
//! afterwards. A single solve outside a sweep uses whatever the caller set.

use crate::analysis::modes::{self, ModalOptions, ModalResult};
use crate::assembly::System;

/// `f` over `items` on all cores, in order.
pub fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    par_map_with(items, crate::solver::cores(), f)
}

/// `f` over `items` with at most `workers` threads, in order. Items are handed out one at a time
/// from a shared counter, so items of unequal cost (study cases) balance as well as equal ones.
pub fn par_map_with<T: Sync, R: Send>(items: &[T], workers: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let task = crate::progress::Task::start("sweep", items.len());
    let f = |x: &T| {
        let r = f(x);
        task.tick();
        r
    };
    let threads = workers.max(1).min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let before = faer::get_global_parallelism();
    faer::set_global_parallelism(faer::Par::Seq);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (f, next) = (&f, &next);
    let mut out: Vec<(usize, R)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(move || {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        mine.push((i, f(item)));
                    }
                    mine
                })
            })
            .collect();
        // a worker's panic is a bug in whirl: re-raise it in the caller's thread
        handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
    });
    faer::set_global_parallelism(before);
    out.sort_by_key(|(i, _)| *i);
    out.into_iter().map(|(_, r)| r).collect()
}

/// Modal results at every speed, computed on all cores (the order is preserved).
pub fn sweep(sys: &System, speeds: &[f64], opt: ModalOptions) -> crate::Result<Vec<ModalResult>> {
    par_map(speeds, |&rpm| modes::analyze(sys, rpm, opt)).into_iter().collect()
}
