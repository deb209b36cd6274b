//! Bearings of several pads from their geometry (`pads = [...]` in `[bearing.journal]`, theory
//! manual §3.4.3) against an independent finite-difference Reynolds solver: ROSS 3.1.0's
//! fluid-film engine (`FixedGeometryBearing`, isoviscous, laminar, its load-matched
//! equilibrium polished to 1e-9 of the load, on 320 × 80 cells a pad; `bench/ross_pads.py`,
//! run 2026-12-25), and the input's refusals.
mod common;

use std::f64::consts::PI;
use whirl::model::law::{FilmModel, JournalBearing, Pad};

/// (case, rpm, [ε, attitude °, kxx, kxy, kyx, kyy (N/m), cxx, cxy, cyx, cyy (N·s/m)]) from ROSS.
/// ROSS's default "flooded" rules drop a pad whose thinnest film is at its leading edge, which
/// takes out the two-axial-groove bearing's upper pad: its references equal the bottom pad's
/// alone (the partial arc), and whirl, which keeps the upper pad's small load, differs there by
/// about 1 % of the largest coefficient (13 % of the small kxy) — compared with that tolerance.
const ROSS: [(&str, f64, [f64; 10]); 8] = [
    (
        "lemon",
        3000.0,
        [9.132723e-01, 5.630303e+01, 3.784721e+07, -1.427625e+07, -1.174666e+08, 2.290977e+08, 7.425921e+04, -1.350642e+05, -1.350642e+05, 6.932233e+05],
    ),
    (
        "lemon",
        6000.0,
        [8.532087e-01, 6.916177e+01, 3.572185e+07, 1.500430e+06, -1.021046e+08, 1.624991e+08, 5.571471e+04, -5.542625e+04, -5.542625e+04, 3.135316e+05],
    ),
    (
        "partial_arc",
        3000.0,
        [6.525607e-01, 3.933905e+01, 7.758644e+07, 7.096096e+06, -1.861102e+08, 2.129928e+08, 2.275158e+05, -2.776108e+05, -2.776108e+05, 1.108229e+06],
    ),
    (
        "partial_arc",
        6000.0,
        [5.130117e-01, 4.742562e+01, 8.151030e+07, 2.975418e+07, -1.837058e+08, 1.487380e+08, 1.594957e+05, -1.465461e+05, -1.465461e+05, 5.559377e+05],
    ),
    (
        "offset_pads",
        3000.0,
        [9.142164e-01, 5.667841e+01, 4.075981e+07, -8.010229e+06, -1.157140e+08, 2.274419e+08, 1.072301e+05, -1.248841e+05, -1.248841e+05, 6.888287e+05],
    ),
    (
        "offset_pads",
        6000.0,
        [8.157092e-01, 6.575874e+01, 4.015394e+07, 1.988631e+07, -9.548646e+07, 1.716341e+08, 8.491550e+04, -3.350297e+04, -3.350297e+04, 3.238690e+05],
    ),
    (
        "two_axial_groove",
        3000.0,
        [6.525607e-01, 3.933905e+01, 7.758644e+07, 7.096096e+06, -1.861102e+08, 2.129928e+08, 2.275158e+05, -2.776108e+05, -2.776108e+05, 1.108229e+06],
    ),
    (
        "two_axial_groove",
        6000.0,
        [5.130117e-01, 4.742562e+01, 8.151030e+07, 2.975418e+07, -1.837058e+08, 1.487380e+08, 1.594957e+05, -1.465461e+05, -1.465461e+05, 5.559377e+05],
    ),
];

/// The cases' pads: (pivot °, arc °, preload, offset).
fn pads(case: &str) -> Vec<Pad> {
    let two = |m: f64, a: f64| vec![(90.0, 150.0, m, a), (270.0, 150.0, m, a)];
    let list = match case {
        "lemon" => two(0.5, 0.5),
        "partial_arc" => vec![(270.0, 150.0, 0.0, 0.5)],
        "offset_pads" => two(0.5, 0.7),
        _ => two(0.0, 0.5),
    };
    list.into_iter().map(|(p, b, m, a): (f64, f64, f64, f64)| Pad { pivot: p.to_radians(), arc: b.to_radians(), preload: m, offset: a }).collect()
}

