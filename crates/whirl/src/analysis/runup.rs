//! A measured run-up or coast-down read as the seed reads its waterfalls (Jafri 2007, Figs.
//! 13–19; theory manual §7): the running speed from a once-per-revolution keyphasor, every
//! probe's synchronous (1X) amplitude and phase versus speed (the Bode plot), the waterfall of
//! spectra with the sub-synchronous component tracked through it, and the speeds at which a
//! sub-synchronous whirl starts and stops — the measured threshold speed.
//!
//! **Speed.** A keyphasor event is where the keyphasor signal crosses the level halfway between
//! its extremes going away from its baseline (its median): rising for pulses above the
//! baseline, falling for notches below it, at the time interpolated linearly between the two
//! samples. The shaft angle is θ = 2πk at the k-th event; between events it is the cubic Hermite
//! interpolant whose slopes are those of the parabola through each event and its neighbours, so
//! that a constant angular acceleration is followed exactly, and the speed is its derivative.
//! Only the samples from the first event to the last are read. A revolution more than 1.8 times
//! as long or short as the one before it means a missed or doubled event and is refused.
//!
//! **1X.** Over each `revolutions` consecutive revolutions, the least-squares fit
//! `x ≈ c + A cos(θ − φ)` to the samples gives the 1X amplitude A (zero to peak, in the probe's
//! unit) and the phase lag φ, the angle the shaft turns from the keyphasor event to the probe's
//! positive peak, 0–360° (the convention of Bently & Hatch, *Fundamentals of Rotating Machinery
//! Diagnostics*, 2002). Where the waterfall has a sub-synchronous component (below) at the
//! window's time, `B cos(ω_s t − ψ)` at its frequency is fitted beside it, so that a whirl
//! larger than the 1X response does not leak into it over a window of a few revolutions. Each
//! point stands at its window's mean time and speed.
//!
//! **Sub-synchronous whirl.** The waterfall is the Hann-windowed amplitude spectra of `lines`
//! overlapping segments ([`spectrum::segments`]) an eighth of the record long (rounded down to a
//! power of two of samples) or as long as a given frequency resolution needs. In each, the sub-synchronous band runs from
//! three bins and 5 % of the mean running speed up to `max_ratio` times the segment's lowest
//! running speed, and at least three bins below it (the 1X line and its window's main lobe
//! kept out). The band's largest bin is a sub-synchronous component when it is a peak (not the
//! band's edge), stands [`PEAK_OVER_FLOOR`] times above the band's median (its noise floor) and
//! reaches `min_amplitude`. The probe on which it stands highest over its floor gives its
//! frequency (refined as [`spectrum::Spectrum::peak`] does); every probe reports its amplitude
//! there. With exactly two probes — 90° apart, the second ahead of the first in the direction
//! of rotation — the full spectrum of `a + i b` ([`spectrum::full_spectrum`]) splits it into
//! forward and backward circular whirls: its direction. A sub-synchronous whirl is two or more
//! consecutive lines with a component; it starts at the first line's mean speed and stops at
//! the last one's, each known to within half a segment, and its growth rate
//! (the slope of its log amplitude in time) tells a whirl growing past a threshold from a
//! transient dying away after a critical.

// `!(x > 0.0)` is how whirl refuses NaN along with the out-of-range values, on purpose
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::f64::consts::TAU;

use serde::Serialize;

use super::spectrum::{self, WaterfallLine};

/// How many times above the band's median amplitude a peak must stand to be a component.
pub const PEAK_OVER_FLOOR: f64 = 10.0;

/// How a run-up is read (module docs).
#[derive(Clone, Debug)]
pub struct RunUpSettings {
    /// revolutions per 1X point
    pub revolutions: usize,
    /// waterfall lines
    pub lines: usize,
    /// the spectra's frequency resolution, Hz (`None`: segments an eighth of the record long)
    pub resolution_hz: Option<f64>,
    /// the sub-synchronous band's top as a fraction of the running speed
    pub max_ratio: f64,
    /// the smallest amplitude a sub-synchronous component may have, in the probes' unit
    pub min_amplitude: f64,
}

