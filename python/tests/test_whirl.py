"""Tests of the Python package against closed-form solutions and the command line.

Run from the repository root after `pip install .`: `python -m pytest python/tests`.
"""

import json
import math
import os
import pickle
import shutil
import subprocess

import numpy as np
import pytest

import whirl

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLE = os.path.join(ROOT, "examples", "friswell_5_9_1.toml")

# A Jeffcott rotor: a massless clamped-clamped shaft (two Euler-Bernoulli elements of 0.5 m,
# 40 mm diameter, E = 200 GPa) with a 20 kg point mass at mid-span, rotating (material) damping
# C_r = beta K_e and a non-rotating damper c_e at the mass. Its threshold speed is
# w_n (1 + c_e / (beta k)) with k = 192 EI / L^3 (Friswell et al. 2010, §5.8; Jafri 2007 eq. 2.6).
JEFFCOTT = """
units = "si"
[[material]]
name = "steel"
density = 0.0
e = 2.0e11
nu = 0.3
[[shaft]]
name = "rotor"
beam = "euler-bernoulli"
rotating_damping = {beta}
  [[shaft.element]]
  length = 0.5
  od = 0.04
  material = "steel"
  repeat = 2
[[disk]]
station = 2
mass = 20.0
[[tie]]
stations = [1, 0]
[[tie]]
stations = [3, 0]
[[bearing]]
name = "damper"
stations = [2, 0]
kxx = 0.0
cxx = {ce}
"""


def jeffcott(beta=2e-4, ce=150.0):
    return whirl.Model.from_toml(JEFFCOTT.format(beta=beta, ce=ce), "jeffcott.toml")


def jeffcott_exact(beta=2e-4, ce=150.0):
    ei = 2.0e11 * math.pi * 0.04**4 / 64.0
    k = 192.0 * ei / 1.0**3
    wn = math.sqrt(k / 20.0)
    return wn, (wn * (1.0 + ce / (beta * k)) * 30.0 / math.pi if beta > 0 else math.inf)


def test_threshold_of_the_jeffcott_rotor_is_the_closed_form():
    for beta, ce in [(2e-4, 150.0), (5e-4, 60.0)]:
        _, want = jeffcott_exact(beta, ce)
        t = jeffcott(beta, ce).threshold(0.0, 2.0 * want)
        assert t.threshold_rpm == pytest.approx(want, rel=1e-4)
        assert t.unstable_mode["whirl"] == "forward"


def test_modes_of_the_jeffcott_rotor_are_the_closed_form():
    wn, _ = jeffcott_exact(beta=0.0, ce=0.0)
    m = jeffcott(beta=0.0, ce=0.0).modes(0.0, n=2)
    assert m.frequency_hz.dtype == np.float64
    assert m.frequency_hz == pytest.approx([wn / (2 * math.pi)] * 2, rel=1e-9)
    assert m.damping_ratio == pytest.approx([0.0, 0.0], abs=1e-9)


def test_campbell_shapes_and_critical_speed():
    wn, _ = jeffcott_exact(beta=0.0, ce=0.0)
    speeds = np.linspace(0.0, 6000.0, 61)
    c = jeffcott(beta=0.0, ce=0.0).campbell(speeds, modes=2)
    assert c.speeds_rpm.shape == (61,)
    assert c.frequency_hz.shape == (2, 61) and c.damping_ratio.shape == (2, 61) and c.log_dec.shape == (2, 61)
    # a point mass has no gyroscopic moment: both whirls stay at w_n at every speed
    assert np.allclose(c.frequency_hz, wn / (2 * math.pi), rtol=1e-9)
    # the two whirls of an isotropic pair without gyroscopics cannot be told apart: the
    # critical speeds are those of both lines, forward or not
    crit = [cs["speed_rpm"] for cs in c.critical_speeds]
    assert crit and crit == pytest.approx([wn * 30 / math.pi] * len(crit), rel=1e-6)


