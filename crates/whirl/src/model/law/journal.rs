//! A plain journal bearing computed from its geometry (theory manual §3.4): the film's
//! static equilibrium under the bearing's load, and its eight stiffness and damping
//! coefficients there, at every speed an analysis asks for.
//!
//! The film between a journal of radius R and its bore, length L, radial clearance c and
//! viscosity μ has, with the journal centre at `(x, y)` moving at `(ẋ, ẏ)` and turning at ω
//! (x towards y), the thickness `h(α) = c − x cos α − y sin α` at the angle α from x. Two films:
//!
//! - **short** (Ocvirk; Friswell et al. 2010, §5.5.2): for L/D ≪ 1 the Reynolds equation keeps
//!   its axial term only, `∂/∂z (h³/(12μ) ∂p/∂z) = (ω/2) ∂h/∂α + ∂h/∂t`, with `p = 0` at
//!   `z = ±L/2`, so that the pressure integrated over the length is `P(α) = −(μ L³ / h³) G(α)`,
//!   `G = (ω/2) ∂h/∂α + ∂h/∂t`. The film carries pressure only where P > 0 (the π-film: where
//!   `G < 0`, exactly half of the circle, since G is a sinusoid in α), and the force on the
//!   journal is `F = −R ∫ P (cos α, sin α) dα` over it, integrated by composite Gauss–Legendre
//!   quadrature; K and C by central differences of F.
//! - **finite** ([`super::reynolds`]): the whole Reynolds equation on a grid with the Reynolds
//!   cavitation condition, the film fed at its line of maximum thickness; K and C by central
//!   differences of the film's force. Its dimensionless film depends on ε and L/D only, so it is
//!   tabulated over ε once for each L/D ([`super::film_table`], each node on the grid its
//!   convergence rule chose) and every speed of every bearing of that ratio interpolates it.
//!
//! The film's force depends only on ε in the frame of the line of centres: the journal is put at
//! `(εc, 0)`, ε is found where the force's size equals the load (the short film: secant steps on
//! `ln |F|` against `t = ln(ε/(1−ε))`, kept inside a bracket; the finite film: the cubic through
//! the table's nodes solved for t), and the frame is then turned so that the force opposes the
//! load; K and C turn with it (`R K Rᵀ`). At rest, or where the load would
//! need ε beyond [`MAX_ECCENTRICITY`], there is no equilibrium: the law says so
//! ([`super::ConnectionLaw::check`]) and the analysis names the bearing and the speed.

use std::sync::{Arc, Mutex};

use super::film_table::{self, FilmTable, TABLE_STEP, eps_of, lagrange, logit};
use super::reynolds::{FilmPoint, Grid};
use super::{Coefficients, ConnectionLaw, LinearContext};

/// Which film the bearing solves (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilmModel {
    /// the short-bearing (Ocvirk) film with the π-film cavitation rule
    Short,
    /// the finite-length Reynolds equation with the Reynolds cavitation condition
    Finite,
}

/// A plain journal bearing from its geometry, oil and load (module docs), SI.
#[derive(Debug)]
pub struct JournalBearing {
    /// journal diameter D, m
    pub diameter: f64,
    /// axial length L, m
    pub length: f64,
    /// radial clearance c, m
    pub clearance: f64,
    /// dynamic viscosity μ, Pa·s
    pub viscosity: f64,
    /// the static load the bearing carries, N
    pub load: f64,
    /// the direction of that load on the journal, from x towards y, rad (−π/2: downward, −y)
    pub load_angle: f64,
    /// the film solved
    pub model: FilmModel,
    /// the last few states by journal speed
    cache: Mutex<Cache>,
    /// the finite film's table for this bearing's L/D (shared with every bearing of that ratio)
    table: Option<Arc<FilmTable>>,
}

#[derive(Debug, Default)]
struct Cache {
    states: Vec<(f64, JournalState)>,
}

