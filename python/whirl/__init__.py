"""whirl from Python: rotordynamics of built-up rotors whose fits slip.

    >>> import whirl
    >>> m = whirl.load("examples/friswell_5_9_1.toml")
    >>> c = m.campbell(range(0, 4001, 100), modes=6)
    >>> c.frequency_hz.shape
    (6, 41)

Models are read from whirl's TOML model files (``whirl.load``, ``Model.from_toml``); every
analysis is a method of ``Model`` returning a result object whose numeric fields are NumPy
arrays, in SI units with speeds in rpm, and the same keys as the command line's ``--json``
output (``raw`` holds all of them). Results convert to pandas DataFrames (``to_frame()``,
with pandas installed) and draw themselves (``plot()``, with matplotlib installed).
Models pickle, so that multiprocessing, Dask or Ray can ship them to workers.
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping, Optional

import numpy as np

from . import _whirl
from ._whirl import WhirlError

__all__ = ["Model", "load", "fit", "decay", "frf", "runup", "update", "load_ross", "from_ross", "RossImportError", "monte_carlo", "MonteCarlo", "sobol", "Sobol", "WhirlError", "Modes", "Campbell", "Threshold", "Response", "Simulation", "__version__"]
__version__ = _whirl.__version__


class Result:
    """A result: its fields as attributes, all of them in ``raw`` (the command line's JSON)."""

    def __init__(self, raw: Mapping[str, Any]):
        self.raw = dict(raw)

    def __getattr__(self, name: str) -> Any:
        raw = self.__dict__.get("raw", {})
        if name in raw:
            return raw[name]
        raise AttributeError(f"{type(self).__name__} has no field {name!r}; its fields: {', '.join(raw)}")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.raw))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(self.raw)})"


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_frame() needs pandas: pip install 'whirl[pandas]'") from e
    return pandas


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("plot() needs matplotlib: pip install 'whirl[plot]'") from e
    return plt


class Modes(Result):
    """The modes at one speed: ``frequency_hz``, ``damping_ratio``, ``log_dec`` (arrays by mode,
    lowest first), ``whirl`` (``forward``/``backward``/``planar``/``unresolved``), ``stable``, and
    the per-mode records in ``modes``."""

    def __init__(self, raw):
        super().__init__(raw)
        modes = raw["modes"]
        self.frequency_hz = np.array([m["frequency_hz"] for m in modes], dtype=float)
        self.damping_ratio = np.array([m["damping_ratio"] for m in modes], dtype=float)
        self.log_dec = np.array([m["log_dec"] for m in modes], dtype=float)
        self.whirl = [m["whirl"] for m in modes]

    def to_frame(self):
        pd = _pandas()
        return pd.DataFrame({"mode": np.arange(1, len(self.frequency_hz) + 1), "frequency_hz": self.frequency_hz,
                             "damping_ratio": self.damping_ratio, "log_dec": self.log_dec, "whirl": self.whirl}).set_index("mode")

    def plot(self, ax=None):
        """Damping ratio against frequency, one point per mode; returns the figure."""
        plt = _pyplot()
        fig, ax = (ax.figure, ax) if ax is not None else plt.subplots()
        ax.scatter(self.frequency_hz, self.damping_ratio)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("damping ratio")
        ax.set_title(f"modes at {self.speed_rpm:g} rpm")
        return fig


