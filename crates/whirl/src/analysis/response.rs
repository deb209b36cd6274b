//! Steady synchronous response to unbalance (Friswell et al. 2010, §6.2; API 684 §2.6).
//!
//! An unbalance `m e` at phase ψ on a shaft of spin ratio r turns at `w = r Ω`; its force is
//! in complex amplitudes `F_x = m e w² e^{iψ}`, `F_y = −i m e w² e^{iψ}` (so that
//! `f_x = Re(F_x e^{iwt}) = m e w² cos(wt + ψ)`, `f_y = m e w² sin(wt + ψ)`). The steady response
//! `q = Re(Q e^{iwt})` solves the dynamic stiffness
//!
//! `(K(Ω) − w² M + i w C(Ω)) Q = F`
//!
//! with the speed- and whirl-dependent coefficients at w (a hysteretic interface at its
//! rotating-frame slip rate |w − ω|, which is zero for the synchronous forward part: such laws
//! are evaluated by their own floor, theory manual §5.3). A station's x is then
//! `A_x cos(wt + φ_x)` with `A_x = |Q_x|` and `φ_x = arg Q_x` (degrees, positive leading the
//! unbalance's reference), likewise y; the orbit is an ellipse of semi-major axis
//! `r_f + r_b` with `r_f = |Q_x + i Q_y|/2` (forward part) and `r_b = |Q_x − i Q_y|/2`.
//!
//! **Asynchronous excitation** ([`response_at_ratio`], XLTRC's whirl-to-spin ratio): the force
//! `m e w² e^{iψ}` turns at `w = R r Ω` while the coefficients are those of Ω; for R < 0 it
//! turns backward, and the motion is reported as `Re(Q' e^{i|w|t})` (Q' = conj Q) so that phases
//! and whirl directions read as for a forward force.
//!
//! **Peaks and amplification factors** (API 684 §2.6.2, the half-power method): each local
//! maximum of a probe's major axis on the speed grid is refined between its grid neighbours to
//! the true maximum (Brent's method on the response itself, so the peak does not depend on the
//! grid), and `AF = N_c / (N_2 − N_1)` with N_1 < N_c < N_2 the speeds where the amplitude is the
//! peak's `1/√2`, each the nearest root of the response on its side (found by steps doubling
//! from 0.1 % of N_c, then refined); a peak whose half-power level is not crossed within the
//! grid's range on both sides has no factor. Two criticals closer than about two grid steps show
//! as one grid maximum: on a shaft turning at the reference speed the response is also searched
//! near each damped 1X crossing of the Campbell diagram on the same grid that no peak already
//! stands for, so that a coarse grid finds the same peaks as a fine one. With an operating speed
//! range, the **separation margin** of each peak is its distance from the nearest edge of the
//! range, in percent of that edge (API 684 §2.6.2), and the margin API 684 asks for a peak of
//! that AF: none below AF 2.5, else `17 (1 − 1/(AF − 1.5))` % below the minimum operating
//! speed and `10 + 17 (1 − 1/(AF − 1.5))` % above the maximum continuous speed.

use faer::Mat;
use faer::c64;
use faer::linalg::solvers::Solve;
use serde::Serialize;

use crate::analysis::modes::Orbit;
use crate::assembly::System;
use crate::units::rpm_to_rad;

/// An unbalance on a station.
#[derive(Clone, Copy, Debug)]
pub struct Unbalance {
    /// the station
    pub station: usize,
    /// mass times eccentricity, kg·m
    pub magnitude: f64,
    /// angle from the x axis at φ = 0, in the direction of rotation, rad
    pub phase: f64,
}

/// The largest unbalance accepted, kg·m (a tonne at a metre: far beyond any rotor).
pub const MAX_UNBALANCE: f64 = 1e3;

impl Unbalance {
    /// An unbalance a model of `n_stations` stations accepts: a station 1..n, a magnitude from 0 to
    /// [`MAX_UNBALANCE`] kg·m, a finite phase.
    pub fn check(&self, n_stations: usize) -> crate::Result<()> {
        if self.station == 0 || self.station > n_stations || !(0.0..=MAX_UNBALANCE).contains(&self.magnitude) || !self.phase.is_finite() {
            return Err(crate::Error::invalid(
                "unbalance",
                format!("{}:{}", self.station, crate::error::num(self.magnitude)),
                format!("a station 1..{n_stations}, a magnitude from 0 to {} kg·m and a finite phase", crate::error::num(MAX_UNBALANCE)),
            ));
        }
        Ok(())
    }
}

