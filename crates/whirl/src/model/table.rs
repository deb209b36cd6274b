//! Coefficient tables versus speed.
//!
//! A coefficient is either a constant or a table of values at strictly increasing speeds (rpm).
//! Between table speeds it is interpolated **linearly in rpm** (XLTRC's default) or, with the
//! connection's `interpolation = "pchip"`, by the shape-preserving piecewise cubic Hermite
//! polynomial of Fritsch & Carlson (1980) (ROSS's default; two points give the straight line).
//! Outside the table the connection's policy decides: `Extrapolation::Error` (the default)
//! refuses the speed, `Extrapolation::Hold` holds the end value, `Extrapolation::Linear`
//! continues the end slope (ROSS's behaviour); the analysis reports a held or extended table.
//!
//! A coefficient may also depend on the **whirl frequency** of the motion (a seal's or a
//! tilting-pad bearing's, reduced from its frequency response): [`SpeedTable::Whirl`], a table
//! over whirl frequencies (cpm) whose every column is a table versus speed (or a constant). It is
//! interpolated along the speed first, then along the whirl frequency, each with the
//! connection's interpolation, as ROSS's `BearingCoefficient` does; without a whirl frequency
//! (the synchronous response, the base pencil of an eigen-analysis) it is read at the
//! synchronous whirl, frequency = speed. The linear analyses iterate each mode on its own
//! frequency (theory manual §5.3).

use serde::Serialize;

/// What to do at a speed outside a coefficient table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Extrapolation {
    /// refuse the speed (the default)
    Error,
    /// hold the end value and say so
    Hold,
    /// continue the table's end slope and say so
    Linear,
}

/// How a table is interpolated between its speeds (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// linear in rpm
    #[default]
    Linear,
    /// the shape-preserving piecewise cubic Hermite polynomial (PCHIP)
    Pchip,
}

/// A coefficient as a function of speed (SI value; speeds in rpm).
#[derive(Clone, Debug, PartialEq)]
pub enum SpeedTable {
    /// the same value at every speed
    Constant(f64),
    /// values at strictly increasing speeds ([`SpeedTable::table`])
    Table {
        /// the speeds, rpm
        speeds_rpm: Vec<f64>,
        /// the value at each speed, SI
        values: Vec<f64>,
        /// the derivative at each speed, per rpm, of a PCHIP table (empty: linear)
        slopes: Vec<f64>,
        /// outside the speeds, the end slope continues (else the end value holds)
        extend: bool,
    },
    /// values over whirl frequencies (module docs)
    Whirl {
        /// the whirl frequencies, cpm, strictly increasing
        frequencies_cpm: Vec<f64>,
        /// the coefficient versus speed at each whirl frequency (all with the same speeds)
        columns: Vec<SpeedTable>,
        /// how it is interpolated between the frequencies
        interpolation: Interpolation,
        /// outside the frequencies, the end slope continues (else the end value holds)
        extend: bool,
    },
}

/// Whether a speed lies inside, below or above a table's range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// inside the table's range (or a constant)
    Inside,
    /// below its first speed
    Below,
    /// above its last speed
    Above,
}

impl SpeedTable {
    /// A table of `values` at the strictly increasing `speeds_rpm`, interpolated as asked and,
    /// when `extend`, extrapolated along its end slopes.
    pub fn table(speeds_rpm: Vec<f64>, values: Vec<f64>, interpolation: Interpolation, extend: bool) -> SpeedTable {
        let slopes = match interpolation {
            Interpolation::Pchip if speeds_rpm.len() >= 2 => pchip_slopes(&speeds_rpm, &values),
            _ => Vec::new(),
        };
        SpeedTable::Table { speeds_rpm, values, slopes, extend }
    }

