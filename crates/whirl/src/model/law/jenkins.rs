//! The 2-D Jenkins element — an elastic spring in series with a Coulomb slider, in the
//! interface's rotating frame — that the stick–slip and micro-slip laws are made of (theory
//! manual §4.4): its steady moments on a circle, its step along a straight path, and the frame rotations
//! and translational part an interface's time-domain force shares.

use super::{ForceTangent, interface_coefficients};

/// The steady moments of a 2-D Jenkins element (spring `k`, slider limit `ms`) whose deflection
/// runs on a circle of radius `a` (stick–slip module docs): `(radial, tangential)`, the in-phase part
/// `k a` and 0 while stuck (`k a ≤ ms`), `ms a_s/a` and `ms √(1 − (a_s/a)²)` slipping.
pub(super) fn circle_moments(k: f64, ms: f64, a: f64) -> (f64, f64) {
    if k * a <= ms {
        return (k * a, 0.0);
    }
    let r = ms / (k * a);
    (ms * r, ms * (1.0 - r * r).sqrt())
}

/// One step of a 2-D Jenkins element (spring `k`, slider limit `ms`) along the straight path
/// from the deflection `x0` of the last accepted step to `x`, from its slider position `slider`
/// there (module docs): the moment `k e`, the slider's new position and the tangent `∂M/∂x`.
///
/// The step is exact for the straight path. With `e = x − s` the spring's stretch and
/// `a_s = ms/k`, the element sticks while `|e| < a_s`: along the path `e = e₀ + τ d`
/// (`d = x − x0`, τ from 0 to 1) until `|e| = a_s` at the root τ* of
/// `|d|² τ² + 2 (e₀·d) τ + |e₀|² − a_s² = 0`. From there it slips: `|e| = a_s` and the slider
/// moves along e, so that e turns towards the path's direction d̂ as a tractrix,
/// `tan(ψ/2) = tan(ψ*/2) e^{−ℓ/a_s}` with ψ the angle from d̂ to e and ℓ the path length slipped,
/// `ℓ = (1 − τ*) |d|`. A curved path (a circle in the rotating frame) taken as its chords is
/// then second order in the step (a radial return, `e = a_s (x − s)/|x − s|`, putting the
/// whole step's slip at its end, would be first order: its slider lags the path by half a step).
/// A stretch beyond a limit that has fallen since the last step (a heated fit) slips onto it
/// at the start of the step.
pub(super) fn jenkins_step(k: f64, ms: f64, x0: [f64; 2], x: [f64; 2], slider: [f64; 2]) -> ([f64; 2], [f64; 2], [[f64; 2]; 2]) {
    if !(ms > 0.0) {
        // a limit of zero (a fit that has lost contact) holds nothing: the slider follows
        return ([0.0; 2], x, [[0.0; 2]; 2]);
    }
    let a_s = ms / k;
    let a2 = a_s * a_s;
    let mut e0 = [x0[0] - slider[0], x0[1] - slider[1]];
    let len0 = e0[0] * e0[0] + e0[1] * e0[1];
    let e_end = [x[0] - slider[0], x[1] - slider[1]];
    // stuck all the way (the stick circle is convex: both ends inside, the path is)
    if len0 <= a2 && e_end[0] * e_end[0] + e_end[1] * e_end[1] <= a2 {
        return ([k * e_end[0], k * e_end[1]], slider, [[k, 0.0], [0.0, k]]);
    }
    let d = [x[0] - x0[0], x[1] - x0[1]];
    if len0 > a2 {
        let len0 = len0.sqrt();
        e0 = [a_s * e0[0] / len0, a_s * e0[1] / len0];
        if d == [0.0, 0.0] {
            // no motion: the slip onto the fallen limit alone, its tangent the radial return's
            let n = [e0[0] / a_s, e0[1] / a_s];
            let t = [[k * (1.0 - n[0] * n[0]), -k * n[0] * n[1]], [-k * n[0] * n[1], k * (1.0 - n[1] * n[1])]];
            return ([k * e0[0], k * e0[1]], [x[0] - e0[0], x[1] - e0[1]], t);
        }
        let e_end = [e0[0] + d[0], e0[1] + d[1]];
        if e_end[0].hypot(e_end[1]) <= a_s {
            return ([k * e_end[0], k * e_end[1]], [x[0] - e_end[0], x[1] - e_end[1]], [[k, 0.0], [0.0, k]]);
        }
    }
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let dd = dot(d, d);
    let rho = dd.sqrt();
    // the exit from the stick circle (|e₀| ≤ a_s: the root τ* ≥ 0; the end is outside: τ* < 1)
    let (b, c) = (dot(e0, d), (dot(e0, e0) - a_s * a_s).min(0.0));
    let tau = ((-b + (b * b - dd * c).max(0.0).sqrt()) / dd).clamp(0.0, 1.0);
    let es = [e0[0] + tau * d[0], e0[1] + tau * d[1]];
    let esd = dot(es, d).max(1e-300 * dd);
    // the angle ψ* from d̂ to e* and its half-angle tangent, decayed over the slipped length
    let (sn, cs) = (cross(d, es), dot(d, es));
    let half = sn / (cs + sn.hypot(cs)).max(1e-300);
    let slipped = (1.0 - tau) * rho;
    let decay = (-slipped / a_s).exp();
    let t1 = half * decay;
    let (c1, s1) = ((1.0 - t1 * t1) / (1.0 + t1 * t1), 2.0 * t1 / (1.0 + t1 * t1));
    let u = [d[0] / rho, d[1] / rho];
    let perp = [-u[1], u[0]];
    let e = [a_s * (c1 * u[0] + s1 * perp[0]), a_s * (c1 * u[1] + s1 * perp[1])];
    // the tangent ∂e/∂x = ∂e/∂d: τ* moves by −τ* e*·δd/(e*·d), e* by τ* δd + d δτ*
    let grad_tau = [-tau * es[0] / esd, -tau * es[1] / esd];
    // de*/dd as columns j: τ e_j + d ∂τ/∂d_j
    let des = |j: usize| -> [f64; 2] {
        let ej = if j == 0 { [1.0, 0.0] } else { [0.0, 1.0] };
        [tau * ej[0] + d[0] * grad_tau[j], tau * ej[1] + d[1] * grad_tau[j]]
    };
    let mut tangent = [[0.0; 2]; 2];
    for j in 0..2 {
        let ej = if j == 0 { [1.0, 0.0] } else { [0.0, 1.0] };
        let dej = des(j);
        // ψ* = atan2(cross(d, e*), d·e*)
        let dsn = cross(ej, es) + cross(d, dej);
        let dcs = dot(ej, es) + dot(d, dej);
        let dpsi = (cs * dsn - sn * dcs) / (sn * sn + cs * cs).max(1e-300);
        // ℓ = (1 − τ*) |d|
        let dl = -grad_tau[j] * rho + (1.0 - tau) * u[j];
        // t₁ = tan(ψ*/2) e^{−ℓ/a_s}, ψ₁ = 2 atan t₁
        let dt1 = decay * (1.0 + half * half) / 2.0 * dpsi - t1 / a_s * dl;
        let dpsi1 = 2.0 / (1.0 + t1 * t1) * dt1;
        // û moves by (I − ûûᵀ) δd / |d|, ⊥û with it
        let du = [(ej[0] - u[0] * u[j]) / rho, (ej[1] - u[1] * u[j]) / rho];
        let dperp = [-du[1], du[0]];
        // e = a_s (cos ψ₁ û + sin ψ₁ û⊥)
        for i in 0..2 {
            let turn = -s1 * u[i] + c1 * perp[i];
            tangent[i][j] = k * a_s * (turn * dpsi1 + c1 * du[i] + s1 * dperp[i]);
        }
    }
    ([k * e[0], k * e[1]], [x[0] - e[0], x[1] - e[1]], tangent)
}