def test_results_equal_the_command_line_json():
    exe = os.path.join(ROOT, "target", "release", "whirl")
    if not os.path.exists(exe):
        exe = shutil.which("whirl")
    if exe is None:
        pytest.skip("the whirl command is not built")
    cli = json.loads(subprocess.run([exe, "campbell", EXAMPLE, "--speeds", "0:4000:100", "--modes", "6", "--json"],
                                    capture_output=True, check=True).stdout)
    c = whirl.load(EXAMPLE).campbell(range(0, 4001, 100), modes=6)
    assert np.array_equal(c.frequency_hz, np.array([m["frequency_hz"] for m in cli["modes"]]))
    assert np.array_equal(c.log_dec, np.array([m["log_dec"] for m in cli["modes"]]))
    assert c.whirl == [m["whirl"] for m in cli["modes"]]


def test_changed_equals_the_edited_file_and_pickles():
    base = jeffcott()
    changed = base.changed({"bearing.0.cxx": 60.0, "shaft.0.rotating_damping": 5e-4})
    edited = jeffcott(beta=5e-4, ce=60.0)
    assert changed.threshold(0, 20000).threshold_rpm == edited.threshold(0, 20000).threshold_rpm
    assert base.threshold(0, 20000).threshold_rpm != changed.threshold(0, 20000).threshold_rpm
    again = pickle.loads(pickle.dumps(changed))
    assert again.threshold(0, 20000).threshold_rpm == changed.threshold(0, 20000).threshold_rpm
    assert again.text == changed.text


def test_errors_name_the_place_and_what_is_valid():
    with pytest.raises(whirl.WhirlError, match=r"bad\.toml:3:1: unknown field `foo`"):
        whirl.Model.from_toml('units = "si"\n[[shaft]]\nfoo = 1\n', "bad.toml")
    with pytest.raises(whirl.WhirlError, match="no key 'nothing'"):
        jeffcott().changed({"bearing.0.nothing.x": 1.0})
    with pytest.raises(whirl.WhirlError, match="must be a speed"):
        jeffcott().modes(float("nan"))
    with pytest.raises(whirl.WhirlError, match="step"):
        jeffcott().threshold(0, 1000, step=float("inf"))
    with pytest.raises(whirl.WhirlError):
        whirl.load(os.path.join(ROOT, "no-such-model.toml"))


def test_to_frame_and_plot():
    c = whirl.load(EXAMPLE).campbell(range(0, 4001, 500), modes=4)
    pd = pytest.importorskip("pandas")
    f = c.to_frame()
    assert isinstance(f, pd.DataFrame) and len(f) == 4 * 9
    assert f["frequency_hz"].to_numpy() == pytest.approx(c.frequency_hz.ravel())
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    fig = c.plot()
    assert len(fig.axes[0].lines) == 4 + 1


def _threshold_rpm(model):
    return model.threshold(0.0, 20000.0).threshold_rpm


@pytest.mark.skipif(not hasattr(os, "fork"), reason="fork is a Unix start method")
def test_models_go_to_forked_workers_after_an_analysis_in_the_parent():
    import multiprocessing

    base = jeffcott()
    base.campbell(np.linspace(0.0, 6000.0, 61), modes=2)  # a parallel sweep in the parent first
    cases = [base.changed({"bearing.0.cxx": c}) for c in (60.0, 150.0)]
    with multiprocessing.get_context("fork").Pool(2) as pool:
        got = pool.map_async(_threshold_rpm, cases).get(timeout=60)
    assert got == [_threshold_rpm(m) for m in cases]
    assert got[0] == pytest.approx(jeffcott_exact(2e-4, 60.0)[1], rel=1e-4)


def test_unbalance_response_of_the_jeffcott_rotor_is_the_closed_form():
    # X = U w^2 / sqrt((k - m w^2)^2 + (c w)^2) for an unbalance U (kg·m) at the mass
    ce, u = 150.0, 1e-4
    wn, _ = jeffcott_exact(beta=0.0, ce=0.0)
    k, m = 20.0 * wn**2, 20.0
    speeds = np.array([500.0, 4000.0, wn * 30 / math.pi, 9000.0])
    r = jeffcott(beta=0.0, ce=ce).response([(2, u, 0.0)], speeds, probes=[2])
    w = speeds * math.pi / 30
    want = u * w**2 / np.sqrt((k - m * w**2) ** 2 + (ce * w) ** 2)
    p = r.probe(2)
    assert r.speeds_rpm == pytest.approx(speeds)
    assert p["x_amplitude"] == pytest.approx(want, rel=1e-9)
    assert p["major_axis"] == pytest.approx(want, rel=1e-9)


