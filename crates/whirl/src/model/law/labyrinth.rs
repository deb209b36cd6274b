//! A labyrinth gas seal computed from its geometry (theory manual §3.6): the leakage tooth by
//! tooth, the swirl in each cavity, and the rotordynamic coefficients of the one-control-volume
//! bulk-flow model of Childs & Scharrer (1986, "An Iwatsubo-based solution for labyrinth seals:
//! comparison to experimental results", J. Eng. Gas Turbines Power 108, 325–331).
//!
//! **Geometry.** `N` teeth of tip width w at pitch L with radial clearance Cr over a rotor of
//! radius R enclose `N − 1` cavities of height B + Cr (B the tooth height): the cavity's
//! section is `A = (B + Cr) L`, its hydraulic diameter `D_h = 2(B + Cr)L/(B + Cr + L)`. Teeth on
//! the stator, on the rotor, or on both (interlocking) give the wetted lengths over L,
//! `a_s = (2B + L)/L, a_r = 1`, `a_r = (2B + L)/L, a_s = 1`, or `a_r = a_s = (B + L)/L`.
//!
//! **Leakage.** Each tooth is an isentropic orifice from the cavity before it (pressure
//! P_{i−1}, temperature T_{i−1}, density ρ_{i−1}) to the pressure P_i = r P_{i−1} after it, the
//! jet of the tooth before carried over with the fraction α of its kinetic energy: per unit
//! circumference
//!
//! ```text
//! ṁ = C_d Cr ρ_{i−1} r^{1/γ} √(α w_{i−1}² + 2γ/(γ−1) R_g T_{i−1} (1 − r^{(γ−1)/γ})),
//! w_i = ṁ / (C_d Cr ρ_{i−1} r^{1/γ}),
//! ```
//!
//! the same ṁ through every tooth. α is Vermes' residual-energy factor
//! `8.52/((L − w)/Cr + 7.23)` for see-through teeth (Vermes 1961, J. Eng. Power 83, 161–169) and
//! 0 for interlocking ones, whose jets cannot carry over. C_d is the orifice's discharge
//! coefficient, by default the quartic fit in w/Cr of the Texas A&M labyrinth codes (the one
//! ROSS 3.1.0's `LabyrinthSeal` takes). The flux is largest at the critical ratio
//! `r*^{(γ−1)/γ} = (2/(γ+1))(1 + α w²(γ−1)/(2γ R_g T))`: ṁ is found so that the teeth bring the
//! inlet pressure down to the outlet's, or, when they cannot pass more than some ṁ before the
//! outlet is reached, the seal is choked (the last tooth at r*) and ṁ is that flow. In the
//! cavities the jet's kinetic energy is dissipated: the gas is back at the inlet's total
//! temperature (adiabatic throttling of a perfect gas, [`CavityTemperature::Inlet`], the
//! default), or, as ROSS 3.1.0 does, each cavity keeps the throat's isentropic temperature
//! ([`CavityTemperature::Isentropic`]).
//!
//! **Swirl.** In cavity i the circumferential momentum of the through-flow balances the shear
//! of rotor and stator:
//!
//! ```text
//! ṁ (V_i − V_{i−1}) = L (a_r τ_r − a_s τ_s),   τ(u) = ½ ρ u|u| n₀ (|u| D_h ρ/μ)^{m₀},
//! τ_r = τ(Rω − V_i),  τ_s = τ(V_i),
//! ```
//!
//! Blasius' smooth walls (n₀, m₀) = (0.079, −0.25), V₀ the inlet swirl (the preswirl ratio
//! times Rω), μ the gas's viscosity at the cavity's temperature (Sutherland's law).
//!
//! **Perturbation.** Rotor whirl z = x + iy = e^{iΩt} changes the clearance by
//! `H₁ = −Re(z e^{−iθ})`; each cavity's pressure and swirl change by `Re(p_i e^{i(Ωt−θ)})`,
//! `Re(v_i e^{i(Ωt−θ)})`. Continuity and circumferential momentum of cavity i,
//!
//! ```text
//! ∂(ρA)/∂t + (1/R) ∂(ρVA)/∂θ + ṁ_{i+1} − ṁ_i = 0,
//! ρA ∂V/∂t + (ρAV/R) ∂V/∂θ + ṁ_i (V_i − V_{i−1}) = −(A/R) ∂P/∂θ + L (a_r τ_r − a_s τ_s),
//! ```
//!
//! linearized with ρ₁ = P₁/(R_g T_i) (the perturbation isothermal), A₁ = L H₁, the tooth's flow
//! perturbed as Neumann's `ṁ ∝ H √(P_{i−1}² − P_i²)` (Childs & Scharrer's form, whatever the
//! leakage formula), and the shear through ρ (∂τ/∂P = (1 + m₀)τ/P, μ a function of the
//! temperature only; [`LabyrinthSeal::fixed_kinematic_viscosity`] takes τ/P), u ((2 + m₀)τ/u)
//! and D_h,
//! are a complex block-tridiagonal system in (p_i, v_i), the inlet's and outlet's pressures and
//! the inlet swirl fixed. The reaction on the rotor is `−πRL Σ p_i e^{iΩt}`, that is
//! `−H(Ω) z` with the seal's impedance `H(Ω) = πRL Σ p_i`. For the isotropic law
//! `f = [K k; −k K] q + [C c; −c C] q̇` (reaction −f), `H(Ω) = K + Ωc + i(ΩC − k)` at every
//! signed Ω, so that at a whirl frequency Ω
//!
//! ```text
//! K = Re(H(Ω) + H(−Ω))/2        k = −Im(H(Ω) + H(−Ω))/2
//! c = Re(H(Ω) − H(−Ω))/(2Ω)     C = Im(H(Ω) − H(−Ω))/(2Ω)
//! ```
//!
//! (the derivative at Ω = 0): the forward and backward circular whirls at ±Ω, and so every
//! elliptical whirl at Ω, see exactly the model's forces. The coefficients are taken at the
//! running speed (synchronous whirl), or, with [`LabyrinthSeal::at_whirl`], at each mode's own
//! whirl frequency.

