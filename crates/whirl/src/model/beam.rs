//! Shaft elements: Timoshenko beam matrices with shear deformation, rotary inertia and
//! gyroscopic coupling (Nelson 1980; Friswell, Penny, Garvey & Lees, *Dynamics of Rotating
//! Machines*, 2010, §5.4), and their section properties from concentric layers.
//!
//! **Coordinates.** Inside whirl each node carries `(x, y, sx, sy)` with slopes `sx = dx/dz`,
//! `sy = dy/dz`, so that the x–z and y–z planes have *identical* element matrices over
//! `(w1, s1, w2, s2)`. The rotation-vector components (theory manual §1) are
//! `θx = −sy`, `θy = sx`; connections and reports are converted at the boundary
//! ([`crate::assembly::PHYS_FROM_INT`]).
//!
//! Per plane, with shear factor `φ = 12 EI / (κ G A L²)` (φ = 0 is Euler–Bernoulli):
//! - stiffness `K = EI/((1+φ)L³) [12, 6L, −12, 6L; 6L, (4+φ)L², −6L, (2−φ)L²; …]`
//!   (Friswell eq. 5.83 in slope form);
//! - translational inertia `M_T = ρAL/(840(1+φ)²) [m1, m2L, m3, −m4L; …]` with
//!   m1 = 312+588φ+280φ², m2 = 44+77φ+35φ², m3 = 108+252φ+140φ², m4 = 26+63φ+35φ²,
//!   m5 = 8+14φ+7φ², m6 = 6+14φ+7φ² (Friswell eq. 5.87);
//! - rotary inertia `M_R = ρI/(30L(1+φ)²) [36, (3−15φ)L, −36, (3−15φ)L; …]`
//!   (Friswell eq. 5.88);
//! - gyroscopic matrix: the polar inertia per length is `ρJ = 2ρI`, so the fixed-frame
//!   coupling is `G_xy = +2 M_R`, `G_yx = −2 M_R` (rows x-plane, columns y-plane), which is the
//!   element form of the disk's `Id s̈x + Ip ω ṡy = …`, `Id s̈y − Ip ω ṡx = …`
//!   (theory manual §1 rewritten in slopes);
//! - geometric stiffness of an axial force P (tension positive), `P ∫ w'ᵀ w' dz` over the
//!   Timoshenko element's displacement shape functions:
//!   `K_P = P/(30L(1+φ)²) [36+60φ+30φ², 3L, −(36+60φ+30φ²), 3L; 3L, (4+5φ+2.5φ²)L², −3L,
//!   −(1+5φ+2.5φ²)L²; …]` (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, §15.3
//!   with shear; φ = 0 gives the Euler–Bernoulli `P/(30L) [36, 3L, −36, 3L; 3L, 4L², −3L, −L²; …]`).
//!
//! Each element can leave out its shear deformation, rotary inertia or gyroscopic moments
//! ([`BeamEffects`], as ROSS's `shear_effects`, `rotary_inertia`, `gyroscopic` switches).

/// Beam theory of a shaft.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamTheory {
    /// with shear deformation (φ = 12EI/(κGAL²))
    Timoshenko,
    /// without (φ = 0)
    EulerBernoulli,
}

/// An isotropic linear-elastic material in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// its name in the model file
    pub name: String,
    /// mass density, kg/m³
    pub rho: f64,
    /// Young's modulus, Pa
    pub e: f64,
    /// shear modulus, Pa
    pub g: f64,
}

impl Material {
    /// A material from its density (kg/m³), Young's modulus (Pa) and Poisson's ratio.
    pub fn new(name: &str, rho: f64, e: f64, nu: f64) -> Material {
        Material { name: name.to_string(), rho, e, g: e / (2.0 * (1.0 + nu)) }
    }

    /// Poisson's ratio `E/(2G) − 1`.
    pub fn poisson(&self) -> f64 {
        self.e / (2.0 * self.g) - 1.0
    }
}

/// One concentric tube of a section (SI).
#[derive(Clone, Debug)]
pub struct Layer {
    /// outer diameter, m
    pub od: f64,
    /// inner diameter, m
    pub bore: f64,
    /// its material
    pub material: Material,
    /// whether the layer adds bending and shear stiffness (always adds mass and inertia)
    pub stiffness: bool,
}

