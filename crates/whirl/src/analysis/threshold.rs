//! Threshold speed of instability (theory manual §5.2): the lowest speed in a range at which
//! some mode's damping ratio crosses zero.
//!
//! The instability measure `u(Ω) = max_k Re λ_k / |λ_k| = −min_k ζ_k` over every finite,
//! non-rigid eigenvalue (oscillatory or real) is continuous in speed, and the threshold is its
//! first zero crossing. The range is scanned on a grid (eigenvalues only), the first interval
//! where `u` passes [`modes::STABILITY_TOL`] is bracketed, and the crossing is found by the Illinois
//! (modified regula falsi) method to 10⁻³ rpm ([`crate::root::illinois`]). The bracket is the
//! verdict's, made with each root's round-off allowance ([`modes::zeta_tolerance`]); the root is
//! that of `max_k (−ζ_k) = 0` without it, whenever the bracket's ends hold without it too (the
//! allowance's own root otherwise, where the eigenvalues cannot tell more). The unstable mode —
//! frequency, whirl, shape, the slip of each interface — is then reported just above the
//! threshold. Taking the max over all modes at each speed gives the same first crossing as
//! following the least-stable mode by tracking, without the risk of a tracking swap.
//!
//! **Fast path** (theory manual §5.6). On a model of more than 80 coordinates without
//! whirl-dependent terms the scan follows only the [`TRACKED`] modes of smallest |λ| (mode
//! following, [`crate::solver::follow::Sweep`]), and the full spectrum is checked where a mode
//! outside that set could change the answer: the ends of the range, every
//! [`FULL_CHECK_EVERY`]-th scan speed, the bracket and just below the root. Any disagreement in
//! sign sends the search to the full spectrum at every speed. Above [`FULL_CHECK_LIMIT`]
//! coordinates no full checks are made, and the warnings say so.

use faer::c64;
use serde::Serialize;

use crate::analysis::modes::{self, ModalOptions, Mode, Orbit, mac};
use crate::analysis::sweep::{par_map, par_map_with};
use crate::assembly::System;
use crate::model::ConnectionKind;
use crate::solver::follow::{Followed, Follower, Sweep};

/// What to search and how.
#[derive(Clone, Copy, Debug)]
pub struct ThresholdSettings {
    /// speed range, rpm
    pub lo: f64,
    /// upper end of the range, rpm
    pub hi: f64,
    /// scan step before root finding, rpm
    pub step: f64,
    /// options of each modal solve
    pub modal: ModalOptions,
    /// the least-stable mode of a stable range is chosen among the modes below this frequency,
    /// Hz; `None`: ten times the top speed's running frequency (modes far above the running
    /// range, such as a stiff interface's, are not what a "least stable" report is for)
    pub max_frequency_hz: Option<f64>,
}

impl ThresholdSettings {
    /// Search `[lo, hi]` rpm with a 100 rpm scan.
    pub fn new(lo: f64, hi: f64) -> ThresholdSettings {
        ThresholdSettings { lo, hi, step: 100.0, modal: ModalOptions::default(), max_frequency_hz: None }
    }
}

/// The mode that goes unstable at the threshold, just above it.
#[derive(Clone, Debug, Serialize)]
pub struct UnstableMode {
    /// damped frequency, cpm
    pub frequency_cpm: f64,
    /// damped frequency, Hz
    pub frequency_hz: f64,
    /// whirl direction
    pub whirl: modes::Whirl,
    /// `dζ/dΩ` of the mode at the threshold, per 1000 rpm (negative: it loses damping as the
    /// speed rises)
    pub damping_slope_per_krpm: Option<f64>,
    /// the slip (relative rotation Δθ = θ_i − θ_j) of every interface in this mode: internal
    /// friction feeds a mode through the forward-whirling part of its slip (Jafri 2007,
    /// eq. 21), which can differ from the rotor's own orbit
    pub interface_slip: Vec<InterfaceSlip>,
    /// the energy every connection (bearing, support, interface, 4×4 connection) takes out of
    /// one cycle of this mode at the threshold, and how: what its damping dissipates and what
    /// its cross-coupling feeds
    pub connection_work: Vec<ConnectionWork>,
    /// the mode itself (eigenvalue, shape)
    pub mode: Mode,
}

/// The energy one connection takes out of a cycle of a mode.
#[derive(Clone, Debug, Serialize)]
pub struct ConnectionWork {
    /// the connection's name
    pub name: String,
    /// its kind: `bearing`, `support`, `connection` or `interface`
    pub kind: String,
    /// the energy it takes out of one cycle of the mode, J per (unit of the mode's
    /// normalisation, largest translation 1 m)²: `damped + circulatory`; negative: the
    /// connection feeds the whirl
    pub work_per_cycle: f64,
    /// the part its damping dissipates, `π |ν| d^H C_s d` (≥ 0 for a passive damper), with d the
    /// complex relative motion `q_i − q_j` of its two stations over (x, y, θx, θy), ν the mode's
    /// frequency and C_s the symmetric part of its damping there
    pub damped: f64,
    /// the part its circulatory (skew) stiffness K_a does, `π sgn(ν) Im(d^H K_a d)`: negative
    /// where the cross-coupling (a fluid film's, an interface's rotating friction) feeds the
    /// whirl; the symmetric stiffness does no work over a cycle
    pub circulatory: f64,
}