use std::sync::{Arc, Mutex};

use faer::c64;

use super::{Coefficients, ConnectionLaw, LinearContext};

/// Blasius' smooth-wall friction constants (n₀, m₀) of the cavities' shear.
pub const BLASIUS: (f64, f64) = (0.079, -0.25);

/// The universal gas constant, J/(kmol·K).
pub const UNIVERSAL_GAS_CONSTANT: f64 = 8_314.462_618;

/// Where a labyrinth's teeth are (module docs: the wetted lengths of the cavities).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Teeth {
    /// on the stator, a smooth rotor (see-through)
    Stator,
    /// on the rotor, a smooth stator (see-through)
    Rotor,
    /// on both, interlocking: no jet carries over
    Interlocking,
}

/// The temperature of the gas in the cavities (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CavityTemperature {
    /// the inlet's total temperature: each jet dissipated in its cavity (adiabatic throttling)
    Inlet,
    /// the throat's isentropic temperature, falling tooth by tooth (as ROSS 3.1.0)
    Isentropic,
}

/// A perfect gas, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    /// specific gas constant R_g = R/M, J/(kg·K)
    pub gas_constant: f64,
    /// ratio of specific heats γ
    pub gamma: f64,
    /// dynamic viscosity at `reference_temperature`, Pa·s
    pub viscosity: f64,
    /// the temperature of `viscosity`, K
    pub reference_temperature: f64,
    /// Sutherland's constant S, K: `μ = μ_ref (T/T_ref)^{3/2} (T_ref + S)/(T + S)` (NaN when
    /// unknown: then only the reference temperature's viscosity is defined)
    pub sutherland: f64,
}

impl Gas {
    /// Dry air as the U.S. Standard Atmosphere (1976) gives it: M = 28.9644 kg/kmol, γ = 1.4,
    /// Sutherland's law `μ = β T^{3/2}/(T + S)` with β = 1.458e-6 kg/(m·s·K^{1/2}) and
    /// S = 110.4 K (1.716e-5 Pa·s at 273.15 K).
    pub fn air() -> Gas {
        let (t0, s) = (273.15, 110.4);
        Gas {
            gas_constant: UNIVERSAL_GAS_CONSTANT / 28.9644,
            gamma: 1.4,
            viscosity: 1.458e-6 * f64::powf(t0, 1.5) / (t0 + s),
            reference_temperature: t0,
            sutherland: s,
        }
    }

    /// Sutherland's viscosity at temperature `t`, Pa·s.
    pub fn viscosity_at(&self, t: f64) -> f64 {
        let (t0, s) = (self.reference_temperature, self.sutherland);
        if t == t0 {
            return self.viscosity;
        }
        self.viscosity * (t / t0).powf(1.5) * (t0 + s) / (t + s)
    }
}

