//! The geometry of a model: shafts, disks, stations, connections and ties, drawn to scale along
//! the rotor with exaggerated diameters.

use std::fmt::Write as _;

use crate::model::{ConnectionKind, Model};
use crate::units::Quantity;

use super::Svg;

/// Height (px) of the axis of the rotating shafts.
const ROTATING_AXIS: f64 = 210.0;
/// Height (px) of the axis of the non-rotating shafts (foundations, casings).
const FIXED_AXIS: f64 = 470.0;

/// Geometry of the model: each shaft's outline (rotating shafts above, non-rotating ones drawn
/// below them), disks, bearings and supports (springs), interfaces and connections, ties, and
/// station numbers, like the dissertation's Fig. 47–49.
pub fn geometry_svg(model: &Model) -> String {
    let (w, h) = (1000.0, 620.0);
    let mut svg = Svg::new(w, h);
    svg.text(w / 2.0, 26.0, if model.title.is_empty() { "model geometry" } else { &model.title }, 16.0, "middle", "black");
    let g = Layout::new(model, w);
    g.shafts(&mut svg);
    g.disks(&mut svg);
    g.stations(&mut svg);
    g.connections(&mut svg);
    g.ties(&mut svg);
    g.legend(&mut svg, h - 28.0);
    svg.finish()
}

/// Where a model's parts go on a geometry plot: its axial range, the scales and the axes.
struct Layout<'a> {
    model: &'a Model,
    /// SI value of one length unit of the model
    lu_si: f64,
    /// the axial range, in the model's length unit
    z0: f64,
    z1: f64,
    /// the plot's left and right edges (px)
    left: f64,
    right: f64,
    /// px per length unit along the rotor and across it
    sx: f64,
    sy: f64,
}

