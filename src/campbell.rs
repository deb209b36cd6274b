//! Campbell diagram: damped modes across a speed range, **tracked by shape** (modal assurance
//! criterion between consecutive speeds), not re-sorted by frequency, and the damped critical
//! speeds where a tracked mode's frequency crosses the 1X line.
//!
//! Tracking: the `n_modes` lowest modes at the first speed are followed. At each next speed
//! every candidate mode (the lowest `2 n_modes + 4`) is compared with each tracked mode's shape
//! at the previous speed; pairs are assigned greedily by decreasing MAC, ties broken by
//! closeness in frequency. Critical speeds are the 1X crossings, located by linear
//! interpolation of `f(Ω) − Ω` between the two bracketing speeds.

use serde::Serialize;

use crate::assembly::System;
use crate::modes::{self, mac, ModalOptions, ModalResult, Mode, Whirl};

#[derive(Clone, Debug, Serialize)]
pub struct TrackedMode {
    /// 1-based index in the order of the first speed
    pub index: usize,
    pub frequency_cpm: Vec<f64>,
    pub frequency_hz: Vec<f64>,
    pub damping_ratio: Vec<f64>,
    pub log_dec: Vec<f64>,
    pub whirl: Vec<Whirl>,
    /// MAC with the previous speed's shape (1 at the first speed)
    pub mac: Vec<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct CriticalSpeed {
    pub speed_rpm: f64,
    /// tracked mode index
    pub mode: usize,
    pub whirl: Whirl,
    pub damping_ratio: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct Campbell {
    pub speeds_rpm: Vec<f64>,
    pub modes: Vec<TrackedMode>,
    /// damped critical speeds of forward-whirling modes
    pub critical_speeds_rpm: Vec<f64>,
    /// every 1X crossing, forward or backward
    pub critical_speeds: Vec<CriticalSpeed>,
    /// lowest speed where any tracked mode has ζ < 0 on this grid (see `threshold` for the exact value)
    pub first_unstable_rpm: Option<f64>,
    pub warnings: Vec<String>,
}

/// `f` over `items` on all cores, in order: one contiguous chunk per core (each call is an
/// eigen-solve of similar cost). The one parallel loop of the speed sweeps.
pub fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).min(items.len().max(1));
    let chunk = items.len().div_ceil(threads.max(1)).max(1);
    let f = &f;
    std::thread::scope(|s| {
        let handles: Vec<_> = items.chunks(chunk).map(|part| s.spawn(move || part.iter().map(f).collect::<Vec<R>>())).collect();
        handles.into_iter().flat_map(|h| h.join().expect("a sweep worker thread panicked")).collect()
    })
}

/// Modal results at every speed, computed on all cores (the order is preserved).
pub fn sweep(sys: &System, speeds: &[f64], opt: ModalOptions) -> crate::Result<Vec<ModalResult>> {
    par_map(speeds, |&rpm| modes::analyze(sys, rpm, opt)).into_iter().collect()
}

/// Build the Campbell diagram over `speeds` (rpm, increasing) following `n_modes` modes.
pub fn campbell(sys: &System, speeds: &[f64], n_modes: usize, opt: ModalOptions) -> crate::Result<Campbell> {
    if speeds.is_empty() {
        return Err(crate::Error::Model("the speed list is empty".into()));
    }
    if speeds.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(crate::Error::Model("speeds must be strictly increasing".into()));
    }
    let lo = speeds[0];
    let hi = speeds[speeds.len() - 1];
    let warnings = sys.model().check_range(lo, hi)?;
    // tracking needs the lowest 2n + 4 modes as candidates, no more
    let opt = ModalOptions { lowest: Some(opt.lowest.unwrap_or(2 * n_modes + 4).max(2 * n_modes + 4)), ..opt };
    let results = sweep(sys, speeds, opt)?;
    Ok(track(speeds, &results, n_modes, warnings))
}

