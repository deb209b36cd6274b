//! The validated rotor model, in SI units: shafts of beam elements, nodes and stations, disks,
//! connections and rigid ties. Built from a file by [`crate::input`], or in code.
//!
//! **Stations** are numbered 1, 2, … consecutively across shafts in input order (element
//! boundaries), as in the seed and XLTRC; station 0 is ground. **Nodes** are the finite-element
//! nodes: every station is a node, and sub-elements add nodes that carry no station number.

use crate::element::{BeamTheory, Section};
use crate::table::{Coverage, Extrapolation, SpeedTable};
use crate::units::UnitSystem;

#[derive(Clone, Debug)]
pub struct Shaft {
    pub name: String,
    /// spin speed of this shaft / reference speed (1 rotor, 0 foundation or casing)
    pub spin_ratio: f64,
    pub theory: BeamTheory,
    /// viscous rotating (internal) damping coefficient β, s: C_r = β K_e (physics.md §2)
    pub rotating_damping: f64,
    /// hysteretic loss factor η of the shaft material: an equivalent viscous rotating damping
    /// η K_e / |Ω − Ω_s| at each mode's whirl frequency Ω (physics.md §2)
    pub loss_factor: f64,
    /// first and last station numbers
    pub stations: (usize, usize),
}

#[derive(Clone, Debug)]
pub struct Node {
    /// axial position, m
    pub z: f64,
    pub shaft: usize,
    pub station: Option<usize>,
}

#[derive(Clone, Debug)]
pub struct Element {
    pub shaft: usize,
    pub left: usize,
    pub right: usize,
    pub length: f64,
    pub section: Section,
    /// outer and inner diameter of the main tube at left and right ends (for plots)
    pub od: (f64, f64),
    pub id: (f64, f64),
    /// largest layer OD (for plots), m
    pub layer_od: f64,
}

#[derive(Clone, Debug)]
pub struct Disk {
    pub station: usize,
    pub mass: f64,
    pub ip: f64,
    pub id: f64,
    /// outer diameter and width if given by geometry (for plots)
    pub od: Option<f64>,
    pub width: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ConnectionKind {
    Bearing,
    Support,
    Connection,
    Interface,
}

/// Index names of the 4 connection coordinates, in the seed's spelling (Kxx … Kayay).
pub const AXES: [&str; 4] = ["x", "y", "ax", "ay"];

/// A station-to-station (or station-to-ground) connection, physics.md §3 (seed eq. 60):
/// on `Δ = q_i − q_j` over `(x, y, θx, θy)` it applies `−K(ω)Δ − C(ω)Δ̇` to `i` and the
/// opposite to `j`.
#[derive(Clone, Debug)]
pub struct Connection {
    pub id: String,
    pub kind: ConnectionKind,
    pub i: usize,
    /// 0 for ground
    pub j: usize,
    pub k: [[Option<SpeedTable>; 4]; 4],
    pub c: [[Option<SpeedTable>; 4]; 4],
    /// the viscous interface's moment damping C, N·m·s/rad; generates
    /// `K_θxθy = +C ω_s`, `K_θyθx = −C ω_s` (physics.md §4, seed eq. 17–20) with ω_s the spin of
    /// station i's shaft. (The C terms themselves are in `c`.)
    pub rotating_moment_damping: f64,
    /// the hysteretic interface's C (seed eq. 48–51), N·m/rad: in a linear analysis an
    /// equivalent viscous moment damping C/|Ω − ω_s| at each mode's whirl frequency Ω, with its
    /// cross-coupling
    pub hysteretic_moment_damping: f64,
    /// mass added at station i in x and y (a support's modal mass), kg
    pub mass: (f64, f64),
    pub extrapolation: Extrapolation,
}

impl Connection {
    /// An empty connection of the given kind (all coefficients zero).
    pub fn new(id: &str, kind: ConnectionKind, i: usize, j: usize) -> Self {
        Connection {
            id: id.to_string(),
            kind,
            i,
            j,
            k: Default::default(),
            c: Default::default(),
            rotating_moment_damping: 0.0,
            hysteretic_moment_damping: 0.0,
            mass: (0.0, 0.0),
            extrapolation: Extrapolation::Error,
        }
    }

    /// K and C over `(x, y, θx, θy)` at `rpm`, with the spin `spin_rad` (rad/s) of station i's
    /// shaft for the interface cross-coupling. End values are held outside a table; call
    /// [`Model::check_speed`] first to honour the policy.
    pub fn matrices(&self, rpm: f64, spin_rad: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
        let mut k = [[0.0; 4]; 4];
        let mut c = [[0.0; 4]; 4];
        for a in 0..4 {
            for b in 0..4 {
                if let Some(t) = &self.k[a][b] {
                    k[a][b] = t.at(rpm);
                }
                if let Some(t) = &self.c[a][b] {
                    c[a][b] = t.at(rpm);
                }
            }
        }
        k[2][3] += self.rotating_moment_damping * spin_rad;
        k[3][2] -= self.rotating_moment_damping * spin_rad;
        (k, c)
    }

