"""Monte Carlo studies over uncertain model parameters, on this machine or on a Dask cluster.

    >>> import numpy as np, whirl
    >>> from scipy import stats
    >>> m = whirl.load("examples/jafri/single_disk_tight.toml")
    >>> mc = whirl.monte_carlo(m, {"interface.0.moment_damping": stats.lognorm(0.5, scale=3e4)},
    ...                        n=64, range=(0, 15000), seed=1)
    >>> mc.percentiles([5, 50, 95]); mc.probability_unstable_below(9000)

The samples are drawn in the calling process from ``numpy.random.default_rng(seed)`` before
anything runs, so the same seed gives the same samples, and the same results, whatever the
engine and the number of workers. A sample whose analysis fails keeps its error in ``errors``
(and NaN in the arrays); the others still run.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, Mapping, Optional, Sequence

import numpy as np


def _draw(dist: Any, n: int, rng: np.random.Generator) -> np.ndarray:
    """n samples of a parameter: a frozen ``scipy.stats`` distribution (anything with
    ``rvs(size=, random_state=)``) or an array of at least n given samples."""
    if hasattr(dist, "rvs"):
        return np.asarray(dist.rvs(size=n, random_state=rng), dtype=float)
    a = np.asarray(dist, dtype=float).ravel()
    if len(a) < n:
        raise ValueError(f"a parameter given as samples needs at least n = {n} of them, not {len(a)}")
    return a[:n]


def _first_forward_critical(model, speeds) -> float:
    c = model.campbell(speeds, modes=6)
    fwd = [cs["speed_rpm"] for cs in c.critical_speeds if cs["whirl"] == "forward"]
    return min(fwd) if fwd else math.nan


def run_sample(model, changes: Mapping[str, float], analysis: str, options: Mapping[str, Any]) -> Dict[str, Any]:
    """One sample: the changed model's threshold (and first forward critical speed). Returns
    ``threshold_rpm`` and ``first_critical_rpm`` (NaN where there is none) and ``error`` (None,
    or the message of the failure)."""
    try:
        m = model.changed(dict(changes))
        out = {"threshold_rpm": math.nan, "first_critical_rpm": math.nan, "error": None}
        if analysis == "threshold":
            lo, hi = options.get("range", (0.0, 15000.0))
            t = m.threshold(lo, hi, options.get("step", 100.0)).threshold_rpm
            out["threshold_rpm"] = math.nan if t is None else float(t)
            speeds = options.get("speeds")
            if speeds is not None:
                out["first_critical_rpm"] = _first_forward_critical(m, speeds)
        elif analysis == "first_critical":
            out["first_critical_rpm"] = _first_forward_critical(m, options.get("speeds", np.arange(0.0, 15001.0, 250.0)))
        else:
            raise ValueError(f"analysis = {analysis!r}: valid values are 'threshold' and 'first_critical'")
        return out
    except Exception as e:  # a failed sample is reported in its row
        return {"threshold_rpm": math.nan, "first_critical_rpm": math.nan, "error": f"{type(e).__name__}: {e}"}


class MonteCarlo:
    """The samples (``samples[path]``, arrays over the samples), their results
    (``threshold_rpm``, ``first_critical_rpm``: NaN where stable or not computed) and ``errors``
    (one entry per sample: None or the failure's message)."""

    def __init__(self, samples: Dict[str, np.ndarray], rows: Sequence[Dict[str, Any]]):
        self.samples = samples
        self.threshold_rpm = np.array([r["threshold_rpm"] for r in rows], dtype=float)
        self.first_critical_rpm = np.array([r["first_critical_rpm"] for r in rows], dtype=float)
        self.errors = [r["error"] for r in rows]

    @property
    def n(self) -> int:
        return len(self.threshold_rpm)

    def percentiles(self, q=(5, 50, 95), of: str = "threshold_rpm", stable_as: float = math.inf) -> np.ndarray:
        """Percentiles of ``of`` over the samples that did not fail, a stable sample counting as
        ``stable_as`` (default +inf: a stable rotor's threshold lies above any speed)."""
        v = getattr(self, of)
        ok = np.array([e is None for e in self.errors])
        v = np.where(np.isnan(v), stable_as, v)[ok]
        # no interpolation between samples: a percentile among the stable ones is +inf, not nan
        return np.percentile(v, q, method="inverted_cdf") if len(v) else np.full(np.shape(q), math.nan)

    def probability_unstable_below(self, speed_rpm: float) -> float:
        """The fraction of the samples that did not fail whose threshold lies below ``speed_rpm``."""
        ok = np.array([e is None for e in self.errors])
        t = self.threshold_rpm[ok]
        return float(np.mean(np.nan_to_num(t, nan=math.inf) < speed_rpm)) if len(t) else math.nan

    def influence(self, of: str = "threshold_rpm") -> list:
        """The parameters ranked by the magnitude of Spearman's rank correlation with ``of``
        (stable samples ranked above every threshold): ``[(path, rho), ...]``."""
        v = np.nan_to_num(getattr(self, of), nan=math.inf)
        ok = np.array([e is None for e in self.errors])

        def ranks(x):
            r = np.empty(len(x))
            r[np.argsort(x, kind="stable")] = np.arange(len(x))
            return r

        out = []
        for k, s in self.samples.items():
            a, b = ranks(s[ok]), ranks(v[ok])
            rho = float(np.corrcoef(a, b)[0, 1]) if ok.sum() > 2 and np.std(a) > 0 and np.std(b) > 0 else math.nan
            out.append((k, rho))
        return sorted(out, key=lambda kv: -abs(kv[1]) if not math.isnan(kv[1]) else 0.0)

    def to_frame(self):
        from . import _pandas

        pd = _pandas()
        return pd.DataFrame({**self.samples, "threshold_rpm": self.threshold_rpm,
                             "first_critical_rpm": self.first_critical_rpm, "error": self.errors})

    def __repr__(self):
        return f"MonteCarlo(n={self.n}, parameters={list(self.samples)}, failed={sum(e is not None for e in self.errors)})"


def monte_carlo(model, params: Mapping[str, Any], n: int, analysis: str = "threshold", *, client=None,
                seed: Optional[int] = None, workers: Optional[int] = None, **options) -> MonteCarlo:
    """Sample the uncertain ``params`` (dotted path → frozen ``scipy.stats`` distribution or
    array of samples, values in the model file's units) ``n`` times and run ``analysis`` on
    every changed model: ``"threshold"`` (options ``range=(lo_rpm, hi_rpm)``, ``step=``, and
    ``speeds=`` to add the first forward critical speed) or ``"first_critical"`` (``speeds=``).

    ``client``: a ``dask.distributed.Client`` to run the samples on its workers; None runs them
    on this machine's cores (``workers`` threads; the analyses release the GIL)."""
    if n < 1:
        raise ValueError(f"n = {n}: need at least one sample")
    rng = np.random.default_rng(seed)
    samples = {k: _draw(d, n, rng) for k, d in params.items()}
    changes = [{k: float(v[i]) for k, v in samples.items()} for i in range(n)]
    if client is None:
        with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
            rows = list(pool.map(lambda ch: run_sample(model, ch, analysis, options), changes))
    else:
        futures = client.map(run_sample, [model] * n, changes, [analysis] * n, [options] * n, pure=False)
        rows = client.gather(futures)
    return MonteCarlo(samples, rows)