/// Result of a threshold search.
#[derive(Clone, Debug, Serialize)]
pub struct Threshold {
    /// threshold speed of instability, `None` (JSON null) when stable over the range
    pub threshold_rpm: Option<f64>,
    /// the unstable mode, when there is a threshold
    pub unstable_mode: Option<UnstableMode>,
    /// true when the model is already unstable at the start of the range
    pub unstable_at_start: bool,
    /// the range searched, rpm
    pub range_rpm: [f64; 2],
    /// the scan step, rpm
    pub scan_step_rpm: f64,
    /// least damping ratio at each scan speed (for the stability map)
    pub scan_speeds_rpm: Vec<f64>,
    /// the least damping ratio at each scan speed
    pub scan_min_damping_ratio: Vec<f64>,
    /// least-stable mode below the frequency limit at the end of the range, when no threshold
    /// was found
    pub least_stable_at_end: Option<Mode>,
    /// the frequency limit of that choice, Hz
    pub max_frequency_hz: f64,
    /// the model is conservative (undamped) at every scan speed: neutrally stable, no threshold
    pub neutral: bool,
    /// eigen-solves used
    pub evaluations: usize,
    /// held speed tables and similar notes
    pub warnings: Vec<String>,
}

/// The slip of one interface in a mode.
#[derive(Clone, Debug, Serialize)]
pub struct InterfaceSlip {
    /// the interface's name
    pub name: String,
    /// signed orbit ratio of Δθ: +1 circular forward … −1 circular backward
    pub whirl_ratio: f64,
    /// |forward component| / (|forward| + |backward|) of Δθ
    pub forward_fraction: f64,
    /// |Δθ| relative to the mode's normalisation (largest translation 1), rad per metre
    pub magnitude: f64,
    /// radius |θf| of the forward-whirling circle of Δθ, in the same normalisation
    pub forward_amplitude: f64,
    /// radius |θb| of the backward-whirling circle
    pub backward_amplitude: f64,
    /// energy the interface's moment removes per cycle of the mode at its frequency Ω and the
    /// spin ω, from the law's coefficients there ([`connection_work`] on Δθ): for a viscous
    /// moment damping C the dissertation's eq. 21, `E = 2π C [(Ω − ω)|θf|² + (Ω + ω)|θb|²]`, for
    /// a hysteretic C eq. 52, `E = 2π C [sgn(Ω − ω)|θf|² + sgn(Ω + ω)|θb|²]`, in J per (unit of the
    /// normalisation)²; negative: the interface feeds the whirl
    pub work_per_cycle: f64,
}

/// Slip of each interface in a mode at `rpm` (see [`UnstableMode::interface_slip`]).
pub fn interface_slip(model: &crate::Model, m: &Mode, rpm: f64) -> Vec<InterfaceSlip> {
    let th = |s: usize| -> ([f64; 2], [f64; 2]) {
        if s == 0 {
            return ([0.0; 2], [0.0; 2]);
        }
        let sh = &m.shape[s - 1];
        (sh.theta_x, sh.theta_y)
    };
    model
        .connections
        .iter()
        .filter(|c| c.kind == ConnectionKind::Interface)
        .map(|c| {
            let (xi, yi) = th(c.i);
            let (xj, yj) = th(c.j);
            let x = [xi[0] - xj[0], xi[1] - xj[1]];
            let y = [yi[0] - yj[0], yi[1] - yj[1]];
            let o = Orbit::of(x, y);
            let spin = crate::units::rpm_to_rad(rpm) * model.shafts[model.shaft_of_station(c.i)].spin_ratio;
            let whirl = m.eigenvalue[1];
            let co = c.coefficients(&crate::model::law::LinearContext { rpm, spin, whirl: Some(whirl), undamped: false, amplitude: None });
            let d = [c64::new(0.0, 0.0), c64::new(0.0, 0.0), c64::new(x[0], x[1]), c64::new(y[0], y[1])];
            let (damped, circulatory) = cycle_work(&co, &d, whirl);
            InterfaceSlip {
                name: c.name.clone(),
                whirl_ratio: o.ratio,
                forward_fraction: if o.forward + o.backward > 0.0 { o.forward / (o.forward + o.backward) } else { 0.0 },
                magnitude: (x[0] * x[0] + x[1] * x[1] + y[0] * y[0] + y[1] * y[1]).sqrt(),
                forward_amplitude: o.forward,
                backward_amplitude: o.backward,
                work_per_cycle: damped + circulatory,
            }
        })
        .collect()
}

