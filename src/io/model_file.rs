//! Reading a model file (TOML). The format is documented in `docs/model-format.md`.
//!
//! Parsing happens in two steps: serde reads the file into spanned raw structs (unknown keys,
//! wrong types and missing fields are refused there, with toml's position), then each table is
//! checked (positive lengths, bore < OD, existing stations, increasing speed tables, …),
//! converted to SI and handed to the [`ModelBuilder`], so that a model from a file and one built
//! in code are made the same way. Every error names the file, line and column and what would be
//! valid.
//!
//! Renamed keys still work and leave a note in [`Model::notes`]: an element's or layer's `id`
//! (inner diameter) is now `bore` (`id_left`/`id_right`: `bore_left`/`bore_right`), a disk's
//! `id` (diametral inertia) is `it`, and a connection's `id` (its name) is `name`.

use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use toml::Spanned;

use super::num;
use super::source::SourceMap;
use crate::error::InputError;
use crate::model::law::{SlipMoment, Tabulated};
use crate::model::{
    AXES, BeamTheory, Connection, ConnectionKind, DiskSpec, ElementSpec, Extrapolation, LayerSpec, Material, Model, ModelBuilder, ShaftSpec, SpeedTable,
};
use crate::units::{G0, Quantity as Q, UnitSystem};

type S<T> = Spanned<T>;

/// A coefficient in a file: one number, or one number per entry of `speeds_rpm`.
#[derive(Clone, Debug)]
pub enum Coef {
    /// one value for every speed
    Scalar(f64),
    /// one value per entry of `speeds_rpm`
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
    bore: Option<S<f64>>,
    od_left: Option<S<f64>>,
    od_right: Option<S<f64>>,
    bore_left: Option<S<f64>>,
    bore_right: Option<S<f64>>,
    /// deprecated: `bore`
    id: Option<S<f64>>,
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
    bore: Option<S<f64>>,
    /// deprecated: `bore`
    id: Option<S<f64>>,
    material: S<String>,
    stiffness: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DiskIn {
    station: Option<S<i64>>,
    /// axial position of the station, instead of its number
    z: Option<S<f64>>,
    /// the shaft (by name) whose station at `z` is meant
    shaft: Option<S<String>>,
    mass: Option<S<f64>>,
    weight: Option<S<f64>>,
    ip: Option<S<f64>>,
    it: Option<S<f64>>,
    /// deprecated: `it`
    id: Option<S<f64>>,
    od: Option<S<f64>>,
    bore: Option<S<f64>>,
    width: Option<S<f64>>,
    material: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BearingIn {
    name: Option<S<String>>,
    /// deprecated: `name`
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
    name: Option<S<String>>,
    /// deprecated: `name`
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
    name: Option<S<String>>,
    /// deprecated: `name`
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
    name: Option<S<String>>,
    /// deprecated: `name`
    id: Option<S<String>>,
    stations: S<Vec<i64>>,
    model: Option<S<String>>,
    moment_stiffness: Option<S<f64>>,
    moment_damping: Option<S<f64>>,
    hysteretic_damping: Option<S<f64>>,
    friction_moment: Option<S<f64>>,
    /// a fit file whose contact pressure at speed gives the slip moment
    fit: Option<S<String>>,
    /// which of its interfaces (1-based)
    fit_interface: Option<S<i64>>,
    /// friction coefficient μ (default: the fit file's)
    friction: Option<S<f64>>,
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
    parse(path, &super::read_text(path, "model file")?)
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
    let units = parse_units(&map, &raw.units)?;
    let mut r = Reader { map: &map, units, materials: Vec::new(), b: ModelBuilder::new(raw.title.as_deref().unwrap_or("")) };
    r.b.units(units);
    r.read(&raw)?;
    r.b.build().map_err(|e| match e {
        crate::Error::Unconstrained { shaft, .. } => map.error(shaft_spans.get(shaft).copied().unwrap_or(0), e.to_string()),
        e => map.whole(e.to_string()),
    })
}

/// `units = "si" | "us"` of a model, fit or study file.
pub(crate) fn parse_units(map: &SourceMap, u: &S<String>) -> Result<UnitSystem, InputError> {
    UnitSystem::parse(u.get_ref()).ok_or_else(|| map.error(u.span().start, format!("units = \"{}\": valid values are \"si\" and \"us\"", u.get_ref())))
}

/// Every magnitude whirl accepts lies in `[1e-12, 1e18]` in SI units, or is zero: outside that
/// no rotor quantity is physical, and such numbers wreck the conditioning of the eigenproblem
/// (a "rigid" joint is a `[[tie]]`, not a huge stiffness).
pub(crate) fn in_range(y: f64) -> bool {
    y == 0.0 || (y.is_finite() && (1e-12..=1e18).contains(&y.abs()))
}

fn out_of_range(field: &str, x: f64) -> String {
    format!("{field} = {}: outside whirl's range of physical values (zero, or 1e-12 to 1e18 in SI units); a rigid joint is a [[tie]]", num(x))
}

/// Field checks with positions and unit conversion, shared by the model and fit readers.
pub(crate) struct Fields<'a> {
    pub map: &'a SourceMap,
    pub units: UnitSystem,
}

impl Fields<'_> {
    pub fn err<T>(&self, span: std::ops::Range<usize>, msg: impl Into<String>) -> Result<T, InputError> {
        Err(self.map.error(span.start, msg))
    }

