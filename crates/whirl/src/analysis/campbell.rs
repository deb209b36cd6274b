//! Campbell diagram: damped modes across a speed range, **tracked** — each mode followed as the
//! eigenpair that continues it, or matched by shape (modal assurance criterion) between
//! consecutive speeds, never re-sorted by frequency — and the damped critical speeds where a
//! tracked mode's frequency crosses the 1X line.
//!
//! Tracking: the `n_modes` lowest modes at the first speed are followed. In a sweep of at least
//! [`SolverParams::follow_from_speeds`](crate::solver::SolverParams::follow_from_speeds) speeds on a model without hysteretic terms where following pays
//! ([`Sweep::new`]: a narrow band) each tracked mode is carried from
//! one speed to the next by inverse iteration ([`crate::solver::follow`]) from its eigenvalue
//! extrapolated from the last three speeds and its last eigenvector: the mode at the next speed
//! *is* the eigenpair that continues it, to a backward error of 1e-15 in the pencil. Wherever
//! that cannot be done with certainty (the iteration does not converge, lands on a neighbouring
//! mode, or a mode stops vibrating), and in every other sweep, the speed is solved afresh and
//! every candidate mode (the lowest `2 n_modes + 4`; `n_modes + max(6, n_modes/2)` on a model of
//! more than 80 coordinates, solved by the sparse solver) is compared with each tracked mode's
//! shape at the previous speed; pairs are assigned greedily by decreasing MAC, ties broken by
//! closeness in frequency. Critical speeds are the 1X crossings, located by linear
//! interpolation of `f(Ω) − Ω` between the two bracketing speeds.

use serde::Serialize;

use faer::c64;

use crate::analysis::modes::{self, ModalOptions, ModalResult, Mode, Whirl, mac};
use crate::analysis::sweep::{par_map_with, sweep};
use crate::assembly::System;
use crate::solver::SolverParams;
use crate::solver::follow::{Followed, Follower, Sweep};

/// One mode followed across the speeds.
#[derive(Clone, Debug, Serialize)]
pub struct TrackedMode {
    /// 1-based index in the order of the first speed
    pub index: usize,
    /// frequency at each speed, cpm
    pub frequency_cpm: Vec<f64>,
    /// frequency at each speed, Hz
    pub frequency_hz: Vec<f64>,
    /// damping ratio ζ at each speed
    pub damping_ratio: Vec<f64>,
    /// logarithmic decrement at each speed
    pub log_dec: Vec<f64>,
    /// whirl direction at each speed
    pub whirl: Vec<Whirl>,
    /// stability verdict at each speed (the round-off allowance of
    /// [`crate::analysis::modes::zeta_tolerance`], or neutral)
    pub stable: Vec<bool>,
    /// MAC with the previous speed's shape (1 at the first speed)
    pub mac: Vec<f64>,
}

/// A 1X crossing of a tracked mode.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalSpeed {
    /// the crossing speed, rpm (linear interpolation between grid speeds)
    pub speed_rpm: f64,
    /// tracked mode index
    pub mode: usize,
    /// whirl of the mode at the crossing
    pub whirl: Whirl,
    /// damping ratio at the crossing
    pub damping_ratio: f64,
}

/// A Campbell diagram.
#[derive(Clone, Debug, Serialize)]
pub struct Campbell {
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// the tracked modes
    pub modes: Vec<TrackedMode>,
    /// damped critical speeds of forward-whirling modes
    pub critical_speeds_rpm: Vec<f64>,
    /// every 1X crossing, forward or backward
    pub critical_speeds: Vec<CriticalSpeed>,
    /// lowest speed where any tracked mode has ζ < 0 on this grid (see `threshold` for the exact value)
    pub first_unstable_rpm: Option<f64>,
    /// held speed tables and similar notes
    pub warnings: Vec<String>,
    /// how many speeds were reached by mode following (module docs); the others were solved
    /// afresh
    pub followed_speeds: usize,
}

