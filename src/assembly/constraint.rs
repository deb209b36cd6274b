//! The load-time check that nothing floats: a rigid-body mode left unconstrained.

use faer::Mat;

use super::{AssemblyOptions, System};

/// A rigid-body (zero-stiffness) mode found by [`unconstrained_mode`].
#[derive(Clone, Debug)]
pub struct RigidMode {
    /// station (or, for a sub-element node, the nearest station) that moves most
    pub station: usize,
    /// shaft index
    pub shaft: usize,
    /// "x", "y", "θx" or "θy"
    pub direction: &'static str,
}

/// The one rigid-body rule, for the load-time check and the analyses alike: the stiffness at
/// 0 rpm (tables held at their first value) has a rigid-body mode for each singular value of
/// the Jacobi-scaled `D K D`, `D = diag(K)^(−1/2)`, below 1e-12 of the largest (and for each
/// coordinate without any stiffness). Returns how many there are.
pub fn rigid_body_count(sys: &System) -> usize {
    let mats = sys.at(0.0, AssemblyOptions { undamped: true, amplitude: None });
    let n = sys.n;
    let loose = (0..n).filter(|&i| !(mats.k[(i, i)] > 0.0)).count();
    if loose > 0 {
        return loose;
    }
    let d: Vec<f64> = (0..n).map(|i| 1.0 / mats.k[(i, i)].sqrt()).collect();
    let ks = Mat::<f64>::from_fn(n, n, |i, j| d[i] * mats.k[(i, j)] * d[j]);
    let Ok(s) = ks.singular_values() else { return 0 };
    let smax = s.iter().cloned().fold(0.0, f64::max);
    s.iter().filter(|&&x| !(x > 1e-12 * smax)).count()
}

/// Whether the model has a rigid-body mode by the rule of [`rigid_body_count`], and which
/// coordinate moves most in it.
pub fn unconstrained_mode(sys: &System) -> Option<RigidMode> {
    let mats = sys.at(0.0, AssemblyOptions { undamped: true, amplitude: None });
    let n = sys.n;
    let model = sys.model();
    let name = |comp: usize| ["x", "y", "θy", "θx"][comp];
    let describe = |i: usize| {
        let (node, comp) = sys.reduction.labels[i];
        let st = model.nodes[node].station.unwrap_or_else(|| {
            // nearest station on the same shaft
            (1..=model.n_stations())
                .filter(|&s| model.shaft_of_station(s) == model.nodes[node].shaft)
                .min_by(|&a, &b| (model.station_z(a) - model.nodes[node].z).abs().total_cmp(&(model.station_z(b) - model.nodes[node].z).abs()))
                .unwrap_or(1)
        });
        RigidMode { station: st, shaft: model.nodes[node].shaft, direction: name(comp) }
    };
    for i in 0..n {
        if !(mats.k[(i, i)] > 0.0) {
            return Some(describe(i));
        }
    }
    let d: Vec<f64> = (0..n).map(|i| 1.0 / mats.k[(i, i)].sqrt()).collect();
    let ks = Mat::<f64>::from_fn(n, n, |i, j| d[i] * mats.k[(i, j)] * d[j]);
    let svd = ks.svd().ok()?;
    let s = svd.S();
    let (smax, smin) = (s[0], s[n - 1]);
    if smin > 1e-12 * smax {
        return None;
    }
    let v = svd.V();
    let i = (0..n).max_by(|&a, &b| (v[(a, n - 1)] * d[a]).abs().total_cmp(&(v[(b, n - 1)] * d[b]).abs()))?;
    Some(describe(i))
}