/// D 100 mm, L 50 mm, c 0.1 mm, μ 0.02 Pa·s, 5000 N downward: the equilibrium within 1e-3 in ε
/// and 0.1° (0.2° on the two-groove bearing), K and C within 0.6 % of each matrix's largest entry
/// (the grids' own tolerance is 1 %; measured 0.06–0.45 %), 1.2 % on the two-groove bearing.
#[test]
fn fixed_pads_agree_with_ross() {
    for (case, rpm, r) in ROSS {
        let b = JournalBearing::new(FilmModel::Finite, 0.1, 0.05, 1e-4, 0.02, 5000.0, -PI / 2.0).with_pads(pads(case), false);
        let s = b.state(rpm * PI / 30.0).unwrap();
        let two_groove = case == "two_axial_groove";
        let (tol, tol_att) = if two_groove { (0.012, 0.2) } else { (0.006, 0.1) };
        assert!((s.eccentricity - r[0]).abs() < 1e-3, "{case} {rpm}: ε {} against {}", s.eccentricity, r[0]);
        assert!((s.attitude.to_degrees() - r[1]).abs() < tol_att, "{case} {rpm}: attitude {} against {}", s.attitude.to_degrees(), r[1]);
        for (m, refs, what) in [(s.k, &r[2..6], "K"), (s.c, &r[6..10], "C")] {
            let largest = refs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let got = [m[0][0], m[0][1], m[1][0], m[1][1]];
            let worst = got.iter().zip(refs).map(|(g, w)| (g - w).abs()).fold(0.0, f64::max) / largest;
            eprintln!("{case} {rpm} rpm: {what} within {worst:.2e} of the largest entry");
            assert!(worst < tol, "{case} {rpm} rpm: {what} {got:?} against {refs:?}");
        }
    }
}

/// A pad that tilts takes no load across its pivot (theory manual §3.4.3), so its reduced
/// stiffness is `k u uᵀ` along the pivot's radius: four tilting pads with the load on the bottom
/// one (pivots at 0°, 90°, 180°, 270°) carry it straight below the centre, without
/// cross-coupling, kxx set by the side pads alone, and symmetric damping; the same pads fixed
/// have an attitude and cross-coupling.
#[test]
fn tilting_pads_load_on_pad_have_no_cross_coupling() {
    let four: Vec<Pad> =
        [0.0f64, 90.0, 180.0, 270.0].iter().map(|a| Pad { pivot: a.to_radians(), arc: 70f64.to_radians(), preload: 0.25, offset: 0.5 }).collect();
    let b = JournalBearing::new(FilmModel::Finite, 0.1, 0.05, 1e-4, 0.02, 5000.0, -PI / 2.0).with_pads(four.clone(), true);
    let s = b.state(3000.0 * PI / 30.0).unwrap();
    let kn = s.k[1][1].abs();
    assert!(s.attitude.abs() < 1e-5 && s.k[0][1].abs() < 1e-6 * kn && s.k[1][0].abs() < 1e-6 * kn, "{s:?}");
    assert!(s.k[1][1] > 2.0 * s.k[0][0] && s.k[0][0] > 0.0, "the loaded pad is the stiffer: {:?}", s.k);
    assert!((s.c[0][1] - s.c[1][0]).abs() < 1e-6 * s.c[1][1].abs());
    let fixed = JournalBearing::new(FilmModel::Finite, 0.1, 0.05, 1e-4, 0.02, 5000.0, -PI / 2.0).with_pads(four, false).state(3000.0 * PI / 30.0).unwrap();
    assert!(fixed.attitude > 0.1 && (fixed.k[0][1] - fixed.k[1][0]).abs() > 0.1 * fixed.k[0][0].abs(), "{fixed:?}");
}