/// A labyrinth gas seal (module docs), SI.
#[derive(Debug)]
pub struct LabyrinthSeal {
    /// rotor radius R, m
    pub radius: f64,
    /// radial clearance at the teeth Cr, m
    pub clearance: f64,
    /// number of teeth N (N − 1 cavities), at least 2
    pub teeth: usize,
    /// pitch L (the cavity's axial length), m
    pub pitch: f64,
    /// tooth height B, m
    pub tooth_height: f64,
    /// tooth tip width w, m
    pub tooth_width: f64,
    /// where the teeth are
    pub teeth_on: Teeth,
    /// inlet (upstream reservoir) pressure, Pa
    pub inlet_pressure: f64,
    /// outlet (downstream reservoir) pressure, Pa
    pub outlet_pressure: f64,
    /// inlet total temperature, K
    pub inlet_temperature: f64,
    /// the inlet swirl over the rotor's surface speed, V₀/(Rω)
    pub preswirl: f64,
    /// the gas
    pub gas: Gas,
    /// the cavities' temperature
    pub cavity_temperature: CavityTemperature,
    /// the teeth's discharge coefficient C_d; `None`: the quartic fit in w/Cr (module docs)
    pub discharge: Option<f64>,
    /// the coefficients taken at each mode's own whirl frequency, not at the running speed
    pub at_whirl: bool,
    /// the perturbed shear's Reynolds number taken at the base flow's kinematic viscosity, so
    /// that ∂τ/∂P = τ/P (as ROSS 3.1.0 does); false (the default): at the gas's dynamic
    /// viscosity, which depends on its temperature only, ∂τ/∂P = (1 + m₀)τ/P
    pub fixed_kinematic_viscosity: bool,
    /// the last few base flows by spin and parameters (a sweep asks the same speed for every
    /// mode; a field changed since is another key)
    flows: Mutex<Vec<(FlowKey, Arc<Flow>)>>,
    /// the pressures, temperatures and leakage of the last parameters: they do not depend on
    /// the spin, only the swirl does (its key's spin slot is left at 0)
    leak: Mutex<Option<(FlowKey, Arc<Flow>)>>,
}

impl Clone for LabyrinthSeal {
    fn clone(&self) -> Self {
        LabyrinthSeal { flows: Mutex::new(Vec::new()), leak: Mutex::new(None), ..*self }
    }
}

/// What a base flow depends on: the spin and every parameter but the coefficients' whirl.
type FlowKey = [u64; 19];

/// The base flow at one speed (module docs), SI: stations 0 (inlet) to N (outlet), cavities
/// 1 to N − 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Flow {
    /// leakage per unit circumference ṁ, kg/(m·s)
    pub mass_flux: f64,
    /// whether the teeth pass no more flow: the last tooth at its critical ratio, the outlet
    /// below the pressure after it
    pub choked: bool,
    /// pressure at every station, Pa (the last: after the last tooth, the outlet's unless choked)
    pub pressure: Vec<f64>,
    /// temperature at every station, K
    pub temperature: Vec<f64>,
    /// density at every station, kg/m³
    pub density: Vec<f64>,
    /// swirl velocity at every station, m/s (0: the inlet's; the last: unused)
    pub swirl: Vec<f64>,
}

/// A labyrinth's flow and coefficients at one speed and whirl frequency, SI.
#[derive(Clone, Debug, PartialEq)]
pub struct LabyrinthState {
    /// the base flow
    pub flow: Arc<Flow>,
    /// leakage, kg/s: ṁ times the clearance's mean circumference 2π(R + Cr/2)
    pub leakage: f64,
    /// the discharge coefficient used
    pub discharge: f64,
    /// the carry-over factor α used
    pub carry_over: f64,
    /// the whirl frequency of the coefficients, rad/s
    pub whirl: f64,
    /// direct stiffness K, N/m
    pub k_direct: f64,
    /// cross-coupled stiffness k, N/m
    pub k_cross: f64,
    /// direct damping C, N·s/m
    pub c_direct: f64,
    /// cross-coupled damping c, N·s/m
    pub c_cross: f64,
}

impl LabyrinthState {
    /// The whirl-frequency ratio `k/(C ω)` at spin ω, `None` at rest or without damping.
    pub fn whirl_frequency_ratio(&self, spin: f64) -> Option<f64> {
        (spin != 0.0 && self.c_direct != 0.0).then(|| self.k_cross / (self.c_direct * spin))
    }
}