/// One probe's response over the speeds.
#[derive(Clone, Debug, Serialize)]
pub struct ProbeResponse {
    /// the station
    pub station: usize,
    /// zero-to-peak x amplitude at each speed, m
    pub x_amplitude: Vec<f64>,
    /// phase of x at each speed, degrees (leading the unbalance reference)
    pub x_phase_deg: Vec<f64>,
    /// zero-to-peak y amplitude, m
    pub y_amplitude: Vec<f64>,
    /// phase of y, degrees
    pub y_phase_deg: Vec<f64>,
    /// semi-major axis of the orbit, m (zero-to-peak)
    pub major_axis: Vec<f64>,
    /// semi-minor axis, m
    pub minor_axis: Vec<f64>,
    /// whirl ratio of the orbit (+1 circular forward, −1 backward)
    pub whirl_ratio: Vec<f64>,
}

/// A resonance peak of one probe's major axis.
#[derive(Clone, Debug, Serialize)]
pub struct Peak {
    /// the probe station
    pub station: usize,
    /// speed of the peak, rpm
    pub speed_rpm: f64,
    /// its semi-major axis, m
    pub major_axis: f64,
    /// half-power amplification factor, when both half-power speeds are on the grid
    pub amplification_factor: Option<f64>,
    /// the half-power speeds N_1, N_2, rpm
    pub half_power_rpm: Option<[f64; 2]>,
    /// distance from the operating range, % of its nearest edge (with an operating range)
    pub separation_margin_pct: Option<f64>,
    /// the margin API 684 asks of a peak of this AF, % (with an operating range and an AF)
    pub required_margin_pct: Option<f64>,
}

/// The response over a speed grid.
#[derive(Clone, Debug, Serialize)]
pub struct Response {
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// the forcing frequency over the speed of the unbalance's shaft (1: synchronous; negative:
    /// a force turning backward)
    pub excitation_ratio: f64,
    /// amplitudes are zero-to-peak, in metres
    pub amplitude: &'static str,
    /// each probe
    pub probes: Vec<ProbeResponse>,
    /// resonance peaks with their amplification factors and margins
    pub peaks: Vec<Peak>,
    /// held speed tables and similar notes
    pub warnings: Vec<String>,
    /// the complex response of every station at each speed, for drawing the deflected shape:
    /// `[x_re, x_im, y_re, y_im]` per station (m)
    #[serde(skip)]
    pub shapes: Vec<Vec<[f64; 4]>>,
}

/// The unbalance response at `speeds` (rpm) for `probes` (empty: every station); `operating`
/// is the operating speed range for separation margins.
pub fn response(sys: &System, unbalance: &[Unbalance], speeds: &[f64], probes: &[usize], operating: Option<(f64, f64)>) -> crate::Result<Response> {
    response_at_ratio(sys, unbalance, speeds, probes, operating, 1.0)
}