impl Default for RunUpSettings {
    fn default() -> Self {
        RunUpSettings { revolutions: 4, lines: 60, resolution_hz: None, max_ratio: 0.95, min_amplitude: 0.0 }
    }
}

/// Which way a whirl turns against the shaft.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// with the rotation
    Forward,
    /// against it
    Backward,
}

/// The 1X response of every probe versus speed (the Bode plot).
#[derive(Clone, Debug, Serialize)]
pub struct Synchronous {
    /// revolutions each point is fitted over
    pub revolutions_per_point: usize,
    /// the points' mean times, s
    pub time_s: Vec<f64>,
    /// their mean running speeds, rpm
    pub speed_rpm: Vec<f64>,
    /// per probe, the 1X amplitude (zero to peak) at each point, in the probe's unit
    pub amplitude: Vec<Vec<f64>>,
    /// per probe, the phase lag from the keyphasor event to the positive peak, degrees 0–360
    pub phase_lag_deg: Vec<Vec<f64>>,
}

/// The sub-synchronous component of every waterfall line.
#[derive(Clone, Debug, Serialize)]
pub struct Subsynchronous {
    /// the segments' frequency resolution, Hz
    pub resolution_hz: f64,
    /// the segments' length, s
    pub segment_s: f64,
    /// the lines' mid times, s
    pub time_s: Vec<f64>,
    /// their mean running speeds, rpm
    pub speed_rpm: Vec<f64>,
    /// the component's frequency, Hz (`None`: no component in the line)
    pub frequency_hz: Vec<Option<f64>>,
    /// its frequency over the running speed
    pub ratio: Vec<Option<f64>>,
    /// per probe, its amplitude (zero to peak) in the line, in the probe's unit
    pub amplitude: Vec<Vec<Option<f64>>>,
    /// per probe, the band's noise floor (its median amplitude)
    pub floor: Vec<Vec<f64>>,
    /// with two probes, the radius of its forward circular whirl
    pub forward: Vec<Option<f64>>,
    /// with two probes, the radius of its backward circular whirl
    pub backward: Vec<Option<f64>>,
}

impl Subsynchronous {
    /// The component's frequency at time `t` (s, the record's time): interpolated between the
    /// two lines about `t` when both have one, else that of the nearer one whose segment covers
    /// `t`, else `None`.
    pub fn frequency_at(&self, t: f64) -> Option<f64> {
        let n = self.time_s.len();
        let k = self.time_s.partition_point(|&s| s <= t);
        let (before, after) = (k.checked_sub(1), (k < n).then_some(k));
        match (before.and_then(|i| self.frequency_hz[i].map(|f| (i, f))), after.and_then(|i| self.frequency_hz[i].map(|f| (i, f)))) {
            (Some((i, f0)), Some((j, f1))) => Some(f0 + (f1 - f0) * (t - self.time_s[i]) / (self.time_s[j] - self.time_s[i])),
            (Some((i, f)), None) | (None, Some((i, f))) if (t - self.time_s[i]).abs() <= 0.5 * self.segment_s => Some(f),
            _ => None,
        }
    }
}

/// An interval of sub-synchronous whirl (module docs).
#[derive(Clone, Debug, Serialize)]
pub struct SubsynchronousWhirl {
    /// where it starts (its first line): time, s, and mean running speed, rpm
    pub start_s: f64,
    /// the running speed there, rpm — a measured threshold speed when the whirl grows out of a
    /// run-up
    pub start_rpm: f64,
    /// where it stops (its last line), s
    pub stop_s: f64,
    /// the running speed there, rpm
    pub stop_rpm: f64,
    /// it is already there in the record's first line (its start is not seen)
    pub from_record_start: bool,
    /// it is still there in the last line (its stop is not seen)
    pub to_record_end: bool,
    /// the lines it spans
    pub lines: usize,
    /// its mean frequency, Hz
    pub frequency_hz: f64,
    /// its lowest and highest frequency, Hz
    pub frequency_range_hz: [f64; 2],
    /// its largest amplitude on any probe, in the probes' unit
    pub peak_amplitude: f64,
    /// how fast it grows, 1/s: the slope of the logarithm of its largest amplitude over the
    /// probes against time, by least squares over its lines (negative: a transient dying away,
    /// as after a critical; positive: a whirl growing, as past a threshold)
    pub growth_per_s: f64,
    /// with two probes, the direction of most of its lines
    pub direction: Option<Direction>,
}