def test_free_decay_in_time_is_the_closed_form():
    # x(t) = x0 e^{-z wn t} (cos wd t + z / sqrt(1 - z^2) sin wd t) from x(0) = x0 at rest
    ce, x0 = 150.0, 1e-5
    wn, _ = jeffcott_exact(beta=0.0, ce=0.0)
    z = ce / (2.0 * math.sqrt(20.0 * wn**2 * 20.0))
    wd = wn * math.sqrt(1 - z * z)
    s = jeffcott(beta=0.0, ce=ce).simulate(0.0, 0.2, 1e-4, initial=[(2, 0, x0)], probes=[2], method="exact")
    assert s.method == "exact" and s.time.shape == (2001,)
    want = x0 * np.exp(-z * wn * s.time) * (np.cos(wd * s.time) + z / math.sqrt(1 - z * z) * np.sin(wd * s.time))
    assert np.max(np.abs(s.probe(2)["x"] - want)) < 1e-9 * x0
    # generalized-alpha: its period error (w h)^2 / 12 = 2e-4 at h = 1e-4 s, accumulated over the
    # 15.6 cycles, lags the phase by up to 0.02 rad (an error of 9e-3 x0 at the decayed
    # amplitude, at fixed steps); the step control keeps it below half that
    g = jeffcott(beta=0.0, ce=ce).simulate(0.0, 0.2, 1e-4, initial=[(2, 0, x0)], probes=[2], method="generalized-alpha")
    assert g.method == "generalized-alpha"
    assert np.max(np.abs(g.probe(2)["x"] - want)) < 5e-3 * x0
    with pytest.raises(whirl.WhirlError, match="method"):
        jeffcott().simulate(0.0, 0.1, method="rk4")
    with pytest.raises(whirl.WhirlError, match="station 9"):
        jeffcott().simulate(0.0, 0.1, probes=[9])


class _Uniform:
    """A frozen distribution with scipy.stats' rvs interface (scipy itself is not needed)."""

    def __init__(self, lo, hi):
        self.lo, self.hi = lo, hi

    def rvs(self, size, random_state):
        return random_state.uniform(self.lo, self.hi, size)


def _jeffcott_study(n, **kw):
    params = {"bearing.0.cxx": _Uniform(40.0, 200.0), "shaft.0.rotating_damping": np.linspace(1e-4, 5e-4, n)}
    return whirl.monte_carlo(jeffcott(), params, n, range=(0.0, 40000.0), step=500.0, seed=7, **kw)


def test_monte_carlo_is_the_closed_form_and_repeatable():
    mc = _jeffcott_study(16)
    beta, ce = mc.samples["shaft.0.rotating_damping"], mc.samples["bearing.0.cxx"]
    want = np.array([jeffcott_exact(b, c)[1] for b, c in zip(beta, ce)])
    assert mc.errors == [None] * 16
    assert mc.threshold_rpm == pytest.approx(want, rel=1e-4)
    again = _jeffcott_study(16, workers=1)
    assert np.array_equal(again.threshold_rpm, mc.threshold_rpm)
    assert np.array_equal(again.samples["bearing.0.cxx"], mc.samples["bearing.0.cxx"])
    # the threshold grows with c_e / beta: both parameters matter, with opposite signs
    inf = dict(mc.influence())
    assert inf["bearing.0.cxx"] > 0 > inf["shaft.0.rotating_damping"]
    assert mc.probability_unstable_below(np.inf) == 1.0 and mc.probability_unstable_below(0.0) == 0.0
    assert mc.percentiles([0, 100]) == pytest.approx([want.min(), want.max()], rel=1e-4)


