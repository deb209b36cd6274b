//! Building a model in code. The model-file reader ([`crate::io::model_file`]) builds through
//! this too, after converting the file's units to SI, so there is one way to make a [`Model`].
//!
//! Everything here is SI (m, kg, N, s, rad). Shafts are added in order and their elements one
//! after another; stations are numbered 1, 2, … across shafts in that order (station 0 is
//! ground), as in the model file.
//!
//! A Jeffcott rotor — a massless shaft of stiffness `k` carrying a disk, on rigid bearings, with
//! rotating (internal) damping `c_i` and external damping `c_e` at the disk — becomes unstable at
//! `ω_n (1 + c_e/c_i)` (Jafri 2007, ch. III; Friswell et al. 2010, ch. 3). Built here with a
//! massless Euler–Bernoulli shaft clamped at both ends (rigid ties to ground), of material
//! damping `C_r = β K_e`, and a damper to ground at the disk:
//!
//! ```
//! use whirl::model::{BeamTheory, DiskSpec, ElementSpec, Material, ModelBuilder, ShaftSpec};
//! use whirl::model::law::Tabulated;
//! use whirl::analysis::threshold::{threshold, ThresholdSettings};
//!
//! // a massless steel shaft, 2 × 0.5 m, diameter 0.04 m
//! let steel = Material::new("steel", 0.0, 2.0e11, 0.3);
//! let beta = 2e-4; // rotating damping C_r = β K_e, s
//! let mut b = ModelBuilder::new("Jeffcott rotor");
//! b.shaft(ShaftSpec { rotating_damping: beta, theory: BeamTheory::EulerBernoulli, ..ShaftSpec::rotating("rotor") });
//! b.element(ElementSpec { repeat: 2, ..ElementSpec::tube(0.5, 0.04, 0.0, &steel) }).unwrap();
//! let (m, c_e) = (20.0, 150.0);
//! b.disk(2, DiskSpec::point_mass(m)).unwrap();
//! b.tie(1, 0).unwrap();
//! b.tie(3, 0).unwrap();
//! b.bearing("damper", 2, 0, Tabulated::isotropic(0.0, c_e)).unwrap();

//! let model = b.build().unwrap();
//!
//! // the analytic answer: k = 192 EI / L³ (clamped span, load at mid-span), c_i = β k
//! let ei = 2.0e11 * std::f64::consts::PI * 0.04f64.powi(4) / 64.0;
//! let k = 192.0 * ei / 1.0f64.powi(3);
//! let wn = (k / m).sqrt();
//! let expected_rpm = wn * (1.0 + c_e / (beta * k)) * 30.0 / std::f64::consts::PI;
//!
//! let sys = whirl::assembly::System::checked(&model).unwrap();
//! let t = threshold(&sys, &ThresholdSettings::new(0.0, 2.0 * expected_rpm)).unwrap();
//! let got = t.threshold_rpm.unwrap();
//! assert!((got - expected_rpm).abs() < 1e-4 * expected_rpm, "{got} vs {expected_rpm}");
//! ```

use std::sync::Arc;

use super::beam::{BeamEffects, BeamTheory, Layer, Material, Section};
use super::connection::{Connection, ConnectionKind};
use super::law::{ConnectionLaw, Tabulated};
use super::{Disk, Element, Model, Node, Shaft, Tie};
use crate::error::Error;
use crate::units::UnitSystem;

/// A new shaft.
#[derive(Clone, Debug)]
pub struct ShaftSpec {
    /// its name (for messages and plots)
    pub name: String,
    /// axial position of its first station, m
    pub start: f64,
    /// spin / reference speed: 1 for the rotor, 0 for a foundation or casing
    pub spin_ratio: f64,
    /// Timoshenko or Euler–Bernoulli
    pub theory: BeamTheory,
    /// viscous rotating damping β, s (`C_r = β K_e`)
    pub rotating_damping: f64,
    /// hysteretic loss factor η of the material
    pub loss_factor: f64,
}

impl ShaftSpec {
    /// A rotating Timoshenko shaft (spin ratio 1) starting at z = 0, without material damping.
    pub fn rotating(name: &str) -> ShaftSpec {
        ShaftSpec { name: name.to_string(), start: 0.0, spin_ratio: 1.0, theory: BeamTheory::Timoshenko, rotating_damping: 0.0, loss_factor: 0.0 }
    }

    /// A non-rotating shaft (a foundation or casing).
    pub fn stationary(name: &str) -> ShaftSpec {
        ShaftSpec { spin_ratio: 0.0, ..ShaftSpec::rotating(name) }
    }
}