/// The energy a connection with coefficients `co` takes out of one cycle of the relative motion
/// `Δ = Re(d e^{iνt})` at `ν = whirl`: `(π|ν| d^H C_s d, π sgn(ν) Im(d^H K_a d))`, what its
/// damping dissipates and what its circulatory stiffness does.
fn cycle_work(co: &crate::model::law::Coefficients, d: &[c64; 4], whirl: f64) -> (f64, f64) {
    let (mut damped, mut circulatory) = (0.0, 0.0);
    for a in 0..4 {
        for b in 0..4 {
            let dd = d[a].conj() * d[b];
            damped += 0.5 * (co.c[a][b] + co.c[b][a]) * dd.re;
            circulatory += 0.5 * (co.k[a][b] - co.k[b][a]) * dd.im;
        }
    }
    (std::f64::consts::PI * whirl.abs() * damped, std::f64::consts::PI * whirl.signum() * circulatory)
}

/// The energy each connection takes out of a cycle of mode `m` at `rpm` (see
/// [`ConnectionWork`]): over a cycle of `Δ = Re(d e^{iνt})` the force `KΔ + CΔ̇` does
/// `∮ (KΔ + CΔ̇)·dΔ = π (|ν| d^H C d + sgn(ν) Im(d^H K d))`.
pub fn connection_work(model: &crate::Model, m: &Mode, rpm: f64) -> Vec<ConnectionWork> {
    let motion = |s: usize| -> [c64; 4] {
        match s.checked_sub(1).and_then(|k| m.shape.get(k)) {
            None => [c64::new(0.0, 0.0); 4],
            Some(sh) => [sh.x, sh.y, sh.theta_x, sh.theta_y].map(|v| c64::new(v[0], v[1])),
        }
    };
    let whirl = m.eigenvalue[1];
    model
        .connections
        .iter()
        .map(|c| {
            let (qi, qj) = (motion(c.i), motion(c.j));
            let d: Vec<c64> = (0..4).map(|a| qi[a] - qj[a]).collect();
            let spin = crate::units::rpm_to_rad(rpm) * model.shafts[model.shaft_of_station(c.i)].spin_ratio;
            let co = c.coefficients(&crate::model::law::LinearContext { rpm, spin, whirl: Some(whirl), undamped: false, amplitude: None });
            let (damped, circulatory) = cycle_work(&co, &[d[0], d[1], d[2], d[3]], whirl);
            ConnectionWork { name: c.name.clone(), kind: c.kind.as_str().to_string(), work_per_cycle: damped + circulatory, damped, circulatory }
        })
        .collect()
}

/// `u(Ω)` of the module docs, and whether the model is neutral (conservative) there.
pub fn instability(sys: &System, rpm: f64, opt: ModalOptions) -> crate::Result<(f64, bool)> {
    Ok(margin_of(sys, rpm, opt, modes::eigenvalues(sys, rpm, opt)?, Against::Allowance(None)))
}

/// What a margin measures ζ against.
#[derive(Clone, Copy, Debug)]
enum Against {
    /// the round-off allowance ([`modes::zeta_tolerance`]) of the solve's own state-matrix norm,
    /// or of the given one: the stability verdict
    Allowance(Option<f64>),
    /// ζ = 0 exactly: the root, once the verdict has bracketed it
    Zero,
}

/// How many of the lowest modes the fast path follows (module docs).
pub const TRACKED: usize = 8;

/// The fast path's full-spectrum check interval, in scan speeds (module docs).
pub const FULL_CHECK_EVERY: usize = 20;

/// Above this many coordinates the fast path makes no full-spectrum checks (each would be a
/// dense solve of over 1200 states, seconds to minutes): the threshold is that of the
/// [`TRACKED`] lowest modes, and the result says so in its warnings.
pub const FULL_CHECK_LIMIT: usize = 600;

/// `u(Ω)` over the [`TRACKED`] lowest modes.
fn tracked_instability(sys: &System, rpm: f64, opt: ModalOptions, against: Against) -> crate::Result<(f64, bool)> {
    Ok(margin_of(sys, rpm, opt, modes::lowest_spectrum(sys, rpm, opt, TRACKED)?, against))
}

/// One speed of the fast path's scan: the tracked modes' margin and neutrality, and the full
/// spectrum's margin and eigenvalues where the scan made the full check itself.
struct Scanned {
    tracked: (f64, bool),
    full: Option<FullCheck>,
}

/// A full check: the full spectrum's margin `u(Ω)` and its eigenvalues.
type FullCheck = (f64, modes::Spectrum);

