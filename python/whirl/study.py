"""Monte Carlo studies and Sobol' indices over uncertain model parameters, on this machine or on
a Dask cluster.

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


def _limit_cycle(model, options) -> Dict[str, float]:
    """The describing-function limit cycle at ``speed_rpm``: its tilt amplitude across the first
    friction interface and its frequency (NaN where there is none)."""
    if "speed_rpm" not in options:
        raise ValueError("analysis = 'limit_cycle' needs speed_rpm=")
    lc = model.limit_cycle(options["speed_rpm"], options.get("amplitudes_rad", (1e-9, 0.1)))
    c = lc.raw.get("limit_cycle")
    if not c:
        return {"tilt_amplitude": math.nan, "frequency_hz": math.nan}
    return {"tilt_amplitude": float(c["interfaces"][0]["tilt_amplitude"]), "frequency_hz": float(c["frequency_hz"])}


def _threshold(model, options) -> Dict[str, float]:
    lo, hi = options.get("range", (0.0, 15000.0))
    t = model.threshold(lo, hi, options.get("step", 100.0)).threshold_rpm
    out = {"threshold_rpm": math.nan if t is None else float(t), "first_critical_rpm": math.nan}
    if options.get("speeds") is not None:
        out["first_critical_rpm"] = _first_forward_critical(model, options["speeds"])
    return out


_ANALYSES = {
    "threshold": _threshold,
    "first_critical": lambda m, o: {"first_critical_rpm": _first_forward_critical(m, o.get("speeds", np.arange(0.0, 15001.0, 250.0)))},
    "limit_cycle": _limit_cycle,
}


def run_sample(model, changes: Mapping[str, float], analysis, options: Mapping[str, Any]) -> Dict[str, Any]:
    """One sample: ``analysis`` of the changed model — a built-in name (``"threshold"``:
    ``threshold_rpm`` and, with ``speeds=``, ``first_critical_rpm``; ``"first_critical"``;
    ``"limit_cycle"``: ``tilt_amplitude`` and ``frequency_hz`` at ``speed_rpm=``) or a callable
    ``analysis(model, **options)`` returning a mapping of names to numbers (None as NaN). Returns
    those results and ``error`` (None, or the message of the failure)."""
    try:
        m = model.changed(dict(changes))
        if callable(analysis):
            res = analysis(m, **options)
        elif analysis in _ANALYSES:
            res = _ANALYSES[analysis](m, options)
        else:
            raise ValueError(f"analysis = {analysis!r}: valid values are {', '.join(repr(k) for k in _ANALYSES)} or a callable")
        out = {str(k): (math.nan if v is None else float(v)) for k, v in dict(res).items()}
        out["error"] = None
        return out
    except Exception as e:  # a failed sample is reported in its row
        return {"error": f"{type(e).__name__}: {e}"}


def _run(model, changes: Sequence[Mapping[str, float]], analysis, options, client, workers) -> list:
    """Every sample's row, on this machine's cores or on a Dask client's workers, in order."""
    n = len(changes)
    if client is None:
        with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
            return list(pool.map(lambda ch: run_sample(model, ch, analysis, options), changes))
    futures = client.map(run_sample, [model] * n, list(changes), [analysis] * n, [options] * n, pure=False)
    return client.gather(futures)


def monte_carlo(model, params: Mapping[str, Any], n: int, analysis="threshold", *, client=None,
                seed: Optional[int] = None, workers: Optional[int] = None, **options) -> "MonteCarlo":
    """Sample the uncertain ``params`` (dotted path → frozen ``scipy.stats`` distribution or
    array of samples, values in the model file's units) ``n`` times and run ``analysis`` on
    every changed model: ``"threshold"`` (options ``range=(lo_rpm, hi_rpm)``, ``step=``, and
    ``speeds=`` to add the first forward critical speed), ``"first_critical"`` (``speeds=``),
    ``"limit_cycle"`` (``speed_rpm=``, ``amplitudes_rad=``) or any callable
    ``analysis(model, **options)`` returning a mapping of names to numbers.

    ``client``: a ``dask.distributed.Client`` to run the samples on its workers; None runs them
    on this machine's cores (``workers`` threads; the analyses release the GIL)."""
    if n < 1:
        raise ValueError(f"n = {n}: need at least one sample")
    rng = np.random.default_rng(seed)
    samples = {k: _draw(d, n, rng) for k, d in params.items()}
    changes = [{k: float(v[i]) for k, v in samples.items()} for i in range(n)]
    return MonteCarlo(samples, _run(model, changes, analysis, options, client, workers))


def _columns(rows: Sequence[Dict[str, Any]]) -> Dict[str, np.ndarray]:
    """The rows' results as arrays over the samples, NaN in a failed sample's row."""
    names = []
    for r in rows:
        names += [k for k in r if k != "error" and k not in names]
    return {k: np.array([r.get(k, math.nan) for r in rows], dtype=float) for k in names}