/// [`response`] to an unbalance-like force turning at `ratio` times its shaft's speed
/// (asynchronous excitation, XLTRC's whirl-to-spin ratio; negative: turning backward): at each
/// speed Ω the force `m e w² e^{iψ}` rotates at `w = ratio · r Ω` (r the shaft's spin ratio)
/// while the coefficients are those of the speed Ω.
pub fn response_at_ratio(
    sys: &System,
    unbalance: &[Unbalance],
    speeds: &[f64],
    probes: &[usize],
    operating: Option<(f64, f64)>,
    ratio: f64,
) -> crate::Result<Response> {
    if !(ratio.is_finite() && ratio != 0.0 && ratio.abs() <= 100.0) {
        return Err(crate::Error::invalid(
            "excitation ratio",
            crate::error::num(ratio),
            "a nonzero ratio of the forcing frequency to the speed, at most 100 in size (negative: turning backward)",
        ));
    }
    let excitation = ratio;
    let model = sys.model();
    let n_st = model.n_stations();
    let spin_ratio = unbalance_spin_ratio(model, unbalance)?;
    crate::analysis::modes::linearizable(model, "the response of a friction joint is `whirl simulate --unbalance`")?;
    model.check_stations("probe", probes)?;
    let probes: Vec<usize> = if probes.is_empty() { (1..=n_st).collect() } else { probes.to_vec() };
    let (lo, hi) = crate::analysis::modes::check_speed_grid(speeds)?;
    let mut warnings = model.check_range(lo, hi)?;
    let ratio = excitation * spin_ratio;
    for &rpm in speeds {
        model.note_whirl(ratio * rpm, &mut warnings);
    }
    let one = |rpm: f64| -> crate::Result<Vec<[f64; 4]>> {
        let w = ratio * rpm_to_rad(rpm);
        let mats = sys.at_whirl(rpm, Default::default(), w);
        let (re, im) = forced(sys, &mats, w, unbalance)
            .map_err(|_| crate::Error::Singular { part: crate::error::SingularPart::DynamicStiffness, speed_rpm: Some(rpm) })?;
        // the motion Re(Q e^{iwt}) as Re(Q' e^{i|w|t}), Q' = conj Q for a force turning backward,
        // so that phases and whirl directions read as for any other response
        let im: Vec<f64> = if w < 0.0 { im.iter().map(|v| -v).collect() } else { im };
        Ok((1..=n_st)
            .map(|s| {
                let (a, b) = (sys.relative(&re, s, 0), sys.relative(&im, s, 0));
                [a[0], b[0], a[1], b[1]]
            })
            .collect())
    };
    let shapes: Vec<Vec<[f64; 4]>> = crate::analysis::sweep::par_map(speeds, |&rpm| one(rpm)).into_iter().collect::<crate::Result<_>>()?;
    let deg = |re: f64, im: f64| im.atan2(re).to_degrees();
    let probes_out: Vec<ProbeResponse> = probes
        .iter()
        .map(|&s| {
            let z: Vec<[f64; 4]> = shapes.iter().map(|sh| sh[s - 1]).collect();
            let orbit: Vec<Orbit> = z.iter().map(|q| Orbit::of([q[0], q[1]], [q[2], q[3]])).collect();
            ProbeResponse {
                station: s,
                x_amplitude: z.iter().map(|q| q[0].hypot(q[1])).collect(),
                x_phase_deg: z.iter().map(|q| deg(q[0], q[1])).collect(),
                y_amplitude: z.iter().map(|q| q[2].hypot(q[3])).collect(),
                y_phase_deg: z.iter().map(|q| deg(q[2], q[3])).collect(),
                major_axis: z.iter().map(major_axis).collect(),
                minor_axis: orbit.iter().map(|o| (o.forward - o.backward).abs()).collect(),
                whirl_ratio: orbit.iter().map(|o| o.ratio).collect(),
            }
        })
        .collect();
    // each grid peak refined between its grid neighbours (module docs), in parallel
    let found: Vec<(usize, &ProbeResponse)> = probes_out.iter().flat_map(|p| grid_maxima(&p.major_axis).into_iter().map(move |k| (k, p))).collect();
    // a probe's major axis at any speed
    let major_of = |station: usize| move |rpm: f64| one(rpm).map(|sh| major_axis(&sh[station - 1]));
    let mut peaks = crate::analysis::sweep::par_map(&found, |&(k, p)| refine_peak(p.station, speeds, &p.major_axis, k, major_of(p.station), operating))
        .into_iter()
        .collect::<crate::Result<Vec<Peak>>>()?;
    if ratio == 1.0 {
        match crate::analysis::campbell::campbell(sys, speeds, 8, Default::default()) {
            Ok(c) => {
                let crossings: Vec<f64> = c.critical_speeds.iter().map(|x| x.speed_rpm).filter(|&x| x > lo && x < hi).collect();
                let hidden = crate::analysis::sweep::par_map(&probes_out, |p| {
                    let known: Vec<f64> = peaks.iter().filter(|pk| pk.station == p.station).map(|pk| pk.speed_rpm).collect();
                    hidden_peaks(p, speeds, &crossings, &known, major_of(p.station), operating)
                });
                for h in hidden {
                    peaks.extend(h?);
                }
                peaks.sort_by(|a, b| a.station.cmp(&b.station).then(a.speed_rpm.total_cmp(&b.speed_rpm)));
            }
            Err(e) => warnings.push(format!("peaks between grid speeds near the critical speeds were not searched: {e}")),
        }
    }
    Ok(Response { speeds_rpm: speeds.to_vec(), excitation_ratio: excitation, amplitude: "zero-to-peak, m", probes: probes_out, peaks, warnings, shapes })
}

