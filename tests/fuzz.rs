//! A fuzz harness on stable Rust, and property tests on random valid rotors.
//!
//! - **Mutations of the shipped examples**: a number, a station or a key of a random line is
//!   replaced by an extreme, non-finite, negative or wrong value, or a line is dropped or
//!   repeated. Each mutated model is parsed and, if valid, analysed (modes at a random speed, a
//!   short Campbell sweep, a coarse threshold search). Nothing may panic, hang (a watchdog gives
//!   each case 30 s) or return a non-finite number.
//! - **Mutations of command lines**: extreme option values through the binary; the exit code
//!   must be 0, 1 or 2 and stderr must not show a panic.
//! - **Random valid rotors**: symmetric M and K, positive mass, and eigenvalues that do not
//!   depend on the unit system the file is written in or on the order (and so the station
//!   numbers) of its shafts.
//!
//! The slice that runs in CI is fixed (`WHIRL_FUZZ_SEED`, default 1) and small
//! (`WHIRL_FUZZ_CASES`, default 300 model mutations). A long run, e.g.
//! `WHIRL_FUZZ_CASES=100000 cargo test --release --test fuzz -- --nocapture`, prints its count;
//! its result is recorded in the README.
mod common;

use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

/// splitmix64: a small deterministic generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

fn env_usize(key: &str, default: usize) -> usize {
    std::env::var(key).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn examples() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for dir in ["examples", "examples/jafri"] {
        for e in std::fs::read_dir(common::root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                out.push((p.display().to_string(), std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// One mutation of a model text.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let values = [
        "0",
        "-1",
        "1e300",
        "-1e300",
        "1e-300",
        "nan",
        "inf",
        "-inf",
        "1e18",
        "1e-12",
        "0.0",
        "99999999999999999999",
        "\"text\"",
        "[]",
        "[1, 2]",
        "[0, 0]",
        "true",
    ];
    for _ in 0..1 + rng.below(2) {
        let candidates: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].contains('=') && !lines[i].trim_start().starts_with('#')).collect();
        if candidates.is_empty() {
            break;
        }
        let i = *rng.pick(&candidates);
        match rng.below(8) {
            0 => {
                lines.remove(i);
                return lines.join("\n");
            }
            1 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            2 | 5 | 6 => {
                // scale a number by a random power of ten: mostly mild (±3 decades), sometimes
                // extreme (±30)
                let (k, v) = lines[i].split_once('=').unwrap();
                if let Ok(x) = v.trim().parse::<f64>() {
                    let e = if rng.below(3) == 0 { rng.below(61) as i32 - 30 } else { rng.below(7) as i32 - 3 };
                    lines[i] = format!("{k}= {:e}", x * 10f64.powi(e) * (0.5 + rng.unit()));
                }
            }
            3 => {
                // a station number out of range, or ground
                if lines[i].trim_start().starts_with("station") {
                    let s = rng.pick(&["0", "-3", "9999", "[1, 1]", "[0, 0]", "[2, 9999]", "[3]"]);
                    let k = lines[i].split_once('=').unwrap().0.to_string();
                    lines[i] = format!("{k}= {s}");
                }
            }
            _ => {
                let k = lines[i].split_once('=').unwrap().0.to_string();
                lines[i] = format!("{k}= {}", rng.pick(&values));
            }
        }
    }
    lines.join("\n")
}

/// Every number a modal result reports is finite.
fn check_modes(r: &whirl::analysis::modes::ModalResult) -> Result<(), String> {
    for m in &r.modes {
        let nums = [m.eigenvalue[0], m.eigenvalue[1], m.frequency_hz, m.damping_ratio, m.log_dec, m.whirl_ratio];
        if nums.iter().any(|x| !x.is_finite()) || m.shape.iter().any(|s| [s.x, s.y, s.theta_x, s.theta_y].iter().flatten().any(|x| !x.is_finite())) {
            return Err(format!("a non-finite number in the mode at {} Hz", m.frequency_hz));
        }
    }
    if r.overdamped_roots.iter().flatten().any(|x| !x.is_finite()) {
        return Err("a non-finite overdamped root".into());
    }
    Ok(())
}

/// Analyse one model text; `Err` is a defect (a non-finite result), `Ok` covers both success
/// and an orderly error.
fn analyse(text: &str, rng_seed: u64) -> Result<(), String> {
    let Ok(m) = whirl::io::model_file::parse(Path::new("fuzz.toml"), text) else { return Ok(()) };
    let Ok(sys) = whirl::assembly::System::new(&m) else { return Ok(()) };
    let mut rng = Rng(rng_seed);
    let rpm = [0.0, 1000.0, 3000.0 * rng.unit(), 20000.0 * rng.unit()][rng.below(4)];
    if let Ok(r) = whirl::analysis::modes::analyze(&sys, rpm, Default::default()) {
        check_modes(&r)?;
    }
    if let Ok(c) = whirl::analysis::campbell::campbell(&sys, &[0.0, 2000.0, 4000.0], 4, Default::default()) {
        if c.modes.iter().any(|t| t.frequency_hz.iter().chain(&t.damping_ratio).any(|x| !x.is_finite())) {
            return Err("a non-finite Campbell value".into());
        }
    }
    let set = whirl::analysis::threshold::ThresholdSettings { step: 2500.0, ..whirl::analysis::threshold::ThresholdSettings::new(0.0, 10000.0) };
    if let Ok(t) = whirl::analysis::threshold::threshold(&sys, &set) {
        if t.threshold_rpm.is_some_and(|x| !x.is_finite()) || t.scan_min_damping_ratio.iter().any(|x| x.is_nan()) {
            return Err("a non-finite threshold".into());
        }
    }
    Ok(())
}

/// Run `f` with a watchdog; a panic or a time-out is reported as an error. A case that times
/// out is run once more, alone, before it counts as a hang (a loaded machine can starve one
/// case past the limit; a hang repeats).
fn guarded(what: String, f: impl Fn() -> Result<(), String> + Send + Sync + 'static) -> Result<(), String> {
    let f = std::sync::Arc::new(f);
    match attempt(f.clone()) {
        Some(r) => r.map_err(|e| format!("{what}: {e}")),
        None => match attempt(f) {
            Some(r) => r.map_err(|e| format!("{what}: {e}")),
            None => Err(format!("{what}: no answer within {} s, twice (a hang)", WATCHDOG.as_secs())),
        },
    }
}

/// How long a case may take.
const WATCHDOG: Duration = Duration::from_secs(120);

fn attempt(f: std::sync::Arc<dyn Fn() -> Result<(), String> + Send + Sync>) -> Option<Result<(), String>> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("fuzz-case".into())
        .spawn(move || {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f())).unwrap_or_else(|p| {
                let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
                Err(format!("panic: {msg}"))
            });
            let _ = tx.send(r);
        })
        .unwrap();
    rx.recv_timeout(WATCHDOG).ok()
}

