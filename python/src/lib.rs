//! The extension module `whirl._whirl`: a thin layer over the whirl library for the Python
//! package `whirl` (python/whirl), which wraps its results in classes with `to_frame()` and
//! `plot()`.
//!
//! Every analysis returns its result as the command line's JSON would have it (the same keys,
//! SI units, speeds in rpm), converted to Python objects: a list of numbers becomes a NumPy
//! `float64` array (`nan` where the JSON has `null`), a list of integers an `int64` array,
//! `null` elsewhere `None`. The analyses run with the GIL released.

use std::path::{Path, PathBuf};

use numpy::IntoPyArray;
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
use serde_json::Value;

use whirl::analysis::level1::{Stage, StageKind};
use whirl::analysis::limit_cycle::LimitCycleSettings;
use whirl::analysis::modes::{self, ModalOptions};
use whirl::analysis::response::Unbalance;
use whirl::analysis::simulate::{Initial, Method, SimulationSettings};
use whirl::analysis::{campbell, critical_map, free_free, limit_cycle, response, threshold};
use whirl::assembly::System;

create_exception!(
    _whirl,
    WhirlError,
    PyValueError,
    "A whirl error: bad input (a model file's line and field, an argument) or an analysis that cannot be done as asked."
);

/// A whirl error as a Python exception carrying whirl's message.
fn py_err(e: impl std::fmt::Display) -> PyErr {
    WhirlError::new_err(e.to_string())
}

/// A model: its source text (for pickling and changes), the name it is known by, and the
/// validated model.
#[pyclass(module = "whirl._whirl", name = "Model", frozen)]
struct PyModel {
    text: String,
    path: PathBuf,
    model: whirl::Model,
}

impl PyModel {
    /// Unbalances from `(station, magnitude kg·m, phase deg)`.
    fn unbalances(&self, list: &[(usize, f64, f64)]) -> PyResult<Vec<Unbalance>> {
        list.iter()
            .map(|&(station, magnitude, deg)| {
                let u = Unbalance { station, magnitude, phase: deg.to_radians() };
                u.check(self.model.n_stations()).map_err(py_err)?;
                Ok(u)
            })
            .collect()
    }

    /// Stations 1..=n.
    fn stations(&self, name: &str, list: Vec<usize>) -> PyResult<Vec<usize>> {
        let n = self.model.n_stations();
        match list.iter().find(|&&s| !(1..=n).contains(&s)) {
            Some(s) => Err(py_err(format!("{name}: station {s} does not exist; the model has stations 1 to {n}"))),
            None => Ok(list),
        }
    }

    fn parse(text: String, path: PathBuf) -> PyResult<PyModel> {
        let model = whirl::io::model_file::parse(&path, &text).map_err(py_err)?;
        Ok(PyModel { text, path, model })
    }

    fn system(&self) -> PyResult<System> {
        System::new(&self.model).map_err(py_err)
    }
}

/// A speed the analyses accept ([`whirl::units::speed`]).
fn speed(name: &str, v: f64) -> PyResult<f64> {
    whirl::units::speed(name, v).map_err(py_err)
}

/// A TOML value from a Python value (bool, int, float, str, list, dict).
fn toml_value(v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if let Ok(i) = v.cast::<PyInt>() {
        return Ok(toml::Value::Integer(i.extract()?));
    }
    if let Ok(f) = v.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    if let Ok(l) = v.cast::<PyList>() {
        return Ok(toml::Value::Array(l.iter().map(|x| toml_value(&x)).collect::<PyResult<_>>()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            t.insert(k.extract::<String>()?, toml_value(&x)?);
        }
        return Ok(toml::Value::Table(t));
    }
    // NumPy scalars and other numbers
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyTypeError::new_err(format!("a change's value must be a bool, int, float, str, list or dict, not {}", v.get_type().name()?)))
}