/// A run-up or coast-down read (module docs).
#[derive(Clone, Debug, Serialize)]
pub struct RunUp {
    /// the keyphasor signal's name
    pub keyphasor: String,
    /// the probes' names
    pub probes: Vec<String>,
    /// the sampling interval, s
    pub sample_interval: f64,
    /// the keyphasor events found
    pub events: usize,
    /// the running speed at the first and at the last event, rpm
    pub speed_range_rpm: [f64; 2],
    /// the 1X response
    pub synchronous: Synchronous,
    /// the tracked sub-synchronous component
    pub subsynchronous: Subsynchronous,
    /// the intervals of sub-synchronous whirl, in time order
    pub whirl: Vec<SubsynchronousWhirl>,
    /// per probe, the waterfall (for plots)
    #[serde(skip)]
    pub waterfall: Vec<Vec<WaterfallLine>>,
}

/// The keyphasor events (module docs) of `signal`, sampled every `dt` s from `t0`, in s.
pub fn keyphasor_events(signal: &[f64], t0: f64, dt: f64) -> Result<Vec<f64>, String> {
    let (lo, hi) = signal.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if !(hi > lo) {
        return Err("the keyphasor signal is constant; it must pulse once per revolution".into());
    }
    let mid = 0.5 * (lo + hi);
    let mut sorted = signal.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rising = sorted[sorted.len() / 2] < mid;
    let events: Vec<f64> = (1..signal.len())
        .filter(|&i| if rising { signal[i - 1] < mid && signal[i] >= mid } else { signal[i - 1] > mid && signal[i] <= mid })
        .map(|i| t0 + dt * ((i - 1) as f64 + (mid - signal[i - 1]) / (signal[i] - signal[i - 1])))
        .collect();
    if events.len() < 4 {
        return Err(format!("the keyphasor signal has {} events (once-per-revolution pulses); at least 4 are needed", events.len()));
    }
    for k in 2..events.len() {
        let (before, this) = (events[k - 1] - events[k - 2], events[k] - events[k - 1]);
        if this > 1.8 * before || before > 1.8 * this {
            return Err(format!(
                "the keyphasor's revolution from {:.6} to {:.6} s lasts {:.4e} s against {:.4e} s for the one before: an event is missing or doubled",
                events[k - 1],
                events[k],
                this,
                before
            ));
        }
    }
    Ok(events)
}

/// The shaft angle between keyphasor events (module docs): θ = 2πk at event k, a cubic Hermite
/// interpolant between them.
struct ShaftAngle {
    events: Vec<f64>,
    /// dθ/dt at each event, rad/s
    slope: Vec<f64>,
}

impl ShaftAngle {
    fn new(events: Vec<f64>) -> ShaftAngle {
        let n = events.len();
        let h = |k: usize| events[k + 1] - events[k];
        // the derivative of the parabola through three events at each, θ steps of 2π
        let mid = |h0: f64, h1: f64| TAU * (h0 * h0 + h1 * h1) / (h0 * h1 * (h0 + h1));
        let end = |h0: f64, h1: f64| TAU * ((h0 + h1) / (h0 * h1) - 2.0 * h0 / (h1 * (h0 + h1)));
        let slope = (0..n)
            .map(|k| match k {
                0 => end(h(0), h(1)),
                k if k == n - 1 => end(h(n - 2), h(n - 3)),
                k => mid(h(k - 1), h(k)),
            })
            .collect();
        ShaftAngle { events, slope }
    }

    /// (θ, dθ/dt) at `t`, between the first and the last event.
    fn at(&self, t: f64) -> (f64, f64) {
        let k = self.events.partition_point(|&e| e <= t).clamp(1, self.events.len() - 1) - 1;
        let h = self.events[k + 1] - self.events[k];
        let s = (t - self.events[k]) / h;
        let (th0, th1, m0, m1) = (TAU * k as f64, TAU * (k + 1) as f64, self.slope[k] * h, self.slope[k + 1] * h);
        let (s2, s3) = (s * s, s * s * s);
        let theta = (2.0 * s3 - 3.0 * s2 + 1.0) * th0 + (s3 - 2.0 * s2 + s) * m0 + (3.0 * s2 - 2.0 * s3) * th1 + (s3 - s2) * m1;
        let rate = ((6.0 * s2 - 6.0 * s) * th0 + (3.0 * s2 - 4.0 * s + 1.0) * m0 + (6.0 * s - 6.0 * s2) * th1 + (3.0 * s2 - 2.0 * s) * m1) / h;
        (theta, rate)
    }
}