class Campbell(Result):
    """A Campbell diagram: ``speeds_rpm`` (n,), ``frequency_hz``, ``damping_ratio``, ``log_dec``
    (modes × n, ``nan`` where a mode was not found), ``whirl`` (a list per mode), and
    ``critical_speeds`` (records with ``speed_rpm``, ``mode``, ``whirl``)."""

    def __init__(self, raw):
        super().__init__(raw)
        self.speeds_rpm = np.asarray(raw["speeds_rpm"], dtype=float)
        n = len(self.speeds_rpm)
        stack = lambda key: np.array([np.asarray(m[key], dtype=float) for m in raw["modes"]]).reshape(-1, n)
        self.frequency_hz = stack("frequency_hz")
        self.damping_ratio = stack("damping_ratio")
        self.log_dec = stack("log_dec")
        self.whirl = [list(m["whirl"]) for m in raw["modes"]]

    def to_frame(self):
        """One row per speed and mode."""
        pd = _pandas()
        m, n = self.frequency_hz.shape
        return pd.DataFrame({
            "speed_rpm": np.tile(self.speeds_rpm, m),
            "mode": np.repeat(np.arange(1, m + 1), n),
            "frequency_hz": self.frequency_hz.ravel(),
            "damping_ratio": self.damping_ratio.ravel(),
            "log_dec": self.log_dec.ravel(),
            "whirl": [w for ws in self.whirl for w in ws],
        })

    def plot(self, ax=None, harmonics: Iterable[float] = (1.0,)):
        """Frequency against speed for every mode, with the running-speed lines; returns the figure."""
        plt = _pyplot()
        fig, ax = (ax.figure, ax) if ax is not None else plt.subplots()
        for k, f in enumerate(self.frequency_hz):
            ax.plot(self.speeds_rpm, f, label=f"mode {k + 1}")
        for h in harmonics:
            ax.plot(self.speeds_rpm, h * self.speeds_rpm / 60.0, "k--", lw=0.8, label=f"{h:g}X")
        ax.set_xlabel("speed (rpm)")
        ax.set_ylabel("frequency (Hz)")
        ax.set_title("Campbell diagram")
        ax.legend(fontsize="small")
        return fig


class Threshold(Result):
    """A threshold search: ``threshold_rpm`` (``None`` when stable over the range), the
    ``unstable_mode`` record (``None`` likewise), and the scan in ``raw``."""

    def to_frame(self):
        """The threshold and the unstable mode as one row."""
        pd = _pandas()
        um = self.raw.get("unstable_mode") or {}
        row = {"threshold_rpm": self.raw.get("threshold_rpm")}
        row.update({f"unstable_mode.{k}": v for k, v in um.items() if not isinstance(v, (list, dict, np.ndarray))})
        return pd.DataFrame([row])


def _probe(raw: Mapping[str, Any], station: int) -> Mapping[str, Any]:
    """The record of probe `station` in a result's ``probes``."""
    for p in raw["probes"]:
        if p["station"] == station:
            return p
    raise KeyError(f"station {station} is not a probe of this result; probes: {[p['station'] for p in raw['probes']]}")


class Response(Result):
    """An unbalance response: ``speeds_rpm`` (n,), per probe station (``probes``, a list of
    records) ``x_amplitude``, ``y_amplitude`` (zero-to-peak, m), ``x_phase_deg``,
    ``y_phase_deg``, ``major_axis``, ``minor_axis`` (arrays over the speeds), and the refined
    ``peaks`` with their amplification factors and API 684 margins."""

    def __init__(self, raw):
        super().__init__(raw)
        self.speeds_rpm = np.asarray(raw["speeds_rpm"], dtype=float)

    def probe(self, station: int) -> Mapping[str, Any]:
        """The record of one probe station."""
        return _probe(self.raw, station)

    def to_frame(self):
        """One row per speed and probe station."""
        pd = _pandas()
        keys = ("x_amplitude", "x_phase_deg", "y_amplitude", "y_phase_deg", "major_axis", "minor_axis")
        frames = [pd.DataFrame({"speed_rpm": self.speeds_rpm, "station": p["station"], **{k: np.asarray(p[k], dtype=float) for k in keys}})
                  for p in self.raw["probes"]]
        return pd.concat(frames, ignore_index=True)

    def plot(self, ax=None):
        """The major axis of the orbit against speed at every probe; returns the figure."""
        plt = _pyplot()
        fig, ax = (ax.figure, ax) if ax is not None else plt.subplots()
        for p in self.raw["probes"]:
            ax.semilogy(self.speeds_rpm, np.asarray(p["major_axis"], dtype=float), label=f"station {p['station']}")
        ax.set_xlabel("speed (rpm)")
        ax.set_ylabel("major axis, zero-to-peak (m)")
        ax.set_title("unbalance response")
        ax.legend(fontsize="small")
        return fig