/// The spin ratio of the shaft the unbalances are on, once they are checked: at least one,
/// each valid ([`Unbalance::check`]), all on rotating shafts of one spin ratio.
pub fn unbalance_spin_ratio(model: &crate::Model, unbalance: &[Unbalance]) -> crate::Result<f64> {
    if unbalance.is_empty() {
        return Err(crate::Error::invalid("unbalance", "none", "at least one unbalance STATION:MAGNITUDE:PHASE"));
    }
    for u in unbalance {
        u.check(model.n_stations())?;
    }
    let spin_ratio = model.shafts[model.shaft_of_station(unbalance[0].station)].spin_ratio;
    if unbalance.iter().any(|u| model.shafts[model.shaft_of_station(u.station)].spin_ratio != spin_ratio) {
        return Err(crate::Error::invalid(
            "unbalance",
            "shafts of different spin ratios",
            "unbalances on shafts turning at one speed (each spin ratio is a response of its own frequency)",
        ));
    }
    if spin_ratio == 0.0 {
        return Err(crate::Error::invalid(
            "unbalance",
            format!("station {}", unbalance[0].station),
            "a station of a rotating shaft (this shaft has spin ratio 0)",
        ));
    }
    Ok(spin_ratio)
}

/// The orbit of the relative tilt `(θx, θy)_i − (θx, θy)_j` across stations i and j (j = 0:
/// ground) in the steady response to the unbalances at `rpm`, their forces turning at
/// `spin_ratio` times the speed, with the model's friction joints stuck (their small-amplitude
/// linearization): its forward and backward circles ([`Orbit`]).
pub fn relative_tilt(sys: &System, rpm: f64, spin_ratio: f64, unbalance: &[Unbalance], i: usize, j: usize) -> crate::Result<Orbit> {
    let w = spin_ratio * rpm_to_rad(rpm);
    let mats = sys.at_whirl(rpm, Default::default(), w);
    let (re, im) = forced(sys, &mats, w, unbalance).map_err(|e| e.at_speed(rpm))?;
    let (a, b) = (sys.relative(&re, i, j), sys.relative(&im, i, j));
    Ok(Orbit::of([a[2], b[2]], [a[3], b[3]]))
}

/// The steady response `q = Re(Q e^{iωt})` (reduced, real and imaginary parts of Q) to the
/// unbalances' forces turning at ω (rad/s; negative: backward, the force then turning from y to
/// x): `(K − ω²M + iωC) Q = F` with `F_x = m e ω² e^{iψ}`, `F_y = −i F_x` at each unbalance's
/// station (Friswell et al. 2010, §6.2). A singular dynamic stiffness (ω on an undamped natural
/// frequency) is an error.
pub fn forced(sys: &System, mats: &crate::assembly::Matrices, w: f64, unbalance: &[Unbalance]) -> crate::Result<(Vec<f64>, Vec<f64>)> {
    let n = sys.n;
    let a = Mat::<c64>::from_fn(n, n, |i, j| c64::new(mats.k[(i, j)] - w * w * mats.m[(i, j)], w * mats.c[(i, j)]));
    let (fr, fi) = unbalance_load(sys, w, unbalance);
    let q = a.partial_piv_lu().solve(&Mat::<c64>::from_fn(n, 1, |i, _| c64::new(fr[i], fi[i])));
    if (0..n).any(|i| !(q[(i, 0)].re.is_finite() && q[(i, 0)].im.is_finite())) {
        return Err(crate::Error::Singular { part: crate::error::SingularPart::DynamicStiffness, speed_rpm: None });
    }
    Ok((0..n).map(|i| (q[(i, 0)].re, q[(i, 0)].im)).unzip())
}

/// The reduced load `F = Pᵀ f` of the unbalances' forces turning at ω (rad/s), as its real and
/// imaginary parts: `F_x = m e ω² e^{iψ}`, `F_y = −i F_x` at each unbalance's station
/// (`f(t) = Re(F e^{iωt})`).
pub fn unbalance_load(sys: &System, w: f64, unbalance: &[Unbalance]) -> (Vec<f64>, Vec<f64>) {
    let (mut fr, mut fi) = (vec![0.0; sys.n], vec![0.0; sys.n]);
    for u in unbalance {
        let me = u.magnitude * w * w;
        let (s, c) = u.phase.sin_cos();
        // F_x = me (cos ψ + i sin ψ), F_y = −i F_x = me (sin ψ − i cos ψ)
        sys.add_connection_force(&mut fr, u.station, 0, &[me * c, me * s, 0.0, 0.0]);
        sys.add_connection_force(&mut fi, u.station, 0, &[me * s, -me * c, 0.0, 0.0]);
    }
    (fr, fi)
}

