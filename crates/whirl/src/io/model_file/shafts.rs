//! Materials, shafts and their elements and layers.

use serde::Deserialize;

use super::{RayleighIn, Reader, S, renamed};
use crate::error::InputError;
use crate::model::{BeamTheory, ElementSpec, LayerSpec, Material, ShaftSpec};
use crate::units::Quantity as Q;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialIn {
    pub(super) name: S<String>,
    density: Option<S<f64>>,
    weight_density: Option<S<f64>>,
    e: S<f64>,
    g: Option<S<f64>>,
    nu: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ShaftIn {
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
    /// its own beam theory (default: its shaft's)
    beam: Option<S<String>>,
    rotary_inertia: Option<bool>,
    gyroscopic: Option<bool>,
    /// constant axial force, tension positive
    axial_force: Option<S<f64>>,
    /// its own proportional damping α M_e + β K_e
    rayleigh: Option<S<RayleighIn>>,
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

impl Reader<'_> {
    pub(super) fn material(&self, name: &S<String>) -> Result<Material, InputError> {
        match self.materials.iter().find(|m| &m.name == name.get_ref()) {
            Some(m) => Ok(m.clone()),
            None => {
                let known: Vec<&str> = self.materials.iter().map(|m| m.name.as_str()).collect();
                self.err(name.span(), format!("material = \"{}\" is not defined; defined materials: [{}]", name.get_ref(), known.join(", ")))
            }
        }
    }

    pub(super) fn build_material(&self, m: &S<MaterialIn>) -> Result<Material, InputError> {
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

    pub(super) fn read_shaft(&mut self, k: usize, sh: &S<ShaftIn>) -> Result<(), InputError> {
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
        let theory = self.beam_theory(&r.beam)?.unwrap_or(BeamTheory::Timoshenko);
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
        let axial_force = match &e.axial_force {
            Some(p) => f.finite(p, "axial_force", Q::Force)?,
            None => 0.0,
        };
        let rayleigh = match &e.rayleigh {
            Some(r) => self.rayleigh(r)?,
            None => Default::default(),
        };
        Ok(ElementSpec {
            length,
            od,
            bore,
            material,
            subelements,
            repeat,
            layers,
            theory: self.beam_theory(&e.beam)?,
            rotary_inertia: e.rotary_inertia.unwrap_or(true),
            gyroscopic: e.gyroscopic.unwrap_or(true),
            axial_force,
            rayleigh,
        })
    }

    /// `beam = "timoshenko" | "euler-bernoulli"` of a shaft or an element.
    fn beam_theory(&self, beam: &Option<S<String>>) -> Result<Option<BeamTheory>, InputError> {
        match beam {
            None => Ok(None),
            Some(b) => match b.get_ref().as_str() {
                "timoshenko" => Ok(Some(BeamTheory::Timoshenko)),
                "euler-bernoulli" => Ok(Some(BeamTheory::EulerBernoulli)),
                other => self.err(b.span(), format!("beam = \"{other}\": valid values are \"timoshenko\" and \"euler-bernoulli\"")),
            },
        }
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
}