/// Build the Campbell diagram over `speeds` (rpm, increasing) following `n_modes` modes.
///
/// ```
/// use whirl::analysis::campbell::campbell;
/// # let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
/// let m = whirl::io::model_file::load(&examples.join("friswell_5_9_1.toml")).unwrap();
/// let sys = whirl::assembly::System::new(&m).unwrap();
/// let c = campbell(&sys, &[0.0, 2000.0, 4000.0], 4, Default::default()).unwrap();
/// // Friswell et al. 2010, Example 5.9.1: the first pair splits to 85.39 (backward) and
/// // 87.80 rad/s (forward) at 4000 rpm
/// let w = |k: usize| c.modes[k].frequency_hz[2] * 2.0 * std::f64::consts::PI;
/// let (lo, hi) = (w(0).min(w(1)), w(0).max(w(1)));
/// assert!((lo - 85.39).abs() < 0.01 && (hi - 87.80).abs() < 0.01);
/// ```
pub fn campbell(sys: &System, speeds: &[f64], n_modes: usize, opt: ModalOptions) -> crate::Result<Campbell> {
    let (lo, hi) = crate::analysis::modes::check_speed_grid(speeds)?;
    let warnings = sys.model().check_range(lo, hi)?;
    // tracking needs the lowest 2n + 4 modes as candidates, no more; on a model that takes the
    // sparse solver (more than 80 coordinates), whose cost grows with the square of the modes
    // asked for, the lowest n + max(6, n/2)
    let candidates = if sys.n > SolverParams::DEFAULT.dense_up_to { n_modes + (n_modes / 2).max(6) } else { 2 * n_modes + 4 };
    let opt = ModalOptions { lowest: Some(opt.lowest.unwrap_or(candidates).max(candidates)), ..opt };
    // following pays over many close speeds; a short sweep solves each afresh, in parallel
    if !sys.whirl_dependent()
        && speeds.len() >= SolverParams::DEFAULT.follow_from_speeds
        && let Some(sweep) = Sweep::new(sys.m.pattern())
    {
        return followed(sys, speeds, n_modes, opt, &sweep, warnings);
    }
    // speeds are solved in parallel a block at a time and tracked as each block arrives, so that
    // only a block's mode shapes are held (a 5000-coordinate model's shapes at 101 speeds would
    // take 400 MB): as many speeds as hold about 16 MB (a mode keeps about 200 bytes a node:
    // its complex vector and eigenvector, four components each, and its station shape), and at
    // least four per core
    let task = crate::progress::Task::start("campbell", speeds.len());
    let cores = crate::solver::cores();
    let per_speed = candidates.max(1) * sys.model().nodes.len().max(1) * 200;
    let block = (16 << 20) / per_speed;
    let block = block.max(4 * cores);
    let mut tracker: Option<Tracker> = None;
    for chunk in speeds.chunks(block) {
        for r in sweep(sys, chunk, opt)? {
            task.tick();
            match tracker.as_mut() {
                None => tracker = Some(Tracker::new(&r, n_modes)),
                Some(t) => {
                    t.push(&r);
                }
            }
        }
    }
    Ok(tracker.expect("a checked speed grid is not empty").finish(speeds, warnings))
}

/// The Campbell sweep by mode following (module docs): sequential over the speeds, each one
/// followed from the last, or solved afresh (`opt`, with its candidate count) and tracked by
/// MAC where following fails.
///
/// On a small model (whose band LU is too cheap for [`follow`] to share a speed's clusters among
/// the cores) the speeds are cut into one contiguous segment per core, each followed from a
/// fresh solve at its first speed, and the segments joined by MAC where they meet (the tracked
/// modes at a segment's last speed matched to the next segment's first, as a fresh solve's are
/// tracked); where that does not give every tracked mode a continuation, or a segment's first
/// solve fails, the sweep is followed again from the start in one piece.
fn followed(sys: &System, speeds: &[f64], n_modes: usize, opt: ModalOptions, sweep: &Sweep, warnings: Vec<String>) -> crate::Result<Campbell> {
    let task = crate::progress::Task::start("campbell", speeds.len());
    let cores = crate::solver::cores();
    // (each segment long enough to follow)
    let segments = if sweep.parallel_within_a_speed() { 1 } else { cores.min(speeds.len() / SolverParams::DEFAULT.follow_from_speeds).max(1) };
    if segments > 1 {
        let parts: Vec<&[f64]> = speeds.chunks(speeds.len().div_ceil(segments)).collect();
        let parts = par_map_with(&parts, segments, |part| follow_segment(sys, part, n_modes, opt, sweep, &task));
        // (a segment that failed — a fresh solve at its first speed, which the sweep in one
        // piece may follow instead — is answered by the sweep in one piece)
        if let Ok(parts) = parts.into_iter().collect::<crate::Result<Vec<Tracker>>>() {
            let mut parts = parts.into_iter();
            let mut whole = parts.next().expect("at least one segment");
            if parts.all(|part| whole.append(part)) {
                return Ok(whole.finish(speeds, warnings));
            }
        }
    }
    Ok(follow_segment(sys, speeds, n_modes, opt, sweep, &task)?.finish(speeds, warnings))
}