class Simulation(Result):
    """A time history: ``time`` (s), ``speed`` (rpm), per probe (``probes``) ``x`` and ``y``
    (m), the friction interfaces' relative tilt (``interface_tilt``), and the method and step
    statistics in ``raw``."""

    def __init__(self, raw):
        super().__init__(raw)
        self.time = np.asarray(raw["time"], dtype=float)

    def probe(self, station: int) -> Mapping[str, Any]:
        """The record of one probe station."""
        return _probe(self.raw, station)

    def to_frame(self):
        """One column per probe coordinate, indexed by time."""
        pd = _pandas()
        cols = {"speed_rpm": np.asarray(self.raw["speed"], dtype=float)}
        for p in self.raw["probes"]:
            cols[f"x{p['station']}"] = np.asarray(p["x"], dtype=float)
            cols[f"y{p['station']}"] = np.asarray(p["y"], dtype=float)
        return pd.DataFrame(cols, index=pd.Index(self.time, name="time_s"))

    def plot(self, ax=None):
        """x of every probe against time; returns the figure."""
        plt = _pyplot()
        fig, ax = (ax.figure, ax) if ax is not None else plt.subplots()
        for p in self.raw["probes"]:
            ax.plot(self.time, np.asarray(p["x"], dtype=float), label=f"x, station {p['station']}")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("displacement (m)")
        ax.set_title(f"simulation ({self.raw.get('method')})")
        ax.legend(fontsize="small")
        return fig


