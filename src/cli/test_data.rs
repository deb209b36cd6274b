//! `decay`, `frf` and `runup`: measured traces in; a mode's damping, a one-degree-of-freedom
//! model, or a run-up's speed, 1X response and sub-synchronous whirl out.

use whirl::Error;
use whirl::io::test_data;
use whirl::output::table as report;

use super::output::{emit, svg_out};
use crate::{DecayArgs, FrfArgs, RunupArgs};

pub fn decay(a: DecayArgs) -> Result<(), Error> {
    let bands = a
        .band
        .iter()
        .map(|b| {
            whirl::io::speeds::parse_span(b).map(|(lo, hi)| [lo, hi]).map_err(|e| Error::InvalidArgument {
                name: "--band".into(),
                value: b.clone(),
                expected: format!("LO:HI in Hz ({e})"),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let traces = test_data::load_traces(&a.data)?;
    let no_result = |why: String| Error::NoResult { analysis: "decay", why: format!("{}: {why}", a.data.display()) };
    let dt = traces.sample_interval().map_err(no_result)?;
    let name = a.signal.clone().unwrap_or_else(|| traces.names[0].clone());
    let x = traces.signal(&name).map_err(|e| Error::InvalidArgument { name: "--signal".into(), value: name.clone(), expected: e })?;
    let d = whirl::analysis::decay::decay(&name, x, dt, &bands).map_err(no_result)?;
    emit(a.json, &a.data, whirl::units::UnitSystem::Si, &d, || report::decay_table(&d))
}

pub fn frf(a: FrfArgs) -> Result<(), Error> {
    use whirl::analysis::frf::FrfKind;
    use whirl::units::{Quantity, UnitSystem};
    let kind = match a.kind.as_str() {
        "accelerance" => FrfKind::Accelerance,
        "mobility" => FrfKind::Mobility,
        "receptance" => FrfKind::Receptance,
        o => return Err(Error::InvalidArgument { name: "--kind".into(), value: o.into(), expected: "accelerance, mobility or receptance".into() }),
    };
    let units =
        UnitSystem::parse(&a.units).ok_or_else(|| Error::InvalidArgument { name: "--units".into(), value: a.units.clone(), expected: "si or us".into() })?;
    let traces = test_data::load_traces(&a.data)?;
    if traces.axis != test_data::Axis::Frequency {
        return Err(Error::NoResult {
            analysis: "frf",
            why: format!("{}: the first column is time; a frequency response starts with a frequency column (Hz)", a.data.display()),
        });
    }
    let column = |flag: &str, name: &str| traces.signal(name).map_err(|e| Error::InvalidArgument { name: flag.into(), value: name.into(), expected: e });
    // the response per unit force in SI: every kind is a length (per s or s²) per force
    let to_si = units.to_si(Quantity::Length) / units.to_si(Quantity::Force);
    let (values, magnitude_only): (Vec<faer::c64>, bool) = match (&a.real, &a.imag, &a.magnitude, &a.phase) {
        (Some(r), Some(i), None, None) => (column("--real", r)?.iter().zip(column("--imag", i)?).map(|(x, y)| faer::c64::new(*x, *y) * to_si).collect(), false),
        (None, None, Some(m), p) => {
            let mag = column("--magnitude", m)?;
            match p {
                Some(p) => (mag.iter().zip(column("--phase", p)?).map(|(m, d)| faer::c64::from_polar(*m, d.to_radians()) * to_si).collect(), false),
                None => (mag.iter().map(|m| faer::c64::new(*m, 0.0) * to_si).collect(), true),
            }
        }
        (None, None, None, None) if traces.names.len() == 2 => {
            (traces.columns[0].iter().zip(&traces.columns[1]).map(|(x, y)| faer::c64::new(*x, *y) * to_si).collect(), false)
        }
        (None, None, None, None) if traces.names.len() == 1 => (traces.columns[0].iter().map(|m| faer::c64::new(*m, 0.0) * to_si).collect(), true),
        _ => {
            return Err(Error::InvalidArgument {
                name: "--real/--imag/--magnitude/--phase".into(),
                value: traces.names.join(", "),
                expected: "--real R --imag I, or --magnitude M [--phase P] (degrees); without them a file of two response columns is real and imaginary, of one the magnitude".into(),
            });
        }
    };
    let fit = whirl::analysis::frf::fit_frf(kind, &traces.x, &values, magnitude_only)
        .map_err(|why| Error::NoResult { analysis: "frf", why: format!("{}: {why}", a.data.display()) })?;
    emit(a.json, &a.data, units, &fit, || report::frf_table(&fit, units))?;
    let data: Vec<(f64, Option<f64>)> = values.iter().map(|v| (v.norm(), (!magnitude_only).then(|| v.im.atan2(v.re).to_degrees()))).collect();
    let unit = match (units, kind) {
        (UnitSystem::Si, FrfKind::Accelerance) => "(m/s²)/N",
        (UnitSystem::Si, FrfKind::Mobility) => "(m/s)/N",
        (UnitSystem::Si, FrfKind::Receptance) => "m/N",
        (UnitSystem::Us, FrfKind::Accelerance) => "(in/s²)/lbf",
        (UnitSystem::Us, FrfKind::Mobility) => "(in/s)/lbf",
        (UnitSystem::Us, FrfKind::Receptance) => "in/lbf",
    };
    svg_out(&a.svg, || whirl::output::svg::frf_svg(&fit, &data, 1.0 / to_si, unit, &a.data.display().to_string()))
}

pub fn runup(a: RunupArgs) -> Result<(), Error> {
    use whirl::analysis::runup::{RunUpSettings, runup};
    let traces = test_data::load_traces(&a.data)?;
    let no_result = |why: String| Error::NoResult { analysis: "runup", why: format!("{}: {why}", a.data.display()) };
    let dt = traces.sample_interval().map_err(no_result)?;
    let column = |flag: &str, name: &str| traces.signal(name).map_err(|e| Error::InvalidArgument { name: flag.into(), value: name.into(), expected: e });
    let keyphasor = column("--keyphasor", &a.keyphasor)?;
    let probes = a.probes.split(',').map(|n| n.trim()).map(|n| column("--probes", n).map(|x| (n, x))).collect::<Result<Vec<_>, _>>()?;
    if !(a.max_ratio > 0.0 && a.max_ratio < 1.0) {
        return Err(Error::InvalidArgument {
            name: "--max-ratio".into(),
            value: a.max_ratio.to_string(),
            expected: "a fraction of the running speed between 0 and 1".into(),
        });
    }
    if !(a.min_amplitude >= 0.0 && a.min_amplitude.is_finite()) {
        return Err(Error::InvalidArgument { name: "--min-amplitude".into(), value: a.min_amplitude.to_string(), expected: "a finite amplitude ≥ 0".into() });
    }
    if let Some(r) = a.resolution
        && !(r > 0.0 && r.is_finite())
    {
        return Err(Error::InvalidArgument { name: "--resolution".into(), value: r.to_string(), expected: "a frequency resolution > 0 Hz".into() });
    }
    if a.revolutions == 0 || a.lines < 2 {
        return Err(Error::InvalidArgument {
            name: "--revolutions/--lines".into(),
            value: format!("{}/{}", a.revolutions, a.lines),
            expected: "at least 1 revolution per point and 2 waterfall lines".into(),
        });
    }
    let set = RunUpSettings { revolutions: a.revolutions, lines: a.lines, resolution_hz: a.resolution, max_ratio: a.max_ratio, min_amplitude: a.min_amplitude };
    let r = runup((&a.keyphasor, keyphasor), &probes, traces.x[0], dt, &set).map_err(no_result)?;
    emit(a.json, &a.data, whirl::units::UnitSystem::Si, &r, || report::runup_table(&r, &a.unit))?;
    svg_out(&a.svg, || whirl::output::svg::runup_svg(&r, &a.unit, &a.data.display().to_string()))
}
