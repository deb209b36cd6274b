//! Exact elimination of rigid ties: the reduction `q_full = T q` (theory manual §3.3).
//!
//! A tied node n moves with its group's master node m (the lowest node of the group) as a rigid
//! lever, `x_n = x_m + (z_n − z_m) sx_m`, `y_n = y_m + (z_n − z_m) sy_m`, `s_n = s_m`; a group tied
//! to ground (station 0) has no coordinates. Nodes that nothing touches (no element, disk,
//! connection or tie) get no coordinates either. Groups are found by union–find over nodes.

use crate::model::Model;

/// The reduction map of a model.
#[derive(Clone, Debug)]
pub struct Reduction {
    /// full coordinate `4·node + k` → reduced coordinates and coefficients (row of T)
    pub map: Vec<Vec<(usize, f64)>>,
    /// node and component (0 x, 1 y, 2 sx, 3 sy) that each reduced coordinate belongs to
    pub labels: Vec<(usize, usize)>,
}

fn find(p: &mut [usize], mut a: usize) -> usize {
    while p[a] != a {
        p[a] = p[p[a]];
        a = p[a];
    }
    a
}

/// Nodes that an element, disk, connection or tie touches.
fn touched_nodes(model: &Model) -> Vec<bool> {
    let mut touched = vec![false; model.nodes.len()];
    let mut touch = |s: usize| {
        if s != 0 {
            touched[model.node_of_station(s)] = true;
        }
    };
    model.disks.iter().for_each(|d| touch(d.station));
    model.connections.iter().for_each(|c| {
        touch(c.i);
        touch(c.j)
    });
    model.ties.iter().for_each(|t| {
        touch(t.i);
        touch(t.j)
    });
    for e in &model.elements {
        touched[e.left] = true;
        touched[e.right] = true;
    }
    touched
}

impl Reduction {
    /// The reduction of `model` (see the module docs).
    pub fn new(model: &Model) -> Reduction {
        let nn = model.nodes.len();
        let touched = touched_nodes(model);
        // union-find over nodes; index `nn` stands for ground
        let ground = nn;
        let mut parent: Vec<usize> = (0..=nn).collect();
        for t in &model.ties {
            let a = model.node_of_station(t.i);
            let b = if t.j == 0 { ground } else { model.node_of_station(t.j) };
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                // ground absorbs any group tied to it; otherwise the lower node is the master
                let (lo, hi) = if ra == ground || rb == ground { (ground, ra.min(rb)) } else { (ra.min(rb), ra.max(rb)) };
                parent[hi] = lo;
            }
        }
        let mut map = vec![Vec::new(); 4 * nn];
        let mut labels = Vec::new();
        let mut base = vec![usize::MAX; nn];
        for node in 0..nn {
            if !touched[node] {
                continue;
            }
            let root = find(&mut parent, node);
            if root == ground {
                continue;
            }
            if base[root] == usize::MAX {
                base[root] = labels.len();
                labels.extend((0..4).map(|k| (root, k)));
            }
            let b = base[root];
            let dz = model.nodes[node].z - model.nodes[root].z;
            for k in 0..4 {
                map[4 * node + k] = vec![(b + k, 1.0)];
            }
            if dz != 0.0 {
                map[4 * node].push((b + 2, dz));
                map[4 * node + 1].push((b + 3, dz));
            }
        }
        Reduction { map, labels }
    }

    /// Number of reduced coordinates.
    pub fn n(&self) -> usize {
        self.labels.len()
    }

    /// `T v`: a reduced vector expanded to the full node coordinates.
    pub fn expand(&self, v: &[f64]) -> Vec<f64> {
        self.map.iter().map(|row| row.iter().map(|&(r, t)| t * v[r]).sum()).collect()
    }

    /// `Tᵀ f`: a force over the full node coordinates projected onto the reduced ones (the
    /// generalized force that does the same virtual work).
    pub fn project(&self, f: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.n()];
        for (p, row) in self.map.iter().enumerate() {
            for &(r, t) in row {
                out[r] += t * f[p];
            }
        }
        out
    }
}