/// A JSON value as Python objects (module docs).
fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py)?.into_any(),
            None => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) if !a.is_empty() && a.iter().all(|x| x.is_number()) && a.iter().all(|x| x.is_i64()) => {
            a.iter().filter_map(Value::as_i64).collect::<Vec<i64>>().into_pyarray(py).into_any()
        }
        Value::Array(a) if a.iter().any(Value::is_number) && a.iter().all(|x| x.is_number() || x.is_null()) => {
            a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect::<Vec<f64>>().into_pyarray(py).into_any()
        }
        Value::Array(a) => PyList::new(py, a.iter().map(|x| to_py(py, x)).collect::<PyResult<Vec<_>>>()?)?.into_any(),
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A progress callback `callback(task, done, total)`, called at most every 0.1 s (and at the
/// end) from the analysis's threads; the first exception it raises is kept and raised after the
/// analysis.
struct Progress {
    callback: Py<PyAny>,
    last: std::sync::Mutex<f64>,
    raised: std::sync::Mutex<Option<PyErr>>,
}

impl whirl::progress::Reporter for Progress {
    fn report(&self, task: &str, done: usize, total: usize, elapsed: f64) {
        {
            let Ok(mut last) = self.last.lock() else { return };
            if done < total && elapsed - *last < 0.1 {
                return;
            }
            *last = elapsed;
        }
        Python::attach(|py| {
            if let Err(e) = self.callback.call1(py, (task, done, total))
                && let Ok(mut r) = self.raised.lock()
                && r.is_none()
            {
                *r = Some(e);
            }
        });
    }

    fn finish(&self, _task: &str) {}
}

/// Run `f` with the GIL released, reporting to `progress` (a callable) when given.
fn run_reporting<'py, T: serde::Serialize + Send>(
    py: Python<'py>,
    progress: Option<Py<PyAny>>,
    f: impl FnOnce() -> whirl::Result<T> + Send,
) -> PyResult<Bound<'py, PyAny>> {
    let Some(callback) = progress else { return run(py, f) };
    let reporter = std::sync::Arc::new(Progress { callback, last: std::sync::Mutex::new(f64::NEG_INFINITY), raised: std::sync::Mutex::new(None) });
    whirl::progress::set_reporter(Some(reporter.clone()));
    let out = run(py, f);
    whirl::progress::set_reporter(None);
    if let Some(e) = reporter.raised.lock().ok().and_then(|mut r| r.take()) {
        return Err(e);
    }
    out
}

/// Run `f` with the GIL released, its result as Python objects.
fn run<'py, T: serde::Serialize + Send>(py: Python<'py>, f: impl FnOnce() -> whirl::Result<T> + Send) -> PyResult<Bound<'py, PyAny>> {
    let value = py.detach(|| f().map_err(|e| e.to_string()).and_then(|r| serde_json::to_value(&r).map_err(|e| e.to_string()))).map_err(py_err)?;
    to_py(py, &value)
}

#[pymethods]
impl PyModel {
    /// The model of a TOML model file's text; `path` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, path = "<string>".to_string()))]
    fn from_toml(text: String, path: String) -> PyResult<PyModel> {
        PyModel::parse(text, PathBuf::from(path))
    }

    /// The model's TOML text.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The file the model was read from (or the name given to `from_toml`).
    #[getter]
    fn path(&self) -> String {
        self.path.display().to_string()
    }

    /// The model's title.
    #[getter]
    fn title(&self) -> &str {
        &self.model.title
    }

