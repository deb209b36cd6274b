//! Tabulated linear law: a full 4×4 K and C over `(x, y, θx, θy)`, each coefficient a constant
//! or a table versus speed (Jafri 2007, eq. 60: the Kxx … Kayay and Cxx … Cayay of a general
//! connection). Bearings use its translational 2×2 part (and may have mass coefficients `M`,
//! the fluid inertia of a bearing or seal: `f = K Δ + C Δ̇ + M Δ̈`), supports its diagonal.

use super::{Coefficients, ConnectionLaw, LinearContext};
use crate::model::connection::AXES;
use crate::model::table::SpeedTable;

/// Coefficients `K[a][b]`, `C[a][b]`, `M[a][b]` (a row, b column, over `x, y, θx, θy`); `None`
/// is zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tabulated {
    /// stiffness coefficients
    pub k: [[Option<SpeedTable>; 4]; 4],
    /// damping coefficients
    pub c: [[Option<SpeedTable>; 4]; 4],
    /// mass coefficients
    pub m: [[Option<SpeedTable>; 4]; 4],
}

impl Tabulated {
    /// A bearing with constant, isotropic, uncoupled stiffness `k` and damping `c` (SI).
    pub fn isotropic(k: f64, c: f64) -> Tabulated {
        let mut t = Tabulated::default();
        for a in 0..2 {
            t.k[a][a] = Some(SpeedTable::Constant(k));
            t.c[a][a] = Some(SpeedTable::Constant(c));
        }
        t
    }
}

impl ConnectionLaw for Tabulated {
    fn name(&self) -> &'static str {
        "table"
    }

    /// The coefficients at the speed and, for whirl tables, at the whirl frequency `|ctx.whirl|`
    /// (the synchronous one, equal to the speed, without one).
    fn linear(&self, ctx: &LinearContext) -> Coefficients {
        let cpm = ctx.whirl.map_or(ctx.rpm, |w| w.abs() * 30.0 / std::f64::consts::PI);
        let mut co = Coefficients::default();
        for a in 0..4 {
            for b in 0..4 {
                if let Some(t) = &self.k[a][b] {
                    co.k[a][b] = t.at_whirl(ctx.rpm, cpm);
                }
                if let Some(t) = self.c[a][b].as_ref().filter(|_| !ctx.undamped) {
                    co.c[a][b] = t.at_whirl(ctx.rpm, cpm);
                }
                if let Some(t) = &self.m[a][b] {
                    co.m[a][b] = t.at_whirl(ctx.rpm, cpm);
                }
            }
        }
        co
    }

    fn whirl_dependent(&self) -> bool {
        [&self.k, &self.c, &self.m].iter().any(|t| t.iter().flatten().flatten().any(SpeedTable::whirl_dependent))
    }

    fn has_mass(&self) -> bool {
        self.m.iter().flatten().any(|t| t.is_some())
    }

    fn tables(&self) -> Vec<(String, &SpeedTable)> {
        let mut out = Vec::new();
        for (mat, name) in [(&self.k, "k"), (&self.c, "c"), (&self.m, "m")] {
            for a in 0..4 {
                for b in 0..4 {
                    if let Some(t) = &mat[a][b] {
                        out.push((format!("{name}{}{}", AXES[a], AXES[b]), t));
                    }
                }
            }
        }
        out
    }
}
