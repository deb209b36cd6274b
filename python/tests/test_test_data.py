"""The test-data tools from Python: a free decay, a frequency response and a run-up with known
answers (the damped oscillator's closed forms, a steady 1X response with a whirl beside it), as
`whirl decay`, `whirl frf` and `whirl runup` compute them; an interface's moment damping and
stiffness from a mode, as `whirl modal-damping` and `whirl update` fit them."""
import math

import numpy as np
import pytest

import whirl

# a 0.05 kg·m² disk at the middle of a massless clamped 1 m shaft of 20 mm steel, its interface to
# ground beside the shaft's tilt stiffness 16EI/L
TILTING_DISK = """
units = "si"
[[material]]
name = "massless"
density = 0.0
e = 2e11
nu = 0.3
[[shaft]]
beam = "euler-bernoulli"
  [[shaft.element]]
  length = 0.5
  od = 0.02
  material = "massless"
  repeat = 2
[[disk]]
station = 2
mass = 10.0
it = 0.05
[[tie]]
stations = [1, 0]
[[tie]]
stations = [3, 0]
[[interface]]
name = "fit"
stations = [2, 0]
moment_stiffness = 2e4
moment_damping = 0.0
"""


def test_decay_of_an_exact_damped_sinusoid():
    fs, f, zeta = 2000.0, 25.0, 0.02
    t = np.arange(int(4.0 * fs)) / fs
    wd = 2 * math.pi * f
    wn = wd / math.sqrt(1 - zeta**2)
    x = np.exp(-zeta * wn * t) * np.cos(wd * t)
    d = whirl.decay(x, 1.0 / fs)
    m = d.modes[0]
    assert abs(m["frequency_hz"] / f - 1) < 1e-5
    assert abs(m["damping_ratio"] / zeta - 1) < 2e-3
    assert m["damping_ratio_interval"][0] <= zeta * (1 + 2e-3) and zeta * (1 - 2e-3) <= m["damping_ratio_interval"][1]
    with pytest.raises(whirl.WhirlError, match="dt"):
        whirl.decay(x, 0.0)


def test_frf_of_an_exact_oscillator():
    k, c, m = 8.4e6, 3.8e3, 13.6
    f = np.linspace(40.0, 260.0, 111)
    w = 2 * math.pi * f
    h = -(w**2) / (k - m * w**2 + 1j * c * w)
    for data in (h, np.abs(h)):
        r = whirl.frf(f, data)
        assert abs(r.stiffness / k - 1) < 1e-6 and abs(r.damping / c - 1) < 1e-6 and abs(r.mass / m - 1) < 1e-6
    with pytest.raises(whirl.WhirlError, match="kind"):
        whirl.frf(f, h, kind="inertance")


def test_runup_of_a_steady_response_with_a_whirl():
    # 3000 rpm for 8 s at 5 kHz: a keyphasor with ramped edges at θ = 2πk, a 1X of 2.0 lagging
    # 250° on x (y 90° behind: forward), and a forward whirl of 0.5 at 21 Hz from 3 s on
    fs, rpm = 5000.0, 3000.0
    t = np.arange(int(8.0 * fs)) / fs
    th = rpm / 60 * 2 * math.pi * t
    psi = np.mod(th + math.pi, 2 * math.pi) - math.pi
    kp = np.minimum(np.clip(0.5 + psi / 0.2, 0, 1), np.clip(0.5 - (psi - 0.5) / 0.2, 0, 1))
    on = t >= 3.0
    ws = 2 * math.pi * 21.0 * t
    lag = math.radians(250.0)
    x = 2.0 * np.cos(th - lag) + 0.5 * on * np.cos(ws)
    y = 2.0 * np.cos(th - lag - math.pi / 2) + 0.5 * on * np.sin(ws)
    r = whirl.runup(kp, {"x": x, "y": y}, 1.0 / fs)
    assert abs(r.speed_range_rpm[0] / rpm - 1) < 1e-9 and abs(r.speed_range_rpm[1] / rpm - 1) < 1e-9
    s = r.synchronous
    # away from the whirl's sudden start, which no fit over a few revolutions follows
    steady = np.abs(np.asarray(s["time_s"]) - 3.0) > 0.05
    assert np.allclose(np.asarray(s["amplitude"][0])[steady], 2.0, rtol=1e-3)
    assert np.allclose(np.asarray(s["phase_lag_deg"][0])[steady], 250.0, atol=0.1)
    assert np.allclose(np.asarray(s["phase_lag_deg"][1])[steady], 340.0, atol=0.1)
    (w,) = r.whirl
    assert w["direction"] == "forward" and w["to_record_end"] and abs(w["frequency_hz"] - 21.0) < 0.05
    assert abs(w["start_s"] - 3.0) <= 0.5 * r.subsynchronous["segment_s"]
    with pytest.raises(whirl.WhirlError, match="one sample per keyphasor sample"):
        whirl.runup(kp, {"x": x[:-1]}, 1.0 / fs)


def test_modal_damping_of_an_interface_beside_a_tilting_disk():
    # the tilting disk: ζ = C / (2√(k I))
    ei = 2e11 * math.pi * 0.02**4 / 64
    k = 16 * ei + 2e4
    m = whirl.Model.from_toml(TILTING_DISK)
    f = math.sqrt(k / 0.05) / (2 * math.pi)
    r = m.modal_damping("fit", f, 0.02)
    want = 2 * 0.02 * math.sqrt(k * 0.05)
    assert abs(r.solutions[0]["moment_damping"] / want - 1) < 1e-5 and abs(r.first_order / want - 1) < 1e-6


def test_update_fits_an_interface_stiffness_back(tmp_path):
    # the tilting disk's interface stiffness back from its tilt mode's frequency, √(k/I)
    ei = 2e11 * math.pi * 0.02**4 / 64
    base = tmp_path / "base.toml"
    base.write_text(TILTING_DISK.replace("moment_stiffness = 2e4", "moment_stiffness = 5e3"))
    f = math.sqrt((16 * ei + 2e4) / 0.05) / (2 * math.pi)
    upd = tmp_path / "update.toml"
    upd.write_text(f"""
[[parameter]]
path = "interface.0.moment_stiffness"
min = 1e2
max = 1e6
[[target]]
kind = "frequency"
value = {f!r}
uncertainty = 1e-3
""")
    r = whirl.update(base, upd)
    assert abs(r.parameters[0]["value"] / 2e4 - 1) < 1e-5 and r.chi2 < 1e-6
