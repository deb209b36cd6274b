//! A mode's damped frequency, damping ratio and logarithmic decrement from a measured free decay
//! (a rap test; Jafri 2007, App. B; theory manual §7.1).
//!
//! Per mode: the band around it — given, or found around the largest peak of the record's
//! amplitude spectrum, out to the spectrum's valleys on either side and at most ±30 % of the
//! peak — is isolated by a zero-phase band-pass, and the band's analytic signal gives the
//! envelope a(t) and phase φ(t) ([`crate::analysis::spectrum`]). Once per cycle, where φ passes a multiple of
//! 2π, the time t_k and the envelope a_k are read; the cycles used start three cycles (or two
//! filter lengths, 2/bandwidth) after the envelope's maximum, so that the filter has forgotten
//! the record's start, and end as far before the record's end, or where the envelope sinks to ten
//! times the noise floor (the median envelope over the record's last tenth, when the decay has
//! died out there), whichever comes first. Two least-squares lines then give the mode:
//!
//! - `t_k = t₀ + k T_d`: the damped period, `f_d = 1/T_d`;
//! - `ln a_k = c − σ t_k`: the decay rate σ, so that the logarithmic decrement is
//!   `δ = σ T_d = ln(a_k / a_{k+1})` and the damping ratio `ζ = σ/√(σ² + ω_d²)`, `ω_d = 2π f_d`
//!   (`δ = 2πζ/√(1 − ζ²)`, theory manual §7).
//!
//! The intervals are the 95 % confidence intervals of the two slopes from their standard errors
//! and Student's t with (cycles − 2) degrees of freedom. The envelope of a band-passed record is
//! correlated over about one filter length, so with noise the intervals are somewhat narrower
//! than the true uncertainty; without noise they measure how far the record is from one
//! exponentially decaying sinusoid.

use serde::Serialize;

/// The damping of one mode from a free decay (module docs), SI.
#[derive(Clone, Debug, Serialize)]
pub struct DecayMode {
    /// the band the mode was isolated in, Hz
    pub band_hz: [f64; 2],
    /// damped natural frequency, Hz
    pub frequency_hz: f64,
    /// its 95 % confidence interval, Hz
    pub frequency_interval_hz: [f64; 2],
    /// damping ratio ζ
    pub damping_ratio: f64,
    /// its 95 % confidence interval
    pub damping_ratio_interval: [f64; 2],
    /// logarithmic decrement δ
    pub log_dec: f64,
    /// its 95 % confidence interval
    pub log_dec_interval: [f64; 2],
    /// how many cycles the lines were fitted over
    pub cycles: usize,
    /// the time span of those cycles, s
    pub fitted_s: [f64; 2],
    /// the root-mean-square deviation of ln a_k from its line (0 for an exact decay)
    pub envelope_residual: f64,
}

/// The modes of one signal's free decay.
#[derive(Clone, Debug, Serialize)]
pub struct Decay {
    /// the signal's name
    pub signal: String,
    /// the sampling interval, s
    pub sample_interval: f64,
    /// the number of samples
    pub samples: usize,
    /// one per band
    pub modes: Vec<DecayMode>,
}

/// A least-squares line `y = a + b x`: (a, b, standard error of b, rms residual).
fn line(x: &[f64], y: &[f64]) -> (f64, f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let ss: f64 = x.iter().zip(y).map(|(xi, yi)| (yi - a - b * xi).powi(2)).sum();
    let se = (ss / (n - 2.0).max(1.0) / sxx).sqrt();
    (a, b, se, (ss / n).sqrt())
}

