//! `whirl decay` on free decays with known answers: exact decaying sinusoids (the damped
//! oscillator's `e^{−ζω_n t} cos(ω_d t)`, ω_d = ω_n√(1 − ζ²)), two modes in noise, and a free
//! decay that whirl's own `simulate` integrates, against the mode `whirl modes` computes.
mod common;

use whirl::analysis::decay::{DecayMode, decay, decay_mode};

/// `Σ a e^{−ζω_n t} cos(ω_d t)` over `modes` (f_d in Hz, ζ, a), sampled at `fs` for `t_end` s,
/// plus `noise` times a Gaussian sequence of its own (Box–Muller on a fixed linear congruential
/// generator, so the test is reproducible).
fn record(modes: &[(f64, f64, f64)], fs: f64, t_end: f64, noise: f64) -> Vec<f64> {
    let mut gauss = common::gaussian(0x2545_f491_4f6c_dd1d);
    let n = (t_end * fs) as usize;
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let clean: f64 = modes
                .iter()
                .map(|&(f, z, a)| {
                    let wd = 2.0 * std::f64::consts::PI * f;
                    let wn = wd / (1.0 - z * z).sqrt();
                    a * (-z * wn * t).exp() * (wd * t).cos()
                })
                .sum();
            clean + noise * gauss()
        })
        .collect()
}

fn check(m: &DecayMode, f: f64, z: f64, tol_f: f64, tol_z: f64, what: &str) {
    assert!((m.frequency_hz / f - 1.0).abs() < tol_f, "{what}: f {} against {f}", m.frequency_hz);
    assert!((m.damping_ratio / z - 1.0).abs() < tol_z, "{what}: ζ {} against {z}", m.damping_ratio);
    let delta = 2.0 * std::f64::consts::PI * z / (1.0 - z * z).sqrt();
    assert!((m.log_dec / delta - 1.0).abs() < tol_z, "{what}: δ {} against {delta}", m.log_dec);
}

/// Without noise the record is one exponentially decaying sinusoid: frequency to 1e-5, ζ and δ
/// to 2e-3, and the intervals hold the true values. A heavily damped mode (ζ = 0.1, its
/// amplitude halved every cycle) leaves few cycles above the filter's own floor: 5e-3 and 3e-2.
#[test]
fn an_exact_decay_gives_its_frequency_and_damping() {
    for (f, z, fs, t_end) in [(25.0, 0.02, 2000.0, 4.0), (146.9, 0.004, 5000.0, 3.0), (60.0, 0.01, 1000.0, 2.0)] {
        let x = record(&[(f, z, 1.0)], fs, t_end, 0.0);
        let m = decay_mode(&x, 1.0 / fs, None).unwrap();
        check(&m, f, z, 1e-5, 2e-3, &format!("{f} Hz, ζ {z}"));
        assert!(m.damping_ratio_interval[0] <= z * (1.0 + 2e-3) && z * (1.0 - 2e-3) <= m.damping_ratio_interval[1], "{m:?}");
        assert!(m.band_hz[0] < f && f < m.band_hz[1] && m.cycles >= 10, "{m:?}");
    }
    let x = record(&[(8.0, 0.1, 1.0)], 500.0, 5.0, 0.0);
    let m = decay_mode(&x, 1.0 / 500.0, None).unwrap();
    check(&m, 8.0, 0.1, 5e-3, 3e-2, "8 Hz, ζ 0.1");
}

/// Two modes and 1 % noise (of the larger mode's start): each isolated in its band; the
/// frequencies to 1e-3 and ζ to 5 %; without a band the spectrum's largest peak is taken.
#[test]
fn two_modes_in_noise_are_read_band_by_band() {
    let (fs, t_end) = (2000.0, 4.0);
    let x = record(&[(25.0, 0.02, 1.0), (71.0, 0.01, 0.6)], fs, t_end, 0.01);
    let d = decay("probe", &x, 1.0 / fs, &[[18.0, 32.0], [60.0, 85.0]]).unwrap();
    check(&d.modes[0], 25.0, 0.02, 1e-3, 5e-2, "25 Hz");
    check(&d.modes[1], 71.0, 0.01, 1e-3, 5e-2, "71 Hz");
    let auto = decay_mode(&x, 1.0 / fs, None).unwrap();
    check(&auto, 25.0, 0.02, 1e-3, 5e-2, "the largest peak");
    assert!(decay_mode(&x, 1.0 / fs, Some([900.0, 1200.0])).unwrap_err().contains("Nyquist"));
}

/// A free decay that `whirl simulate` integrates (Friswell's Ex. 5.9.5 rotor at rest, damped
/// bearings, released from a displacement of its first disk), written as a test-data file and
/// read back by `whirl decay`: its first mode is the one `whirl modes` computes (13.888 Hz,
/// ζ = 0.0506), to 1e-3 in frequency and 1e-2 in ζ.
#[test]
fn a_simulated_free_decay_has_the_modes_damping() {
    let model = common::root().join("examples/friswell_5_9_5.toml");
    let model = model.to_str().unwrap();
    let sim = common::json(&common::whirl(&["simulate", model, "--speed", "0", "--duration", "2", "--initial", "3:x=1e-4", "--probes", "3", "--json"]));
    let t = sim["time"].as_array().unwrap();
    let x = sim["probes"][0]["x"].as_array().unwrap();
    let mut csv = String::from("time, disk x\n");
    for (a, b) in t.iter().zip(x) {
        csv.push_str(&format!("{}, {}\n", a.as_f64().unwrap(), b.as_f64().unwrap()));
    }
    let dir = common::Scratch::new("decay");
    let data = dir.join("rap.csv");
    std::fs::write(&data, csv).unwrap();
    let d = common::json(&common::whirl(&["decay", data.to_str().unwrap(), "--band", "8:20", "--json"]));
    let m = &d["modes"][0];
    let modes = common::json(&common::whirl(&["modes", model, "--speed", "0", "--json"]));
    let first = &modes["modes"][0];
    let (f, z) = (first["frequency_hz"].as_f64().unwrap(), first["damping_ratio"].as_f64().unwrap());
    let (fm, zm) = (m["frequency_hz"].as_f64().unwrap(), m["damping_ratio"].as_f64().unwrap());
    assert!((fm / f - 1.0).abs() < 1e-3 && (zm / z - 1.0).abs() < 1e-2, "decay {fm} Hz, ζ {zm}; modes {f} Hz, ζ {z}");
    for key in ["frequency_interval_hz", "damping_ratio_interval", "log_dec", "log_dec_interval", "cycles", "band_hz"] {
        assert!(!m[key].is_null(), "{key}");
    }
    // the command names what is wrong
    let out = common::whirl(&["decay", data.to_str().unwrap(), "--signal", "y"]);
    assert!(!out.status.success() && common::stderr(&out).contains("disk x"), "{}", common::stderr(&out));
    let out = common::whirl(&["decay", data.to_str().unwrap(), "--band", "20:8"]);
    assert!(!out.status.success() && common::stderr(&out).contains("--band"), "{}", common::stderr(&out));
}