/// The semi-major axis of a station's orbit `[x_re, x_im, y_re, y_im]`.
fn major_axis(q: &[f64; 4]) -> f64 {
    let o = Orbit::of([q[0], q[1]], [q[2], q[3]]);
    o.forward + o.backward
}

/// The grid indices of the local maxima of `amp` (not its ends).
pub fn grid_maxima(amp: &[f64]) -> Vec<usize> {
    (1..amp.len().saturating_sub(1)).filter(|&k| amp[k] > amp[k - 1] && amp[k] >= amp[k + 1]).collect()
}

/// Relative precision in speed of a refined peak and its half-power points: the amplitude is
/// then exact to far better than 1e-6 (it is flat to second order at the peak).
const REFINE_TOL: f64 = 1e-8;

/// The peak of one probe's major axis at its grid maximum `k` (module docs), refined between
/// grid speeds: the maximum of `major(rpm)` on `[speeds[k−1], speeds[k+1]]` by Brent's method
/// ([`crate::root::maximize`]), then each half-power speed as the nearest root of
/// `major = peak/√2` on its side ([`crate::root::illinois`]; `refine_between`).
pub fn refine_peak(
    station: usize,
    speeds: &[f64],
    amp: &[f64],
    k: usize,
    major: impl FnMut(f64) -> crate::Result<f64>,
    operating: Option<(f64, f64)>,
) -> crate::Result<Peak> {
    refine_between(station, speeds, (speeds[k - 1], (speeds[k], amp[k]), speeds[k + 1]), major, operating)
}

/// The peaks of one probe that its grid does not show: two criticals closer than about two grid
/// steps show as one grid maximum. Near each damped 1X crossing of the Campbell diagram
/// (`crossings`, rpm) that no peak of the probe (`known`, rpm) lies within 2 % of, the response
/// is sampled at ±0.5 % and ±1 %; a maximum among the samples inside them is refined as
/// [`refine_peak`] refines a grid maximum.
fn hidden_peaks(
    p: &ProbeResponse,
    speeds: &[f64],
    crossings: &[f64],
    known: &[f64],
    mut major: impl FnMut(f64) -> crate::Result<f64>,
    operating: Option<(f64, f64)>,
) -> crate::Result<Vec<Peak>> {
    let mut out: Vec<Peak> = Vec::new();
    for &x in crossings {
        if known.iter().chain(out.iter().map(|pk| &pk.speed_rpm)).any(|&s| (s - x).abs() <= 0.02 * x) {
            continue;
        }
        let at: Vec<f64> = [-0.01, -0.005, 0.0, 0.005, 0.01].iter().map(|f| x * (1.0 + f)).collect();
        let amp = at.iter().map(|&s| major(s)).collect::<crate::Result<Vec<f64>>>()?;
        let best = (0..at.len()).max_by(|&a, &b| amp[a].total_cmp(&amp[b])).unwrap_or(0);
        if best == 0 || best == at.len() - 1 {
            continue;
        }
        out.push(refine_between(p.station, speeds, (at[best - 1], (at[best], amp[best]), at[best + 1]), &mut major, operating)?);
    }
    Ok(out)
}

