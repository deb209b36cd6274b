//! Time integration of the rotor with its nonlinear (friction) interface laws, at constant
//! speed (theory manual §4.7).
//!
//! The linear part `M q̈ + C q̇ + K q` is assembled at the speed without the amplitude-dependent
//! connections; each of those adds its force `f(Δ, Δ̇, s)` and tangent from its law's time-domain
//! contract ([`crate::model::law::ConnectionLaw::force`]), with the shaft's angle `ω t` for its
//! rotating frame and its internal state s (a slider) committed at the end of each step.
//! The integrator is Newmark's average-acceleration rule (γ = 1/2, β = 1/4: implicit,
//! unconditionally stable, no numerical damping), each step solved by Newton's method on the
//! displacements to a relative change of 1e-10 (at most 50 iterations; a step that does not
//! converge is an error naming the time). Massless coordinates are algebraic equations of the
//! same system, solved with it.
//!
//! The steady state: over the last quarter of the run the relative tilt across each
//! nonlinear interface is measured; when its amplitude is steady (within 2 % over that window) and
//! has not decayed, it is reported as the limit cycle with the frequency of its zero crossings.

use faer::Mat;
use faer::linalg::solvers::Solve;
use serde::Serialize;

use crate::analysis::limit_cycle::InterfaceAmplitude;
use crate::assembly::System;
use crate::model::law::TimeContext;
use crate::units::rpm_to_rad;

/// An initial displacement or velocity of one station coordinate.
#[derive(Clone, Copy, Debug)]
pub struct Initial {
    /// the station
    pub station: usize,
    /// 0 x, 1 y, 2 θx, 3 θy
    pub dof: usize,
    /// m or rad (displacement), m/s or rad/s (velocity)
    pub value: f64,
    /// a velocity rather than a displacement
    pub velocity: bool,
}

/// What to simulate.
#[derive(Clone, Debug)]
pub struct SimulationSettings {
    /// constant speed, rpm
    pub rpm: f64,
    /// simulated time, s
    pub duration: f64,
    /// time step, s
    pub dt: f64,
    /// initial conditions (the rest starts at rest)
    pub initial: Vec<Initial>,
}

/// The steady whirl found in time.
#[derive(Clone, Debug, Serialize)]
pub struct SteadyWhirl {
    /// frequency of the relative tilt's zero crossings, Hz
    pub frequency_hz: f64,
    /// amplitude of the relative tilt across each nonlinear interface, rad
    pub interfaces: Vec<InterfaceAmplitude>,
}

/// The result of a run.
#[derive(Clone, Debug, Serialize)]
pub struct Simulation {
    /// the speed, rpm
    pub speed_rpm: f64,
    /// time step, s
    pub dt: f64,
    /// steps taken
    pub steps: usize,
    /// sample times, s (every `stride` steps)
    pub time: Vec<f64>,
    /// per interface: its name and the relative tilt (θx, θy) at the sample times
    pub interface_tilt: Vec<(String, Vec<[f64; 2]>)>,
    /// the steady whirl, `None` (null) when the motion decays or has not settled
    pub limit_cycle: Option<SteadyWhirl>,
    /// what the steady-state check found
    pub notes: Vec<String>,
}

