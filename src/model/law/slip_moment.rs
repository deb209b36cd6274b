//! The slip moment of a friction interface: a constant, or from the interference fit at the
//! running speed (theory manual §4.6): `M_s(Ω) = 4 μ p(Ω) L R²` (Jafri 2007, eq. 40–43 with the
//! fit's contact pressure p from App. A), zero once the fit has lost contact.

use std::sync::{Arc, Mutex};

use crate::fit::{FitModel, friction_moment_capacity};

/// Where a friction law's slip moment comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum SlipMoment {
    /// a fixed M_s, N·m
    Constant(f64),
    /// from a fit: interface `interface` (0-based) of `fit`, friction coefficient `mu`, axial
    /// contact length `length` (m); R is that interface's radius
    Fit {
        /// the rings and their interferences
        fit: Arc<FitModel>,
        /// which of its interfaces, 0-based
        interface: usize,
        /// friction coefficient μ
        mu: f64,
        /// axial contact length L, m
        length: f64,
        /// the last spin asked for and its M_s
        last: LastValue,
    },
}

/// The last `(spin, M_s)` of a fit's slip moment: a time step asks for it at one spin in every
/// Newton iteration of every friction law, and the fit's solve costs more than the rest of the
/// law. Clones start empty; it never takes part in comparisons.
#[derive(Debug, Default)]
pub struct LastValue(Mutex<Option<(f64, f64)>>);

impl Clone for LastValue {
    fn clone(&self) -> Self {
        LastValue::default()
    }
}

impl PartialEq for LastValue {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Default for SlipMoment {
    fn default() -> Self {
        SlipMoment::Constant(0.0)
    }
}

impl SlipMoment {
    /// M_s at the shaft's spin `spin` (rad/s), N·m.
    pub fn at(&self, spin: f64) -> f64 {
        match self {
            SlipMoment::Constant(m) => *m,
            SlipMoment::Fit { fit, interface, mu, length, last } => {
                let mut last = last.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                if let Some((s, m)) = *last
                    && s == spin
                {
                    return m;
                }
                let p = fit.state(spin.abs()).pressure[*interface];
                let m = friction_moment_capacity(*mu, p.max(0.0), *length, fit.radius(*interface));
                *last = Some((spin, m));
                m
            }
        }
    }
}