/// The relative tilt `(θx, θy)` of `d` in the interface's rotating frame, turned by `angle`:
/// `x = R(−φ) θ`.
pub(super) fn to_rotating_frame(angle: f64, d: &[f64; 4]) -> [f64; 2] {
    let (c, s) = (angle.cos(), angle.sin());
    [c * d[2] + s * d[3], -s * d[2] + c * d[3]]
}

/// A tilt moment `m` and its tangent `t` from the rotating frame back to the fixed one,
/// `M = R(φ) m` and `R t Rᵀ`, into the moment rows of `ft`.
pub(super) fn moment_to_fixed_frame(angle: f64, m: [f64; 2], t: [[f64; 2]; 2], ft: &mut ForceTangent) {
    let (c, s) = (angle.cos(), angle.sin());
    ft.force[2] = c * m[0] - s * m[1];
    ft.force[3] = s * m[0] + c * m[1];
    let r = [[c, -s], [s, c]];
    for i in 0..2 {
        for j in 0..2 {
            ft.stiffness[2 + i][2 + j] = (0..2).map(|p| (0..2).map(|q| r[i][p] * t[p][q] * r[j][q]).sum::<f64>()).sum();
        }
    }
}

/// The translational part of an interface's force in a time step: `kt` and `ct` on x and y,
/// the moment rows left to the friction law.
pub(super) fn translational_force(kt: f64, ct: f64, d: &[f64; 4], v: &[f64; 4]) -> ForceTangent {
    let lin = interface_coefficients(kt, ct, 0.0, false);
    let mut ft = ForceTangent { stiffness: lin.k, damping: lin.c, ..Default::default() };
    for a in 0..2 {
        ft.force[a] = lin.k[a][a] * d[a] + lin.c[a][a] * v[a];
    }
    ft
}

