//! The steady whirl of a run (theory manual §4.7): over the last quarter of the samples the
//! relative tilt across each interface is measured; when its envelope is steady (the largest
//! and the smallest radius of the quarter's two halves within 1 % of the largest: a circle of
//! constant radius, or an ellipse whose radius swings alike every cycle) and has not decayed,
//! it is the limit cycle, its amplitude the RMS radius (`√((A² + B²)/2)` for an ellipse of
//! semi-axes A and B, a circle's radius), with the frequency of its zero crossings and the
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
    let mut amplitudes = Vec::new();
    for (name, tr) in &sim.interface_tilt {
        let amp: Vec<f64> = tr[from..].iter().map(|x| x[0].hypot(x[1])).collect();
        let range = |a: &[f64]| a.iter().fold((f64::INFINITY, 0.0f64), |a, &x| (a.0.min(x), a.1.max(x)));
        let (halves, hi) = ([range(&amp[..amp.len() / 2]), range(&amp[amp.len() / 2..])], range(&amp).1);
        let start = tr.iter().take(n / 20 + 1).map(|x| x[0].hypot(x[1])).fold(0.0, f64::max);
        if hi <= 1e-3 * start || hi == 0.0 {
            notes.push(format!("interface '{name}': the relative tilt decayed to {} rad", crate::error::num(hi)));
            return None;
        }
        let [(lo1, hi1), (lo2, hi2)] = halves;
        if (hi1 - hi2).abs() > 0.01 * hi || (lo1 - lo2).abs() > 0.01 * hi {
            notes.push(format!(
                "interface '{name}': the relative tilt's envelope moves over the last quarter (from {} … {} to {} … {} rad): not (yet) a steady whirl",
                crate::error::num(lo1),
                crate::error::num(hi1),
                crate::error::num(lo2),
                crate::error::num(hi2)
            ));
            return None;
        }
        let rms = (amp.iter().map(|r| r * r).sum::<f64>() / amp.len() as f64).sqrt();
        amplitudes.push((name.clone(), rms));
    }
    // frequency from the zero crossings of θx over the window
    let tr = &sim.interface_tilt[0].1;
    let crossings: Vec<f64> = (from + 1..n)
        .filter(|&k| (tr[k - 1][0] < 0.0) != (tr[k][0] < 0.0))
        .map(|k| {
            let (a, b) = (tr[k - 1][0], tr[k][0]);
            sim.time[k - 1] + (sim.time[k] - sim.time[k - 1]) * a / (a - b)
        })
        .collect();
    if crossings.len() < 3 {
        notes.push("too few cycles in the last quarter to measure a frequency; simulate longer".into());
        return None;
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
    let last = crossings.len() - 1 - (crossings.len() - 1) % 2;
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