/// `u(Ω)` over the tracked modes at every scan speed (module docs): followed from one speed to
/// the next ([`crate::solver::follow`]) from a fresh solve of the [`TRACKED`] lowest modes, in
/// one segment of speeds per core (cut at full-check speeds where the scan is long enough).
/// With `check`, each segment makes the full checks at its full-check speeds (every
/// [`FULL_CHECK_EVERY`]-th and the last; none past the first speed the tracked modes are
/// unstable at, which the segments share) and keeps the followed set only while it is the
/// [`TRACKED`] roots of smallest |λ| of that full spectrum (a fresh solve otherwise), so that
/// the followed set stays the lowest modes. A fresh solve also wherever following fails.
///
/// A short scan ([`SolverParams::follow_from_speeds`](crate::solver::SolverParams::follow_from_speeds)), a model with rigid-body
/// modes, one where following does not pay ([`Sweep::new`]), and one large enough for the
/// sweep to share a speed's clusters among the cores ([`Sweep::parallel_within_a_speed`]) take a
/// fresh solve at every speed, in parallel over the speeds, and no full checks (on a large model
/// the fresh solves in parallel are the faster of the two: docs/benchmarks.md).
fn tracked_scan(sys: &System, speeds: &[f64], opt: ModalOptions, check: bool) -> crate::Result<Vec<Scanned>> {
    let sweep = match Sweep::new(sys.m.pattern()) {
        Some(sw) if speeds.len() >= crate::solver::SolverParams::DEFAULT.follow_from_speeds && sys.rigid_body_modes() == 0 && !sw.parallel_within_a_speed() => {
            sw
        }
        _ => {
            return par_map(speeds, |&r| tracked_instability(sys, r, opt, Against::Allowance(None)).map(|tracked| Scanned { tracked, full: None }))
                .into_iter()
                .collect();
        }
    };
    let segments = crate::solver::cores().min(speeds.len() / 4).max(1);
    let per = speeds.len().div_ceil(segments);
    // a segment's first speed is a fresh solve, a full-check speed's too when it is not followed:
    // cut at the full-check speed nearest an even share
    let per = match (per + FULL_CHECK_EVERY / 2) / FULL_CHECK_EVERY * FULL_CHECK_EVERY {
        0 => per,
        p => p,
    };
    // (each segment with the index of its first speed in the scan); the progress is counted in
    // speeds, as the fresh scan's is
    let parts: Vec<(usize, &[f64])> = speeds.chunks(per).enumerate().map(|(k, part)| (k * per, part)).collect();
    let task = crate::progress::Task::start("sweep", speeds.len());
    let unstable_from = std::sync::atomic::AtomicUsize::new(usize::MAX);
    let last = speeds.len() - 1;
    let parts = par_map_with(&parts, parts.len(), |&(first, part)| -> crate::Result<Vec<Scanned>> {
        let mut m = ScanMargins { sys, opt, check, last, unstable_from: &unstable_from, full: None, at_check: false, out: Vec::with_capacity(part.len()) };
        sweep.run(part, first, |rpm| sys.sparse_at(rpm, opt.assembly), &mut m, || task.tick())?;
        Ok(m.out)
    });
    let mut out = Vec::with_capacity(speeds.len());
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// The threshold scan's side of a followed sweep ([`Follower`]) over one segment of the scan:
/// the full checks at the full-check speeds (every [`FULL_CHECK_EVERY`]-th and the last; none
/// past the first speed the tracked modes are unstable at, `unstable_from`, which the segments
/// share) when `check`, and the followed set kept only while it is the [`TRACKED`] roots of
/// smallest |λ| of that full spectrum.
struct ScanMargins<'a> {
    sys: &'a System,
    opt: ModalOptions,
    check: bool,
    /// the index of the scan's last speed
    last: usize,
    unstable_from: &'a std::sync::atomic::AtomicUsize,
    /// the full check at the current speed, if one is made there
    full: Option<modes::Spectrum>,
    /// the current speed is a full-check speed
    at_check: bool,
    out: Vec<Scanned>,
}

impl ScanMargins<'_> {
    /// Record the tracked modes' spectrum at the `k`-th speed with the full check made there.
    fn record(&mut self, k: usize, rpm: f64, sp: modes::Spectrum) {
        let tracked = margin_of(self.sys, rpm, self.opt, sp, Against::Allowance(None));
        if tracked.0 > 0.0 {
            self.unstable_from.fetch_min(k, std::sync::atomic::Ordering::Relaxed);
        }
        let full = self.full.take().map(|sp| (margin_of(self.sys, rpm, self.opt, sp.clone(), Against::Allowance(None)).0, sp));
        self.out.push(Scanned { tracked, full });
    }
}