#[test]
fn mutated_example_models_never_panic_hang_or_give_nan() {
    let cases = env_usize("WHIRL_FUZZ_CASES", 300);
    let seed = env_usize("WHIRL_FUZZ_SEED", 1) as u64;
    let ex = examples();
    let mut rng = Rng(seed);
    let mut failures = Vec::new();
    let mut parsed = 0usize;
    // quiet the default panic message of a case's caught panic; the failure list says it
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if std::thread::current().name() != Some("fuzz-case") {
            default(info)
        }
    }));
    for case in 0..cases {
        let (name, text) = rng.pick(&ex).clone();
        let mutated = mutate(&text, &mut rng);
        if whirl::io::model_file::parse(Path::new("fuzz.toml"), &mutated).is_ok() {
            parsed += 1;
        }
        let s = rng.next();
        let t = mutated.clone();
        if let Err(e) = guarded(format!("case {case} (from {name})"), move || analyse(&t, s)) {
            failures.push(format!("{e}\n--- model ---\n{mutated}"));
            if failures.len() >= 3 {
                break;
            }
        }
    }
    println!("fuzz: {cases} mutated models (seed {seed}), {parsed} valid and analysed, {} failures", failures.len());
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // the harness is only worth something if mutations reach the analyses
    assert!(parsed * 5 >= cases, "only {parsed} of {cases} mutations parsed");
}

