//! A fluid-film bearing over a range of speeds: its equilibrium (eccentricity, attitude, journal
//! locus), film (Sommerfeld number, minimum film, peak pressure) and its eight stiffness and
//! damping coefficients (theory manual §3.4); or an annular seal's flow (leakage, Reynolds
//! number, friction factor) and its K, k, C, c, M and whirl-frequency ratio (§3.5); or a
//! labyrinth gas seal's leakage, cavity pressures and swirl, and its K, k, C, c (§3.6).

use serde::Serialize;

use crate::Model;

/// A bearing's film at every speed of a sweep, SI, arrays over the speeds.
#[derive(Clone, Debug, Serialize)]
pub struct BearingSweep {
    /// the bearing's name
    pub bearing: String,
    /// its bore's outline, fractions of the clearance (a polyline per pad; for the plot)
    #[serde(skip)]
    pub bore: Vec<Vec<[f64; 2]>>,
    /// its radial clearance, m
    pub radial_clearance: f64,
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// eccentricity ratio ε
    pub eccentricity: Vec<f64>,
    /// attitude angle from the load to the line of centres, degrees
    pub attitude_deg: Vec<f64>,
    /// the journal centre, m (the locus)
    pub x: Vec<f64>,
    /// the journal centre, m
    pub y: Vec<f64>,
    /// Sommerfeld number μ N L D / W (R/c)²
    pub sommerfeld: Vec<f64>,
    /// minimum film thickness, m
    pub min_film: Vec<f64>,
    /// largest film pressure, Pa
    pub peak_pressure: Vec<f64>,
    /// stiffness, N/m
    pub kxx: Vec<f64>,
    /// stiffness, N/m
    pub kxy: Vec<f64>,
    /// stiffness, N/m
    pub kyx: Vec<f64>,
    /// stiffness, N/m
    pub kyy: Vec<f64>,
    /// damping, N·s/m
    pub cxx: Vec<f64>,
    /// damping, N·s/m
    pub cxy: Vec<f64>,
    /// damping, N·s/m
    pub cyx: Vec<f64>,
    /// damping, N·s/m
    pub cyy: Vec<f64>,
    /// the finite film's grid at each speed: cells around the bearing (null for the short film)
    pub grid_circumferential: Vec<Option<usize>>,
    /// cells over the half length (null for the short film)
    pub grid_axial: Vec<Option<usize>>,
    /// the largest relative change of the journal position, K and C from the grid half as fine
    /// (null for the short film)
    pub grid_change: Vec<Option<f64>>,
}

/// An annular seal's flow and coefficients at every speed of a sweep, SI, arrays over the speeds
/// (the seal's reaction on the rotor is `−([K k; −k K] q + [C c; −c C] q̇ + M q̈)`).
#[derive(Clone, Debug, Serialize)]
pub struct SealSweep {
    /// the seal's name
    pub seal: String,
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// leakage, m³/s
    pub leakage: Vec<f64>,
    /// mean axial velocity, m/s
    pub axial_velocity: Vec<f64>,
    /// axial Reynolds number 2VC/ν
    pub axial_reynolds: Vec<f64>,
    /// Hirs' friction factor λ
    pub friction_factor: Vec<f64>,
    /// direct stiffness K, N/m
    pub k_direct: Vec<f64>,
    /// cross-coupled stiffness k, N/m
    pub k_cross: Vec<f64>,
    /// direct damping C, N·s/m
    pub c_direct: Vec<f64>,
    /// cross-coupled damping c, N·s/m
    pub c_cross: Vec<f64>,
    /// added mass M, kg
    pub mass: Vec<f64>,
    /// whirl-frequency ratio k/(Cω), null at rest
    pub whirl_frequency_ratio: Vec<Option<f64>>,
}