/// Cowper's (1966) shear coefficient of a hollow circular section with diameter ratio
/// `r = ID/OD`: `κ = 6(1+ν)(1+r²)² / ((7+6ν)(1+r²)² + (20+12ν) r²)` (Friswell eq. 5.76).
pub fn shear_coefficient(nu: f64, r: f64) -> f64 {
    let a = (1.0 + r * r).powi(2);
    6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * r * r)
}

/// Lumped section properties of a (sub-)element, averaged over its length.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Section {
    /// bending stiffness Σ E I over stiffness layers, N·m²
    pub ei: f64,
    /// shear stiffness Σ κ G A over stiffness layers, N
    pub kga: f64,
    /// mass per length Σ ρ A over all layers, kg/m
    pub rho_a: f64,
    /// transverse rotary inertia per length Σ ρ I over all layers, kg·m
    pub rho_i: f64,
}

/// Area and second moment of a tube.
fn tube(od: f64, bore: f64) -> (f64, f64) {
    let pi = std::f64::consts::PI;
    (pi / 4.0 * (od * od - bore * bore), pi / 64.0 * (od.powi(4) - bore.powi(4)))
}

impl Section {
    /// Section of one layer with (possibly linearly varying) diameters: `od(t)`, `bore(t)` for
    /// t ∈ [0, 1] over the sub-element. Area and I are averaged by 3-point Gauss quadrature,
    /// exact for the quartic variation of I with a linear taper.
    pub fn of_layer(od: (f64, f64), bore: (f64, f64), mat: &Material, stiffness: bool) -> Section {
        let gp = [(0.5 - 0.5 * (0.6f64).sqrt(), 5.0 / 18.0), (0.5, 8.0 / 18.0), (0.5 + 0.5 * (0.6f64).sqrt(), 5.0 / 18.0)];
        let (mut a, mut i) = (0.0, 0.0);
        for (t, w) in gp {
            let o = od.0 + t * (od.1 - od.0);
            let n = bore.0 + t * (bore.1 - bore.0);
            let (aa, ii) = tube(o, n);
            a += w * aa;
            i += w * ii;
        }
        let r = (bore.0 + bore.1) / (od.0 + od.1);
        let kappa = shear_coefficient(mat.poisson(), r);
        Section { ei: if stiffness { mat.e * i } else { 0.0 }, kga: if stiffness { kappa * mat.g * a } else { 0.0 }, rho_a: mat.rho * a, rho_i: mat.rho * i }
    }

    /// The section of two layers together (properties add).
    pub fn with(self, o: Section) -> Section {
        Section { ei: self.ei + o.ei, kga: self.kga + o.kga, rho_a: self.rho_a + o.rho_a, rho_i: self.rho_i + o.rho_i }
    }
}

/// What one beam element carries besides its bending stiffness and translational inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamEffects {
    /// with or without shear deformation
    pub theory: BeamTheory,
    /// whether its sections' rotary inertia `M_R` is in the mass matrix
    pub rotary_inertia: bool,
    /// whether its gyroscopic moments (the block `G`) are
    pub gyroscopic: bool,
    /// constant axial force, N, tension positive (its geometric stiffness `K_P`)
    pub axial_force: f64,
}

impl BeamEffects {
    /// Everything a Timoshenko or Euler–Bernoulli element carries, without axial force.
    pub fn full(theory: BeamTheory) -> BeamEffects {
        BeamEffects { theory, rotary_inertia: true, gyroscopic: true, axial_force: 0.0 }
    }
}

/// The per-plane 4×4 matrices of one beam element over `(w1, s1, w2, s2)`.
#[derive(Clone, Debug)]
pub struct BeamMatrices {
    /// elastic stiffness (the strain's: what material damping acts on)
    pub k: [[f64; 4]; 4],
    /// geometric stiffness of the axial force (zero without one)
    pub kp: [[f64; 4]; 4],
    /// translational + rotary inertia
    pub m: [[f64; 4]; 4],
    /// `M_R` with ρJ = 2ρI in place of ρI: the gyroscopic block (x rows, y columns)
    pub g: [[f64; 4]; 4],
}

/// Shear factor `φ = 12 EI/(κGA L²)` (0 for Euler–Bernoulli or a shear-rigid section).
pub fn shear_factor(s: &Section, l: f64, theory: BeamTheory) -> f64 {
    match theory {
        BeamTheory::EulerBernoulli => 0.0,
        BeamTheory::Timoshenko => {
            if s.kga > 0.0 {
                12.0 * s.ei / (s.kga * l * l)
            } else {
                0.0
            }
        }
    }
}

