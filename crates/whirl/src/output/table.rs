//! Readable text tables of the analyses' results (the JSON form is the results' serde
//! serialization, documented in `docs/json-schema.md`).

use std::fmt::Write as _;

use crate::analysis::campbell::Campbell;
use crate::analysis::critical_map::CriticalMap;
use crate::analysis::modes::ModalResult;
use crate::analysis::threshold::Threshold;
use crate::model::Model;
use crate::units::{Quantity, UnitSystem};

fn warnings(out: &mut String, w: &[String]) {
    for x in w {
        let _ = writeln!(out, "warning: {x}");
    }
}

/// Damped modes at one speed.
pub fn modes_table(r: &ModalResult, n: usize, _u: UnitSystem) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "damped modes at {:.1} rpm", r.speed_rpm);
    let _ = writeln!(o, "{:>4} {:>12} {:>10} {:>11} {:>10} {:>9} {:>9}", "mode", "freq (cpm)", "freq (Hz)", "zeta", "log dec", "whirl", "stable");
    for (k, m) in r.modes.iter().take(n).enumerate() {
        let _ = writeln!(
            o,
            "{:>4} {:>12.1} {:>10.3} {:>11.5} {:>10.5} {:>9} {:>9}",
            k + 1,
            m.frequency_cpm,
            m.frequency_hz,
            m.damping_ratio,
            m.log_dec,
            m.whirl.as_str(),
            if m.stable { "yes" } else { "NO" }
        );
    }
    if !r.overdamped_roots.is_empty() {
        let _ = writeln!(o, "overdamped (non-vibrating, ζ > 0.999) roots: {}", r.overdamped_roots.len());
    }
    if r.rigid_body_modes > 0 {
        let _ = writeln!(o, "rigid-body (zero) eigenvalue pairs left out: {}", r.rigid_body_modes);
    }
    let verdict = if r.neutral {
        "neutral at this speed: the model is undamped (conservative), so every mode has ζ = 0"
    } else if r.stable {
        "stable at this speed"
    } else {
        "UNSTABLE at this speed"
    };
    let _ = writeln!(o, "{verdict}");
    warnings(&mut o, &r.warnings);
    o
}

/// A Campbell diagram: frequency and log decrement of each tracked mode per speed, and the
/// critical speeds.
pub fn campbell_table(c: &Campbell) -> String {
    let mut o = String::new();
    let _ = write!(o, "{:>9}", "rpm");
    for m in &c.modes {
        let _ = write!(o, " {:>16}", format!("mode {} cpm/δ", m.index));
    }
    let _ = writeln!(o);
    for (k, s) in c.speeds_rpm.iter().enumerate() {
        let _ = write!(o, "{s:>9.0}");
        for m in &c.modes {
            let w = &m.whirl[k].as_str()[..1];
            let _ = write!(o, " {:>9.0}{w} {:>6.3}", m.frequency_cpm[k], m.log_dec[k]);
        }
        let _ = writeln!(o);
    }
    let _ = writeln!(o, "(f forward, b backward, p planar; δ log decrement)");
    if c.critical_speeds.is_empty() {
        let _ = writeln!(o, "no 1X crossing in the range");
    }
    for cs in &c.critical_speeds {
        let _ = writeln!(o, "critical speed {:>9.1} rpm  mode {} {}  ζ = {:.4}", cs.speed_rpm, cs.mode, cs.whirl.as_str(), cs.damping_ratio);
    }
    match c.first_unstable_rpm {
        Some(s) => {
            let _ = writeln!(o, "first unstable grid speed: {s:.0} rpm (use `whirl threshold` for the exact threshold)");
        }
        None => {
            let _ = writeln!(o, "stable at every speed of the grid");
        }
    }
    warnings(&mut o, &c.warnings);
    o
}

/// The threshold speed and the unstable mode.
pub fn threshold_table(t: &Threshold) -> String {
    let mut o = String::new();
    match t.threshold_rpm {
        Some(s) => {
            if t.unstable_at_start {
                let _ = writeln!(o, "UNSTABLE already at the start of the range, {s:.1} rpm");
            } else {
                let _ = writeln!(o, "threshold speed of instability: {s:.2} rpm");
            }
            if let Some(um) = &t.unstable_mode {
                let _ = writeln!(o, "unstable mode: {:.1} cpm ({:.3} Hz), {} whirl", um.frequency_cpm, um.frequency_hz, um.whirl.as_str());
                if let Some(d) = um.damping_slope_per_krpm {
                    let _ = writeln!(o, "dζ/dΩ at the threshold: {d:.5} per 1000 rpm");
                }
                for sl in &um.interface_slip {
                    let _ = writeln!(
                        o,
                        "interface '{}': slip orbit ratio {:+.3} ({:.0} % forward), |Δθ| {:.3e} rad/m; work per cycle (eq. 21) {:.3e} J/m² ({})",
                        sl.name,
                        sl.whirl_ratio,
                        100.0 * sl.forward_fraction,
                        sl.magnitude,
                        sl.work_per_cycle,
                        if sl.work_per_cycle < 0.0 { "feeds the whirl" } else { "damps it" }
                    );
                }
                // which connections feed the mode and which hold it back, the feeders first
                let mut work: Vec<_> = um.connection_work.iter().filter(|w| w.damped != 0.0 || w.circulatory != 0.0).collect();
                work.sort_by(|a, b| a.circulatory.total_cmp(&b.circulatory));
                if !work.is_empty() {
                    let _ = writeln!(
                        o,
                        "energy per cycle of the mode by connection, J per (largest translation 1 m)² (dissipated by damping; done by cross-coupling, negative: feeds the whirl):"
                    );
                    for w in work {
                        let _ = writeln!(o, "  {} '{}': {:+.4e} dissipated, {:+.4e} cross-coupled", w.kind, w.name, w.damped, w.circulatory);
                    }
                }
            }
        }
        None if t.neutral => {
            let _ = writeln!(
                o,
                "neutral over {:.0}..{:.0} rpm: the model is undamped (conservative), so no mode can go unstable (no threshold)",
                t.range_rpm[0], t.range_rpm[1]
            );
        }
        None => {
            let _ = writeln!(o, "stable over {:.0}..{:.0} rpm (no threshold)", t.range_rpm[0], t.range_rpm[1]);
            if let Some(m) = &t.least_stable_at_end {
                let (f, r) = (t.max_frequency_hz, t.range_rpm[1]);
                let _ = writeln!(
                    o,
                    "least-stable mode below {f:.0} Hz at {r:.0} rpm: {:.1} cpm, ζ = {:.5}, {}",
                    m.frequency_cpm,
                    m.damping_ratio,
                    m.whirl.as_str()
                );
            }
        }
    }
    let _ = writeln!(o, "({} eigen-solves; scan step {} rpm)", t.evaluations, t.scan_step_rpm);
    warnings(&mut o, &t.warnings);
    o
}

