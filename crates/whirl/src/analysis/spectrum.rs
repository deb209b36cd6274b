//! Spectra of sampled signals: the amplitude spectrum of a time trace and the waterfall (a
//! spectrum per speed) of a run-up or coast-down.
//!
//! The amplitude spectrum uses a Hann window and the radix-2 FFT over the largest power of two of
//! samples at the end of the trace (the steady part); it is scaled so that a sine of amplitude A
//! at a bin frequency reads A (the window's coherent gain, 1/2, divided out: `|X_k| · 4 / N`).
//! Frequencies are `k / (N Δt)`, k = 0 … N/2.
//!
//! For a measured record (a free decay, [`crate::analysis::decay`]) the whole record is
//! transformed, zero-padded to a power of two of at least twice its length so that a band-pass —
//! the spectrum multiplied by a window that is 1 inside the band and falls to 0 over a
//! raised-cosine edge outside it — acts as a linear (not circular) filter. Keeping only the
//! positive frequencies, doubled, gives the analytic signal `z = y + i H[y]` of the band-passed
//! record y (H the Hilbert transform): `|z|` is its envelope and `arg z` its phase (Bendat &
//! Piersol, *Random Data*, §13.1).

use serde::Serialize;

/// An amplitude spectrum.
#[derive(Clone, Debug, Serialize)]
pub struct Spectrum {
    /// bin frequencies, Hz
    pub frequency_hz: Vec<f64>,
    /// zero-to-peak amplitude at each bin, in the signal's unit
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// The frequency of the largest amplitude above `min_hz`, refined by a parabola through the
    /// peak bin and its neighbours (in ln amplitude, exact for the Hann window's Gaussian-like
    /// main lobe to a fraction of a bin).
    pub fn peak(&self, min_hz: f64) -> Option<(f64, f64)> {
        self.peak_in(min_hz, f64::INFINITY).map(|(f, a, _)| (f, a))
    }

    /// The largest amplitude between `lo_hz` and `hi_hz` (the spectrum's first and last bins
    /// excluded): its frequency refined as in [`Spectrum::peak`], its amplitude and its bin.
    pub fn peak_in(&self, lo_hz: f64, hi_hz: f64) -> Option<(f64, f64, usize)> {
        let k = (1..self.amplitude.len().saturating_sub(1))
            .filter(|&k| self.frequency_hz[k] >= lo_hz && self.frequency_hz[k] <= hi_hz)
            .max_by(|&a, &b| self.amplitude[a].total_cmp(&self.amplitude[b]))?;
        let (a, b, c) = (self.amplitude[k - 1].max(1e-300).ln(), self.amplitude[k].max(1e-300).ln(), self.amplitude[k + 1].max(1e-300).ln());
        let den = a - 2.0 * b + c;
        let shift = if den.abs() > 0.0 { (0.5 * (a - c) / den).clamp(-0.5, 0.5) } else { 0.0 };
        let df = self.frequency_hz[1] - self.frequency_hz[0];
        Some((self.frequency_hz[k] + shift * df, self.amplitude[k], k))
    }
}

/// The largest power of two at or below `n` (≥ 1).
pub fn pow2_floor(n: usize) -> usize {
    1usize << (usize::BITS - 1 - n.max(1).leading_zeros())
}

/// In-place radix-2 decimation-in-time FFT of `(re, im)`; the length must be a power of two.
pub fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    assert!(n.is_power_of_two() && im.len() == n, "fft needs two slices of one power-of-two length");
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * std::f64::consts::PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// The last power of two of samples of `x`, their mean removed and a Hann window applied.
fn hann_tail(x: &[f64]) -> Vec<f64> {
    let n = pow2_floor(x.len());
    let tail = &x[x.len() - n..];
    let mean = tail.iter().sum::<f64>() / n as f64;
    tail.iter().enumerate().map(|(k, v)| (v - mean) * (0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos())).collect()
}

/// The amplitude spectrum (module docs) of the last `2^k ≤ len` samples of `signal`, sampled
/// every `dt` s; `None` for fewer than 16 samples.
pub fn amplitude_spectrum(signal: &[f64], dt: f64) -> Option<Spectrum> {
    if signal.len() < 16 || !(dt > 0.0) {
        return None;
    }
    let mut re = hann_tail(signal);
    let n = re.len();
    let mut im = vec![0.0; n];
    fft(&mut re, &mut im);
    let scale = 4.0 / n as f64;
    Some(Spectrum {
        frequency_hz: (0..=n / 2).map(|k| k as f64 / (n as f64 * dt)).collect(),
        amplitude: (0..=n / 2).map(|k| re[k].hypot(im[k]) * if k == 0 { 0.5 * scale } else { scale }).collect(),
    })
}