impl LabyrinthSeal {
    /// A seal with the default cavity temperature (the inlet's), discharge coefficient (the fit)
    /// and synchronous coefficients.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        radius: f64,
        clearance: f64,
        teeth: usize,
        (pitch, tooth_height, tooth_width): (f64, f64, f64),
        teeth_on: Teeth,
        (inlet_pressure, outlet_pressure, inlet_temperature): (f64, f64, f64),
        preswirl: f64,
        gas: Gas,
    ) -> LabyrinthSeal {
        LabyrinthSeal {
            radius,
            clearance,
            teeth,
            pitch,
            tooth_height,
            tooth_width,
            teeth_on,
            inlet_pressure,
            outlet_pressure,
            inlet_temperature,
            preswirl,
            gas,
            cavity_temperature: CavityTemperature::Inlet,
            discharge: None,
            at_whirl: false,
            fixed_kinematic_viscosity: false,
            flows: Mutex::new(Vec::new()),
            leak: Mutex::new(None),
        }
    }

    /// The teeth's discharge coefficient: the given one, or the quartic fit in w/Cr.
    pub fn discharge_coefficient(&self) -> f64 {
        self.discharge.unwrap_or_else(|| {
            let x = self.tooth_width / self.clearance;
            0.67675 - 0.08519 * x + 0.0878 * x * x - 0.01819 * x.powi(3) + 0.00111 * x.powi(4)
        })
    }

    /// Vermes' residual-energy (carry-over) factor α: `8.52/((L − w)/Cr + 7.23)` for see-through
    /// teeth, 0 for interlocking ones.
    pub fn carry_over(&self) -> f64 {
        match self.teeth_on {
            Teeth::Interlocking => 0.0,
            _ => 8.52 / ((self.pitch - self.tooth_width) / self.clearance + 7.23),
        }
    }

    /// The wetted lengths over the pitch, rotor and stator (a_r, a_s).
    fn wetted(&self) -> (f64, f64) {
        let (b, l) = (self.tooth_height, self.pitch);
        match self.teeth_on {
            Teeth::Stator => (1.0, (2.0 * b + l) / l),
            Teeth::Rotor => ((2.0 * b + l) / l, 1.0),
            Teeth::Interlocking => ((b + l) / l, (b + l) / l),
        }
    }

    /// The cavity's height B + Cr, section A and hydraulic diameter D_h.
    fn cavity(&self) -> (f64, f64, f64) {
        let h = self.tooth_height + self.clearance;
        (h, h * self.pitch, 2.0 * h * self.pitch / (h + self.pitch))
    }

    /// Why the seal cannot be computed as given, if it cannot.
    pub fn validate(&self) -> Result<(), String> {
        if self.teeth < 2 {
            return Err("a labyrinth needs at least 2 teeth (one cavity)".into());
        }
        let positive = [
            ("radius", self.radius),
            ("clearance", self.clearance),
            ("pitch", self.pitch),
            ("tooth height", self.tooth_height),
            ("tooth width", self.tooth_width),
            ("outlet pressure", self.outlet_pressure),
            ("inlet temperature", self.inlet_temperature),
            ("gas constant", self.gas.gas_constant),
            ("gas viscosity", self.gas.viscosity),
        ];
        if let Some((what, v)) = positive.iter().find(|(_, v)| !(*v > 0.0 && v.is_finite())) {
            return Err(format!("the {what} must be positive and finite, not {v}"));
        }
        if self.tooth_width >= self.pitch {
            return Err(format!("the tooth width ({} m) must be less than the pitch ({} m)", self.tooth_width, self.pitch));
        }
        if !(self.gas.gamma > 1.0 && self.gas.gamma <= 5.0 / 3.0) {
            return Err(format!("the ratio of specific heats γ = {} of a gas lies in (1, 5/3]", self.gas.gamma));
        }
        if !(self.outlet_pressure < self.inlet_pressure) {
            return Err(format!("the outlet pressure ({} Pa) must be below the inlet's ({} Pa)", self.outlet_pressure, self.inlet_pressure));
        }
        let cd = self.discharge_coefficient();
        if !(cd > 0.0 && cd <= 1.0) {
            return Err(format!(
                "the discharge coefficient's fit gives {cd:.4} at tooth_width/radial_clearance = {:.3}, outside (0, 1]: give the teeth's discharge_coefficient",
                self.tooth_width / self.clearance
            ));
        }
        if self.carry_over() >= 1.0 {
            return Err(format!("Vermes' carry-over factor is {:.4} (≥ 1): the pitch is too short for the clearance", self.carry_over()));
        }
        Ok(())
    }

    /// The flux through a tooth at pressure ratio `r` from a cavity at (ρ, T) with the jet `w`
    /// of the tooth before it (module docs).
    fn flux(&self, cd: f64, alpha: f64, rho: f64, t: f64, w: f64, r: f64) -> f64 {
        let g = self.gas.gamma;
        let head = alpha * w * w + 2.0 * g / (g - 1.0) * self.gas.gas_constant * t * (1.0 - r.powf((g - 1.0) / g));
        cd * self.clearance * rho * r.powf(1.0 / g) * head.max(0.0).sqrt()
    }

    /// The stations' states for a flux `m`, tooth by tooth, or the tooth that cannot pass it.
    fn march(&self, m: f64) -> Result<Flow, usize> {
        let (g, rg) = (self.gas.gamma, self.gas.gas_constant);
        let (cd, alpha) = (self.discharge_coefficient(), self.carry_over());
        let n = self.teeth;
        let t0 = self.inlet_temperature;
        let mut f = Flow {
            mass_flux: m,
            choked: false,
            pressure: vec![self.inlet_pressure; n + 1],
            temperature: vec![t0; n + 1],
            density: vec![self.inlet_pressure / (rg * t0); n + 1],
            swirl: vec![0.0; n + 1],
        };
        let mut w = 0.0;
        for i in 1..=n {
            let (p, t, rho) = (f.pressure[i - 1], f.temperature[i - 1], f.density[i - 1]);
            // the ratio of largest flux (module docs), and the ratio that passes m above it
            let x = 2.0 / (g + 1.0) * (1.0 + alpha * w * w * (g - 1.0) / (2.0 * g * rg * t));
            if x >= 1.0 {
                return Err(i);
            }
            let critical = x.powf(g / (g - 1.0));
            if !(self.flux(cd, alpha, rho, t, w, critical) > m) {
                return Err(i);
            }
            let r = if m == 0.0 { 1.0 } else { root(|r| self.flux(cd, alpha, rho, t, w, r) - m, 1.0, critical, 1e-15) };
            let throat = rho * r.powf(1.0 / g);
            f.pressure[i] = r * p;
            (f.temperature[i], f.density[i]) = match self.cavity_temperature {
                CavityTemperature::Inlet => (t0, r * p / (rg * t0)),
                CavityTemperature::Isentropic => (t * r.powf((g - 1.0) / g), throat),
            };
            w = m / (cd * self.clearance * throat);
        }
        Ok(f)
    }

    /// The leakage and the cavities' pressures (module docs): the flux bisected between rest and
    /// the first tooth's largest until the teeth bring the inlet's pressure to the outlet's, or
    /// can pass no more (choked).
    fn pressures(&self) -> Flow {
        let g = self.gas.gamma;
        let rg = self.gas.gas_constant;
        let rho0 = self.inlet_pressure / (rg * self.inlet_temperature);
        let critical = (2.0 / (g + 1.0)).powf(g / (g - 1.0));
        let mut hi = self.flux(self.discharge_coefficient(), 0.0, rho0, self.inlet_temperature, 0.0, critical);
        let mut lo = 0.0;
        let mut best = self.march(0.0).expect("no flow passes every tooth");
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            match self.march(mid) {
                Ok(f) if f.pressure[self.teeth] >= self.outlet_pressure => {
                    lo = mid;
                    best = f;
                }
                _ => hi = mid,
            }
            if hi - lo <= 1e-14 * hi {
                break;
            }
        }
        best.choked = best.pressure[self.teeth] > self.outlet_pressure * (1.0 + 1e-6);
        best
    }

    /// The wall shear τ(u) in a cavity of density `rho` and viscosity `mu` (module docs).
    fn shear(&self, rho: f64, mu: f64, u: f64) -> f64 {
        u * self.shear_over(rho, mu, u)
    }

    /// τ(u)/u ≥ 0, finite at u = 0 (it vanishes there).
    fn shear_over(&self, rho: f64, mu: f64, u: f64) -> f64 {
        let (n0, m0) = BLASIUS;
        let dh = self.cavity().2;
        if u == 0.0 { 0.0 } else { 0.5 * rho * u.abs() * n0 * (u.abs() * dh * rho / mu).powf(m0) }
    }

    /// The swirl of every cavity at spin `omega` (module docs), each the root of its momentum
    /// balance, which grows with V (bracketed by 0, Rω and the swirl before it).
    fn swirl(&self, f: &mut Flow, omega: f64) {
        let (ar, as_) = self.wetted();
        let surface = self.radius * omega;
        f.swirl[0] = self.preswirl * surface;
        for i in 1..self.teeth {
            let (rho, mu, vin) = (f.density[i], self.gas.viscosity_at(f.temperature[i]), f.swirl[i - 1]);
            let balance = |v: f64| f.mass_flux * (v - vin) - self.pitch * (ar * self.shear(rho, mu, surface - v) - as_ * self.shear(rho, mu, v));
            let (a, b) = (vin.min(surface).min(0.0), vin.max(surface).max(0.0));
            f.swirl[i] = if a == b { a } else { root(balance, a, b, 1e-14) };
        }
    }

    /// The cache's key of the base flow at spin `omega`.
    fn key(&self, omega: f64) -> FlowKey {
        let g = &self.gas;
        let tags = [self.teeth as f64, self.teeth_on as u8 as f64, self.cavity_temperature as u8 as f64, self.discharge.unwrap_or(-1.0)];
        let values = [
            omega,
            self.radius,
            self.clearance,
            self.pitch,
            self.tooth_height,
            self.tooth_width,
            self.inlet_pressure,
            self.outlet_pressure,
            self.inlet_temperature,
            self.preswirl,
            g.gas_constant,
            g.gamma,
            g.viscosity,
            g.reference_temperature,
            g.sutherland,
        ];
        let mut key = [0u64; 19];
        for (k, v) in key.iter_mut().zip(values.iter().chain(&tags)) {
            *k = v.to_bits();
        }
        key
    }

    /// The base flow at spin `omega`, from the cache or solved.
    pub fn flow(&self, omega: f64) -> Result<Arc<Flow>, String> {
        self.validate()?;
        let key = self.key(omega);
        if let Some((_, f)) = self.flows.lock().map_err(poisoned)?.iter().find(|(k, _)| *k == key) {
            return Ok(f.clone());
        }
        let axial = self.key(0.0);
        let cached = self.leak.lock().map_err(poisoned)?.as_ref().filter(|(k, _)| *k == axial).map(|(_, f)| f.clone());
        let base = match cached {
            Some(f) => f,
            None => {
                let f = Arc::new(self.pressures());
                *self.leak.lock().map_err(poisoned)? = Some((axial, f.clone()));
                f
            }
        };
        let mut f = (*base).clone();
        self.swirl(&mut f, omega);
        let f = Arc::new(f);
        let mut cache = self.flows.lock().map_err(poisoned)?;
        if cache.len() >= 16 {
            cache.remove(0);
        }
        cache.push((key, f.clone()));
        Ok(f)
    }

    /// The impedance H(Ω) of the base flow `f` at spin `omega` and signed whirl `nu`, and its
    /// derivative dH/dΩ (module docs).
    pub fn impedance(&self, f: &Flow, omega: f64, nu: f64) -> (c64, c64) {
        use faer::linalg::solvers::Solve;
        let m0 = BLASIUS.1;
        let nc = self.teeth - 1;
        let (ar, as_) = self.wetted();
        let (hgt, area, _) = self.cavity();
        let (r, l, m) = (self.radius, self.pitch, f.mass_flux);
        let rg = self.gas.gas_constant;
        let i1 = c64::new(0.0, 1.0);
        let h = -1.0;
        let p = &f.pressure;
        let mut a = faer::Mat::<c64>::zeros(2 * nc, 2 * nc);
        let mut a1 = faer::Mat::<c64>::zeros(2 * nc, 2 * nc);
        let mut rhs = faer::Mat::<c64>::zeros(2 * nc, 1);
        let mut rhs1 = faer::Mat::<c64>::zeros(2 * nc, 1);
        for k in 0..nc {
            let i = k + 1;
            let (rho, t, v, vin) = (f.density[i], f.temperature[i], f.swirl[i], f.swirl[i - 1]);
            let mu = self.gas.viscosity_at(t);
            let up_drop = p[i - 1] * p[i - 1] - p[i] * p[i];
            let down_drop = p[i] * p[i] - p[i + 1] * p[i + 1];
            // ∂ṁ_i/∂P_{i−1}, ∂ṁ_i/∂P_i, ∂ṁ_{i+1}/∂P_i, ∂ṁ_{i+1}/∂P_{i+1} (Neumann's form)
            let (up, at_in, at_out, down) = (m * p[i - 1] / up_drop, -m * p[i] / up_drop, m * p[i] / down_drop, -m * p[i + 1] / down_drop);
            let cap = area / (rg * t);
            let turn = nu - v / r;
            let (taur, taus) = (self.shear(rho, mu, r * omega - v), self.shear(rho, mu, v));
            let sv = (2.0 + m0) * l * (ar * self.shear_over(rho, mu, r * omega - v) + as_ * self.shear_over(rho, mu, v));
            let net = ar * taur - as_ * taus;
            let density_exponent = if self.fixed_kinematic_viscosity { 1.0 } else { 1.0 + m0 };
            let sp = -density_exponent * net * l / p[i];
            let sh = -m0 * net * l * l / (hgt * (hgt + l));
            let (c, mo) = (2 * k, 2 * k + 1);
            // continuity
            a[(c, c)] = i1 * cap * turn + (at_out - at_in);
            a[(c, mo)] = -i1 * rho * area / r;
            a1[(c, c)] = i1 * cap;
            rhs[(c, 0)] = -i1 * rho * l * turn * h;
            rhs1[(c, 0)] = -i1 * rho * l * h;
            // momentum
            a[(mo, mo)] = i1 * rho * area * turn + m + sv;
            a[(mo, c)] = c64::new((v - vin) * at_in + sp, -area / r);
            a1[(mo, mo)] = i1 * rho * area;
            rhs[(mo, 0)] = c64::new(-((m / self.clearance) * (v - vin) + sh) * h, 0.0);
            if k > 0 {
                a[(c, c - 2)] = c64::new(-up, 0.0);
                a[(mo, mo - 2)] = c64::new(-m, 0.0);
                a[(mo, c - 2)] = c64::new((v - vin) * up, 0.0);
            }
            if k + 1 < nc {
                a[(c, c + 2)] = c64::new(down, 0.0);
            }
        }
        let lu = a.partial_piv_lu();
        let x = lu.solve(&rhs);
        // d/dΩ: A x' = r' − A' x
        let mut d = rhs1.clone();
        for row in 0..2 * nc {
            let ax: c64 = (0..2 * nc).map(|col| a1[(row, col)] * x[(col, 0)]).sum();
            d[(row, 0)] -= ax;
        }
        let dx = lu.solve(&d);
        let scale = std::f64::consts::PI * r * l;
        let sum = |y: &faer::Mat<c64>| (0..nc).map(|k| y[(2 * k, 0)]).sum::<c64>() * scale;
        (sum(&x), sum(&dx))
    }

    /// The flow and the coefficients at spin `omega` and whirl frequency `whirl` (rad/s, its
    /// sign irrelevant: the coefficients hold the forward and the backward whirl at it).
    pub fn state_at(&self, omega: f64, whirl: f64) -> Result<LabyrinthState, String> {
        let flow = self.flow(omega)?;
        let nu = whirl.abs();
        let (k_direct, k_cross, c_cross, c_direct) = if nu > 1e-6 {
            let (fwd, _) = self.impedance(&flow, omega, nu);
            let (bwd, _) = self.impedance(&flow, omega, -nu);
            ((fwd + bwd).re / 2.0, -(fwd + bwd).im / 2.0, (fwd - bwd).re / (2.0 * nu), (fwd - bwd).im / (2.0 * nu))
        } else {
            let (h, dh) = self.impedance(&flow, omega, 0.0);
            (h.re, -h.im, dh.re, dh.im)
        };
        let leakage = flow.mass_flux * 2.0 * std::f64::consts::PI * (self.radius + 0.5 * self.clearance);
        let values = [k_direct, k_cross, c_direct, c_cross];
        if values.iter().any(|x| !x.is_finite()) {
            return Err("the cavities' perturbation system is singular at this speed: no coefficients".into());
        }
        Ok(LabyrinthState {
            flow,
            leakage,
            discharge: self.discharge_coefficient(),
            carry_over: self.carry_over(),
            whirl: nu,
            k_direct,
            k_cross,
            c_direct,
            c_cross,
        })
    }

    /// The flow and the coefficients at spin `omega` and synchronous whirl.
    pub fn state(&self, omega: f64) -> Result<LabyrinthState, String> {
        self.state_at(omega, omega)
    }
}