/// Forward critical speeds versus bearing stiffness, stiffness in the model's unit.
pub fn critical_map_table(c: &CriticalMap, u: UnitSystem) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "undamped forward critical speeds (rpm) versus bearing stiffness; bearings: {}", c.bearings.join(", "));
    let n = c.forward_rpm.iter().map(|v| v.len()).max().unwrap_or(0).min(6);
    let _ = write!(o, "{:>14}", format!("k ({})", u.label(Quantity::Stiffness)));
    for m in 0..n {
        let _ = write!(o, " {:>10}", format!("crit {}", m + 1));
    }
    let _ = writeln!(o);
    for (k, v) in c.stiffness.iter().zip(&c.forward_rpm) {
        let _ = write!(o, "{:>14.4e}", u.from_si(Quantity::Stiffness, *k));
        for m in 0..n {
            match v.get(m).copied().flatten() {
                Some(f) => {
                    let _ = write!(o, " {f:>10.1}");
                }
                None => {
                    let _ = write!(o, " {:>10}", "-");
                }
            }
        }
        let _ = writeln!(o);
    }
    o
}

/// The model's stations, shafts, connections and ties.
pub fn geometry_table(m: &Model) -> String {
    let mut o = String::new();
    let lu = m.units.to_si(Quantity::Length);
    let ll = m.units.label(Quantity::Length);
    let _ = writeln!(o, "{}  (units: {:?})", m.title, m.units);
    for (k, sh) in m.shafts.iter().enumerate() {
        let _ = writeln!(o, "shaft '{}': stations {}..{}, spin ratio {}, {:?}", sh.name, sh.stations.0, sh.stations.1, sh.spin_ratio, sh.theory);
        // the elements' own options, where any differs from the shaft's
        let els: Vec<&crate::model::Element> = m.elements.iter().filter(|e| e.shaft == k).collect();
        let count = |f: &dyn Fn(&crate::model::Element) -> bool| els.iter().filter(|e| f(e)).count();
        let notes = [
            (count(&|e| e.effects.theory != sh.theory), "with their own beam theory"),
            (count(&|e| !e.effects.rotary_inertia), "without rotary inertia"),
            (count(&|e| !e.effects.gyroscopic), "without gyroscopic moments"),
            (count(&|e| e.effects.axial_force != 0.0), "under an axial force"),
            (count(&|e| e.rayleigh != crate::model::Rayleigh::default()), "with their own Rayleigh damping"),
        ];
        for (n, what) in notes.into_iter().filter(|(n, _)| *n > 0) {
            let _ = writeln!(o, "  {n} of its {} finite elements {what}", els.len());
        }
    }
    let _ = writeln!(o, "{:>8} {:>12} {:>8}", "station", format!("z ({ll})"), "shaft");
    for s in 1..=m.n_stations() {
        let _ = writeln!(o, "{:>8} {:>12.4} {:>8}", s, m.station_z(s) / lu, m.shaft_of_station(s) + 1);
    }
    let mu = m.units.to_si(Quantity::Mass);
    let total: f64 = m.elements.iter().map(|e| e.section.rho_a * e.length).sum::<f64>() + m.disks.iter().map(|d| d.mass).sum::<f64>();
    let _ = writeln!(o, "mass of elements and disks: {:.5} {}", total / mu, m.units.label(Quantity::Mass));
    for c in &m.connections {
        let _ = writeln!(o, "{} '{}': stations {}", c.kind.as_str(), c.name, c.stations_label());
    }
    for t in &m.ties {
        let _ = writeln!(o, "rigid tie: stations {}-{}", t.i, t.j);
    }
    o
}

/// A fit report in the file's units.
pub fn fit_table(r: &crate::fit::FitReport, u: UnitSystem, title: &str) -> String {
    let mut o = String::new();
    let (l, p) = (u.to_si(Quantity::Length), u.to_si(Quantity::Stress));
    let (ll, pl) = (u.label(Quantity::Length), u.label(Quantity::Stress));
    let _ = writeln!(o, "{title}  (plane {:?})", r.plane);
    for f in &r.interfaces {
        let _ = writeln!(
            o,
            "interface {} at r = {:.4} {ll}: interference {:.6} {ll} radial ({:.6} diametral), pressure at rest {:.1} {pl}, contact lost at {}",
            f.index,
            f.radius / l,
            f.interference / l,
            f.interference_diametral / l,
            f.pressure / p,
            f.contact_loss_rpm.map(|x| format!("{x:.1} rpm")).unwrap_or_else(|| "no speed below 1e6 rpm".into())
        );
        if let Some(m) = f.friction_moment_capacity {
            let _ = writeln!(
                o,
                "  Coulomb moment capacity 4μpLR² at rest: {:.1} {}",
                u.from_si(Quantity::MomentStiffness, m),
                u.label(Quantity::MomentStiffness).replace("/rad", "")
            );
        }
        if let Some(s) = f.speed_at_fit_target_rpm {
            let _ = writeln!(o, "  fit down to the target at {s:.1} rpm");
        }
    }
    for ring in &r.rings {
        let y: Vec<String> = ring.yield_interference.iter().map(|d| d.map(|d| format!("{:.6} {ll}", d / l)).unwrap_or_else(|| "-".into())).collect();
        let _ = writeln!(o, "ring '{}': starts to yield at rest at interference [{}] (per interface)", ring.name, y.join(", "));
        if ring.temperature_rise != 0.0 {
            let _ = writeln!(
                o,
                "  {:+.1} {} warmer than where the interferences are given (α = {:.3e} {}): the fits at speed below include its free thermal growth",
                u.from_si(Quantity::TemperatureDifference, ring.temperature_rise),
                u.label(Quantity::TemperatureDifference),
                u.from_si(Quantity::ThermalExpansion, ring.thermal_expansion),
                u.label(Quantity::ThermalExpansion)
            );
        }
    }
    let _ = write!(o, "{:>8}", "rpm");
    for f in &r.interfaces {
        let _ = write!(o, " {:>12} {:>12}", format!("p{} ({pl})", f.index), format!("fit{} ({ll})", f.index));
    }
    for ring in &r.rings {
        let _ = write!(o, " {:>10}", format!("VM/Y {}", &ring.name[..ring.name.len().min(5)]));
    }
    let _ = writeln!(o);
    for s in &r.at_speed {
        let _ = write!(o, "{:>8.0}", s.speed_rpm);
        for k in 0..s.pressure.len() {
            let _ = write!(o, " {:>12.1} {:>12.6}", s.pressure[k] / p, s.fit[k] / l);
        }
        for ring in &s.rings {
            let _ = write!(o, " {:>10.4}", ring.max_von_mises_over_yield);
        }
        let _ = writeln!(o);
    }
    o
}