    /// `"si"` or `"us"`: the units of the model file (and of the values of `changed`).
    #[getter]
    fn units(&self) -> &'static str {
        match self.model.units {
            whirl::units::UnitSystem::Si => "si",
            whirl::units::UnitSystem::Us => "us",
        }
    }

    /// The number of stations.
    #[getter]
    fn n_stations(&self) -> usize {
        self.model.n_stations()
    }

    /// A new model with the changes `{dotted.path: value}` applied in order.
    fn changed(&self, changes: &Bound<'_, PyDict>) -> PyResult<PyModel> {
        let list = changes.iter().map(|(k, v)| Ok((k.extract::<String>()?, toml_value(&v)?))).collect::<PyResult<Vec<_>>>()?;
        let (text, model) = whirl::io::study_file::changed(&self.path, &self.text, &list).map_err(py_err)?;
        Ok(PyModel { text, path: self.path.clone(), model })
    }

    /// Pickling: the model is rebuilt from its text.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let me = slf.get();
        Ok((slf.get_type().getattr("from_toml")?, (me.text.clone(), me.path.display().to_string())))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({:?}, {} stations, {} units)",
            if self.model.title.is_empty() { self.path.display().to_string() } else { self.model.title.clone() },
            self.model.n_stations(),
            self.units()
        )
    }

    /// Modes at `speed_rpm`: the `n` lowest (all when `None`).
    #[pyo3(signature = (speed_rpm, n = None))]
    fn modes<'py>(&self, py: Python<'py>, speed_rpm: f64, n: Option<usize>) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        if n == Some(0) {
            return Err(py_err("n = 0: ask for at least one mode"));
        }
        let sys = self.system()?;
        run(py, || {
            let lowest = if modes::sparse_path(&sys) { n } else { None };
            let mut r = modes::analyze(&sys, rpm, ModalOptions { lowest, ..Default::default() })?;
            if let Some(n) = n {
                r.modes.truncate(n);
            }
            Ok(r)
        })
    }

    /// The Campbell diagram over `speeds_rpm` (increasing), `modes` modes followed.
    #[pyo3(signature = (speeds_rpm, modes = 6, progress = None))]
    fn campbell<'py>(&self, py: Python<'py>, speeds_rpm: Vec<f64>, modes: usize, progress: Option<Py<PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        for &s in &speeds_rpm {
            speed("speeds_rpm", s)?;
        }
        if !(1..=1000).contains(&modes) {
            return Err(py_err(format!("modes = {modes}: must be from 1 to 1000")));
        }
        let sys = self.system()?;
        run_reporting(py, progress, || campbell::campbell(&sys, &speeds_rpm, modes, ModalOptions::default()))
    }

    /// The threshold speed of instability in `[lo_rpm, hi_rpm]`, scanned every `step` rpm.
    #[pyo3(signature = (lo_rpm, hi_rpm, step = 100.0, progress = None))]
    fn threshold<'py>(&self, py: Python<'py>, lo_rpm: f64, hi_rpm: f64, step: f64, progress: Option<Py<PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let (lo, hi) = (speed("lo_rpm", lo_rpm)?, speed("hi_rpm", hi_rpm)?);
        let sys = self.system()?;
        run_reporting(py, progress, || threshold::threshold(&sys, &threshold::ThresholdSettings { step, ..threshold::ThresholdSettings::new(lo, hi) }))
    }

    /// The threshold in `[lo_rpm, hi_rpm]` (scanned every `step` rpm) set by the steady response
    /// to `unbalance` (`(station, kg·m, deg)`): the first speed where it is unstable to a small
    /// whirl (theory manual §4.9).
    #[pyo3(signature = (lo_rpm, hi_rpm, unbalance, step = 100.0))]
    fn unbalance_threshold<'py>(&self, py: Python<'py>, lo_rpm: f64, hi_rpm: f64, unbalance: Vec<(usize, f64, f64)>, step: f64) -> PyResult<Bound<'py, PyAny>> {
        let (lo, hi) = (speed("lo_rpm", lo_rpm)?, speed("hi_rpm", hi_rpm)?);
        let ub = self.unbalances(&unbalance)?;
        let sys = self.system()?;
        run(py, move || {
            whirl::analysis::disturbance::versus_unbalance(&sys, &threshold::ThresholdSettings { step, ..threshold::ThresholdSettings::new(lo, hi) }, &ub)
        })
    }

    /// The periodic steady response of a model with friction joints to `unbalance`
    /// (`[(station, kg·m, deg)]`) and, with `gravity`, its weight, by harmonic balance with
    /// `harmonics` harmonics of the speed (`samples` a period for the friction laws); with
    /// `self_excited`, the friction whirl at its own frequency instead (no unbalance).
    #[pyo3(signature = (speed_rpm, unbalance = vec![], gravity = false, harmonics = 9, samples = None, probes = vec![], self_excited = false))]
    #[allow(clippy::too_many_arguments)]
    fn harmonic_balance<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: f64,
        unbalance: Vec<(usize, f64, f64)>,
        gravity: bool,
        harmonics: usize,
        samples: Option<usize>,
        probes: Vec<usize>,
        self_excited: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        use whirl::analysis::harmonic_balance::{HarmonicSettings, harmonic_balance};
        let ub = self.unbalances(&unbalance)?;
        let sys = self.system()?;
        run(py, move || {
            harmonic_balance(&sys, &HarmonicSettings { samples, unbalance: ub, gravity, probes, self_excited, ..HarmonicSettings::new(speed_rpm, harmonics) })
        })
    }

    /// A journal bearing computed from its geometry (`name`, or `i-j`) at `speeds_rpm`:
    /// eccentricity, attitude, journal locus, Sommerfeld number, film, coefficients; or an
    /// annular seal's leakage, Reynolds number, friction factor, K, k, C, c, M and
    /// whirl-frequency ratio; or a labyrinth seal's leakage, choking, cavity pressures and swirl,
    /// K, k, C, c and whirl-frequency ratio.
    fn bearing<'py>(&self, py: Python<'py>, name: String, speeds_rpm: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
        for &s in &speeds_rpm {
            speed("speeds_rpm", s)?;
        }
        let model = self.model.clone();
        run(py, move || whirl::analysis::bearing::sweep(&model, &name, &speeds_rpm))
    }

    /// The describing function of the friction interface `name` at `speed_rpm` over `n`
    /// relative tilt amplitudes from `lo` to `hi` rad (logarithmic; around its slip range when
    /// `amplitudes_rad` is `None`).
    #[pyo3(signature = (name, speed_rpm = 0.0, amplitudes_rad = None))]
    fn friction<'py>(&self, py: Python<'py>, name: String, speed_rpm: f64, amplitudes_rad: Option<(f64, f64, usize)>) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        let model = self.model.clone();
        run(py, move || whirl::analysis::friction::friction_curve(&model, &name, rpm, amplitudes_rad))
    }

    /// The free-free modes at `speed_rpm` (ground connections and non-rotating shafts removed),
    /// the `n` lowest (all when `None`).
    #[pyo3(signature = (speed_rpm = 0.0, n = None))]
    fn free_free<'py>(&self, py: Python<'py>, speed_rpm: f64, n: Option<usize>) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        let model = self.model.clone();
        run(py, move || {
            let mut r = free_free::free_free(&model, rpm, ModalOptions::default())?;
            if let Some(n) = n {
                r.modes.truncate(n);
            }
            Ok(r)
        })
    }

    /// The undamped critical-speed map: the `modes` lowest critical speeds against the stiffness
    /// of the `bearings` (names; all the model's bearings when empty), swept from `k_lo` to
    /// `k_hi` N/m (default: 1e-2 to 1e2 times the mean bearing kxx) at `points` stiffnesses.
    #[pyo3(signature = (bearings = vec![], k_lo = None, k_hi = None, points = 25, modes = 4))]
    fn critical_map<'py>(
        &self,
        py: Python<'py>,
        bearings: Vec<String>,
        k_lo: Option<f64>,
        k_hi: Option<f64>,
        points: usize,
        modes: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (dlo, dhi) = critical_map::default_range(&self.model);
        let (lo, hi) = (k_lo.unwrap_or(dlo), k_hi.unwrap_or(dhi));
        let model = self.model.clone();
        run(py, move || critical_map::critical_map(&model, &bearings, lo, hi, points, modes))
    }

    /// The limit cycle of the model's friction interface at `speed_rpm` by its describing
    /// function, searched over relative tilt amplitudes `amplitudes_rad = (low, high)`.
    #[pyo3(signature = (speed_rpm, amplitudes_rad = (1e-9, 0.1)))]
    fn limit_cycle<'py>(&self, py: Python<'py>, speed_rpm: f64, amplitudes_rad: (f64, f64)) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        let (lo, hi) = amplitudes_rad;
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(py_err(format!("amplitudes_rad = ({lo}, {hi}): need 0 < low < high, finite")));
        }
        let sys = self.system()?;
        run(py, || limit_cycle::limit_cycle(&sys, &LimitCycleSettings { a_range: (lo, hi), ..LimitCycleSettings::new(rpm) }))
    }

    /// The moment damping (N·m·s/rad) of the interface(s) `connection` that gives the mode nearest
    /// `frequency_hz` the measured `damping_ratio` (App. B eq. 1, to first order and exactly),
    /// at `speed_rpm`, hung free-free if asked, searched over `c_range` (N·m·s/rad).
    #[pyo3(signature = (connection, frequency_hz, damping_ratio, speed_rpm = 0.0, free_free = false, c_range = (1e-2, 1e8)))]
    #[allow(clippy::too_many_arguments)]
    fn modal_damping<'py>(
        &self,
        py: Python<'py>,
        connection: String,
        frequency_hz: f64,
        damping_ratio: f64,
        speed_rpm: f64,
        free_free: bool,
        c_range: (f64, f64),
    ) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        let t = whirl::calibrate::modal_damping::ModalTarget { frequency_hz, damping_ratio, speed_rpm: rpm, free_free, c_range };
        let model = self.model.clone();
        run(py, move || whirl::calibrate::modal_damping::modal_damping(&model, &connection, &t))
    }

    /// The API 617 Level I screen at `speed_rpm` (the maximum continuous speed) for `stages`
    /// `(station, power W, diameter m, height m, density ratio, "centrifugal" | "axial")`.
    fn level1<'py>(&self, py: Python<'py>, speed_rpm: f64, stages: Vec<(usize, f64, f64, f64, f64, String)>) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        let n = self.model.n_stations();
        let stages = stages
            .into_iter()
            .map(|(station, power, diameter, height, density_ratio, kind)| {
                let kind = match kind.as_str() {
                    "centrifugal" => StageKind::Centrifugal,
                    "axial" => StageKind::Axial,
                    o => return Err(py_err(format!("stage kind {o:?}: valid values are \"centrifugal\" and \"axial\""))),
                };
                if !(1..=n).contains(&station) {
                    return Err(py_err(format!("stage at station {station}: the model has stations 1 to {n}")));
                }
                if ![power, diameter, height, density_ratio].iter().all(|v| v.is_finite() && *v > 0.0) {
                    return Err(py_err(format!("stage at station {station}: power, diameter, height and density ratio must be positive and finite")));
                }
                Ok(Stage { station, power, diameter, height, density_ratio, kind })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let model = self.model.clone();
        run(py, move || whirl::analysis::level1::level1(&model, rpm, &stages))
    }

    /// The unbalance response over `speeds_rpm`: unbalances `(station, kg·m, deg)`, at the
    /// `probes` stations (all when empty), with the API 684 margins against `operating_rpm`
    /// `(min, max)` when given; `excitation_ratio` the forcing frequency over the speed
    /// (asynchronous excitation; negative: a force turning backward).
    #[pyo3(signature = (unbalance, speeds_rpm, probes = vec![], operating_rpm = None, excitation_ratio = 1.0))]
    fn response<'py>(
        &self,
        py: Python<'py>,
        unbalance: Vec<(usize, f64, f64)>,
        speeds_rpm: Vec<f64>,
        probes: Vec<usize>,
        operating_rpm: Option<(f64, f64)>,
        excitation_ratio: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let unbalance = self.unbalances(&unbalance)?;
        let probes = self.stations("probes", probes)?;
        for &s in &speeds_rpm {
            speed("speeds_rpm", s)?;
        }
        let sys = self.system()?;
        run(py, || response::response_at_ratio(&sys, &unbalance, &speeds_rpm, &probes, operating_rpm, excitation_ratio))
    }

    /// A time history (theory manual §4.7): `duration` s from `speed_rpm` (to `end_rpm` in a
    /// run-up or coast-down), samples every `dt` s, the step controlled to `tolerance` (0:
    /// fixed steps). `initial`: `(station, dof, value)` with dof 0 x, 1 y, 2 θx, 3 θy (m, rad);
    /// `initial_velocity` likewise (m/s, rad/s); `method`: "auto", "exact" or
    /// "generalized-alpha".
    #[pyo3(signature = (speed_rpm, duration, dt = 1e-4, *, end_rpm = None, unbalance = vec![], initial = vec![], initial_velocity = vec![], probes = vec![], gravity = false, tolerance = 1e-6, method = "auto", rho_inf = 0.8, band_hz = None, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        speed_rpm: f64,
        duration: f64,
        dt: f64,
        end_rpm: Option<f64>,
        unbalance: Vec<(usize, f64, f64)>,
        initial: Vec<(usize, usize, f64)>,
        initial_velocity: Vec<(usize, usize, f64)>,
        probes: Vec<usize>,
        gravity: bool,
        tolerance: f64,
        method: &str,
        rho_inf: f64,
        band_hz: Option<f64>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let rpm = speed("speed_rpm", speed_rpm)?;
        let end_rpm = end_rpm.map(|e| speed("end_rpm", e)).transpose()?;
        let method = match method {
            "auto" => Method::Auto,
            "exact" => Method::Exact,
            "generalized-alpha" => Method::GeneralizedAlpha,
            o => return Err(py_err(format!("method = {o:?}: valid values are \"auto\", \"exact\" and \"generalized-alpha\""))),
        };
        if !(0.0..1.0).contains(&tolerance) {
            return Err(py_err(format!("tolerance = {tolerance}: must be 0 (fixed steps) or a relative error per step below 1")));
        }
        let mut ics = Vec::new();
        for (list, velocity) in [(&initial, false), (&initial_velocity, true)] {
            for &(station, dof, value) in list {
                self.stations("initial", vec![station])?;
                if dof > 3 || !value.is_finite() {
                    return Err(py_err(format!("initial ({station}, {dof}, {value}): dof must be 0 x, 1 y, 2 θx or 3 θy and the value finite")));
                }
                ics.push(Initial { station, dof, value, velocity });
            }
        }
        let set = SimulationSettings {
            end_rpm,
            tolerance: (tolerance > 0.0).then_some(tolerance),
            initial: ics,
            unbalance: self.unbalances(&unbalance)?,
            gravity,
            probes: self.stations("probes", probes)?,
            rho_inf,
            method,
            band_hz,
            ..SimulationSettings::new(rpm, duration, dt)
        };
        let sys = self.system()?;
        run_reporting(py, progress, || whirl::analysis::simulate::simulate(&sys, &set))
    }
}