/// The whole record `x` (sampled every `dt` s) zero-padded to a power of two of at least twice
/// its length and transformed: (re, im, frequency step in Hz).
fn padded_transform(x: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let n = (2 * x.len()).next_power_of_two();
    let mut re: Vec<f64> = x.iter().copied().chain(std::iter::repeat_n(0.0, n - x.len())).collect();
    let mut im = vec![0.0; n];
    fft(&mut re, &mut im);
    (re, im, 1.0 / (n as f64 * dt))
}

/// `|X(f)|` of the whole record `x`, zero-padded (module docs), from 0 to the Nyquist frequency:
/// (frequencies in Hz, magnitudes, unscaled).
pub fn record_spectrum(x: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let (re, im, df) = padded_transform(x, dt);
    let half = re.len() / 2;
    ((0..=half).map(|k| k as f64 * df).collect(), (0..=half).map(|k| re[k].hypot(im[k])).collect())
}

/// The band-pass window at `f` (Hz): 1 inside `[lo, hi]`, a raised cosine down to 0 over `edge`
/// Hz outside it.
fn band_window(f: f64, lo: f64, hi: f64, edge: f64) -> f64 {
    let d = if f < lo { lo - f } else { f - hi };
    if d <= 0.0 {
        1.0
    } else if d >= edge {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * d / edge).cos())
    }
}

/// The analytic signal (module docs) of `x` band-passed to `[lo, hi]` Hz with raised-cosine
/// edges `edge` Hz wide: (real part, imaginary part), one sample per sample of `x`.
pub fn analytic_band(x: &[f64], dt: f64, lo: f64, hi: f64, edge: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut re, mut im, df) = padded_transform(x, dt);
    let n = re.len();
    for k in 0..n {
        // positive frequencies doubled, negative ones removed, the Nyquist bin kept once
        let gain = match k {
            0 => 0.0,
            k if k < n / 2 => 2.0 * band_window(k as f64 * df, lo, hi, edge),
            k if k == n / 2 => band_window(k as f64 * df, lo, hi, edge),
            _ => 0.0,
        };
        re[k] *= gain;
        // the inverse transform as the conjugate of the forward one of the conjugate
        im[k] *= -gain;
    }
    fft(&mut re, &mut im);
    let scale = 1.0 / n as f64;
    (re[..x.len()].iter().map(|v| v * scale).collect(), im[..x.len()].iter().map(|v| -v * scale).collect())
}

/// One line of a waterfall: the spectrum of a segment of the run and its mean speed.
#[derive(Clone, Debug, Serialize)]
pub struct WaterfallLine {
    /// mean speed over the segment, rpm
    pub speed_rpm: f64,
    /// the segment's spectrum
    pub spectrum: Spectrum,
}

/// The segments of a waterfall over `n` samples: their length — `length` rounded up to a power
/// of two, or by default the power of two at or above twice the spacing of `lines` starts
/// (segments overlapping by half or more) — and the starts of `lines` segments spread evenly
/// over the record; `None` below 32 samples or without lines.
pub fn segments(n: usize, lines: usize, length: Option<usize>) -> Option<(usize, Vec<usize>)> {
    if lines == 0 || n < 32 {
        return None;
    }
    let lines = lines.min(n);
    let seg = length.unwrap_or(2 * n / (lines + 1)).clamp(16, n).next_power_of_two();
    let seg = if seg > n { pow2_floor(n) } else { seg };
    let hop = ((n - seg) / lines.saturating_sub(1).max(1)).max(1);
    Some((seg, (0..lines).map(|k| k * hop).take_while(|&s| s + seg <= n).collect()))
}

/// A waterfall: `lines` spectra of consecutive, overlapping [`segments`] of `signal`
/// (`speed_rpm` at the same samples), `length` samples long (rounded as [`segments`] does) or
/// by default twice their spacing.
pub fn waterfall(signal: &[f64], speed_rpm: &[f64], dt: f64, lines: usize, length: Option<usize>) -> Vec<WaterfallLine> {
    let Some((seg, starts)) = segments(signal.len(), lines, length).filter(|_| speed_rpm.len() == signal.len()) else {
        return Vec::new();
    };
    starts
        .into_iter()
        .filter_map(|s| {
            let spectrum = amplitude_spectrum(&signal[s..s + seg], dt)?;
            let speed = speed_rpm[s..s + seg].iter().sum::<f64>() / seg as f64;
            Some(WaterfallLine { speed_rpm: speed, spectrum })
        })
        .collect()
}