/// A calibration in the model's units.
pub fn calibration_table(c: &crate::calibrate::Calibration, u: UnitSystem) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "interface '{}' calibrated to a threshold of {} rpm{}",
        c.connection,
        c.target_threshold_rpm,
        c.target_frequency_cpm.map(|f| format!(" at {f} cpm")).unwrap_or_default()
    );
    let _ = writeln!(o, "moment damping  C = {:.6e} {}", u.from_si(Quantity::MomentDamping, c.moment_damping), u.label(Quantity::MomentDamping));
    let _ = writeln!(o, "moment stiffness K = {:.6e} {}", u.from_si(Quantity::MomentStiffness, c.moment_stiffness), u.label(Quantity::MomentStiffness));
    let _ = writeln!(
        o,
        "achieved threshold {} rpm, unstable mode {} cpm, {} whirl",
        c.threshold_rpm.map(|t| format!("{t:.2}")).unwrap_or_else(|| "none".into()),
        c.frequency_cpm.map(|t| format!("{t:.1}")).unwrap_or_else(|| "?".into()),
        c.whirl.map(|w| w.as_str()).unwrap_or("?")
    );
    if let (Some(s), Some(e)) = (c.threshold_sensitivity, c.threshold_elasticity) {
        let _ = writeln!(
            o,
            "sensitivity dΩ/dC = {:.4e} rpm per {}; elasticity d ln Ω / d ln C = {e:.3}",
            s * u.to_si(Quantity::MomentDamping),
            u.label(Quantity::MomentDamping)
        );
    }
    for n in &c.notes {
        let _ = writeln!(o, "note: {n}");
    }
    let _ = writeln!(o, "({} threshold searches)", c.threshold_evaluations);
    o
}

/// An interface's moment damping from a measured modal damping
/// ([`crate::calibrate::modal_damping::ModalDamping`]), in `u`.
pub fn modal_damping_table(r: &crate::calibrate::modal_damping::ModalDamping, u: UnitSystem) -> String {
    let mut o = String::new();
    let cu = |c: f64| format!("{:.5e} {}", u.from_si(Quantity::MomentDamping, c), u.label(Quantity::MomentDamping));
    let _ = writeln!(
        o,
        "interface '{}' against a measured mode of {:.3} Hz, ζ = {:.5} (log dec {:.5}) at {} rpm{}",
        r.connection,
        r.target_frequency_hz,
        r.target_damping_ratio,
        crate::analysis::modes::log_dec(r.target_damping_ratio),
        r.speed_rpm,
        if r.free_free { ", free-free" } else { "" }
    );
    let _ = writeln!(o, "the model's mode: {:.3} Hz, ζ₀ = {:.6} without the interface's damping", r.mode_frequency_hz, r.mode_damping_ratio);
    let _ = writeln!(o, "sensitivity dζ/dC = {:.5e} per {}", r.sensitivity * u.to_si(Quantity::MomentDamping), u.label(Quantity::MomentDamping));
    match r.first_order {
        Some(c) => {
            let _ = writeln!(o, "eq. 1 (first order): C = {}", cu(c));
        }
        None => {
            let _ = writeln!(o, "eq. 1 (first order): no C (the sensitivity is zero or the mode is already as damped)");
        }
    }
    for s in &r.solutions {
        let _ = writeln!(o, "exact: C = {} (the mode at {:.3} Hz)", cu(s.moment_damping), s.frequency_hz);
    }
    let _ = writeln!(o, "the most damping the interface gives the mode: ζ = {:.5} at C = {}", r.max_damping_ratio, cu(r.max_at));
    for n in &r.notes {
        let _ = writeln!(o, "note: {n}");
    }
    o
}

