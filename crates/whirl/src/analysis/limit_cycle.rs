//! Limit cycles of a rotor with an amplitude-dependent friction interface (Coulomb or
//! stick–slip), by the describing function (theory manual §4.5).
//!
//! The interface's law is replaced by its equivalent linear coefficients for a circular relative
//! whirl of amplitude a ([`crate::model::law::CoulombInterface`],
//! [`crate::model::law::StickSlipInterface`]), each mode iterated on its own whirl frequency, and
//! the instability margin `g(a)` of [`crate::analysis::modes::Spectrum::margin`] is found as a
//! function of a: a steady whirl is an amplitude where it crosses zero. The one reported is the
//! stable limit cycle — the largest a at which g passes from positive (growing below it) to
//! negative (decaying above it), the amplitude the whirl settles at. The scan runs over
//! `a_range` logarithmically and the crossing is refined by the Illinois method in ln a.
//!
//! Below the limit cycle, g may cross zero once more, from negative to positive: the
//! **threshold amplitude** of a subcritical (hard) instability — the stuck stick–slip joint is
//! stable, and only a disturbance that slips the interface by more than this amplitude grows to
//! the limit cycle (an unstable limit cycle). It is reported with the stable one; `None` means
//! the whirl grows from any small disturbance.
//!
//! A root that whirls with the interface's spin (within 1e-4) is a stuck joint turning with the
//! shaft, which friction neither feeds nor damps; it is left out of the margin.
//!
//! Assumptions: one amplitude-dependent interface; the whirl at it circular (the describing
//! function of an elliptical orbit differs); one mode dominating the motion.

use serde::Serialize;

use crate::analysis::modes::{self, ModalOptions};
use crate::analysis::sweep::par_map;
use crate::assembly::{AssemblyOptions, System};

/// What to search.
#[derive(Clone, Copy, Debug)]
pub struct LimitCycleSettings {
    /// the speed, rpm
    pub rpm: f64,
    /// relative tilt amplitudes searched, rad
    pub a_range: (f64, f64),
    /// scan points over the range (logarithmic)
    pub points: usize,
}

impl LimitCycleSettings {
    /// Amplitudes 1e-9 … 0.1 rad, 8 points a decade.
    pub fn new(rpm: f64) -> LimitCycleSettings {
        LimitCycleSettings { rpm, a_range: (1e-9, 0.1), points: 65 }
    }
}

/// One interface's amplitude in the limit cycle.
#[derive(Clone, Debug, Serialize)]
pub struct InterfaceAmplitude {
    /// the interface's name
    pub id: String,
    /// amplitude of the relative tilt across it, rad
    pub tilt_amplitude: f64,
}

/// The steady whirl.
#[derive(Clone, Debug, Serialize)]
pub struct Cycle {
    /// its frequency, Hz
    pub frequency_hz: f64,
    /// its whirl direction
    pub whirl: modes::Whirl,
    /// the interfaces' amplitudes
    pub interfaces: Vec<InterfaceAmplitude>,
    /// the relative tilt (rad) above which a disturbance grows to this whirl, when the motion
    /// decays at smaller amplitudes (a subcritical instability); `None` (null): it grows from
    /// any small disturbance
    pub threshold_amplitude: Option<f64>,
}

/// Result of a limit-cycle search.
#[derive(Clone, Debug, Serialize)]
pub struct LimitCycle {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// the stable limit cycle, `None` (null) when the motion decays at every amplitude
    pub limit_cycle: Option<Cycle>,
    /// the scan: amplitude (rad) and the instability margin g(a) (> 0: grows)
    pub scan: Vec<[f64; 2]>,
    /// why there is no limit cycle, or other notes
    pub notes: Vec<String>,
}

/// Find the limit cycle (module docs).
pub fn limit_cycle(sys: &System, set: &LimitCycleSettings) -> crate::Result<LimitCycle> {
    Ok(limit_cycle_and_mode(sys, set)?.0)
}

