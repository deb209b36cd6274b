//! A plain journal bearing computed from its geometry: the short-bearing (Ocvirk) film with
//! the π-film (Gümbel) cavitation rule (theory manual §3.4; Friswell et al. 2010, §5.5.2).
//!
//! The film between a journal of radius R and its bore, length L, radial clearance c and
//! viscosity μ has, with the journal centre at `(x, y)` moving at `(ẋ, ẏ)` and turning at ω
//! (x towards y), the thickness `h(α) = c − x cos α − y sin α` at the angle α from x. Short
//! bearing (L/D ≪ 1): the Reynolds equation keeps its axial term only,
//! `∂/∂z (h³/(12μ) ∂p/∂z) = (ω/2) ∂h/∂α + ∂h/∂t`, with `p = 0` at `z = ±L/2`, so that the pressure
//! integrated over the length is `P(α) = −(μ L³ / h³) G(α)`, `G = (ω/2) ∂h/∂α + ∂h/∂t`. The
//! film carries pressure only where P > 0 (the π-film: where `G < 0`, exactly half of the
//! circle, since G is a sinusoid in α), and the force on the journal is
//! `F = −R ∫ P (cos α, sin α) dα` over it, integrated by composite Gauss–Legendre quadrature.
//!
//! At a speed the journal sits where the film carries the static load (Newton's method on F);
//! the stiffness and damping are `K = −∂F/∂(x, y)`, `C = −∂F/∂(ẋ, ẏ)` there, by central
//! differences. At rest, or where the load would need ε → 1, there is no equilibrium: the law
//! says so ([`super::ConnectionLaw::check`]) and the analysis names the bearing and the speed.

use std::sync::Mutex;

use super::{Coefficients, ConnectionLaw, LinearContext};

/// A plain journal bearing of the short-bearing theory (module docs), SI.
#[derive(Debug)]
pub struct ShortJournal {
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
    /// the last few states by journal speed
    cache: Mutex<Vec<(f64, JournalState)>>,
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
    /// the largest film pressure (at mid-length), Pa
    pub peak_pressure: f64,
    /// stiffness `K = −∂F/∂(x, y)`, N/m (rows: force x, y)
    pub k: [[f64; 2]; 2],
    /// damping `C = −∂F/∂(ẋ, ẏ)`, N·s/m
    pub c: [[f64; 2]; 2],
}

/// The largest eccentricity ratio the film is solved at: beyond it the film is thinner than
/// any surface finish keeps apart and the short-bearing theory is meaningless.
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