/// Run the simulation (module docs).
pub fn simulate(sys_full: &System, set: &SimulationSettings) -> crate::Result<Simulation> {
    let bad = |name: &str, v: f64, e: &str| crate::Error::InvalidArgument { name: name.into(), value: crate::io::num(v), expected: e.into() };
    if !(set.dt > 0.0 && set.duration > 0.0 && set.duration.is_finite()) || set.duration / set.dt > 1e7 {
        return Err(bad("duration / dt", set.duration / set.dt, "need dt > 0, duration > 0 and at most 1e7 steps"));
    }
    if !(set.rpm.is_finite() && set.rpm >= 0.0) {
        return Err(bad("speed", set.rpm, "a finite speed ≥ 0 rpm"));
    }
    let model = sys_full.model();
    let nl: Vec<usize> = (0..model.connections.len()).filter(|&i| model.connections[i].law.amplitude_dependent()).collect();
    let mut linear_model = model.clone();
    linear_model.connections.retain(|c| !c.law.amplitude_dependent());
    let sys = System::new(&linear_model)?;
    let n = sys.n;
    let w = rpm_to_rad(set.rpm);
    let mats = sys.at(set.rpm, Default::default());
    let spin_of = |s: usize| w * model.shafts[model.shaft_of_station(s)].spin_ratio;
    // initial state
    let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
    for ic in &set.initial {
        if ic.station == 0 || ic.station > model.n_stations() || ic.dof > 3 {
            return Err(crate::Error::InvalidArgument {
                name: "initial".into(),
                value: format!("{}:{}", ic.station, ic.dof),
                expected: format!("a station 1..{} and a coordinate x, y, ax or ay", model.n_stations()),
            });
        }
        let nd = model.node_of_station(ic.station);
        // physical (x, y, θx, θy) → internal (x, y, sx, sy): θx = −sy, θy = sx
        let (k, sign) = [(0, 1.0), (1, 1.0), (3, -1.0), (2, 1.0)][ic.dof];
        let row = &sys.reduction.map[4 * nd + k];
        let [(r, t)] = row[..] else {
            return Err(crate::Error::InvalidArgument {
                name: "initial".into(),
                value: format!("station {}", ic.station),
                expected: "a station whose coordinates are its own (not tied to another, not clamped)".into(),
            });
        };
        let target = if ic.velocity { &mut v } else { &mut q };
        target[r] = sign * ic.value / t;
    }
    let mut states: Vec<Vec<f64>> = nl.iter().map(|&i| vec![0.0; model.connections[i].law.internal_states()]).collect();
    // the nonlinear forces (into `r`) and tangents (into `kt`, `ct`) at (q, v), time t
    let nonlinear = |q: &[f64], v: &[f64], t: f64, states: &[Vec<f64>], next: &mut [Vec<f64>], r: &mut [f64], kt: &mut Mat<f64>, ct: &mut Mat<f64>| {
        for (k, &ci) in nl.iter().enumerate() {
            let c = &model.connections[ci];
            let spin = spin_of(c.i);
            let ctx = TimeContext { rpm: set.rpm, spin, angle: spin * t };
            let ft = c.law.force(&ctx, &sys.relative(q, c.i, c.j), &sys.relative(v, c.i, c.j), &states[k], &mut next[k]);
            sys.add_connection_force(r, c.i, c.j, &ft.force);
            sys.add_connection_block(kt, c.i, c.j, &ft.stiffness);
            sys.add_connection_block(ct, c.i, c.j, &ft.damping);
        }
    };
    let mul = |a: &Mat<f64>, x: &[f64]| -> Vec<f64> { (0..n).map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum()).collect() };
    // initial acceleration on the massive coordinates: M a = −(C v + K q + g)
    let massive: Vec<usize> = (0..n).filter(|&i| (0..n).any(|j| mats.m[(i, j)] != 0.0)).collect();
    let mut acc = vec![0.0; n];
    {
        let mut g = vec![0.0; n];
        let (mut kt, mut ct) = (Mat::zeros(n, n), Mat::zeros(n, n));
        let mut scratch = states.clone();
        nonlinear(&q, &v, 0.0, &states, &mut scratch, &mut g, &mut kt, &mut ct);
        let (cv, kq) = (mul(&mats.c, &v), mul(&mats.k, &q));
        let rhs = Mat::<f64>::from_fn(massive.len(), 1, |i, _| -(cv[massive[i]] + kq[massive[i]] + g[massive[i]]));
        let mm = Mat::<f64>::from_fn(massive.len(), massive.len(), |i, j| mats.m[(massive[i], massive[j])]);
        let a = mm.partial_piv_lu().solve(&rhs);
        for (i, &m) in massive.iter().enumerate() {
            acc[m] = a[(i, 0)];
        }
    }
    let h = set.dt;
    let (beta, gamma) = (0.25, 0.5);
    let steps = (set.duration / h).ceil() as usize;
    let stride = (steps / 20_000).max(1);
    let mut out = Simulation { speed_rpm: set.rpm, dt: h, steps, time: vec![0.0], interface_tilt: Vec::new(), limit_cycle: None, notes: Vec::new() };
    // traced: every interface (friction or linear) and every other friction connection
    let traced: Vec<usize> =
        (0..model.connections.len()).filter(|&i| model.connections[i].kind == crate::model::ConnectionKind::Interface || nl.contains(&i)).collect();
    let tilt = |q: &[f64]| -> Vec<[f64; 2]> {
        traced
            .iter()
            .map(|&ci| {
                let d = sys.relative(q, model.connections[ci].i, model.connections[ci].j);
                [d[2], d[3]]
            })
            .collect()
    };
    let mut traces: Vec<Vec<[f64; 2]>> = tilt(&q).into_iter().map(|x| vec![x]).collect();
    for step in 1..=steps {
        let t = step as f64 * h;
        // predictor: the unknown is q1; a1 and v1 follow from Newmark's rule
        let mut q1 = q.clone();
        let mut next = states.clone();
        let mut converged = false;
        for _ in 0..50 {
            let a1: Vec<f64> = (0..n).map(|i| (q1[i] - q[i] - h * v[i]) / (beta * h * h) - (1.0 - 2.0 * beta) / (2.0 * beta) * acc[i]).collect();
            let v1: Vec<f64> = (0..n).map(|i| v[i] + h * ((1.0 - gamma) * acc[i] + gamma * a1[i])).collect();
            let mut r = vec![0.0; n];
            let (mut kt, mut ct) = (Mat::zeros(n, n), Mat::zeros(n, n));
            nonlinear(&q1, &v1, t, &states, &mut next, &mut r, &mut kt, &mut ct);
            let (ma, cv, kq) = (mul(&mats.m, &a1), mul(&mats.c, &v1), mul(&mats.k, &q1));
            for i in 0..n {
                r[i] += ma[i] + cv[i] + kq[i];
            }
            let (c0, c1) = (1.0 / (beta * h * h), gamma / (beta * h));
            let jac = Mat::<f64>::from_fn(n, n, |i, j| mats.k[(i, j)] + kt[(i, j)] + c1 * (mats.c[(i, j)] + ct[(i, j)]) + c0 * mats.m[(i, j)]);
            let dq = jac.partial_piv_lu().solve(&Mat::<f64>::from_fn(n, 1, |i, _| -r[i]));
            let (mut change, mut size) = (0.0f64, 0.0f64);
            for i in 0..n {
                q1[i] += dq[(i, 0)];
                change = change.max(dq[(i, 0)].abs());
                size = size.max(q1[i].abs());
            }
            if !change.is_finite() {
                break;
            }
            if change <= 1e-10 * size.max(1e-300) || change == 0.0 {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(crate::Error::NoResult {
                analysis: "simulate",
                why: format!("Newton's method did not converge in the step to t = {t:.6} s; try a smaller dt"),
            });
        }
        let a1: Vec<f64> = (0..n).map(|i| (q1[i] - q[i] - h * v[i]) / (beta * h * h) - (1.0 - 2.0 * beta) / (2.0 * beta) * acc[i]).collect();
        let v1: Vec<f64> = (0..n).map(|i| v[i] + h * ((1.0 - gamma) * acc[i] + gamma * a1[i])).collect();
        // commit the slider states for this converged step
        let mut r = vec![0.0; n];
        let (mut kt, mut ct) = (Mat::zeros(n, n), Mat::zeros(n, n));
        nonlinear(&q1, &v1, t, &states, &mut next, &mut r, &mut kt, &mut ct);
        states = next;
        (q, v, acc) = (q1, v1, a1);
        if step % stride == 0 {
            out.time.push(t);
            for (tr, x) in traces.iter_mut().zip(tilt(&q)) {
                tr.push(x);
            }
        }
    }
    out.interface_tilt = traced.iter().map(|&ci| model.connections[ci].name.clone()).zip(traces).collect();
    let mut notes = Vec::new();
    out.limit_cycle = steady_whirl(&out, &mut notes);
    out.notes = notes;
    Ok(out)
}