/// The interference fits of a fit file over `speeds_rpm` (SI results): pressure, contact loss,
/// stresses, and the interference that gives `fit_target` m of it at rest when given.
#[pyfunction]
#[pyo3(signature = (path, speeds_rpm, fit_target = None, stress_rpm = 0.0))]
fn fit<'py>(py: Python<'py>, path: PathBuf, speeds_rpm: Vec<f64>, fit_target: Option<f64>, stress_rpm: f64) -> PyResult<Bound<'py, PyAny>> {
    let (fm, _, _) = whirl::io::fit_file::load_fit(&path).map_err(py_err)?;
    for &s in &speeds_rpm {
        speed("speeds_rpm", s)?;
    }
    let stress_rpm = speed("stress_rpm", stress_rpm)?;
    if let Some(t) = fit_target.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(py_err(format!("fit_target = {t}: must be a finite interference ≥ 0 m")));
    }
    run(py, move || whirl::fit::report(&fm, &speeds_rpm, fit_target, stress_rpm))
}

/// A mode's damped frequency, damping ratio and log decrement (with 95 % intervals) from the
/// free decay `signal` sampled every `dt` s, one per band `(lo_hz, hi_hz)` (none: around the
/// spectrum's largest peak).
#[pyfunction]
#[pyo3(signature = (signal, dt, bands = vec![], name = "signal".to_string()))]
fn decay<'py>(py: Python<'py>, signal: Vec<f64>, dt: f64, bands: Vec<(f64, f64)>, name: String) -> PyResult<Bound<'py, PyAny>> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(py_err(format!("dt = {dt}: the sampling interval must be a positive number of seconds")));
    }
    if signal.len() < 8 || signal.iter().any(|v| !v.is_finite()) {
        return Err(py_err("signal: at least 8 finite samples are needed".to_string()));
    }
    let bands: Vec<[f64; 2]> = bands.iter().map(|b| [b.0, b.1]).collect();
    run(py, move || whirl::analysis::decay::decay(&name, &signal, dt, &bands).map_err(|why| whirl::Error::NoResult { analysis: "decay", why }))
}

