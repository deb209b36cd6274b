//! The slip moment of a friction interface from the contact pressure of an interference fit.

use std::path::Path;

use super::connections::InterfaceIn;
use super::{Reader, S, num};
use crate::error::InputError;
use crate::model::law::SlipMoment;

impl Reader<'_> {
    /// The slip moment from a fit file (`fit`, `fit_interface`, `friction`), for a friction law;
    /// `None` when the interface gives no `fit`.
    pub(super) fn slip_from_fit(&self, r: &InterfaceIn, f: &S<InterfaceIn>, friction_law: bool, law: &str) -> Result<Option<SlipMoment>, InputError> {
        let Some(file) = &r.fit else {
            for (k, span) in [
                ("fit_interface", r.fit_interface.as_ref().map(|v| v.span())),
                ("friction", r.friction.as_ref().map(|v| v.span())),
                ("heating_ring", r.heating_ring.as_ref().map(|v| v.span())),
                ("heating_rate", r.heating_rate.as_ref().map(|v| v.span())),
            ] {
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
        let (fm, _, _) = crate::io::fit_file::load_fit(&path).map_err(|e| self.map.error(file.span().start, format!("fit = \"{}\": {e}", file.get_ref())))?;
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
        let heating = self.heating(r, &fm)?;
        Ok(Some(SlipMoment::Fit { fit: std::sync::Arc::new(fm), interface: k, mu, length, heating, last: Default::default() }))
    }
}

impl Reader<'_> {
    /// A ring of the fit heated in time (`heating_ring`, 1-based, and `heating_rate`, K/s or
    /// °F/s), or none.
    fn heating(&self, r: &InterfaceIn, fm: &crate::fit::FitModel) -> Result<Option<crate::model::law::Heating>, InputError> {
        match (&r.heating_ring, &r.heating_rate) {
            (None, None) => Ok(None),
            (Some(v), None) => self.err(v.span(), "heating_ring goes with heating_rate (the ring's temperature rise per second)"),
            (None, Some(v)) => self.err(v.span(), "heating_rate goes with heating_ring (the fit file's ring, 1 for the innermost)"),
            (Some(ring), Some(rate)) => {
                let k = *ring.get_ref();
                if !(1..=fm.rings.len() as i64).contains(&k) {
                    return self.err(ring.span(), format!("heating_ring = {k}: the fit has rings 1..{}", fm.rings.len()));
                }
                let k = (k - 1) as usize;
                if fm.rings[k].thermal_expansion == 0.0 {
                    return self.err(ring.span(), format!("the fit file's ring {} has no thermal_expansion: heating it changes nothing", k + 1));
                }
                let x = *rate.get_ref();
                if !x.is_finite() {
                    return self.err(rate.span(), format!("heating_rate = {}: must be a finite rate of temperature rise per second", num(x)));
                }
                let rate_si = x * self.units.to_si(crate::units::Quantity::TemperatureDifference);
                Ok(Some(crate::model::law::Heating { ring: k, rate: rate_si }))
            }
        }
    }
}
