//! The validated rotor model, in SI units: shafts of beam elements, nodes and stations, disks,
//! connections and rigid ties. Built from a file by [`crate::io::model_file`], or in code with
//! [`ModelBuilder`].
//!
//! **Stations** are numbered 1, 2, … consecutively across shafts in input order (element
//! boundaries), as in the dissertation (Jafri 2007) and XLTRC; station 0 is ground. **Nodes** are the finite-element
//! nodes: every station is a node, and sub-elements add nodes that carry no station number.

pub mod beam;
pub mod builder;
pub mod connection;
pub mod law;
pub mod reference;
pub mod table;

pub use beam::{BeamEffects, BeamTheory, Material, Section};
pub use builder::{DiskSpec, ElementSpec, LayerSpec, ModelBuilder, ShaftSpec};
pub use connection::{AXES, Connection, ConnectionKind};
pub use table::{Extrapolation, Interpolation, SpeedTable};

use crate::units::UnitSystem;
use table::Coverage;

/// A shaft: a chain of beam elements spinning at `spin_ratio` × the reference speed.
#[derive(Clone, Debug)]
pub struct Shaft {
    /// its name (for messages and plots)
    pub name: String,
    /// spin speed of this shaft / reference speed (1 rotor, 0 foundation or casing)
    pub spin_ratio: f64,
    /// Timoshenko or Euler–Bernoulli
    pub theory: BeamTheory,
    /// viscous rotating (internal) damping coefficient β, s: `C_r = β K_e` (theory manual §2.3)
    pub rotating_damping: f64,
    /// hysteretic loss factor η of the shaft material: an equivalent viscous rotating damping
    /// `η K_e / |Ω − Ω_s|` at each mode's whirl frequency Ω (theory manual §2.3)
    pub loss_factor: f64,
    /// first and last station numbers
    pub stations: (usize, usize),
}

/// A finite-element node.
#[derive(Clone, Debug)]
pub struct Node {
    /// axial position, m
    pub z: f64,
    /// index of its shaft in [`Model::shafts`]
    pub shaft: usize,
    /// its station number, `None` for a node that a sub-element adds
    pub station: Option<usize>,
}

/// A beam element between two nodes of one shaft.
#[derive(Clone, Debug)]
pub struct Element {
    /// index of its shaft
    pub shaft: usize,
    /// left and right node indices
    pub left: usize,
    /// right node index
    pub right: usize,
    /// length, m
    pub length: f64,
    /// section properties, all layers summed
    pub section: Section,
    /// outer diameter of the main tube at the left and right ends, m (for plots)
    pub od: (f64, f64),
    /// bore (inner diameter) of the main tube at the left and right ends, m (for plots)
    pub bore: (f64, f64),
    /// largest layer OD, m (for plots)
    pub layer_od: f64,
    /// its beam theory, rotary inertia, gyroscopic moments and axial force
    pub effects: BeamEffects,
    /// its own proportional damping `α M_e + β (K_e + K_P)`, fixed frame (ROSS's element
    /// `alpha`, `beta`), beside the structure's [`Model::rayleigh`]
    pub rayleigh: Rayleigh,
}

impl Element {
    /// Its per-plane matrices ([`beam::beam_matrices`] with its own effects).
    pub fn matrices(&self) -> beam::BeamMatrices {
        beam::beam_matrices(&self.section, self.length, &self.effects)
    }
}

/// A rigid disk (point inertia) at a station: `m`, `Ip`, and the transverse (diametral) `It`.
#[derive(Clone, Debug)]
pub struct Disk {
    /// its station
    pub station: usize,
    /// mass, kg
    pub mass: f64,
    /// polar moment of inertia, kg·m²
    pub ip: f64,
    /// transverse (diametral) moment of inertia, kg·m²
    pub it: f64,
    /// outer diameter and width if given by geometry, m (for plots)
    pub od: Option<f64>,
    /// width, m, if given by geometry (for plots)
    pub width: Option<f64>,
}

/// Two stations that move together in translation and rotation (or one station clamped, j = 0).
#[derive(Clone, Debug)]
pub struct Tie {
    /// the stations (j = 0: ground)
    pub i: usize,
    /// the other station, 0 to clamp i
    pub j: usize,
}

/// A complete rotor model, SI.
#[derive(Clone, Debug)]
pub struct Model {
    /// title (for reports and plots)
    pub title: String,
    /// the unit system of its source (results are shown in it; the model itself is SI)
    pub units: UnitSystem,
    /// the shafts, in file order
    pub shafts: Vec<Shaft>,
    /// finite-element nodes, shaft by shaft
    pub nodes: Vec<Node>,
    /// node index of station s at `station_node[s - 1]`
    pub station_node: Vec<usize>,
    /// beam elements
    pub elements: Vec<Element>,
    /// rigid disks
    pub disks: Vec<Disk>,
    /// bearings, supports, connections and interfaces
    pub connections: Vec<Connection>,
    /// rigid ties
    pub ties: Vec<Tie>,
    /// notes from building the model that every result should carry (deprecated keys)
    pub notes: Vec<String>,
    /// proportional (Rayleigh) damping of the structure, non-rotating
    pub rayleigh: Rayleigh,
}