/// An extra concentric layer of an element (a sleeve, a hub).
#[derive(Clone, Debug)]
pub struct LayerSpec {
    /// outer and inner diameter, m
    pub od: f64,
    /// inner diameter, m
    pub bore: f64,
    /// its material
    pub material: Material,
    /// whether it adds bending and shear stiffness (it always adds mass and inertia)
    pub stiffness: bool,
}

/// One element of a shaft (or `repeat` equal ones), possibly tapered and subdivided.
#[derive(Clone, Debug)]
pub struct ElementSpec {
    /// length, m
    pub length: f64,
    /// outer diameter at the left and right ends, m
    pub od: (f64, f64),
    /// bore (inner diameter) at the left and right ends, m
    pub bore: (f64, f64),
    /// its material
    pub material: Material,
    /// finite elements per element; they add nodes but no station numbers
    pub subelements: usize,
    /// how many times the element is repeated (each adds a station)
    pub repeat: usize,
    /// extra concentric layers
    pub layers: Vec<LayerSpec>,
    /// its own beam theory (`None`: its shaft's)
    pub theory: Option<BeamTheory>,
    /// whether its rotary inertia is in the mass matrix
    pub rotary_inertia: bool,
    /// whether its gyroscopic moments are in
    pub gyroscopic: bool,
    /// constant axial force, N, tension positive
    pub axial_force: f64,
    /// its own proportional damping (fixed frame)
    pub rayleigh: super::Rayleigh,
}

impl ElementSpec {
    /// A uniform tube.
    pub fn tube(length: f64, od: f64, bore: f64, material: &Material) -> ElementSpec {
        ElementSpec {
            length,
            od: (od, od),
            bore: (bore, bore),
            material: material.clone(),
            subelements: 1,
            repeat: 1,
            layers: Vec::new(),
            theory: None,
            rotary_inertia: true,
            gyroscopic: true,
            axial_force: 0.0,
            rayleigh: Default::default(),
        }
    }
}

/// A rigid disk.
#[derive(Clone, Debug)]
pub struct DiskSpec {
    /// kg
    pub mass: f64,
    /// polar and transverse (diametral) moments of inertia, kg·m²
    pub ip: f64,
    /// transverse (diametral) moment of inertia, kg·m²
    pub it: f64,
    /// outer diameter and width, m, if known (for plots)
    pub od: Option<f64>,
    /// width, m, if known (for plots)
    pub width: Option<f64>,
}

impl DiskSpec {
    /// A point mass without rotary inertia.
    pub fn point_mass(mass: f64) -> DiskSpec {
        DiskSpec { mass, ip: 0.0, it: 0.0, od: None, width: None }
    }

    /// A solid disk (a tube) of outer diameter `od`, bore `bore` and axial width `width` (m):
    /// `m = ρ π (D² − d²) w / 4`, `Ip = m (D² + d²)/8`, `It = Ip/2 + m w²/12`.
    pub fn by_geometry(od: f64, bore: f64, width: f64, material: &Material) -> DiskSpec {
        let mass = material.rho * std::f64::consts::PI * (od * od - bore * bore) / 4.0 * width;
        let ip = mass * (od * od + bore * bore) / 8.0;
        DiskSpec { mass, ip, it: ip / 2.0 + mass * width * width / 12.0, od: Some(od), width: Some(width) }
    }
}

/// Builds a [`Model`] step by step (see the module docs for an example).
pub struct ModelBuilder {
    model: Model,
}

fn invalid(item: impl Into<String>, problem: impl Into<String>) -> Error {
    Error::InvalidModel { item: item.into(), problem: problem.into() }
}

impl ModelBuilder {
    /// An empty SI model.
    pub fn new(title: &str) -> ModelBuilder {
        ModelBuilder {
            model: Model {
                title: title.to_string(),
                units: UnitSystem::Si,
                shafts: Vec::new(),
                nodes: Vec::new(),
                station_node: Vec::new(),
                elements: Vec::new(),
                disks: Vec::new(),
                connections: Vec::new(),
                ties: Vec::new(),
                notes: Vec::new(),
                rayleigh: Default::default(),
            },
        }
    }

    /// Proportional (Rayleigh) damping `α M + β K` of the structure ([`super::Rayleigh`]).
    pub fn rayleigh(&mut self, alpha: f64, beta: f64) -> &mut Self {
        self.model.rayleigh = super::Rayleigh { alpha, beta };
        self
    }

    /// The unit system results are shown in (the model itself stays SI).
    pub fn units(&mut self, u: UnitSystem) -> &mut Self {
        self.model.units = u;
        self
    }

    /// A note every result of the model carries (e.g. a deprecated key in its file).
    pub fn note(&mut self, text: impl Into<String>) -> &mut Self {
        self.model.notes.push(text.into());
        self
    }

