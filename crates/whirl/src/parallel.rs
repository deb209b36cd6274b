//! The library's one parallel loop, over speeds, cases and a speed's mode clusters alike, on
//! rayon's work-stealing pool (the pool faer itself uses).
//!
//! whirl's numerical kernels pass faer's parallelism explicitly (`Par::Seq`: a speed's solve is
//! too small to gain from splitting, and whirl's parallelism is over the items). faer's
//! high-level calls (a dense LU, an SVD) read faer's global setting, which whirl never changes;
//! the command line sets it once, at its start, to sequential. A caller who leaves it parallel
//! gets faer's tasks nested in the same pool as the loop's, which work-stealing shares among the
//! cores instead of starting more threads than there are cores.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

static OWN_POOLS: AtomicBool = AtomicBool::new(false);

/// From now on every loop runs in a pool of its own, started and ended with it, instead of
/// rayon's global pool, whose threads live on between loops. For hosts that fork (Python's
/// `multiprocessing` on Linux): a child forked while a pool's threads exist inherits the pool
/// without its threads, and its first loop would wait for them forever; without threads left
/// between loops, a fork between two calls is safe. Costs a thread start per loop.
pub fn use_own_pools() {
    OWN_POOLS.store(true, Ordering::Relaxed);
}

/// `f` over `items` with at most `workers` threads, in order. Every item is a task of its own,
/// so items of unequal cost (study cases, clusters of modes) balance as well as equal ones. A
/// loop inside a loop runs in the outer loop's pool. A worker's panic is re-raised in the
/// caller's thread.
pub fn map<T: Sync, R: Send>(items: &[T], workers: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = workers.max(1).min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let run = || items.par_iter().with_max_len(1).map(&f).collect();
    // inside a pool, or asked for the whole global pool: the current pool
    let own = OWN_POOLS.load(Ordering::Relaxed);
    if rayon::current_thread_index().is_some() || (!own && threads >= rayon::current_num_threads()) {
        return run();
    }
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(run),
        // no thread could be started: in this thread
        Err(_) => items.iter().map(f).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::map;

    #[test]
    fn keeps_the_order_and_nests() {
        let items: Vec<usize> = (0..100).collect();
        let out = map(&items, 2, |&i| map(&[i, i + 1], 2, |&j| j * j).iter().sum::<usize>());
        let want: Vec<usize> = items.iter().map(|&i| i * i + (i + 1) * (i + 1)).collect();
        assert_eq!(out, want);
        assert_eq!(map(&items[..1], 4, |&i| i + 1), vec![1]);
    }

    #[test]
    fn re_raises_a_panic() {
        let r = std::panic::catch_unwind(|| map(&[1, 2, 3], 2, |&i| if i == 2 { panic!("two") } else { i }));
        assert!(r.is_err());
    }
}