/// The steady whirl of the module docs, from the last quarter of the samples.
fn steady_whirl(sim: &Simulation, notes: &mut Vec<String>) -> Option<SteadyWhirl> {
    let (_, first) = sim.interface_tilt.first()?;
    let n = first.len();
    let from = 3 * n / 4;
    let mut interfaces = Vec::new();
    for (name, tr) in &sim.interface_tilt {
        let amp: Vec<f64> = tr[from..].iter().map(|x| x[0].hypot(x[1])).collect();
        let (lo, hi) = amp.iter().fold((f64::INFINITY, 0.0f64), |a, &x| (a.0.min(x), a.1.max(x)));
        let start = tr.iter().take(n / 20 + 1).map(|x| x[0].hypot(x[1])).fold(0.0, f64::max);
        if hi <= 1e-3 * start {
            notes.push(format!("interface '{name}': the relative tilt decayed to {} rad", crate::io::num(hi)));
            return None;
        }
        if hi - lo > 0.02 * hi {
            notes.push(format!(
                "interface '{name}': the relative tilt varies from {} to {} rad over the last quarter: not (yet) a steady whirl",
                crate::io::num(lo),
                crate::io::num(hi)
            ));
            return None;
        }
        interfaces.push(InterfaceAmplitude { id: name.clone(), tilt_amplitude: 0.5 * (lo + hi) });
    }
    // frequency from the zero crossings of θx over the window
    let tr = &sim.interface_tilt[0].1;
    let crossings: Vec<f64> = (from + 1..n)
        .filter(|&k| (tr[k - 1][0] < 0.0) != (tr[k][0] < 0.0))
        .map(|k| {
            let (a, b) = (tr[k - 1][0], tr[k][0]);
            sim.time[k - 1] + (sim.time[k] - sim.time[k - 1]) * a / (a - b)
        })
        .collect();
    if crossings.len() < 3 {
        notes.push("too few cycles in the last quarter to measure a frequency; simulate longer".into());
        return None;
    }
    let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    Some(SteadyWhirl { frequency_hz: 1.0 / period, interfaces })
}