/// Proportional damping `C = α M + β K` of the structure (the beams' stiffness, the disks' and
/// supports' masses; no connection), acting in the fixed frame like ROSS's `alpha` and `beta`:
/// each undamped mode of frequency ω gets `ζ = α/(2ω) + βω/2`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rayleigh {
    /// α, 1/s
    pub alpha: f64,
    /// β, s
    pub beta: f64,
}

impl Model {
    /// Number of stations.
    pub fn n_stations(&self) -> usize {
        self.station_node.len()
    }

    /// Node index of station `s` (1-based).
    pub fn node_of_station(&self, s: usize) -> usize {
        self.station_node[s - 1]
    }

    /// Axial position of station `s`, m.
    pub fn station_z(&self, s: usize) -> f64 {
        self.nodes[self.node_of_station(s)].z
    }

    /// Shaft index of station `s`.
    pub fn shaft_of_station(&self, s: usize) -> usize {
        self.nodes[self.node_of_station(s)].shaft
    }

    /// Find a connection by its name or its stations written `i-j`.
    pub fn find_connection(&self, key: &str) -> Option<usize> {
        self.connections.iter().position(|c| c.name == key).or_else(|| {
            let (a, b) = key.split_once('-')?;
            let (a, b): (usize, usize) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
            self.connections.iter().position(|c| (c.i, c.j) == (a, b) || (c.i, c.j) == (b, a))
        })
    }

    /// The index of the connection called `key` (its name or `i-j`), or the error listing the
    /// model's connections.
    pub fn connection_index(&self, key: &str) -> crate::Result<usize> {
        self.find_connection(key).ok_or_else(|| crate::Error::UnknownConnection {
            key: key.to_string(),
            valid: self.connections.iter().map(|c| format!("{} ({})", c.name, c.stations_label())).collect(),
        })
    }

    /// Check every coefficient table at `rpm` against its connection's extrapolation policy.
    /// Returns the warnings of held tables, or an error for a table whose policy is `error`.
    pub fn check_speed(&self, rpm: f64) -> crate::Result<Vec<String>> {
        let mut warnings = Vec::new();
        for c in &self.connections {
            let spin = crate::units::rpm_to_rad(rpm) * self.shafts[self.shaft_of_station(c.i)].spin_ratio;
            if let Err(problem) = c.law.check(spin) {
                return Err(crate::Error::WrongConnection { connection: c.name.clone(), problem: format!("at {rpm} rpm: {problem}") });
            }
            for (coef, t) in c.law.tables() {
                let cov = t.coverage(rpm);
                if cov == Coverage::Inside {
                    continue;
                }
                let (lo, hi) = t.range().unwrap_or((0.0, 0.0));
                match c.extrapolation {
                    Extrapolation::Error => {
                        return Err(crate::Error::OutsideTable {
                            speed_rpm: rpm,
                            connection: c.name.clone(),
                            kind: c.kind.as_str(),
                            coefficient: coef,
                            range_rpm: (lo, hi),
                        });
                    }
                    Extrapolation::Hold | Extrapolation::Linear => {
                        let end = if cov == Coverage::Below { "first" } else { "last" };
                        let how =
                            if c.extrapolation == Extrapolation::Hold { format!("held at its {end} value") } else { format!("extended along its {end} slope") };
                        let w = format!("{} '{}': {coef} {how} outside {lo}..{hi} rpm", c.kind.as_str(), c.name);
                        if !warnings.contains(&w) {
                            warnings.push(w);
                        }
                    }
                }
            }
        }
        Ok(warnings)
    }

    /// The notes of the whirl tables (`whirl_cpm`) read at the whirl frequency `whirl_cpm` (cpm,
    /// its sign ignored) outside their whirl frequencies: held or extended as their connection's
    /// policy says (a whirl table always has one, the reader checks), added to `notes` once.
    pub fn note_whirl(&self, whirl_cpm: f64, notes: &mut Vec<String>) {
        let w = whirl_cpm.abs();
        for c in &self.connections {
            for (coef, t) in c.law.tables() {
                let Some((lo, hi)) = t.whirl_range() else { continue };
                if (lo..=hi).contains(&w) {
                    continue;
                }
                let how = if c.extrapolation == Extrapolation::Linear { "extended along its end slope" } else { "held at its end value" };
                let note = format!("{} '{}': {coef} {how} outside its whirl frequencies {lo}..{hi} cpm", c.kind.as_str(), c.name);
                if !notes.contains(&note) {
                    notes.push(note);
                }
            }
        }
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

    /// Stations named by an argument (`what`: "probe", "station") that this model has.
    pub fn check_stations(&self, what: &str, stations: &[usize]) -> crate::Result<()> {
        match stations.iter().find(|&&s| s == 0 || s > self.n_stations()) {
            Some(s) => Err(crate::Error::invalid(what, s, format!("a station 1..{}", self.n_stations()))),
            None => Ok(()),
        }
    }

    /// The model with every connection to ground, every non-rotating shaft and everything
    /// attached to one removed: the rotor as hung for a free-free rap test (Jafri 2007, App. B).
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