/// `x ≈ c + A cos(θ − φ)` by least squares over the samples, with a sub-synchronous
/// `B cos(ω_s t − ψ)` fitted beside it where `sub` gives ω_s (rad/s) and the sample times:
/// (A, φ in degrees 0–360).
fn synchronous_fit(x: &[f64], theta: &[f64], sub: Option<(f64, &[f64])>) -> Option<(f64, f64)> {
    use faer::linalg::solvers::Solve;
    let n = if sub.is_some() { 5 } else { 3 };
    let mut a = faer::Mat::<f64>::zeros(n, n);
    let mut b = faer::Mat::<f64>::zeros(n, 1);
    for (i, (v, th)) in x.iter().zip(theta).enumerate() {
        let mut row = [1.0, th.cos(), th.sin(), 0.0, 0.0];
        if let Some((w, t)) = sub {
            (row[4], row[3]) = (w * t[i]).sin_cos();
        }
        for r in 0..n {
            b[(r, 0)] += row[r] * v;
            for c in 0..n {
                a[(r, c)] += row[r] * row[c];
            }
        }
    }
    let coef = a.llt(faer::Side::Lower).ok()?.solve(&b);
    let (p, q) = (coef[(1, 0)], coef[(2, 0)]);
    // A cos(θ − φ) = A cos φ cos θ + A sin φ sin θ
    Some((p.hypot(q), q.atan2(p).to_degrees().rem_euclid(360.0)))
}

/// Read a run-up (module docs): `keyphasor` and `probes` are the signals' names and samples,
/// every `dt` s from `t0`.
pub fn runup(keyphasor: (&str, &[f64]), probes: &[(&str, &[f64])], t0: f64, dt: f64, set: &RunUpSettings) -> Result<RunUp, String> {
    if probes.is_empty() {
        return Err("no probe is given; name the probe signals to read".into());
    }
    if set.revolutions == 0
        || set.lines < 2
        || !(set.max_ratio > 0.0 && set.max_ratio < 1.0)
        || !(set.min_amplitude >= 0.0)
        || set.resolution_hz.is_some_and(|r| !(r > 0.0 && r.is_finite()))
    {
        return Err("revolutions per point must be ≥ 1, lines ≥ 2, the band's top ratio in (0, 1), the resolution > 0 Hz and the smallest amplitude ≥ 0".into());
    }
    if let Some((name, x)) = probes.iter().find(|p| p.1.len() != keyphasor.1.len()) {
        return Err(format!("probe \"{name}\" has {} samples and the keyphasor {}; give every signal one sample per time", x.len(), keyphasor.1.len()));
    }
    let events = keyphasor_events(keyphasor.1, t0, dt)?;
    let angle = ShaftAngle::new(events);
    let ev = &angle.events;
    // the samples from the first event to the last
    let i0 = ((ev[0] - t0) / dt).ceil() as usize;
    let i1 = (((ev[ev.len() - 1] - t0) / dt).floor() as usize).min(keyphasor.1.len() - 1);
    let time: Vec<f64> = (i0..=i1).map(|i| t0 + i as f64 * dt).collect();
    let (theta, rate): (Vec<f64>, Vec<f64>) = time.iter().map(|&t| angle.at(t)).unzip();
    let fastest = rate.iter().fold(0.0f64, |a, &b| a.max(b));
    if TAU / fastest < 4.0 * dt {
        return Err(format!(
            "at {:.0} rpm a revolution has {:.1} samples; reading the 1X response needs at least 4 (sample faster)",
            crate::units::rad_to_rpm(fastest),
            TAU / fastest / dt
        ));
    }
    let rpm: Vec<f64> = rate.iter().map(|&w| crate::units::rad_to_rpm(w)).collect();
    let signals: Vec<&[f64]> = probes.iter().map(|p| &p.1[i0..=i1]).collect();
    let (subsynchronous, waterfall) = subsynchronous(&time, &rpm, &signals, dt, set)?;
    let synchronous = synchronous(&angle, &time, &theta, &rpm, &signals, set.revolutions, &subsynchronous);
    let whirl = intervals(&subsynchronous);
    Ok(RunUp {
        keyphasor: keyphasor.0.to_string(),
        probes: probes.iter().map(|p| p.0.to_string()).collect(),
        sample_interval: dt,
        events: ev.len(),
        speed_range_rpm: [crate::units::rad_to_rpm(angle.slope[0]), crate::units::rad_to_rpm(angle.slope[ev.len() - 1])],
        synchronous,
        subsynchronous,
        whirl,
        waterfall,
    })
}