/// The error of a cache whose lock a panicking thread left poisoned.
fn poisoned<E>(_: E) -> String {
    "a labyrinth's cache was poisoned".into()
}

/// The root of `f` between `neg` (f ≤ 0) and `pos` (f ≥ 0) by the shared Illinois method, to
/// `tol` of the bracket's scale; an end where f vanishes is the root itself.
fn root(f: impl Fn(f64) -> f64, neg: f64, pos: f64, tol: f64) -> f64 {
    let (fneg, fpos) = (f(neg), f(pos));
    if fneg >= 0.0 {
        return neg;
    }
    if fpos <= 0.0 {
        return pos;
    }
    let scale = tol * (neg.abs() + pos.abs());
    let ((a, b), _) = crate::root::illinois(|x| Ok::<f64, std::convert::Infallible>(f(x)), (neg, fneg), (pos, fpos), |a, b| (a - b).abs() <= scale, 200)
        .unwrap_or_else(|e| match e {});
    // on an exact zero the method stops with it at one end
    let (fa, fb) = (f(a), f(b));
    if fa == 0.0 {
        a
    } else if fb == 0.0 {
        b
    } else {
        0.5 * (a + b)
    }
}

impl ConnectionLaw for LabyrinthSeal {
    fn name(&self) -> &'static str {
        "labyrinth seal"
    }

    fn whirl_dependent(&self) -> bool {
        self.at_whirl
    }

    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let whirl = if self.at_whirl { ctx.whirl.unwrap_or(ctx.spin) } else { ctx.spin };
        // a seal that cannot be computed is refused before any analysis (`check`)
        match self.state_at(ctx.spin, whirl) {
            Ok(s) => Coefficients::axisymmetric(s.k_direct, s.k_cross, s.c_direct, s.c_cross, 0.0, ctx.undamped),
            Err(_) => Coefficients::default(),
        }
    }

    fn check(&self, spin: f64) -> Result<(), String> {
        self.state(spin).map(|_| ())
    }

    fn computed_from(&self) -> Option<super::Geometry> {
        Some(super::Geometry::LabyrinthSeal)
    }

    fn labyrinth_state(&self, spin: f64) -> Option<Result<LabyrinthState, String>> {
        Some(self.state(spin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 16-tooth interlocking air seal (ROSS 3.1.0's labyrinth test case).
    pub(crate) fn interlocking() -> LabyrinthSeal {
        let gas = Gas { gas_constant: 8314.0 / 28.96807, gamma: 1.41, viscosity: 1.7746561138374613e-05, reference_temperature: 283.15, sutherland: 110.4 };
        LabyrinthSeal::new(0.0725, 3e-4, 16, (3.175e-3, 3.175e-3, 1.524e-4), Teeth::Interlocking, (308000.0, 94300.0, 283.15), 0.98, gas)
    }

    /// The flux found passes every tooth and brings the inlet's pressure to the outlet's; the
    /// swirl balances each cavity's momentum.
    #[test]
    fn the_flow_balances() {
        let s = interlocking();
        let w = 8000.0 * std::f64::consts::PI / 30.0;
        let f = s.flow(w).unwrap();
        assert!(!f.choked);
        assert!((f.pressure[16] / s.outlet_pressure - 1.0).abs() < 1e-9, "{}", f.pressure[16]);
        assert!(f.pressure.windows(2).all(|p| p[1] < p[0]));
        let (ar, as_) = s.wetted();
        for i in 1..16 {
            let mu = s.gas.viscosity_at(f.temperature[i]);
            let r = f.mass_flux * (f.swirl[i] - f.swirl[i - 1])
                - s.pitch * (ar * s.shear(f.density[i], mu, s.radius * w - f.swirl[i]) - as_ * s.shear(f.density[i], mu, f.swirl[i]));
            assert!(r.abs() < 1e-9 * f.mass_flux * s.radius * w, "{i}: {r}");
        }
    }

    /// dH/dΩ equals the impedance's central difference; H(−Ω) at −ω is H(Ω)'s mirror
    /// (conj(H(Ω)) at ω: the seal turned over), so k and c change sign with the spin.
    #[test]
    fn the_impedance_is_consistent() {
        let s = LabyrinthSeal { preswirl: 0.5, ..interlocking() };
        let w = 6000.0 * std::f64::consts::PI / 30.0;
        let f = s.flow(w).unwrap();
        let nu = 300.0;
        let (_, dh) = s.impedance(&f, w, nu);
        let e = 1e-3;
        let fd = (s.impedance(&f, w, nu + e).0 - s.impedance(&f, w, nu - e).0) / (2.0 * e);
        assert!((fd - dh).norm() < 1e-6 * dh.norm(), "{fd:?} {dh:?}");
        let fwd = s.state(w).unwrap();
        let back = s.state(-w).unwrap();
        assert!((back.k_direct - fwd.k_direct).abs() < 1e-9 * fwd.k_direct.abs(), "{back:?} {fwd:?}");
        assert!((back.k_cross + fwd.k_cross).abs() < 1e-9 * fwd.k_cross.abs());
        assert!((back.c_cross + fwd.c_cross).abs() < 1e-9 * fwd.c_cross.abs());
    }

    /// A rotor at rest with no inlet swirl has no swirl anywhere and no cross-coupling.
    #[test]
    fn at_rest_there_is_no_cross_coupling() {
        let s = interlocking();
        let st = s.state(0.0).unwrap();
        assert!(st.flow.swirl.iter().all(|v| *v == 0.0));
        // nor any stiffness: the flow through a tooth scales with its clearance, so that a
        // displaced rotor at rest changes no cavity's balance (the one-control-volume model has
        // no Lomakin effect); the damping is the cavities' storage of gas
        assert!(st.k_cross == 0.0 && st.c_cross == 0.0 && st.k_direct == 0.0 && st.c_direct > 0.0, "{st:?}");
    }

    /// A seal given through the library that cannot be computed is refused by `flow`, never a
    /// panic: γ = 1 (no gas passes a tooth at its critical ratio), a zero clearance, a tooth as
    /// wide as the pitch.
    #[test]
    fn an_impossible_seal_is_an_error() {
        let base = interlocking();
        let gamma = LabyrinthSeal { gas: Gas { gamma: 1.0, ..base.gas }, ..base.clone() };
        let closed = LabyrinthSeal { clearance: 0.0, ..base.clone() };
        let wide = LabyrinthSeal { tooth_width: base.pitch, ..base.clone() };
        for (s, needle) in [(gamma, "specific heats"), (closed, "clearance"), (wide, "less than the pitch")] {
            let e = s.flow(800.0).unwrap_err();
            assert!(e.contains(needle), "{e}");
        }
    }

    /// A seal whose outlet is far below the inlet chokes at its last tooth; its leakage is then
    /// independent of the outlet pressure.
    #[test]
    fn a_large_drop_chokes_the_last_tooth() {
        let s = LabyrinthSeal { teeth: 3, outlet_pressure: 20000.0, ..interlocking() };
        let f = s.flow(0.0).unwrap();
        assert!(f.choked, "{f:?}");
        let lower = LabyrinthSeal { outlet_pressure: 10000.0, ..s.clone() };
        assert!((lower.flow(0.0).unwrap().mass_flux / f.mass_flux - 1.0).abs() < 1e-9);
    }
}