    /// A positive value converted to SI.
    pub fn positive(&self, v: &S<f64>, field: &str, q: Q) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if !(x > 0.0) || !x.is_finite() {
            return self.err(v.span(), format!("{field} = {}: must be a positive number", num(x)));
        }
        self.si(v, field, x, q)
    }

    /// A non-negative value converted to SI.
    pub fn nonneg(&self, v: &S<f64>, field: &str, q: Q) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if !(x >= 0.0) || !x.is_finite() {
            return self.err(v.span(), format!("{field} = {}: must be zero or positive", num(x)));
        }
        self.si(v, field, x, q)
    }

    /// A finite value converted to SI.
    pub fn finite(&self, v: &S<f64>, field: &str, q: Q) -> Result<f64, InputError> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return self.err(v.span(), format!("{field} = {}: must be a finite number", num(x)));
        }
        self.si(v, field, x, q)
    }

    /// `x` in SI, refused outside the physical range [`in_range`].
    fn si(&self, v: &S<f64>, field: &str, x: f64, q: Q) -> Result<f64, InputError> {
        let y = x * self.units.to_si(q);
        if !in_range(y) {
            return self.err(v.span(), out_of_range(field, x));
        }
        Ok(y)
    }

    /// Mass density from `density` or `weight_density` (one of them), SI; zero allowed when
    /// `massless_ok`.
    pub fn density(&self, d: &Option<S<f64>>, w: &Option<S<f64>>, whole: std::ops::Range<usize>, what: &str, massless_ok: bool) -> Result<f64, InputError> {
        let conv = |v: &S<f64>, f: &str, q: Q| if massless_ok { self.nonneg(v, f, q) } else { self.positive(v, f, q) };
        match (d, w) {
            (Some(d), None) => conv(d, "density", Q::Density),
            (None, Some(w)) => Ok(conv(w, "weight_density", Q::WeightDensity)? / G0),
            (Some(d), Some(_)) => self.err(d.span(), "give either density or weight_density, not both"),
            (None, None) => self.err(whole, format!("{what} needs density (mass per volume) or weight_density (force per volume)")),
        }
    }

    /// An optional non-negative value, 0 when absent.
    pub fn opt_nonneg(&self, v: &Option<S<f64>>, field: &str, q: Q) -> Result<f64, InputError> {
        match v {
            Some(x) => self.nonneg(x, field, q),
            None => Ok(0.0),
        }
    }

    /// Poisson's ratio in (−1, 0.5).
    pub fn poisson(&self, nu: &S<f64>) -> Result<f64, InputError> {
        let n = *nu.get_ref();
        if !(n > -1.0 && n < 0.5) {
            return self.err(nu.span(), format!("nu = {n}: Poisson's ratio must lie in (−1, 0.5)"));
        }
        Ok(n)
    }
}

/// Reads the tables of a model file into a [`ModelBuilder`].
struct Reader<'a> {
    map: &'a SourceMap,
    units: UnitSystem,
    materials: Vec<Material>,
    b: ModelBuilder,
}

