//! Validation against Friswell, Penny, Garvey & Lees, *Dynamics of Rotating Machines*
//! (Cambridge, 2010), §5.9: the published eigenvalue magnitudes of Examples 5.9.1, 5.9.2, 5.9.5
//! and 5.9.9, computed there with Timoshenko elements. The models are the shipped examples.
mod common;
use common::*;

fn check(file: &str, rpm: f64, want: &[f64], tol: f64) {
    let m = load(file);
    let got = abs_lambda(&m, rpm);
    for (k, w) in want.iter().enumerate() {
        assert_rel(got[k], *w, tol, &format!("{file} at {rpm} rpm, |λ{}|", k + 1));
    }
}

#[test]
fn example_5_9_1_isotropic_bearings() {
    let f = "examples/friswell_5_9_1.toml";
    check(f, 0.0, &[86.66, 86.66, 274.31, 274.31, 716.78, 716.78], 1e-3);
    check(f, 4000.0, &[85.39, 87.80, 251.78, 294.71, 600.18, 827.08], 1e-3);
}

#[test]
fn example_5_9_2_anisotropic_bearings_48_elements() {
    let f = "examples/friswell_5_9_2.toml";
    check(f, 0.0, &[82.65, 86.66, 254.52, 274.31, 679.49, 716.79], 1e-3);
    check(f, 4000.0, &[82.33, 86.86, 239.64, 287.25, 583.49, 806.89], 1e-3);
}

#[test]
fn example_5_9_5_damped_bearings() {
    let m = load("examples/friswell_5_9_5.toml");
    let r = modes_at(&m, 0.0);
    let two_pi = 2.0 * std::f64::consts::PI;
    let abs_hz = [13.91, 13.91, 48.18, 48.18, 137.06, 137.06];
    let damped_hz = [13.89, 13.89, 46.54, 46.54, 103.22, 103.22];
    for k in 0..6 {
        let md = &r.modes[k];
        assert_rel(md.eigenvalue[0].hypot(md.eigenvalue[1]) / two_pi, abs_hz[k], 1e-2, &format!("|λ{}| (Hz)", k + 1));
        assert_rel(md.frequency_hz, damped_hz[k], 1e-2, &format!("damped frequency {} (Hz)", k + 1));
        assert!(md.damping_ratio > 0.0 && md.stable);
    }
}

#[test]
fn example_5_9_9_overhung_rotor() {
    let f = "examples/friswell_5_9_9.toml";
    check(f, 0.0, &[90.14, 90.14, 630.73, 630.73, 830.43, 830.43], 1e-3);
    check(f, 4000.0, &[76.19, 103.91, 565.99, 634.23, 647.75, 1174.2], 1e-3);
}

/// Friswell Fig. 5.x: in Example 5.9.1 at 4000 rpm the lower of each split pair whirls backward
/// and the upper forward.
#[test]
fn example_5_9_1_whirl_directions() {
    let m = load("examples/friswell_5_9_1.toml");
    let r = modes_at(&m, 4000.0);
    use whirl::analysis::modes::Whirl::*;
    let w: Vec<_> = r.modes.iter().take(6).map(|m| m.whirl).collect();
    assert_eq!(w, vec![Backward, Forward, Backward, Forward, Backward, Forward]);
}