/// A model update ([`crate::update::Update`]): the fitted parameters, the targets, what the data
/// cannot determine, and every combination of the choices.
pub fn update_table(r: &crate::update::Update) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "updated: χ² = {:.4} over {} degrees of freedom ({} model evaluations)", r.chi2, r.degrees_of_freedom, r.evaluations);
    for (name, v) in &r.choices {
        let _ = writeln!(o, "choice {name} = {v}");
    }
    if !r.parameters.is_empty() {
        let _ = writeln!(o, "{:<40} {:>14} {:>12} {:>25}", "parameter (model file's units)", "value", "± std", "bounds");
        for p in &r.parameters {
            let _ = writeln!(
                o,
                "{:<40} {:>14.6e} {:>12.3e} {:>12.4e}..{:<12.4e}{}",
                p.name,
                p.value,
                p.std,
                p.bounds[0],
                p.bounds[1],
                if p.at_bound { " at a bound" } else { "" }
            );
        }
    }
    let _ = writeln!(o, "{:<40} {:>14} {:>14} {:>12} {:>10}", "target", "measured", "model", "± uncert.", "residual");
    for t in &r.targets {
        let _ = writeln!(o, "{:<40} {:>14.6} {:>14.6} {:>12.4e} {:>10.3}", t.name, t.measured, t.model, t.uncertainty, t.normalized_residual);
    }
    if r.parameters.len() > 1 {
        let _ = writeln!(o, "correlations:");
        for (p, row) in r.parameters.iter().zip(&r.correlation) {
            let _ = writeln!(o, "  {:<38} {}", p.name, row.iter().map(|c| format!("{c:>7.3}")).collect::<Vec<_>>().join(" "));
        }
    }
    for u in &r.undetermined {
        let _ = writeln!(
            o,
            "undetermined (singular value {:.3e}): {}",
            u.singular_value,
            u.combination.iter().map(|(n, c)| format!("{c:+.3} {n}")).collect::<Vec<_>>().join(", ")
        );
    }
    if r.combinations.len() > 1 {
        let _ = writeln!(o, "choices tried:");
        for c in &r.combinations {
            let label = c.choices.iter().map(|(n, v)| format!("{n} = {v}")).collect::<Vec<_>>().join(", ");
            match (c.chi2, &c.error) {
                (Some(x), _) => {
                    let _ = writeln!(o, "  {label}: χ² = {x:.4}");
                }
                (None, e) => {
                    let _ = writeln!(o, "  {label}: failed ({})", e.as_deref().unwrap_or("?"));
                }
            }
        }
    }
    o
}

/// A limit-cycle search: the steady whirl, or why there is none.
pub fn limit_cycle_table(l: &crate::analysis::limit_cycle::LimitCycle) -> String {
    let mut o = String::new();
    match &l.limit_cycle {
        Some(c) => {
            let _ =
                writeln!(o, "limit cycle at {:.1} rpm: {:.3} Hz ({:.1} cpm), {} whirl", l.speed_rpm, c.frequency_hz, c.frequency_hz * 60.0, c.whirl.as_str());
            for f in &c.interfaces {
                let _ = writeln!(o, "interface '{}': relative tilt amplitude {:.4e} rad", f.id, f.tilt_amplitude);
            }
            match c.threshold_amplitude {
                Some(a) => {
                    let _ = writeln!(o, "subcritical: a disturbance grows to it only above a relative tilt of {a:.4e} rad (smaller ones decay)");
                }
                None => {
                    let _ = writeln!(o, "the whirl grows from any small disturbance");
                }
            }
        }
        None => {
            let _ = writeln!(o, "no limit cycle at {:.1} rpm", l.speed_rpm);
        }
    }
    for n in &l.notes {
        let _ = writeln!(o, "note: {n}");
    }
    o
}

/// Threshold speed versus the friction interfaces' relative tilt amplitude.
pub fn amplitude_threshold_table(t: &[crate::analysis::threshold::AmplitudeThreshold], lo: f64, hi: f64) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "{:>16} {:>16} {:>14}", "tilt amp (rad)", "threshold (rpm)", "whirl (cpm)");
    for r in t {
        match (r.threshold_rpm, r.frequency_hz) {
            (Some(n), Some(f)) => {
                let _ = writeln!(o, "{:>16.4e} {:>16.1} {:>14.1}", r.tilt_amplitude, n, 60.0 * f);
            }
            _ => {
                let _ = writeln!(o, "{:>16.4e} {:>16} {:>14}", r.tilt_amplitude, format!("> {hi:.0}"), "-");
            }
        }
    }
    let _ = writeln!(o, "(range searched {lo:.0} to {hi:.0} rpm)");
    o
}

/// An unbalance response: per probe, peak-to-peak x, y and major axis (µm or mils) with the
/// phases at each speed, then the resonance peaks with API 684 amplification factors.
pub fn response_table(r: &crate::analysis::response::Response, u: crate::units::UnitSystem) -> String {
    let mut o = String::new();
    let (vu, vf) = u.vibration();
    if r.excitation_ratio != 1.0 {
        let _ = writeln!(
            o,
            "asynchronous excitation: the force turns at {} × the speed{}",
            r.excitation_ratio,
            if r.excitation_ratio < 0.0 { " (backward)" } else { "" }
        );
    }
    for p in &r.probes {
        let _ = writeln!(o, "station {} (peak-to-peak {vu}; phase in degrees, leading the unbalance)", p.station);
        let _ = writeln!(o, "{:>9} {:>12} {:>8} {:>12} {:>8} {:>12}", "rpm", "x", "x phase", "y", "y phase", "major");
        for (k, rpm) in r.speeds_rpm.iter().enumerate() {
            let _ = writeln!(
                o,
                "{:>9.1} {:>12.4} {:>8.1} {:>12.4} {:>8.1} {:>12.4}",
                rpm,
                2.0 * p.x_amplitude[k] / vf,
                p.x_phase_deg[k],
                2.0 * p.y_amplitude[k] / vf,
                p.y_phase_deg[k],
                2.0 * p.major_axis[k] / vf
            );
        }
    }
    o.push_str(&response_peaks_table(r, u));
    o
}

/// The resonance peaks of a response with their API 684 amplification factors and margins
/// (empty when there is none).
pub fn response_peaks_table(r: &crate::analysis::response::Response, u: crate::units::UnitSystem) -> String {
    let mut o = String::new();
    let (vu, vf) = u.vibration();
    if !r.peaks.is_empty() {
        let _ = writeln!(o, "resonance peaks (API 684 half-power amplification factor; separation margin from the operating range)");
        let _ = writeln!(o, "{:>8} {:>10} {:>14} {:>8} {:>10} {:>10}", "station", "rpm", format!("major pk-pk ({vu})"), "AF", "SM %", "needed %");
        for pk in &r.peaks {
            let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
            let _ = writeln!(
                o,
                "{:>8} {:>10.1} {:>14.4} {:>8} {:>10} {:>10}",
                pk.station,
                pk.speed_rpm,
                2.0 * pk.major_axis / vf,
                f(pk.amplification_factor),
                f(pk.separation_margin_pct),
                f(pk.required_margin_pct)
            );
        }
    }
    o
}