impl BeamMatrices {
    /// The whole stiffness `K + K_P`.
    pub fn stiffness(&self) -> [[f64; 4]; 4] {
        std::array::from_fn(|a| std::array::from_fn(|b| self.k[a][b] + self.kp[a][b]))
    }
}

/// Element matrices (see the module docs for the formulas and their source).
pub fn beam_matrices(s: &Section, l: f64, fx: &BeamEffects) -> BeamMatrices {
    let phi = shear_factor(s, l, fx.theory);
    let p1 = 1.0 + phi;
    let kf = s.ei / (p1 * l.powi(3));
    let l2 = l * l;
    let k = [
        [12.0 * kf, 6.0 * l * kf, -12.0 * kf, 6.0 * l * kf],
        [6.0 * l * kf, (4.0 + phi) * l2 * kf, -6.0 * l * kf, (2.0 - phi) * l2 * kf],
        [-12.0 * kf, -6.0 * l * kf, 12.0 * kf, -6.0 * l * kf],
        [6.0 * l * kf, (2.0 - phi) * l2 * kf, -6.0 * l * kf, (4.0 + phi) * l2 * kf],
    ];
    let ph2 = phi * phi;
    let m1 = 312.0 + 588.0 * phi + 280.0 * ph2;
    let m2 = (44.0 + 77.0 * phi + 35.0 * ph2) * l;
    let m3 = 108.0 + 252.0 * phi + 140.0 * ph2;
    let m4 = (26.0 + 63.0 * phi + 35.0 * ph2) * l;
    let m5 = (8.0 + 14.0 * phi + 7.0 * ph2) * l2;
    let m6 = (6.0 + 14.0 * phi + 7.0 * ph2) * l2;
    let ft = s.rho_a * l / (840.0 * p1 * p1);
    let mt = [[m1, m2, m3, -m4], [m2, m5, m4, -m6], [m3, m4, m1, -m2], [-m4, -m6, -m2, m5]];
    let r1 = 36.0;
    let r2 = (3.0 - 15.0 * phi) * l;
    let r3 = (4.0 + 5.0 * phi + 10.0 * ph2) * l2;
    let r4 = (-1.0 - 5.0 * phi + 5.0 * ph2) * l2;
    let fr = s.rho_i / (30.0 * l * p1 * p1);
    let (fm, fg) = (if fx.rotary_inertia { fr } else { 0.0 }, if fx.gyroscopic { 2.0 * fr } else { 0.0 });
    let mr = [[r1, r2, -r1, r2], [r2, r3, -r2, r4], [-r1, -r2, r1, -r2], [r2, r4, -r2, r3]];
    let mut m = [[0.0; 4]; 4];
    let mut g = [[0.0; 4]; 4];
    for a in 0..4 {
        for b in 0..4 {
            m[a][b] = ft * mt[a][b] + fm * mr[a][b];
            g[a][b] = fg * mr[a][b];
        }
    }
    BeamMatrices { k, kp: geometric_stiffness(fx.axial_force, l, phi), m, g }
}

