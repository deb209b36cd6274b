//! Reference rotors of whirl's own benchmarks and scale tests, built in code so that any size
//! can be had without shipping a file per size.

use crate::Model;

/// The uniform shaft of the README's scale table and `bench/ross_compare.py`: a 1.5 m steel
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
    let text = format!(
        r#"units = "si"
title = "uniform shaft, {n} elements, two disks, two damped bearings"
[[material]]
name = "steel"
density = 7810.0
e = 211e9
g = 81.2e9
[[shaft]]
name = "rotor"
  [[shaft.element]]
  length = {l:?}
  od = 0.05
  material = "steel"
  repeat = {n}
[[disk]]
station = {d1}
od = 0.28
bore = 0.05
width = 0.07
material = "steel"
[[disk]]
station = {d2}
od = 0.35
bore = 0.05
width = 0.07
material = "steel"
[[bearing]]
name = "left"
stations = [1, 0]
kxx = 1e6
kyy = 0.8e6
cxx = 100.0
cyy = 100.0
[[bearing]]
name = "right"
stations = [{last}, 0]
kxx = 1e6
kyy = 0.8e6
cxx = 100.0
cyy = 100.0
"#,
        l = 1.5 / n as f64,
        d1 = n / 3 + 1,
        d2 = 2 * n / 3 + 1,
        last = n + 1
    );
    Ok(crate::io::model_file::parse(std::path::Path::new("uniform_shaft.toml"), &text)?)
}