class Model:
    """A rotor model read from a whirl model file.

    Build one with ``whirl.load(path)`` or ``Model.from_toml(text)``; ``changed({...})`` gives a
    new model with study-file changes applied (dotted paths into the model file, values in the
    model file's own units)."""

    __slots__ = ("_m",)

    def __init__(self, inner: "_whirl.Model"):
        self._m = inner

    @classmethod
    def from_toml(cls, text: str, path: str = "<string>") -> "Model":
        """The model of a model file's text; ``path`` names it in error messages."""
        return cls(_whirl.Model.from_toml(text, path))

    @property
    def title(self) -> str:
        return self._m.title

    @property
    def units(self) -> str:
        """``"si"`` or ``"us"``: the model file's units (results are SI either way)."""
        return self._m.units

    @property
    def n_stations(self) -> int:
        return self._m.n_stations

    @property
    def text(self) -> str:
        """The model file's TOML text (after any changes)."""
        return self._m.text

    def changed(self, changes: Mapping[str, Any]) -> "Model":
        """A new model with ``{"interface.0.moment_damping": 1.5e5, ...}`` applied in order."""
        return Model(self._m.changed(dict(changes)))

    def modes(self, speed_rpm: float, n: Optional[int] = None) -> Modes:
        """The modes at ``speed_rpm``, the ``n`` lowest (all when ``None``)."""
        return Modes(self._m.modes(float(speed_rpm), n))

    def campbell(self, speeds_rpm: Iterable[float], modes: int = 6, progress=None) -> Campbell:
        """The Campbell diagram over increasing ``speeds_rpm``, ``modes`` modes followed.
        ``progress``: a callable ``(task, done, total)``, called at most every 0.1 s."""
        return Campbell(self._m.campbell([float(s) for s in np.asarray(list(speeds_rpm), dtype=float)], int(modes), progress))

    def threshold(self, lo_rpm: float, hi_rpm: float, step: float = 100.0, progress=None) -> Threshold:
        """The threshold speed of instability in ``[lo_rpm, hi_rpm]``, scanned every ``step`` rpm.
        ``progress``: a callable ``(task, done, total)``, called at most every 0.1 s."""
        return Threshold(self._m.threshold(float(lo_rpm), float(hi_rpm), float(step), progress))

    def level1(self, speed_rpm: float, stages) -> Result:
        """The API 617 Level I screen at ``speed_rpm`` for ``stages``, each
        ``(station, power W, diameter m, height m, density ratio, "centrifugal" | "axial")``."""
        st = [(int(a), float(p), float(d), float(h), float(r), str(k)) for a, p, d, h, r, k in stages]
        return Result(self._m.level1(float(speed_rpm), st))

    def bearing(self, name: str, speeds_rpm: Iterable[float]) -> Result:
        """A journal bearing computed from its geometry versus speed: ``eccentricity``,
        ``attitude_deg``, ``x``, ``y`` (the locus), ``sommerfeld``, ``min_film``,
        ``peak_pressure`` and ``kxx`` … ``cyy`` (SI), arrays over ``speeds_rpm``; for an annular
        seal (``[bearing.seal]``) ``leakage``, ``axial_reynolds``, ``friction_factor``,
        ``k_direct``, ``k_cross``, ``c_direct``, ``c_cross``, ``mass`` and
        ``whirl_frequency_ratio``."""
        return Result(self._m.bearing(str(name), [float(s) for s in speeds_rpm]))

    def unbalance_threshold(self, lo_rpm: float, hi_rpm: float, unbalance, step: float = 100.0) -> Result:
        """The threshold set by the steady response to ``unbalance`` (``[(station, kg·m, deg)]``):
        the first speed where that response is unstable to a small whirl, the friction interface
        stuck or, where it slips, its tangent averaged over the response (by harmonic balance), as
        ``whirl threshold --unbalance``: ``threshold_rpm`` (None: stable),
        ``slip_amplitude_at_threshold`` and per scan speed ``forward_tilt``, ``backward_tilt``,
        ``slip_amplitude``, ``first_slip`` (rad), ``slipping``, ``instability`` (``−min ζ``)."""
        ub = [(int(s), float(m), float(d)) for s, m, d in unbalance]
        return Result(self._m.unbalance_threshold(float(lo_rpm), float(hi_rpm), ub, float(step)))

    def harmonic_balance(self, speed_rpm: float, unbalance=(), gravity: bool = False, harmonics: int = 9,
                         samples: Optional[int] = None, probes: Iterable[int] = (),
                         self_excited: bool = False) -> Result:
        """The periodic steady response of a model with friction joints to ``unbalance``
        (``[(station, kg·m, deg)]``) and, with ``gravity``, its weight, by harmonic balance, as
        ``whirl harmonic-balance --json``: per probe ``x`` and ``y`` as ``[re, im]`` for each
        harmonic 0 … ``harmonics`` of the fundamental ``frequency_hz`` (m), per joint its
        ``relative`` motion's harmonics, ``tilt_amplitude`` (rad), ``work_per_period`` on the
        rotor (J; > 0 feeds the motion) and ``peak_moment`` (N·m), with ``iterations`` and
        ``residual``. With ``self_excited`` (no unbalance), the friction whirl at its own
        frequency, started from the describing function's limit cycle
        (``describing_function``: its ``frequency_hz`` and ``tilt_amplitude``)."""
        ub = [(int(s), float(m), float(d)) for s, m, d in unbalance]
        return Result(self._m.harmonic_balance(float(speed_rpm), ub, bool(gravity), int(harmonics),
                                               None if samples is None else int(samples), [int(p) for p in probes],
                                               bool(self_excited)))

    def friction(self, name: str, speed_rpm: float = 0.0, amplitudes_rad=None) -> Result:
        """The describing function of the friction interface ``name`` at ``speed_rpm``: in-phase
        ``stiffness`` (N·m/rad), ``tangential_moment`` (N·m) and ``energy_per_cycle`` (J) over
        ``amplitude`` (rad; ``amplitudes_rad = (lo, hi, n)``, logarithmic, or around the joint's
        slip range), with its ``summary`` (slip moment, stuck stiffness, first and full slip,
        slices)."""
        rng = None if amplitudes_rad is None else (float(amplitudes_rad[0]), float(amplitudes_rad[1]), int(amplitudes_rad[2]))
        return Result(self._m.friction(str(name), float(speed_rpm), rng))

    def free_free(self, speed_rpm: float = 0.0, n: Optional[int] = None) -> Modes:
        """The free-free modes (ground connections and non-rotating shafts removed)."""
        return Modes(self._m.free_free(float(speed_rpm), n))

    def critical_map(self, bearings: Iterable[str] = (), k_lo: Optional[float] = None, k_hi: Optional[float] = None,
                     points: int = 25, modes: int = 4) -> Result:
        """Undamped critical speeds against the stiffness of ``bearings`` (N/m; all bearings when empty)."""
        return Result(self._m.critical_map([str(b) for b in bearings], k_lo, k_hi, int(points), int(modes)))

    def modal_damping(self, connection: str, frequency_hz: float, damping_ratio: float, *, speed_rpm: float = 0.0,
                      free_free: bool = False, c_range=(1e-2, 1e8)) -> Result:
        """The moment damping (N·m·s/rad) of the interface(s) ``connection`` that gives the mode
        nearest ``frequency_hz`` a measured ``damping_ratio`` (a rap test; App. B eq. 1):
        ``first_order`` (eq. 1), ``solutions`` (exact, ascending), ``max_damping_ratio`` and
        ``max_at`` (the most damping the interface gives the mode), ``curve``, as
        ``whirl modal-damping --json``."""
        return Result(self._m.modal_damping(str(connection), float(frequency_hz), float(damping_ratio), float(speed_rpm), bool(free_free),
                                            (float(c_range[0]), float(c_range[1]))))

    def limit_cycle(self, speed_rpm: float, amplitudes_rad=(1e-9, 0.1)) -> Result:
        """The friction interface's limit cycle at ``speed_rpm`` by its describing function."""
        raw = self._m.limit_cycle(float(speed_rpm), (float(amplitudes_rad[0]), float(amplitudes_rad[1])))
        lc = raw.get("limit_cycle")
        # as the command line has them: the cycle's frequency and amplitudes at the top
        raw = {"frequency_hz": None if lc is None else lc["frequency_hz"], "interfaces": [] if lc is None else lc["interfaces"], **raw}
        return Result(raw)

    def response(self, unbalance, speeds_rpm: Iterable[float], probes: Iterable[int] = (), operating_rpm=None,
                 excitation_ratio: float = 1.0) -> Response:
        """The unbalance response: ``unbalance`` a list of ``(station, kg·m, phase deg)``, at the
        ``probes`` stations (all when empty); API 684 margins against ``operating_rpm = (min, max)``;
        ``excitation_ratio`` the forcing frequency over the speed (asynchronous excitation;
        negative: a force turning backward)."""
        ub = [(int(s), float(m), float(p)) for s, m, p in unbalance]
        op = None if operating_rpm is None else (float(operating_rpm[0]), float(operating_rpm[1]))
        return Response(self._m.response(ub, [float(s) for s in speeds_rpm], [int(p) for p in probes], op, float(excitation_ratio)))

    def simulate(self, speed_rpm: float, duration: float, dt: float = 1e-4, *, end_rpm: Optional[float] = None,
                 unbalance=(), initial=(), initial_velocity=(), probes: Iterable[int] = (), gravity: bool = False,
                 tolerance: float = 1e-6, method: str = "auto", rho_inf: float = 0.8, band_hz: Optional[float] = None,
                 progress=None) -> Simulation:
        """A time history of ``duration`` s from ``speed_rpm`` (to ``end_rpm`` for a run-up or
        coast-down), sampled every ``dt`` s. ``unbalance``: ``(station, kg·m, deg)``; ``initial`` and
        ``initial_velocity``: ``(station, dof, value)``, dof 0 x, 1 y, 2 θx, 3 θy; ``method``:
        ``"auto"``, ``"exact"`` or ``"generalized-alpha"``; ``tolerance`` 0 for fixed steps."""
        return Simulation(self._m.simulate(
            float(speed_rpm), float(duration), float(dt), end_rpm=None if end_rpm is None else float(end_rpm),
            unbalance=[(int(s), float(m), float(p)) for s, m, p in unbalance],
            initial=[(int(s), int(d), float(v)) for s, d, v in initial],
            initial_velocity=[(int(s), int(d), float(v)) for s, d, v in initial_velocity],
            probes=[int(p) for p in probes], gravity=bool(gravity), tolerance=float(tolerance), method=str(method),
            rho_inf=float(rho_inf), band_hz=None if band_hz is None else float(band_hz), progress=progress))

    def __getstate__(self):
        return (self._m.text, self._m.path)

    def __setstate__(self, state):
        self._m = _whirl.Model.from_toml(*state)

    def __repr__(self) -> str:
        return repr(self._m)


