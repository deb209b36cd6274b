//! Speed ranges as written on the command line and in study files.

pub use crate::units::MAX_RPM;

/// `START:STOP` → (START, STOP) in rpm, with 0 ≤ START < STOP ≤ [`MAX_RPM`].
pub fn parse_span(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("range '{s}' must be START:STOP in rpm with 0 ≤ START < STOP ≤ 1e7, e.g. 0:15000");
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if !(a >= 0.0 && b > a && b <= MAX_RPM) {
        return Err(bad());
    }
    Ok((a, b))
}

/// The most speeds a grid may have.
pub const MAX_SPEEDS: usize = 100_000;

/// `START:STOP:STEP` → speeds (STOP included when it falls on the grid within 1e-9), at most
/// [`MAX_SPEEDS`].
pub fn parse_range(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || format!("speed range '{s}' must be START:STOP:STEP in rpm, e.g. 0:10000:100");
    if parts.len() != 3 {
        return Err(bad());
    }
    let v: Vec<f64> = parts.iter().map(|p| p.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    let (a, b, h) = (v[0], v[1], v[2]);
    if !(h > 0.0) || !(b > a) || a < 0.0 || !(b <= MAX_RPM) {
        return Err(format!("speed range '{s}': need 0 ≤ START < STOP ≤ 1e7 rpm and STEP > 0"));
    }
    let count = (b - a) / h + 1e-9;
    if !(count < MAX_SPEEDS as f64) {
        return Err(format!("speed range '{s}' has more than {MAX_SPEEDS} speeds; use a larger STEP"));
    }
    let n = count.floor() as usize;
    let mut out: Vec<f64> = (0..=n).map(|k| a + k as f64 * h).collect();
    if (out[n] - b).abs() > 1e-9 * b.max(1.0) {
        out.push(b);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        assert_eq!(parse_range("0:1000:250").unwrap(), vec![0.0, 250.0, 500.0, 750.0, 1000.0]);
        assert_eq!(parse_range("0:1000:300").unwrap(), vec![0.0, 300.0, 600.0, 900.0, 1000.0]);
        assert!(parse_range("0:1000").is_err());
        assert!(parse_range("10:0:1").is_err());
        assert!(parse_range("0:10:-1").is_err());
        assert!(parse_range("0:1e300:1").is_err());
        assert!(parse_range("0:10:1e-300").is_err());
        assert_eq!(parse_span("0:15000").unwrap(), (0.0, 15000.0));
        assert!(parse_span("15000:0").is_err());
        assert!(parse_span("0-15000").is_err());
        assert!(parse_span("0:inf").is_err());
    }
}
