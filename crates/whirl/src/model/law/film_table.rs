//! The finite journal-bearing film as a table over the eccentricity ratio, computed once for
//! each length-to-diameter ratio and shared by every bearing of that ratio (theory manual
//! §3.4.2).
//!
//! For an isothermal incompressible film the Reynolds equation is linear in the speed and the
//! viscosity, so that in the frame of the line of centres the film's force, stiffness and
//! damping are
//!
//! `F = μ ω R³ L / c² · F̄(ε)`, `K = μ ω R³ L / c³ · K̄(ε)`, `C = μ R³ L / c³ · C̄(ε)`,
//! `p_max = μ ω R² / c² · p̄(ε)`,
//!
//! the barred functions depending on ε and L/D only (the design tables of Raimondi & Boyd and
//! Someya are these functions). The table holds them at the nodes `t_n = n Δt` of
//! `t = ln(ε/(1−ε))` ([`TABLE_STEP`]), each computed by [`super::reynolds`] on the grid the
//! convergence rule chooses (refined, both ways, until the force changes by less than
//! [`GRID_TOLERANCE`] and K and C by less than [`COEFFICIENT_TOLERANCE`] between two grids),
//! the first time a bearing needs it. Between nodes every quantity is the cubic through the four
//! nodes around (error of order Δt⁴, far below the grid's).

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, OnceLock};

use super::reynolds::{self, Film, FilmPoint, Grid};

/// The finite film's grid is refined until the film's force (its size and direction: the load
/// capacity and the attitude) changes by less than this (relative) from the grid half as fine:
/// with the scheme's second order, the finer grid is then within about a third of it of the
/// converged film.
pub const GRID_TOLERANCE: f64 = 2e-3;

/// The finite film's K and C are refined until they change by less than this (relative, in
/// norm) between two grids: near the rupture boundary and the thin film of a heavily loaded
/// bearing they converge more slowly than the force, so the change is about the remaining
/// error.
pub const COEFFICIENT_TOLERANCE: f64 = 1e-2;

/// The spacing of the table's nodes in `t = ln(ε/(1−ε))`.
pub const TABLE_STEP: f64 = 0.25;

/// The grid levels ([`grid`]): the first is only the coarse end of the first comparison.
pub(super) const FIRST_LEVEL: usize = 1;
pub(super) const LAST_LEVEL: usize = 6;

/// The reference film the table is computed for: D = 1 m, c = 1 m, μ = 1 Pa·s, ω = 1 rad/s
/// (any consistent set: only L/D matters).
fn reference(l_over_d: f64) -> Film {
    Film { radius: 0.5, length: l_over_d, clearance: 1.0, viscosity: 1.0 }
}

/// A node of the table: the reference film at one eccentricity ratio, journal turning x
/// towards y, on the grid the convergence rule chose.
#[derive(Clone, Debug)]
pub(super) struct Node {
    /// force, K, C and peak pressure of the reference film (journal at `(ε c, 0)`)
    pub point: FilmPoint,
    pub grid: Grid,
    /// the largest relative change from the grid half as fine
    pub change: f64,
}

/// The table of one L/D.
#[derive(Debug)]
pub(super) struct FilmTable {
    l_over_d: f64,
    nodes: Mutex<BTreeMap<i32, Node>>,
}

/// The tables computed so far in this process, by L/D.
pub(super) fn table(l_over_d: f64) -> Arc<FilmTable> {
    static TABLES: OnceLock<Mutex<HashMap<u64, Arc<FilmTable>>>> = OnceLock::new();
    let mut tables = TABLES.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    tables.entry(l_over_d.to_bits()).or_insert_with(|| Arc::new(FilmTable { l_over_d, nodes: Mutex::new(BTreeMap::new()) })).clone()
}

/// The grid at refinement level `l` of a bearing of length-to-diameter ratio `l_over_d`
/// ([`FilmTable::grid`]).
pub(super) fn grid(l: usize, l_over_d: f64) -> Grid {
    let circumferential = 24 << l;
    let square = (circumferential as f64 * l_over_d / (2.0 * std::f64::consts::TAU)).round() as usize;
    Grid { circumferential, axial: square.min(circumferential / 6).max(1 << l) }
}

/// `t = ln(ε/(1−ε))`.
pub(super) fn logit(eps: f64) -> f64 {
    (eps / (1.0 - eps)).ln()
}

/// The inverse of [`logit`].
pub(super) fn eps_of(t: f64) -> f64 {
    1.0 / (1.0 + (-t).exp())
}

/// The polynomial through `(xs, ys)` at x (Lagrange's form).
pub(super) fn lagrange(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    (0..xs.len()).map(|i| ys[i] * (0..xs.len()).filter(|&j| j != i).map(|j| (x - xs[j]) / (xs[i] - xs[j])).product::<f64>()).sum()
}

impl FilmTable {
    /// The grid at refinement level `l`: `24·2^l` cells around, and over the half length `2^l`,
    /// or cells twice as long as they are wide, whichever is more, up to a sixth of the cells
    /// around (a long bearing's cells then grow from the ends towards the mid-plane,
    /// [`super::reynolds`]); both double from level to level.
    pub fn grid(&self, l: usize) -> Grid {
        grid(l, self.l_over_d)
    }

    /// Node n (module docs): computed once, its grid refined from the coarsest until two grids
    /// agree (so that a node does not depend on which nodes were computed before it).
    pub fn node(&self, n: i32) -> Result<Node, String> {
        if let Ok(nodes) = self.nodes.lock()
            && let Some(node) = nodes.get(&n)
        {
            return Ok(node.clone());
        }
        let eps = eps_of(n as f64 * TABLE_STEP);
        let film = reference(self.l_over_d);
        let mut l = FIRST_LEVEL;
        let mut point = reynolds::solve(&film, self.grid(l), eps, 1.0)?;
        let node = loop {
            if l == LAST_LEVEL {
                return Err(format!(
                    "the finite film's grid did not converge to {GRID_TOLERANCE} at ε = {eps:.3} on {} × {} cells (the film is too thin)",
                    self.grid(l).circumferential,
                    self.grid(l).axial
                ));
            }
            l += 1;
            let next = reynolds::solve(&film, self.grid(l), eps, 1.0)?;
            let change = change(&point, &next);
            point = next;
            if change[0] < GRID_TOLERANCE && change[1] < COEFFICIENT_TOLERANCE {
                break Node { point, grid: self.grid(l), change: change[0].max(change[1]) };
            }
        };
        // computed outside the lock, so that parallel analyses fill the table together
        if let Ok(mut nodes) = self.nodes.lock() {
            nodes.insert(n, node.clone());
        }
        Ok(node)
    }
}

/// The largest relative change, between two grids' films at the same eccentricity, of the
/// force (its size and direction: the load capacity and the attitude), and of K and C (in norm).
pub(super) fn change(p0: &FilmPoint, p1: &FilmPoint) -> [f64; 2] {
    let dist = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt() / b.iter().map(|y| y * y).sum::<f64>().sqrt();
    let flat = |m: &[[f64; 2]; 2]| [m[0][0], m[0][1], m[1][0], m[1][1]];
    [dist(&p0.force, &p1.force), dist(&flat(&p0.k), &flat(&p1.k)).max(dist(&flat(&p0.c), &flat(&p1.c)))]
}