/// `K_P` of an axial force `p` (N, tension positive) on an element of length `l` and shear
/// factor `phi` (module docs).
fn geometric_stiffness(p: f64, l: f64, phi: f64) -> [[f64; 4]; 4] {
    if p == 0.0 {
        return [[0.0; 4]; 4];
    }
    let f = p / (30.0 * l * (1.0 + phi).powi(2));
    let a = (36.0 + 60.0 * phi + 30.0 * phi * phi) * f;
    let b = 3.0 * l * f;
    let c = (4.0 + 5.0 * phi + 2.5 * phi * phi) * l * l * f;
    let d = -(1.0 + 5.0 * phi + 2.5 * phi * phi) * l * l * f;
    [[a, b, -a, b], [b, c, -b, d], [-a, -b, a, -b], [b, d, -b, c]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> Material {
        Material { name: "steel".into(), rho: 7810.0, e: 211e9, g: 81.2e9 }
    }

    #[test]
    fn section_of_solid_tube() {
        let s = Section::of_layer((0.05, 0.05), (0.0, 0.0), &steel(), true);
        let i = std::f64::consts::PI * 0.05f64.powi(4) / 64.0;
        assert!((s.ei / (211e9 * i) - 1.0).abs() < 1e-12);
        assert!((s.rho_i / (7810.0 * i) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn tapered_average_is_exact_for_quartic() {
        // mean of d^4 over a linear taper from 1 to 2: (2^5 - 1)/(5 * 1) = 6.2
        let s = Section::of_layer((1.0, 2.0), (0.0, 0.0), &steel(), true);
        let i_mean = std::f64::consts::PI / 64.0 * 6.2;
        assert!((s.ei / (211e9 * i_mean) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn mass_matrix_sums_to_element_mass() {
        // rigid translation (w = 1, s = 0 at both ends) has kinetic mass ρAL
        let s = Section::of_layer((0.05, 0.05), (0.0, 0.0), &steel(), true);
        let l = 0.25;
        let bm = beam_matrices(&s, l, &BeamEffects::full(BeamTheory::Timoshenko));
        let v = [1.0, 0.0, 1.0, 0.0];
        let mut tot = 0.0;
        for a in 0..4 {
            for b in 0..4 {
                tot += v[a] * (bm.m[a][b] - bm.g[a][b] / 2.0) * v[b];
            }
        }
        assert!((tot / (s.rho_a * l) - 1.0).abs() < 1e-12, "{tot}");
        // rigid translation has no strain energy
        for a in 0..4 {
            let f: f64 = (0..4).map(|b| bm.k[a][b] * v[b]).sum();
            assert!(f.abs() < 1e-6 * bm.k[0][0]);
        }
        // rigid rotation w = z, s = 1: no strain energy either
        let v = [0.0, 1.0, l, 1.0];
        for a in 0..4 {
            let f: f64 = (0..4).map(|b| bm.k[a][b] * v[b]).sum();
            assert!(f.abs() < 1e-9 * bm.k[0][0]);
        }
    }

    #[test]
    fn geometric_stiffness_is_the_integral_of_the_slope_squared() {
        // K_P / P = ∫ N'ᵀ N' dz over the Timoshenko displacement shape functions
        // (Przemieniecki 1968; φ = 0 the cubic Hermite ones), by 3-point Gauss–Legendre
        // quadrature (exact for the quartic products of the quadratic slopes)
        let l = 0.3;
        for phi in [0.0, 0.07, 0.9] {
            let dn = |xi: f64| -> [f64; 4] {
                let q = 1.0 / ((1.0 + phi) * l);
                [
                    q * (-6.0 * xi + 6.0 * xi * xi - phi),
                    q * l * (1.0 - 4.0 * xi + 3.0 * xi * xi + 0.5 * phi * (1.0 - 2.0 * xi)),
                    q * (6.0 * xi - 6.0 * xi * xi + phi),
                    q * l * (-2.0 * xi + 3.0 * xi * xi - 0.5 * phi * (1.0 - 2.0 * xi)),
                ]
            };
            let gp = [(0.5 - 0.5 * 0.6f64.sqrt(), 5.0 / 18.0), (0.5, 8.0 / 18.0), (0.5 + 0.5 * 0.6f64.sqrt(), 5.0 / 18.0)];
            let mut want = [[0.0; 4]; 4];
            for (xi, wi) in gp {
                let d = dn(xi);
                for a in 0..4 {
                    for b in 0..4 {
                        want[a][b] += wi * l * d[a] * d[b];
                    }
                }
            }
            let got = geometric_stiffness(1.0, l, phi);
            for a in 0..4 {
                for b in 0..4 {
                    assert!((got[a][b] - want[a][b]).abs() < 1e-12 * want[0][0], "φ {phi} [{a}][{b}]: {} vs {}", got[a][b], want[a][b]);
                }
            }
        }
    }

    #[test]
    fn switches_leave_out_their_terms() {
        let s = Section::of_layer((0.05, 0.05), (0.0, 0.0), &steel(), true);
        let full = beam_matrices(&s, 0.2, &BeamEffects::full(BeamTheory::Timoshenko));
        let bare = beam_matrices(&s, 0.2, &BeamEffects { rotary_inertia: false, gyroscopic: false, ..BeamEffects::full(BeamTheory::Timoshenko) });
        assert!(bare.g.iter().flatten().all(|&x| x == 0.0));
        // what rotary inertia adds is M_R = G/2
        for a in 0..4 {
            for b in 0..4 {
                assert!((full.m[a][b] - bare.m[a][b] - full.g[a][b] / 2.0).abs() < 1e-15 * full.m[0][0]);
            }
        }
        assert_eq!(full.k, bare.k);
    }

    #[test]
    fn cowper_solid_circle() {
        // κ = 6(1+ν)/(7+6ν) for a solid circle
        let nu: f64 = 0.3;
        assert!((shear_coefficient(nu, 0.0) - 6.0 * 1.3 / 8.8).abs() < 1e-15);
    }
}