/// The bearing at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JournalState {
    /// journal speed, rad/s (negative: turning from y towards x)
    pub omega: f64,
    /// eccentricity ratio ε = e/c
    pub eccentricity: f64,
    /// attitude angle: from the load direction to the line of centres, in the direction of
    /// rotation, rad
    pub attitude: f64,
    /// the journal centre's static position, m
    pub position: [f64; 2],
    /// Sommerfeld number `S = μ N L D / W (R/c)²`, N in rev/s
    pub sommerfeld: f64,
    /// minimum film thickness `c (1 − ε)`, m
    pub min_film: f64,
    /// the largest film pressure, Pa
    pub peak_pressure: f64,
    /// stiffness `K = −∂F/∂(x, y)`, N/m (rows: force x, y)
    pub k: [[f64; 2]; 2],
    /// damping `C = −∂F/∂(ẋ, ẏ)`, N·s/m
    pub c: [[f64; 2]; 2],
    /// the finite film's grid, and the largest relative change of the position, K and C from
    /// the grid half as fine (`None` for the short film)
    pub grid: Option<(Grid, f64)>,
}

/// The largest eccentricity ratio the film is solved at: beyond it the film is thinner than
/// any surface finish keeps apart and the theory is meaningless.
pub const MAX_ECCENTRICITY: f64 = 0.98;

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton's method on P_n), n points.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    (p0, p1) = (p1, p2);
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Panels of the half circle, and points per panel.
const PANELS: usize = 16;
const POINTS: usize = 24;

/// The Gauss–Legendre rule of [`POINTS`] points, computed once.
fn rule() -> &'static [(f64, f64)] {
    static RULE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(POINTS))
}

impl JournalBearing {
    /// A bearing of the given geometry, oil and load (SI; `load_angle` in rad) and film.
    pub fn new(model: FilmModel, diameter: f64, length: f64, clearance: f64, viscosity: f64, load: f64, load_angle: f64) -> JournalBearing {
        let table = (model == FilmModel::Finite).then(|| film_table::table(length / diameter));
        JournalBearing { diameter, length, clearance, viscosity, load, load_angle, model, cache: Mutex::new(Cache::default()), table }
    }

    /// The film pressure integrated over the length, `P(α) = −(μL³/h³) G(α)` where it is
    /// positive (module docs), at the angle with sine and cosine `(s, co)`, for the journal at
    /// `q` with `(a, b)` the coefficients of `G = a sin α + b cos α`.
    fn line_pressure(&self, q: [f64; 2], (a, b): (f64, f64), (s, co): (f64, f64)) -> f64 {
        let (c, mu, l) = (self.clearance, self.viscosity, self.length);
        let h = c - q[0] * co - q[1] * s;
        (-(mu * l * l * l / (h * h * h)) * (a * s + b * co)).max(0.0)
    }

    /// `(a, b)` of `G(α) = (ω/2) ∂h/∂α + ∂h/∂t = a sin α + b cos α` at `q` moving at `v`.
    fn squeeze_wedge(q: [f64; 2], v: [f64; 2], omega: f64) -> (f64, f64) {
        (0.5 * omega * q[0] - v[1], -0.5 * omega * q[1] - v[0])
    }

    /// The short film's force on the journal at `q = (x, y)` moving at `v = (ẋ, ẏ)`, turning
    /// at ω.
    pub fn short_film_force(&self, q: [f64; 2], v: [f64; 2], omega: f64) -> [f64; 2] {
        let r = self.diameter / 2.0;
        // G(α) = a sin α + b cos α = g sin(α + ψ): negative on (π − ψ, 2π − ψ)
        let (a, b) = Self::squeeze_wedge(q, v, omega);
        let start = std::f64::consts::PI - b.atan2(a);
        let width = std::f64::consts::PI / PANELS as f64;
        let mut f = [0.0; 2];
        for p in 0..PANELS {
            let mid = start + (p as f64 + 0.5) * width;
            for &(t, w) in rule() {
                let (s, co) = (mid + 0.5 * width * t).sin_cos();
                let ww = 0.5 * width * w * r * self.line_pressure(q, (a, b), (s, co));
                f[0] -= ww * co;
                f[1] -= ww * s;
            }
        }
        f
    }