impl<'a> Layout<'a> {
    /// The layout of `model` on a plot `w` px wide.
    fn new(model: &'a Model, w: f64) -> Layout<'a> {
        let lu_si = model.units.to_si(Quantity::Length);
        let z0 = model.nodes.iter().map(|n| n.z).fold(f64::INFINITY, f64::min) / lu_si;
        let z1 = model.nodes.iter().map(|n| n.z).fold(f64::NEG_INFINITY, f64::max) / lu_si;
        let (left, right) = (80.0, w - 40.0);
        let sx = (right - left) / (z1 - z0).max(1e-12);
        // vertical scale: the largest diameter of the rotating parts spans 150 px; non-rotating
        // shafts (foundations, casings) are schematic and drawn at most 60 px thick
        let rotating_el = |e: &&crate::model::Element| model.shafts[e.shaft].spin_ratio != 0.0;
        let dmax = model
            .elements
            .iter()
            .filter(rotating_el)
            .map(|e| e.layer_od.max(e.od.0).max(e.od.1))
            .chain(model.disks.iter().filter_map(|d| d.od))
            .fold(0.0, f64::max)
            / lu_si;
        let sy = 150.0 / dmax.max(1e-12);
        Layout { model, lu_si, z0, z1, left, right, sx, sy }
    }

    /// Pixel x of the axial position `z` (SI).
    fn zpx(&self, z: f64) -> f64 {
        self.left + (z / self.lu_si - self.z0) * self.sx
    }

    /// Pixel y of the axis of shaft `shaft`.
    fn axis_of(&self, shaft: usize) -> f64 {
        if self.model.shafts[shaft].spin_ratio != 0.0 { ROTATING_AXIS } else { FIXED_AXIS }
    }

    /// Pixel x and axis y of station `station` (1-based).
    fn at_station(&self, station: usize) -> (f64, f64) {
        let node = &self.model.nodes[self.model.node_of_station(station)];
        (self.zpx(node.z), self.axis_of(node.shaft))
    }

    /// Each shaft's axis, the outline of its elements (and of their layers) and its name.
    fn shafts(&self, svg: &mut Svg) {
        let (model, lu_si, sy) = (self.model, self.lu_si, self.sy);
        let colors = ["#9ab7d9", "#e3b778", "#a5d6a7", "#ce93d8", "#80cbc4"];
        for (k, sh) in model.shafts.iter().enumerate() {
            let ax = self.axis_of(k);
            svg.line(self.left - 10.0, ax, self.right + 10.0, ax, "#999", 0.8, Some("12,3,2,3"));
            let col = colors[k % colors.len()];
            let cap = if sh.spin_ratio != 0.0 { f64::INFINITY } else { 30.0 };
            for e in model.elements.iter().filter(|e| e.shaft == k) {
                let (xa, xb) = (self.zpx(model.nodes[e.left].z), self.zpx(model.nodes[e.right].z));
                let (ra, rb) = ((e.od.0 / lu_si / 2.0 * sy).min(cap), (e.od.1 / lu_si / 2.0 * sy).min(cap));
                let pts = [(xa, ax - ra), (xb, ax - rb), (xb, ax + rb), (xa, ax + ra), (xa, ax - ra)];
                svg.polyline(&pts, "#333", 1.0, None);
                let _ = writeln!(
                    svg.body,
                    "<polygon points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{col}\" fill-opacity=\"0.55\"/>",
                    xa,
                    ax - ra,
                    xb,
                    ax - rb,
                    xb,
                    ax + rb,
                    xa,
                    ax + ra
                );
                if e.layer_od > e.od.0.max(e.od.1) {
                    let r = e.layer_od / lu_si / 2.0 * sy;
                    svg.rect(xa, ax - r, xb - xa, 2.0 * r, "none", "#555", 0.0);
                }
            }
            let same_axis_before = model.shafts[..k].iter().filter(|o| (o.spin_ratio != 0.0) == (sh.spin_ratio != 0.0)).count();
            svg.text(self.left - 8.0, ax - 4.0 + 13.0 * same_axis_before as f64, &sh.name, 11.0, "end", "#333");
        }
    }

    /// Each disk as a block of its diameter and width (a point-mass disk at a fixed size).
    fn disks(&self, svg: &mut Svg) {
        for d in &self.model.disks {
            let (x, ax) = self.at_station(d.station);
            let r = d.od.map(|o| o / self.lu_si / 2.0 * self.sy).unwrap_or(40.0);
            let hw = d.width.map(|wd| wd / self.lu_si / 2.0 * self.sx).unwrap_or(3.0);
            svg.rect(x - hw, ax - r, 2.0 * hw, 2.0 * r, "#555", "black", 0.6);
        }
    }

    /// A tick and the number of every station, above the rotating shafts and below the others.
    fn stations(&self, svg: &mut Svg) {
        let model = self.model;
        for (s0, &n) in model.station_node.iter().enumerate() {
            let node = &model.nodes[n];
            let ax = self.axis_of(node.shaft);
            let x = self.zpx(node.z);
            let below = if model.shafts[node.shaft].spin_ratio != 0.0 { -1.0 } else { 1.0 };
            let stack = (node.shaft % 2) as f64 * 12.0;
            let y = ax + below * (95.0 + stack);
            svg.line(x, ax - 3.0, x, ax + 3.0, "black", 1.0, None);
            svg.text(x, y, &format!("{}", s0 + 1), 10.0, "middle", "#222");
        }
    }

    /// Each connection, coloured by kind: a spring to the ground symbol, a spring between two
    /// axes, or two circles for stations on the same axis; labelled with its name.
    fn connections(&self, svg: &mut Svg) {
        for c in &self.model.connections {
            let (xi, ai) = self.at_station(c.i);
            let col = match c.kind {
                ConnectionKind::Bearing => "#c62828",
                ConnectionKind::Support => "#2e7d32",
                ConnectionKind::Interface => "#6a1b9a",
                ConnectionKind::Connection => "#ef6c00",
            };
            if c.j == 0 {
                let yb = ai + 75.0;
                spring(svg, xi, ai, yb, col);
                svg.line(xi - 9.0, yb, xi + 9.0, yb, "black", 1.5, None);
                for k in 0..4 {
                    let xx = xi - 9.0 + 6.0 * k as f64;
                    svg.line(xx, yb, xx - 4.0, yb + 5.0, "black", 1.0, None);
                }
            } else {
                let (xj, aj) = self.at_station(c.j);
                if (ai - aj).abs() > 1.0 {
                    spring(svg, xi, ai, aj, col);
                } else {
                    svg.circle(xi, ai, 5.0, col, "black");
                    svg.circle(xj, aj, 5.0, "none", col);
                }
            }
            svg.text(xi + 7.0, ai + if c.j == 0 { 55.0 } else { -12.0 }, &c.name, 10.0, "start", col);
        }
    }

    /// A black square at the first station of each rigid tie.
    fn ties(&self, svg: &mut Svg) {
        for t in &self.model.ties {
            let (xi, ai) = self.at_station(t.i);
            svg.rect(xi - 3.5, ai - 3.5, 7.0, 7.0, "black", "black", 1.0);
        }
    }

    /// The legend of the connections' colours and the axial range and scale, on the line `ly`.
    fn legend(&self, svg: &mut Svg, ly: f64) {
        let items = [("bearing", "#c62828"), ("support", "#2e7d32"), ("interface", "#6a1b9a"), ("4×4 connection", "#ef6c00"), ("■ rigid tie", "black")];
        let mut x = self.left;
        for (lab, col) in items {
            svg.line(x, ly - 4.0, x + 20.0, ly - 4.0, col, 2.5, None);
            svg.text(x + 24.0, ly, lab, 12.0, "start", "black");
            x += 40.0 + 7.5 * lab.len() as f64;
        }
        let lu = self.model.units.label(Quantity::Length);
        let (z0, z1) = (self.z0, self.z1);
        svg.text(self.right, ly, &format!("axial {z0:.3}–{z1:.3} {lu}; diameters exaggerated ×{:.1}", self.sy / self.sx), 11.0, "end", "#444");
    }
}

/// A zigzag spring at `x` from `ya` to `yb`.
fn spring(svg: &mut Svg, x: f64, ya: f64, yb: f64, col: &str) {
    let n = 8;
    let mut pts = vec![(x, ya)];
    for k in 1..n {
        let t = k as f64 / n as f64;
        pts.push((x + if k % 2 == 0 { -5.0 } else { 5.0 }, ya + t * (yb - ya)));
    }
    pts.push((x, yb));
    svg.polyline(&pts, col, 1.4, None);
}