    /// Number of stations so far.
    pub fn n_stations(&self) -> usize {
        self.model.station_node.len()
    }

    /// Start a new shaft; its first station is numbered next. Returns that station number.
    pub fn shaft(&mut self, spec: ShaftSpec) -> usize {
        let k = self.model.shafts.len();
        let first = self.push_node(spec.start, k, true);
        let st = self.model.nodes[first].station.unwrap_or(0);
        self.model.shafts.push(Shaft {
            name: spec.name,
            spin_ratio: spec.spin_ratio,
            theory: spec.theory,
            rotating_damping: spec.rotating_damping,
            loss_factor: spec.loss_factor,
            stations: (st, st),
        });
        st
    }

    fn push_node(&mut self, z: f64, shaft: usize, station: bool) -> usize {
        let m = &mut self.model;
        let s = if station { Some(m.station_node.len() + 1) } else { None };
        m.nodes.push(Node { z, shaft, station: s });
        let n = m.nodes.len() - 1;
        if station {
            m.station_node.push(n);
        }
        n
    }

    /// Append an element (repeated `spec.repeat` times) to the last shaft. Returns the station
    /// number at its right end.
    pub fn element(&mut self, spec: ElementSpec) -> crate::Result<usize> {
        let Some(k) = self.model.shafts.len().checked_sub(1) else {
            return Err(invalid("element", "add a shaft before its elements"));
        };
        let item = || format!("element of shaft '{}'", self.model.shafts[k].name);
        let (od, bore) = (spec.od, spec.bore);
        if !(spec.length > 0.0 && spec.length.is_finite()) {
            return Err(invalid(item(), format!("length {} m must be a positive number", spec.length)));
        }
        for (end, o, b) in [("left", od.0, bore.0), ("right", od.1, bore.1)] {
            if !(o > 0.0 && o.is_finite() && b >= 0.0 && b < o) {
                return Err(invalid(item(), format!("at the {end} end od {o} m and bore {b} m need 0 ≤ bore < od")));
            }
        }
        for l in &spec.layers {
            if !(l.od > 0.0 && l.od.is_finite() && l.bore >= 0.0 && l.bore < l.od) {
                return Err(invalid(item(), format!("a layer's od {} m and bore {} m need 0 ≤ bore < od", l.od, l.bore)));
            }
        }
        if !(1..=10_000).contains(&spec.subelements) || !(1..=10_000).contains(&spec.repeat) {
            return Err(invalid(item(), "subelements and repeat must be from 1 to 10000"));
        }
        if !spec.axial_force.is_finite() {
            return Err(invalid(item(), format!("axial force {} N must be a finite number (tension positive)", spec.axial_force)));
        }
        let r = spec.rayleigh;
        if !(r.alpha >= 0.0 && r.alpha.is_finite() && r.beta >= 0.0 && r.beta.is_finite()) {
            return Err(invalid(item(), format!("Rayleigh alpha {} and beta {} must be zero or positive", r.alpha, r.beta)));
        }
        let effects = BeamEffects {
            theory: spec.theory.unwrap_or(self.model.shafts[k].theory),
            rotary_inertia: spec.rotary_inertia,
            gyroscopic: spec.gyroscopic,
            axial_force: spec.axial_force,
        };
        let mat = &spec.material;
        let layers: Vec<Layer> = spec.layers.iter().map(|l| Layer { od: l.od, bore: l.bore, material: l.material.clone(), stiffness: l.stiffness }).collect();
        let layer_od = layers.iter().map(|l| l.od).fold(od.0.max(od.1), f64::max);
        let sub = spec.subelements;
        let mut left = *self.model.nodes.iter().enumerate().rev().find(|(_, n)| n.shaft == k).map(|(i, _)| i).get_or_insert(0);
        let mut z = self.model.nodes[left].z;
        for _ in 0..spec.repeat {
            for s in 0..sub {
                let t0 = s as f64 / sub as f64;
                let t1 = (s + 1) as f64 / sub as f64;
                let lerp = |p: (f64, f64), t: f64| p.0 + t * (p.1 - p.0);
                let (o, b) = ((lerp(od, t0), lerp(od, t1)), (lerp(bore, t0), lerp(bore, t1)));
                let mut section = Section::of_layer(o, b, mat, true);
                for ly in &layers {
                    section = section.with(Section::of_layer((ly.od, ly.od), (ly.bore, ly.bore), &ly.material, ly.stiffness));
                }
                z += spec.length / sub as f64;
                let right = self.push_node(z, k, s + 1 == sub);
                self.model.elements.push(Element {
                    shaft: k,
                    left,
                    right,
                    length: spec.length / sub as f64,
                    section,
                    od: o,
                    bore: b,
                    layer_od,
                    effects,
                    rayleigh: r,
                });
                left = right;
            }
        }
        let last = self.n_stations();
        self.model.shafts[k].stations.1 = last;
        Ok(last)
    }