/// Static deflection under gravity: per station, the sag (µm or mils) and its angle from
/// straight down towards the direction of rotation, at each speed.
pub fn deflection_table(d: &crate::analysis::deflection::Deflection, u: crate::units::UnitSystem) -> String {
    let mut o = String::new();
    let (vu, vf) = u.vibration();
    let _ = writeln!(o, "static deflection under gravity ({vu}; angle from straight down, positive towards the direction of rotation)");
    let _ = write!(o, "{:>9}", "rpm");
    for s in &d.stations {
        let _ = write!(o, " {:>12} {:>8}", format!("st {} ({vu})", s.station), "angle");
    }
    let _ = writeln!(o);
    for (k, rpm) in d.speeds_rpm.iter().enumerate() {
        let _ = write!(o, "{rpm:>9.1}");
        for s in &d.stations {
            let _ = write!(o, " {:>12.4} {:>8.3}", s.magnitude[k] / vf, s.angle_deg[k]);
        }
        let _ = writeln!(o);
    }
    o
}

/// The Level I screen: Q_A, δ at 0 and at Q_A, Q_0 and the two criteria.
pub fn level1_table(r: &crate::analysis::level1::Level1, u: crate::units::UnitSystem) -> String {
    use crate::units::Quantity;
    let mut o = String::new();
    let (f, unit) = (u.to_si(Quantity::Stiffness), u.label(Quantity::Stiffness));
    let _ = writeln!(o, "API Level I stability screen at {:.0} rpm (maximum continuous speed)", r.speed_rpm);
    let _ = writeln!(
        o,
        "anticipated cross-coupling Q_A = {:.4e} {unit} (stages: {})",
        r.q_a / f,
        r.stage_q_a.iter().map(|q| format!("{:.4e}", q / f)).collect::<Vec<_>>().join(", ")
    );
    let _ = writeln!(o, "first forward mode: {:.1} cpm, log dec {:.4} without cross-coupling, {:.4} at Q_A", r.frequency_cpm, r.log_dec_0, r.log_dec_a);
    match (r.q_0, r.ratio) {
        (Some(q0), Some(ratio)) => {
            let _ = writeln!(o, "Q_0 (log dec = 0) = {:.4e} {unit}, Q_0/Q_A = {ratio:.3}", q0 / f);
        }
        _ => {
            let _ = writeln!(o, "the log decrement stays positive over the applied range (Q_0 beyond {:.3e} {unit})", r.curve.last().map_or(0.0, |p| p[0]) / f);
        }
    }
    let yes = |b: bool| if b { "pass" } else { "FAIL" };
    let _ = writeln!(
        o,
        "log dec at Q_A ≥ 0.1: {}; Q_0/Q_A ≥ 2: {}; Level I: {}",
        yes(r.log_dec_passes),
        yes(r.ratio_passes),
        if r.passes { "passes" } else { "a Level II analysis is required" }
    );
    o
}

/// A simulation's steady state.
pub fn simulation_table(s: &crate::analysis::simulate::Simulation, u: crate::units::UnitSystem) -> String {
    let mut o = String::new();
    let t = s.time.last().copied().unwrap_or(0.0);
    let speed =
        if s.end_speed_rpm == s.speed_rpm { format!("at {:.1} rpm", s.speed_rpm) } else { format!("from {:.1} to {:.1} rpm", s.speed_rpm, s.end_speed_rpm) };
    let _ = writeln!(o, "simulated {t:.4} s {speed}: {} steps ({} redone), step {:.3e} to {:.3e} s", s.steps, s.rejected_steps, s.min_step, s.dt);
    let (vu, vf) = u.vibration();
    if !s.probes.is_empty() {
        let from = 3 * s.time.len() / 4;
        let _ = writeln!(o, "{:>8} {:>16} {:>16}   (last quarter of the run)", "station", format!("x pk-pk ({vu})"), format!("y pk-pk ({vu})"));
        for p in &s.probes {
            let pp = |v: &[f64]| {
                let w = &v[from.min(v.len())..];
                (w.iter().cloned().fold(f64::MIN, f64::max) - w.iter().cloned().fold(f64::MAX, f64::min)) / vf
            };
            let _ = writeln!(o, "{:>8} {:>16.4} {:>16.4}", p.station, pp(&p.x), pp(&p.y));
        }
    }
    match &s.limit_cycle {
        Some(c) => {
            let _ = writeln!(o, "steady whirl: {:.3} Hz ({:.1} cpm)", c.frequency_hz, c.frequency_hz * 60.0);
            for f in &c.interfaces {
                let _ = writeln!(
                    o,
                    "interface '{}': relative tilt amplitude {:.4e} rad, friction work on the rotor {:.4e} J per cycle",
                    f.id, f.tilt_amplitude, f.work_per_cycle
                );
            }
        }
        None => {
            let _ = writeln!(o, "no steady whirl");
        }
    }
    for n in &s.notes {
        let _ = writeln!(o, "note: {n}");
    }
    o
}