impl Follower for ScanMargins<'_> {
    fn prepare(&mut self, k: usize, rpm: f64) -> crate::Result<()> {
        let known = self.unstable_from.load(std::sync::atomic::Ordering::Relaxed);
        self.at_check = k % FULL_CHECK_EVERY == 0;
        self.full = match self.check && k <= known && (self.at_check || (k == self.last && known == usize::MAX)) {
            true => Some(modes::eigenvalues(self.sys, rpm, self.opt)?),
            false => None,
        };
        Ok(())
    }

    /// At a full-check speed past the known crossing, where no check is made, the set is solved
    /// afresh, so that it is the lowest roots there too.
    fn must_solve(&self, _k: usize) -> bool {
        self.at_check && self.full.is_none()
    }

    /// A followed set that is no longer the lowest roots of the full spectrum is solved afresh.
    fn followed(&mut self, k: usize, rpm: f64, next: &[Followed]) -> crate::Result<bool> {
        if self.full.as_ref().is_some_and(|sp| !is_lowest(next, sp)) {
            return Ok(false);
        }
        let roots = next.iter().map(|f| (f.lambda.re, f.lambda.im)).collect();
        let scale = next.iter().map(|f| f.lambda.norm()).fold(0.0, f64::max);
        let neutral = self.sys.conservative_at(rpm, self.opt.assembly);
        self.record(k, rpm, modes::Spectrum { roots, scale, neutral });
        Ok(true)
    }

    /// The [`TRACKED`] roots of smallest |λ| from a fresh solve, followed from here (the solve's
    /// spare roots are not).
    fn fresh(&mut self, k: usize, rpm: f64, _last: Option<&[Followed]>) -> crate::Result<Option<Vec<Followed>>> {
        let (sp, mut pairs) = modes::lowest_with_vectors(self.sys, rpm, self.opt, TRACKED)?;
        pairs.sort_by(|a, b| a.0.norm().total_cmp(&b.0.norm()));
        pairs.truncate(TRACKED);
        self.record(k, rpm, sp);
        Ok(Some(pairs.into_iter().map(|(lambda, vector)| Followed { lambda, at: rpm, before: None, earlier: None, vector }).collect()))
    }
}

/// Whether the followed eigenvalues are the roots of smallest |λ| of the full spectrum `sp`,
/// one for one (each within 1e-6 |λ| of its own root).
fn is_lowest(set: &[Followed], sp: &modes::Spectrum) -> bool {
    let mut roots: Vec<faer::c64> = sp.roots.iter().map(|&(s, w)| faer::c64::new(s, w)).collect();
    if roots.len() < set.len() {
        return false;
    }
    roots.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let mut used = vec![false; set.len()];
    roots[..set.len()].iter().all(|r| {
        let hit = set.iter().enumerate().position(|(j, f)| !used[j] && (f.lambda - r).norm() <= 1e-6 * r.norm());
        hit.map(|j| used[j] = true).is_some()
    })
}

/// The margin of `sp` at `rpm` against `against`, and whether the model is neutral there; the
/// roots of stuck friction joints ([`modes::stuck_spins`]) left out.
fn margin_of(sys: &System, rpm: f64, opt: ModalOptions, mut sp: modes::Spectrum, against: Against) -> (f64, bool) {
    let stuck = modes::stuck_spins(sys, rpm, opt);
    sp.roots.retain(|&(_, w)| !modes::is_stuck(w, &stuck));
    match against {
        Against::Allowance(scale) => {
            if let Some(s) = scale {
                sp.scale = s;
            }
            (sp.margin(), sp.neutral)
        }
        Against::Zero => (sp.margin_from_zero(), sp.neutral),
    }
}

/// The threshold at one relative tilt amplitude of the friction interfaces.
#[derive(Clone, Debug, Serialize)]
pub struct AmplitudeThreshold {
    /// the amplitude of the circular relative whirl the friction laws are linearized at, rad
    pub tilt_amplitude: f64,
    /// the threshold speed at that amplitude, `None` (null) when stable over the range
    pub threshold_rpm: Option<f64>,
    /// the unstable mode's frequency at the threshold, Hz
    pub frequency_hz: Option<f64>,
}

/// Threshold speed versus amplitude: the threshold of [`threshold`] with each amplitude-dependent
/// (friction) law replaced by its describing function at each relative tilt amplitude
/// (theory manual §4.5). A friction joint that grows more destabilising as it slips more shows
/// a threshold falling with the amplitude; the lowest speed of the curve at the amplitude a
/// disturbance (an unbalance response, a shock) reaches is where the rotor can be kicked into
/// whirl.
pub fn versus_amplitude(sys: &System, set: &ThresholdSettings, amplitudes: &[f64]) -> crate::Result<Vec<AmplitudeThreshold>> {
    if !sys.model().connections.iter().any(|c| c.law.amplitude_dependent()) {
        return Err(crate::Error::invalid(
            "amplitude",
            format!("{} amplitudes", amplitudes.len()),
            "a model with an amplitude-dependent (friction) interface; this one's threshold does not depend on an amplitude",
        ));
    }
    amplitudes
        .iter()
        .map(|&a| {
            if !(a > 0.0 && a.is_finite()) {
                return Err(crate::Error::invalid("amplitude", crate::error::num(a), "a positive relative tilt amplitude, rad"));
            }
            let mut s = *set;
            s.modal.assembly.amplitude = Some(a);
            let t = threshold(sys, &s)?;
            Ok(AmplitudeThreshold { tilt_amplitude: a, threshold_rpm: t.threshold_rpm, frequency_hz: t.unstable_mode.as_ref().map(|u| u.mode.frequency_hz) })
        })
        .collect()
}

/// The search on the full spectrum at every speed: the reference the fast path is tested
/// against, and its fallback.
pub fn threshold_full_spectrum(sys: &System, set: &ThresholdSettings) -> crate::Result<Threshold> {
    search(sys, set, false)
}