    /// The short film with the journal at `(eps c, 0)`: force, K and C by central differences,
    /// and the largest pressure, at mid-length `p(α, 0) = (3/2) P(α) / L`.
    fn short_film(&self, eps: f64, omega: f64) -> FilmPoint {
        let c = self.clearance;
        let q = [eps * c, 0.0];
        let mut k = [[0.0; 2]; 2];
        let mut cc = [[0.0; 2]; 2];
        let dq = 1e-6 * c;
        let dv = 1e-6 * c * omega.abs();
        for j in 0..2 {
            let (mut qp, mut qm) = (q, q);
            qp[j] += dq;
            qm[j] -= dq;
            let (fp, fm) = (self.short_film_force(qp, [0.0; 2], omega), self.short_film_force(qm, [0.0; 2], omega));
            let (mut vp, mut vm) = ([0.0; 2], [0.0; 2]);
            vp[j] = dv;
            vm[j] = -dv;
            let (gp, gm) = (self.short_film_force(q, vp, omega), self.short_film_force(q, vm, omega));
            for i in 0..2 {
                k[i][j] = -(fp[i] - fm[i]) / (2.0 * dq);
                cc[i][j] = -(gp[i] - gm[i]) / (2.0 * dv);
            }
        }
        let ab = Self::squeeze_wedge(q, [0.0; 2], omega);
        let peak_pressure =
            (0..1440).map(|i| 1.5 * self.line_pressure(q, ab, (i as f64 * std::f64::consts::PI / 720.0).sin_cos()) / self.length).fold(0.0, f64::max);
        FilmPoint { force: self.short_film_force(q, [0.0; 2], omega), k, c: cc, peak_pressure }
    }

    /// The bearing at journal speed ω (rad/s): equilibrium, then coefficients (module docs).
    pub fn state(&self, omega: f64) -> Result<JournalState, String> {
        if let Ok(cache) = self.cache.lock()
            && let Some((_, s)) = cache.states.iter().find(|(w, _)| *w == omega)
        {
            return Ok(*s);
        }
        let s = self.solve(omega)?;
        if let Ok(mut cache) = self.cache.lock() {
            if cache.states.len() >= 64 {
                cache.states.remove(0);
            }
            cache.states.push((omega, s));
        }
        Ok(s)
    }

    fn solve(&self, omega: f64) -> Result<JournalState, String> {
        if !(omega.abs() > 0.0 && omega.is_finite()) {
            return Err("a plain journal bearing carries no load at rest (no film pressure without journal rotation)".into());
        }
        let start = self.closed_form_eccentricity(omega);
        let (eps, point, grid) = match self.model {
            FilmModel::Short => {
                let (eps, point) = self.equilibrium(omega, start)?;
                (eps, point, None)
            }
            FilmModel::Finite => {
                let (eps, point, grid) = self.tabulated_film(omega, start)?;
                (eps, point, Some(grid))
            }
        };
        Ok(self.in_bearing_frame(omega, eps, &point, grid))
    }