/// Tilting pads against ROSS 3.1.0's `TiltingPad` (isoviscous, rigid pivots, massless pads,
/// tilts reduced at the running speed as whirl's; 160 × 80 cells a pad; its equilibrium of the
/// journal and of every pad's moment polished to 1e-9 of the load; `bench/ross_pads.py
/// --tilting`, run 2026-12-25): four pads load between pads (80°, m 0.3) and five pads load on
/// pad (60°, m 0.25, offset 0.6), the same journal, oil and load. (ROSS drops a pad whose
/// thinnest film is at its leading edge, and at 3000 rpm the four-pad bearing's upper pads
/// carry nothing in both.) (case, rpm, [ε, kxx, kyy (N/m), cxx, cyy (N·s/m)]); the attitude and
/// the cross terms are zero in both.
const ROSS_TILTING: [(&str, f64, [f64; 5]); 4] = [
    ("lbp", 3000.0, [0.76908, 1.41872e8, 1.41872e8, 3.28135e5, 3.28135e5]),
    ("lbp", 6000.0, [0.56063, 1.11515e8, 1.11515e8, 1.92988e5, 1.92988e5]),
    ("lop", 3000.0, [0.60831, 5.42066e7, 2.43825e8, 1.65907e5, 5.49013e5]),
    ("lop", 6000.0, [0.45480, 9.46245e7, 2.05463e8, 1.48387e5, 2.72785e5]),
];

/// ε within 1e-3, the direct K and C within 0.6 % of the largest (measured 0.05–0.35 %), the
/// attitude and cross terms zero (1e-5 of the largest).
#[test]
fn tilting_pads_agree_with_ross() {
    for (case, rpm, r) in ROSS_TILTING {
        let pads: Vec<Pad> = match case {
            "lbp" => [45.0f64, 135.0, 225.0, 315.0].iter().map(|a| Pad { pivot: a.to_radians(), arc: 80f64.to_radians(), preload: 0.3, offset: 0.5 }).collect(),
            _ => [270.0f64, 342.0, 54.0, 126.0, 198.0]
                .iter()
                .map(|a| Pad { pivot: a.to_radians(), arc: 60f64.to_radians(), preload: 0.25, offset: 0.6 })
                .collect(),
        };
        let b = JournalBearing::new(FilmModel::Finite, 0.1, 0.05, 1e-4, 0.02, 5000.0, -PI / 2.0).with_pads(pads, true);
        let s = b.state(rpm * PI / 30.0).unwrap();
        let (kn, cn) = (r[1].max(r[2]), r[3].max(r[4]));
        let worst =
            [(s.k[0][0] - r[1]) / kn, (s.k[1][1] - r[2]) / kn, (s.c[0][0] - r[3]) / cn, (s.c[1][1] - r[4]) / cn].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        eprintln!("tilting {case} {rpm} rpm: ε {:.5} against {}, K and C within {worst:.2e}", s.eccentricity, r[0]);
        assert!((s.eccentricity - r[0]).abs() < 1e-3 && worst < 6e-3, "{case} {rpm}: {s:?}");
        assert!(s.attitude.abs() < 1e-5 && s.k[0][1].abs() < 1e-5 * kn && s.c[0][1].abs() < 1e-5 * cn, "{case} {rpm}: {s:?}");
    }
}

#[test]
fn pads_input_is_checked() {
    let model = |journal: &str| {
        format!(
            "units = \"si\"\n[[material]]\nname = \"steel\"\ndensity = 7800.0\ne = 2.1e11\nnu = 0.3\n[[shaft]]\n  [[shaft.element]]\n  length = 0.3\n  od = 0.1\n  material = \"steel\"\n  repeat = 2\n[[bearing]]\nname = \"b\"\nstations = [1, 0]\n[bearing.journal]\ndiameter = 0.1\nlength = 0.05\nradial_clearance = 1e-4\nviscosity = 0.02\nload = 5000.0\n{journal}\n[[bearing]]\nname = \"c\"\nstations = [3, 0]\nkxx = 1e8\n"
        )
    };
    let err = |journal: &str| whirl::io::model_file::parse(std::path::Path::new("m.toml"), &model(journal)).unwrap_err().to_string();
    assert!(common::parse(&model("pads = [{ angle_deg = 90, arc_deg = 150 }, { angle_deg = 270, arc_deg = 150 }]")).connections.len() == 2);
    let e = err("pads = [{ angle_deg = 90, arc_deg = 150 }, { angle_deg = 200, arc_deg = 150 }]");
    assert!(e.contains("m.toml:") && e.contains("pad 1 overlaps pad 0"), "{e}");
    let e = err("pads = [{ angle_deg = 90, arc_deg = 150, preload = 1.0 }]");
    assert!(e.contains("preload = 1") && e.contains("[0, 1)"), "{e}");
    let e = err("pads = [{ angle_deg = 90, arc_deg = 400 }]");
    assert!(e.contains("arc_deg = 400"), "{e}");
    let e = err("tilting = true");
    assert!(e.contains("tilting needs pads"), "{e}");
    let e = err("model = \"short\"\npads = [{ angle_deg = 270, arc_deg = 150 }]");
    assert!(e.contains("pads need the finite film"), "{e}");
    let e = err("pads = [{ angle_deg = 270, arc = 150 }]");
    assert!(e.contains("arc"), "{e}");
}