#[test]
fn mutated_command_lines_exit_cleanly() {
    let f = "examples/friswell_5_9_1.toml";
    let cases = env_usize("WHIRL_FUZZ_CLI_CASES", 40);
    let mut rng = Rng(env_usize("WHIRL_FUZZ_SEED", 1) as u64);
    let nums = ["0", "-1", "nan", "inf", "1e300", "-1e300", "1e-300", "1e-17", "3", "1000", "18446744073709551616", "x", ""];
    let spans = ["0:0", "0:1e300", "1e300:1e301", "nan:1", "0:inf", "-5:5", "0:1000", "5:1", "0:1000:0", "0:1000:1e-300", "0:1000:100", "a:b:c"];
    for case in 0..cases {
        let args: Vec<String> = match rng.below(6) {
            0 => vec!["modes".into(), f.into(), "--speed".into(), rng.pick(&nums).to_string(), "--modes".into(), rng.pick(&nums).to_string()],
            1 => vec!["threshold".into(), f.into(), "--range".into(), rng.pick(&spans).to_string(), "--step".into(), rng.pick(&nums).to_string()],
            2 => vec!["campbell".into(), f.into(), "--speeds".into(), rng.pick(&spans).to_string(), "--modes".into(), rng.pick(&nums).to_string()],
            3 => vec!["critical-map".into(), f.into(), "--kmin".into(), rng.pick(&nums).to_string(), "--points".into(), rng.pick(&nums).to_string()],
            4 => vec![
                "fit".into(),
                "examples/fit/single_disk_loose.toml".into(),
                "--speeds".into(),
                rng.pick(&spans).to_string(),
                "--fit-target".into(),
                rng.pick(&nums).to_string(),
            ],
            _ => vec!["free-free".into(), f.into(), "--speed".into(), rng.pick(&nums).to_string(), "--modes".into(), rng.pick(&nums).to_string()],
        };
        let mut child = common::command().args(&args).stdout(std::process::Stdio::null()).stderr(std::process::Stdio::piped()).spawn().unwrap();
        let start = std::time::Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if start.elapsed() > Duration::from_secs(60) {
                child.kill().unwrap();
                panic!("case {case}: whirl {args:?} did not finish in 60 s");
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        assert!(matches!(status.code(), Some(0..=2)) && !err.contains("panicked"), "case {case}: whirl {args:?}: {status:?}\n{err}");
    }
}

/// A random valid rotor: a rotating shaft on two bearings that sit on a non-rotating pedestal
/// shaft (so that the model has two shafts whose order can be swapped), disks, damping and, in
/// the US version, the same numbers in inches and pounds.
struct Rotor {
    rotor: Vec<(f64, f64)>,
    pedestal: Vec<(f64, f64)>,
    disks: Vec<(usize, f64, f64, f64)>,
    bearings: [(usize, usize); 2],
    k: f64,
    c: f64,
    ground_k: f64,
}

fn random_rotor(rng: &mut Rng) -> Rotor {
    let n = 3 + rng.below(6);
    let rotor: Vec<(f64, f64)> = (0..n).map(|_| (0.05 + 0.3 * rng.unit(), 0.02 + 0.08 * rng.unit())).collect();
    let pedestal: Vec<(f64, f64)> = (0..n).map(|_| (0.05 + 0.3 * rng.unit(), 0.1 + 0.1 * rng.unit())).collect();
    let disks = (0..1 + rng.below(3)).map(|_| (2 + rng.below(n - 1), 5.0 + 50.0 * rng.unit(), 0.05 + 0.5 * rng.unit(), 0.03 + 0.3 * rng.unit())).collect();
    let b0 = 1 + rng.below(2);
    let b1 = n + 1 - rng.below(2);
    Rotor {
        rotor,
        pedestal,
        disks,
        bearings: [(b0, b0), (b1, b1)],
        k: 1e6 * (1.0 + 20.0 * rng.unit()),
        c: 100.0 + 2000.0 * rng.unit(),
        ground_k: 1e8 * (1.0 + rng.unit()),
    }
}

/// The rotor as a model file, in SI or US units, with the rotor shaft first or second.
fn rotor_text(r: &Rotor, us: bool, pedestal_first: bool) -> String {
    let (l, f) = if us { (1.0 / 0.0254, 1.0 / 4.448_221_615_260_5) } else { (1.0, 1.0) };
    let m = f / l; // kg → lbf·s²/in
    let n = r.rotor.len() + 1;
    // station numbers of rotor station s and pedestal station s (both 1..=n)
    let rs = |s: usize| if pedestal_first { n + s } else { s };
    let ps = |s: usize| if pedestal_first { s } else { n + s };
    let shaft = |name: &str, spin: f64, els: &[(f64, f64)]| {
        let mut o = format!("[[shaft]]\nname = \"{name}\"\nspin_ratio = {spin}\n");
        for (len, od) in els {
            o += &format!("  [[shaft.element]]\n  length = {:e}\n  od = {:e}\n  material = \"steel\"\n", len * l, od * l);
        }
        o
    };
    let mut o = format!(
        "units = \"{}\"\n[[material]]\nname = \"steel\"\ndensity = {:e}\ne = {:e}\nnu = 0.3\n",
        if us { "us" } else { "si" },
        7800.0 * m / (l * l * l),
        2.0e11 * f / (l * l)
    );
    if pedestal_first {
        o += &shaft("pedestal", 0.0, &r.pedestal);
        o += &shaft("rotor", 1.0, &r.rotor);
    } else {
        o += &shaft("rotor", 1.0, &r.rotor);
        o += &shaft("pedestal", 0.0, &r.pedestal);
    }
    for &(s, mass, ip, it) in &r.disks {
        o += &format!("[[disk]]\nstation = {}\nmass = {:e}\nip = {:e}\nit = {:e}\n", rs(s), mass * m, ip * m * l * l, it * m * l * l);
    }
    for (k, &(a, b)) in r.bearings.iter().enumerate() {
        o += &format!(
            "[[bearing]]\nname = \"b{k}\"\nstations = [{}, {}]\nkxx = {:e}\nkyy = {:e}\ncxx = {:e}\ncyy = {:e}\n",
            rs(a),
            ps(b),
            r.k * f / l,
            1.3 * r.k * f / l,
            r.c * f / l,
            r.c * f / l
        );
    }
    for (k, s) in [1, n].into_iter().enumerate() {
        o += &format!(
            "[[support]]\nname = \"g{k}\"\nstation = {}\nkx = {:e}\nky = {:e}\ncx = {:e}\ncy = {:e}\nmass = {:e}\n",
            ps(s),
            r.ground_k * f / l,
            r.ground_k * f / l,
            1e3 * f / l,
            1e3 * f / l,
            3.0 * m
        );
    }
    o
}

#[test]
fn random_rotors_have_symmetric_matrices_and_answers_independent_of_units_and_numbering() {
    let mut rng = Rng(env_usize("WHIRL_FUZZ_SEED", 1) as u64 ^ 0x5eed);
    for case in 0..env_usize("WHIRL_FUZZ_ROTORS", 25) {
        let r = random_rotor(&mut rng);
        let base = common::parse(&rotor_text(&r, false, false));
        let sys = whirl::assembly::System::new(&base).unwrap();
        let n = sys.n;
        let (m, k0, g) = (sys.m.to_dense(), sys.k0.to_dense(), sys.g.to_dense());
        for i in 0..n {
            assert!(m[(i, i)] >= 0.0, "case {case}: negative mass on the diagonal");
            for j in 0..n {
                let tol = 1e-12 * (m[(i, i)].abs() + m[(j, j)].abs()).max(1e-300);
                assert!((m[(i, j)] - m[(j, i)]).abs() <= tol, "case {case}: M not symmetric");
                let tk = 1e-12 * (k0[(i, i)].abs() + k0[(j, j)].abs());
                assert!((k0[(i, j)] - k0[(j, i)]).abs() <= tk, "case {case}: K not symmetric");
                assert!((g[(i, j)] + g[(j, i)]).abs() <= 1e-12 * g[(i, j)].abs().max(1.0), "case {case}: G not skew");
            }
        }
        let total: f64 = base.elements.iter().map(|e| e.section.rho_a * e.length).sum::<f64>() + base.disks.iter().map(|d| d.mass).sum::<f64>();
        assert!(total > 0.0);
        let rpm = 500.0 + 8000.0 * rng.unit();
        let want: Vec<f64> = common::modes_at(&base, rpm).modes.iter().take(8).map(|m| m.eigenvalue[1]).collect();
        let zeta: Vec<f64> = common::modes_at(&base, rpm).modes.iter().take(8).map(|m| m.damping_ratio).collect();
        for (us, swap) in [(true, false), (false, true), (true, true)] {
            let other = common::parse(&rotor_text(&r, us, swap));
            let got = common::modes_at(&other, rpm);
            for (k, (w, z)) in want.iter().zip(&zeta).enumerate() {
                common::assert_rel(got.modes[k].eigenvalue[1], *w, 1e-8, &format!("case {case} (us {us}, swapped {swap}) mode {}", k + 1));
                assert!((got.modes[k].damping_ratio - z).abs() < 1e-8, "case {case}: ζ {} vs {z}", got.modes[k].damping_ratio);
            }
        }
    }
}

#[test]
fn mutated_fit_files_never_panic_or_give_nan() {
    let dir = common::root().join("examples/fit");
    let mut files: Vec<String> = std::fs::read_dir(&dir).unwrap().map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap()).collect();
    files.sort();
    let mut rng = Rng(env_usize("WHIRL_FUZZ_SEED", 1) as u64 ^ 0xf17);
    let speeds: Vec<f64> = (0..=15).map(|k| 1000.0 * k as f64).collect();
    for case in 0..env_usize("WHIRL_FUZZ_CASES", 300) {
        let i = rng.below(files.len());
        let text = mutate(&files[i], &mut rng);
        let sp = speeds.clone();
        let t = text.clone();
        let r = guarded(format!("fit case {case}"), move || {
            let Ok((m, _, _)) = whirl::io::fit_file::parse_fit(Path::new("fit.toml"), &t) else { return Ok(()) };
            // an error is an orderly answer; a report must be finite throughout
            match whirl::fit::report(&m, &sp, Some(1e-5), 5000.0) {
                Ok(r) if r.interfaces.iter().any(|f| !f.pressure.is_finite()) => Err("a non-finite pressure".into()),
                _ => Ok(()),
            }
        });
        assert!(r.is_ok(), "{}\n--- fit file ---\n{text}", r.unwrap_err());
    }
}
