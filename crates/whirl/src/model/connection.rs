//! Connections between stations: bearings, supports with mass, general 4×4 connections and
//! shrink-fit interfaces. What a connection does is its [`ConnectionLaw`]; this struct says
//! where it sits and how its speed tables are used outside their range.

use std::sync::Arc;

use super::law::{Coefficients, ConnectionLaw, LinearContext};
use super::table::Extrapolation;

/// What a connection is, for reports and for analyses that treat one kind specially (the
/// critical-speed map sweeps bearings, the threshold reports the slip of interfaces).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ConnectionKind {
    /// a bearing: translational K and C, usually speed tables
    Bearing,
    /// a support to ground with its modal mass (the dissertation's foundation "KCM")
    Support,
    /// a general 4×4 station-to-station connection
    Connection,
    /// friction at a shrink or interference fit
    Interface,
}

impl ConnectionKind {
    /// The model file's table name of this kind (`bearing`, `support`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            ConnectionKind::Bearing => "bearing",
            ConnectionKind::Support => "support",
            ConnectionKind::Connection => "connection",
            ConnectionKind::Interface => "interface",
        }
    }
}

/// Index names of the 4 connection coordinates, in the dissertation's spelling (Kxx … Kayay).
pub const AXES: [&str; 4] = ["x", "y", "ax", "ay"];

/// A station-to-station (or station-to-ground) connection (Jafri 2007, eq. 60): on
/// `Δ = q_i − q_j` over `(x, y, θx, θy)` it applies `−f(Δ, Δ̇)` to `i` and `+f` to `j`, with `f`
/// given by its law.
#[derive(Clone, Debug)]
pub struct Connection {
    /// unique name (`bearing1`, or the `name` of the file)
    pub name: String,
    /// what it is
    pub kind: ConnectionKind,
    /// the stations it joins (j = 0: ground)
    pub i: usize,
    /// 0 for ground
    pub j: usize,
    /// what it does
    pub law: Arc<dyn ConnectionLaw>,
    /// mass added at station i in x and y (a support's modal mass), kg
    pub mass: (f64, f64),
    /// what a speed outside the law's tables means
    pub extrapolation: Extrapolation,
}

impl Connection {
    /// A connection without mass whose tables refuse speeds outside their range.
    pub fn new(name: &str, kind: ConnectionKind, i: usize, j: usize, law: impl ConnectionLaw + 'static) -> Self {
        Connection::new_shared(name, kind, i, j, Arc::new(law))
    }

    /// [`Connection::new`] with a law already shared (as an interface law's builder gives it).
    pub fn new_shared(name: &str, kind: ConnectionKind, i: usize, j: usize, law: Arc<dyn ConnectionLaw>) -> Self {
        Connection { name: name.to_string(), kind, i, j, law, mass: (0.0, 0.0), extrapolation: Extrapolation::Error }
    }

    /// Linear coefficients over `(x, y, θx, θy)` (see [`ConnectionLaw::linear`]). Tables hold
    /// their end values outside their range; call [`crate::Model::check_speed`] first to honour
    /// the policy.
    pub fn coefficients(&self, ctx: &LinearContext) -> Coefficients {
        self.law.linear(ctx)
    }

    /// Label such as `6-14` (or `18-0` for ground).
    pub fn stations_label(&self) -> String {
        format!("{}-{}", self.i, self.j)
    }
}