def test_a_failed_sample_is_reported_in_its_row():
    mc = whirl.monte_carlo(jeffcott(), {"bearing.0.cxx": [60.0, -1e30, 150.0]}, 3, range=(0.0, 40000.0), seed=1)
    assert mc.errors[0] is None and mc.errors[2] is None and "cxx" in mc.errors[1]
    assert np.isnan(mc.threshold_rpm[1]) and not np.isnan(mc.threshold_rpm[0])


def _ishigami_inputs(m):
    """The three inputs a sample wrote into the changed model (each shifted by 10)."""
    import tomllib

    t = tomllib.loads(m.text)
    return t["bearing"][0]["cxx"] - 10.0, t["bearing"][0]["kxx"] - 10.0, t["shaft"][0]["rotating_damping"] - 10.0


def _ishigami(m):
    x1, x2, x3 = _ishigami_inputs(m)
    return {"y": math.sin(x1) + 7.0 * math.sin(x2) ** 2 + 0.1 * x3**4 * math.sin(x1)}


ISHIGAMI = {"bearing.0.cxx": _Uniform(10 - math.pi, 10 + math.pi), "bearing.0.kxx": _Uniform(10 - math.pi, 10 + math.pi),
            "shaft.0.rotating_damping": _Uniform(10 - math.pi, 10 + math.pi)}


def test_sobol_indices_of_the_ishigami_function_are_the_closed_form():
    # Ishigami & Homma (1990), a = 7, b = 0.1: V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V1 = bπ⁴/5 +
    # b²π⁸/50 + 1/2, V2 = a²/8, V3 = 0, the x1–x3 interaction 8b²π⁸/225 (Saltelli et al. 2008)
    a, b, pi = 7.0, 0.1, math.pi
    v = a * a / 8 + b * pi**4 / 5 + b * b * pi**8 / 18 + 0.5
    v1, v2, v13 = b * pi**4 / 5 + b * b * pi**8 / 50 + 0.5, a * a / 8, 8 * b * b * pi**8 / 225
    s = whirl.sobol(jeffcott(), ISHIGAMI, 4096, _ishigami, of="y", seed=3)
    assert s.errors == [] and s.n == 4096
    want_first = {"bearing.0.cxx": v1 / v, "bearing.0.kxx": v2 / v, "shaft.0.rotating_damping": 0.0}
    want_total = {"bearing.0.cxx": (v1 + v13) / v, "bearing.0.kxx": v2 / v, "shaft.0.rotating_damping": v13 / v}
    for k in ISHIGAMI:
        # the estimators' standard errors at n = 4096 are about 0.01
        assert s.first_order[k] == pytest.approx(want_first[k], abs=0.04), k
        assert s.total[k] == pytest.approx(want_total[k], abs=0.04), k
    assert [k for k, _ in s.ranking()] == ["bearing.0.cxx", "bearing.0.kxx", "shaft.0.rotating_damping"]
    assert whirl.sobol(jeffcott(), ISHIGAMI, 4096, _ishigami, of="y", seed=3, workers=1).total == s.total


def test_monte_carlo_runs_any_analysis():
    # a callable's results become columns, as the built-in limit cycle's do: a Coulomb tilting
    # disk whirls at a* = M_s/(c_e ω_n) (theory manual §4.5), proportional to the slip moment
    coulomb = whirl.load(os.path.join(ROOT, "examples", "friction", "coulomb_tilting_disk.toml"))
    mc = whirl.monte_carlo(coulomb, {"interface.0.friction_moment": [1.0, 2.0, 4.0]}, 3, "limit_cycle", speed_rpm=12000.0, seed=1)
    assert mc.errors == [None] * 3
    ratio = mc.tilt_amplitude / mc.samples["interface.0.friction_moment"]
    assert ratio == pytest.approx([ratio[0]] * 3, rel=1e-6) and np.all(mc.frequency_hz > 0)
    mc = whirl.monte_carlo(jeffcott(), ISHIGAMI, 5, _ishigami, seed=2)
    assert mc.y == pytest.approx([_ishigami(jeffcott().changed({k: v[i] for k, v in mc.samples.items()}))["y"] for i in range(5)])
    assert set(mc.to_frame().columns) >= {"y", "error", "bearing.0.cxx"} if _has("pandas") else True
    with pytest.raises(AttributeError, match="results are"):
        mc.nothing