/// The 1X points (module docs) over windows of `revs` revolutions.
fn synchronous(angle: &ShaftAngle, time: &[f64], theta: &[f64], rpm: &[f64], signals: &[&[f64]], revs: usize, sub: &Subsynchronous) -> Synchronous {
    let mut out = Synchronous {
        revolutions_per_point: revs,
        time_s: Vec::new(),
        speed_rpm: Vec::new(),
        amplitude: vec![Vec::new(); signals.len()],
        phase_lag_deg: vec![Vec::new(); signals.len()],
    };
    let ev = &angle.events;
    let mut k = 0;
    while k + revs < ev.len() {
        let (a, b) = (time.partition_point(|&t| t < ev[k]), time.partition_point(|&t| t < ev[k + revs]));
        k += revs;
        // at least two samples per unknown of the fit (five with the sub-synchronous term)
        if b - a < (4 * revs).max(10) {
            continue;
        }
        let at = 0.5 * (time[a] + time[b - 1]);
        let whirl = sub.frequency_at(at).map(|f| (TAU * f, &time[a..b]));
        let fits: Option<Vec<(f64, f64)>> = signals.iter().map(|x| synchronous_fit(&x[a..b], &theta[a..b], whirl)).collect();
        let Some(fits) = fits else { continue };
        out.time_s.push(time[a..b].iter().sum::<f64>() / (b - a) as f64);
        out.speed_rpm.push(rpm[a..b].iter().sum::<f64>() / (b - a) as f64);
        for (p, (amp, lag)) in fits.into_iter().enumerate() {
            out.amplitude[p].push(amp);
            out.phase_lag_deg[p].push(lag);
        }
    }
    out
}