#[cfg(test)]
mod tests {
    use super::*;

    const K: f64 = 5.0e3;
    const MS: f64 = 2.0;

    /// A straight path taken in one step or in a thousand gives the same slider: each step is
    /// exact for its piece of the line (stuck, crossing the stick circle, slipping).
    #[test]
    fn a_straight_path_is_exact_in_any_number_of_steps() {
        let a_s = MS / K;
        for (slider, x0, x1) in [
            ([0.0, 0.0], [0.2 * a_s, 0.1 * a_s], [5.0 * a_s, -2.0 * a_s]),
            ([0.3 * a_s, -0.2 * a_s], [0.3 * a_s + 0.6 * a_s, -0.2 * a_s - 0.8 * a_s], [-3.0 * a_s, 4.0 * a_s]),
            ([1.0, 2.0], [1.0 + 0.5 * a_s, 2.0], [1.0 + 0.9 * a_s, 2.0 + 0.1 * a_s]),
        ] {
            let (m1, s1, _) = jenkins_step(K, MS, x0, x1, slider);
            let (mut s, mut x) = (slider, x0);
            let n = 1000;
            let mut m = [0.0; 2];
            for i in 1..=n {
                let f = i as f64 / n as f64;
                let xi = [x0[0] + f * (x1[0] - x0[0]), x0[1] + f * (x1[1] - x0[1])];
                (m, s, _) = jenkins_step(K, MS, x, xi, s);
                x = xi;
            }
            for c in 0..2 {
                assert!((m[c] - m1[c]).abs() <= 1e-10 * MS && (s[c] - s1[c]).abs() <= 1e-10 * a_s, "{m:?} vs {m1:?}, {s:?} vs {s1:?}");
            }
            assert!(m1[0].hypot(m1[1]) <= MS * (1.0 + 1e-12));
        }
    }