    /// A coefficient over whirl frequencies `frequencies_cpm` (strictly increasing, finite, at
    /// least one), each column its table versus speed (one a frequency, all constants or all on
    /// the same speeds).
    pub fn whirl(frequencies_cpm: Vec<f64>, columns: Vec<SpeedTable>, interpolation: Interpolation, extend: bool) -> crate::Result<SpeedTable> {
        let bad = |why: &str| Err(crate::Error::invalid("whirl table", format!("{} frequencies, {} columns", frequencies_cpm.len(), columns.len()), why));
        if frequencies_cpm.is_empty() || columns.len() != frequencies_cpm.len() {
            return bad("at least one whirl frequency and one column of values a frequency");
        }
        if !frequencies_cpm.iter().all(|f| f.is_finite()) || frequencies_cpm.windows(2).any(|w| !(w[1] > w[0])) {
            return bad("finite, strictly increasing whirl frequencies");
        }
        if columns.iter().any(|c| c.whirl_dependent() || c.speeds() != columns[0].speeds()) {
            return bad("columns versus speed on the same speeds (or all constants)");
        }
        Ok(SpeedTable::Whirl { frequencies_cpm, columns, interpolation, extend })
    }

    /// Value at `rpm` and whirl frequency `whirl_cpm` (only a [`SpeedTable::Whirl`] depends on
    /// it): along the speed first, then along the whirl frequency.
    pub fn at_whirl(&self, rpm: f64, whirl_cpm: f64) -> f64 {
        match self {
            SpeedTable::Whirl { frequencies_cpm, columns, interpolation, extend } => {
                let values = columns.iter().map(|c| c.at(rpm)).collect();
                SpeedTable::table(frequencies_cpm.clone(), values, *interpolation, *extend).at(whirl_cpm)
            }
            _ => self.at(rpm),
        }
    }

    /// The whirl frequencies of a whirl table, cpm (`None` for any other).
    pub fn whirl_range(&self) -> Option<(f64, f64)> {
        match self {
            SpeedTable::Whirl { frequencies_cpm: f, .. } => Some((f[0], f[f.len() - 1])),
            _ => None,
        }
    }

    /// Whether the value depends on the whirl frequency.
    pub fn whirl_dependent(&self) -> bool {
        matches!(self, SpeedTable::Whirl { .. })
    }

    /// The table's speeds, `None` for a constant (and a whirl table whose columns are constants).
    pub fn speeds(&self) -> Option<&[f64]> {
        match self {
            SpeedTable::Constant(_) => None,
            SpeedTable::Table { speeds_rpm, .. } => Some(speeds_rpm),
            SpeedTable::Whirl { columns, .. } => columns[0].speeds(),
        }
    }

    /// Value at `rpm`; outside the table the end value, or the end slope continued for a table
    /// that extends (the caller checks coverage against the connection's policy). A whirl table
    /// is read at the synchronous whirl, `whirl_cpm = rpm`.
    pub fn at(&self, rpm: f64) -> f64 {
        match self {
            SpeedTable::Constant(v) => *v,
            SpeedTable::Whirl { .. } => self.at_whirl(rpm, rpm),
            SpeedTable::Table { speeds_rpm: s, values: v, slopes: d, extend } => {
                let n = s.len();
                if n == 1 {
                    return v[0];
                }
                let end_slope = |k: usize, k2: usize| if d.is_empty() { (v[k2] - v[k]) / (s[k2] - s[k]) } else { d[k] };
                if rpm <= s[0] {
                    return if *extend { v[0] + (rpm - s[0]) * end_slope(0, 1) } else { v[0] };
                }
                if rpm >= s[n - 1] {
                    return if *extend { v[n - 1] + (rpm - s[n - 1]) * end_slope(n - 1, n - 2) } else { v[n - 1] };
                }
                // first index with s[k] > rpm
                let k = s.partition_point(|&x| x <= rpm);
                let h = s[k] - s[k - 1];
                let t = (rpm - s[k - 1]) / h;
                if d.is_empty() {
                    return v[k - 1] + t * (v[k] - v[k - 1]);
                }
                // the cubic Hermite basis on [s_{k−1}, s_k]
                let (t2, t3) = (t * t, t * t * t);
                (2.0 * t3 - 3.0 * t2 + 1.0) * v[k - 1] + (t3 - 2.0 * t2 + t) * h * d[k - 1] + (-2.0 * t3 + 3.0 * t2) * v[k] + (t3 - t2) * h * d[k]
            }
        }
    }