/// A one-degree-of-freedom K, C, M (SI) fitted to a frequency response: `real` and `imag` parts
/// per `frequency_hz`, or with `imag = None` the magnitude alone in `real`; `kind` receptance,
/// mobility or accelerance.
#[pyfunction]
#[pyo3(signature = (frequency_hz, real, imag = None, kind = "accelerance".to_string()))]
fn frf<'py>(py: Python<'py>, frequency_hz: Vec<f64>, real: Vec<f64>, imag: Option<Vec<f64>>, kind: String) -> PyResult<Bound<'py, PyAny>> {
    use whirl::analysis::frf::FrfKind;
    let kind = match kind.as_str() {
        "accelerance" => FrfKind::Accelerance,
        "mobility" => FrfKind::Mobility,
        "receptance" => FrfKind::Receptance,
        o => return Err(py_err(format!("kind = {o:?}: valid kinds are accelerance, mobility and receptance"))),
    };
    if real.len() != frequency_hz.len() || imag.as_ref().is_some_and(|i| i.len() != frequency_hz.len()) {
        return Err(py_err("frequency_hz, real and imag must have one value per frequency".to_string()));
    }
    let magnitude_only = imag.is_none();
    let data: Vec<faer::c64> = match &imag {
        Some(im) => real.iter().zip(im).map(|(r, i)| faer::c64::new(*r, *i)).collect(),
        None => real.iter().map(|r| faer::c64::new(*r, 0.0)).collect(),
    };
    run(py, move || whirl::analysis::frf::fit_frf(kind, &frequency_hz, &data, magnitude_only).map_err(|why| whirl::Error::NoResult { analysis: "frf", why }))
}

