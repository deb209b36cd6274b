//! The library's one parallel loop, over speeds, cases and a speed's mode clusters alike.
//!
//! A sweep runs one eigen-solve per item on every core. faer's own threads inside those solves
//! would only compete with the loop's (a solve in a nested pool is slower than the same solve
//! run sequentially), so while the loop runs several workers it sets faer to sequential and
//! restores the caller's setting afterwards. A single solve outside a loop uses whatever the
//! caller set.

/// `f` over `items` with at most `workers` threads, in order. Items are handed out one at a time
/// from a shared counter, so items of unequal cost (study cases, clusters of modes) balance as
/// well as equal ones. A worker's panic is re-raised in the caller's thread.
pub fn map<T: Sync, R: Send>(items: &[T], workers: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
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
        handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
    });
    faer::set_global_parallelism(before);
    out.sort_by_key(|(i, _)| *i);
    out.into_iter().map(|(_, r)| r).collect()
}
