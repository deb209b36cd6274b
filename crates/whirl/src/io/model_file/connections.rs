//! Connections: bearings, supports, general 4×4 connections and interfaces, their speed
//! tables, and rigid ties.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};

use super::{Reader, S, in_range, out_of_range, renamed};
use crate::error::InputError;
use crate::model::law::{AnnularSeal, FilmModel, JournalBearing, Pad, PadSupport, SlipMoment, Tabulated};
use crate::model::{AXES, Connection, ConnectionKind, Extrapolation, Interpolation, SpeedTable};
use crate::units::Quantity as Q;

/// A coefficient in a file: one number, one number per entry of `speeds_rpm` (or of `whirl_cpm`
/// without speeds), or a row of one number per whirl frequency for each speed.
#[derive(Clone, Debug)]
pub enum Coef {
    /// one value for every speed
    Scalar(f64),
    /// one value per entry of `speeds_rpm` (or of `whirl_cpm` alone)
    Array(Vec<f64>),
    /// one row per speed, one value per whirl frequency in each row
    Grid(Vec<Vec<f64>>),
}

/// An entry of a coefficient array: a number or a row of numbers.
#[derive(Deserialize)]
#[serde(untagged)]
enum CoefEntry {
    Number(f64),
    Row(Vec<f64>),
}

/// The axes a connection's coefficients are tabulated on, with its interpolation and
/// extrapolation.
struct Axes {
    speeds: Option<Vec<f64>>,
    whirl: Option<Vec<f64>>,
    interpolation: Interpolation,
    extend: bool,
}

impl<'de> Deserialize<'de> for Coef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Coef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a number, an array of numbers with one entry per speed in speeds_rpm, or an array of rows with one entry per whirl frequency in whirl_cpm",
                )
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
                let (mut numbers, mut rows) = (Vec::new(), Vec::new());
                while let Some(x) = a.next_element::<CoefEntry>()? {
                    match x {
                        CoefEntry::Number(v) => numbers.push(v),
                        CoefEntry::Row(r) => rows.push(r),
                    }
                }
                match (numbers.is_empty(), rows.is_empty()) {
                    (_, true) => Ok(Coef::Array(numbers)),
                    (true, false) => Ok(Coef::Grid(rows)),
                    (false, false) => Err(de::Error::custom(
                        "a coefficient array holds numbers (one per speed) or rows of numbers (one row per speed, one number per whirl frequency), not both",
                    )),
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BearingIn {
    name: Option<S<String>>,
    /// deprecated: `name`
    id: Option<S<String>>,
    stations: Option<S<Vec<i64>>>,
    /// the axial position of the station held to ground, instead of `stations`
    z: Option<S<f64>>,
    /// the shaft whose station at `z` is meant
    shaft: Option<S<String>>,
    speeds_rpm: Option<S<Vec<f64>>>,
    /// the whirl frequencies, cpm, of coefficients that depend on them
    whirl_cpm: Option<S<Vec<f64>>>,
    extrapolate: Option<S<String>>,
    interpolation: Option<S<String>>,
    /// a plain journal bearing computed from its geometry, instead of coefficients
    journal: Option<S<JournalIn>>,
    /// a plain annular liquid seal computed from its geometry, instead of coefficients
    seal: Option<S<SealIn>>,
    /// a labyrinth gas seal computed from its geometry, instead of coefficients
    labyrinth: Option<S<LabyrinthIn>>,
    kxx: Option<S<Coef>>,
    kxy: Option<S<Coef>>,
    kyx: Option<S<Coef>>,
    kyy: Option<S<Coef>>,
    cxx: Option<S<Coef>>,
    cxy: Option<S<Coef>>,
    cyx: Option<S<Coef>>,
    cyy: Option<S<Coef>>,
    /// mass coefficients (fluid inertia), kg or lb
    mxx: Option<S<Coef>>,
    mxy: Option<S<Coef>>,
    myx: Option<S<Coef>>,
    myy: Option<S<Coef>>,
}

/// `[bearing.journal]`: a plain journal bearing from its geometry ([`crate::model::law::JournalBearing`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct JournalIn {
    model: Option<S<String>>,
    diameter: S<f64>,
    length: S<f64>,
    radial_clearance: S<f64>,
    /// dynamic viscosity: Pa·s, or reyn (lbf·s/in², a stress times seconds) in US units
    viscosity: S<f64>,
    load: S<f64>,
    load_angle_deg: Option<S<f64>>,
    /// the pads of a bore of several, each an arc with its pivot
    pads: Option<S<Vec<S<PadIn>>>>,
    /// the pads tilt about their pivots (a tilting-pad bearing)
    tilting: Option<S<bool>>,
    /// where the tilting pads are reduced: "synchronous" (default) or "whirl"
    tilt_reduction: Option<S<String>>,
    /// each tilting pad's pivot, radial stiffness: N/m or lbf/in (default rigid)
    pivot_stiffness: Option<S<f64>>,
    /// each tilting pad's mass moving on its pivot: kg or lbf·s²/in
    pad_mass: Option<S<f64>>,
    /// each tilting pad's moment of inertia about its pivot: kg·m² or lbf·in·s²
    pad_inertia: Option<S<f64>>,
    /// each tilting pad's radial thickness (for the pivot's radius): m or in
    pad_thickness: Option<S<f64>>,
}