    /// The finite film's equilibrium at journal speed ω from its table (module docs): the node
    /// interval whose load capacity brackets the load, the cubic through the four nodes around it
    /// solved for t, every quantity interpolated there and scaled to the speed.
    fn tabulated_film(&self, omega: f64, start: f64) -> Result<(f64, FilmPoint, (Grid, f64)), String> {
        let Some(table) = &self.table else { unreachable!("a finite bearing has its table") };
        let (r, c, w) = (self.diameter / 2.0, self.clearance, omega.abs());
        // the reference film's scales (film_table module docs): force and stiffness per unit
        // speed, damping, pressure
        let force_scale = self.viscosity * w * r * r * r * self.length / (c * c) / (0.125 * self.length / self.diameter);
        let stiffness_scale = force_scale / c;
        let damping_scale = stiffness_scale / w;
        let pressure_scale = self.viscosity * w * r * r / (c * c) / 0.25;
        let target = (self.load / force_scale).ln();
        let capacity = |n: i32| -> Result<f64, String> {
            let f = table.node(n)?.point.force;
            Ok(f[0].hypot(f[1]).ln())
        };
        let (lowest, highest) = ((logit(1e-4) / TABLE_STEP).floor() as i32, (logit(MAX_ECCENTRICITY) / TABLE_STEP).ceil() as i32);
        let mut n = ((logit(start.clamp(1e-4, MAX_ECCENTRICITY)) / TABLE_STEP).floor() as i32).clamp(lowest, highest - 1);
        // walk to the interval [n, n + 1] whose capacities bracket the load
        loop {
            if capacity(n)? > target {
                if n == lowest {
                    return Err("the load is below the film's capacity at ε = 1e-4: the bearing is almost unloaded (raise the load or lower the speed)".into());
                }
                n -= 1;
            } else if capacity(n + 1)? < target {
                if n + 1 == highest {
                    return Err(format!(
                        "no film equilibrium below eccentricity ratio {MAX_ECCENTRICITY} at {:.1} rpm (the film cannot carry the load {} N; raise the speed, the viscosity or the length, or lower the clearance)",
                        omega * 30.0 / std::f64::consts::PI,
                        self.load
                    ));
                }
                n += 1;
            } else {
                break;
            }
        }
        let first = (n - 1).clamp(lowest, highest - 3);
        let nodes: Vec<_> = (first..first + 4).map(|m| table.node(m)).collect::<Result<_, _>>()?;
        let ts: Vec<f64> = (first..first + 4).map(|m| m as f64 * TABLE_STEP).collect();
        let at = |t: f64, f: &dyn Fn(&FilmPoint) -> f64| lagrange(&ts, &nodes.iter().map(|n| f(&n.point)).collect::<Vec<_>>(), t);
        let size = |p: &FilmPoint| p.force[0].hypot(p.force[1]).ln();
        // the cubic's root in the interval, by bisection (it is monotone there)
        let (mut lo, mut hi) = (n as f64 * TABLE_STEP, (n + 1) as f64 * TABLE_STEP);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if at(mid, &size) < target { lo = mid } else { hi = mid }
        }
        let t = 0.5 * (lo + hi);
        let angle = at(t, &|p: &FilmPoint| p.force[1].atan2(p.force[0]));
        let entry = |m: fn(&FilmPoint) -> &[[f64; 2]; 2], i: usize, j: usize| at(t, &|p: &FilmPoint| m(p)[i][j]);
        // the table turns x towards y; the other way is its mirror image in x (y → −y)
        let mirror = if omega > 0.0 { 1.0 } else { -1.0 };
        let peak_pressure = pressure_scale * at(t, &|p: &FilmPoint| p.peak_pressure);
        let mut point = FilmPoint { force: [self.load * angle.cos(), mirror * self.load * angle.sin()], k: [[0.0; 2]; 2], c: [[0.0; 2]; 2], peak_pressure };
        for i in 0..2 {
            for j in 0..2 {
                let sign = if i == j { 1.0 } else { mirror };
                point.k[i][j] = sign * stiffness_scale * entry(|p| &p.k, i, j);
                point.c[i][j] = sign * damping_scale * entry(|p| &p.c, i, j);
            }
        }
        let nearest = &nodes[((t / TABLE_STEP).round() as i32 - first).clamp(0, 3) as usize];
        let change = nodes.iter().map(|n| n.change).fold(0.0, f64::max);
        Ok((eps_of(t), point, (nearest.grid, change)))
    }

    /// The eccentricity ratio where the film's force equals the load (module docs), from `start`,
    /// and the film there.
    fn equilibrium(&self, omega: f64, start: f64) -> Result<(f64, FilmPoint), String> {
        let no_equilibrium = || {
            format!(
                "no film equilibrium below eccentricity ratio {MAX_ECCENTRICITY} at {:.1} rpm (the film cannot carry the load {} N; raise the speed, the viscosity or the length, or lower the clearance)",
                omega * 30.0 / std::f64::consts::PI,
                self.load
            )
        };
        // g(t) = ln|F| − ln W against t = ln(ε/(1−ε)), increasing: secant steps kept inside the
        // bracket found so far, bisection where they leave it
        let (first, last) = (logit(1e-9), logit(MAX_ECCENTRICITY));
        let (mut lo, mut hi): (Option<f64>, Option<f64>) = (None, None);
        let mut t = logit(start.clamp(1e-6, MAX_ECCENTRICITY));
        let mut previous: Option<(f64, f64)> = None;
        let mut converged = false;
        for _ in 0..100 {
            let f = self.short_film_force([eps_of(t) * self.clearance, 0.0], [0.0; 2], omega);
            let g = (f[0].hypot(f[1]) / self.load).ln();
            if g.abs() < 1e-11 {
                converged = true;
                break;
            }
            if g < 0.0 {
                lo = Some(lo.map_or(t, |l: f64| l.max(t)))
            } else {
                hi = Some(hi.map_or(t, |h: f64| h.min(t)))
            }
            if g < 0.0 && t >= last {
                return Err(no_equilibrium());
            }
            // |F| grows about as ε/(1−ε)² : a slope of about 1.5 in t before a secant exists
            let slope = match previous {
                Some((tp, gp)) if tp != t && gp != g => (g - gp) / (t - tp),
                _ => 1.5,
            };
            previous = Some((t, g));
            let mut next = t - g / slope;
            let (l, h) = (lo.unwrap_or(first), hi.unwrap_or(last));
            if !(next > l && next < h) || slope <= 0.0 {
                next = match (lo, hi) {
                    (Some(l), Some(h)) => 0.5 * (l + h),
                    (None, _) => 0.5 * (t + first).max(t - 2.0),
                    (_, None) => last.min(t + 2.0),
                };
            }
            if let (Some(l), Some(h)) = (lo, hi)
                && h - l < 1e-13
            {
                converged = true;
                break;
            }
            t = next;
        }
        if !converged {
            return Err(no_equilibrium());
        }
        let eps = eps_of(t);
        Ok((eps, self.short_film(eps, omega)))
    }

    /// The state in the bearing's frame: the film at `(eps c, 0)` turned so that its force
    /// opposes the load.
    fn in_bearing_frame(&self, omega: f64, eps: f64, p: &FilmPoint, grid: Option<(Grid, f64)>) -> JournalState {
        let c = self.clearance;
        // the film's force must point against the load: at load_angle + π
        let beta = self.load_angle + std::f64::consts::PI - p.force[1].atan2(p.force[0]);
        let (s, co) = beta.sin_cos();
        let q = [eps * c * co, eps * c * s];
        let (ux, uy) = (self.load_angle.cos(), self.load_angle.sin());
        // attitude: from the load direction to the journal's displacement, in the rotation sense
        let attitude = (ux * q[1] - uy * q[0]).atan2(ux * q[0] + uy * q[1]) * omega.signum();
        let (r, n) = (self.diameter / 2.0, omega.abs() / std::f64::consts::TAU);
        let sommerfeld = self.viscosity * n * self.length * self.diameter / self.load * (r / c) * (r / c);
        JournalState {
            omega,
            eccentricity: eps,
            attitude,
            position: q,
            sommerfeld,
            min_film: c * (1.0 - eps),
            peak_pressure: p.peak_pressure,
            k: turned(&p.k, beta),
            c: turned(&p.c, beta),
            grid,
        }
    }

    /// The short bearing's closed-form eccentricity (Friswell et al. 2010, §5.5.2:
    /// `W = μ|ω|RL³/(4c²) ε √(16ε² + π²(1−ε²)) / (1−ε²)²`), by bisection: the start of the
    /// equilibrium search for either film.
    fn closed_form_eccentricity(&self, omega: f64) -> f64 {
        let (r, c, l) = (self.diameter / 2.0, self.clearance, self.length);
        let scale = self.viscosity * omega.abs() * r * l * l * l / (4.0 * c * c);
        let w = |e: f64| scale * e * (16.0 * e * e + std::f64::consts::PI.powi(2) * (1.0 - e * e)).sqrt() / (1.0 - e * e).powi(2);
        let (mut lo, mut hi) = (0.0, MAX_ECCENTRICITY);
        if w(hi) < self.load {
            return 0.5;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if w(mid) < self.load { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    }
}

/// `R M Rᵀ`, R the turn by `angle` (a 2 × 2 tensor of the film in a turned frame).
fn turned(m: &[[f64; 2]; 2], angle: f64) -> [[f64; 2]; 2] {
    let (s, co) = angle.sin_cos();
    let rot = [[co, -s], [s, co]];
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            out[i][j] = (0..2).map(|a| (0..2).map(|b| rot[i][a] * m[a][b] * rot[j][b]).sum::<f64>()).sum();
        }
    }
    out
}