/// The periodic steady state by harmonic balance
/// ([`crate::analysis::harmonic_balance::HarmonicBalance`]), vibration in the model's units:
/// the self-excited whirl's frequency beside the describing function's; per probe and harmonic the
/// amplitude and phase of x and y, per joint those of its relative tilt, its work on the rotor a
/// period and its largest moment (force·length).
pub fn harmonic_balance_table(h: &crate::analysis::harmonic_balance::HarmonicBalance, u: UnitSystem) -> String {
    let mut o = String::new();
    if let Some(df) = h.describing_function {
        let _ = writeln!(
            o,
            "self-excited whirl at {:.1} rpm: {:.4} Hz ({:.1} cpm), the joints' tilt amplitude {}; the describing function's circle {:.4} Hz, {:.4e} rad",
            h.speed_rpm,
            h.frequency_hz,
            h.frequency_hz * 60.0,
            h.joints.iter().map(|j| format!("'{}' {:.4e} rad", j.name, j.tilt_amplitude)).collect::<Vec<_>>().join(", "),
            df.frequency_hz,
            df.tilt_amplitude
        );
    }
    let _ = writeln!(
        o,
        "steady state at {:.1} rpm: {} harmonics of {:.4} Hz, {} samples a period, {} Newton iterations, residual {:.1e}",
        h.speed_rpm, h.harmonics, h.frequency_hz, h.samples, h.iterations, h.residual
    );
    let (vu, vf) = u.vibration();
    let _ = writeln!(o, "{:>8} {:>4} {:>14} {:>9} {:>14} {:>9}", "station", "k", format!("|x| ({vu})"), "x (deg)", format!("|y| ({vu})"), "y (deg)");
    for p in &h.probes {
        for (k, (x, y)) in p.x.iter().zip(&p.y).enumerate() {
            let deg = |z: &[f64; 2]| z[1].atan2(z[0]).to_degrees();
            let _ = writeln!(o, "{:>8} {:>4} {:>14.5e} {:>9.2} {:>14.5e} {:>9.2}", p.station, k, x[0].hypot(x[1]) / vf, deg(x), y[0].hypot(y[1]) / vf, deg(y));
        }
    }
    // moments and energies in force·length, as the friction table
    let ks = u.label(Quantity::MomentStiffness);
    let mu = ks.trim_end_matches("/rad");
    let m = |x: f64| u.from_si(Quantity::MomentStiffness, x);
    for j in &h.joints {
        let _ = writeln!(o, "joint '{}': relative tilt {:>4} {:>14} {:>9} {:>14} {:>9}", j.name, "k", "|θx| (rad)", "θx (deg)", "|θy| (rad)", "θy (deg)");
        for (k, r) in j.relative.iter().enumerate() {
            let deg = |z: &[f64; 2]| z[1].atan2(z[0]).to_degrees();
            let _ =
                writeln!(o, "{:>30} {:>4} {:>14.5e} {:>9.2} {:>14.5e} {:>9.2}", "", k, r[2][0].hypot(r[2][1]), deg(&r[2]), r[3][0].hypot(r[3][1]), deg(&r[3]));
        }
        let _ = writeln!(
            o,
            "joint '{}': work of its moment on the rotor {:.4e} {mu} a period ({}), largest moment {:.4e} {mu}",
            j.name,
            m(j.work_per_period),
            if j.work_per_period > 0.0 { "feeds the motion" } else { "damps it" },
            m(j.peak_moment)
        );
    }
    for w in &h.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    o
}

/// A fluid-film bearing versus speed ([`crate::analysis::bearing::BearingSweep`]), in the model's
/// units.
pub fn bearing_table(b: &crate::analysis::bearing::BearingSweep, u: UnitSystem) -> String {
    let mut o = String::new();
    let (l, k, c) = (u.label(Quantity::Length), u.label(Quantity::Stiffness), u.label(Quantity::Damping));
    let _ = writeln!(o, "bearing '{}': film equilibrium and coefficients (K in {k}, C in {c}, film in {l})", b.bearing);
    let _ = writeln!(
        o,
        "{:>9} {:>7} {:>8} {:>9} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "rpm", "ε", "att deg", "S", "min film", "kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"
    );
    for i in 0..b.speeds_rpm.len() {
        let kk = |v: &[f64]| u.from_si(Quantity::Stiffness, v[i]);
        let cc = |v: &[f64]| u.from_si(Quantity::Damping, v[i]);
        let _ = writeln!(
            o,
            "{:>9.1} {:>7.4} {:>8.2} {:>9.4} {:>10.3e} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e}",
            b.speeds_rpm[i],
            b.eccentricity[i],
            b.attitude_deg[i],
            b.sommerfeld[i],
            u.from_si(Quantity::Length, b.min_film[i]),
            kk(&b.kxx),
            kk(&b.kxy),
            kk(&b.kyx),
            kk(&b.kyy),
            cc(&b.cxx),
            cc(&b.cxy),
            cc(&b.cyx),
            cc(&b.cyy)
        );
    }
    // the finite film's grids, as the convergence rule chose them
    let grids: Vec<String> = (0..b.speeds_rpm.len())
        .filter_map(|i| Some(format!("{:.1} rpm: {} × {} (change {:.1e})", b.speeds_rpm[i], b.grid_circumferential[i]?, b.grid_axial[i]?, b.grid_change[i]?)))
        .collect();
    if !grids.is_empty() {
        let _ = writeln!(o, "finite film grid, cells around × over the half length (largest relative change from the grid half as fine): {}", grids.join("; "));
    }
    o
}

/// An annular seal versus speed ([`crate::analysis::bearing::SealSweep`]), in the model's units.
pub fn seal_table(s: &crate::analysis::bearing::SealSweep, u: UnitSystem) -> String {
    let mut o = String::new();
    let (k, c, m) = (u.label(Quantity::Stiffness), u.label(Quantity::Damping), u.label(Quantity::Mass));
    let _ = writeln!(o, "seal '{}': flow and coefficients (K, k in {k}, C, c in {c}, M in {m}; leakage in m³/s)", s.seal);
    let _ = writeln!(o, "{:>9} {:>10} {:>9} {:>8} {:>11} {:>11} {:>11} {:>11} {:>10} {:>6}", "rpm", "leakage", "Ra", "λ", "K", "k", "C", "c", "M", "wfr");
    for i in 0..s.speeds_rpm.len() {
        let wfr = s.whirl_frequency_ratio[i].map_or("–".to_string(), |w| format!("{w:.3}"));
        let _ = writeln!(
            o,
            "{:>9.1} {:>10.4e} {:>9.0} {:>8.5} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>10.4e} {:>6}",
            s.speeds_rpm[i],
            s.leakage[i],
            s.axial_reynolds[i],
            s.friction_factor[i],
            u.from_si(Quantity::Stiffness, s.k_direct[i]),
            u.from_si(Quantity::Stiffness, s.k_cross[i]),
            u.from_si(Quantity::Damping, s.c_direct[i]),
            u.from_si(Quantity::Damping, s.c_cross[i]),
            u.from_si(Quantity::Mass, s.mass[i]),
            wfr
        );
    }
    o
}