/// A labyrinth gas seal's flow and synchronous coefficients at every speed of a sweep, SI, arrays
/// over the speeds (the seal's reaction on the rotor is `−([K k; −k K] q + [C c; −c C] q̇)`).
#[derive(Clone, Debug, Serialize)]
pub struct LabyrinthSweep {
    /// the seal's name
    pub seal: String,
    /// the teeth's discharge coefficient
    pub discharge_coefficient: f64,
    /// the jets' carry-over factor α (0 for interlocking teeth)
    pub carry_over: f64,
    /// the speeds, rpm
    pub speeds_rpm: Vec<f64>,
    /// leakage, kg/s
    pub leakage: Vec<f64>,
    /// whether the last tooth is choked
    pub choked: Vec<bool>,
    /// direct stiffness K, N/m
    pub k_direct: Vec<f64>,
    /// cross-coupled stiffness k, N/m
    pub k_cross: Vec<f64>,
    /// direct damping C, N·s/m
    pub c_direct: Vec<f64>,
    /// cross-coupled damping c, N·s/m
    pub c_cross: Vec<f64>,
    /// whirl-frequency ratio k/(Cω), null at rest
    pub whirl_frequency_ratio: Vec<Option<f64>>,
    /// per speed, the pressure at the inlet, in each cavity and after the last tooth, Pa
    pub pressure: Vec<Vec<f64>>,
    /// per speed, the swirl velocity at the inlet and in each cavity, m/s
    pub swirl: Vec<Vec<f64>>,
}

/// What [`sweep`] computes: a journal bearing's film or a seal's flow.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
// one result, built once a command: the variants' sizes do not matter
#[allow(clippy::large_enum_variant)]
pub enum Sweep {
    /// a `[bearing.journal]`
    Journal(BearingSweep),
    /// a `[bearing.seal]`
    Seal(SealSweep),
    /// a `[bearing.labyrinth]`
    Labyrinth(LabyrinthSweep),
}

/// The connection called `name` (or written `i-j`), or the error listing the valid names.
fn connection<'a>(model: &'a Model, name: &str) -> crate::Result<&'a crate::model::Connection> {
    Ok(&model.connections[model.connection_index(name)?])
}

/// The journal bearing's film or the seal's flow, whichever the connection called `name` is, at
/// `speeds_rpm`.
pub fn sweep(model: &Model, name: &str, speeds_rpm: &[f64]) -> crate::Result<Sweep> {
    use crate::model::law::Geometry;
    match connection(model, name)?.law.computed_from() {
        Some(Geometry::AnnularSeal) => seal_sweep(model, name, speeds_rpm).map(Sweep::Seal),
        Some(Geometry::LabyrinthSeal) => labyrinth_sweep(model, name, speeds_rpm).map(Sweep::Labyrinth),
        _ => bearing_sweep(model, name, speeds_rpm).map(Sweep::Journal),
    }
}

/// The connection called `name` and its law's `state` at each of `speeds_rpm` with the journal's
/// spin (rad/s), or the error naming the connection: `missing` when the law has no such state,
/// the speed and the law's reason when it has none there.
fn states<'a, T>(
    model: &'a Model,
    name: &str,
    speeds_rpm: &[f64],
    state: impl Fn(&dyn crate::model::law::ConnectionLaw, f64) -> Option<Result<T, String>>,
    missing: &str,
) -> crate::Result<(&'a crate::model::Connection, Vec<(f64, T)>)> {
    let c = connection(model, name)?;
    let spin_ratio = model.shafts[model.shaft_of_station(c.i)].spin_ratio;
    let wrong = |problem: String| crate::Error::WrongConnection { connection: c.name.clone(), problem };
    let mut out = Vec::with_capacity(speeds_rpm.len());
    for &rpm in speeds_rpm {
        let spin = crate::units::rpm_to_rad(rpm) * spin_ratio;
        match state(c.law.as_ref(), spin) {
            None => return Err(wrong(format!("its {} law {missing}", c.law.name()))),
            Some(Err(problem)) => return Err(wrong(format!("at {rpm} rpm: {problem}"))),
            Some(Ok(s)) => out.push((spin, s)),
        }
    }
    Ok((c, out))
}