/// The waterfall of every probe and its tracked sub-synchronous component (module docs).
fn subsynchronous(time: &[f64], rpm: &[f64], signals: &[&[f64]], dt: f64, set: &RunUpSettings) -> Result<(Subsynchronous, Vec<Vec<WaterfallLine>>), String> {
    let n = rpm.len();
    let length = match set.resolution_hz {
        Some(r) => {
            let need = 1.0 / (r * dt);
            if need > n as f64 {
                return Err(format!(
                    "a resolution of {r} Hz needs segments of {need:.0} samples; the record has {n} between its first and last keyphasor events, so the finest is {:.4} Hz",
                    1.0 / (n as f64 * dt)
                ));
            }
            need.ceil() as usize
        }
        // the power of two at or below an eighth of the record
        None => spectrum::pow2_floor((n / 8).max(1)),
    };
    let length = Some(length.max(64));
    let Some((seg, starts)) = spectrum::segments(n, set.lines, length).filter(|(_, s)| s.len() >= 2) else {
        return Err(format!("{n} samples between the first and the last keyphasor event are too few for a waterfall"));
    };
    // every probe's waterfall, its lines the segments from `starts`
    let waterfall: Vec<Vec<WaterfallLine>> = signals.iter().map(|x| spectrum::waterfall(x, rpm, dt, set.lines, length)).collect();
    let df = 1.0 / (seg as f64 * dt);
    let np = signals.len();
    let mut out = Subsynchronous {
        resolution_hz: df,
        segment_s: seg as f64 * dt,
        time_s: Vec::new(),
        speed_rpm: Vec::new(),
        frequency_hz: Vec::new(),
        ratio: Vec::new(),
        amplitude: vec![Vec::new(); np],
        floor: vec![Vec::new(); np],
        forward: Vec::new(),
        backward: Vec::new(),
    };
    for (line, s) in starts.into_iter().enumerate() {
        let mean = waterfall[0][line].speed_rpm;
        let slowest = rpm[s..s + seg].iter().fold(f64::INFINITY, |a, &b| a.min(b)) / 60.0;
        let spectra: Vec<&spectrum::Spectrum> = waterfall.iter().map(|w| &w[line].spectrum).collect();
        let (lo, hi) = ((3.0 * df).max(0.05 * mean / 60.0), (set.max_ratio * slowest).min(slowest - 3.0 * df));
        // per probe: the band's floor and its peak (frequency, amplitude, bin) when it is one
        let mut best: Option<(f64, f64, usize)> = None;
        let mut best_score = 0.0;
        for (p, sp) in spectra.iter().enumerate() {
            let band: Vec<usize> = (0..sp.amplitude.len()).filter(|&k| sp.frequency_hz[k] >= lo && sp.frequency_hz[k] <= hi).collect();
            let floor = if band.len() >= 3 {
                let mut a: Vec<f64> = band.iter().map(|&k| sp.amplitude[k]).collect();
                a.sort_by(f64::total_cmp);
                a[a.len() / 2]
            } else {
                0.0
            };
            out.floor[p].push(floor);
            if band.len() < 3 {
                continue;
            }
            if let Some((f, a, k)) = sp.peak_in(lo, hi)
                && k != band[0]
                && k != band[band.len() - 1]
                && a >= PEAK_OVER_FLOOR * floor
                && a >= set.min_amplitude
                && a > 0.0
            {
                let score = if floor > 0.0 { a / floor } else { f64::INFINITY };
                if best.is_none() || score > best_score {
                    best = Some((f, a, k));
                    best_score = score;
                }
            }
        }
        out.time_s.push(0.5 * (time[s] + time[s + seg - 1]));
        out.speed_rpm.push(mean);
        // every probe's amplitude at the component: its largest within a bin of it
        let near = |a: &[f64], k: usize| a[k.saturating_sub(1)..(k + 2).min(a.len())].iter().fold(0.0f64, |m, &v| m.max(v));
        out.frequency_hz.push(best.map(|b| b.0));
        out.ratio.push(best.map(|b| 60.0 * b.0 / mean));
        for (p, sp) in spectra.iter().enumerate() {
            out.amplitude[p].push(best.map(|b| near(&sp.amplitude, b.2)));
        }
        let split = match (best, signals) {
            (Some(b), [x, y]) => spectrum::full_spectrum(&x[s..s + seg], &y[s..s + seg], dt).map(|(f, r)| (near(&f, b.2), near(&r, b.2))),
            _ => None,
        };
        out.forward.push(split.map(|s| s.0));
        out.backward.push(split.map(|s| s.1));
    }
    Ok((out, waterfall))
}

