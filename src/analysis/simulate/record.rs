//! What a run records: the relative tilt across every interface (and every other friction
//! connection), the probes' x and y, and the friction work, on a uniform grid of samples.
//!
//! Between the steps of the generalized-α rule the samples are interpolated by cubic Hermite
//! polynomials from the displacements and velocities at the step ends (the work linearly), so
//! that spectra see uniform samples whatever the steps were; the exact method writes them at
//! the grid itself.

use super::{Probe, Simulation};
use crate::assembly::System;
use crate::model::ConnectionKind;

/// The recorded quantities of a run (module docs).
pub(super) struct Recorder<'a> {
    sys: &'a System,
    /// the traced connections (stations i, j) and their names
    traced: Vec<(usize, usize, String)>,
    probes: Vec<usize>,
    /// the sample interval and the number of intervals
    pub ds: f64,
    pub samples: usize,
    /// the next sample's index
    next: usize,
    /// the recorded values at each sample written so far
    rows: Vec<Vec<f64>>,
    work_rows: Vec<Vec<f64>>,
    pub time: Vec<f64>,
}

impl<'a> Recorder<'a> {
    /// The recorder of a run over `duration` with samples `ds` apart (`samples` intervals);
    /// `probes` empty records the disks (else the interfaces' first stations, else mid-model).
    pub fn new(sys: &'a System, full: &crate::model::Model, probes: &[usize], duration: f64, samples: usize) -> Recorder<'a> {
        let traced: Vec<(usize, usize, String)> = full
            .connections
            .iter()
            .filter(|c| c.kind == ConnectionKind::Interface || c.law.amplitude_dependent())
            .map(|c| (c.i, c.j, c.name.clone()))
            .collect();
        let probes: Vec<usize> = if !probes.is_empty() {
            probes.to_vec()
        } else {
            let mut p: Vec<usize> = full.disks.iter().map(|d| d.station).collect();
            if p.is_empty() {
                p = traced.iter().map(|t| t.0).filter(|&s| s != 0).collect();
            }
            if p.is_empty() {
                p.push(full.n_stations().div_ceil(2));
            }
            p.sort_unstable();
            p.dedup();
            p
        };
        Recorder { sys, traced, probes, ds: duration / samples as f64, samples, next: 0, rows: Vec::new(), work_rows: Vec::new(), time: Vec::new() }
    }

    /// The first traced connection's station i (the steady whirl's spin reference).
    pub fn first_traced_station(&self) -> Option<usize> {
        self.traced.first().map(|t| t.0)
    }

    /// The recorded quantities of a state `q`: each traced tilt (θx, θy), each probe's (x, y).
    pub fn values(&self, q: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(2 * (self.traced.len() + self.probes.len()));
        for (i, j, _) in &self.traced {
            let d = self.sys.relative(q, *i, *j);
            out.extend([d[2], d[3]]);
        }
        for &s in &self.probes {
            let d = self.sys.relative(q, s, 0);
            out.extend([d[0], d[1]]);
        }
        out
    }

    /// Whether every sample has been written.
    pub fn done(&self) -> bool {
        self.next > self.samples
    }

    /// The time of the next sample.
    pub fn next_time(&self) -> f64 {
        self.next as f64 * self.ds
    }

    /// Write the next sample: its values and the work done so far.
    pub fn push(&mut self, values: Vec<f64>, work: Vec<f64>) {
        self.time.push(self.next_time());
        self.rows.push(values);
        self.work_rows.push(work);
        self.next += 1;
    }

    /// Write the samples in `(t0, t1]` of a step from `(x0, d0, w0)` to `(x1, d1, w1)` (values,
    /// their rates, the work) by cubic Hermite interpolation (the work linearly).
    #[allow(clippy::too_many_arguments)]
    pub fn interpolate(&mut self, t0: f64, t1: f64, x0: &[f64], d0: &[f64], x1: &[f64], d1: &[f64], w0: &[f64], w1: &[f64]) {
        let h = t1 - t0;
        while !self.done() && self.next_time() <= t1 + 1e-9 * self.ds {
            let s = ((self.next_time() - t0) / h).clamp(0.0, 1.0);
            let (h00, h10, h01, h11) = (2.0 * s.powi(3) - 3.0 * s * s + 1.0, s.powi(3) - 2.0 * s * s + s, -2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
            let row = (0..x0.len()).map(|k| h00 * x0[k] + h10 * h * d0[k] + h01 * x1[k] + h11 * h * d1[k]).collect();
            let work = w0.iter().zip(w1).map(|(a, b)| a + s * (b - a)).collect();
            self.push(row, work);
        }
    }

    /// Move the samples into the result: tilts, probes and friction work (joint names given).
    pub fn finish<'n>(self, out: &mut Simulation, joint_names: impl Iterator<Item = &'n str>) {
        let nt = self.traced.len();
        let rows = &self.rows;
        out.interface_tilt = self.traced.iter().enumerate().map(|(k, t)| (t.2.clone(), rows.iter().map(|r| [r[2 * k], r[2 * k + 1]]).collect())).collect();
        out.probes = self
            .probes
            .iter()
            .enumerate()
            .map(|(k, &s)| Probe { station: s, x: rows.iter().map(|r| r[2 * nt + 2 * k]).collect(), y: rows.iter().map(|r| r[2 * nt + 2 * k + 1]).collect() })
            .collect();
        out.friction_work = joint_names.enumerate().map(|(k, name)| (name.to_string(), self.work_rows.iter().map(|w| w[k]).collect())).collect();
        out.time = self.time;
    }
}
