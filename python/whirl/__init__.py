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

__all__ = ["Model", "load", "WhirlError", "Modes", "Campbell", "Threshold", "__version__"]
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

    def campbell(self, speeds_rpm: Iterable[float], modes: int = 6) -> Campbell:
        """The Campbell diagram over increasing ``speeds_rpm``, ``modes`` modes followed."""
        return Campbell(self._m.campbell([float(s) for s in np.asarray(list(speeds_rpm), dtype=float)], int(modes)))

    def threshold(self, lo_rpm: float, hi_rpm: float, step: float = 100.0) -> Threshold:
        """The threshold speed of instability in ``[lo_rpm, hi_rpm]``, scanned every ``step`` rpm."""
        return Threshold(self._m.threshold(float(lo_rpm), float(hi_rpm), float(step)))

    def __getstate__(self):
        return (self._m.text, self._m.path)

    def __setstate__(self, state):
        self._m = _whirl.Model.from_toml(*state)

    def __repr__(self) -> str:
        return repr(self._m)


def load(path) -> Model:
    """The model of a whirl model file (TOML)."""
    return Model(_whirl.load(str(path)))