impl ConnectionLaw for JournalBearing {
    fn name(&self) -> &'static str {
        match self.model {
            FilmModel::Short => "short journal bearing",
            FilmModel::Finite => "finite journal bearing",
        }
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let mut co = Coefficients::default();
        if ctx.spin == 0.0 {
            // at rest the film holds nothing and every analysis is refused (`check`); what is
            // asked of the law at rest is whether it holds its journal at all (the model's
            // rigid-body check, the critical map's stiffness scale), which it does once turning:
            // the film's stiffness scale W/c in x and y
            co.k[0][0] = self.load / self.clearance;
            co.k[1][1] = self.load / self.clearance;
            return co;
        }
        // a speed without equilibrium is refused before any analysis (`check`)
        if let Ok(s) = self.state(ctx.spin) {
            for i in 0..2 {
                for j in 0..2 {
                    co.k[i][j] = s.k[i][j];
                    co.c[i][j] = if ctx.undamped { 0.0 } else { s.c[i][j] };
                }
            }
        }
        co
    }

    fn check(&self, spin: f64) -> Result<(), String> {
        self.state(spin).map(|_| ())
    }

    fn computed_from(&self) -> Option<super::Geometry> {
        Some(super::Geometry::JournalBearing)
    }

    fn film_state(&self, spin: f64) -> Option<Result<JournalState, String>> {
        Some(self.state(spin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn bearing(load: f64) -> JournalBearing {
        JournalBearing::new(FilmModel::Short, 0.1, 0.03, 1e-4, 0.1, load, -PI / 2.0)
    }

    /// The static film force against the short-bearing closed form (Friswell et al. 2010,
    /// §5.5.2): `F_r = μωRL³ε²/(c²(1−ε²)²)` along the line of centres, `F_t =
    /// πμωRL³ε/(4c²(1−ε²)^{3/2})` across it.
    #[test]
    fn static_force_is_the_closed_form() {
        let b = bearing(525.0);
        let omega = 1500.0 * PI / 30.0;
        for eps in [0.1, 0.4, 0.7, 0.9] {
            let e = eps * b.clearance;
            let f = b.short_film_force([0.0, -e], [0.0, 0.0], omega);
            let k = b.viscosity * omega * 0.05 * 0.03f64.powi(3) / (b.clearance * b.clearance);
            let fr = k * eps * eps / (1.0 - eps * eps).powi(2);
            let ft = k * PI * eps / (4.0 * (1.0 - eps * eps).powf(1.5));
            // journal below the centre: the radial force pushes it up (+y), the tangential one
            // along the rotation at the journal's position (+x for a journal turning x → y at
            // −y): the cross-coupling that drives forward whirl
            assert!((f[1] - fr).abs() < 1e-10 * fr, "ε = {eps}: {} against {fr}", f[1]);
            assert!((f[0] - ft).abs() < 1e-10 * ft, "ε = {eps}: {} against {ft}", f[0]);
        }
    }

    /// Equilibrium and coefficients against the closed forms (Friswell et al. 2010, §5.5.2,
    /// `v` against the load and `u` across it), and the eccentricity
    /// at the published short-bearing example (L = 30 mm, D = 100 mm, c = 0.1 mm, μ = 0.1 Pa·s,
    /// 525 N at 1500 rpm: ε = 0.266298, Sommerfeld 3.571429).
    #[test]
    fn coefficients_are_the_closed_form() {
        let b = bearing(525.0);
        let omega = 1500.0 * PI / 30.0;
        let s = b.state(omega).unwrap();
        assert!((s.eccentricity - 0.266298).abs() < 1e-6, "{}", s.eccentricity);
        assert!((s.sommerfeld - 3.571429).abs() < 1e-6, "{}", s.sommerfeld);
        let e = s.eccentricity;
        let e2 = e * e;
        let h0 = 1.0 / (PI * PI * (1.0 - e2) + 16.0 * e2).powf(1.5);
        let sq = (1.0 - e2).sqrt();
        let a_uu = h0 * 4.0 * (PI * PI * (2.0 - e2) + 16.0 * e2);
        let a_uv = h0 * PI * (PI * PI * (1.0 - e2).powi(2) - 16.0 * e2 * e2) / (e * sq);
        let a_vu = -h0 * PI * (PI * PI * (1.0 - e2) * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2)) / (e * sq);
        let a_vv = h0 * 4.0 * (PI * PI * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2) / (1.0 - e2));
        let b_uu = h0 * 2.0 * PI * sq * (PI * PI * (1.0 + 2.0 * e2) - 16.0 * e2) / e;
        let b_uv = -h0 * 8.0 * (PI * PI * (1.0 + 2.0 * e2) - 16.0 * e2);
        let b_vv = h0 * 2.0 * PI * (PI * PI * (1.0 - e2).powi(2) + 48.0 * e2) / (e * sq);
        let (kf, cf) = (b.load / b.clearance, b.load / (b.clearance * omega));
        // frame-free checks: trace and determinant
        let tr = s.k[0][0] + s.k[1][1];
        let det = s.k[0][0] * s.k[1][1] - s.k[0][1] * s.k[1][0];
        assert!((tr - kf * (a_uu + a_vv)).abs() < 1e-6 * tr.abs(), "trace K {tr} against {}", kf * (a_uu + a_vv));
        assert!((det - kf * kf * (a_uu * a_vv - a_uv * a_vu)).abs() < 1e-6 * det.abs());
        let trc = s.c[0][0] + s.c[1][1];
        let detc = s.c[0][0] * s.c[1][1] - s.c[0][1] * s.c[1][0];
        assert!((trc - cf * (b_uu + b_vv)).abs() < 1e-6 * trc);
        assert!((detc - cf * cf * (b_uu * b_vv - b_uv * b_uv)).abs() < 1e-6 * detc);
        // entry by entry in the closed form's frame: v against the load (up, for a load in −y)
        // and u a quarter turn behind v in the direction of rotation (x)
        let v = [-b.load_angle.cos(), -b.load_angle.sin()];
        let u = [v[1], -v[0]];
        let proj = |m: &[[f64; 2]; 2], a: [f64; 2], bb: [f64; 2]| (0..2).map(|i| (0..2).map(|j| a[i] * m[i][j] * bb[j]).sum::<f64>()).sum::<f64>();
        let (kn, cn) = (kf * a_uu.abs().max(a_vv.abs()), cf * b_uu.abs().max(b_vv.abs()));
        for (got, want, scale) in [
            (proj(&s.k, u, u), kf * a_uu, kn),
            (proj(&s.k, u, v), kf * a_uv, kn),
            (proj(&s.k, v, u), kf * a_vu, kn),
            (proj(&s.k, v, v), kf * a_vv, kn),
            (proj(&s.c, u, u), cf * b_uu, cn),
            (proj(&s.c, u, v), cf * b_uv, cn),
            (proj(&s.c, v, u), cf * b_uv, cn),
            (proj(&s.c, v, v), cf * b_vv, cn),
        ] {
            assert!((got - want).abs() < 1e-6 * scale, "{got} against {want}");
        }
    }

    #[test]
    fn no_equilibrium_at_rest_or_beyond_the_film() {
        let b = bearing(525.0);
        assert!(b.state(0.0).unwrap_err().contains("at rest"));
        let heavy = bearing(5e6);
        assert!(heavy.state(10.0).unwrap_err().contains("no film equilibrium"));
    }
}

