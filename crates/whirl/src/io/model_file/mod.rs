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
//!
//! This module holds the entry points, the file's top level, the reader's core (stations, the
//! order in which the sections are read) and the field checks; each section of the file is read
//! in its own file: materials, shafts, elements and layers in `shafts`, disks in `disks`,
//! bearings, supports, general 4×4 connections, interfaces, their speed tables and ties in
//! `connections`, and the slip moment of a friction interface from an interference fit in `fits`.

mod connections;
mod disks;
mod fits;
mod shafts;

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::num;
use super::source::SourceMap;
use crate::error::InputError;
use crate::model::{Connection, Material, Model, ModelBuilder};
use crate::units::{G0, Quantity as Q, UnitSystem};
use connections::{BearingIn, GeneralIn, InterfaceIn, SupportIn, TieIn};
use disks::DiskIn;
use shafts::{MaterialIn, ShaftIn};

pub use connections::Coef;

type S<T> = Spanned<T>;

/// A model file as serde reads it: one list per kind of table.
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
    /// proportional damping of the structure
    rayleigh: Option<S<RayleighIn>>,
}

/// `[rayleigh]`: `alpha` (1/s) and `beta` (s), the structure's damping α M + β K.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RayleighIn {
    alpha: Option<S<f64>>,
    beta: Option<S<f64>>,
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
    if let Some(ray) = &raw.rayleigh {
        let ray = r.rayleigh(ray)?;
        r.b.rayleigh(ray.alpha, ray.beta);
    }
    r.read(&raw)?;
    let model = r.b.build().map_err(|e| map.whole(e.to_string()))?;
    match crate::assembly::System::checked(&model) {
        Ok(_) => Ok(model),
        Err(e @ crate::Error::Unconstrained { shaft, .. }) => Err(map.error(shaft_spans.get(shaft).copied().unwrap_or(0), e.to_string())),
        Err(e) => Err(map.whole(e.to_string())),
    }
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

    /// A `rayleigh` table (the model's or an element's): α in 1/s and β in s, the same in both
    /// unit systems, each zero or positive.
    fn rayleigh(&self, ray: &S<RayleighIn>) -> Result<crate::model::Rayleigh, InputError> {
        let (f, r) = (self.f(), ray.get_ref());
        Ok(crate::model::Rayleigh { alpha: f.opt_nonneg(&r.alpha, "alpha", Q::Ratio)?, beta: f.opt_nonneg(&r.beta, "beta", Q::Ratio)? })
    }

    /// The builder's verdict on an item the reader has already checked, placed at its table.
    fn placed<T>(&self, span: std::ops::Range<usize>, r: crate::Result<T>) -> Result<T, InputError> {
        r.map_err(|e| self.map.error(span.start, e.to_string()))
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
        // a connection without a name is named by its kind and its place among all connections
        let mut names: Vec<(String, std::ops::Range<usize>)> = Vec::new();
        self.read_connections(&raw.bearing, &mut names, Self::build_bearing)?;
        self.read_connections(&raw.support, &mut names, Self::build_support)?;
        self.read_connections(&raw.connection, &mut names, Self::build_general)?;
        self.read_connections(&raw.interface, &mut names, Self::build_interface)?;
        for t in &raw.tie {
            self.read_tie(t)?;
        }
        Ok(())
    }

    /// The connections of one kind of table, each built by `build` (from its table and the
    /// number of connections before it) and added; `names` holds the name and table of every
    /// connection added so far.
    fn read_connections<T>(
        &mut self,
        tables: &[S<T>],
        names: &mut Vec<(String, std::ops::Range<usize>)>,
        build: impl Fn(&mut Self, &S<T>, usize) -> Result<Connection, InputError>,
    ) -> Result<(), InputError> {
        for t in tables {
            let c = build(self, t, names.len())?;
            self.push_connection(names, c, t.span())?;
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

    fn station(&self, v: i64, span: std::ops::Range<usize>, ground_ok: bool) -> Result<usize, InputError> {
        let n = self.b.n_stations() as i64;
        let lo = if ground_ok { 0 } else { 1 };
        if v < lo || v > n {
            let valid = if ground_ok { format!("0 (ground) or 1..{n}") } else { format!("1..{n}") };
            return self.err(span, format!("station {v} does not exist; valid stations are {valid}"));
        }
        Ok(v as usize)
    }

    /// The station of `what` (a disk, a bearing held to ground) from `station = N` or from
    /// `z = …`, the station at that axial position (on the shaft named by `shaft` where several
    /// shafts have one there); `whole` is the table's place in the file.
    fn place(
        &self,
        whole: std::ops::Range<usize>,
        what: &str,
        station: &Option<S<i64>>,
        z: &Option<S<f64>>,
        shaft: &Option<S<String>>,
    ) -> Result<usize, InputError> {
        match (station, z) {
            (Some(s), None) => {
                if let Some(sh) = shaft {
                    return self.err(sh.span(), "shaft goes with z (which shaft's station at that position); with station = N leave it out");
                }
                self.station(*s.get_ref(), s.span(), false)
            }
            (None, Some(z)) => {
                let zv = self.f().finite(z, "z", Q::Length)?;
                let name = shaft.as_ref().map(|s| s.get_ref().as_str());
                if let Some(sh) = shaft
                    && self.b.nearest_station(0.0, name).is_none()
                {
                    return self.err(sh.span(), format!("no shaft named '{}' (shafts are named by their `name` key)", sh.get_ref()));
                }
                let length = self.b.nearest_station(f64::INFINITY, None).map_or(1.0, |(_, z)| z.abs()).max(1e-3);
                let at = self.b.stations_at(zv, 1e-6 * length, name);
                let lf = self.units.to_si(Q::Length);
                match at.as_slice() {
                    [(s, _)] => Ok(*s),
                    [] => {
                        let near =
                            self.b.nearest_station(zv, name).map_or(String::new(), |(s, sz)| format!("; the nearest is station {s} at z = {}", num(sz / lf)));
                        self.err(z.span(), format!("no station at z = {}{near} (`whirl geometry MODEL` lists them)", num(zv / lf)))
                    }
                    many => {
                        let list: Vec<String> = many.iter().map(|(s, name)| format!("{s} (shaft '{name}')")).collect();
                        self.err(z.span(), format!("z = {} is station {}; add shaft = \"NAME\" or give station = N", num(zv / lf), list.join(" and ")))
                    }
                }
            }
            (Some(s), Some(_)) => self.err(s.span(), format!("give {what}'s place either as station = N or as z = axial position, not both")),
            (None, None) => {
                self.err(whole, format!("{what} needs its place: station = N, or z = its axial position (`whirl geometry MODEL` lists the stations)"))
            }
        }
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
}
