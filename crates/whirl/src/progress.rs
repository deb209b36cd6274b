//! Progress of long analyses, for a front end to show.
//!
//! An analysis opens a [`Task`] with its number of steps and ticks it as steps complete; only
//! the outermost open task reports (a calibration's thresholds, each a speed sweep, show as the
//! calibration's own evaluations, not as a bar restarting at every sweep). The library never
//! draws anything: a front end installs a [`Reporter`] with [`set_reporter`] (the command line
//! draws a bar on a terminal's stderr); without one, ticking costs an atomic load.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, RwLock};
use std::time::Instant;

/// Receives the progress of the outermost task.
pub trait Reporter: Send + Sync {
    /// `done` of `total` steps of `task` are complete, `elapsed` seconds after it started.
    fn report(&self, task: &str, done: usize, total: usize, elapsed: f64);
    /// The task has ended (successfully or not).
    fn finish(&self, task: &str);
}

static REPORTER: RwLock<Option<Arc<dyn Reporter>>> = RwLock::new(None);
static DEPTH: AtomicUsize = AtomicUsize::new(0);

/// Install (or, with `None`, remove) the reporter of every later task.
pub fn set_reporter(r: Option<Arc<dyn Reporter>>) {
    if let Ok(mut g) = REPORTER.write() {
        *g = r;
    }
}

fn reporter() -> Option<Arc<dyn Reporter>> {
    REPORTER.read().ok().and_then(|g| g.clone())
}

/// An open task; it closes when dropped.
pub struct Task {
    name: &'static str,
    total: usize,
    done: AtomicUsize,
    start: Instant,
    outer: bool,
    reporter: Option<Arc<dyn Reporter>>,
}

impl Task {
    /// Open a task of `total` steps.
    pub fn start(name: &'static str, total: usize) -> Task {
        let outer = DEPTH.fetch_add(1, Ordering::SeqCst) == 0;
        let reporter = if outer { reporter() } else { None };
        Task { name, total: total.max(1), done: AtomicUsize::new(0), start: Instant::now(), outer, reporter }
    }

    /// One more step is complete (callable from several threads).
    pub fn tick(&self) {
        let d = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.set(d);
    }

    /// `done` steps are complete.
    pub fn set(&self, done: usize) {
        if let Some(r) = &self.reporter {
            r.report(self.name, done.min(self.total), self.total, self.start.elapsed().as_secs_f64());
        }
    }
}

impl Drop for Task {
    fn drop(&mut self) {
        DEPTH.fetch_sub(1, Ordering::SeqCst);
        if self.outer
            && let Some(r) = &self.reporter
        {
            r.finish(self.name);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[derive(Default)]
    struct Log(Mutex<Vec<(String, usize, usize)>>);

    impl Reporter for Log {
        fn report(&self, task: &str, done: usize, total: usize, _: f64) {
            self.0.lock().unwrap().push((task.to_string(), done, total));
        }
        fn finish(&self, task: &str) {
            self.0.lock().unwrap().push((format!("end {task}"), 0, 0));
        }
    }

    /// Only the outermost task reports; the reporter sees every tick of it and its end.
    #[test]
    fn the_outermost_task_reports() {
        let log = Arc::new(Log::default());
        set_reporter(Some(log.clone()));
        {
            let outer = Task::start("outer", 2);
            for _ in 0..2 {
                let inner = Task::start("inner", 10);
                inner.tick();
                outer.tick();
            }
        }
        set_reporter(None);
        let got = log.0.lock().unwrap().clone();
        assert_eq!(got, vec![("outer".into(), 1, 2), ("outer".into(), 2, 2), ("end outer".into(), 0, 0)]);
    }
}
