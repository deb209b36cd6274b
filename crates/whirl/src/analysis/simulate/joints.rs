//! The friction (amplitude-dependent) connections of a run: their forces, their tangents on the
//! few reduced coordinates they touch, and the power they exchange with the rotor.
//!
//! Each connection c adds `g_c = f(Δ, Δ̇, s)` from its law's time-domain contract
//! ([`crate::model::law::ConnectionLaw::force`]) with `Δ = q_i − q_j` its relative motion; its
//! tangents `∂f/∂Δ`, `∂f/∂Δ̇` are gathered on the coordinates `idx` the connections touch, the
//! low-rank part `U B Uᵀ` of the Newton matrix that [`super::alpha`] adds by the
//! Sherman–Morrison–Woodbury identity.

use super::loads::Profile;
use crate::assembly::{Accumulate, System};
use crate::model::Connection;
use crate::model::law::TimeContext;

/// The friction connections of a run (module docs).
pub(super) struct Joints<'a> {
    sys: &'a System,
    profile: Profile,
    /// the connections with their shaft's spin ratio
    conns: Vec<(&'a Connection, f64)>,
    /// the reduced coordinates the connections touch, sorted
    pub idx: Vec<usize>,
    /// `pos[r]`: where reduced coordinate r is in `idx` (`usize::MAX`: not there)
    pos: Vec<usize>,
}

/// A tangent `∂g/∂q` (or `∂g/∂q̇`) restricted to the joints' coordinates, dense `nr × nr`
/// by columns.
pub(super) struct Tangent<'p> {
    pos: &'p [usize],
    nr: usize,
    pub values: &'p mut [f64],
}

impl Accumulate for Tangent<'_> {
    fn accumulate(&mut self, i: usize, j: usize, v: f64) {
        let (a, b) = (self.pos[i], self.pos[j]);
        self.values[a + self.nr * b] += v;
    }
}

impl<'a> Joints<'a> {
    /// The connections of `full` (the whole model) whose law depends on the amplitude, placed
    /// on the coordinates of `sys` (the linear part, which has the same nodes and reduction).
    pub fn new(sys: &'a System, full: &'a crate::model::Model, profile: Profile) -> Joints<'a> {
        let conns: Vec<(&Connection, f64)> =
            full.connections.iter().filter(|c| c.law.amplitude_dependent()).map(|c| (c, full.shafts[full.shaft_of_station(c.i)].spin_ratio)).collect();
        let mut idx = Vec::new();
        for (c, _) in &conns {
            for s in [c.i, c.j] {
                if s == 0 {
                    continue;
                }
                let nd = full.node_of_station(s);
                for k in 0..4 {
                    idx.extend(sys.reduction.map[4 * nd + k].iter().map(|&(r, _)| r));
                }
            }
        }
        idx.sort_unstable();
        idx.dedup();
        let mut pos = vec![usize::MAX; sys.n];
        for (a, &r) in idx.iter().enumerate() {
            pos[r] = a;
        }
        Joints { sys, profile, conns, idx, pos }
    }

    /// Number of friction connections.
    pub fn len(&self) -> usize {
        self.conns.len()
    }

    /// The names of the friction connections, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.conns.iter().map(|(c, _)| c.name.as_str())
    }

    /// The slider states of every connection at rest.
    pub fn rest_states(&self) -> Vec<Vec<f64>> {
        self.conns.iter().map(|(c, _)| vec![0.0; c.law.internal_states()]).collect()
    }

    /// A zero tangent pair over the joints' coordinates (stiffness, damping), `nr × nr` each.
    pub fn zero_tangents(&self) -> (Vec<f64>, Vec<f64>) {
        let nr = self.idx.len();
        (vec![0.0; nr * nr], vec![0.0; nr * nr])
    }

    /// The friction forces at `(q, v)` and time t added to `r` (as they enter the left-hand
    /// side), the states they lead to in `next`, the power `−f·Δ̇` of each connection on the
    /// rotor in `power`, and, when given, their tangents added to `(kt, ct)`.
    #[allow(clippy::too_many_arguments)]
    pub fn eval(
        &self,
        q: &[f64],
        v: &[f64],
        t: f64,
        states: &[Vec<f64>],
        next: &mut [Vec<f64>],
        r: &mut [f64],
        power: &mut [f64],
        tangents: Option<(&mut [f64], &mut [f64])>,
    ) {
        let nr = self.idx.len();
        let (mut kt, mut ct) = match tangents {
            Some((k, c)) => (Some(Tangent { pos: &self.pos, nr, values: k }), Some(Tangent { pos: &self.pos, nr, values: c })),
            None => (None, None),
        };
        let rpm = self.profile.rpm(t);
        for (k, (c, ratio)) in self.conns.iter().enumerate() {
            let ctx = TimeContext { rpm, spin: ratio * self.profile.speed(t), angle: ratio * self.profile.angle(t), time: t };
            let dv = self.sys.relative(v, c.i, c.j);
            let ft = c.law.force(&ctx, &self.sys.relative(q, c.i, c.j), &dv, &states[k], &mut next[k]);
            power[k] = -(0..4).map(|a| ft.force[a] * dv[a]).sum::<f64>();
            self.sys.add_connection_force(r, c.i, c.j, &ft.force);
            if let (Some(kt), Some(ct)) = (kt.as_mut(), ct.as_mut()) {
                self.sys.add_connection_block(kt, c.i, c.j, &ft.stiffness);
                self.sys.add_connection_block(ct, c.i, c.j, &ft.damping);
            }
        }
    }
}
