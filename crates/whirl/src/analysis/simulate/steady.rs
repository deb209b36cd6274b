//! The steady whirl of a run (theory manual §4.7): over the last quarter of the samples the
//! relative tilt across each interface is measured, cycle by cycle between the zero crossings of
//! the first interface's θx; when every cycle's largest and smallest radius are the same (within
//! 2 % of the largest: a circle of constant radius, or an ellipse that swings alike every cycle,
//! not a beat of two frequencies) and it has not decayed, it is the limit cycle, its amplitude
//! the RMS radius over whole cycles (`√((A² + B²)/2)` for an ellipse of semi-axes A and B, a
//! circle's radius), with the frequency of its zero crossings and the
//! work the friction moment does on the rotor per cycle, `W = ∮ −f · dΔ` (J; positive: it feeds
//! the whirl; Jafri 2007, eq. 21), from the trapezoidal work integral of the run.

use super::{Simulation, SteadyInterface, SteadyWhirl};

/// The steady whirl of the module docs, from the last quarter of the samples; a steady whirl at
/// the running speed `spin_hz` (within 1 %) is forced or locked-in (an unbalance response, or a
/// stuck joint's residual bend turning with the shaft), not a self-excited limit cycle.
pub(super) fn steady_whirl(sim: &Simulation, spin_hz: f64, notes: &mut Vec<String>) -> Option<SteadyWhirl> {
    let (_, first) = sim.interface_tilt.first()?;
    let n = first.len();
    let from = 3 * n / 4;
    let radius = |x: &[f64; 2]| x[0].hypot(x[1]);
    for (name, tr) in &sim.interface_tilt {
        let hi = tr[from..].iter().map(radius).fold(0.0f64, f64::max);
        let start = tr.iter().take(n / 20 + 1).map(radius).fold(0.0, f64::max);
        if hi <= 1e-3 * start || hi == 0.0 {
            notes.push(format!("interface '{name}': the relative tilt decayed to {} rad", crate::error::num(hi)));
            return None;
        }
    }
    // the cycles: from each zero crossing of θx to the next but one, over the window
    let tr = &sim.interface_tilt[0].1;
    let at_crossing: Vec<usize> = (from + 1..n).filter(|&k| (tr[k - 1][0] < 0.0) != (tr[k][0] < 0.0)).collect();
    let crossings: Vec<f64> = at_crossing
        .iter()
        .map(|&k| {
            let (a, b) = (tr[k - 1][0], tr[k][0]);
            sim.time[k - 1] + (sim.time[k] - sim.time[k - 1]) * a / (a - b)
        })
        .collect();
    if crossings.len() < 3 {
        notes.push("too few cycles in the last quarter to measure a frequency; simulate longer".into());
        return None;
    }
    let last = crossings.len() - 1 - (crossings.len() - 1) % 2;
    let mut amplitudes = Vec::new();
    for (name, tr) in &sim.interface_tilt {
        let cycles: Vec<(f64, f64)> = (0..last)
            .step_by(2)
            .map(|c| tr[at_crossing[c]..at_crossing[c + 2]].iter().map(radius).fold((f64::INFINITY, 0.0f64), |a, r| (a.0.min(r), a.1.max(r))))
            .collect();
        let spread = |f: fn(&(f64, f64)) -> f64| {
            let (lo, hi) = cycles.iter().map(f).fold((f64::INFINITY, 0.0f64), |a, x| (a.0.min(x), a.1.max(x)));
            (lo, hi)
        };
        let ((lo_min, lo_max), (hi_min, hi_max)) = (spread(|c| c.0), spread(|c| c.1));
        if lo_max - lo_min > 0.02 * hi_max || hi_max - hi_min > 0.02 * hi_max {
            notes.push(format!(
                "interface '{name}': the relative tilt's radius swings differently from cycle to cycle over the last quarter (its largest from {} to {} rad, its smallest from {} to {}): not (yet) a steady whirl",
                crate::error::num(hi_min),
                crate::error::num(hi_max),
                crate::error::num(lo_min),
                crate::error::num(lo_max)
            ));
            return None;
        }
        let whole = &tr[at_crossing[0]..at_crossing[last]];
        let rms = (whole.iter().map(|x| x[0] * x[0] + x[1] * x[1]).sum::<f64>() / whole.len() as f64).sqrt();
        amplitudes.push((name.clone(), rms));
    }
    let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    if (1.0 / period - spin_hz).abs() < 0.01 * spin_hz {
        notes.push(format!(
            "the relative tilt settled into a synchronous whirl at the running speed ({:.3} Hz, amplitude {} rad): forced or a stuck joint turning with the shaft, not a self-excited limit cycle",
            1.0 / period,
            crate::error::num(amplitudes[0].1)
        ));
        return None;
    }
    // the friction work over whole cycles between the first and last crossing of the same sign
    let cycles = last as f64 / 2.0;
    let at = |series: &[f64], time: f64| {
        let k = sim.time.partition_point(|&x| x < time).clamp(1, sim.time.len() - 1);
        let s = (time - sim.time[k - 1]) / (sim.time[k] - sim.time[k - 1]);
        series[k - 1] + s * (series[k] - series[k - 1])
    };
    let interfaces = amplitudes
        .into_iter()
        .map(|(id, tilt_amplitude)| {
            let work_per_cycle =
                sim.friction_work.iter().find(|(name, _)| *name == id).map(|(_, w)| (at(w, crossings[last]) - at(w, crossings[0])) / cycles).unwrap_or(0.0);
            SteadyInterface { id, tilt_amplitude, work_per_cycle }
        })
        .collect();
    Some(SteadyWhirl { frequency_hz: 1.0 / period, interfaces })
}