    /// Label such as `6-14` (or `18-0` for ground).
    pub fn stations_label(&self) -> String {
        format!("{}-{}", self.i, self.j)
    }
}

/// Two stations that move together in translation and rotation (or one station clamped, j = 0).
#[derive(Clone, Debug)]
pub struct Tie {
    pub i: usize,
    pub j: usize,
}

#[derive(Clone, Debug)]
pub struct Model {
    pub title: String,
    pub units: UnitSystem,
    pub shafts: Vec<Shaft>,
    pub nodes: Vec<Node>,
    /// node index of station s at `station_node[s - 1]`
    pub station_node: Vec<usize>,
    pub elements: Vec<Element>,
    pub disks: Vec<Disk>,
    pub connections: Vec<Connection>,
    pub ties: Vec<Tie>,
}

impl Model {
    pub fn n_stations(&self) -> usize {
        self.station_node.len()
    }

    pub fn node_of_station(&self, s: usize) -> usize {
        self.station_node[s - 1]
    }

    pub fn station_z(&self, s: usize) -> f64 {
        self.nodes[self.node_of_station(s)].z
    }

    pub fn shaft_of_station(&self, s: usize) -> usize {
        self.nodes[self.node_of_station(s)].shaft
    }

    /// Find a connection by its `id` or its stations written `i-j`.
    pub fn find_connection(&self, key: &str) -> Option<usize> {
        self.connections.iter().position(|c| c.id == key).or_else(|| {
            let (a, b) = key.split_once('-')?;
            let (a, b): (usize, usize) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
            self.connections.iter().position(|c| (c.i, c.j) == (a, b) || (c.i, c.j) == (b, a))
        })
    }

    /// Check every coefficient table at `rpm` against its connection's extrapolation policy.
    /// Returns the warnings of held tables, or an error for a table whose policy is `error`.
    pub fn check_speed(&self, rpm: f64) -> crate::Result<Vec<String>> {
        let mut warnings = Vec::new();
        for c in &self.connections {
            for (mat, name) in [(&c.k, "k"), (&c.c, "c")] {
                for a in 0..4 {
                    for b in 0..4 {
                        let Some(t) = &mat[a][b] else { continue };
                        let cov = t.coverage(rpm);
                        if cov == Coverage::Inside {
                            continue;
                        }
                        let (lo, hi) = t.range().unwrap_or((0.0, 0.0));
                        let coef = format!("{name}{}{}", AXES[a], AXES[b]);
                        match c.extrapolation {
                            Extrapolation::Error => {
                                return Err(crate::Error::Model(format!(
                                    "speed {rpm} rpm is outside the table of {coef} of {} '{}' ({lo}..{hi} rpm); \
                                     extend the table or set extrapolate = \"hold\" on that connection",
                                    kind_name(c.kind),
                                    c.id
                                )));
                            }
                            Extrapolation::Hold => {
                                let w = format!(
                                    "{} '{}': {coef} held at its {} value outside {lo}..{hi} rpm",
                                    kind_name(c.kind),
                                    c.id,
                                    if cov == Coverage::Below { "first" } else { "last" }
                                );
                                if !warnings.contains(&w) {
                                    warnings.push(w);
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(warnings)
    }

    /// Check a whole speed range (both ends and every table point inside it).
    pub fn check_range(&self, lo: f64, hi: f64) -> crate::Result<Vec<String>> {
        let mut w = self.check_speed(lo)?;
        for x in self.check_speed(hi)? {
            if !w.contains(&x) {
                w.push(x);
            }
        }
        Ok(w)
    }

    /// The model with every connection to ground, every non-rotating shaft and everything
    /// attached to one removed: the rotor as hung for a free-free rap test (seed App. B).
    /// Stations keep their numbers; the nodes of removed shafts keep their place but nothing is
    /// attached to them, so the assembly gives them no degrees of freedom.
    pub fn free_free(&self) -> Model {
        let keep_shaft: Vec<bool> = self.shafts.iter().map(|s| s.spin_ratio != 0.0).collect();
        let keep_station = |s: usize| s != 0 && keep_shaft[self.shaft_of_station(s)];
        let mut m = self.clone();
        m.connections.retain(|c| keep_station(c.i) && keep_station(c.j));
        m.ties.retain(|t| keep_station(t.i) && keep_station(t.j));
        m.disks.retain(|d| keep_station(d.station));
        m.elements.retain(|e| keep_shaft[e.shaft]);
        m
    }
}

pub fn kind_name(k: ConnectionKind) -> &'static str {
    match k {
        ConnectionKind::Bearing => "bearing",
        ConnectionKind::Support => "support",
        ConnectionKind::Connection => "connection",
        ConnectionKind::Interface => "interface",
    }
}