#[cfg(test)]
mod table_tests {
    use super::*;
    use crate::model::law::reynolds::{self, Film};

    /// Between the table's nodes the interpolated film equals the film solved at the
    /// interpolated eccentricity on the same grid: the force's size equals the load and K and C
    /// agree, to far below the grid's own tolerances.
    #[test]
    fn interpolation_between_nodes_is_the_film() {
        let b = JournalBearing::new(FilmModel::Finite, 0.1, 0.05, 1e-4, 0.02, 1000.0, -std::f64::consts::FRAC_PI_2);
        for rpm in [700.0, 2345.0, 9000.0] {
            let omega = rpm * std::f64::consts::PI / 30.0;
            let s = b.state(omega).unwrap();
            let (grid, _) = s.grid.unwrap();
            let film = Film { radius: 0.05, length: 0.05, clearance: 1e-4, viscosity: 0.02 };
            let p = reynolds::solve(&film, grid, s.eccentricity, omega).unwrap();
            let size = p.force[0].hypot(p.force[1]);
            let norm = |m: &[[f64; 2]; 2]| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
            // the state is turned to the load frame: compare frame-free, trace and determinant
            let tr = |m: &[[f64; 2]; 2]| m[0][0] + m[1][1];
            let det = |m: &[[f64; 2]; 2]| m[0][0] * m[1][1] - m[0][1] * m[1][0];
            eprintln!(
                "{rpm} rpm: ε {:.5}, |F| / W − 1 = {:.2e}, K trace {:.2e}, C trace {:.2e}",
                s.eccentricity,
                size / 1000.0 - 1.0,
                tr(&s.k) / tr(&p.k) - 1.0,
                tr(&s.c) / tr(&p.c) - 1.0
            );
            assert!((size / 1000.0 - 1.0).abs() < 2e-4, "{rpm} rpm: |F| {size} against the load");
            assert!((tr(&s.k) - tr(&p.k)).abs() < 2e-3 * norm(&p.k), "{rpm} rpm: K {:?} against {:?}", s.k, p.k);
            assert!((det(&s.k) - det(&p.k)).abs() < 4e-3 * norm(&p.k).powi(2), "{rpm} rpm: K {:?} against {:?}", s.k, p.k);
            assert!((tr(&s.c) - tr(&p.c)).abs() < 2e-3 * norm(&p.c), "{rpm} rpm: C {:?} against {:?}", s.c, p.c);
        }
    }
}