/// Find the threshold (module docs).
pub fn threshold(sys: &System, set: &ThresholdSettings) -> crate::Result<Threshold> {
    search(sys, set, modes::sparse_path(sys))
}

/// The search of the module docs, in its phases: the scan grid, the scan (with the fast path's
/// full-spectrum checks), then either the least-stable mode of a stable range or the root and
/// the unstable mode.
fn search(sys: &System, set: &ThresholdSettings, fast: bool) -> crate::Result<Threshold> {
    let speeds = scan_grid(set)?;
    let fmax = set.max_frequency_hz.unwrap_or(10.0 * set.hi / 60.0);
    if !(fmax > 0.0 && fmax.is_finite()) {
        return Err(crate::Error::InvalidArgument {
            name: "max_frequency_hz".into(),
            value: crate::error::num(fmax),
            expected: "a positive frequency in Hz".into(),
        });
    }
    let mut warnings = sys.model().check_range(set.lo, set.hi)?;
    let mut scan = scan(sys, &speeds, set.modal, fast)?;
    if !scan.checked {
        warnings.push(format!(
            "the model has {} coordinates: the threshold is that of the {TRACKED} lowest modes (the sparse solver), without the full-spectrum \
             checks made up to {FULL_CHECK_LIMIT} coordinates",
            sys.n
        ));
    }
    let mut out = Threshold {
        threshold_rpm: None,
        unstable_mode: None,
        unstable_at_start: false,
        range_rpm: [set.lo, set.hi],
        scan_step_rpm: set.step,
        scan_speeds_rpm: speeds.clone(),
        scan_min_damping_ratio: scan.margins.iter().map(|x| -x.0).collect(),
        least_stable_at_end: None,
        max_frequency_hz: fmax,
        neutral: scan.margins.iter().all(|x| x.1),
        evaluations: 0,
        warnings,
    };
    let Some(kb) = scan.margins.iter().position(|x| x.0 > 0.0) else {
        out.least_stable_at_end = least_stable_at_end(sys, set, &scan, fmax)?;
        out.evaluations = scan.evaluations + 1;
        return Ok(out);
    };
    out.unstable_at_start = kb == 0;
    let Some(root) = refine_root(sys, set, &mut scan, kb)? else { return threshold_full_spectrum(sys, set) };
    // on the fast path, no mode of the full spectrum may be unstable just below the root
    if scan.fast && scan.checked && root > set.lo {
        scan.evaluations += 1;
        if instability(sys, (root - (1e-4 * set.step).max(1e-3)).max(set.lo), set.modal)?.0 > 0.0 {
            return threshold_full_spectrum(sys, set);
        }
    }
    out.unstable_mode = unstable_mode(sys, set, &scan, root)?;
    out.threshold_rpm = Some(root);
    out.evaluations = scan.evaluations + 2;
    Ok(out)
}

/// The scan speeds of a checked range and step: `lo`, `lo + step`, … and `hi`.
pub(crate) fn scan_grid(set: &ThresholdSettings) -> crate::Result<Vec<f64>> {
    let (lo, hi, step) = (set.lo, set.hi, set.step);
    if !(hi > lo && lo >= 0.0 && hi.is_finite()) {
        return Err(crate::Error::InvalidArgument {
            name: "range".into(),
            value: format!("{}:{}", crate::error::num(lo), crate::error::num(hi)),
            expected: "need 0 ≤ START < STOP, both finite (rpm)".into(),
        });
    }
    if !(step > 0.0 && step.is_finite()) || (hi - lo) / step > 100_000.0 {
        return Err(crate::Error::InvalidArgument {
            name: "step".into(),
            value: crate::error::num(step),
            expected: format!("need a positive, finite scan step with at most 100000 steps over {lo}..{hi} rpm"),
        });
    }
    let n = ((hi - lo) / step).ceil() as usize;
    Ok((0..=n).map(|k| (lo + k as f64 * step).min(hi)).collect())
}

/// The margins over the scan grid and what the fast path's checks established.
struct Scan {
    speeds: Vec<f64>,
    /// `u(Ω)` and neutrality at each scan speed
    margins: Vec<(f64, bool)>,
    /// the margins are the tracked modes' (the fast path, its checks agreeing with it)
    fast: bool,
    /// the fast path made its full-spectrum checks (always true off the fast path)
    checked: bool,
    /// the state-matrix norm of the last full check, for the bracket's round-off allowance
    bracket_scale: Option<f64>,
    /// the full spectrum at the end of the range, when the checks made there agreed
    end_spectrum: Option<modes::Spectrum>,
    /// eigen-solves so far
    evaluations: usize,
}