    /// A limit that has fallen below the stretch slips the element onto it at the start of the
    /// step: with no motion, onto the circle along the stretch; moving, from there.
    #[test]
    fn a_fallen_limit_slips_onto_the_circle() {
        let (x, slider) = ([3.0e-4, 4.0e-4], [0.0, 0.0]);
        let (m, s, t) = jenkins_step(K, MS, x, x, slider);
        let a_s = MS / K;
        assert!((m[0] - MS * 0.6).abs() <= 1e-12 * MS && (m[1] - MS * 0.8).abs() <= 1e-12 * MS, "{m:?}");
        assert!((s[0] - (x[0] - 0.6 * a_s)).abs() <= 1e-15 && t.iter().flatten().all(|v| v.is_finite()));
        let (m, _, _) = jenkins_step(K, MS, x, [x[0] + 1e-6, x[1]], slider);
        assert!(m.iter().all(|v| v.is_finite()) && m[0].hypot(m[1]) <= MS * (1.0 + 1e-12));
    }

    /// A limit of zero (a fit that has lost contact) holds nothing, without a NaN.
    #[test]
    fn a_zero_limit_holds_nothing() {
        let (m, s, t) = jenkins_step(K, 0.0, [1e-4, 0.0], [2e-4, 1e-4], [0.0, 0.0]);
        assert_eq!(m, [0.0; 2]);
        assert_eq!(s, [2e-4, 1e-4]);
        assert!(t.iter().flatten().all(|v| *v == 0.0));
    }

    /// The tangent `∂M/∂x` against central differences, stuck, slipping from the start and
    /// crossing the stick circle within the step.
    #[test]
    fn the_tangent_is_the_steps_derivative() {
        let a_s = MS / K;
        for (slider, x0, x1) in [
            ([0.0, 0.0], [0.2 * a_s, 0.1 * a_s], [0.5 * a_s, -0.2 * a_s]),
            ([0.0, 0.0], [0.2 * a_s, 0.1 * a_s], [3.0 * a_s, -1.5 * a_s]),
            ([0.3 * a_s, -0.2 * a_s], [0.3 * a_s + 0.6 * a_s, -0.2 * a_s - 0.8 * a_s], [2.0 * a_s, 0.4 * a_s]),
            ([0.0, 0.0], [a_s, 0.0], [1.05 * a_s, 0.3 * a_s]),
        ] {
            let (_, _, t) = jenkins_step(K, MS, x0, x1, slider);
            let h = 1e-6 * a_s;
            for j in 0..2 {
                let (mut xp, mut xm) = (x1, x1);
                xp[j] += h;
                xm[j] -= h;
                let (mp, mm) = (jenkins_step(K, MS, x0, xp, slider).0, jenkins_step(K, MS, x0, xm, slider).0);
                for i in 0..2 {
                    let fd = (mp[i] - mm[i]) / (2.0 * h);
                    assert!((t[i][j] - fd).abs() <= 1e-6 * K, "∂M{i}/∂x{j}: {} vs {fd}", t[i][j]);
                }
            }
        }
    }

    /// A circle of radius a sampled N times a cycle: the steady moments tend to
    /// [`circle_moments`] as N⁻² (the chords' error).
    #[test]
    fn a_sampled_circle_converges_in_the_square_of_the_step() {
        let a_s = MS / K;
        let a = 2.5 * a_s;
        let (_, exact) = circle_moments(K, MS, a);
        let tangential = |n: usize| {
            let (mut s, mut x) = ([0.0, 0.0], [a, 0.0]);
            let mut m = [0.0; 2];
            for i in 1..=20 * n {
                let phi = std::f64::consts::TAU * i as f64 / n as f64;
                let xi = [a * phi.cos(), a * phi.sin()];
                (m, s, _) = jenkins_step(K, MS, x, xi, s);
                x = xi;
            }
            // against the motion (−sin, cos) at the last sample, which is at angle 0
            m[1]
        };
        let (e1, e2) = ((tangential(100) - exact).abs(), (tangential(200) - exact).abs());
        assert!(e1 <= 1e-3 * MS, "{e1:e}");
        let ratio = e1 / e2;
        assert!((3.5..4.5).contains(&ratio), "the error falls by {ratio} when the samples double");
    }
}