/// The tracked modes of [`followed`] over consecutive `speeds`, from a fresh solve at the first.
fn follow_segment(sys: &System, speeds: &[f64], n_modes: usize, opt: ModalOptions, sweep: &Sweep, task: &crate::progress::Task) -> crate::Result<Tracker> {
    let mut t = Tracking { sys, opt, n_modes, tracker: None, scale: 0.0 };
    sweep.run(speeds, 0, |rpm| sys.sparse_at(rpm, opt.assembly), &mut t, || task.tick())?;
    Ok(t.tracker.expect("a segment is not empty"))
}

/// The Campbell diagram's side of a followed sweep ([`Follower`]): the tracked modes, and the
/// last fresh solve's scale (ζ's round-off allowance of the followed modes).
struct Tracking<'a> {
    sys: &'a System,
    opt: ModalOptions,
    n_modes: usize,
    tracker: Option<Tracker>,
    scale: f64,
}

impl Follower for Tracking<'_> {
    fn followed(&mut self, _k: usize, rpm: f64, next: &[Followed]) -> crate::Result<bool> {
        let Some(t) = self.tracker.as_mut() else { return Ok(false) };
        match modes::modes_of_followed(self.sys, rpm, self.opt, next, self.scale) {
            Some(found) => {
                t.push_followed(found);
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// The speed solved afresh and tracked by MAC; each tracked mode with a match is followed
    /// from there (none is, where one has no match).
    fn fresh(&mut self, _k: usize, rpm: f64, last: Option<&[Followed]>) -> crate::Result<Option<Vec<Followed>>> {
        let (r, vectors, s) = modes::analyze_with_vectors(self.sys, rpm, self.opt)?;
        self.scale = s;
        let picks: Vec<Option<usize>> = match self.tracker.as_mut() {
            None => {
                let t = Tracker::new(&r, self.n_modes);
                let picks = (0..t.n).map(Some).collect();
                self.tracker = Some(t);
                picks
            }
            Some(t) => t.push(&r),
        };
        let lambda = |m: &Mode| c64::new(m.eigenvalue[0], m.eigenvalue[1]);
        Ok(picks
            .iter()
            .enumerate()
            .map(|(a, p)| {
                let i = (*p)?;
                let (before, earlier) = last.map_or((None, None), |l| (Some((l[a].lambda, l[a].at)), l[a].before));
                Some(Followed { lambda: lambda(&r.modes[i]), at: rpm, before, earlier, vector: vectors.get(i)?.clone() })
            })
            .collect())
    }
}

/// Track modes through precomputed modal results (see module docs).
pub fn track(speeds: &[f64], results: &[ModalResult], n_modes: usize, warnings: Vec<String>) -> Campbell {
    let mut t = Tracker::new(&results[0], n_modes);
    for r in &results[1..] {
        t.push(r);
    }
    t.finish(speeds, warnings)
}

/// The tracking of the module docs, one speed at a time: it keeps only the tracked modes'
/// shapes at the last speed.
struct Tracker {
    tracked: Vec<TrackedMode>,
    /// the tracked modes at the first speed
    first: Vec<Mode>,
    prev: Vec<Mode>,
    n: usize,
    followed: usize,
}

fn push(t: &mut TrackedMode, m: &Mode, mac: f64) {
    t.frequency_cpm.push(m.frequency_cpm);
    t.frequency_hz.push(m.frequency_hz);
    t.damping_ratio.push(m.damping_ratio);
    t.log_dec.push(m.log_dec);
    t.stable.push(m.stable);
    t.whirl.push(m.whirl);
    t.mac.push(mac);
}

impl Tracker {
    /// Start with the `n_modes` lowest modes of the first speed.
    fn new(first: &ModalResult, n_modes: usize) -> Tracker {
        let n = n_modes.min(first.modes.len());
        let mut tracked: Vec<TrackedMode> = (0..n)
            .map(|k| TrackedMode {
                index: k + 1,
                frequency_cpm: Vec::new(),
                frequency_hz: Vec::new(),
                damping_ratio: Vec::new(),
                log_dec: Vec::new(),
                stable: Vec::new(),
                whirl: Vec::new(),
                mac: Vec::new(),
            })
            .collect();
        let prev: Vec<Mode> = first.modes.iter().take(n).cloned().collect();
        for (t, m) in tracked.iter_mut().zip(&prev) {
            push(t, m, 1.0);
        }
        Tracker { tracked, first: prev.clone(), prev, n, followed: 0 }
    }

    /// Follow the tracked modes to the next speed's result: the candidate each one continues
    /// (`None` when the candidates ran out and it keeps its last shape).
    fn push(&mut self, r: &ModalResult) -> Vec<Option<usize>> {
        let n = self.n;
        let cands = &r.modes[..r.modes.len().min(2 * n + 4)];
        let got = modes::match_by_mac(
            &self.prev.iter().map(|m| (&m.vector[..], m.frequency_hz)).collect::<Vec<_>>(),
            &cands.iter().map(|m| (&m.vector[..], m.frequency_hz)).collect::<Vec<_>>(),
            None,
        );
        for (a, g) in got.iter().enumerate() {
            // fewer candidates than tracked modes cannot happen while `2n + 4 ≥ n`, unless the
            // model loses modes (then the mode keeps its last shape and frequency)
            match *g {
                None => push(&mut self.tracked[a], &self.prev[a], 0.0),
                Some((b, s)) => {
                    push(&mut self.tracked[a], &cands[b], s);
                    self.prev[a] = cands[b].clone();
                }
            }
        }
        got.into_iter().map(|g| g.map(|(b, _)| b)).collect()
    }

    /// Continue with the tracking of the next speeds (`next`, started afresh at the speed after
    /// this one's last): each tracked mode by the one of `next`'s whose first shape has the
    /// largest MAC with its last ([`match_by_mac`]); false, and nothing changed, when they do
    /// not all have one.
    fn append(&mut self, next: Tracker) -> bool {
        let got = modes::match_by_mac(
            &self.prev.iter().map(|m| (&m.vector[..], m.frequency_hz)).collect::<Vec<_>>(),
            &next.first.iter().map(|m| (&m.vector[..], m.frequency_hz)).collect::<Vec<_>>(),
            None,
        );
        let Some(got) = got.into_iter().collect::<Option<Vec<(usize, f64)>>>() else { return false };
        let mut rest: Vec<Option<TrackedMode>> = next.tracked.into_iter().map(Some).collect();
        for (a, (b, s)) in got.into_iter().enumerate() {
            let Some(mut r) = rest[b].take() else { return false };
            r.mac[0] = s;
            let t = &mut self.tracked[a];
            t.frequency_cpm.append(&mut r.frequency_cpm);
            t.frequency_hz.append(&mut r.frequency_hz);
            t.damping_ratio.append(&mut r.damping_ratio);
            t.log_dec.append(&mut r.log_dec);
            t.stable.append(&mut r.stable);
            t.whirl.append(&mut r.whirl);
            t.mac.append(&mut r.mac);
            self.prev[a] = next.prev[b].clone();
        }
        self.followed += next.followed;
        true
    }

    /// The tracked modes at the next speed, in their order (followed: [`followed`]).
    fn push_followed(&mut self, modes: Vec<Mode>) {
        self.followed += 1;
        for ((t, prev), m) in self.tracked.iter_mut().zip(self.prev.iter_mut()).zip(modes) {
            push(t, &m, mac(&prev.vector, &m.vector));
            *prev = m;
        }
    }

    /// The Campbell diagram over `speeds` with its critical speeds.
    fn finish(self, speeds: &[f64], warnings: Vec<String>) -> Campbell {
        let tracked = self.tracked;
        let mut critical = Vec::new();
        for t in &tracked {
            for k in 1..speeds.len() {
                let ga = t.frequency_cpm[k - 1] - speeds[k - 1];
                let gb = t.frequency_cpm[k] - speeds[k];
                if ga == 0.0 || (ga > 0.0) != (gb > 0.0) && gb != 0.0 {
                    let f = if ga == gb { 0.0 } else { ga / (ga - gb) };
                    let at = speeds[k - 1] + f * (speeds[k] - speeds[k - 1]);
                    let near = if f < 0.5 { k - 1 } else { k };
                    critical.push(CriticalSpeed {
                        speed_rpm: at,
                        mode: t.index,
                        whirl: t.whirl[near],
                        damping_ratio: t.damping_ratio[k - 1] + f * (t.damping_ratio[k] - t.damping_ratio[k - 1]),
                    });
                }
            }
        }
        critical.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
        let critical_speeds_rpm = critical.iter().filter(|c| c.whirl == Whirl::Forward).map(|c| c.speed_rpm).collect();
        let first_unstable_rpm = (0..speeds.len()).find(|&k| tracked.iter().any(|t| !t.stable[k])).map(|k| speeds[k]);
        Campbell {
            speeds_rpm: speeds.to_vec(),
            modes: tracked,
            critical_speeds_rpm,
            critical_speeds: critical,
            first_unstable_rpm,
            warnings,
            followed_speeds: self.followed,
        }
    }
}
