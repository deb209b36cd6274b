"""ROSS rotors in whirl: ROSS's own example rotors, saved by ROSS 3.1.0 (`Rotor.save`) in
python/tests/ross_data/, read by `whirl.load_ross` without ROSS, against the damped natural
frequencies ROSS computed for them (python/tests/ross_data/*.json, written by
bench/ross_reference.py: `run_campbell` at speeds inside and outside the compressor's bearing and
seal tables, which ROSS interpolates by PCHIP and extends along the end slopes).
"""

import copy
import json
import math
import os

import numpy as np
import pytest

import whirl
from whirl.ross import RossImportError, _read, ross_to_toml

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ross_data")


def worst_difference(model, name, n_modes=6):
    """The largest relative distance from a whirl frequency to the nearest of ROSS's at the same
    speed (ROSS's list also holds its axial and torsional modes)."""
    with open(os.path.join(DATA, f"{name}.json")) as f:
        ref = json.load(f)
    speeds_rpm = np.array(ref["speeds_rad"]) * 30.0 / math.pi
    wd = np.asarray(ref["wd"])
    c = model.campbell(speeds_rpm, modes=n_modes)
    assert not np.isnan(c.frequency_hz).any()
    return max(float(np.min(np.abs(wd[i] - w)) / w) for i in range(len(speeds_rpm)) for w in c.frequency_hz[:, i] * 2 * math.pi)


@pytest.mark.parametrize("name", ["rotor_example", "compressor_example", "rotor_example_rayleigh", "rotor_example_switches", "rotor_example_whirl"])
def test_ross_examples_have_ross_frequencies(name):
    m = whirl.load_ross(os.path.join(DATA, f"{name}.toml"))
    assert worst_difference(m, name) < 1e-6


@pytest.mark.parametrize("name,key", [("rotor_example_rayleigh", "[rayleigh]"), ("rotor_example_switches", "rayleigh = {"), ("rotor_example_whirl", "whirl_cpm")])
def test_ross_proportional_damping_gives_ross_log_decrements(name, key):
    """ROSS's rotor_example with alpha M0 + beta K0 (alpha = 5, beta = 2e-5), and with each of its
    six elements changed (no shear, no rotary inertia, no gyroscopic moments, tension, compression
    with its own alpha and beta, beta alone): whirl's [rayleigh] and element `rayleigh` give each
    mode ROSS's log decrement (matched by damped frequency) to 1e-6."""
    m = whirl.load_ross(os.path.join(DATA, f"{name}.toml"))
    assert key in m.text
    with open(os.path.join(DATA, f"{name}.json")) as f:
        ref = json.load(f)
    speeds_rpm = np.array(ref["speeds_rad"]) * 30.0 / math.pi
    wd, ld = np.asarray(ref["wd"]), np.asarray(ref["log_dec"])
    c = m.campbell(speeds_rpm, modes=6)
    worst = 0.0
    for i in range(len(speeds_rpm)):
        for w, d in zip(c.frequency_hz[:, i] * 2 * math.pi, c.log_dec[:, i]):
            k = int(np.argmin(np.abs(wd[i] - w)))
            worst = max(worst, abs(ld[i][k] - d) / max(abs(ld[i][k]), 1e-3))
    assert worst < 1e-6, worst


def test_json_and_toml_saves_are_the_same_model(tmp_path):
    data = _read(os.path.join(DATA, "compressor_example.toml"))
    p = tmp_path / "compressor_example.json"
    p.write_text(json.dumps(data))
    a = whirl.load_ross(os.path.join(DATA, "compressor_example.toml"), title="compressor")
    b = whirl.load_ross(p, title="compressor")
    assert a.text == b.text


def test_what_whirl_cannot_express_is_refused_by_name():
    base = _read(os.path.join(DATA, "compressor_example.toml"))

    def refused(edit, match):
        d = copy.deepcopy(base)
        edit(d)
        with pytest.raises(RossImportError, match=match):
            ross_to_toml(d)

    bearing = next(k for k in base if k.startswith("BearingElement_"))
    shaft = next(k for k in base if k.startswith("ShaftElement_"))
    refused(lambda d: d[bearing].update(frequency=[1.0, 2.0]), f"{bearing}: kxx is not a table")
    refused(lambda d: d[shaft].update(torque=1e3), f"{shaft}: torque")
    refused(lambda d: d[shaft].update(shear_method_calc="hutchinson"), f"{shaft}: shear_method_calc")
    refused(lambda d: d["parameters"].update(default_damping_ratio=0.01), "default_damping_ratio")
    refused(lambda d: d.update({"MagneticBearingElement_x": {"n": 3}}), "MagneticBearingElement_x")
    refused(lambda d: d[bearing].update(n_link=500), f"{bearing}: node 500")


def test_bearing_mass_coefficients_come_across():
    d = _read(os.path.join(DATA, "compressor_example.toml"))
    bearing = next(k for k in d if k.startswith("BearingElement_"))
    n = len(d[bearing]["kxx"])
    d[bearing].update(mxx=[2.5 + 0.1 * k for k in range(n)], myy=[3.5] * n)
    text = ross_to_toml(d)
    assert "mxx = [2.5, 2.6" in text, text
    # a table of one value throughout is that value
    assert "myy = 3.5\n" in text
    whirl.Model.from_toml(text)


def test_from_a_live_ross_rotor():
    rs = pytest.importorskip("ross")
    rotor = rs.compressor_example()
    m = whirl.from_ross(rotor)
    assert worst_difference(m, "compressor_example") < 1e-6


@pytest.mark.parametrize("name", ["rotor_example", "compressor_example", "rotor_example_whirl"])
def test_ross_examples_have_ross_unbalance_response(name):
    with open(os.path.join(DATA, f"{name}.json")) as f:
        ub = json.load(f)["unbalance"]
    m = whirl.load_ross(os.path.join(DATA, f"{name}.toml"))
    speeds_rpm = np.array(ub["speeds_rad"]) * 30.0 / math.pi
    stations = [int(n) + 1 for n in ub["probes"]]
    r = m.response([(ub["node"] + 1, ub["magnitude"], ub["phase_deg"])], speeds_rpm, probes=stations)
    for n, want in ub["probes"].items():
        p = r.probe(int(n) + 1)
        for c in "xy":
            got = np.asarray(p[f"{c}_amplitude"]) * np.exp(1j * np.radians(np.asarray(p[f"{c}_phase_deg"])))
            ross = np.asarray(want[c]["re"]) + 1j * np.asarray(want[c]["im"])
            assert np.max(np.abs(got - ross) / np.abs(ross)) < 1e-6, (n, c)