/// A measured run-up or coast-down: `keyphasor` and each of `probes` (name, samples) sampled
/// every `dt` s from `t0`; the speed, each probe's 1X amplitude and phase lag, the tracked
/// sub-synchronous component and the intervals of sub-synchronous whirl.
#[pyfunction]
#[pyo3(signature = (keyphasor, probes, dt, t0 = 0.0, revolutions = 4, lines = 60, resolution_hz = None, max_ratio = 0.95, min_amplitude = 0.0))]
#[allow(clippy::too_many_arguments)]
fn runup<'py>(
    py: Python<'py>,
    keyphasor: Vec<f64>,
    probes: Vec<(String, Vec<f64>)>,
    dt: f64,
    t0: f64,
    revolutions: usize,
    lines: usize,
    resolution_hz: Option<f64>,
    max_ratio: f64,
    min_amplitude: f64,
) -> PyResult<Bound<'py, PyAny>> {
    if !(dt > 0.0 && dt.is_finite() && t0.is_finite()) {
        return Err(py_err(format!("dt = {dt}, t0 = {t0}: the sampling interval must be a positive number of seconds and the start finite")));
    }
    if let Some((name, _)) = probes.iter().find(|(_, x)| x.len() != keyphasor.len()) {
        return Err(py_err(format!("probe {name:?}: it must have one sample per keyphasor sample ({})", keyphasor.len())));
    }
    if keyphasor.iter().chain(probes.iter().flat_map(|p| p.1.iter())).any(|v| !v.is_finite()) {
        return Err(py_err("keyphasor and probes: every sample must be finite".to_string()));
    }
    let set = whirl::analysis::runup::RunUpSettings { revolutions, lines, resolution_hz, max_ratio, min_amplitude };
    run(py, move || {
        let named: Vec<(&str, &[f64])> = probes.iter().map(|(n, x)| (n.as_str(), x.as_slice())).collect();
        whirl::analysis::runup::runup(("keyphasor", &keyphasor), &named, t0, dt, &set).map_err(|why| whirl::Error::NoResult { analysis: "runup", why })
    })
}

/// The model file `model` updated by the updating file `update` (`whirl update`): the fitted
/// parameters, each target's residual, the correlations and what the data cannot determine.
#[pyfunction]
fn update<'py>(py: Python<'py>, model: PathBuf, update: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let problem = whirl::io::update_file::load(&model, &update).map_err(py_err)?;
    run(py, move || whirl::update::update(&problem))
}

/// The model of a model file.
#[pyfunction]
fn load(path: PathBuf) -> PyResult<PyModel> {
    let text = whirl::io::read_text(Path::new(&path), "model file").map_err(py_err)?;
    PyModel::parse(text, path)
}

#[pymodule]
fn _whirl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // whirl's parallelism is over speeds and cases; faer's calls run sequentially inside it. No
    // thread outlives a call, so that a process forked between calls (multiprocessing) works.
    faer::set_global_parallelism(faer::Par::Seq);
    whirl::parallel::use_own_pools();
    m.add_class::<PyModel>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(decay, m)?)?;
    m.add_function(wrap_pyfunction!(frf, m)?)?;
    m.add_function(wrap_pyfunction!(runup, m)?)?;
    m.add_function(wrap_pyfunction!(update, m)?)?;
    m.add("WhirlError", m.py().get_type::<WhirlError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