/// The intervals of two or more consecutive lines with a component (module docs).
fn intervals(s: &Subsynchronous) -> Vec<SubsynchronousWhirl> {
    let n = s.frequency_hz.len();
    let mut out = Vec::new();
    let mut k = 0;
    while k < n {
        if s.frequency_hz[k].is_none() {
            k += 1;
            continue;
        }
        let first = k;
        while k < n && s.frequency_hz[k].is_some() {
            k += 1;
        }
        let last = k - 1;
        if last == first {
            continue;
        }
        let f: Vec<f64> = (first..=last).filter_map(|i| s.frequency_hz[i]).collect();
        let peak = s.amplitude.iter().flat_map(|a| a[first..=last].iter().flatten()).fold(0.0f64, |m, &v| m.max(v));
        let (tl, la): (Vec<f64>, Vec<f64>) =
            (first..=last).map(|i| (s.time_s[i], s.amplitude.iter().filter_map(|a| a[i]).fold(0.0f64, f64::max).max(1e-300).ln())).unzip();
        let (mt, ma) = (tl.iter().sum::<f64>() / tl.len() as f64, la.iter().sum::<f64>() / la.len() as f64);
        let growth = tl.iter().zip(&la).map(|(t, a)| (t - mt) * (a - ma)).sum::<f64>() / tl.iter().map(|t| (t - mt).powi(2)).sum::<f64>();
        let forward = (first..=last).filter(|&i| matches!((s.forward[i], s.backward[i]), (Some(a), Some(b)) if a > b)).count();
        let split = (first..=last).filter(|&i| s.forward[i].is_some()).count();
        out.push(SubsynchronousWhirl {
            start_s: s.time_s[first],
            start_rpm: s.speed_rpm[first],
            stop_s: s.time_s[last],
            stop_rpm: s.speed_rpm[last],
            from_record_start: first == 0,
            to_record_end: last == n - 1,
            lines: last - first + 1,
            frequency_hz: f.iter().sum::<f64>() / f.len() as f64,
            frequency_range_hz: [f.iter().fold(f64::INFINITY, |a, &b| a.min(b)), f.iter().fold(0.0f64, |a, &b| a.max(b))],
            peak_amplitude: peak,
            growth_per_s: growth,
            direction: (split > 0).then(|| if 2 * forward >= split { Direction::Forward } else { Direction::Backward }),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaft_angle_follows_a_constant_acceleration_exactly() {
        // θ(t) = w0 t + α t²/2: the events where θ = 2πk
        let (w0, alpha) = (100.0, 40.0);
        let events: Vec<f64> = (0..30).map(|k| (-w0 + (w0 * w0 + 2.0 * alpha * TAU * k as f64).sqrt()) / alpha).collect();
        let a = ShaftAngle::new(events.clone());
        for i in 0..200 {
            let t = events[29] * i as f64 / 199.0;
            let (th, w) = a.at(t);
            assert!((th - (w0 * t + 0.5 * alpha * t * t)).abs() < 1e-9, "θ at {t}");
            assert!((w - (w0 + alpha * t)).abs() < 1e-9, "ω at {t}");
        }
    }

    #[test]
    fn keyphasor_events_are_found_on_either_edge_and_gaps_refused() {
        let dt = 1e-4;
        // 10 Hz pulses 2 ms long, upward then as notches
        let pulse = |i: usize| if (i as f64 * dt * 10.0).fract() < 0.02 { 1.0 } else { 0.0 };
        let up: Vec<f64> = (0..10_000).map(pulse).collect();
        let down: Vec<f64> = up.iter().map(|v| 5.0 - 4.0 * v).collect();
        for s in [&up, &down] {
            let e = keyphasor_events(s, 0.0, dt).unwrap();
            assert_eq!(e.len(), 9, "{e:?}");
            for (k, t) in e.iter().enumerate() {
                assert!((t - 0.1 * (k + 1) as f64).abs() < dt, "{k}: {t}");
            }
        }
        let mut gap = up.clone();
        for v in &mut gap[4990..5030] {
            *v = 0.0;
        }
        assert!(keyphasor_events(&gap, 0.0, dt).unwrap_err().contains("missing or doubled"));
        assert!(keyphasor_events(&vec![1.0; 100], 0.0, dt).unwrap_err().contains("constant"));
    }

    #[test]
    fn synchronous_fit_reads_amplitude_and_lag() {
        let theta: Vec<f64> = (0..37).map(|i| 0.61 * i as f64).collect();
        let x: Vec<f64> = theta.iter().map(|t| 0.3 + 2.0 * (t - 250f64.to_radians()).cos()).collect();
        let (a, lag) = synchronous_fit(&x, &theta, None).unwrap();
        assert!((a - 2.0).abs() < 1e-12 && (lag - 250.0).abs() < 1e-9, "{a} {lag}");
        // with a whirl at 0.43 of the speed beside it, fitted along
        let t: Vec<f64> = theta.iter().map(|th| th / 100.0).collect();
        let y: Vec<f64> = x.iter().zip(&t).map(|(v, t)| v + 5.0 * (43.0 * t + 1.0).cos()).collect();
        let (a, lag) = synchronous_fit(&y, &theta, Some((43.0, &t))).unwrap();
        assert!((a - 2.0).abs() < 1e-9 && (lag - 250.0).abs() < 1e-7, "{a} {lag}");
    }
}