/// Track modes through precomputed modal results (see module docs).
pub fn track(speeds: &[f64], results: &[ModalResult], n_modes: usize, warnings: Vec<String>) -> Campbell {
    let n = n_modes.min(results[0].modes.len());
    let mut tracked: Vec<TrackedMode> = (0..n)
        .map(|k| TrackedMode {
            index: k + 1,
            frequency_cpm: Vec::new(),
            frequency_hz: Vec::new(),
            damping_ratio: Vec::new(),
            log_dec: Vec::new(),
            whirl: Vec::new(),
            mac: Vec::new(),
        })
        .collect();
    let mut prev: Vec<&Mode> = results[0].modes.iter().take(n).collect();
    let push = |t: &mut TrackedMode, m: &Mode, mac: f64| {
        t.frequency_cpm.push(m.frequency_cpm);
        t.frequency_hz.push(m.frequency_hz);
        t.damping_ratio.push(m.damping_ratio);
        t.log_dec.push(m.log_dec);
        t.whirl.push(m.whirl);
        t.mac.push(mac);
    };
    for (t, m) in tracked.iter_mut().zip(&prev) {
        push(t, m, 1.0);
    }
    for r in &results[1..] {
        let cands: Vec<&Mode> = r.modes.iter().take(2 * n + 4).collect();
        let mut scores = Vec::new();
        for (a, p) in prev.iter().enumerate() {
            for (b, c) in cands.iter().enumerate() {
                let df = (p.frequency_hz - c.frequency_hz).abs() / p.frequency_hz.max(1e-12);
                scores.push((mac(&p.vector, &c.vector), df, a, b));
            }
        }
        scores.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.total_cmp(&y.1)));
        let mut got: Vec<Option<(usize, f64)>> = vec![None; prev.len()];
        let mut used = vec![false; cands.len()];
        for (s, _, a, b) in scores {
            if got[a].is_none() && !used[b] {
                got[a] = Some((b, s));
                used[b] = true;
            }
        }
        for (a, g) in got.iter().enumerate() {
            // fewer candidates than tracked modes cannot happen while `2n + 4 ≥ n`, unless the
            // model loses modes (then the mode keeps its last shape and frequency)
            let (b, s) = g.unwrap_or((usize::MAX, 0.0));
            if b == usize::MAX {
                let p = prev[a];
                push(&mut tracked[a], p, 0.0);
            } else {
                push(&mut tracked[a], cands[b], s);
                prev[a] = cands[b];
            }
        }
    }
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
    let first_unstable_rpm = (0..speeds.len()).find(|&k| tracked.iter().any(|t| t.damping_ratio[k] < -modes::STABILITY_TOL)).map(|k| speeds[k]);
    Campbell { speeds_rpm: speeds.to_vec(), modes: tracked, critical_speeds_rpm, critical_speeds: critical, first_unstable_rpm, warnings }
}

/// `START:STOP` → (START, STOP) in rpm, with 0 ≤ START < STOP.
pub fn parse_span(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("range '{s}' must be START:STOP in rpm with 0 ≤ START < STOP, e.g. 0:15000");
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if !(a >= 0.0 && b > a && b.is_finite()) {
        return Err(bad());
    }
    Ok((a, b))
}

/// `START:STOP:STEP` → speeds (STOP included when it falls on the grid within 1e-9).
pub fn parse_range(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || format!("speed range '{s}' must be START:STOP:STEP in rpm, e.g. 0:10000:100");
    if parts.len() != 3 {
        return Err(bad());
    }
    let v: Vec<f64> = parts.iter().map(|p| p.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    let (a, b, h) = (v[0], v[1], v[2]);
    if !(h > 0.0) || !(b > a) || a < 0.0 || !b.is_finite() {
        return Err(format!("speed range '{s}': need 0 ≤ START < STOP and STEP > 0"));
    }
    let n = ((b - a) / h + 1e-9).floor() as usize;
    if n > 100_000 {
        return Err(format!("speed range '{s}' has {n} speeds; at most 100000"));
    }
    let mut out: Vec<f64> = (0..=n).map(|k| a + k as f64 * h).collect();
    if (out[n] - b).abs() > 1e-9 * b.max(1.0) {
        out.push(b);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        assert_eq!(parse_range("0:1000:250").unwrap(), vec![0.0, 250.0, 500.0, 750.0, 1000.0]);
        assert_eq!(parse_range("0:1000:300").unwrap(), vec![0.0, 300.0, 600.0, 900.0, 1000.0]);
        assert!(parse_range("0:1000").is_err());
        assert!(parse_range("10:0:1").is_err());
        assert!(parse_range("0:10:-1").is_err());
        assert_eq!(parse_span("0:15000").unwrap(), (0.0, 15000.0));
        assert!(parse_span("15000:0").is_err());
        assert!(parse_span("0-15000").is_err());
    }
}