/// [`limit_cycle`] with the mode that whirls in the limit cycle (its frequency, direction and
/// shape; `None` without a limit cycle).
pub fn limit_cycle_and_mode(sys: &System, set: &LimitCycleSettings) -> crate::Result<(LimitCycle, Option<modes::Mode>)> {
    let model = sys.model();
    let nl: Vec<usize> = (0..model.connections.len()).filter(|&i| model.connections[i].law.amplitude_dependent()).collect();
    let [ci] = nl[..] else {
        return Err(crate::Error::NoResult {
            analysis: "limit-cycle",
            why: format!("the model has {} amplitude-dependent (friction) interfaces; the describing-function search handles exactly one", nl.len()),
        });
    };
    let (lo, hi) = set.a_range;
    if !(lo > 0.0 && hi > lo && hi.is_finite() && (3..=10_000).contains(&set.points)) {
        return Err(crate::Error::InvalidArgument {
            name: "amplitude range".into(),
            value: format!("{}..{}", crate::error::num(lo), crate::error::num(hi)),
            expected: "0 < low < high and 3 to 10000 points".into(),
        });
    }
    // a root whirling with the interface's own spin is a stuck joint ([`modes::stuck_spins`])
    let stuck = modes::stuck_spins(sys, set.rpm, options(1.0));
    let g = |a: f64| {
        modes::eigenvalues(sys, set.rpm, options(a)).map(|mut s| {
            s.roots.retain(|&(_, w)| !modes::is_stuck(w, &stuck));
            s.margin()
        })
    };
    let amps = amplitude_grid(lo, hi, set.points);
    let margins: Vec<f64> = par_map(&amps, |&a| g(a)).into_iter().collect::<crate::Result<_>>()?;
    let scan: Vec<[f64; 2]> = amps.iter().zip(&margins).map(|(a, m)| [*a, *m]).collect();
    let mut out = LimitCycle { speed_rpm: set.rpm, limit_cycle: None, scan, notes: Vec::new() };
    if margins[margins.len() - 1] > 0.0 {
        out.notes.push(format!("the motion still grows at the largest amplitude searched, {} rad: no limit cycle within the range", crate::error::num(hi)));
        return Ok((out, None));
    }
    let Some(k) = (1..margins.len()).rev().find(|&k| margins[k - 1] > 0.0 && margins[k] <= 0.0) else {
        out.notes.push("the motion decays at every amplitude searched: no limit cycle".into());
        return Ok((out, None));
    };
    // Illinois in ln a between the growing and the decaying amplitude
    let f = |la: f64| g(la.exp());
    let refine = |lo: usize, hi: usize| -> crate::Result<f64> {
        let ((x, y), _) = crate::root::illinois(f, (amps[lo].ln(), margins[lo]), (amps[hi].ln(), margins[hi]), |a, b| (a - b).abs() < 1e-10, 200)?;
        Ok((0.5 * (x + y)).exp())
    };
    let a_star = refine(k, k - 1)?;
    // the subcritical threshold: the largest crossing from decaying to growing below a*
    let threshold_amplitude = match (1..k).rev().find(|&j| margins[j - 1] <= 0.0 && margins[j] > 0.0) {
        Some(j) => Some(refine(j - 1, j)?),
        None => None,
    };
    let m = least_stable(sys, set.rpm, a_star, &stuck)?;
    out.limit_cycle = Some(Cycle {
        frequency_hz: m.frequency_hz,
        whirl: m.whirl,
        interfaces: vec![InterfaceAmplitude { id: model.connections[ci].name.clone(), tilt_amplitude: a_star }],
        threshold_amplitude,
    });
    Ok((out, Some(m)))
}

/// The mode that whirls at the interface amplitude `a` (rad): the least stable of the rotor
/// linearized at a, leaving out the roots of a stuck joint turning with its shaft (`stuck`, their
/// spins) — at the limit cycle's amplitude, the steady whirl itself (its frequency, direction and
/// shape).
fn least_stable(sys: &System, rpm: f64, a: f64, stuck: &[f64]) -> crate::Result<modes::Mode> {
    modes::analyze(sys, rpm, options(a))?
        .modes
        .into_iter()
        .filter(|m| !modes::is_stuck(m.eigenvalue[1], stuck))
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        .ok_or_else(|| crate::Error::NoResult { analysis: "limit-cycle", why: "no mode at the limit cycle".into() })
}

/// The modal options of the rotor linearized at the interface amplitude `a`: its six lowest modes.
fn options(a: f64) -> ModalOptions {
    ModalOptions { assembly: AssemblyOptions { amplitude: Some(a), ..Default::default() }, lowest: Some(6) }
}

/// `n` (≥ 2) relative tilt amplitudes spaced logarithmically from `lo` to `hi`, both ends
/// included: the scan of a friction law's amplitude-dependent analyses.
pub fn amplitude_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64)).collect()
}
