//! The 2-D Jenkins element — an elastic spring in series with a Coulomb slider, in the
//! interface's rotating frame — that the stick–slip and micro-slip laws are made of (theory
//! manual §4.4): its steady moments on a circle, its return-map step, and the frame rotations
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

/// One step of a 2-D Jenkins element (spring `k`, slider limit `ms`) at deflection `x` from the
/// slider position `slider` of the last accepted step (module docs, the return map): the moment
/// `k e`, the slider's new position and the tangent `∂M/∂x`.
pub(super) fn jenkins_step(k: f64, ms: f64, x: [f64; 2], slider: [f64; 2]) -> ([f64; 2], [f64; 2], [[f64; 2]; 2]) {
    let e_trial = [x[0] - slider[0], x[1] - slider[1]];
    let len = e_trial[0].hypot(e_trial[1]);
    if k * len <= ms {
        return ([k * e_trial[0], k * e_trial[1]], slider, [[k, 0.0], [0.0, k]]);
    }
    let n = [e_trial[0] / len, e_trial[1] / len];
    let a_s = ms / k;
    let e = [a_s * n[0], a_s * n[1]];
    let g = k * a_s / len;
    ([k * e[0], k * e[1]], [x[0] - e[0], x[1] - e[1]], [[g * (1.0 - n[0] * n[0]), -g * n[0] * n[1]], [-g * n[0] * n[1], g * (1.0 - n[1] * n[1])]])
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