/// The full (two-sided) spectrum of a whirl sampled by two probes 90° apart, `z = a + i b`
/// (`a` along x, `b` along y, the rotation from x to y): with a Hann window over the last
/// power of two of samples, `forward[k]` is the radius of the circular orbit turning forward at
/// `k / (N Δt)` Hz and `backward[k]` of the one turning backward (a whirl `R₊ e^{iωt} + R₋
/// e^{−iωt}` reads R₊ and R₋; its ellipse has semi-axes R₊ ± R₋; Bently & Hatch,
/// *Fundamentals of Rotating Machinery Diagnostics*, 2002, on the full spectrum).
/// `None` for fewer than 16 samples or two records of different lengths.
pub fn full_spectrum(a: &[f64], b: &[f64], dt: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    if a.len() < 16 || a.len() != b.len() || !(dt > 0.0) {
        return None;
    }
    let (mut re, mut im) = (hann_tail(a), hann_tail(b));
    let n = re.len();
    fft(&mut re, &mut im);
    // the window's coherent gain 1/2 and the N of the sum divided out
    let scale = 2.0 / n as f64;
    let forward = (0..=n / 2).map(|k| re[k].hypot(im[k]) * scale).collect();
    let backward = (0..=n / 2).map(|k| re[(n - k) % n].hypot(im[(n - k) % n]) * scale).collect();
    Some((forward, backward))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_matches_the_direct_transform() {
        let n = 64;
        let x: Vec<f64> = (0..n).map(|k| ((k * 7 % 13) as f64 - 6.0) * 0.3 + (k as f64 * 0.4).sin()).collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; n]);
        fft(&mut re, &mut im);
        for f in 0..n {
            let (mut a, mut b) = (0.0, 0.0);
            for (k, v) in x.iter().enumerate() {
                let p = -2.0 * std::f64::consts::PI * (f * k) as f64 / n as f64;
                a += v * p.cos();
                b += v * p.sin();
            }
            assert!((re[f] - a).abs() < 1e-10 && (im[f] - b).abs() < 1e-10, "bin {f}");
        }
    }

    #[test]
    fn band_keeps_what_is_inside_and_its_envelope_is_flat() {
        // a steady sine inside the band comes out as itself, with a flat envelope; one outside
        // is removed
        let dt = 1e-3;
        let w = |f: f64, i: usize| 2.0 * std::f64::consts::PI * f * i as f64 * dt;
        let x: Vec<f64> = (0..4000).map(|i| w(50.0, i).cos() + 0.5 * w(150.0, i).sin()).collect();
        let (re, im) = analytic_band(&x, dt, 40.0, 60.0, 10.0);
        // away from the record's ends, where the filter sees the truncation
        for i in 500..3500 {
            assert!((re[i] - w(50.0, i).cos()).abs() < 1e-2, "{i}: {} against {}", re[i], w(50.0, i).cos());
            assert!((re[i].hypot(im[i]) - 1.0).abs() < 1e-2, "{i}: envelope {}", re[i].hypot(im[i]));
            assert!((im[i] - w(50.0, i).sin()).abs() < 1e-2, "{i}: the Hilbert transform of cos is sin");
        }
    }

    #[test]
    fn a_sine_reads_its_amplitude_and_frequency() {
        let (dt, f0, a0) = (1e-3, 37.3, 2.5);
        let x: Vec<f64> = (0..5000).map(|k| a0 * (2.0 * std::f64::consts::PI * f0 * k as f64 * dt).sin()).collect();
        let s = amplitude_spectrum(&x, dt).unwrap();
        let (f, a) = s.peak(1.0).unwrap();
        // 4096 samples: bins of 0.244 Hz; the parabola puts the peak within a tenth of a bin, and
        // the Hann window's scalloping loss is at most 15 % between bins
        assert!((f - f0).abs() < 0.03, "{f}");
        assert!(a > 0.85 * a0 && a <= 1.001 * a0, "{a}");
    }

    #[test]
    fn waterfall_follows_a_chirp() {
        let dt = 1e-3;
        let n = 20_000;
        // frequency rising from 10 to 50 Hz; the speed column says rpm = 60 f
        let f = |t: f64| 10.0 + 40.0 * t / (n as f64 * dt);
        let mut phase = 0.0;
        let (mut x, mut rpm) = (Vec::new(), Vec::new());
        for k in 0..n {
            let t = k as f64 * dt;
            phase += 2.0 * std::f64::consts::PI * f(t) * dt;
            x.push(phase.sin());
            rpm.push(60.0 * f(t));
        }
        let w = waterfall(&x, &rpm, dt, 10, None);
        assert!(w.len() >= 8);
        for line in &w {
            let (fp, _) = line.spectrum.peak(1.0).unwrap();
            assert!((fp - line.speed_rpm / 60.0).abs() < 1.5, "{fp} Hz at {} rpm", line.speed_rpm);
        }
    }
}