/// The scan: on the fast path the tracked modes at every speed, then the full-spectrum checks
/// at the ends, every [`FULL_CHECK_EVERY`]-th speed and the bracket (those the scan made itself
/// are not made again); the first disagreement in sign sends the scan to the full spectrum.
fn scan(sys: &System, speeds: &[f64], opt: ModalOptions, fast: bool) -> crate::Result<Scan> {
    let full_scan = || -> crate::Result<Vec<(f64, bool)>> { par_map(speeds, |&r| instability(sys, r, opt)).into_iter().collect() };
    let checked = !fast || sys.n <= FULL_CHECK_LIMIT;
    let mut out = Scan { speeds: speeds.to_vec(), margins: Vec::new(), fast, checked, bracket_scale: None, end_spectrum: None, evaluations: speeds.len() };
    if !fast {
        out.margins = full_scan()?;
        return Ok(out);
    }
    let (margins, mut made): (Vec<(f64, bool)>, Vec<Option<FullCheck>>) =
        tracked_scan(sys, speeds, opt, checked)?.into_iter().map(|s| (s.tracked, s.full)).unzip();
    out.margins = margins;
    if !checked {
        return Ok(out);
    }
    let kb = out.margins.iter().position(|x| x.0 > 0.0);
    let last = kb.unwrap_or(speeds.len() - 1);
    let ends = match kb {
        Some(kb) => vec![kb, kb.saturating_sub(1)],
        None => vec![last],
    };
    let mut at: Vec<usize> = (0..=last).step_by(FULL_CHECK_EVERY).chain(ends).collect();
    at.sort_unstable();
    at.dedup();
    made.resize(speeds.len(), None);
    let missing: Vec<usize> = at.iter().copied().filter(|&i| made[i].is_none()).collect();
    let computed = par_map(&missing, |&i| -> crate::Result<FullCheck> {
        let sp = modes::eigenvalues(sys, speeds[i], opt)?;
        Ok((margin_of(sys, speeds[i], opt, sp.clone(), Against::Allowance(None)).0, sp))
    });
    for (&i, c) in missing.iter().zip(computed) {
        made[i] = Some(c?);
    }
    out.evaluations += at.len();
    let full: Vec<&FullCheck> = at.iter().filter_map(|&i| made[i].as_ref()).collect();
    if at.iter().zip(&full).any(|(&i, f)| (f.0 > 0.0) != (out.margins[i].0 > 0.0)) {
        out.fast = false;
        out.margins = full_scan()?;
        out.evaluations += speeds.len();
    } else {
        out.bracket_scale = full.last().map(|f| f.1.scale);
        // (a neutral model's modes are all ζ = 0: the full solve reports them in order)
        if at.last() == Some(&(speeds.len() - 1)) {
            out.end_spectrum = full.last().map(|f| f.1.clone()).filter(|sp| !sp.neutral);
        }
    }
    Ok(out)
}

/// The least-stable mode below `fmax` at the end of a stable range. On the checked fast path
/// the full check at the end has every eigenvalue: the least-stable vibration mode below fmax
/// among them gets its shape by inverse iteration (a dense solve with every vector otherwise).
fn least_stable_at_end(sys: &System, set: &ThresholdSettings, scan: &Scan, fmax: f64) -> crate::Result<Option<Mode>> {
    let (hi, opt) = (set.hi, set.modal);
    let vibrates = |&&(s, w): &&(f64, f64)| w / (2.0 * std::f64::consts::PI) <= fmax && modes::is_vibration(s, w);
    if let Some(sp) = &scan.end_spectrum
        && let Some(&root) = sp.roots.iter().filter(vibrates).min_by(|a, b| modes::damping_ratio(a.0, a.1).total_cmp(&modes::damping_ratio(b.0, b.1)))
        && let Some(m) = modes::mode_of_eigenvalue(sys, hi, opt, root, sp.scale)?
    {
        return Ok(Some(m));
    }
    let report_opt = if scan.checked { opt } else { ModalOptions { lowest: Some(TRACKED), ..opt } };
    let r = modes::analyze(sys, hi, report_opt)?;
    Ok(r.modes.iter().filter(|m| m.frequency_hz <= fmax).min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio)).cloned())
}

