//! Reading a model file (TOML). The format is documented in `docs/model-format.md`.
//!
//! Parsing happens in two steps: serde reads the file into spanned raw structs (unknown keys,
//! wrong types and missing fields are refused there, with toml's position), then
//! [`build`] checks the physics (positive lengths, ID < OD, existing stations, increasing speed
//! tables, …) and converts to SI. Every error names the file, line and column and what would be
//! valid.

use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use toml::Spanned;

use crate::element::{BeamTheory, Layer, Material, Section};
use crate::error::{InputError, SourceMap};
use crate::model::{Connection, ConnectionKind, Disk, Element, Model, Node, Shaft, Tie, AXES};
use crate::table::{Extrapolation, SpeedTable};
use crate::units::{Quantity as Q, UnitSystem, G0};

type S<T> = Spanned<T>;

/// A coefficient in a file: one number, or one number per entry of `speeds_rpm`.
#[derive(Clone, Debug)]
pub enum Coef {
    Scalar(f64),
    Array(Vec<f64>),
}

impl<'de> Deserialize<'de> for Coef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Coef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or an array of numbers with one entry per speed in speeds_rpm")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Coef, E> {
                Ok(Coef::Scalar(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Coef, E> {
                Ok(Coef::Scalar(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Coef, E> {
                Ok(Coef::Scalar(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<Coef, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = a.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Coef::Array(v))
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileIn {
    units: S<String>,
    title: Option<String>,
    #[serde(default)]
    material: Vec<S<MaterialIn>>,
    #[serde(default)]
    shaft: Vec<S<ShaftIn>>,
    #[serde(default)]
    disk: Vec<S<DiskIn>>,
    #[serde(default)]
    bearing: Vec<S<BearingIn>>,
    #[serde(default)]
    support: Vec<S<SupportIn>>,
    #[serde(default)]
    connection: Vec<S<GeneralIn>>,
    #[serde(default)]
    interface: Vec<S<InterfaceIn>>,
    #[serde(default)]
    tie: Vec<S<TieIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialIn {
    name: S<String>,
    density: Option<S<f64>>,
    weight_density: Option<S<f64>>,
    e: S<f64>,
    g: Option<S<f64>>,
    nu: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShaftIn {
    name: Option<String>,
    start: Option<S<f64>>,
    spin_ratio: Option<S<f64>>,
    beam: Option<S<String>>,
    rotating_damping: Option<S<f64>>,
    loss_factor: Option<S<f64>>,
    #[serde(default)]
    element: Vec<S<ElementIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ElementIn {
    length: S<f64>,
    od: Option<S<f64>>,
    id: Option<S<f64>>,
    od_left: Option<S<f64>>,
    od_right: Option<S<f64>>,
    id_left: Option<S<f64>>,
    id_right: Option<S<f64>>,
    material: S<String>,
    subelements: Option<S<i64>>,
    repeat: Option<S<i64>>,
    #[serde(default)]
    layer: Vec<S<LayerIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerIn {
    od: S<f64>,
    id: S<f64>,
    material: S<String>,
    stiffness: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DiskIn {
    station: S<i64>,
    mass: Option<S<f64>>,
    weight: Option<S<f64>>,
    ip: Option<S<f64>>,
    id: Option<S<f64>>,
    od: Option<S<f64>>,
    bore: Option<S<f64>>,
    width: Option<S<f64>>,
    material: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BearingIn {
    id: Option<S<String>>,
    stations: S<Vec<i64>>,
    speeds_rpm: Option<S<Vec<f64>>>,
    extrapolate: Option<S<String>>,
    kxx: Option<S<Coef>>,
    kxy: Option<S<Coef>>,
    kyx: Option<S<Coef>>,
    kyy: Option<S<Coef>>,
    cxx: Option<S<Coef>>,
    cxy: Option<S<Coef>>,
    cyx: Option<S<Coef>>,
    cyy: Option<S<Coef>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportIn {
    id: Option<S<String>>,
    station: S<i64>,
    kx: Option<S<f64>>,
    ky: Option<S<f64>>,
    cx: Option<S<f64>>,
    cy: Option<S<f64>>,
    mass: Option<S<f64>>,
    mx: Option<S<f64>>,
    my: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GeneralIn {
    id: Option<S<String>>,
    stations: S<Vec<i64>>,
    speeds_rpm: Option<S<Vec<f64>>>,
    extrapolate: Option<S<String>>,
    k: Option<S<BTreeMap<String, S<Coef>>>>,
    c: Option<S<BTreeMap<String, S<Coef>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InterfaceIn {
    id: Option<S<String>>,
    stations: S<Vec<i64>>,
    model: Option<S<String>>,
    moment_stiffness: Option<S<f64>>,
    moment_damping: Option<S<f64>>,
    hysteretic_damping: Option<S<f64>>,
    translational_stiffness: Option<S<f64>>,
    translational_damping: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TieIn {
    stations: S<Vec<i64>>,
}

/// Read and validate a model file.
pub fn load(path: &Path) -> Result<Model, InputError> {
    let text = std::fs::read_to_string(path).map_err(|e| InputError {
        file: path.to_path_buf(),
        line: 0,
        col: 0,
        message: format!("cannot read the model file: {e}"),
    })?;
    parse(path, &text)
}

/// Parse and validate a model from text (`path` names it in errors).
pub fn parse(path: &Path, text: &str) -> Result<Model, InputError> {
    let map = SourceMap::new(path, text);
    let raw: FileIn = toml::from_str(text).map_err(|e| {
        let pos = e.span().map(|s| s.start).unwrap_or(0);
        let msg = e.message().trim().to_string();
        let hint = if msg.contains("unknown field") { " (see docs/model-format.md for the keys of each table)" } else { "" };
        map.error(pos, format!("{msg}{hint}"))
    })?;
    let shaft_spans: Vec<usize> = raw.shaft.iter().map(|s| s.span().start).collect();
    let model = Builder { map: &map, units: UnitSystem::Si, materials: Vec::new() }.build(raw)?;
    let sys = crate::assembly::System::new(&model).map_err(|e| map.whole(e.to_string()))?;
    if let Some(r) = crate::assembly::unconstrained_mode(&sys) {
        let sh = &model.shafts[r.shaft];
        return Err(map.error(
            shaft_spans[r.shaft],
            format!(
                "the model has an unconstrained rigid-body mode: shaft '{}' (stations {}..{}) can move freely in {} (largest at station {}); add a bearing, support, connection or tie that holds it",
                sh.name, sh.stations.0, sh.stations.1, r.direction, r.station
            ),
        ));
    }
    Ok(model)
}

struct Builder<'a> {
    map: &'a SourceMap,
    units: UnitSystem,
    materials: Vec<Material>,
}

impl Builder<'_> {
    fn err<T>(&self, span: std::ops::Range<usize>, msg: impl Into<String>) -> Result<T, InputError> {
        Err(self.map.error(span.start, msg))
    }

    /// A positive value converted to SI.
    fn positive(&self, v: &S<f64>, field: &str, q: Q) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if !(x > 0.0) || !x.is_finite() {
            return self.err(v.span(), format!("{field} = {x}: must be a positive number"));
        }
        Ok(x * self.units.to_si(q))
    }

    /// A non-negative value converted to SI.
    fn nonneg(&self, v: &S<f64>, field: &str, q: Q) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if !(x >= 0.0) || !x.is_finite() {
            return self.err(v.span(), format!("{field} = {x}: must be zero or positive"));
        }
        Ok(x * self.units.to_si(q))
    }

    fn finite(&self, v: &S<f64>, field: &str, q: Q) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return self.err(v.span(), format!("{field} = {x}: must be a finite number"));
        }
        Ok(x * self.units.to_si(q))
    }

    /// Mass density from `density` or `weight_density` (one of them), SI; zero allowed when
    /// `massless_ok`.
    fn density(&self, d: &Option<S<f64>>, w: &Option<S<f64>>, whole: std::ops::Range<usize>, what: &str, massless_ok: bool) -> Result<f64, InputError> {
        let conv = |v: &S<f64>, f: &str, q: Q| if massless_ok { self.nonneg(v, f, q) } else { self.positive(v, f, q) };
        match (d, w) {
            (Some(d), None) => conv(d, "density", Q::Density),
            (None, Some(w)) => Ok(conv(w, "weight_density", Q::WeightDensity)? / G0),
            (Some(d), Some(_)) => self.err(d.span(), "give either density or weight_density, not both"),
            (None, None) => self.err(whole, format!("{what} needs density (mass per volume) or weight_density (force per volume)")),
        }
    }

    /// An optional non-negative value, 0 when absent.
    fn opt_nonneg(&self, v: &Option<S<f64>>, field: &str, q: Q) -> Result<f64, InputError> {
        match v {
            Some(x) => self.nonneg(x, field, q),
            None => Ok(0.0),
        }
    }

    fn material(&self, name: &S<String>) -> Result<Material, InputError> {
        match self.materials.iter().find(|m| &m.name == name.get_ref()) {
            Some(m) => Ok(m.clone()),
            None => {
                let known: Vec<&str> = self.materials.iter().map(|m| m.name.as_str()).collect();
                self.err(
                    name.span(),
                    format!("material = \"{}\" is not defined; defined materials: [{}]", name.get_ref(), known.join(", ")),
                )
            }
        }
    }

    fn build(mut self, raw: FileIn) -> Result<Model, InputError> {
        self.units = match raw.units.get_ref().as_str() {
            "si" => UnitSystem::Si,
            "us" => UnitSystem::Us,
            other => return self.err(raw.units.span(), format!("units = \"{other}\": valid values are \"si\" and \"us\"")),
        };
        for m in &raw.material {
            let mat = self.build_material(m)?;
            if self.materials.iter().any(|x| x.name == mat.name) {
                return self.err(m.get_ref().name.span(), format!("material \"{}\" is defined twice", mat.name));
            }
            self.materials.push(mat);
        }
        if raw.shaft.is_empty() {
            return Err(self.map.whole("the model has no [[shaft]]; a model needs at least one shaft with elements"));
        }
        let mut model = Model {
            title: raw.title.clone().unwrap_or_default(),
            units: self.units,
            shafts: Vec::new(),
            nodes: Vec::new(),
            station_node: Vec::new(),
            elements: Vec::new(),
            disks: Vec::new(),
            connections: Vec::new(),
            ties: Vec::new(),
        };
        for (k, sh) in raw.shaft.iter().enumerate() {
            self.build_shaft(k, sh, &mut model)?;
        }
        for d in &raw.disk {
            let disk = self.build_disk(d, &model)?;
            model.disks.push(disk);
        }
        let mut ids: Vec<(String, std::ops::Range<usize>)> = Vec::new();
        for b in &raw.bearing {
            let c = self.build_bearing(b, &model, model.connections.len())?;
            self.push_connection(&mut model, &mut ids, c, b.span())?;
        }
        for s in &raw.support {
            let c = self.build_support(s, &model, model.connections.len())?;
            self.push_connection(&mut model, &mut ids, c, s.span())?;
        }
        for g in &raw.connection {
            let c = self.build_general(g, &model, model.connections.len())?;
            self.push_connection(&mut model, &mut ids, c, g.span())?;
        }
        for f in &raw.interface {
            let c = self.build_interface(f, &model, model.connections.len())?;
            self.push_connection(&mut model, &mut ids, c, f.span())?;
        }
        for t in &raw.tie {
            let (i, j) = self.station_pair(&t.get_ref().stations, &model, true)?;
            model.ties.push(Tie { i, j });
        }
        Ok(model)
    }

    fn push_connection(
        &self,
        model: &mut Model,
        ids: &mut Vec<(String, std::ops::Range<usize>)>,
        c: Connection,
        span: std::ops::Range<usize>,
    ) -> Result<(), InputError> {
        if let Some((_, first)) = ids.iter().find(|(id, _)| *id == c.id) {
            let (l, _) = self.map.line_col(first.start);
            return self.err(span, format!("connection id \"{}\" is used twice (first on line {l}); ids must be unique", c.id));
        }
        ids.push((c.id.clone(), span));
        model.connections.push(c);
        Ok(())
    }

    fn build_material(&self, m: &S<MaterialIn>) -> Result<Material, InputError> {
        let r = m.get_ref();
        // zero is allowed: a massless element (e.g. a stiff foundation frame whose inertia is
        // in its supports) is handled exactly by the solver's condensation
        let rho = self.density(&r.density, &r.weight_density, m.span(), &format!("material \"{}\"", r.name.get_ref()), true)?;
        let e = self.positive(&r.e, "e", Q::Stress)?;
        let g = match (&r.g, &r.nu) {
            (Some(g), None) => {
                let g = self.positive(g, "g", Q::Stress)?;
                let nu = e / (2.0 * g) - 1.0;
                if !(nu > -1.0 && nu < 0.5) {
                    return self.err(r.g.as_ref().unwrap().span(), format!("g gives Poisson's ratio E/(2G) − 1 = {nu:.4}, outside (−1, 0.5)"));
                }
                g
            }
            (None, Some(nu)) => {
                let n = *nu.get_ref();
                if !(n > -1.0 && n < 0.5) {
                    return self.err(nu.span(), format!("nu = {n}: Poisson's ratio must lie in (−1, 0.5)"));
                }
                e / (2.0 * (1.0 + n))
            }
            (Some(g), Some(_)) => return self.err(g.span(), "give either g or nu, not both"),
            (None, None) => return self.err(m.span(), format!("material \"{}\" needs g (shear modulus) or nu (Poisson's ratio)", r.name.get_ref())),
        };
        Ok(Material { name: r.name.get_ref().clone(), rho, e, g })
    }

    fn build_shaft(&self, k: usize, sh: &S<ShaftIn>, model: &mut Model) -> Result<(), InputError> {
        let r = sh.get_ref();
        let start = match &r.start {
            Some(s) => self.finite(s, "start", Q::Length)?,
            None => 0.0,
        };
        let spin_ratio = match &r.spin_ratio {
            Some(s) => {
                let x = *s.get_ref();
                if !x.is_finite() {
                    return self.err(s.span(), format!("spin_ratio = {x}: must be a finite number (1 rotor, 0 non-rotating)"));
                }
                x
            }
            None => 1.0,
        };
        let theory = match &r.beam {
            None => BeamTheory::Timoshenko,
            Some(b) => match b.get_ref().as_str() {
                "timoshenko" => BeamTheory::Timoshenko,
                "euler-bernoulli" => BeamTheory::EulerBernoulli,
                other => return self.err(b.span(), format!("beam = \"{other}\": valid values are \"timoshenko\" and \"euler-bernoulli\"")),
            },
        };
        let rotating_damping = match &r.rotating_damping {
            Some(b) => {
                let x = *b.get_ref();
                if !(x >= 0.0) {
                    return self.err(b.span(), format!("rotating_damping = {x}: must be zero or positive (seconds; C_r = β K_e)"));
                }
                x
            }
            None => 0.0,
        };
        let loss_factor = match &r.loss_factor {
            Some(b) => {
                let x = *b.get_ref();
                if !(x >= 0.0 && x.is_finite()) {
                    return self.err(b.span(), format!("loss_factor = {x}: must be zero or positive (the material's hysteretic loss factor η)"));
                }
                x
            }
            None => 0.0,
        };
        if r.element.is_empty() {
            return self.err(sh.span(), "a [[shaft]] needs at least one [[shaft.element]]");
        }
        let name = r.name.clone().unwrap_or_else(|| format!("shaft {}", k + 1));
        let first_station = model.station_node.len() + 1;
        let mut z = start;
        let push_node = |model: &mut Model, z: f64, station: bool| -> usize {
            let s = if station { Some(model.station_node.len() + 1) } else { None };
            model.nodes.push(Node { z, shaft: k, station: s });
            let n = model.nodes.len() - 1;
            if station {
                model.station_node.push(n);
            }
            n
        };
        let mut left = push_node(model, z, true);
        for el in &r.element {
            let e = el.get_ref();
            let length = self.positive(&e.length, "length", Q::Length)?;
            let od = self.diameters(el, &e.od, &e.od_left, &e.od_right, "od", true)?;
            let id = self.diameters(el, &e.id, &e.id_left, &e.id_right, "id", false)?;
            for (end, o, i) in [("left", od.0, id.0), ("right", od.1, id.1)] {
                if i >= o {
                    return self.err(el.span(), format!("inner diameter {} ≥ outer diameter {} at the {end} end; id must be smaller than od", i / self.units.to_si(Q::Length), o / self.units.to_si(Q::Length)));
                }
            }
            let mat = self.material(&e.material)?;
            let sub = self.count(&e.subelements, "subelements")?;
            let repeat = self.count(&e.repeat, "repeat")?;
            let mut layers = vec![Layer { od: od.0, id: id.0, material: mat.clone(), stiffness: true }];
            let mut layer_od: f64 = od.0.max(od.1);
            for ly in &e.layer {
                let l = ly.get_ref();
                let lo = self.positive(&l.od, "od", Q::Length)?;
                let li = self.nonneg(&l.id, "id", Q::Length)?;
                if li >= lo {
                    return self.err(l.id.span(), "layer id must be smaller than its od");
                }
                layers.push(Layer { od: lo, id: li, material: self.material(&l.material)?, stiffness: l.stiffness.unwrap_or(true) });
                layer_od = layer_od.max(lo);
            }
            for _ in 0..repeat {
                for s in 0..sub {
                    let t0 = s as f64 / sub as f64;
                    let t1 = (s + 1) as f64 / sub as f64;
                    let lerp = |p: (f64, f64), t: f64| p.0 + t * (p.1 - p.0);
                    let mut section = Section::of_layer((lerp(od, t0), lerp(od, t1)), (lerp(id, t0), lerp(id, t1)), &mat, true);
                    for ly in &layers[1..] {
                        section = section.add(Section::of_layer((ly.od, ly.od), (ly.id, ly.id), &ly.material, ly.stiffness));
                    }
                    z += length / sub as f64;
                    let right = push_node(model, z, s + 1 == sub);
                    model.elements.push(Element {
                        shaft: k,
                        left,
                        right,
                        length: length / sub as f64,
                        section,
                        od: (lerp(od, t0), lerp(od, t1)),
                        id: (lerp(id, t0), lerp(id, t1)),
                        layer_od,
                    });
                    left = right;
                }
            }
        }
        model.shafts.push(Shaft { name, spin_ratio, theory, rotating_damping, loss_factor, stations: (first_station, model.station_node.len()) });
        Ok(())
    }

    fn count(&self, v: &Option<S<i64>>, field: &str) -> Result<usize, InputError> {
        match v {
            None => Ok(1),
            Some(n) => {
                let x = *n.get_ref();
                if !(1..=10_000).contains(&x) {
                    return self.err(n.span(), format!("{field} = {x}: must be an integer from 1 to 10000"));
                }
                Ok(x as usize)
            }
        }
    }

    /// Diameters at the left and right end from `od` (uniform) or `od_left`/`od_right`.
    fn diameters(
        &self,
        el: &S<ElementIn>,
        uniform: &Option<S<f64>>,
        l: &Option<S<f64>>,
        r: &Option<S<f64>>,
        name: &str,
        required: bool,
    ) -> Result<(f64, f64), InputError> {
        let conv = |v: &S<f64>, f: &str| if required { self.positive(v, f, Q::Length) } else { self.nonneg(v, f, Q::Length) };
        match (uniform, l, r) {
            (Some(u), None, None) => {
                let x = conv(u, name)?;
                Ok((x, x))
            }
            (None, Some(a), Some(b)) => Ok((conv(a, &format!("{name}_left"))?, conv(b, &format!("{name}_right"))?)),
            (None, None, None) if !required => Ok((0.0, 0.0)),
            (Some(u), _, _) => self.err(u.span(), format!("give either {name} (uniform) or both {name}_left and {name}_right (tapered), not both forms")),
            _ => self.err(el.span(), format!("element needs {name} (uniform) or both {name}_left and {name}_right (tapered)")),
        }
    }

    fn station(&self, v: i64, span: std::ops::Range<usize>, model: &Model, ground_ok: bool) -> Result<usize, InputError> {
        let n = model.n_stations() as i64;
        let lo = if ground_ok { 0 } else { 1 };
        if v < lo || v > n {
            let valid = if ground_ok { format!("0 (ground) or 1..{n}") } else { format!("1..{n}") };
            return self.err(span, format!("station {v} does not exist; valid stations are {valid}"));
        }
        Ok(v as usize)
    }

    fn station_pair(&self, st: &S<Vec<i64>>, model: &Model, tie: bool) -> Result<(usize, usize), InputError> {
        let v = st.get_ref();
        if v.len() != 2 {
            return self.err(st.span(), format!("stations needs exactly two station numbers [i, j] (j = 0 for ground), got {}", v.len()));
        }
        let i = self.station(v[0], st.span(), model, false)?;
        let j = self.station(v[1], st.span(), model, true)?;
        if i == j {
            let what = if tie { "tie" } else { "connection" };
            return self.err(st.span(), format!("a {what} from station {i} to itself; give two different stations"));
        }
        Ok((i, j))
    }

    fn build_disk(&self, d: &S<DiskIn>, model: &Model) -> Result<Disk, InputError> {
        let r = d.get_ref();
        let station = self.station(*r.station.get_ref(), r.station.span(), model, false)?;
        let geometric = r.od.is_some() || r.width.is_some() || r.material.is_some() || r.bore.is_some();
        if geometric {
            if r.mass.is_some() || r.weight.is_some() || r.ip.is_some() || r.id.is_some() {
                return self.err(d.span(), "give a disk either by geometry (od, bore, width, material) or by inertia (mass or weight, ip, id), not both");
            }
            let (Some(od), Some(w), Some(mat)) = (&r.od, &r.width, &r.material) else {
                return self.err(d.span(), "a disk by geometry needs od, width and material (bore is optional, default 0)");
            };
            let od_v = self.positive(od, "od", Q::Length)?;
            let w_v = self.positive(w, "width", Q::Length)?;
            let bore = match &r.bore {
                Some(b) => self.nonneg(b, "bore", Q::Length)?,
                None => 0.0,
            };
            if bore >= od_v {
                return self.err(r.bore.as_ref().unwrap().span(), "bore must be smaller than od");
            }
            let m = self.material(mat)?;
            // m = ρ π (D² − d²)/4 w, Ip = m (D² + d²)/8, Id = Ip/2 + m w²/12
            let mass = m.rho * std::f64::consts::PI * (od_v * od_v - bore * bore) / 4.0 * w_v;
            let ip = mass * (od_v * od_v + bore * bore) / 8.0;
            let id = ip / 2.0 + mass * w_v * w_v / 12.0;
            return Ok(Disk { station, mass, ip, id, od: Some(od_v), width: Some(w_v) });
        }
        let mass = match (&r.mass, &r.weight) {
            (Some(m), None) => self.nonneg(m, "mass", Q::Mass)?,
            (None, Some(w)) => self.nonneg(w, "weight", Q::Force)? / G0,
            (Some(m), Some(_)) => return self.err(m.span(), "give either mass or weight, not both"),
            (None, None) => 0.0,
        };
        let ip = match &r.ip {
            Some(v) => self.nonneg(v, "ip", Q::Inertia)?,
            None => 0.0,
        };
        let id = match &r.id {
            Some(v) => self.nonneg(v, "id", Q::Inertia)?,
            None => 0.0,
        };
        if mass == 0.0 && ip == 0.0 && id == 0.0 {
            return self.err(d.span(), "disk has no mass, ip or id; give at least one, or geometry (od, width, material)");
        }
        Ok(Disk { station, mass, ip, id, od: None, width: None })
    }

    fn extrapolation(&self, v: &Option<S<String>>) -> Result<Extrapolation, InputError> {
        match v {
            None => Ok(Extrapolation::Error),
            Some(s) => match s.get_ref().as_str() {
                "error" => Ok(Extrapolation::Error),
                "hold" => Ok(Extrapolation::Hold),
                o => self.err(s.span(), format!("extrapolate = \"{o}\": valid values are \"error\" (default) and \"hold\"")),
            },
        }
    }

    fn speeds(&self, v: &Option<S<Vec<f64>>>) -> Result<Option<Vec<f64>>, InputError> {
        let Some(s) = v else { return Ok(None) };
        let x = s.get_ref();
        if x.is_empty() {
            return self.err(s.span(), "speeds_rpm is empty; give at least one speed");
        }
        for w in x.windows(2) {
            if !(w[1] > w[0]) {
                return self.err(s.span(), format!("speeds_rpm must be strictly increasing ({} is followed by {})", w[0], w[1]));
            }
        }
        if x.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return self.err(s.span(), "speeds_rpm must be finite and non-negative");
        }
        Ok(Some(x.clone()))
    }

    fn table(&self, c: &S<Coef>, name: &str, speeds: &Option<Vec<f64>>, q: Q) -> Result<SpeedTable, InputError> {
        let f = self.units.to_si(q);
        match c.get_ref() {
            Coef::Scalar(v) => {
                if !v.is_finite() {
                    return self.err(c.span(), format!("{name} = {v}: must be finite"));
                }
                Ok(SpeedTable::Constant(v * f))
            }
            Coef::Array(vals) => {
                let Some(sp) = speeds else {
                    return self.err(c.span(), format!("{name} is a table but the connection has no speeds_rpm; add speeds_rpm = [...] or give one number"));
                };
                if vals.len() != sp.len() {
                    return self.err(c.span(), format!("{name} has {} values but speeds_rpm has {}; give one value per speed", vals.len(), sp.len()));
                }
                if vals.iter().any(|v| !v.is_finite()) {
                    return self.err(c.span(), format!("{name}: every value must be finite"));
                }
                Ok(SpeedTable::Table { speeds_rpm: sp.clone(), values: vals.iter().map(|v| v * f).collect() })
            }
        }
    }

    fn conn_id(&self, id: &Option<S<String>>, kind: &str, n: usize) -> String {
        id.as_ref().map(|s| s.get_ref().clone()).unwrap_or_else(|| format!("{kind}{}", n + 1))
    }

    fn build_bearing(&self, b: &S<BearingIn>, model: &Model, n: usize) -> Result<Connection, InputError> {
        let r = b.get_ref();
        let (i, j) = self.station_pair(&r.stations, model, false)?;
        let mut c = Connection::new(&self.conn_id(&r.id, "bearing", n), ConnectionKind::Bearing, i, j);
        c.extrapolation = self.extrapolation(&r.extrapolate)?;
        let sp = self.speeds(&r.speeds_rpm)?;
        let entries = [
            (&r.kxx, "kxx", 0, 0, true),
            (&r.kxy, "kxy", 0, 1, true),
            (&r.kyx, "kyx", 1, 0, true),
            (&r.kyy, "kyy", 1, 1, true),
            (&r.cxx, "cxx", 0, 0, false),
            (&r.cxy, "cxy", 0, 1, false),
            (&r.cyx, "cyx", 1, 0, false),
            (&r.cyy, "cyy", 1, 1, false),
        ];
        for (v, name, a, bb, is_k) in entries {
            if let Some(v) = v {
                let t = self.table(v, name, &sp, if is_k { Q::Stiffness } else { Q::Damping })?;
                if is_k { c.k[a][bb] = Some(t) } else { c.c[a][bb] = Some(t) }
            }
        }
        Ok(c)
    }

    fn build_support(&self, s: &S<SupportIn>, model: &Model, n: usize) -> Result<Connection, InputError> {
        let r = s.get_ref();
        let i = self.station(*r.station.get_ref(), r.station.span(), model, false)?;
        let mut c = Connection::new(&self.conn_id(&r.id, "support", n), ConnectionKind::Support, i, 0);
        let val = |v: &Option<S<f64>>, name: &str, q: Q| self.opt_nonneg(v, name, q);
        c.k[0][0] = Some(SpeedTable::Constant(val(&r.kx, "kx", Q::Stiffness)?));
        c.k[1][1] = Some(SpeedTable::Constant(val(&r.ky, "ky", Q::Stiffness)?));
        c.c[0][0] = Some(SpeedTable::Constant(val(&r.cx, "cx", Q::Damping)?));
        c.c[1][1] = Some(SpeedTable::Constant(val(&r.cy, "cy", Q::Damping)?));
        c.mass = match (&r.mass, &r.mx, &r.my) {
            (Some(m), None, None) => {
                let m = self.nonneg(m, "mass", Q::Mass)?;
                (m, m)
            }
            (None, mx, my) => (val(mx, "mx", Q::Mass)?, val(my, "my", Q::Mass)?),
            (Some(m), _, _) => return self.err(m.span(), "give either mass (both directions) or mx and my, not both"),
        };
        Ok(c)
    }

    fn build_general(&self, g: &S<GeneralIn>, model: &Model, n: usize) -> Result<Connection, InputError> {
        let r = g.get_ref();
        let (i, j) = self.station_pair(&r.stations, model, false)?;
        let mut c = Connection::new(&self.conn_id(&r.id, "connection", n), ConnectionKind::Connection, i, j);
        c.extrapolation = self.extrapolation(&r.extrapolate)?;
        let sp = self.speeds(&r.speeds_rpm)?;
        for (tab, is_k) in [(&r.k, true), (&r.c, false)] {
            let Some(tab) = tab else { continue };
            for (key, v) in tab.get_ref() {
                let Some((a, b)) = split_axes(key) else {
                    let valid: Vec<String> = AXES.iter().flat_map(|a| AXES.iter().map(move |b| format!("{a}{b}"))).collect();
                    return self.err(v.span(), format!("unknown coefficient \"{key}\"; valid keys are {}", valid.join(", ")));
                };
                // units: translation rows/cols give force/length, rotation rows and cols moment/rad,
                // mixed ones force/rad (= moment/length)
                let q = match (a < 2, b < 2, is_k) {
                    (true, true, true) => Q::Stiffness,
                    (false, false, true) => Q::MomentStiffness,
                    (_, _, true) => Q::CouplingStiffness,
                    (true, true, false) => Q::Damping,
                    (false, false, false) => Q::MomentDamping,
                    (_, _, false) => Q::CouplingDamping,
                };
                let name = format!("{}.{key}", if is_k { "k" } else { "c" });
                let t = self.table(v, &name, &sp, q)?;
                if is_k { c.k[a][b] = Some(t) } else { c.c[a][b] = Some(t) }
            }
        }
        Ok(c)
    }

    fn build_interface(&self, f: &S<InterfaceIn>, model: &Model, n: usize) -> Result<Connection, InputError> {
        let r = f.get_ref();
        let (i, j) = self.station_pair(&r.stations, model, false)?;
        let hysteretic = match r.model.as_ref().map(|m| (m, m.get_ref().as_str())) {
            None | Some((_, "viscous")) => false,
            Some((_, "hysteretic")) => true,
            Some((m, "coulomb")) => {
                return self.err(m.span(), "model = \"coulomb\": the Coulomb interface is nonlinear (physics.md §4) and needs the time-domain solver; the linear analyses take \"viscous\" or \"hysteretic\"");
            }
            Some((m, o)) => return self.err(m.span(), format!("model = \"{o}\": valid values are \"viscous\" (default) and \"hysteretic\"")),
        };
        match (hysteretic, &r.moment_damping, &r.hysteretic_damping) {
            (false, None, _) => return self.err(f.span(), "a viscous interface needs moment_damping (moment·time/rad)"),
            (false, Some(_), Some(h)) => return self.err(h.span(), "hysteretic_damping belongs to model = \"hysteretic\"; a viscous interface takes moment_damping"),
            (true, _, None) => return self.err(f.span(), "a hysteretic interface needs hysteretic_damping (moment/rad, seed eq. 48–51)"),
            (true, Some(d), Some(_)) => return self.err(d.span(), "a hysteretic interface takes hysteretic_damping, not moment_damping"),
            _ => {}
        }
        let mut c = Connection::new(&self.conn_id(&r.id, "interface", n), ConnectionKind::Interface, i, j);
        let val = |v: &Option<S<f64>>, name: &str, q: Q| self.opt_nonneg(v, name, q);
        let kt = val(&r.translational_stiffness, "translational_stiffness", Q::Stiffness)?;
        let ct = val(&r.translational_damping, "translational_damping", Q::Damping)?;
        let km = val(&r.moment_stiffness, "moment_stiffness", Q::MomentStiffness)?;
        let cm = self.opt_nonneg(&r.moment_damping, "moment_damping", Q::MomentDamping)?;
        c.hysteretic_moment_damping = self.opt_nonneg(&r.hysteretic_damping, "hysteretic_damping", Q::MomentStiffness)?;
        for a in 0..2 {
            c.k[a][a] = Some(SpeedTable::Constant(kt));
            c.c[a][a] = Some(SpeedTable::Constant(ct));
            c.k[a + 2][a + 2] = Some(SpeedTable::Constant(km));
            c.c[a + 2][a + 2] = Some(SpeedTable::Constant(cm));
        }
        c.rotating_moment_damping = cm;
        Ok(c)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FitFileIn {
    units: S<String>,
    title: Option<String>,
    plane: Option<S<String>>,
    #[serde(default)]
    ring: Vec<S<RingIn>>,
    #[serde(default)]
    interface: Vec<S<FitInterfaceIn>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RingIn {
    name: Option<String>,
    inner_radius: S<f64>,
    outer_radius: S<f64>,
    e: S<f64>,
    nu: S<f64>,
    density: Option<S<f64>>,
    weight_density: Option<S<f64>>,
    #[serde(rename = "yield")]
    yield_stress: S<f64>,
    length: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaperIn {
    taper: S<f64>,
    s: S<f64>,
    d: S<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FitInterfaceIn {
    interference: Option<S<f64>>,
    tapered_sleeve: Option<S<TaperIn>>,
    friction: Option<S<f64>>,
    contact_length: Option<S<f64>>,
}

/// A fit file (`whirl fit`): rings from the inside out and their interfaces, see
/// `docs/fit-format.md`. Returns the model (SI), its unit system and title.
pub fn load_fit(path: &Path) -> Result<(crate::fit::FitModel, UnitSystem, String), InputError> {
    let text = std::fs::read_to_string(path).map_err(|e| InputError { file: path.to_path_buf(), line: 0, col: 0, message: format!("cannot read the fit file: {e}") })?;
    parse_fit(path, &text)
}

pub fn parse_fit(path: &Path, text: &str) -> Result<(crate::fit::FitModel, UnitSystem, String), InputError> {
    use crate::fit::{FitModel, Interface, Plane, Ring};
    let map = SourceMap::new(path, text);
    let raw: FitFileIn = toml::from_str(text).map_err(|e| map.error(e.span().map(|s| s.start).unwrap_or(0), e.message().trim().to_string()))?;
    let mut b = Builder { map: &map, units: UnitSystem::Si, materials: Vec::new() };
    b.units = match raw.units.get_ref().as_str() {
        "si" => UnitSystem::Si,
        "us" => UnitSystem::Us,
        o => return b.err(raw.units.span(), format!("units = \"{o}\": valid values are \"si\" and \"us\"")),
    };
    let plane = match &raw.plane {
        None => Plane::Stress,
        Some(p) => match p.get_ref().as_str() {
            "stress" => Plane::Stress,
            "strain" => Plane::Strain,
            o => return b.err(p.span(), format!("plane = \"{o}\": valid values are \"stress\" (thin disks, default) and \"strain\" (long cylinders)")),
        },
    };
    if raw.ring.len() < 2 {
        return Err(map.whole(format!("a fit needs at least two [[ring]] (from the inside out), found {}", raw.ring.len())));
    }
    let mut rings = Vec::new();
    for (k, r) in raw.ring.iter().enumerate() {
        let x = r.get_ref();
        let ri = b.nonneg(&x.inner_radius, "inner_radius", Q::Length)?;
        let ro = b.positive(&x.outer_radius, "outer_radius", Q::Length)?;
        if ri >= ro {
            return b.err(x.inner_radius.span(), "inner_radius must be smaller than outer_radius");
        }
        if ri == 0.0 && k > 0 {
            return b.err(x.inner_radius.span(), "only the innermost ring may be solid (inner_radius = 0); rings go from the inside out");
        }
        let e = b.positive(&x.e, "e", Q::Stress)?;
        let nu = *x.nu.get_ref();
        if !(nu > -1.0 && nu < 0.5) {
            return b.err(x.nu.span(), format!("nu = {nu}: Poisson's ratio must lie in (−1, 0.5)"));
        }
        let rho = b.density(&x.density, &x.weight_density, r.span(), "a ring", false)?;
        let yield_stress = b.positive(&x.yield_stress, "yield", Q::Stress)?;
        let length = match &x.length {
            Some(l) => Some(b.positive(l, "length", Q::Length)?),
            None => None,
        };
        rings.push(Ring { name: x.name.clone().unwrap_or_else(|| format!("ring {}", k + 1)), inner_radius: ri, outer_radius: ro, e, nu, rho, yield_stress, length });
    }
    if raw.interface.len() != rings.len() - 1 {
        return Err(map.whole(format!("{} rings need {} [[interface]] tables (one between each pair, inside out), found {}", rings.len(), rings.len() - 1, raw.interface.len())));
    }
    let mut interfaces = Vec::new();
    for (k, f) in raw.interface.iter().enumerate() {
        let x = f.get_ref();
        let (ro, ri) = (rings[k].outer_radius, rings[k + 1].inner_radius);
        if (ro - ri).abs() > 1e-3 * ro {
            let l = b.units.to_si(Q::Length);
            return b.err(raw.ring[k + 1].get_ref().inner_radius.span(), format!(
                "ring {} (inner_radius {}) does not touch ring {} (outer_radius {}): nominal radii must agree within 0.1 %; give the fit as interference",
                k + 2, ri / l, k + 1, ro / l));
        }
        let delta = match (&x.interference, &x.tapered_sleeve) {
            (Some(d), None) => {
                let v = *d.get_ref();
                if v < 0.0 {
                    return b.err(d.span(), format!("interference = {v}: a radial interference must be zero or positive (a clearance is not a fit)"));
                }
                b.nonneg(d, "interference", Q::Length)?
            }
            (None, Some(t)) => {
                let t = t.get_ref();
                let taper = *t.taper.get_ref();
                let d = crate::fit::tapered_sleeve(taper, *t.s.get_ref(), *t.d.get_ref());
                if !(d >= 0.0) {
                    return b.err(t.d.span(), format!("the tapered-sleeve fit (T/2)(S − D) = {d} is negative; D must not exceed S"));
                }
                d * b.units.to_si(Q::Length)
            }
            (Some(d), Some(_)) => return b.err(d.span(), "give either interference or tapered_sleeve, not both"),
            (None, None) => return b.err(f.span(), "an interface needs interference (radial) or tapered_sleeve = { taper, s, d }"),
        };
        let friction = match &x.friction {
            Some(m) => {
                let v = *m.get_ref();
                if !(v >= 0.0 && v.is_finite()) {
                    return b.err(m.span(), format!("friction = {v}: a friction coefficient must be zero or positive"));
                }
                Some(v)
            }
            None => None,
        };
        let contact_length = match &x.contact_length {
            Some(l) => Some(b.positive(l, "contact_length", Q::Length)?),
            None => None,
        };
        interfaces.push(Interface { interference: delta, friction, contact_length });
    }
    Ok((FitModel { rings, interfaces, plane }, b.units, raw.title.unwrap_or_default()))
}

/// Split a seed-style coefficient key like `axay` into axis indices (x, y, ax, ay).
fn split_axes(key: &str) -> Option<(usize, usize)> {
    for (a, na) in AXES.iter().enumerate() {
        if let Some(rest) = key.strip_prefix(na) {
            if let Some(b) = AXES.iter().position(|nb| *nb == rest) {
                return Some((a, b));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_keys() {
        assert_eq!(split_axes("xx"), Some((0, 0)));
        assert_eq!(split_axes("axay"), Some((2, 3)));
        assert_eq!(split_axes("ayx"), Some((3, 0)));
        assert_eq!(split_axes("xay"), Some((0, 3)));
        assert_eq!(split_axes("az"), None);
    }
}