/// One pad of `pads = [...]` in `[bearing.journal]` ([`crate::model::law::Pad`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PadIn {
    /// the pivot (least clearance), degrees from x towards y
    angle_deg: S<f64>,
    /// the arc the pad covers, degrees
    arc_deg: S<f64>,
    preload: Option<S<f64>>,
    offset: Option<S<f64>>,
}

/// `[bearing.seal]`: a plain annular liquid seal from its geometry ([`crate::model::law::AnnularSeal`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SealIn {
    diameter: S<f64>,
    length: S<f64>,
    radial_clearance: S<f64>,
    pressure_drop: S<f64>,
    density: Option<S<f64>>,
    weight_density: Option<S<f64>>,
    /// dynamic viscosity: Pa·s, or reyn in US units
    viscosity: S<f64>,
    inlet_loss: Option<S<f64>>,
    friction_n: Option<S<f64>>,
    friction_m: Option<S<f64>>,
}

/// `[bearing.labyrinth]`: a labyrinth gas seal from its geometry ([`crate::model::law::LabyrinthSeal`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LabyrinthIn {
    /// the rotor's diameter at the teeth' tips (m or in)
    diameter: S<f64>,
    radial_clearance: S<f64>,
    teeth: S<i64>,
    pitch: S<f64>,
    tooth_height: S<f64>,
    tooth_width: S<f64>,
    /// "stator", "rotor" or "both" (interlocking)
    teeth_on: S<String>,
    /// Pa or psi
    inlet_pressure: S<f64>,
    outlet_pressure: S<f64>,
    /// K, or °F in US units
    inlet_temperature: S<f64>,
    /// inlet swirl over the rotor's surface speed
    preswirl: S<f64>,
    /// "air", or the gas's properties below
    gas: Option<S<String>>,
    /// kg/kmol (lb/lbmol)
    molar_mass: Option<S<f64>>,
    gamma: Option<S<f64>>,
    /// the gas's dynamic viscosity at the inlet temperature: Pa·s or reyn
    viscosity: Option<S<f64>>,
    /// Sutherland's constant: K, or °F of difference (°R) in US units
    sutherland: Option<S<f64>>,
    /// "inlet" (default) or "isentropic"
    cavity_temperature: Option<S<String>>,
    discharge_coefficient: Option<S<f64>>,
    /// "synchronous" (default) or "whirl"
    coefficients: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SupportIn {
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
pub(super) struct GeneralIn {
    name: Option<S<String>>,
    /// deprecated: `name`
    id: Option<S<String>>,
    stations: S<Vec<i64>>,
    speeds_rpm: Option<S<Vec<f64>>>,
    /// the whirl frequencies, cpm, of coefficients that depend on them
    whirl_cpm: Option<S<Vec<f64>>>,
    extrapolate: Option<S<String>>,
    interpolation: Option<S<String>>,
    k: Option<S<BTreeMap<String, S<Coef>>>>,
    c: Option<S<BTreeMap<String, S<Coef>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InterfaceIn {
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
    pub(super) fit: Option<S<String>>,
    /// which of its interfaces (1-based)
    pub(super) fit_interface: Option<S<i64>>,
    /// a ring of the fit heated in time (1-based) and its rate of temperature rise (K/s or °F/s)
    pub(super) heating_ring: Option<S<i64>>,
    pub(super) heating_rate: Option<S<f64>>,
    /// friction coefficient μ (default: the fit file's)
    pub(super) friction: Option<S<f64>>,
    translational_stiffness: Option<S<f64>>,
    translational_damping: Option<S<f64>>,
    /// a micro-slip contact's tangential over normal stiffness (default Mindlin's)
    tangential_ratio: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TieIn {
    stations: S<Vec<i64>>,
}

impl Reader<'_> {
    fn extrapolation(&self, v: &Option<S<String>>) -> Result<Extrapolation, InputError> {
        match v {
            None => Ok(Extrapolation::Error),
            Some(s) => match s.get_ref().as_str() {
                "error" => Ok(Extrapolation::Error),
                "hold" => Ok(Extrapolation::Hold),
                "linear" => Ok(Extrapolation::Linear),
                o => self.err(s.span(), format!("extrapolate = \"{o}\": valid values are \"error\" (default), \"hold\" and \"linear\"")),
            },
        }
    }

    /// A connection's table axes (`speeds_rpm`, `whirl_cpm`), its interpolation and whether it
    /// extends its end slopes (`interpolation`, `extrapolate`). Whirl frequencies are found
    /// while an analysis runs, so a table over them must say what happens outside them
    /// (`extrapolate = "hold"` or `"linear"`).
    fn axes(
        &self,
        speeds: &Option<S<Vec<f64>>>,
        whirl: &Option<S<Vec<f64>>>,
        interpolation: &Option<S<String>>,
        extrapolate: &Option<S<String>>,
    ) -> Result<Axes, InputError> {
        let interpolation = match interpolation {
            None => Interpolation::Linear,
            Some(s) => match s.get_ref().as_str() {
                "linear" => Interpolation::Linear,
                "pchip" => Interpolation::Pchip,
                o => return self.err(s.span(), format!("interpolation = \"{o}\": valid values are \"linear\" (default) and \"pchip\"")),
            },
        };
        let policy = self.extrapolation(extrapolate)?;
        if let (Some(w), Extrapolation::Error) = (whirl, policy) {
            return self.err(w.span(), "a table over whirl frequencies needs extrapolate = \"hold\" or \"linear\": a mode's whirl frequency is found while the analysis runs and may fall outside whirl_cpm");
        }
        Ok(Axes { speeds: self.axis(speeds, "speeds_rpm")?, whirl: self.axis(whirl, "whirl_cpm")?, interpolation, extend: policy == Extrapolation::Linear })
    }

    /// A table axis (`speeds_rpm` or `whirl_cpm`): non-empty, finite, non-negative, strictly
    /// increasing.
    fn axis(&self, v: &Option<S<Vec<f64>>>, key: &str) -> Result<Option<Vec<f64>>, InputError> {
        let Some(s) = v else { return Ok(None) };
        let x = s.get_ref();
        if x.is_empty() {
            return self.err(s.span(), format!("{key} is empty; give at least one value"));
        }
        for w in x.windows(2) {
            if !(w[1] > w[0]) {
                return self.err(s.span(), format!("{key} must be strictly increasing ({} is followed by {})", w[0], w[1]));
            }
        }
        if x.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return self.err(s.span(), format!("{key} must be finite and non-negative"));
        }
        Ok(Some(x.clone()))
    }

    /// One coefficient's table on the connection's axes, SI.
    fn table(&self, c: &S<Coef>, name: &str, axes: &Axes, q: Q) -> Result<SpeedTable, InputError> {
        let f = self.units.to_si(q);
        let checked = |vals: &[f64]| -> Result<Vec<f64>, InputError> {
            match vals.iter().find(|v| !in_range(*v * f)) {
                Some(v) => self.err(c.span(), out_of_range(name, *v)),
                None => Ok(vals.iter().map(|v| v * f).collect()),
            }
        };
        let versus_speed = |vals: Vec<f64>| match &axes.speeds {
            Some(sp) => SpeedTable::table(sp.clone(), vals, axes.interpolation, axes.extend),
            None => SpeedTable::Constant(vals[0]),
        };
        match (c.get_ref(), &axes.speeds, &axes.whirl) {
            (Coef::Scalar(v), _, _) => Ok(SpeedTable::Constant(checked(&[*v])?[0])),
            (Coef::Array(vals), Some(sp), None) => {
                if vals.len() != sp.len() {
                    return self.err(c.span(), format!("{name} has {} values but speeds_rpm has {}; give one value per speed", vals.len(), sp.len()));
                }
                Ok(versus_speed(checked(vals)?))
            }
            (Coef::Array(vals), None, Some(wf)) => {
                if vals.len() != wf.len() {
                    return self.err(c.span(), format!("{name} has {} values but whirl_cpm has {}; give one value per whirl frequency", vals.len(), wf.len()));
                }
                let columns = checked(vals)?.into_iter().map(SpeedTable::Constant).collect();
                SpeedTable::whirl(wf.clone(), columns, axes.interpolation, axes.extend).or_else(|e| self.err(c.span(), format!("{name}: {e}")))
            }
            (Coef::Array(_), Some(sp), Some(wf)) => self.err(
                c.span(),
                format!(
                    "{name} is one row but the connection has speeds_rpm and whirl_cpm; give {} rows (one per speed) of {} values (one per whirl frequency)",
                    sp.len(),
                    wf.len()
                ),
            ),
            (Coef::Array(_), None, None) => {
                self.err(c.span(), format!("{name} is a table but the connection has no speeds_rpm; add speeds_rpm = [...] or give one number"))
            }
            (Coef::Grid(rows), Some(sp), Some(wf)) => {
                if rows.len() != sp.len() {
                    return self.err(c.span(), format!("{name} has {} rows but speeds_rpm has {}; give one row per speed", rows.len(), sp.len()));
                }
                if let Some(r) = rows.iter().find(|r| r.len() != wf.len()) {
                    return self.err(
                        c.span(),
                        format!("a row of {name} has {} values but whirl_cpm has {}; give one value per whirl frequency in each row", r.len(), wf.len()),
                    );
                }
                let rows = rows.iter().map(|r| checked(r)).collect::<Result<Vec<_>, _>>()?;
                let columns = (0..wf.len()).map(|k| versus_speed(rows.iter().map(|r| r[k]).collect())).collect();
                SpeedTable::whirl(wf.clone(), columns, axes.interpolation, axes.extend).or_else(|e| self.err(c.span(), format!("{name}: {e}")))
            }
            (Coef::Grid(_), _, _) => self
                .err(c.span(), format!("{name} has rows (one per speed, one value per whirl frequency): the connection needs both speeds_rpm and whirl_cpm")),
        }
    }

    /// The connection's name: `name`, its deprecated spelling `id`, or `<kind><n>`.
    fn conn_name(&mut self, name: &Option<S<String>>, id: &Option<S<String>>, kind: ConnectionKind, n: usize) -> Result<String, InputError> {
        let key = renamed(self, name, id, &format!("a {}'s name", kind.as_str()), "name", "id")?;
        Ok(key.as_ref().map(|s| s.get_ref().clone()).unwrap_or_else(|| format!("{}{}", kind.as_str(), n + 1)))
    }

    pub(super) fn build_bearing(&mut self, b: &S<BearingIn>, n: usize) -> Result<Connection, InputError> {
        let r = b.get_ref();
        let (i, j) = match (&r.stations, &r.z) {
            (Some(st), None) => {
                if let Some(sh) = &r.shaft {
                    return self.err(sh.span(), "shaft goes with z (which shaft's station at that position); with stations = [i, j] leave it out");
                }
                self.station_pair(st, false)?
            }
            (None, Some(_)) => (self.place(b.span(), "a bearing", &None, &r.z, &r.shaft)?, 0),
            (Some(st), Some(_)) => {
                return self.err(st.span(), "give a bearing's stations = [i, j] or z = the axial position of the station it holds to ground, not both");
            }
            (None, None) => {
                return self.err(b.span(), "a bearing needs stations = [i, j] (j = 0: ground), or z = the axial position of the station it holds to ground");
            }
        };
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Bearing, n)?;
        let tables = [r.journal.as_ref().map(|t| t.span()), r.seal.as_ref().map(|t| t.span()), r.labyrinth.as_ref().map(|t| t.span())];
        if let Some(second) = tables.iter().flatten().nth(1) {
            return self.err(second.clone(), "a bearing is one of a journal bearing ([bearing.journal]), an annular seal ([bearing.seal]) or a labyrinth seal ([bearing.labyrinth]), not several");
        }
        if let Some(jn) = &r.journal {
            return self.journal_bearing(r, jn, &name, i, j);
        }
        if let Some(sl) = &r.seal {
            return self.seal(r, sl, &name, i, j);
        }
        if let Some(lb) = &r.labyrinth {
            return self.labyrinth(r, lb, &name, i, j);
        }
        let axes = self.axes(&r.speeds_rpm, &r.whirl_cpm, &r.interpolation, &r.extrapolate)?;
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
                let t = self.table(v, name, &axes, if is_k { Q::Stiffness } else { Q::Damping })?;
                if is_k { law.k[a][bb] = Some(t) } else { law.c[a][bb] = Some(t) }
            }
        }
        for (v, name, a, bb) in [(&r.mxx, "mxx", 0, 0), (&r.mxy, "mxy", 0, 1), (&r.myx, "myx", 1, 0), (&r.myy, "myy", 1, 1)] {
            if let Some(v) = v {
                law.m[a][bb] = Some(self.table(v, name, &axes, Q::Mass)?);
            }
        }
        // a direct coefficient given for one direction only is the other's too (kyy = kxx,
        // cyy = cxx, myy = mxx, and the reverse), as in ROSS: an isotropic bearing is written once
        for t in [&mut law.k, &mut law.c, &mut law.m] {
            match (&t[0][0], &t[1][1]) {
                (Some(x), None) => t[1][1] = Some(x.clone()),
                (None, Some(y)) => t[0][0] = Some(y.clone()),
                _ => {}
            }
        }
        let mut c = Connection::new(&name, ConnectionKind::Bearing, i, j, law);
        c.extrapolation = self.extrapolation(&r.extrapolate)?;
        Ok(c)
    }

    /// A bearing whose coefficients a `[bearing.journal]` or `[bearing.seal]` table computes
    /// has none of its own.
    fn no_coefficients(&self, r: &BearingIn, table: std::ops::Range<usize>, what: &str) -> Result<(), InputError> {
        let given = [&r.kxx, &r.kxy, &r.kyx, &r.kyy, &r.cxx, &r.cxy, &r.cyx, &r.cyy, &r.mxx, &r.mxy, &r.myx, &r.myy].iter().any(|c| c.is_some());
        if given || r.speeds_rpm.is_some() || r.whirl_cpm.is_some() || r.interpolation.is_some() || r.extrapolate.is_some() {
            return self.err(table, format!("a bearing with a {what} table computes its coefficients at every speed; leave out kxx … cyy, mxx … myy, speeds_rpm, whirl_cpm, interpolation and extrapolate"));
        }
        Ok(())
    }

    /// A film's radial clearance, SI: positive and a small fraction of the `diameter` (`typical`
    /// says what such films run at).
    fn radial_clearance(&self, v: &S<f64>, diameter: f64, typical: &str) -> Result<f64, InputError> {
        let clearance = self.f().positive(v, "radial_clearance", Q::Length)?;
        if clearance >= 0.05 * diameter {
            return self.err(v.span(), format!("radial_clearance must be a small fraction of the diameter (below 5 %; {typical})"));
        }
        Ok(clearance)
    }

    /// A `[[bearing]]` with a `[bearing.seal]` table: a plain annular liquid seal.
    fn seal(&self, r: &BearingIn, sl: &S<SealIn>, name: &str, i: usize, j: usize) -> Result<Connection, InputError> {
        self.no_coefficients(r, sl.span(), "[bearing.seal]")?;
        let sr = sl.get_ref();
        let f = self.f();
        let diameter = f.positive(&sr.diameter, "diameter", Q::Length)?;
        let length = f.positive(&sr.length, "length", Q::Length)?;
        if length > 0.5 * diameter {
            return self.err(
                sr.length.span(),
                "the seal's length is more than half its diameter: whirl's annular seal is the short-seal solution (L/D up to 0.5); give a longer seal's coefficients in a table",
            );
        }
        let clearance = self.radial_clearance(&sr.radial_clearance, diameter, "annular seals run at about 0.1 % to 0.5 %")?;
        let pressure_drop = f.positive(&sr.pressure_drop, "pressure_drop", Q::Stress)?;
        let density = f.density(&sr.density, &sr.weight_density, sl.span(), "a seal's liquid", false)?;
        let viscosity = f.positive(&sr.viscosity, "viscosity", Q::Stress)?;
        let inlet_loss = match &sr.inlet_loss {
            Some(v) => f.nonneg(v, "inlet_loss", Q::Ratio)?,
            None => 0.1,
        };
        let n0 = match &sr.friction_n {
            Some(v) => f.positive(v, "friction_n", Q::Ratio)?,
            None => 0.066,
        };
        let m0 = match &sr.friction_m {
            Some(v) if *v.get_ref() > -1.0 && *v.get_ref() < 0.0 => *v.get_ref(),
            Some(v) => return self.err(v.span(), "friction_m must lie between −1 and 0 (Hirs' exponent; −0.25 for smooth surfaces)"),
            None => -0.25,
        };
        let law = AnnularSeal { radius: diameter / 2.0, length, clearance, pressure_drop, density, viscosity, inlet_loss, friction: (n0, m0) };
        Ok(Connection::new(name, ConnectionKind::Bearing, i, j, law))
    }

    /// A `[[bearing]]` with a `[bearing.labyrinth]` table: a labyrinth gas seal.
    fn labyrinth(&self, r: &BearingIn, lb: &S<LabyrinthIn>, name: &str, i: usize, j: usize) -> Result<Connection, InputError> {
        use crate::model::law::{CavityTemperature, LabyrinthSeal, Teeth};
        self.no_coefficients(r, lb.span(), "[bearing.labyrinth]")?;
        let lr = lb.get_ref();
        let f = self.f();
        let diameter = f.positive(&lr.diameter, "diameter", Q::Length)?;
        let clearance = self.radial_clearance(&lr.radial_clearance, diameter, "labyrinths run at about 0.1 % to 0.5 %")?;
        let teeth = match *lr.teeth.get_ref() {
            n @ 2..=10_000 => n as usize,
            n => return self.err(lr.teeth.span(), format!("teeth = {n}: a labyrinth needs at least 2 teeth (one cavity between them)")),
        };
        let pitch = f.positive(&lr.pitch, "pitch", Q::Length)?;
        let tooth_height = f.positive(&lr.tooth_height, "tooth_height", Q::Length)?;
        let tooth_width = f.positive(&lr.tooth_width, "tooth_width", Q::Length)?;
        if tooth_width >= pitch {
            return self.err(lr.tooth_width.span(), "tooth_width must be less than the pitch (the tooth's tip is part of each pitch)");
        }
        let teeth_on = match lr.teeth_on.get_ref().as_str() {
            "stator" => Teeth::Stator,
            "rotor" => Teeth::Rotor,
            "both" => Teeth::Interlocking,
            o => return self.err(lr.teeth_on.span(), format!("teeth_on = \"{o}\": valid values are \"stator\", \"rotor\" and \"both\" (interlocking)")),
        };
        let inlet = f.positive(&lr.inlet_pressure, "inlet_pressure", Q::Stress)?;
        let outlet = f.positive(&lr.outlet_pressure, "outlet_pressure", Q::Stress)?;
        if outlet >= inlet {
            return self.err(lr.outlet_pressure.span(), "outlet_pressure must be below inlet_pressure (the gas leaks from the inlet to the outlet)");
        }
        let t_in = crate::units::absolute_temperature_to_si(self.units, *lr.inlet_temperature.get_ref());
        if !(t_in > 0.0 && t_in.is_finite()) {
            return self.err(
                lr.inlet_temperature.span(),
                format!("inlet_temperature must be above absolute zero ({})", crate::units::absolute_temperature_label(self.units)),
            );
        }
        let preswirl = f.finite(&lr.preswirl, "preswirl", Q::Ratio)?;
        let gas = self.labyrinth_gas(lb, t_in)?;
        let cavity_temperature = match lr.cavity_temperature.as_ref().map(|c| (c, c.get_ref().as_str())) {
            None | Some((_, "inlet")) => CavityTemperature::Inlet,
            Some((c, "isentropic")) => {
                if gas.sutherland.is_nan() {
                    return self.err(c.span(), "cavity_temperature = \"isentropic\" lets the temperature fall along the seal: give the gas's sutherland constant for its viscosity there");
                }
                CavityTemperature::Isentropic
            }
            Some((c, o)) => {
                return self.err(c.span(), format!("cavity_temperature = \"{o}\": valid values are \"inlet\" (the jets dissipated, the default) and \"isentropic\" (each cavity at its throat's temperature)"));
            }
        };
        let mut law = LabyrinthSeal::new(diameter / 2.0, clearance, teeth, (pitch, tooth_height, tooth_width), teeth_on, (inlet, outlet, t_in), preswirl, gas);
        law.cavity_temperature = cavity_temperature;
        if let Some(cd) = &lr.discharge_coefficient {
            match *cd.get_ref() {
                x if x > 0.0 && x <= 1.0 => law.discharge = Some(x),
                x => return self.err(cd.span(), format!("discharge_coefficient = {x}: must lie in (0, 1]")),
            }
        }
        law.at_whirl = self.at_whirl(&lr.coefficients, "coefficients", "at the running speed")?.is_some();
        if let Err(problem) = law.validate() {
            return self.err(lb.span(), format!("the labyrinth cannot be computed: {problem}"));
        }
        Ok(Connection::new(name, ConnectionKind::Bearing, i, j, law))
    }

    /// A labyrinth's gas: "air", or the molar mass, γ, viscosity at the inlet temperature `t_in`
    /// (K) and Sutherland's constant given.
    fn labyrinth_gas(&self, lb: &S<LabyrinthIn>, t_in: f64) -> Result<crate::model::law::Gas, InputError> {
        use crate::model::law::{Gas, UNIVERSAL_GAS_CONSTANT};
        let lr = lb.get_ref();
        let f = self.f();
        let properties = [&lr.molar_mass, &lr.gamma, &lr.viscosity, &lr.sutherland];
        match lr.gas.as_ref().map(|g| (g, g.get_ref().as_str())) {
            Some((_, "air")) => {
                if let Some(p) = properties.iter().find_map(|p| p.as_ref()) {
                    return self.err(
                        p.span(),
                        "gas = \"air\" has its own molar_mass, gamma, viscosity and sutherland: leave them out, or leave out gas and give all of them",
                    );
                }
                Ok(Gas::air())
            }
            Some((g, o)) => self.err(
                g.span(),
                format!("gas = \"{o}\": the gas whirl knows is \"air\"; for another, leave out gas and give molar_mass, gamma and viscosity (and sutherland)"),
            ),
            None => {
                let at = lb.span().start;
                let need = |v: &'_ Option<S<f64>>, field: &str| -> Result<S<f64>, InputError> {
                    v.clone().ok_or_else(|| self.map.error(at, format!("a labyrinth's gas needs {field}, or gas = \"air\"")))
                };
                let molar_mass = f.positive(&need(&lr.molar_mass, "molar_mass (kg/kmol)")?, "molar_mass", Q::Ratio)?;
                let gm = need(&lr.gamma, "gamma (the ratio of specific heats)")?;
                let gamma = *gm.get_ref();
                if !(gamma > 1.0 && gamma <= 5.0 / 3.0) {
                    return self.err(gm.span(), format!("gamma = {gamma}: the ratio of specific heats of a gas lies in (1, 5/3]"));
                }
                let viscosity = f.positive(&need(&lr.viscosity, "viscosity (at the inlet temperature)")?, "viscosity", Q::Stress)?;
                let sutherland = match &lr.sutherland {
                    Some(v) => f.nonneg(v, "sutherland", Q::TemperatureDifference)?,
                    None => f64::NAN,
                };
                Ok(Gas { gas_constant: UNIVERSAL_GAS_CONSTANT / molar_mass, gamma, viscosity, reference_temperature: t_in, sutherland })
            }
        }
    }

    /// A `key = "synchronous" | "whirl"` choice: the span of a "whirl" (each mode's own whirl
    /// frequency), `None` for "synchronous" (`synchronous` says what it means; the default) or
    /// no key, an error naming both for anything else.
    fn at_whirl(&self, v: &Option<S<String>>, key: &str, synchronous: &str) -> Result<Option<std::ops::Range<usize>>, InputError> {
        match v.as_ref().map(|c| (c, c.get_ref().as_str())) {
            None | Some((_, "synchronous")) => Ok(None),
            Some((c, "whirl")) => Ok(Some(c.span())),
            Some((c, o)) => self.err(
                c.span(),
                format!("{key} = \"{o}\": valid values are \"synchronous\" ({synchronous}, the default) and \"whirl\" (at each mode's own whirl frequency)"),
            ),
        }
    }

    /// A `[[bearing]]` with a `[bearing.journal]` table: no coefficients of its own.
    fn journal_bearing(&self, r: &BearingIn, jn: &S<JournalIn>, name: &str, i: usize, j: usize) -> Result<Connection, InputError> {
        self.no_coefficients(r, jn.span(), "[bearing.journal]")?;
        let jr = jn.get_ref();
        let model = match jr.model.as_ref().map(|m| m.get_ref().as_str()) {
            Some("short") => FilmModel::Short,
            None | Some("finite") => FilmModel::Finite,
            Some(o) => {
                return self.err(
                    jr.model.as_ref().unwrap().span(),
                    format!("model = \"{o}\": valid values are \"finite\" (the Reynolds equation on the whole film, the default) and \"short\" (the short-bearing theory, for L/D up to about 0.5)"),
                );
            }
        };
        let f = self.f();
        let diameter = f.positive(&jr.diameter, "diameter", Q::Length)?;
        let length = f.positive(&jr.length, "length", Q::Length)?;
        let clearance = self.radial_clearance(&jr.radial_clearance, diameter, "journal bearings run at 0.05 % to 0.3 %")?;
        let viscosity = f.positive(&jr.viscosity, "viscosity", Q::Stress)?;
        let load = f.positive(&jr.load, "load", Q::Force)?;
        let angle = match &jr.load_angle_deg {
            Some(a) if a.get_ref().is_finite() => a.get_ref().to_radians(),
            Some(a) => return self.err(a.span(), "load_angle_deg must be finite (degrees from x towards y; −90 is downward)"),
            None => -std::f64::consts::FRAC_PI_2,
        };
        let bearing = JournalBearing::new(model, diameter, length, clearance, viscosity, load, angle);
        let bearing = match &jr.pads {
            None => bearing,
            Some(pads) if model == FilmModel::Short => {
                return self.err(pads.span(), "pads need the finite film: leave out model or give model = \"finite\"");
            }
            Some(pads) => bearing.with_pads(self.pads(pads)?, jr.tilting.as_ref().is_some_and(|t| *t.get_ref())),
        };
        if let (Some(t), None) = (&jr.tilting, &jr.pads) {
            return self.err(t.span(), "tilting needs pads: give the pads = [...] that tilt");
        }
        let bearing = match self.at_whirl(&jr.tilt_reduction, "tilt_reduction", "the pads' tilts reduced at the running speed")? {
            None => bearing,
            Some(_) if bearing.tilting => bearing.with_whirl_reduction(),
            Some(r) => return self.err(r, "tilt_reduction applies to tilting pads: give tilting = true"),
        };
        let bearing = self.pad_support(jr, bearing)?;
        Ok(Connection::new(name, ConnectionKind::Bearing, i, j, bearing))
    }

    /// The tilting pads' pivots and inertia of a `[bearing.journal]` (`pivot_stiffness`,
    /// `pad_mass`, `pad_inertia` with `pad_thickness`), refused on a bore that does not tilt.
    fn pad_support(&self, jr: &JournalIn, bearing: JournalBearing) -> Result<JournalBearing, InputError> {
        let given =
            [(&jr.pivot_stiffness, "pivot_stiffness"), (&jr.pad_mass, "pad_mass"), (&jr.pad_inertia, "pad_inertia"), (&jr.pad_thickness, "pad_thickness")];
        let Some((first, field)) = given.iter().find_map(|(v, f)| v.as_ref().map(|v| (v, *f))) else { return Ok(bearing) };
        if !bearing.tilting {
            return self.err(first.span(), format!("{field} applies to tilting pads: give pads = [...] with tilting = true"));
        }
        let f = self.f();
        let pivot_stiffness = jr.pivot_stiffness.as_ref().map(|v| f.positive(v, "pivot_stiffness", Q::Stiffness)).transpose()?;
        let mass = jr.pad_mass.as_ref().map(|v| f.nonneg(v, "pad_mass", Q::Mass)).transpose()?.unwrap_or(0.0);
        if let (Some(m), None) = (&jr.pad_mass, pivot_stiffness) {
            return self.err(m.span(), "pad_mass moves only on a flexible pivot: give pivot_stiffness too (a rigid pivot holds the pad's mass still)");
        }
        let inertia = jr.pad_inertia.as_ref().map(|v| f.nonneg(v, "pad_inertia", Q::Inertia)).transpose()?.unwrap_or(0.0);
        let thickness = jr.pad_thickness.as_ref().map(|v| f.positive(v, "pad_thickness", Q::Length)).transpose()?;
        let thickness = match (&jr.pad_inertia, thickness) {
            (Some(_), Some(t)) => t,
            (Some(i), None) => return self.err(i.span(), "pad_inertia needs pad_thickness, the pads' radial thickness, for the pivots' radius"),
            (None, Some(_)) => {
                return self.err(
                    jr.pad_thickness.as_ref().unwrap().span(),
                    "pad_thickness sets the pivots' radius for pad_inertia: give pad_inertia too, or leave it out",
                );
            }
            (None, None) => 0.0,
        };
        Ok(bearing.with_pad_support(PadSupport { pivot_stiffness, mass, inertia, thickness }))
    }

    /// The `pads` of a `[bearing.journal]`: each arc within (0°, 360°], preload in [0, 1), offset
    /// in [0, 1], no two overlapping.
    fn pads(&self, pads: &S<Vec<S<PadIn>>>) -> Result<Vec<Pad>, InputError> {
        if pads.get_ref().is_empty() {
            return self.err(pads.span(), "pads is empty: give at least one pad, or leave pads out for the plain 360° bore");
        }
        let mut out: Vec<Pad> = Vec::new();
        for (n, pd) in pads.get_ref().iter().enumerate() {
            let p = pd.get_ref();
            let (angle, arc) = (*p.angle_deg.get_ref(), *p.arc_deg.get_ref());
            if !angle.is_finite() {
                return self.err(p.angle_deg.span(), format!("pad {n}: angle_deg must be finite (the pivot, degrees from x towards y)"));
            }
            if !(arc > 0.0 && arc <= 360.0) {
                return self.err(p.arc_deg.span(), format!("pad {n}: arc_deg = {arc} must lie in (0, 360] degrees"));
            }
            let preload = p.preload.as_ref().map_or(0.0, |v| *v.get_ref());
            if !(0.0..1.0).contains(&preload) {
                return self.err(
                    p.preload.as_ref().unwrap().span(),
                    format!("pad {n}: preload = {preload} must lie in [0, 1) (1 − bearing clearance / pad clearance)"),
                );
            }
            let offset = p.offset.as_ref().map_or(0.5, |v| *v.get_ref());
            if !(0.0..=1.0).contains(&offset) {
                return self.err(
                    p.offset.as_ref().unwrap().span(),
                    format!("pad {n}: offset = {offset} must lie in [0, 1] (the pivot's place along the arc from its leading edge)"),
                );
            }
            let pad = Pad { pivot: angle.to_radians(), arc: arc.to_radians(), preload, offset };
            // two arcs overlap when one's leading edge lies inside the other, on the circle
            let inside = |a: &Pad, b: &Pad| (b.leading() - a.leading()).rem_euclid(std::f64::consts::TAU) < a.arc - 1e-12;
            if let Some(m) = out.iter().position(|q| inside(q, &pad) || inside(&pad, q)) {
                return self.err(pd.span(), format!("pad {n} overlaps pad {m}: the pads' arcs must not share any part of the bore"));
            }
            out.push(pad);
        }
        Ok(out)
    }

    pub(super) fn build_support(&mut self, s: &S<SupportIn>, n: usize) -> Result<Connection, InputError> {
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

    pub(super) fn build_general(&mut self, g: &S<GeneralIn>, n: usize) -> Result<Connection, InputError> {
        let r = g.get_ref();
        let (i, j) = self.station_pair(&r.stations, false)?;
        let axes = self.axes(&r.speeds_rpm, &r.whirl_cpm, &r.interpolation, &r.extrapolate)?;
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
                let t = self.table(v, &name, &axes, q)?;
                if is_k { law.k[a][b] = Some(t) } else { law.c[a][b] = Some(t) }
            }
        }
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Connection, n)?;
        let mut c = Connection::new(&name, ConnectionKind::Connection, i, j, law);
        c.extrapolation = self.extrapolation(&r.extrapolate)?;
        Ok(c)
    }

    pub(super) fn build_interface(&mut self, f: &S<InterfaceIn>, n: usize) -> Result<Connection, InputError> {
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
                InterfaceKey::TangentialRatio => r.tangential_ratio.as_ref().map(|v| v.span()),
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
            tangential_ratio: r.tangential_ratio.as_ref().map(|v| *v.get_ref()),
            translational_stiffness: fl.opt_nonneg(&r.translational_stiffness, "translational_stiffness", Q::Stiffness)?,
            translational_damping: fl.opt_nonneg(&r.translational_damping, "translational_damping", Q::Damping)?,
        };
        let built = (law.build)(&params).map_err(|e| self.map.error(e.key.and_then(given).unwrap_or(f.span()).start, e.message))?;
        let name = self.conn_name(&r.name, &r.id, ConnectionKind::Interface, n)?;
        Ok(Connection::new_shared(&name, ConnectionKind::Interface, i, j, built))
    }

    /// A rigid tie between two stations.
    pub(super) fn read_tie(&mut self, t: &S<TieIn>) -> Result<(), InputError> {
        let st = &t.get_ref().stations;
        let (i, j) = self.station_pair(st, true)?;
        let r = self.b.tie(i, j).map(|_| ());
        self.placed(st.span(), r)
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