/// With `tilt_reduction = "whirl"` each mode sees the tilting pads reduced at its own whirl
/// frequency: a rigid rotor of mass M on two such bearings (four pads, load between them, so
/// K = kI and C = cI) whirls where `M λ² + 2c(ν)λ + 2k(ν) = 0` with ν = Im λ, which the test
/// solves by its own fixed-point iteration on ν with the law's reduced coefficients; whirl's
/// mode equals that root (1e-6), and differs from the synchronously reduced one.
#[test]
fn tilting_pads_are_reduced_at_each_modes_whirl() {
    let pads: Vec<Pad> =
        [45.0f64, 135.0, 225.0, 315.0].iter().map(|a| Pad { pivot: a.to_radians(), arc: 80f64.to_radians(), preload: 0.3, offset: 0.5 }).collect();
    let text = std::fs::read_to_string(common::root().join("examples/bearings/rigid_rotor_pad_bearings.toml")).unwrap();
    let four = "pads = [{ angle_deg = 45, arc_deg = 80, preload = 0.3 }, { angle_deg = 135, arc_deg = 80, preload = 0.3 }, { angle_deg = 225, arc_deg = 80, preload = 0.3 }, { angle_deg = 315, arc_deg = 80, preload = 0.3 }]\ntilting = true\ntilt_reduction = \"whirl\"";
    let lemon = "pads = [{ angle_deg = 90, arc_deg = 150, preload = 0.5 }, { angle_deg = 270, arc_deg = 150, preload = 0.5 }]";
    assert!(text.contains(lemon));
    let m = common::parse(&text.replace(lemon, four));
    let (rpm, mass) = (3000.0, 1019.716);
    let omega = rpm * PI / 30.0;
    let law = JournalBearing::new(FilmModel::Finite, 0.1, 0.05, 1e-4, 0.02, 5000.0, -PI / 2.0).with_pads(pads, true);
    let root = |nu: f64| {
        let (k, c) = law.reduced_at_whirl(omega, nu).unwrap();
        // M λ² + 2cλ + 2k = 0, the root with Im λ > 0
        let (a, b) = (2.0 * c[0][0] / mass, 2.0 * k[0][0] / mass);
        let re = -0.5 * a;
        let im = (b - re * re).sqrt();
        (re, im)
    };
    let mut nu = (2.0 * law.state(omega).unwrap().k[0][0] / mass).sqrt();
    for _ in 0..60 {
        nu = root(nu).1;
    }
    let (re, im) = root(nu);
    let synchronous = root(omega);
    assert!(
        (synchronous.1 - im).abs() > 1e-3 * im,
        "the whirl frequency {im} is close to the running speed {omega}: the test would not tell the reductions apart"
    );
    eprintln!("whirl-reduced root {re} ± {im}i, synchronously reduced {:?}", synchronous);
    let res = whirl::analysis::modes::analyze(&whirl::assembly::System::new(&m).unwrap(), rpm, Default::default()).unwrap();
    let mode = res.modes.iter().min_by(|a, b| (a.eigenvalue[1].abs() - im).abs().total_cmp(&(b.eigenvalue[1].abs() - im).abs())).unwrap();
    let (got_re, got_im) = (mode.eigenvalue[0], mode.eigenvalue[1].abs());
    assert!(
        (got_re - re).abs() < 1e-6 * im && (got_im - im).abs() < 1e-6 * im,
        "whirl's mode {got_re} ± {got_im}i against {re} ± {im}i (synchronous {synchronous:?})"
    );
}