/// Student's t quantile at 0.975 for `dof` degrees of freedom (the Cornish–Fisher expansion
/// about the normal quantile, within 1e-3 from 6 degrees of freedom on; tabulated below).
pub(crate) fn t975(dof: usize) -> f64 {
    match dof {
        0 | 1 => 12.706,
        2 => 4.303,
        3 => 3.182,
        4 => 2.776,
        5 => 2.571,
        _ => {
            let z: f64 = 1.959_963_985;
            let v = dof as f64;
            z + (z.powi(3) + z) / (4.0 * v)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
                + (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / (384.0 * v.powi(3))
        }
    }
}

/// The band around the largest peak of the spectrum (module docs), Hz.
fn band_of_peak(x: &[f64], dt: f64) -> Result<[f64; 2], String> {
    let (f, a) = crate::analysis::spectrum::record_spectrum(x, dt);
    let duration = x.len() as f64 * dt;
    let lowest = 3.0 / duration;
    let nyquist = 0.5 / dt;
    let Some(peak) = (0..f.len()).filter(|&k| f[k] >= lowest && f[k] <= 0.9 * nyquist).max_by(|&i, &j| a[i].total_cmp(&a[j])) else {
        return Err("the record is too short for a spectrum".into());
    };
    if !(a[peak] > 0.0) {
        return Err("the signal is zero".into());
    }
    let fp = f[peak];
    // out to the valleys, starting beyond the truncation's ripples (4/T) and at most ±30 %
    let ripple = 4.0 / duration;
    let mut lo = peak;
    while lo > 0 && f[lo - 1] >= 0.7 * fp && (f[lo - 1] > fp - ripple || a[lo - 1] <= a[lo]) {
        lo -= 1;
    }
    let mut hi = peak;
    while hi + 1 < f.len() && f[hi + 1] <= 1.3 * fp && (f[hi + 1] < fp + ripple || a[hi + 1] <= a[hi]) {
        hi += 1;
    }
    Ok([f[lo], f[hi]])
}

/// The mode in `band` (Hz; `None`: around the spectrum's largest peak) of the free decay `x`
/// sampled every `dt` s (module docs), or why there is none.
pub fn decay_mode(x: &[f64], dt: f64, band: Option<[f64; 2]>) -> Result<DecayMode, String> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let [lo, hi] = match band {
        Some(b) => b,
        None => band_of_peak(&x, dt)?,
    };
    let nyquist = 0.5 / dt;
    if !(lo > 0.0 && hi > lo && hi < nyquist) {
        return Err(format!("the band {lo}:{hi} Hz must lie between 0 and the Nyquist frequency {nyquist} Hz, low end first"));
    }
    let width = hi - lo;
    let (zr, zi) = crate::analysis::spectrum::analytic_band(&x, dt, lo, hi, 0.25 * width.max(0.1 * hi));
    let env: Vec<f64> = zr.iter().zip(&zi).map(|(a, b)| a.hypot(*b)).collect();
    // the unwrapped phase
    let mut phase: Vec<f64> = Vec::with_capacity(n);
    for (re, im) in zr.iter().zip(&zi) {
        let p = im.atan2(*re);
        let u = match phase.last() {
            None => p,
            Some(&last) => last + (p - last + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI,
        };
        phase.push(u);
    }
    let top = (0..n).max_by(|&i, &j| env[i].total_cmp(&env[j])).unwrap();
    let centre = 0.5 * (lo + hi);
    let trim = ((3.0 / centre).max(2.0 / (width + 0.5 * width.max(0.1 * hi))) / dt).ceil() as usize;
    let mut tail = env[n - n / 10..].to_vec();
    tail.sort_by(f64::total_cmp);
    let floor = tail[tail.len() / 2];
    let floor = if floor < 0.05 * env[top] { floor } else { 0.0 };
    let start = top + trim;
    let mut end = n.saturating_sub(1 + trim);
    if let Some(k) = (start..end).find(|&i| env[i] < (10.0 * floor).max(1e-6 * env[top])) {
        end = k;
    }
    if start + 2 >= end {
        return Err(format!("the decay in the band {lo:.3}:{hi:.3} Hz is too short to fit: give a longer record or a wider band"));
    }
    // once a cycle: where the phase passes a multiple of 2π
    let (mut tk, mut ak) = (Vec::new(), Vec::new());
    let turn = 2.0 * std::f64::consts::PI;
    let mut next = (phase[start] / turn).ceil();
    for i in start..end {
        while phase[i] < next * turn && next * turn <= phase[i + 1] {
            let s = (next * turn - phase[i]) / (phase[i + 1] - phase[i]);
            tk.push((i as f64 + s) * dt);
            ak.push(env[i] + s * (env[i + 1] - env[i]));
            next += 1.0;
        }
    }
    if tk.len() < 4 {
        return Err(format!("only {} cycles of the decay in the band {lo:.3}:{hi:.3} Hz stand above the noise; at least 4 are needed", tk.len()));
    }
    let k: Vec<f64> = (0..tk.len()).map(|i| i as f64).collect();
    let (_, period, period_se, _) = line(&k, &tk);
    let ln_a: Vec<f64> = ak.iter().map(|a| a.ln()).collect();
    let (_, slope, slope_se, residual) = line(&tk, &ln_a);
    let t = t975(tk.len() - 2);
    let sigma = -slope;
    let zeta_of = |sigma: f64, period: f64| {
        let wd = turn / period;
        sigma / (sigma * sigma + wd * wd).sqrt()
    };
    let (s_lo, s_hi) = (sigma - t * slope_se, sigma + t * slope_se);
    Ok(DecayMode {
        band_hz: [lo, hi],
        frequency_hz: 1.0 / period,
        frequency_interval_hz: [1.0 / (period + t * period_se), 1.0 / (period - t * period_se)],
        damping_ratio: zeta_of(sigma, period),
        damping_ratio_interval: [zeta_of(s_lo, period), zeta_of(s_hi, period)],
        log_dec: sigma * period,
        log_dec_interval: [s_lo * period, s_hi * period],
        cycles: tk.len(),
        fitted_s: [tk[0], tk[tk.len() - 1]],
        envelope_residual: residual,
    })
}

/// The modes of the free decay `x` of the signal `name` in each of `bands` (none: the largest
/// peak's), sampled every `dt` s.
pub fn decay(name: &str, x: &[f64], dt: f64, bands: &[[f64; 2]]) -> Result<Decay, String> {
    let modes =
        if bands.is_empty() { vec![decay_mode(x, dt, None)?] } else { bands.iter().map(|b| decay_mode(x, dt, Some(*b))).collect::<Result<Vec<_>, _>>()? };
    Ok(Decay { signal: name.to_string(), sample_interval: dt, samples: x.len(), modes })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantile_is_students() {
        // tabulated t(0.975) (Abramowitz & Stegun, Table 26.10)
        for (dof, want) in [(6, 2.447), (8, 2.306), (10, 2.228), (15, 2.131), (30, 2.042), (60, 2.000), (120, 1.980)] {
            assert!((t975(dof) - want).abs() < 1.5e-3, "{dof}: {} against {want}", t975(dof));
        }
    }
}
