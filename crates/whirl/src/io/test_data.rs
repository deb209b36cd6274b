//! Measured traces in a CSV file: a header row naming the columns, the first `time` (s) or
//! `frequency` (Hz), then one column per signal; a value per column on every following row,
//! separated by commas. Blank lines and lines starting with `#` are skipped. Errors name the
//! file, the row (its line) and the column.

use std::path::Path;

use super::source::SourceMap;
use crate::analysis::simulate::Simulation;
use crate::error::InputError;
use crate::units::UnitSystem;

/// What the first column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// `time`, s
    Time,
    /// `frequency`, Hz
    Frequency,
}

/// The columns of a test-data file.
#[derive(Clone, Debug)]
pub struct Traces {
    /// what the first column is
    pub axis: Axis,
    /// its values, strictly increasing
    pub x: Vec<f64>,
    /// the signals' names, as in the header
    pub names: Vec<String>,
    /// the signals, one per name, each as long as `x`
    pub columns: Vec<Vec<f64>>,
}

impl Traces {
    /// The signal called `name`, or an error listing the names there are.
    pub fn signal(&self, name: &str) -> Result<&[f64], String> {
        match self.names.iter().position(|n| n == name) {
            Some(k) => Ok(&self.columns[k]),
            None => Err(format!("no signal \"{name}\" in the file; its signals are {}", self.names.join(", "))),
        }
    }

    /// The sampling interval of a time record, checked uniform (every step within 1e-6 of the
    /// mean relative to it; spectra and filters need it), or what is wrong with it.
    pub fn sample_interval(&self) -> Result<f64, String> {
        if self.axis != Axis::Time {
            return Err("the file's first column is frequency; a time record (first column `time`, s) is needed".into());
        }
        let n = self.x.len();
        let dt = (self.x[n - 1] - self.x[0]) / (n - 1) as f64;
        if let Some(i) = (1..n).find(|&i| ((self.x[i] - self.x[i - 1]) - dt).abs() > 1e-6 * dt) {
            return Err(format!(
                "the time column is not uniformly sampled: from {} to {} s is a step of {} s against the mean {dt} s (row {} of the data); resample the record",
                self.x[i - 1],
                self.x[i],
                self.x[i] - self.x[i - 1],
                i + 1
            ));
        }
        Ok(dt)
    }
}

/// Read a test-data file (module docs).
pub fn load_traces(path: &Path) -> Result<Traces, InputError> {
    parse_traces(path, &super::read_text_up_to(path, "test-data file", super::MAX_DATA_BYTES)?)
}

/// Parse a test-data file's text (`path` names it in errors).
pub fn parse_traces(path: &Path, text: &str) -> Result<Traces, InputError> {
    let map = SourceMap::new(path, text);
    // (byte offset of the line, the line) of every line that is not blank or a comment
    let mut offset = 0;
    let mut rows = Vec::new();
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        if !body.trim().is_empty() && !body.trim_start().starts_with('#') {
            rows.push((offset, body));
        }
        offset += line.len();
    }
    let Some(&(head_at, head)) = rows.first() else {
        return Err(map.whole("the file has no header row; the first row names the columns: time (s) or frequency (Hz), then the signals"));
    };
    let fields = |at: usize, line: &str| -> Vec<(usize, String)> {
        let mut out = Vec::new();
        let mut start = 0;
        for part in line.split(',') {
            let lead = part.len() - part.trim_start().len();
            out.push((at + start + lead, part.trim().to_string()));
            start += part.len() + 1;
        }
        out
    };
    let header = fields(head_at, head);
    let axis = match header[0].1.to_ascii_lowercase().as_str() {
        "time" => Axis::Time,
        "frequency" => Axis::Frequency,
        other => {
            return Err(map.error(header[0].0, format!("the first column is \"{other}\"; it must be time (s) or frequency (Hz)")));
        }
    };
    if header.len() < 2 {
        return Err(map.error(head_at, "the header names no signal; after the first column come the signals' names"));
    }
    let names: Vec<String> = header[1..].iter().map(|(_, n)| n.clone()).collect();
    for (k, (at, name)) in header.iter().enumerate().skip(1) {
        if name.is_empty() {
            return Err(map.error(*at, format!("column {} has no name", k + 1)));
        }
        if header[1..k].iter().any(|(_, n)| n == name) {
            return Err(map.error(*at, format!("two columns are called \"{name}\"; give each signal its own name")));
        }
    }
    let mut x = Vec::new();
    let mut columns = vec![Vec::new(); names.len()];
    for &(at, line) in &rows[1..] {
        let f = fields(at, line);
        if f.len() != header.len() {
            return Err(map.error(at, format!("this row has {} values; the header names {} columns", f.len(), header.len())));
        }
        for (k, (pos, v)) in f.iter().enumerate() {
            let value: f64 = match v.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    let column = if k == 0 { header[0].1.clone() } else { names[k - 1].clone() };
                    return Err(map.error(*pos, format!("column \"{column}\": \"{v}\" is not a finite number")));
                }
            };
            if k == 0 {
                if let Some(&last) = x.last()
                    && !(value > last)
                {
                    return Err(
                        map.error(*pos, format!("column \"{}\": {value} does not increase on {last}; rows must be in increasing {}", header[0].1, header[0].1))
                    );
                }
                x.push(value);
            } else {
                columns[k - 1].push(value);
            }
        }
    }
    if x.len() < 8 {
        return Err(map.whole(format!("the file has {} data rows; at least 8 are needed", x.len())));
    }
    Ok(Traces { axis, x, names, columns })
}