    /// Whether `rpm` is inside the table (constants cover every speed).
    pub fn coverage(&self, rpm: f64) -> Coverage {
        match self {
            SpeedTable::Constant(_) => Coverage::Inside,
            SpeedTable::Whirl { columns, .. } => columns[0].coverage(rpm),
            SpeedTable::Table { speeds_rpm: s, .. } => {
                if rpm < s[0] {
                    Coverage::Below
                } else if rpm > s[s.len() - 1] {
                    Coverage::Above
                } else {
                    Coverage::Inside
                }
            }
        }
    }

    /// Speed range of the table, `None` for a constant.
    pub fn range(&self) -> Option<(f64, f64)> {
        self.speeds().map(|s| (s[0], s[s.len() - 1]))
    }

    /// The same table with every value multiplied by `f`.
    pub fn scaled(&self, f: f64) -> SpeedTable {
        match self {
            SpeedTable::Constant(v) => SpeedTable::Constant(v * f),
            SpeedTable::Table { speeds_rpm, values, slopes, extend } => SpeedTable::Table {
                speeds_rpm: speeds_rpm.clone(),
                values: values.iter().map(|v| v * f).collect(),
                slopes: slopes.iter().map(|v| v * f).collect(),
                extend: *extend,
            },
            SpeedTable::Whirl { frequencies_cpm, columns, interpolation, extend } => SpeedTable::Whirl {
                frequencies_cpm: frequencies_cpm.clone(),
                columns: columns.iter().map(|c| c.scaled(f)).collect(),
                interpolation: *interpolation,
                extend: *extend,
            },
        }
    }
}