/// The peak of `major(rpm)` inside the bracket `(a, (b, major(b)), c)`, `major(b)` at least
/// the ends', with its half-power points within the grid `speeds` and its margins (module docs).
fn refine_between(
    station: usize,
    speeds: &[f64],
    bracket: (f64, (f64, f64), f64),
    mut major: impl FnMut(f64) -> crate::Result<f64>,
    operating: Option<(f64, f64)>,
) -> crate::Result<Peak> {
    let ((nc, top), _) = crate::root::maximize(&mut major, bracket.0, bracket.1, bracket.2, REFINE_TOL, 200)?;
    let half = top / std::f64::consts::SQRT_2;
    // on each side, steps out from the peak doubling from 0.1 % of its speed until the response
    // is below the half-power level (not past the grid's ends), then the crossing between that
    // speed and the last one above the level: the nearest crossing, whatever the grid
    let (first, last) = (speeds[0], speeds[speeds.len() - 1]);
    let mut side = |dir: f64| -> crate::Result<Option<f64>> {
        let mut above = (nc, top - half);
        let mut h = 1e-3 * nc.max(1.0);
        loop {
            let x = (nc + dir * h).clamp(first, last);
            let fx = major(x)? - half;
            if fx < 0.0 {
                let ((a, b), _) = crate::root::illinois(|x| major(x).map(|m| m - half), (x, fx), above, |a, b| (a - b).abs() <= REFINE_TOL * nc, 200)?;
                return Ok(Some(0.5 * (a + b)));
            }
            if x == first || x == last {
                return Ok(None);
            }
            above = (x, fx);
            h *= 2.0;
        }
    };
    let n1 = side(-1.0)?;
    let n2 = side(1.0)?;
    let (af, hp) = match (n1, n2) {
        (Some(a), Some(b)) if b > a => (Some(nc / (b - a)), Some([a, b])),
        _ => (None, None),
    };
    let (sm, req) = margins(nc, af, operating);
    Ok(Peak { station, speed_rpm: nc, major_axis: top, amplification_factor: af, half_power_rpm: hp, separation_margin_pct: sm, required_margin_pct: req })
}

/// The separation margin of a peak at `nc` rpm from the operating range, and the margin API 684
/// asks of its amplification factor (module docs), both in %.
fn margins(nc: f64, af: Option<f64>, operating: Option<(f64, f64)>) -> (Option<f64>, Option<f64>) {
    let Some((lo, hi)) = operating else { return (None, None) };
    let sm = if nc < lo {
        100.0 * (lo - nc) / lo
    } else if nc > hi {
        100.0 * (nc - hi) / hi
    } else {
        0.0
    };
    let req = af.map(|af| {
        if af < 2.5 {
            0.0
        } else {
            let base = 17.0 * (1.0 - 1.0 / (af - 1.5));
            if nc > hi { 10.0 + base } else { base }
        }
    });
    (Some(sm), req)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single-degree-of-freedom resonance on a coarse grid (50 rpm steps, wider than the
    /// peak's 40 rpm half-power width): the refined peak is the exact maximum of
    /// r²/√((1 − r²)² + (2ζr)²), at r = 1/√(1 − 2ζ²), of height 1/(2ζ√(1 − ζ²)), and the
    /// half-power factor equals Q = 1/(2ζ) to the usual O(ζ) (the half-power width of |H| is 2ζω_n
    /// for small ζ).
    #[test]
    fn a_peak_between_grid_speeds_is_refined() {
        let zeta = 0.02;
        let amp_at = |s: f64| {
            let r = s / 1000.0;
            r * r / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
        };
        let speeds: Vec<f64> = (0..=60).map(|k| 500.0 + k as f64 * 50.0 + 17.0).collect();
        let amp: Vec<f64> = speeds.iter().map(|&s| amp_at(s)).collect();
        let ks = grid_maxima(&amp);
        assert_eq!(ks.len(), 1);
        let p = refine_peak(1, &speeds, &amp, ks[0], |s| Ok(amp_at(s)), Some((1200.0, 1400.0))).unwrap();
        let nc = 1000.0 / (1.0 - 2.0 * zeta * zeta).sqrt();
        assert!((p.speed_rpm - nc).abs() < 1e-4, "{}", p.speed_rpm);
        let top = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
        assert!((p.major_axis - top).abs() < 1e-9 * top, "{} {top}", p.major_axis);
        // the half-power points are where the amplitude is the peak's 1/√2
        let [n1, n2] = p.half_power_rpm.unwrap();
        for n in [n1, n2] {
            assert!((amp_at(n) - top / std::f64::consts::SQRT_2).abs() < 1e-6 * top, "{n}");
        }
        let af = p.amplification_factor.unwrap();
        assert!((af - 1.0 / (2.0 * zeta)).abs() < 0.03 / (2.0 * zeta), "{af}");
        // 1000 rpm below a 1200 rpm minimum operating speed: 16.7 %; API asks 17(1 − 1/(25 − 1.5)) = 16.3 %
        let sm = p.separation_margin_pct.unwrap();
        assert!((sm - 100.0 * (1200.0 - p.speed_rpm) / 1200.0).abs() < 1e-12, "{sm}");
        let req = p.required_margin_pct.unwrap();
        assert!((req - 17.0 * (1.0 - 1.0 / (af - 1.5))).abs() < 1e-12);
    }
}