    fn check_station(&self, s: usize, item: &str, ground_ok: bool) -> crate::Result<()> {
        let n = self.n_stations();
        if (s == 0 && !ground_ok) || s > n {
            let valid = if ground_ok { format!("0 (ground) or 1..{n}") } else { format!("1..{n}") };
            return Err(invalid(item, format!("station {s} does not exist; valid stations are {valid}")));
        }
        Ok(())
    }

    /// The stations so far at axial position `z` (m) within `tol`, each with its shaft's name;
    /// with `shaft`, only that shaft's.
    pub fn stations_at(&self, z: f64, tol: f64, shaft: Option<&str>) -> Vec<(usize, String)> {
        let m = &self.model;
        (1..=self.n_stations())
            .filter(|&s| (m.station_z(s) - z).abs() <= tol)
            .map(|s| (s, m.shafts[m.shaft_of_station(s)].name.clone()))
            .filter(|(_, name)| shaft.is_none_or(|want| want == name))
            .collect()
    }

    /// The station so far nearest axial position `z` (m), on `shaft` when given, with its
    /// position.
    pub fn nearest_station(&self, z: f64, shaft: Option<&str>) -> Option<(usize, f64)> {
        let m = &self.model;
        (1..=self.n_stations())
            .filter(|&s| shaft.is_none_or(|want| m.shafts[m.shaft_of_station(s)].name == want))
            .map(|s| (s, m.station_z(s)))
            .min_by(|a, b| (a.1 - z).abs().total_cmp(&(b.1 - z).abs()))
    }

    /// A rigid disk at `station`.
    pub fn disk(&mut self, station: usize, d: DiskSpec) -> crate::Result<&mut Self> {
        self.check_station(station, "disk", false)?;
        if ![d.mass, d.ip, d.it].iter().all(|v| *v >= 0.0 && v.is_finite()) {
            return Err(invalid(format!("disk at station {station}"), "mass, ip and it must be zero or positive"));
        }
        self.model.disks.push(Disk { station, mass: d.mass, ip: d.ip, it: d.it, od: d.od, width: d.width });
        Ok(self)
    }

    /// Any connection. Its name must be new and its stations must exist.
    pub fn connection(&mut self, c: Connection) -> crate::Result<&mut Self> {
        let item = format!("{} '{}'", c.kind.as_str(), c.name);
        if self.model.connections.iter().any(|o| o.name == c.name) {
            return Err(invalid(item, "the name is used twice; connection names must be unique"));
        }
        self.check_station(c.i, &item, false)?;
        self.check_station(c.j, &item, true)?;
        if c.i == c.j {
            return Err(invalid(item, format!("connects station {} to itself", c.i)));
        }
        if !(c.mass.0 >= 0.0 && c.mass.1 >= 0.0 && c.mass.0.is_finite() && c.mass.1.is_finite()) {
            return Err(invalid(item, "a support mass must be zero or positive"));
        }
        self.model.connections.push(c);
        Ok(self)
    }

    /// A connection of `kind` with the given law, no mass, tables refused outside their range.
    pub fn connect(&mut self, name: &str, kind: ConnectionKind, i: usize, j: usize, law: impl ConnectionLaw + 'static) -> crate::Result<&mut Self> {
        self.connection(Connection { law: Arc::new(law), ..Connection::new(name, kind, i, j, Tabulated::default()) })
    }

    /// A bearing between stations i and j (j = 0: ground).
    pub fn bearing(&mut self, name: &str, i: usize, j: usize, law: Tabulated) -> crate::Result<&mut Self> {
        self.connect(name, ConnectionKind::Bearing, i, j, law)
    }

    /// A rigid tie of stations i and j (j = 0 clamps station i).
    pub fn tie(&mut self, i: usize, j: usize) -> crate::Result<&mut Self> {
        self.check_station(i, "tie", false)?;
        self.check_station(j, "tie", true)?;
        if i == j {
            return Err(invalid("tie", format!("ties station {i} to itself")));
        }
        self.model.ties.push(Tie { i, j });
        Ok(self)
    }

    /// The finished model, after the model-level check (at least one shaft with elements). That
    /// nothing floats needs the assembled stiffness: [`crate::assembly::System::checked`], which
    /// the model-file reader applies.
    pub fn build(self) -> crate::Result<Model> {
        let m = self.model;
        if m.elements.is_empty() {
            return Err(invalid("model", "it has no shaft with elements"));
        }
        Ok(m)
    }
}