class MonteCarlo:
    """The samples (``samples[path]``, arrays over the samples), their results (``results[name]``
    and as attributes: ``threshold_rpm``, ``first_critical_rpm``, … NaN where stable, not computed
    or failed) and ``errors`` (one entry per sample: None or the failure's message)."""

    def __init__(self, samples: Dict[str, np.ndarray], rows: Sequence[Dict[str, Any]]):
        self.samples = samples
        self.results = _columns(rows)
        self.errors = [r["error"] for r in rows]

    def __getattr__(self, name: str) -> np.ndarray:
        results = self.__dict__.get("results", {})
        if name in results:
            return results[name]
        if name in ("threshold_rpm", "first_critical_rpm") and "errors" in self.__dict__:
            return np.full(len(self.__dict__["errors"]), math.nan)
        raise AttributeError(f"no result {name!r}; the results are {sorted(results)}")

    @property
    def n(self) -> int:
        return len(self.errors)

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
        return pd.DataFrame({**self.samples, **self.results, "error": self.errors})

    def __repr__(self):
        return f"MonteCarlo(n={self.n}, parameters={list(self.samples)}, failed={sum(e is not None for e in self.errors)})"


class Sobol:
    """Sobol' sensitivity indices of one result over the parameters: ``first_order[path]`` (the
    share of the result's variance the parameter explains alone) and ``total[path]`` (with all
    its interactions), from ``n`` base samples (``n (d + 2)`` analyses); ``variance`` of the
    result; ``errors``, the failures among the analyses (a failed analysis leaves its base row
    out of every estimate, as does a NaN result without ``stable_as``)."""

    def __init__(self, first_order, total, variance, n, errors):
        self.first_order, self.total, self.variance, self.n, self.errors = first_order, total, variance, n, errors

    def ranking(self) -> list:
        """The parameters by their total index, largest first: ``[(path, total), ...]``."""
        return sorted(self.total.items(), key=lambda kv: (math.isnan(kv[1]), -kv[1] if not math.isnan(kv[1]) else 0.0))

    def __repr__(self):
        return f"Sobol(n={self.n}, first_order={self.first_order}, total={self.total})"


def sobol(model, params: Mapping[str, Any], n: int, analysis="threshold", *, of: str = "threshold_rpm",
          stable_as: Optional[float] = None, client=None, seed: Optional[int] = None,
          workers: Optional[int] = None, **options) -> Sobol:
    """Sobol' indices of the result ``of`` of ``analysis`` (as in :func:`monte_carlo`) over the
    independent ``params`` (dotted path → frozen distribution with ``rvs``), by Saltelli's
    scheme: two independent sample matrices A and B of ``n`` rows and, for each parameter i, A
    with its column i from B; first-order indices by Saltelli et al. (2010),
    ``S_i = mean(f_B (f_ABi − f_A)) / V``, total ones by Jansen (1999),
    ``S_Ti = mean((f_A − f_ABi)²) / (2V)``, V the variance of f over A and B together.

    A NaN result counts as ``stable_as`` when given — for the threshold (a stable sample) it
    defaults to the top of ``range`` — and otherwise leaves its base row out, as a failed
    analysis does; the ``n (d + 2)`` analyses run on this machine's cores or on ``client``'s
    workers, the samples drawn from ``seed`` first, so that the indices do not depend on the
    engine."""
    if n < 2:
        raise ValueError(f"n = {n}: need at least two base samples")
    for k, d in params.items():
        if not hasattr(d, "rvs"):
            raise ValueError(f"{k}: Sobol' indices need a distribution (with rvs), not given samples")
    rng = np.random.default_rng(seed)
    names = list(params)
    a = {k: _draw(params[k], n, rng) for k in names}
    b = {k: _draw(params[k], n, rng) for k in names}
    blocks = [a, b] + [{k: (b[k] if k == i else a[k]) for k in names} for i in names]
    changes = [{k: float(blk[k][r]) for k in names} for blk in blocks for r in range(n)]
    rows = _run(model, changes, analysis, options, client, workers)
    if not any(of in r for r in rows):
        names = sorted({k for r in rows for k in r if k != "error"})
        raise ValueError(f"of = {of!r}: the analysis gives {names}" if names else f"every analysis failed: {rows[0]['error']}")
    if stable_as is None and analysis == "threshold" and of == "threshold_rpm":
        stable_as = float(options.get("range", (0.0, 15000.0))[1])
    f = np.array([r.get(of, math.nan) if r["error"] is None else math.nan for r in rows], dtype=float)
    if stable_as is not None:
        f = np.where(np.isnan(f) & np.array([r["error"] is None for r in rows]), stable_as, f)
    # a base row with a failed or missing result is left out of every estimate
    failed = np.isnan(f).reshape(len(blocks), n).any(axis=0)
    f = f.reshape(len(blocks), n)[:, ~failed]
    fa, fb = f[0], f[1]
    var = float(np.var(np.concatenate([fa, fb])))
    first, total = {}, {}
    for j, k in enumerate(names):
        fab = f[2 + j]
        first[k] = float(np.mean(fb * (fab - fa)) / var) if var > 0 else math.nan
        total[k] = float(np.mean((fa - fab) ** 2) / (2.0 * var)) if var > 0 else math.nan
    return Sobol(first, total, var, int((~failed).sum()), [r["error"] for r in rows if r["error"] is not None])