def _has(module):
    try:
        __import__(module)
        return True
    except ImportError:
        return False


def test_monte_carlo_on_a_dask_cluster_equals_the_local_run():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = _jeffcott_study(64, client=client)
    local = _jeffcott_study(64)
    assert remote.errors == [None] * 64
    assert np.array_equal(remote.threshold_rpm, local.threshold_rpm)
    # Sobol' indices from the same engines: the same numbers
    params = {"bearing.0.cxx": _Uniform(40.0, 200.0), "shaft.0.rotating_damping": _Uniform(1e-4, 5e-4)}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = whirl.sobol(jeffcott(), params, 16, range=(0.0, 40000.0), step=500.0, seed=5, client=client)
    local = whirl.sobol(jeffcott(), params, 16, range=(0.0, 40000.0), step=500.0, seed=5)
    assert remote.first_order == local.first_order and remote.total == local.total


def _same(py, cli, path="result"):
    """Every field of the command line's JSON equals the Python result's (null as None or NaN)."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), path
        for k, v in cli.items():
            if k in ("whirl_version", "model", "units"):
                continue
            assert k in py, f"{path}.{k} missing from the Python result"
            _same(py[k], v, f"{path}.{k}")
    elif isinstance(cli, list) and (isinstance(py, np.ndarray)):
        want = np.array([math.nan if x is None else x for x in cli], dtype=py.dtype if py.dtype.kind == "i" else float)
        assert py.shape == want.shape and np.array_equal(py, want, equal_nan=True), path
    elif isinstance(cli, list):
        assert isinstance(py, list) and len(py) == len(cli), path
        for i, (a, b) in enumerate(zip(py, cli)):
            _same(a, b, f"{path}[{i}]")
    elif cli is None:
        assert py is None or (isinstance(py, float) and math.isnan(py)), path
    else:
        assert py == cli, f"{path}: {py!r} against {cli!r}"


@pytest.mark.parametrize("case", ["modes", "threshold", "response", "simulate", "free_free", "critical_map", "limit_cycle", "level1", "fit", "bearing", "friction", "unbalance_threshold", "harmonic_balance", "self_excited"])
def test_every_result_equals_the_command_line_json(case):
    exe = os.path.join(ROOT, "target", "release", "whirl")
    if not os.path.exists(exe):
        pytest.skip("the whirl command is not built")
    jeff = os.path.join(ROOT, "examples", "jafri", "single_disk_tight.toml")
    m, j = whirl.load(EXAMPLE), whirl.load(jeff)
    coulomb = os.path.join(ROOT, "examples", "friction", "coulomb_tilting_disk.toml")
    fit_file = os.path.join(ROOT, "examples", "fit", "single_disk_loose.toml")
    journal = os.path.join(ROOT, "examples", "bearings", "rigid_rotor_short_bearings.toml")
    micro = os.path.join(ROOT, "examples", "jafri", "single_disk_loose_microslip.toml")
    gravity_fit = os.path.join(ROOT, "examples", "friction", "gravity_slipping_fit.toml")
    elliptical = os.path.join(ROOT, "examples", "friction", "elliptical_whirl.toml")
    # the run-up rotor's fit as a stick-slip joint (tests/disturbance.rs)
    jenkins = whirl.load(os.path.join(ROOT, "examples", "friction", "runup_through_fit.toml")).changed(
        {"interface.0.model": "stick-slip", "interface.0.moment_stiffness": 2000.0, "interface.0.friction_moment": 0.002})
    runs = {
        "bearing": (lambda: whirl.load(journal).bearing("left", np.arange(1000.0, 20001.0, 1000.0)), ["bearing", journal, "--name", "left", "--speeds", "1000:20000:1000"]),
        "level1": (lambda: m.level1(4000.0, [(3, 1.5e6, 0.3, 0.02, 1.4, "centrifugal")]), ["level1", EXAMPLE, "--speed", "4000", "--stage", "3:1500:0.3:0.02:1.4"]),
        "fit": (lambda: whirl.fit(fit_file, np.arange(0.0, 15001.0, 1000.0)), ["fit", fit_file, "--speeds", "0:15000:1000"]),
        "free_free": (lambda: m.free_free(0.0, n=4), ["free-free", EXAMPLE, "--modes", "4"]),
        "critical_map": (lambda: m.critical_map(points=9, modes=3), ["critical-map", EXAMPLE, "--points", "9", "--modes", "3"]),
        "limit_cycle": (lambda: whirl.load(coulomb).limit_cycle(12000.0), ["limit-cycle", coulomb, "--speed", "12000"]),
        "friction": (lambda: whirl.load(micro).friction("fit", 6000.0, (1e-5, 1e-2, 13)), ["friction", micro, "--name", "fit", "--speed", "6000", "--amplitudes", "1e-5:1e-2:13"]),
        "harmonic_balance": (lambda: whirl.load(gravity_fit).harmonic_balance(1000.0, [(2, 2e-4, 17.19)], gravity=True, harmonics=5),
                             ["harmonic-balance", gravity_fit, "--speed", "1000", "--unbalance", "2:2e-4:17.19", "--gravity", "--harmonics", "5"]),
        "self_excited": (lambda: whirl.load(elliptical).harmonic_balance(20000.0, harmonics=7, self_excited=True),
                         ["harmonic-balance", elliptical, "--speed", "20000", "--harmonics", "7", "--self-excited"]),
        "unbalance_threshold": (lambda: jenkins.unbalance_threshold(200.0, 4000.0, [(2, 2e-4, 0.0)], step=200.0), None),
        "modes": (lambda: m.modes(3000.0, n=4), ["modes", EXAMPLE, "--speed", "3000", "--modes", "4"]),
        "threshold": (lambda: j.changed({"interface.0.moment_damping": 1e5}).threshold(0, 15000, step=250), None),
        "response": (lambda: m.response([(3, 1e-4, 30.0)], np.arange(0.0, 4001.0, 200.0), probes=[3, 5]),
                     ["response", EXAMPLE, "--unbalance", "3:1e-4:30", "--speeds", "0:4000:200", "--probes", "3,5"]),
        "simulate": (lambda: m.simulate(4000.0, 0.05, 1e-4, unbalance=[(3, 1e-4, 0.0)], probes=[3, 5]),
                     ["simulate", EXAMPLE, "--speed", "4000", "--duration", "0.05", "--dt", "1e-4", "--unbalance", "3:1e-4:0", "--probes", "3,5"]),
    }
    make, args = runs[case]
    py = make()
    if case == "unbalance_threshold":
        import tempfile

        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "jenkins.toml")
            with open(p, "w") as f:
                f.write(jenkins.text)
            cli = json.loads(subprocess.run([exe, "threshold", p, "--range", "200:4000", "--step", "200", "--unbalance", "2:2e-4:0", "--json"],
                                            capture_output=True, check=True).stdout)
        _same(py.raw, cli)
        return
    if args is None:
        # the changed model as a file, through the command line
        import tempfile

        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "changed.toml")
            with open(p, "w") as f:
                f.write(j.changed({"interface.0.moment_damping": 1e5}).text)
            cli = json.loads(subprocess.run([exe, "threshold", p, "--range", "0:15000", "--step", "250", "--json"],
                                            capture_output=True, check=True).stdout)
    else:
        cli = json.loads(subprocess.run([exe, *args, "--json"], capture_output=True, check=True).stdout)
    _same(py.raw, cli)


def test_progress_is_reported_and_its_exceptions_raised():
    calls = []
    t = jeffcott().threshold(0.0, 20000.0, progress=lambda task, done, total: calls.append((task, done, total)))
    assert t.threshold_rpm is not None and calls and calls[-1][1] == calls[-1][2]

    def fails(task, done, total):
        raise KeyboardInterrupt("stop") if False else RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        jeffcott().campbell(np.linspace(0.0, 6000.0, 61), modes=2, progress=fails)