/// The flow and coefficients of the seal called `name` (or written `i-j`) at `speeds_rpm`.
pub fn seal_sweep(model: &Model, name: &str, speeds_rpm: &[f64]) -> crate::Result<SealSweep> {
    let (c, st) = states(model, name, speeds_rpm, |law, spin| law.seal_state(spin), "is not a seal; a [bearing.seal] table makes one")?;
    let col = |f: fn(&crate::model::law::SealState) -> f64| st.iter().map(|(_, s)| f(s)).collect();
    Ok(SealSweep {
        seal: c.name.clone(),
        speeds_rpm: speeds_rpm.to_vec(),
        leakage: col(|s| s.leakage),
        axial_velocity: col(|s| s.axial_velocity),
        axial_reynolds: col(|s| s.axial_reynolds),
        friction_factor: col(|s| s.friction_factor),
        k_direct: col(|s| s.k_direct),
        k_cross: col(|s| s.k_cross),
        c_direct: col(|s| s.c_direct),
        c_cross: col(|s| s.c_cross),
        mass: col(|s| s.mass),
        whirl_frequency_ratio: st.iter().map(|(spin, s)| s.whirl_frequency_ratio(*spin)).collect(),
    })
}

/// The flow and synchronous coefficients of the labyrinth seal called `name` (or written `i-j`)
/// at `speeds_rpm`.
pub fn labyrinth_sweep(model: &Model, name: &str, speeds_rpm: &[f64]) -> crate::Result<LabyrinthSweep> {
    let (c, st) = states(model, name, speeds_rpm, |law, spin| law.labyrinth_state(spin), "is not a labyrinth seal; a [bearing.labyrinth] table makes one")?;
    let col = |f: fn(&crate::model::law::LabyrinthState) -> f64| st.iter().map(|(_, s)| f(s)).collect();
    Ok(LabyrinthSweep {
        seal: c.name.clone(),
        discharge_coefficient: st.first().map_or(f64::NAN, |(_, s)| s.discharge),
        carry_over: st.first().map_or(f64::NAN, |(_, s)| s.carry_over),
        speeds_rpm: speeds_rpm.to_vec(),
        leakage: col(|s| s.leakage),
        choked: st.iter().map(|(_, s)| s.flow.choked).collect(),
        k_direct: col(|s| s.k_direct),
        k_cross: col(|s| s.k_cross),
        c_direct: col(|s| s.c_direct),
        c_cross: col(|s| s.c_cross),
        whirl_frequency_ratio: st.iter().map(|(spin, s)| s.whirl_frequency_ratio(*spin)).collect(),
        pressure: st.iter().map(|(_, s)| s.flow.pressure.clone()).collect(),
        swirl: st.iter().map(|(_, s)| s.flow.swirl[..s.flow.swirl.len() - 1].to_vec()).collect(),
    })
}

/// The film of the bearing called `name` (or written `i-j`) at `speeds_rpm`.
pub fn bearing_sweep(model: &Model, name: &str, speeds_rpm: &[f64]) -> crate::Result<BearingSweep> {
    let (c, st) = states(
        model,
        name,
        speeds_rpm,
        |law, spin| law.film_state(spin),
        "has no fluid film; a [bearing.journal] table gives one (and a [bearing.seal] a seal's flow)",
    )?;
    let col = |f: &dyn Fn(&crate::model::law::JournalState) -> f64| st.iter().map(|(_, s)| f(s)).collect();
    Ok(BearingSweep {
        bearing: c.name.clone(),
        radial_clearance: st.last().map_or(f64::NAN, |(_, s)| s.clearance),
        bore: c.law.bore(),
        speeds_rpm: speeds_rpm.to_vec(),
        eccentricity: col(&|s| s.eccentricity),
        attitude_deg: col(&|s| s.attitude.to_degrees()),
        x: col(&|s| s.position[0]),
        y: col(&|s| s.position[1]),
        sommerfeld: col(&|s| s.sommerfeld),
        min_film: col(&|s| s.min_film),
        peak_pressure: col(&|s| s.peak_pressure),
        kxx: col(&|s| s.k[0][0]),
        kxy: col(&|s| s.k[0][1]),
        kyx: col(&|s| s.k[1][0]),
        kyy: col(&|s| s.k[1][1]),
        cxx: col(&|s| s.c[0][0]),
        cxy: col(&|s| s.c[0][1]),
        cyx: col(&|s| s.c[1][0]),
        cyy: col(&|s| s.c[1][1]),
        grid_circumferential: st.iter().map(|(_, s)| s.grid.map(|(g, _)| g.circumferential)).collect(),
        grid_axial: st.iter().map(|(_, s)| s.grid.map(|(g, _)| g.axial)).collect(),
        grid_change: st.iter().map(|(_, s)| s.grid.map(|(_, change)| change)).collect(),
    })
}