def fit(path, speeds_rpm: Iterable[float] = range(0, 15001, 1000), fit_target: Optional[float] = None, stress_rpm: float = 0.0) -> Result:
    """The interference fits of a fit file (TOML) over ``speeds_rpm``: pressure, contact loss and
    stresses (SI), and the interference giving ``fit_target`` m at rest when given."""
    return Result(_whirl.fit(str(path), [float(s) for s in speeds_rpm], fit_target, float(stress_rpm)))


def decay(signal, dt: float, bands=(), name: str = "signal") -> Result:
    """A measured free decay's modes: ``signal`` sampled every ``dt`` s, one mode per band
    ``(lo_hz, hi_hz)`` (none: around the spectrum's largest peak); each with ``frequency_hz``,
    ``damping_ratio``, ``log_dec``, their 95 % intervals and the cycles fitted (``modes``)."""
    return Result(_whirl.decay([float(v) for v in signal], float(dt), [(float(a), float(b)) for a, b in bands], str(name)))


def frf(frequency_hz, response, kind: str = "accelerance") -> Result:
    """A one-degree-of-freedom ``stiffness``, ``damping``, ``mass`` (SI, with 95 % intervals)
    fitted to a measured frequency response: ``response`` complex per ``frequency_hz`` (real
    values are taken as the magnitude alone); ``kind`` receptance, mobility or accelerance."""
    import numpy as np

    h = np.asarray(response)
    f = [float(v) for v in frequency_hz]
    if np.iscomplexobj(h):
        return Result(_whirl.frf(f, [float(v) for v in h.real], [float(v) for v in h.imag], str(kind)))
    return Result(_whirl.frf(f, [float(v) for v in h], None, str(kind)))


