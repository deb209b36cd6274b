//! Free-free modes: the rotor hung as for a rap test (Jafri 2007, App. B), with every connection
//! to ground, every non-rotating shaft and everything attached to one removed
//! ([`crate::Model::free_free`]). The zero (rigid-body) eigenvalues are counted, not reported.

use crate::Model;
use crate::analysis::modes::{self, ModalOptions, ModalResult};
use crate::assembly::System;

/// Free-free modes of `model` at `rpm` (usually 0).
pub fn free_free(model: &Model, rpm: f64, opt: ModalOptions) -> crate::Result<ModalResult> {
    let sys = System::new(&model.free_free())?;
    modes::analyze(&sys, rpm, opt)
}