/// The threshold inside the scan's first unstable interval, ending at scan index `kb` (module
/// docs: the verdict's bracket, then the root of ζ = 0 beyond the allowance); `None` when the
/// fast path's bracket does not hold on the full solve's allowance, so that the search is to be
/// made on the full spectrum.
fn refine_root(sys: &System, set: &ThresholdSettings, scan: &mut Scan, kb: usize) -> crate::Result<Option<f64>> {
    if kb == 0 {
        return Ok(Some(set.lo));
    }
    let (a, b) = (scan.speeds[kb - 1], scan.speeds[kb]);
    let (fa, fb) = (scan.margins[kb - 1].0, scan.margins[kb].0);
    if fa >= 0.0 {
        return Ok(Some(a));
    }
    let (fast, opt, bracket_scale) = (scan.fast, set.modal, scan.bracket_scale);
    let spectrum = |x: f64| if fast { modes::lowest_spectrum(sys, x, opt, TRACKED) } else { modes::eigenvalues(sys, x, opt) };
    let margin = |x: f64, against: Against| spectrum(x).map(|sp| margin_of(sys, x, opt, sp, against).0);
    // at each end of the bracket, one solve gives the margin with the allowance (of the full
    // solve's scale on the checked fast path) and the one without it
    let ends = |x: f64| -> crate::Result<(f64, f64)> {
        let sp = spectrum(x)?;
        Ok((margin_of(sys, x, opt, sp.clone(), Against::Allowance(bracket_scale)).0, margin_of(sys, x, opt, sp, Against::Zero).0))
    };
    let ((ra, za), (rb, zb)) = (ends(a)?, ends(b)?);
    scan.evaluations += 2;
    // on the checked fast path the bracket must hold on the full solve's allowance (unchecked,
    // and off the fast path, the scan's values already are the margins the search uses)
    let (fa, fb) = if fast && bracket_scale.is_some() {
        if !(ra < 0.0 && rb > 0.0) {
            return Ok(None);
        }
        (ra, rb)
    } else {
        (fa, fb)
    };
    // the verdict's bracket holds beyond the allowance; the root is that of ζ = 0 when the
    // bracket holds without it too (it does unless the lower end is within the allowance of
    // ζ = 0, where the allowance's own root is the best the eigenvalues can tell)
    let against = if za < 0.0 && zb > 0.0 { Against::Zero } else { Against::Allowance(bracket_scale) };
    let (fa, fb) = if let Against::Zero = against { (za, zb) } else { (fa, fb) };
    let ((a, b), n) = crate::root::illinois(|x| margin(x, against), (a, fa), (b, fb), |a, b| (b - a).abs() < 1e-3, 200)?;
    scan.evaluations += n;
    Ok(Some(0.5 * (a + b)))
}

/// The unstable mode just above the threshold `root`, with its damping slope from the same mode
/// just below (by MAC). On the fast path the root is a zero of the tracked modes' margin (and
/// the full check just below it saw no other mode unstable): the unstable mode is one of them,
/// from their solve.
fn unstable_mode(sys: &System, set: &ThresholdSettings, scan: &Scan, root: f64) -> crate::Result<Option<UnstableMode>> {
    let opt = set.modal;
    // a hysteretic law switches its sign where the forward slip does (the whirl at the spin),
    // and a forward mode near it locks onto the spin within a narrow band of speeds (its damped
    // frequency moves with the switch): the mode is read clear of that band, 0.1 % above
    let h = if sys.whirl_dependent() { (1e-4 * set.step).max(1e-3).max(1e-3 * root) } else { (1e-4 * set.step).max(1e-3) };
    let (up, down) = ((root + h).min(set.hi), (root - h).max(set.lo));
    let report_opt = if scan.fast || !scan.checked { ModalOptions { lowest: Some(TRACKED), ..opt } } else { opt };
    let above = modes::analyze(sys, up, report_opt)?;
    let below = modes::analyze(sys, down, report_opt)?;
    let stuck = modes::stuck_spins(sys, up, opt);
    let Some(m) = above.modes.iter().filter(|m| !modes::is_stuck(m.eigenvalue[1], &stuck)).min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio)) else {
        return Ok(None);
    };
    let mb = below.modes.iter().max_by(|a, b| mac(&a.vector, &m.vector).total_cmp(&mac(&b.vector, &m.vector)));
    Ok(Some(UnstableMode {
        frequency_cpm: m.frequency_cpm,
        frequency_hz: m.frequency_hz,
        whirl: m.whirl,
        damping_slope_per_krpm: mb.map(|mb| (m.damping_ratio - mb.damping_ratio) / (up - down) * 1000.0),
        interface_slip: interface_slip(sys.model(), m, up),
        connection_work: connection_work(sys.model(), m, up),
        mode: m.clone(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;

    fn followed(l: &[(f64, f64)]) -> Vec<Followed> {
        l.iter().map(|&(s, w)| Followed { lambda: c64::new(s, w), at: 0.0, before: None, earlier: None, vector: Vec::new() }).collect()
    }

    /// A followed set is "the lowest" only when it is the roots of smallest |λ| one for one: a
    /// root that came below the set, a duplicate match, or a set larger than the spectrum fail.
    #[test]
    fn is_lowest_matches_the_smallest_roots_one_for_one() {
        let sp = modes::Spectrum { roots: vec![(-1.0, 300.0), (-0.5, 100.0), (-2.0, 200.0), (-3.0, 400.0)], scale: 1.0, neutral: false };
        assert!(is_lowest(&followed(&[(-2.0, 200.0), (-0.5, 100.0 * (1.0 + 1e-9))]), &sp));
        // the 300 rad/s root is not among the two smallest
        assert!(!is_lowest(&followed(&[(-0.5, 100.0), (-1.0, 300.0)]), &sp));
        // one root cannot stand for two followed modes
        assert!(!is_lowest(&followed(&[(-0.5, 100.0), (-0.5, 100.0)]), &sp));
        // off by more than 1e-6 |λ|
        assert!(!is_lowest(&followed(&[(-0.5, 100.001), (-2.0, 200.0)]), &sp));
        assert!(!is_lowest(&followed(&[(-0.5, 100.0); 5]), &sp));
    }
}