/// A labyrinth seal versus speed ([`crate::analysis::bearing::LabyrinthSweep`]), in the model's
/// units, with the cavities' pressures and swirl at the last speed.
pub fn labyrinth_table(s: &crate::analysis::bearing::LabyrinthSweep, u: UnitSystem) -> String {
    let mut o = String::new();
    let (k, c, p) = (u.label(Quantity::Stiffness), u.label(Quantity::Damping), u.label(Quantity::Stress));
    let _ = writeln!(
        o,
        "labyrinth seal '{}': flow and synchronous coefficients (K, k in {k}, C, c in {c}; leakage in kg/s; discharge coefficient {:.4}, carry-over factor {:.4})",
        s.seal, s.discharge_coefficient, s.carry_over
    );
    let _ = writeln!(o, "{:>9} {:>11} {:>7} {:>11} {:>11} {:>11} {:>11} {:>6}", "rpm", "leakage", "choked", "K", "k", "C", "c", "wfr");
    for i in 0..s.speeds_rpm.len() {
        let wfr = s.whirl_frequency_ratio[i].map_or("–".to_string(), |w| format!("{w:.3}"));
        let _ = writeln!(
            o,
            "{:>9.1} {:>11.5e} {:>7} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>6}",
            s.speeds_rpm[i],
            s.leakage[i],
            if s.choked[i] { "yes" } else { "no" },
            u.from_si(Quantity::Stiffness, s.k_direct[i]),
            u.from_si(Quantity::Stiffness, s.k_cross[i]),
            u.from_si(Quantity::Damping, s.c_direct[i]),
            u.from_si(Quantity::Damping, s.c_cross[i]),
            wfr
        );
    }
    if let (Some(rpm), Some(pr), Some(sw)) = (s.speeds_rpm.last(), s.pressure.last(), s.swirl.last()) {
        let v = u.label(Quantity::Length);
        let _ = writeln!(o, "at {rpm:.1} rpm, station by station (0: the inlet; pressure in {p}, swirl in {v}/s):");
        let _ = writeln!(o, "{:>8} {:>12} {:>10}", "station", "pressure", "swirl");
        for (i, pi) in pr.iter().enumerate() {
            let swirl = sw.get(i).map_or("–".to_string(), |w| format!("{:.3}", w / u.to_si(Quantity::Length)));
            let _ = writeln!(o, "{:>8} {:>12.5e} {:>10}", i, u.from_si(Quantity::Stress, *pi), swirl);
        }
    }
    o
}

/// The modes of a free decay ([`crate::analysis::decay::Decay`]).
pub fn decay_table(d: &crate::analysis::decay::Decay) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "free decay of '{}': {} samples every {:.4e} s (95 % intervals)", d.signal, d.samples, d.sample_interval);
    let _ = writeln!(o, "{:>17} {:>22} {:>28} {:>26} {:>7} {:>17}", "band (Hz)", "frequency (Hz)", "damping ratio", "log dec", "cycles", "fitted (s)");
    for m in &d.modes {
        let _ = writeln!(
            o,
            "{:>8.3}:{:<8.3} {:>9.4} [{:.4}, {:.4}] {:>9.5} [{:.5}, {:.5}] {:>8.5} [{:.5}, {:.5}] {:>7} {:>8.3}:{:<8.3}",
            m.band_hz[0],
            m.band_hz[1],
            m.frequency_hz,
            m.frequency_interval_hz[0],
            m.frequency_interval_hz[1],
            m.damping_ratio,
            m.damping_ratio_interval[0],
            m.damping_ratio_interval[1],
            m.log_dec,
            m.log_dec_interval[0],
            m.log_dec_interval[1],
            m.cycles,
            m.fitted_s[0],
            m.fitted_s[1]
        );
    }
    o
}

/// A measured run-up ([`crate::analysis::runup::RunUp`]): the 1X table (at most about 40
/// rows) and the sub-synchronous whirls; amplitudes in `unit` (the probes' own).
pub fn runup_table(r: &crate::analysis::runup::RunUp, unit: &str) -> String {
    let mut o = String::new();
    let unit = if unit.is_empty() { "the probes' unit".to_string() } else { unit.to_string() };
    let _ = writeln!(
        o,
        "run-up read from keyphasor '{}': {} events, {:.0} to {:.0} rpm, samples every {:.4e} s",
        r.keyphasor, r.events, r.speed_range_rpm[0], r.speed_range_rpm[1], r.sample_interval
    );
    let sy = &r.synchronous;
    let _ = writeln!(o, "1X every {} revolutions (amplitude 0-pk in {unit}; phase lag from the keyphasor, deg)", sy.revolutions_per_point);
    let mut head = format!("{:>9}", "rpm");
    for p in &r.probes {
        head.push_str(&format!(" {:>12} {:>7}", p, "lag"));
    }
    let _ = writeln!(o, "{head}");
    let every = sy.speed_rpm.len().div_ceil(40).max(1);
    for i in (0..sy.speed_rpm.len()).step_by(every) {
        let mut row = format!("{:>9.1}", sy.speed_rpm[i]);
        for p in 0..r.probes.len() {
            row.push_str(&format!(" {:>12.5} {:>7.1}", sy.amplitude[p][i], sy.phase_lag_deg[p][i]));
        }
        let _ = writeln!(o, "{row}");
    }
    if r.whirl.is_empty() {
        let _ = writeln!(
            o,
            "no sub-synchronous whirl: in no two consecutive waterfall lines (of {}) does a sub-synchronous peak stand {} times over its band's median",
            r.subsynchronous.speed_rpm.len(),
            crate::analysis::runup::PEAK_OVER_FLOOR
        );
    }
    for w in &r.whirl {
        let start = if w.from_record_start { "before the record's start".to_string() } else { format!("{:.0} rpm ({:.3} s)", w.start_rpm, w.start_s) };
        let stop = if w.to_record_end { "past the record's end".to_string() } else { format!("{:.0} rpm ({:.3} s)", w.stop_rpm, w.stop_s) };
        let dir = w.direction.map(|d| format!(", {d:?}").to_lowercase()).unwrap_or_default();
        let _ = writeln!(
            o,
            "sub-synchronous whirl from {start} to {stop}: {:.2} Hz ({:.0} cpm; {:.2} to {:.2} Hz), up to {:.5} {unit} 0-pk{dir}, {} lines",
            w.frequency_hz,
            60.0 * w.frequency_hz,
            w.frequency_range_hz[0],
            w.frequency_range_hz[1],
            w.peak_amplitude,
            w.lines
        );
    }
    o
}