/// PCHIP's derivatives at the knots (Fritsch & Carlson 1980, with Fritsch & Butland's weighted
/// harmonic mean and the shape-preserving three-point end formula, as SciPy's
/// `PchipInterpolator`): zero where the secants change sign, else
/// `(w₁ + w₂)/d_k = w₁/δ_{k−1} + w₂/δ_k` with `w₁ = 2h_k + h_{k−1}`, `w₂ = h_k + 2h_{k−1}`.
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let m: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    if n == 2 {
        return vec![m[0], m[0]];
    }
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        if m[k - 1] * m[k] > 0.0 {
            let (w1, w2) = (2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]);
            d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
        }
    }
    let edge = |h0: f64, h1: f64, m0: f64, m1: f64| {
        let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
        if d.signum() != m0.signum() || m0 == 0.0 {
            0.0
        } else if m0.signum() != m1.signum() && d.abs() > 3.0 * m0.abs() {
            3.0 * m0
        } else {
            d
        }
    };
    d[0] = edge(h[0], h[1], m[0], m[1]);
    d[n - 1] = edge(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_points_and_held_outside() {
        let t = SpeedTable::table(vec![0.0, 2000.0, 4000.0], vec![5.6, 5.7, 5.3], Interpolation::Linear, false);
        assert_eq!(t.at(0.0), 5.6);
        assert!((t.at(1000.0) - 5.65).abs() < 1e-12);
        assert!((t.at(3000.0) - 5.5).abs() < 1e-12);
        assert_eq!(t.at(4000.0), 5.3);
        assert_eq!(t.at(9000.0), 5.3);
        assert_eq!(t.coverage(9000.0), Coverage::Above);
        assert_eq!(t.coverage(-1.0), Coverage::Below);
        assert_eq!(t.coverage(2000.0), Coverage::Inside);
    }

    /// PCHIP against SciPy 1.x `PchipInterpolator(x, y, extrapolate=True)` at the same points
    /// (values printed by SciPy), linear end extrapolation along its end derivatives.
    #[test]
    fn pchip_equals_scipy() {
        let t = SpeedTable::table(vec![0.0, 1000.0, 2500.0, 3000.0, 5000.0], vec![1.0, 3.0, 2.5, 2.6, 7.0], Interpolation::Pchip, true);
        for (x, want) in [(500.0, 2.3666666666666667), (1800.0, 2.725037037037037), (2700.0, 2.5201142857142855), (4100.0, 4.164357142857143), (5000.0, 7.0)] {
            assert!((t.at(x) - want).abs() < 1e-13, "{x}: {} against {want}", t.at(x));
        }
        let SpeedTable::Table { slopes, .. } = &t else { unreachable!() };
        for (d, want) in slopes.iter().zip([0.0029333333333333334, 0.0, 0.0, 0.00031428571428571454, 0.0038000000000000004]) {
            assert!((d - want).abs() < 1e-15);
        }
        assert!((t.at(6000.0) - (7.0 + 1000.0 * 0.0038)).abs() < 1e-12);
        assert!((t.at(-100.0) - (1.0 - 100.0 * 0.0029333333333333334)).abs() < 1e-12);
        // two points: the straight line, extended
        let l = SpeedTable::table(vec![0.0, 100.0], vec![1.0, 2.0], Interpolation::Pchip, true);
        assert!((l.at(50.0) - 1.5).abs() < 1e-15 && (l.at(200.0) - 3.0).abs() < 1e-15);
    }

    /// A whirl table of a function bilinear in speed and frequency is read exactly by linear
    /// interpolation on both axes, and at the synchronous whirl without one.
    #[test]
    fn whirl_table_is_interpolated_on_both_axes() {
        let f = |rpm: f64, cpm: f64| 1.0 + 2e-3 * rpm + 3e-4 * cpm + 1e-7 * rpm * cpm;
        let (speeds, freqs) = (vec![0.0, 1000.0, 3000.0], vec![500.0, 2000.0, 6000.0, 9000.0]);
        let columns =
            freqs.iter().map(|&w| SpeedTable::table(speeds.clone(), speeds.iter().map(|&s| f(s, w)).collect(), Interpolation::Linear, true)).collect();
        let t = SpeedTable::whirl(freqs.clone(), columns, Interpolation::Linear, true).unwrap();
        for (rpm, cpm) in [(200.0, 800.0), (2500.0, 7000.0), (3500.0, 100.0), (1000.0, 9500.0)] {
            assert!((t.at_whirl(rpm, cpm) - f(rpm, cpm)).abs() < 1e-12 * f(rpm, cpm), "{rpm} {cpm}");
        }
        assert!((t.at(1500.0) - f(1500.0, 1500.0)).abs() < 1e-12);
        assert!(t.whirl_dependent() && !SpeedTable::Constant(1.0).whirl_dependent());
        assert_eq!(t.range(), Some((0.0, 3000.0)));
        assert!((t.scaled(2.0).at_whirl(200.0, 800.0) - 2.0 * f(200.0, 800.0)).abs() < 1e-12);
        assert_eq!(t.whirl_range(), Some((500.0, 9000.0)));
        // what the constructor refuses
        assert!(SpeedTable::whirl(vec![], vec![], Interpolation::Linear, true).is_err());
        assert!(SpeedTable::whirl(vec![1.0, 1.0], vec![SpeedTable::Constant(1.0); 2], Interpolation::Linear, true).is_err());
        let mixed = vec![SpeedTable::Constant(1.0), SpeedTable::table(vec![0.0, 1.0], vec![1.0, 2.0], Interpolation::Linear, false)];
        assert!(SpeedTable::whirl(vec![1.0, 2.0], mixed, Interpolation::Linear, true).is_err());
    }
}
