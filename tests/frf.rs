//! `whirl frf`: the one-degree-of-freedom fit (Jafri 2007, eq. D2) on responses with known
//! answers — an oscillator with the seed's Table D1 scale (a pedestal of about 125 Hz), exact and
//! with 2 % noise, complex and magnitude only, in SI and US units.
mod common;

use faer::c64;
use whirl::analysis::frf::{FrfKind, fit_frf};

const K: f64 = 8.4e6; // N/m
const C: f64 = 3.8e3; // N·s/m
const M: f64 = 13.6; // kg

/// The accelerance `−ω²/(K − Mω² + iCω)` at 40–260 Hz, each value multiplied by
/// `1 + noise (g₁ + i g₂)` with Gaussian g from a fixed generator.
fn accelerance(noise: f64) -> (Vec<f64>, Vec<c64>) {
    let mut gauss = common::gaussian(0x9e37_79b9_7f4a_7c15);
    let f: Vec<f64> = (0..=110).map(|i| 40.0 + 2.0 * i as f64).collect();
    let h = f
        .iter()
        .map(|fi| {
            let w = 2.0 * std::f64::consts::PI * fi;
            let exact = c64::new(-w * w, 0.0) / c64::new(K - M * w * w, C * w);
            exact * c64::new(1.0 + noise * gauss(), noise * gauss())
        })
        .collect();
    (f, h)
}

#[test]
fn noisy_responses_give_k_c_m_within_their_intervals() {
    let (f, h) = accelerance(0.02);
    for magnitude_only in [false, true] {
        let fit = fit_frf(FrfKind::Accelerance, &f, &h, magnitude_only).unwrap();
        for (name, got, interval, want, tol) in [
            ("K", fit.stiffness, fit.stiffness_interval, K, 0.03),
            ("C", fit.damping, fit.damping_interval, C, 0.08),
            ("M", fit.mass, fit.mass_interval, M, 0.03),
        ] {
            assert!((got / want - 1.0).abs() < tol, "magnitude only {magnitude_only}: {name} {got} against {want}");
            assert!(interval[0] <= want && want <= interval[1], "magnitude only {magnitude_only}: {name} interval {interval:?} misses {want}");
        }
        assert!(fit.residual > 0.005 && fit.residual < 0.05, "{}", fit.residual);
    }
}

/// The command line reads the file's columns (real and imaginary; magnitude and phase), writes
/// K, C, M in the units asked for, and names what it refuses.
#[test]
fn the_command_reads_the_columns_and_units() {
    let (f, h) = accelerance(0.0);
    let dir = common::Scratch::new("frf");
    let ri = dir.join("ri.csv");
    let mp = dir.join("mp.csv");
    let us = dir.join("us.csv");
    let (mut a, mut b, mut c) = (String::from("frequency, re, im\n"), String::from("frequency, mag, phase\n"), String::from("frequency, re, im\n"));
    // (in/s²)/lbf = (m/s²)/N × (0.0254 m/in)⁻¹ × 4.448 N/lbf
    let per_us = 4.448_221_615_260_5 / 0.0254;
    for (fi, v) in f.iter().zip(&h) {
        a.push_str(&format!("{fi}, {:e}, {:e}\n", v.re, v.im));
        b.push_str(&format!("{fi}, {:e}, {:e}\n", v.norm(), v.im.atan2(v.re).to_degrees()));
        c.push_str(&format!("{fi}, {:e}, {:e}\n", v.re * per_us, v.im * per_us));
    }
    std::fs::write(&ri, a).unwrap();
    std::fs::write(&mp, b).unwrap();
    std::fs::write(&us, c).unwrap();
    let get = |args: &[&str]| common::json(&common::whirl(args));
    let x = get(&["frf", ri.to_str().unwrap(), "--json"]);
    let y = get(&["frf", mp.to_str().unwrap(), "--magnitude", "mag", "--phase", "phase", "--json"]);
    let z = get(&["frf", us.to_str().unwrap(), "--units", "us", "--json"]);
    for v in [&x, &y, &z] {
        for (key, want) in [("stiffness", K), ("damping", C), ("mass", M)] {
            let got = v[key].as_f64().unwrap();
            assert!((got / want - 1.0).abs() < 1e-6, "{key} {got} against {want}");
        }
    }
    let svg = dir.join("frf.svg");
    let out = common::whirl(&["frf", ri.to_str().unwrap(), "--svg", svg.to_str().unwrap()]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = common::stdout(&out);
    assert!(text.contains("stiffness K") && text.contains("N/m"), "{text}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("phase"));
    let out = common::whirl(&["frf", ri.to_str().unwrap(), "--real", "re"]);
    assert!(!out.status.success() && common::stderr(&out).contains("--imag"), "{}", common::stderr(&out));
    let out = common::whirl(&["frf", ri.to_str().unwrap(), "--kind", "inertance"]);
    assert!(!out.status.success() && common::stderr(&out).contains("accelerance, mobility or receptance"), "{}", common::stderr(&out));
}
