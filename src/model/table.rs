//! Coefficient tables versus speed.
//!
//! A coefficient is either a constant or a table of values at strictly increasing speeds (rpm).
//! Between table speeds it is interpolated **linearly in rpm** (XLTRC's and ROSS's default).
//! Outside the table the connection's policy decides: `Extrapolation::Error` (the default)
//! refuses the speed, `Extrapolation::Hold` holds the end value and the analysis reports that it
//! did so. A table is never extrapolated linearly.

use serde::Serialize;

/// What to do at a speed outside a coefficient table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Extrapolation {
    /// refuse the speed (the default)
    Error,
    /// hold the end value and say so
    Hold,
}

/// A coefficient as a function of speed (SI value; speeds in rpm).
#[derive(Clone, Debug, PartialEq)]
pub enum SpeedTable {
    /// the same value at every speed
    Constant(f64),
    /// values at strictly increasing speeds, linear in rpm between them
    Table {
        /// the speeds, rpm
        speeds_rpm: Vec<f64>,
        /// the value at each speed, SI
        values: Vec<f64>,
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
    /// Value at `rpm`, with end values held outside the table (the caller checks coverage).
    pub fn at(&self, rpm: f64) -> f64 {
        match self {
            SpeedTable::Constant(v) => *v,
            SpeedTable::Table { speeds_rpm: s, values: v } => {
                let n = s.len();
                if rpm <= s[0] {
                    return v[0];
                }
                if rpm >= s[n - 1] {
                    return v[n - 1];
                }
                // first index with s[k] > rpm
                let k = s.partition_point(|&x| x <= rpm);
                let t = (rpm - s[k - 1]) / (s[k] - s[k - 1]);
                v[k - 1] + t * (v[k] - v[k - 1])
            }
        }
    }

    /// Whether `rpm` is inside the table (constants cover every speed).
    pub fn coverage(&self, rpm: f64) -> Coverage {
        match self {
            SpeedTable::Constant(_) => Coverage::Inside,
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
        match self {
            SpeedTable::Constant(_) => None,
            SpeedTable::Table { speeds_rpm: s, .. } => Some((s[0], s[s.len() - 1])),
        }
    }

    /// The same table with every value multiplied by `f`.
    pub fn scaled(&self, f: f64) -> SpeedTable {
        match self {
            SpeedTable::Constant(v) => SpeedTable::Constant(v * f),
            SpeedTable::Table { speeds_rpm, values } => SpeedTable::Table { speeds_rpm: speeds_rpm.clone(), values: values.iter().map(|v| v * f).collect() },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_points_and_held_outside() {
        let t = SpeedTable::Table { speeds_rpm: vec![0.0, 2000.0, 4000.0], values: vec![5.6, 5.7, 5.3] };
        assert_eq!(t.at(0.0), 5.6);
        assert!((t.at(1000.0) - 5.65).abs() < 1e-12);
        assert!((t.at(3000.0) - 5.5).abs() < 1e-12);
        assert_eq!(t.at(4000.0), 5.3);
        assert_eq!(t.at(9000.0), 5.3);
        assert_eq!(t.coverage(9000.0), Coverage::Above);
        assert_eq!(t.coverage(-1.0), Coverage::Below);
        assert_eq!(t.coverage(2000.0), Coverage::Inside);
    }
}