/// A one-degree-of-freedom fit to a frequency response ([`crate::analysis::frf::FrfFit`]), in
/// `u`.
pub fn frf_table(f: &crate::analysis::frf::FrfFit, u: UnitSystem) -> String {
    let mut o = String::new();
    let (ks, cs, ms) = (u.to_si(Quantity::Stiffness), u.to_si(Quantity::Damping), u.to_si(Quantity::Mass));
    let _ =
        writeln!(o, "one-degree-of-freedom fit to the {} over {} frequencies (95 % intervals)", format!("{:?}", f.kind).to_lowercase(), f.frequency_hz.len());
    for (name, v, i, s, unit) in [
        ("stiffness K", f.stiffness, f.stiffness_interval, ks, u.label(Quantity::Stiffness)),
        ("damping C", f.damping, f.damping_interval, cs, u.label(Quantity::Damping)),
        ("mass M", f.mass, f.mass_interval, ms, u.label(Quantity::Mass)),
    ] {
        let _ = writeln!(o, "  {name:<12} {:.5e} {unit}  [{:.5e}, {:.5e}]", v / s, i[0] / s, i[1] / s);
    }
    let _ = writeln!(o, "  natural frequency {:.4} Hz, damping ratio {:.5}, rms relative misfit {:.3e}", f.natural_frequency_hz, f.damping_ratio, f.residual);
    o
}

/// A friction interface's describing function over amplitudes (`whirl friction`), in the
/// model's units (moments and energies in force·length, amplitudes in rad).
pub fn friction_table(c: &crate::analysis::friction::FrictionCurve, u: UnitSystem) -> String {
    let mut o = String::new();
    let ks = u.label(Quantity::MomentStiffness);
    let moment = ks.trim_end_matches("/rad");
    let m = |x: f64| u.from_si(Quantity::MomentStiffness, x);
    let s = &c.summary;
    let _ = writeln!(o, "interface '{}' ({} law) at {} rpm", c.interface, c.law, c.rpm);
    let _ = writeln!(o, "  slip moment              {:.6e} {moment}", m(s.slip_moment));
    match s.stuck_stiffness {
        Some(k) => {
            let _ = writeln!(o, "  stuck moment stiffness   {:.6e} {ks}", m(k));
        }
        None => {
            let _ = writeln!(o, "  stuck moment stiffness   rigid (a Coulomb joint sticks)");
        }
    }
    let _ = writeln!(o, "  first slip               {:.4e} rad", s.first_slip);
    let _ = writeln!(o, "  full slip                {:.4e} rad", s.full_slip);
    if let (Some(n), Some(ok)) = (s.slices, s.slices_converged) {
        let _ = writeln!(o, "  slices                   {n}{}", if ok { " (converged)" } else { " (NOT converged: the most slices the rule takes)" });
    }
    if let Some(l) = s.shear_lag {
        let _ = writeln!(o, "  shear lag λL             {l:.4}");
    }
    let _ = writeln!(
        o,
        "{:>12} {:>14} {:>14} {:>14} {:>9}",
        "tilt rad",
        &format!("K_eq {ks}"),
        &format!("M_tan {moment}"),
        &format!("W/cycle {moment}"),
        "M_tan/M_s"
    );
    for i in 0..c.amplitude.len() {
        let frac = if s.slip_moment > 0.0 { c.tangential_moment[i] / s.slip_moment } else { 0.0 };
        let _ = writeln!(
            o,
            "{:>12.4e} {:>14.6e} {:>14.6e} {:>14.6e} {:>9.5}",
            c.amplitude[i],
            m(c.stiffness[i]),
            m(c.tangential_moment[i]),
            m(c.energy_per_cycle[i]),
            frac
        );
    }
    let _ = writeln!(o, "(a circular relative whirl of the amplitude; C_eq = M_tan/(a ν) at the slip rate ν = |Ω − ω|)");
    o
}

/// The threshold the unbalance response's slip sets (`whirl threshold --unbalance`): per scan
/// speed the relative tilt's forward and backward circles, the slip amplitude the friction joint
/// is linearized at, its first slip and the rotor's instability `u = −min ζ`.
pub fn disturbance_table(t: &crate::analysis::disturbance::DisturbanceThreshold) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "interface '{}' linearized at the slip of the unbalance response (relative tilt, rad)", t.interface);
    let _ = writeln!(o, "{:>9} {:>12} {:>12} {:>12} {:>12} {:>11}", "rpm", "forward", "backward", "slip amp", "first slip", "−min ζ");
    for k in 0..t.speeds_rpm.len() {
        let _ = writeln!(
            o,
            "{:>9.1} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} {:>11.3e}",
            t.speeds_rpm[k], t.forward_tilt[k], t.backward_tilt[k], t.slip_amplitude[k], t.first_slip[k], t.instability[k]
        );
    }
    match (t.threshold_rpm, t.slip_amplitude_at_threshold) {
        (Some(n), Some(a)) => {
            let _ = writeln!(o, "threshold {n:.1} rpm, the joint slipping at {a:.4e} rad");
        }
        _ => {
            let (lo, hi) = (t.speeds_rpm[0], t.speeds_rpm[t.speeds_rpm.len() - 1]);
            let _ = writeln!(o, "stable from {lo:.0} to {hi:.0} rpm with the unbalance response's slip");
        }
    }
    o
}
