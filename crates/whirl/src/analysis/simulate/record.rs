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
    /// the sample interval, the number of intervals and the duration they span
    pub ds: f64,
    pub samples: usize,
    duration: f64,
    /// the next sample's index
    next: usize,
    /// the recorded values at each sample written so far, row after row ([`Recorder::width`]
    /// values a row), and the friction work of each joint (`work_width` a row)
    rows: Vec<f64>,
    work_rows: Vec<f64>,
    work_width: Option<usize>,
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
        let width = 2 * (traced.len() + probes.len());
        Recorder {
            sys,
            traced,
            probes,
            ds: duration / samples as f64,
            samples,
            duration,
            next: 0,
            rows: Vec::with_capacity(width * (samples + 1)),
            work_rows: Vec::new(),
            work_width: None,
            time: Vec::with_capacity(samples + 1),
        }
    }

    /// The number of recorded values a sample: two per traced connection and per probe.
    pub fn width(&self) -> usize {
        2 * (self.traced.len() + self.probes.len())
    }

    /// The first traced connection's station i (the steady whirl's spin reference).
    pub fn first_traced_station(&self) -> Option<usize> {
        self.traced.first().map(|t| t.0)
    }

    /// The recorded quantities of a state `q`: each traced tilt (θx, θy), each probe's (x, y).
    pub fn values(&self, q: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.width());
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

    /// The time of the next sample, `k T / N` (rather than `k Δs`: a whole number of
    /// hundredths of a second prints as such, not with the round-off of `k` products).
    pub fn next_time(&self) -> f64 {
        self.next as f64 * self.duration / self.samples as f64
    }

    /// Write the next sample: its values ([`Recorder::width`] of them) and the work done so far
    /// by each joint (as many at every sample).
    pub fn push(&mut self, values: &[f64], work: &[f64]) {
        debug_assert_eq!(values.len(), self.width());
        let width = *self.work_width.get_or_insert(work.len());
        debug_assert_eq!(work.len(), width);
        if self.work_rows.capacity() == 0 && width > 0 {
            self.work_rows.reserve(width * (self.samples + 1));
        }
        self.time.push(self.next_time());
        self.rows.extend_from_slice(values);
        self.work_rows.extend_from_slice(work);
        self.next += 1;
    }

    /// Write the samples in `(t0, t1]` of a step from `(x0, d0, w0)` to `(x1, d1, w1)` (values,
    /// their rates, the work) by cubic Hermite interpolation (the work linearly).
    #[allow(clippy::too_many_arguments)]
    pub fn interpolate(&mut self, t0: f64, t1: f64, x0: &[f64], d0: &[f64], x1: &[f64], d1: &[f64], w0: &[f64], w1: &[f64]) {
        let h = t1 - t0;
        let (mut row, mut work) = (vec![0.0; x0.len()], vec![0.0; w0.len()]);
        while !self.done() && self.next_time() <= t1 + 1e-9 * self.ds {
            let s = ((self.next_time() - t0) / h).clamp(0.0, 1.0);
            let (h00, h10, h01, h11) = (2.0 * s.powi(3) - 3.0 * s * s + 1.0, s.powi(3) - 2.0 * s * s + s, -2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
            for (k, r) in row.iter_mut().enumerate() {
                *r = h00 * x0[k] + h10 * h * d0[k] + h01 * x1[k] + h11 * h * d1[k];
            }
            for (w, (a, b)) in work.iter_mut().zip(w0.iter().zip(w1)) {
                *w = a + s * (b - a);
            }
            self.push(&row, &work);
        }
    }

    /// Move the samples into the result: tilts, probes and friction work (joint names given).
    pub fn finish<'n>(self, out: &mut Simulation, joint_names: impl Iterator<Item = &'n str>) {
        let nt = self.traced.len();
        let rows = || self.rows.chunks_exact(self.width().max(1));
        out.interface_tilt = self.traced.iter().enumerate().map(|(k, t)| (t.2.clone(), rows().map(|r| [r[2 * k], r[2 * k + 1]]).collect())).collect();
        out.probes = self
            .probes
            .iter()
            .enumerate()
            .map(|(k, &s)| Probe { station: s, x: rows().map(|r| r[2 * nt + 2 * k]).collect(), y: rows().map(|r| r[2 * nt + 2 * k + 1]).collect() })
            .collect();
        let work_width = self.work_width.unwrap_or(0).max(1);
        out.friction_work =
            joint_names.enumerate().map(|(k, name)| (name.to_string(), self.work_rows.chunks_exact(work_width).map(|w| w[k]).collect())).collect();
        out.time = self.time;
    }
}