impl ShortJournal {
    /// A bearing of the given geometry, oil and load (SI; `load_angle` in rad).
    pub fn new(diameter: f64, length: f64, clearance: f64, viscosity: f64, load: f64, load_angle: f64) -> ShortJournal {
        ShortJournal { diameter, length, clearance, viscosity, load, load_angle, cache: Mutex::new(Vec::new()) }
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

    /// The film force on the journal at `q = (x, y)` moving at `v = (ẋ, ẏ)`, turning at ω.
    pub fn film_force(&self, q: [f64; 2], v: [f64; 2], omega: f64) -> [f64; 2] {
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

    /// The bearing at journal speed ω (rad/s): equilibrium, then coefficients (module docs).
    pub fn state(&self, omega: f64) -> Result<JournalState, String> {
        if let Ok(cache) = self.cache.lock()
            && let Some((_, s)) = cache.iter().find(|(w, _)| *w == omega)
        {
            return Ok(*s);
        }
        let s = self.solve(omega)?;
        if let Ok(mut cache) = self.cache.lock() {
            if cache.len() >= 64 {
                cache.remove(0);
            }
            cache.push((omega, s));
        }
        Ok(s)
    }

    fn solve(&self, omega: f64) -> Result<JournalState, String> {
        let c = self.clearance;
        if !(omega.abs() > 0.0 && omega.is_finite()) {
            return Err("a plain journal bearing carries no load at rest (no film pressure without journal rotation)".into());
        }
        let (ca, sa) = self.load_angle.sin_cos();
        let (ux, uy) = (sa, ca);
        // the film must push back the load: F(q) = −W u
        let target = [-self.load * ux, -self.load * uy];
        let resid = |q: [f64; 2]| {
            let f = self.film_force(q, [0.0, 0.0], omega);
            [f[0] - target[0], f[1] - target[1]]
        };
        // start from the short bearing's closed-form equilibrium (Friswell et al. 2010, §5.5.2:
        // W = μ|ω|RL³/(4c²) ε √(16ε² + π²(1−ε²)) / (1−ε²)², tan φ = π√(1−ε²)/(4ε)), then
        // Newton's method on the integrated film with a finite-difference Jacobian, each step cut
        // back to stay inside the clearance
        let mut q = self.closed_form_start(omega, [ux, uy]);
        let mut converged = false;
        for _ in 0..100 {
            let r0 = resid(q);
            if (r0[0].hypot(r0[1])) <= 1e-12 * self.load {
                converged = true;
                break;
            }
            let d = 1e-7 * c;
            let mut jac = [[0.0; 2]; 2];
            for j in 0..2 {
                let (mut qp, mut qm) = (q, q);
                qp[j] += d;
                qm[j] -= d;
                let (rp, rm) = (resid(qp), resid(qm));
                for i in 0..2 {
                    jac[i][j] = (rp[i] - rm[i]) / (2.0 * d);
                }
            }
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if !(det.abs() > 0.0 && det.is_finite()) {
                break;
            }
            let dq = [(jac[1][1] * r0[0] - jac[0][1] * r0[1]) / det, (-jac[1][0] * r0[0] + jac[0][0] * r0[1]) / det];
            let mut step = 1.0;
            loop {
                let next = [q[0] - step * dq[0], q[1] - step * dq[1]];
                if next[0].hypot(next[1]) < 0.999 * c || step < 1e-6 {
                    q = next;
                    break;
                }
                step *= 0.5;
            }
        }
        let eps = q[0].hypot(q[1]) / c;
        if !converged || eps > MAX_ECCENTRICITY {
            return Err(format!(
                "no film equilibrium below eccentricity ratio {MAX_ECCENTRICITY} at {:.1} rpm (the film cannot carry the load {} N; raise the speed, the viscosity or the length, or lower the clearance)",
                omega * 30.0 / std::f64::consts::PI,
                self.load
            ));
        }
        // coefficients by central differences of the film force
        let mut k = [[0.0; 2]; 2];
        let mut cc = [[0.0; 2]; 2];
        let dq = 1e-6 * c;
        let dv = 1e-6 * c * omega;
        for j in 0..2 {
            let (mut qp, mut qm) = (q, q);
            qp[j] += dq;
            qm[j] -= dq;
            let (fp, fm) = (self.film_force(qp, [0.0; 2], omega), self.film_force(qm, [0.0; 2], omega));
            let (mut vp, mut vm) = ([0.0; 2], [0.0; 2]);
            vp[j] = dv;
            vm[j] = -dv;
            let (gp, gm) = (self.film_force(q, vp, omega), self.film_force(q, vm, omega));
            for i in 0..2 {
                k[i][j] = -(fp[i] - fm[i]) / (2.0 * dq);
                cc[i][j] = -(gp[i] - gm[i]) / (2.0 * dv);
            }
        }
        // attitude: from the load direction to the journal's displacement, in the rotation sense
        let attitude = (ux * q[1] - uy * q[0]).atan2(ux * q[0] + uy * q[1]);
        let (r, n) = (self.diameter / 2.0, omega.abs() / (2.0 * std::f64::consts::PI));
        let sommerfeld = self.viscosity * n * self.length * self.diameter / self.load * (r / c) * (r / c);
        let peak_pressure = self.peak_pressure(q, omega);
        Ok(JournalState { omega, eccentricity: eps, attitude, position: q, sommerfeld, min_film: c * (1.0 - eps), peak_pressure, k, c: cc })
    }

    /// The closed-form equilibrium position (see `solve`), by bisection on ε.
    fn closed_form_start(&self, omega: f64, u: [f64; 2]) -> [f64; 2] {
        let (r, c, l) = (self.diameter / 2.0, self.clearance, self.length);
        let scale = self.viscosity * omega.abs() * r * l * l * l / (4.0 * c * c);
        let w = |e: f64| scale * e * (16.0 * e * e + std::f64::consts::PI.powi(2) * (1.0 - e * e)).sqrt() / (1.0 - e * e).powi(2);
        let (mut lo, mut hi) = (0.0, MAX_ECCENTRICITY);
        if w(hi) < self.load {
            return [0.5 * c * u[0], 0.5 * c * u[1]];
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if w(mid) < self.load { lo = mid } else { hi = mid }
        }
        let e = 0.5 * (lo + hi);
        let phi = (std::f64::consts::PI * (1.0 - e * e).sqrt()).atan2(4.0 * e) * omega.signum();
        let (s, co) = phi.sin_cos();
        // the load direction turned by φ in the direction of rotation
        [e * c * (u[0] * co - u[1] * s), e * c * (u[0] * s + u[1] * co)]
    }

    /// The largest pressure at mid-length: `p(α, 0) = (3/2) P(α) / L`, searched on the film.
    fn peak_pressure(&self, q: [f64; 2], omega: f64) -> f64 {
        let ab = Self::squeeze_wedge(q, [0.0; 2], omega);
        (0..1440).map(|i| 1.5 * self.line_pressure(q, ab, (i as f64 * std::f64::consts::PI / 720.0).sin_cos()) / self.length).fold(0.0, f64::max)
    }
}

impl ConnectionLaw for ShortJournal {
    fn name(&self) -> &'static str {
        "short journal bearing"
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

    fn film_state(&self, spin: f64) -> Option<Result<JournalState, String>> {
        Some(self.state(spin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn bearing(load: f64) -> ShortJournal {
        ShortJournal::new(0.1, 0.03, 1e-4, 0.1, load, -PI / 2.0)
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
            let f = b.film_force([0.0, -e], [0.0, 0.0], omega);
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