/// The new key, or its deprecated spelling with a note; both given is an error.
fn renamed<'v, T>(
    r: &mut Reader,
    new: &'v Option<S<T>>,
    old: &'v Option<S<T>>,
    what: &str,
    new_name: &str,
    old_name: &str,
) -> Result<&'v Option<S<T>>, InputError> {
    match (new, old) {
        (Some(_), Some(o)) => r.f().err(o.span(), format!("give {new_name}, not both {new_name} and its old name {old_name}")),
        (None, Some(o)) => {
            let (l, _) = r.map.line_col(o.span().start);
            r.b.note(format!("{}:{l}: {what} `{old_name}` is deprecated; write `{new_name}`", r.map.file.display()));
            Ok(old)
        }
        _ => Ok(new),
    }
}

impl<'a> Reader<'a> {
    fn f(&self) -> Fields<'a> {
        Fields { map: self.map, units: self.units }
    }

    fn err<T>(&self, span: std::ops::Range<usize>, msg: impl Into<String>) -> Result<T, InputError> {
        Err(self.map.error(span.start, msg))
    }

    /// The builder's verdict on an item the reader has already checked, placed at its table.
    fn placed<T>(&self, span: std::ops::Range<usize>, r: crate::Result<T>) -> Result<T, InputError> {
        r.map_err(|e| self.map.error(span.start, e.to_string()))
    }

    fn material(&self, name: &S<String>) -> Result<Material, InputError> {
        match self.materials.iter().find(|m| &m.name == name.get_ref()) {
            Some(m) => Ok(m.clone()),
            None => {
                let known: Vec<&str> = self.materials.iter().map(|m| m.name.as_str()).collect();
                self.err(name.span(), format!("material = \"{}\" is not defined; defined materials: [{}]", name.get_ref(), known.join(", ")))
            }
        }
    }

    fn read(&mut self, raw: &FileIn) -> Result<(), InputError> {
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
        for (k, sh) in raw.shaft.iter().enumerate() {
            self.read_shaft(k, sh)?;
        }
        for d in &raw.disk {
            self.read_disk(d)?;
        }
        let mut names: Vec<(String, std::ops::Range<usize>)> = Vec::new();
        let mut n = 0;
        for b in &raw.bearing {
            let c = self.build_bearing(b, n)?;
            self.push_connection(&mut names, c, b.span())?;
            n += 1;
        }
        for s in &raw.support {
            let c = self.build_support(s, n)?;
            self.push_connection(&mut names, c, s.span())?;
            n += 1;
        }
        for g in &raw.connection {
            let c = self.build_general(g, n)?;
            self.push_connection(&mut names, c, g.span())?;
            n += 1;
        }
        for f in &raw.interface {
            let c = self.build_interface(f, n)?;
            self.push_connection(&mut names, c, f.span())?;
            n += 1;
        }
        for t in &raw.tie {
            let st = &t.get_ref().stations;
            let (i, j) = self.station_pair(st, true)?;
            let r = self.b.tie(i, j).map(|_| ());
            self.placed(st.span(), r)?;
        }
        Ok(())
    }

    fn push_connection(&mut self, names: &mut Vec<(String, std::ops::Range<usize>)>, c: Connection, span: std::ops::Range<usize>) -> Result<(), InputError> {
        if let Some((_, first)) = names.iter().find(|(name, _)| *name == c.name) {
            let (l, _) = self.map.line_col(first.start);
            return self.err(span, format!("connection name \"{}\" is used twice (first on line {l}); names must be unique", c.name));
        }
        names.push((c.name.clone(), span.clone()));
        let r = self.b.connection(c).map(|_| ());
        self.placed(span, r)
    }

    fn build_material(&self, m: &S<MaterialIn>) -> Result<Material, InputError> {
        let r = m.get_ref();
        let f = self.f();
        // zero is allowed: a massless element (e.g. a stiff foundation frame whose inertia is
        // in its supports) is handled exactly by the solver's condensation
        let rho = f.density(&r.density, &r.weight_density, m.span(), &format!("material \"{}\"", r.name.get_ref()), true)?;
        let e = f.positive(&r.e, "e", Q::Stress)?;
        let g = match (&r.g, &r.nu) {
            (Some(gs), None) => {
                let g = f.positive(gs, "g", Q::Stress)?;
                let nu = e / (2.0 * g) - 1.0;
                if !(nu > -1.0 && nu < 0.5) {
                    return self.err(gs.span(), format!("g gives Poisson's ratio E/(2G) − 1 = {nu:.4}, outside (−1, 0.5)"));
                }
                g
            }
            (None, Some(nu)) => e / (2.0 * (1.0 + f.poisson(nu)?)),
            (Some(g), Some(_)) => return self.err(g.span(), "give either g or nu, not both"),
            (None, None) => return self.err(m.span(), format!("material \"{}\" needs g (shear modulus) or nu (Poisson's ratio)", r.name.get_ref())),
        };
        Ok(Material { name: r.name.get_ref().clone(), rho, e, g })
    }

    fn read_shaft(&mut self, k: usize, sh: &S<ShaftIn>) -> Result<(), InputError> {
        let r = sh.get_ref();
        let f = self.f();
        let start = match &r.start {
            Some(s) => f.finite(s, "start", Q::Length)?,
            None => 0.0,
        };
        let spin_ratio = match &r.spin_ratio {
            Some(s) => {
                let x = *s.get_ref();
                if !(x.is_finite() && x.abs() <= 1e3) {
                    return self.err(s.span(), format!("spin_ratio = {x}: must be a number from −1000 to 1000 (1 rotor, 0 non-rotating)"));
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
        // β in seconds (C_r = β K_e) and the loss factor η are the same in both unit systems
        let rotating_damping = f.opt_nonneg(&r.rotating_damping, "rotating_damping", Q::Ratio)?;
        let loss_factor = f.opt_nonneg(&r.loss_factor, "loss_factor", Q::Ratio)?;
        if r.element.is_empty() {
            return self.err(sh.span(), "a [[shaft]] needs at least one [[shaft.element]]");
        }
        let name = r.name.clone().unwrap_or_else(|| format!("shaft {}", k + 1));
        self.b.shaft(ShaftSpec { name, start, spin_ratio, theory, rotating_damping, loss_factor });
        for el in &r.element {
            let spec = self.element(el)?;
            let res = self.b.element(spec).map(|_| ());
            self.placed(el.span(), res)?;
        }
        Ok(())
    }

    fn element(&mut self, el: &S<ElementIn>) -> Result<ElementSpec, InputError> {
        let e = el.get_ref();
        let f = self.f();
        let l = self.units.to_si(Q::Length);
        let length = f.positive(&e.length, "length", Q::Length)?;
        let od = self.diameters(el, &e.od, &e.od_left, &e.od_right, "od", true)?;
        let bore_u = renamed(self, &e.bore, &e.id, "an element's inner diameter", "bore", "id")?;
        let bore_l = renamed(self, &e.bore_left, &e.id_left, "an element's inner diameter", "bore_left", "id_left")?;
        let bore_r = renamed(self, &e.bore_right, &e.id_right, "an element's inner diameter", "bore_right", "id_right")?;
        let bore = self.diameters(el, bore_u, bore_l, bore_r, "bore", false)?;
        for (end, o, i) in [("left", od.0, bore.0), ("right", od.1, bore.1)] {
            if i >= o {
                return self.err(el.span(), format!("bore {} ≥ od {} at the {end} end; the bore must be smaller than the outer diameter", i / l, o / l));
            }
        }
        let material = self.material(&e.material)?;
        let subelements = self.count(&e.subelements, "subelements")?;
        let repeat = self.count(&e.repeat, "repeat")?;
        let mut layers = Vec::new();
        for ly in &e.layer {
            let x = ly.get_ref();
            let lo = f.positive(&x.od, "od", Q::Length)?;
            let lb = match renamed(self, &x.bore, &x.id, "a layer's inner diameter", "bore", "id")? {
                Some(b) => self.f().nonneg(b, "bore", Q::Length)?,
                None => return self.err(ly.span(), "a layer needs od and bore"),
            };
            if lb >= lo {
                return self.err(ly.span(), "a layer's bore must be smaller than its od");
            }
            layers.push(LayerSpec { od: lo, bore: lb, material: self.material(&x.material)?, stiffness: x.stiffness.unwrap_or(true) });
        }
        Ok(ElementSpec { length, od, bore, material, subelements, repeat, layers })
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

    /// Diameters at the left and right end from `name` (uniform) or `name_left`/`name_right`.
    fn diameters(
        &self,
        el: &S<ElementIn>,
        uniform: &Option<S<f64>>,
        l: &Option<S<f64>>,
        r: &Option<S<f64>>,
        name: &str,
        required: bool,
    ) -> Result<(f64, f64), InputError> {
        let f = self.f();
        let conv = |v: &S<f64>, n: &str| if required { f.positive(v, n, Q::Length) } else { f.nonneg(v, n, Q::Length) };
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

    fn station(&self, v: i64, span: std::ops::Range<usize>, ground_ok: bool) -> Result<usize, InputError> {
        let n = self.b.n_stations() as i64;
        let lo = if ground_ok { 0 } else { 1 };
        if v < lo || v > n {
            let valid = if ground_ok { format!("0 (ground) or 1..{n}") } else { format!("1..{n}") };
            return self.err(span, format!("station {v} does not exist; valid stations are {valid}"));
        }
        Ok(v as usize)
    }

    fn station_pair(&self, st: &S<Vec<i64>>, tie: bool) -> Result<(usize, usize), InputError> {
        let v = st.get_ref();
        if v.len() != 2 {
            return self.err(st.span(), format!("stations needs exactly two station numbers [i, j] (j = 0 for ground), got {}", v.len()));
        }
        let i = self.station(v[0], st.span(), false)?;
        let j = self.station(v[1], st.span(), true)?;
        if i == j {
            let what = if tie { "tie" } else { "connection" };
            return self.err(st.span(), format!("a {what} from station {i} to itself; give two different stations"));
        }
        Ok((i, j))
    }

    /// A disk's station: `station = N`, or `z = …` (the station at that axial position, on the
    /// shaft named by `shaft` where several shafts have one there).
    fn disk_station(&self, d: &S<DiskIn>) -> Result<usize, InputError> {
        let r = d.get_ref();
        match (&r.station, &r.z) {
            (Some(s), None) => {
                if let Some(sh) = &r.shaft {
                    return self.err(sh.span(), "shaft goes with z (which shaft's station at that position); with station = N leave it out");
                }
                self.station(*s.get_ref(), s.span(), false)
            }
            (None, Some(z)) => {
                let zv = self.f().finite(z, "z", Q::Length)?;
                let shaft = r.shaft.as_ref().map(|s| s.get_ref().as_str());
                if let Some(sh) = &r.shaft
                    && self.b.nearest_station(0.0, shaft).is_none()
                {
                    return self.err(sh.span(), format!("no shaft named '{}' (shafts are named by their `name` key)", sh.get_ref()));
                }
                let length = self.b.nearest_station(f64::INFINITY, None).map_or(1.0, |(_, z)| z.abs()).max(1e-3);
                let at = self.b.stations_at(zv, 1e-6 * length, shaft);
                let lf = self.units.to_si(Q::Length);
                match at.as_slice() {
                    [(s, _)] => Ok(*s),
                    [] => {
                        let near =
                            self.b.nearest_station(zv, shaft).map_or(String::new(), |(s, sz)| format!("; the nearest is station {s} at z = {}", num(sz / lf)));
                        self.err(z.span(), format!("no station at z = {}{near} (`whirl geometry MODEL` lists them)", num(zv / lf)))
                    }
                    many => {
                        let list: Vec<String> = many.iter().map(|(s, name)| format!("{s} (shaft '{name}')")).collect();
                        self.err(z.span(), format!("z = {} is station {}; add shaft = \"NAME\" or give station = N", num(zv / lf), list.join(" and ")))
                    }
                }
            }
            (Some(s), Some(_)) => self.err(s.span(), "give a disk's place either as station = N or as z = axial position, not both"),
            (None, None) => self.err(d.span(), "a disk needs its place: station = N, or z = its axial position (`whirl geometry MODEL` lists the stations)"),
        }
    }

    fn read_disk(&mut self, d: &S<DiskIn>) -> Result<(), InputError> {
        let r = d.get_ref();
        let station = self.disk_station(d)?;
        if let Some(id) = &r.id
            && (r.od.is_some() || r.width.is_some() || r.material.is_some())
        {
            return self.err(
                id.span(),
                "a disk's `id` is its diametral (transverse) inertia, the old name of `it`, not an inner diameter; for the bore of a disk by geometry write bore = …",
            );
        }
        let it_key = renamed(self, &r.it, &r.id, "a disk's diametral inertia", "it", "id")?;
        let f = self.f();
        let geometric = r.od.is_some() || r.width.is_some() || r.material.is_some() || r.bore.is_some();
        let spec = if geometric {
            if r.mass.is_some() || r.weight.is_some() || r.ip.is_some() || it_key.is_some() {
                return self.err(d.span(), "give a disk either by geometry (od, bore, width, material) or by inertia (mass or weight, ip, it), not both");
            }
            let (Some(od), Some(w), Some(mat)) = (&r.od, &r.width, &r.material) else {
                return self.err(d.span(), "a disk by geometry needs od, width and material (bore is optional, default 0)");
            };
            let od_v = f.positive(od, "od", Q::Length)?;
            let w_v = f.positive(w, "width", Q::Length)?;
            let bore = match &r.bore {
                Some(b) => f.nonneg(b, "bore", Q::Length)?,
                None => 0.0,
            };
            if let Some(b) = r.bore.as_ref().filter(|_| bore >= od_v) {
                return self.err(b.span(), "bore must be smaller than od");
            }
            DiskSpec::by_geometry(od_v, bore, w_v, &self.material(mat)?)
        } else {
            let mass = match (&r.mass, &r.weight) {
                (Some(m), None) => f.nonneg(m, "mass", Q::Mass)?,
                (None, Some(w)) => f.nonneg(w, "weight", Q::Force)? / G0,
                (Some(m), Some(_)) => return self.err(m.span(), "give either mass or weight, not both"),
                (None, None) => 0.0,
            };
            let ip = f.opt_nonneg(&r.ip, "ip", Q::Inertia)?;
            let it = f.opt_nonneg(it_key, "it", Q::Inertia)?;
            if mass == 0.0 && ip == 0.0 && it == 0.0 {
                return self.err(d.span(), "disk has no mass, ip or it; give at least one, or geometry (od, width, material)");
            }
            if ip == 0.0 && it == 0.0 {
                let (l, _) = self.map.line_col(d.span().start);
                self.b.note(format!(
                    "{}:{l}: the disk at station {station} has a mass but no ip or it: a point mass, without rotary inertia or gyroscopic moments (give ip and it, or the disk by geometry, to include them)",
                    self.map.file.display()
                ));
            }
            DiskSpec { mass, ip, it, od: None, width: None }
        };
        let res = self.b.disk(station, spec).map(|_| ());
        self.placed(d.span(), res)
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
                if !in_range(v * f) {
                    return self.err(c.span(), out_of_range(name, *v));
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
                if let Some(v) = vals.iter().find(|v| !in_range(*v * f)) {
                    return self.err(c.span(), out_of_range(name, *v));
                }
                Ok(SpeedTable::Table { speeds_rpm: sp.clone(), values: vals.iter().map(|v| v * f).collect() })
            }
        }
    }

    /// The slip moment from a fit file (`fit`, `fit_interface`, `friction`), for a friction law;
    /// `None` when the interface gives no `fit`.
    fn slip_from_fit(&self, r: &InterfaceIn, f: &S<InterfaceIn>, friction_law: bool, law: &str) -> Result<Option<SlipMoment>, InputError> {
        let Some(file) = &r.fit else {
            for (k, span) in [("fit_interface", r.fit_interface.as_ref().map(|v| v.span())), ("friction", r.friction.as_ref().map(|v| v.span()))] {
                if let Some(span) = span {
                    return self.err(span, format!("{k} goes with fit = \"FILE\""));
                }
            }
            return Ok(None);
        };
        if !friction_law {
            let takers: Vec<&str> =
                crate::model::law::INTERFACE_LAWS.iter().filter(|l| l.takes.contains(&crate::model::law::InterfaceKey::SlipMoment)).map(|l| l.name).collect();
            return self.err(file.span(), format!("fit gives the slip moment of a friction law ({}), not of model = \"{law}\"", takers.join(", ")));
        }
        let dir = self.map.file.parent().unwrap_or(Path::new("."));
        let path = dir.join(file.get_ref());
        let (fm, _, _) = super::fit_file::load_fit(&path).map_err(|e| self.map.error(file.span().start, format!("fit = \"{}\": {e}", file.get_ref())))?;
        let k = match &r.fit_interface {
            None => 0,
            Some(v) => {
                let x = *v.get_ref();
                if !(1..=fm.interfaces.len() as i64).contains(&x) {
                    return self.err(v.span(), format!("fit_interface = {x}: the fit has interfaces 1..{}", fm.interfaces.len()));
                }
                (x - 1) as usize
            }
        };
        let mu = match (&r.friction, fm.interfaces[k].friction) {
            (Some(m), _) => {
                let x = *m.get_ref();
                if !(x > 0.0 && x.is_finite()) {
                    return self.err(m.span(), format!("friction = {}: a friction coefficient must be positive", num(x)));
                }
                x
            }
            (None, Some(x)) if x > 0.0 => x,
            _ => {
                return self.err(f.span(), "a slip moment from a fit needs a friction coefficient: friction = μ here, or friction in the fit file's interface");
            }
        };
        let Some(length) = fm.interfaces[k].contact_length else {
            return self.err(file.span(), format!("the fit file's interface {} needs contact_length (the axial length L of 4 μ p L R²)", k + 1));
        };
        Ok(Some(SlipMoment::Fit { fit: std::sync::Arc::new(fm), interface: k, mu, length }))
    }

    /// The connection's name: `name`, its deprecated spelling `id`, or `<kind><n>`.
    fn conn_name(&mut self, name: &Option<S<String>>, id: &Option<S<String>>, kind: ConnectionKind, n: usize) -> Result<String, InputError> {
        let key = renamed(self, name, id, &format!("a {}'s name", kind.as_str()), "name", "id")?;
        Ok(key.as_ref().map(|s| s.get_ref().clone()).unwrap_or_else(|| format!("{}{}", kind.as_str(), n + 1)))
    }

    fn build_bearing(&mut self, b: &S<BearingIn>, n: usize) -> Result<Connection, InputError> {
        let r = b.get_ref();
        let (i, j) = self.station_pair(&r.stations, false)?;
        let sp = self.speeds(&r.speeds_rpm)?;
        let mut law = Tabulated::default();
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
                if is_k { law.k[a][bb] = Some(t) } else { law.c[a][bb] = Some(t) }
            }
        }
        // a direct coefficient given for one direction only is the other's too (kyy = kxx,
        // cyy = cxx, and the reverse), as in ROSS: an isotropic bearing is written once
        for t in [&mut law.k, &mut law.c] {
            match (&t[0][0], &t[1][1]) {
                (Some(x), None) => t[1][1] = Some(x.clone()),
                (None, Some(y)) => t[0][0] = Some(y.clone()),
                _ => {}
            }
        }
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Bearing, n)?;
        let mut c = Connection::new(&name, ConnectionKind::Bearing, i, j, law);
        c.extrapolation = self.extrapolation(&r.extrapolate)?;
        Ok(c)
    }

    fn build_support(&mut self, s: &S<SupportIn>, n: usize) -> Result<Connection, InputError> {
        let r = s.get_ref();
        let i = self.station(*r.station.get_ref(), r.station.span(), false)?;
        let f = self.f();
        let val = |v: &Option<S<f64>>, name: &str, q: Q| f.opt_nonneg(v, name, q);
        let mut law = Tabulated::default();
        law.k[0][0] = Some(SpeedTable::Constant(val(&r.kx, "kx", Q::Stiffness)?));
        law.k[1][1] = Some(SpeedTable::Constant(val(&r.ky, "ky", Q::Stiffness)?));
        law.c[0][0] = Some(SpeedTable::Constant(val(&r.cx, "cx", Q::Damping)?));
        law.c[1][1] = Some(SpeedTable::Constant(val(&r.cy, "cy", Q::Damping)?));
        let mass = match (&r.mass, &r.mx, &r.my) {
            (Some(m), None, None) => {
                let m = f.nonneg(m, "mass", Q::Mass)?;
                (m, m)
            }
            (None, mx, my) => (val(mx, "mx", Q::Mass)?, val(my, "my", Q::Mass)?),
            (Some(m), _, _) => return self.err(m.span(), "give either mass (both directions) or mx and my, not both"),
        };
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Support, n)?;
        Ok(Connection { mass, ..Connection::new(&name, ConnectionKind::Support, i, 0, law) })
    }

    fn build_general(&mut self, g: &S<GeneralIn>, n: usize) -> Result<Connection, InputError> {
        let r = g.get_ref();
        let (i, j) = self.station_pair(&r.stations, false)?;
        let sp = self.speeds(&r.speeds_rpm)?;
        let mut law = Tabulated::default();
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
                if is_k { law.k[a][b] = Some(t) } else { law.c[a][b] = Some(t) }
            }
        }
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Connection, n)?;
        let mut c = Connection::new(&name, ConnectionKind::Connection, i, j, law);
        c.extrapolation = self.extrapolation(&r.extrapolate)?;
        Ok(c)
    }

    fn build_interface(&mut self, f: &S<InterfaceIn>, n: usize) -> Result<Connection, InputError> {
        use crate::model::law::{InterfaceKey, InterfaceParams, interface_law, interface_law_names};
        let r = f.get_ref();
        let (i, j) = self.station_pair(&r.stations, false)?;
        let law = match &r.model {
            None => &crate::model::law::INTERFACE_LAWS[0],
            Some(m) => interface_law(m.get_ref())
                .ok_or_else(|| self.map.error(m.span().start, format!("model = \"{}\": valid values are {}", m.get_ref(), interface_law_names())))?,
        };
        // each key the laws may take, where it stands in the table
        let given = |k: InterfaceKey| -> Option<std::ops::Range<usize>> {
            match k {
                InterfaceKey::MomentStiffness => r.moment_stiffness.as_ref().map(|v| v.span()),
                InterfaceKey::MomentDamping => r.moment_damping.as_ref().map(|v| v.span()),
                InterfaceKey::HystereticDamping => r.hysteretic_damping.as_ref().map(|v| v.span()),
                InterfaceKey::SlipMoment => r.friction_moment.as_ref().map(|v| v.span()),
            }
        };
        let from_fit = self.slip_from_fit(r, f, law.takes.contains(&InterfaceKey::SlipMoment), law.name)?;
        for &k in law.requires {
            if given(k).is_none() && !(k == InterfaceKey::SlipMoment && from_fit.is_some()) {
                let or_fit = if k == InterfaceKey::SlipMoment { " (or fit = \"FILE\" for the slip moment of an interference fit)" } else { "" };
                return self.err(f.span(), format!("a {} interface needs {}{or_fit}", law.name, k.name()));
            }
        }
        for k in InterfaceKey::ALL {
            if let Some(span) = given(k).filter(|_| !law.takes.contains(&k)) {
                let takers: Vec<&str> = crate::model::law::INTERFACE_LAWS.iter().filter(|l| l.takes.contains(&k)).map(|l| l.name).collect();
                return self.err(span, format!("{} does not belong to model = \"{}\" (it is a key of {})", k.name(), law.name, takers.join(", ")));
            }
        }
        let fl = self.f();
        let slip_moment = match (from_fit, &r.friction_moment) {
            (Some(_), Some(v)) => return self.err(v.span(), "give friction_moment or fit, not both"),
            (Some(s), None) => Some(s),
            (None, v) => v.as_ref().map(|v| fl.nonneg(v, "friction_moment", Q::MomentStiffness).map(SlipMoment::Constant)).transpose()?,
        };
        let opt = |v: &Option<S<f64>>, key: &str, q: Q| v.as_ref().map(|v| fl.nonneg(v, key, q)).transpose();
        let params = InterfaceParams {
            moment_stiffness: opt(&r.moment_stiffness, "moment_stiffness", Q::MomentStiffness)?,
            moment_damping: opt(&r.moment_damping, "moment_damping", Q::MomentDamping)?,
            hysteretic_damping: opt(&r.hysteretic_damping, "hysteretic_damping", Q::MomentStiffness)?,
            slip_moment,
            translational_stiffness: fl.opt_nonneg(&r.translational_stiffness, "translational_stiffness", Q::Stiffness)?,
            translational_damping: fl.opt_nonneg(&r.translational_damping, "translational_damping", Q::Damping)?,
        };
        let built = (law.build)(&params).map_err(|e| self.map.error(e.key.and_then(given).unwrap_or(f.span()).start, e.message))?;
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Interface, n)?;
        Ok(Connection::new_shared(&name, ConnectionKind::Interface, i, j, built))
    }
}

/// Split a coefficient key in the dissertation's style, like `axay`, into axis indices (x, y, ax, ay).
fn split_axes(key: &str) -> Option<(usize, usize)> {
    for (a, na) in AXES.iter().enumerate() {
        if let Some(b) = key.strip_prefix(na).and_then(|rest| AXES.iter().position(|nb| *nb == rest)) {
            return Some((a, b));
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
