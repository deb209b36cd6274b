//! Reference rotors of whirl's own benchmarks and scale tests, built in code so that any size
//! can be had without shipping a file per size.

use crate::Model;
use crate::model::law::Tabulated;
use crate::model::{DiskSpec, ElementSpec, Material, ModelBuilder, ShaftSpec, SpeedTable};

/// The uniform shaft of the scale benchmark and `bench/ross_compare.py`: a 1.5 m steel
/// shaft of 50 mm diameter (ρ = 7810 kg/m³, E = 211 GPa, G = 81.2 GPa; Friswell et al. 2010,
/// Example 5.9.1's material) in `n_elements` Timoshenko elements, Example 5.9.1's two disks
/// (70 mm wide, 50 mm bore, OD 280 mm and 350 mm) at stations `n/3 + 1` and `2n/3 + 1`, and
/// damped anisotropic bearings at both ends (kxx = 1 MN/m, kyy = 0.8 MN/m, cxx = cyy =
/// 100 N·s/m). It has `4 (n_elements + 1)` coordinates. `n_elements` from 3 to 10 000.
pub fn uniform_shaft(n_elements: usize) -> crate::Result<Model> {
    if !(3..=10_000).contains(&n_elements) {
        return Err(crate::Error::invalid("n_elements", n_elements.to_string(), "from 3 to 10000 elements"));
    }
    let n = n_elements;
    let steel = Material { name: "steel".into(), rho: 7810.0, e: 211e9, g: 81.2e9 };
    let mut b = ModelBuilder::new(&format!("uniform shaft, {n} elements, two disks, two damped bearings"));
    b.shaft(ShaftSpec::rotating("rotor"));
    b.element(ElementSpec { repeat: n, ..ElementSpec::tube(1.5 / n as f64, 0.05, 0.0, &steel) })?;
    b.disk(n / 3 + 1, DiskSpec::by_geometry(0.28, 0.05, 0.07, &steel))?;
    b.disk(2 * n / 3 + 1, DiskSpec::by_geometry(0.35, 0.05, 0.07, &steel))?;
    let mut bearing = Tabulated::isotropic(1e6, 100.0);
    bearing.k[1][1] = Some(SpeedTable::Constant(0.8e6));
    b.bearing("left", 1, 0, bearing.clone())?;
    b.bearing("right", n + 1, 0, bearing)?;
    b.build()
}
