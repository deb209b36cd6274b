//! Reading a fit file (`whirl fit`, format in `docs/fit.md`): concentric rings from the inside
//! out and the interference at each interface.

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::model_file::{Fields, parse_units};
use super::source::SourceMap;
use crate::error::InputError;
use crate::fit::{FitInterface, FitModel, Plane, Ring};
use crate::units::{Quantity as Q, UnitSystem};

type S<T> = Spanned<T>;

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
    /// 1/K, or 1/°F in US files
    thermal_expansion: Option<S<f64>>,
    /// K, or °F in US files: the rise from the temperature at which the interferences are given
    temperature_rise: Option<S<f64>>,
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
/// `docs/fit.md`. Returns the model (SI), its unit system and title.
pub fn load_fit(path: &Path) -> Result<(FitModel, UnitSystem, String), InputError> {
    parse_fit(path, &super::read_text(path, "fit file")?)
}

/// Parse a fit file's text (`path` names it in errors).
pub fn parse_fit(path: &Path, text: &str) -> Result<(FitModel, UnitSystem, String), InputError> {
    let map = SourceMap::new(path, text);
    let raw: FitFileIn = toml::from_str(text).map_err(|e| map.error(e.span().map(|s| s.start).unwrap_or(0), e.message().trim().to_string()))?;
    let b = Fields { map: &map, units: parse_units(&map, &raw.units)? };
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
    let rings = raw.ring.iter().enumerate().map(|(k, r)| read_ring(&b, k, r)).collect::<Result<Vec<Ring>, InputError>>()?;
    if raw.interface.len() != rings.len() - 1 {
        return Err(map.whole(format!(
            "{} rings need {} [[interface]] tables (one between each pair, inside out), found {}",
            rings.len(),
            rings.len() - 1,
            raw.interface.len()
        )));
    }
    let interfaces =
        raw.interface.iter().enumerate().map(|(k, f)| read_interface(&b, &raw, &rings, k, f)).collect::<Result<Vec<FitInterface>, InputError>>()?;
    Ok((FitModel { rings, interfaces, plane }, b.units, raw.title.unwrap_or_default()))
}

/// Ring `k` (0-based, from the inside out) of a fit file, SI.
fn read_ring(b: &Fields, k: usize, r: &S<RingIn>) -> Result<Ring, InputError> {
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
    let nu = b.poisson(&x.nu)?;
    let rho = b.density(&x.density, &x.weight_density, r.span(), "a ring", false)?;
    let yield_stress = b.positive(&x.yield_stress, "yield", Q::Stress)?;
    let length = match &x.length {
        Some(l) => Some(b.positive(l, "length", Q::Length)?),
        None => None,
    };
    let thermal_expansion = b.opt_nonneg(&x.thermal_expansion, "thermal_expansion", Q::ThermalExpansion)?;
    let temperature_rise = match &x.temperature_rise {
        Some(t) => b.finite(t, "temperature_rise", Q::TemperatureDifference)?,
        None => 0.0,
    };
    if temperature_rise != 0.0 && x.thermal_expansion.is_none() {
        return b.err(
            x.temperature_rise.as_ref().unwrap().span(),
            "a ring with a temperature_rise needs its thermal_expansion (1/K, or 1/°F in US files; steel about 1.2e-5 1/K, aluminium 2.3e-5)",
        );
    }
    let name = x.name.clone().unwrap_or_else(|| format!("ring {}", k + 1));
    Ok(Ring { thermal_expansion, temperature_rise, ..Ring::new(&name, ri, ro, e, nu, rho, yield_stress, length) })
}

/// Interface `k` (between rings k and k + 1) of a fit file, SI: its interference (radial, or
/// from a tapered sleeve), friction coefficient and contact length.
fn read_interface(b: &Fields, raw: &FitFileIn, rings: &[Ring], k: usize, f: &S<FitInterfaceIn>) -> Result<FitInterface, InputError> {
    let x = f.get_ref();
    let (ro, ri) = (rings[k].outer_radius, rings[k + 1].inner_radius);
    if (ro - ri).abs() > 1e-3 * ro {
        let l = b.units.to_si(Q::Length);
        return b.err(
            raw.ring[k + 1].get_ref().inner_radius.span(),
            format!(
                "ring {} (inner_radius {}) does not touch ring {} (outer_radius {}): nominal radii must agree within 0.1 %; give the fit as interference",
                k + 2,
                ri / l,
                k + 1,
                ro / l
            ),
        );
    }
    let delta = match (&x.interference, &x.tapered_sleeve) {
        (Some(d), None) => {
            if *d.get_ref() < 0.0 {
                return b.err(d.span(), format!("interference = {}: a radial interference must be zero or positive (a clearance is not a fit)", d.get_ref()));
            }
            b.nonneg(d, "interference", Q::Length)?
        }
        (None, Some(t)) => {
            let t = t.get_ref();
            let taper = b.positive(&t.taper, "taper", Q::Ratio)?;
            let (sd, dd) = (b.positive(&t.s, "s", Q::Length)?, b.positive(&t.d, "d", Q::Length)?);
            let d = crate::fit::tapered_sleeve(taper, sd, dd);
            if !(d >= 0.0) {
                return b.err(t.d.span(), format!("the tapered-sleeve fit (T/2)(S − D) = {} is negative; D must not exceed S", d / b.units.to_si(Q::Length)));
            }
            d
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
    Ok(FitInterface { interference: delta, friction, contact_length })
}