def runup(keyphasor, probes, dt: float, *, t0: float = 0.0, revolutions: int = 4, lines: int = 60,
          resolution_hz: Optional[float] = None, max_ratio: float = 0.95, min_amplitude: float = 0.0) -> Result:
    """A measured run-up or coast-down, as ``whirl runup`` reads it: ``keyphasor`` (once per
    revolution) and ``probes`` (a mapping of names to samples; two probes 90° apart, the second
    ahead in the direction of rotation, also give the whirl's direction) sampled every ``dt`` s
    from ``t0``. Gives ``speed_range_rpm``, ``synchronous`` (``speed_rpm``, per probe
    ``amplitude`` and ``phase_lag_deg``, one point per ``revolutions``), ``subsynchronous`` (the
    component tracked per waterfall line) and ``whirl`` (each interval of sub-synchronous whirl:
    ``start_rpm``, ``stop_rpm``, ``frequency_hz``, ``growth_per_s``, ``direction``)."""
    named = [(str(k), [float(v) for v in x]) for k, x in dict(probes).items()]
    return Result(_whirl.runup([float(v) for v in keyphasor], named, float(dt), float(t0), int(revolutions), int(lines),
                               None if resolution_hz is None else float(resolution_hz), float(max_ratio), float(min_amplitude)))


def update(model_path, update_path) -> Result:
    """The model file ``model_path`` updated to the measured values of the updating file
    ``update_path``, as ``whirl update --json``: ``parameters`` (fitted ``value`` and ``std`` in
    the model file's units), ``targets`` (``model``, ``normalized_residual``), ``chi2``,
    ``correlation``, ``undetermined`` and every combination of the choices tried."""
    return Result(_whirl.update(str(model_path), str(update_path)))


def load(path) -> Model:
    """The model of a whirl model file (TOML)."""
    return Model(_whirl.load(str(path)))


from .study import MonteCarlo, Sobol, monte_carlo, sobol  # noqa: E402  (after Model, which it uses)
from .ross import RossImportError, from_ross, load_ross  # noqa: E402