/// A simulated run as test data: `time`, `speed` (rpm), `keyphasor`
/// ([`Simulation::keyphasor`]), then `x<station>` and `y<station>` for every probe in `units`'
/// vibration unit (µm or mils), the columns `whirl decay` and `whirl runup` read.
pub fn from_simulation(s: &Simulation, units: UnitSystem) -> Traces {
    let (_, scale) = units.vibration();
    let mut names = vec!["speed".to_string(), "keyphasor".to_string()];
    let mut columns = vec![s.speed.clone(), s.keyphasor()];
    for p in &s.probes {
        names.push(format!("x{}", p.station));
        columns.push(p.x.iter().map(|v| v / scale).collect());
        names.push(format!("y{}", p.station));
        columns.push(p.y.iter().map(|v| v / scale).collect());
    }
    Traces { axis: Axis::Time, x: s.time.clone(), names, columns }
}

/// The CSV text of `traces` (the format [`parse_traces`] reads), after `comment`'s lines as
/// `#` comments; every value written so that it reads back exactly.
pub fn to_csv(traces: &Traces, comment: &str) -> String {
    let mut out = String::new();
    for line in comment.lines() {
        out.push_str(&format!("# {line}\n"));
    }
    out.push_str(match traces.axis {
        Axis::Time => "time",
        Axis::Frequency => "frequency",
    });
    for n in &traces.names {
        out.push_str(&format!(",{n}"));
    }
    out.push('\n');
    for (i, x) in traces.x.iter().enumerate() {
        out.push_str(&format!("{x:e}"));
        for c in &traces.columns {
            out.push_str(&format!(",{:e}", c[i]));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Traces, String> {
        parse_traces(Path::new("rap.csv"), text).map_err(|e| e.to_string())
    }

    #[test]
    fn reads_columns_and_names_the_row_and_column_of_a_bad_value() {
        let mut text = String::from("# rap test, disk 3\ntime, probe x, probe y\n");
        for i in 0..10 {
            text.push_str(&format!("{}, {}, {}\n", i as f64 * 1e-3, i, -(i as f64)));
        }
        let t = parse(&text).unwrap();
        assert_eq!(t.axis, Axis::Time);
        assert_eq!(t.names, ["probe x", "probe y"]);
        assert_eq!(t.signal("probe y").unwrap()[3], -3.0);
        assert!((t.sample_interval().unwrap() - 1e-3).abs() < 1e-15);
        assert!(t.signal("z").unwrap_err().contains("probe x, probe y"));
        let bad = text.replacen("4, -4", "4, oops", 1);
        let e = parse(&bad).unwrap_err();
        assert!(e.starts_with("rap.csv:7:") && e.contains("\"probe y\"") && e.contains("oops"), "{e}");
        let short = text.replacen("5, -5", "5", 1);
        assert!(parse(&short).unwrap_err().starts_with("rap.csv:8:"), "{}", parse(&short).unwrap_err());
        let back = text.replacen("0.006,", "0.001,", 1);
        assert!(parse(&back).unwrap_err().contains("does not increase"));
        assert!(parse("speed, a\n1, 2\n").unwrap_err().contains("time (s) or frequency (Hz)"));
        let gap = text.replacen("0.006,", "0.0065,", 1);
        assert!(parse(&gap).unwrap().sample_interval().unwrap_err().contains("not uniformly sampled"));
    }

    #[test]
    fn csv_reads_back_exactly() {
        let t = Traces {
            axis: Axis::Time,
            x: (0..9).map(|i| i as f64 * 0.1).collect(),
            names: vec!["a".into(), "b b".into()],
            columns: vec![(0..9).map(|i| (i as f64).sin() / 3.0).collect(), (0..9).map(|i| -1e-7 * i as f64).collect()],
        };
        let back = parse(&to_csv(&t, "two lines\nof comment")).unwrap();
        assert_eq!((back.x, back.names, back.columns), (t.x, t.names, t.columns));
    }
}
