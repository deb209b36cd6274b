#!/usr/bin/env python3
"""Write the ROSS reference data of python/tests/test_ross.py (run with ROSS 3.1.0 installed).

For ROSS's `rotor_example()` and `compressor_example()`, and `rotor_example()` rebuilt with
proportional damping (`alpha = 5`, `beta = 2e-5`: ROSS's `alpha M0 + beta K0`) and with a
per-element option changed on each of its six elements (no shear, no rotary inertia, no gyroscopic
moments, tension, compression with the element's own alpha and beta, beta alone), and on two
bearings tabulated over speed and whirl frequency (its modes each at its own whirl frequency,
`matched_whirl`), it saves the rotor as ROSS does
(`Rotor.save`, TOML) to python/tests/ross_data/NAME.toml and records in python/tests/ross_data/NAME.json
ROSS's damped natural frequencies `wd` (rad/s, `run_campbell`, 12 lowest, lateral, axial and
torsional together) at a few speeds inside and outside the coefficient tables, and its
unbalance response (`run_unbalance_response`: 1e-4 kg·m at 30° on the first disk's node, the
complex x and y amplitudes at every disk node over 12 speeds). The tests then load the saved
rotors with `whirl.load_ross` (no ROSS needed) and compare.

Set-up (Python >= 3.12):  pip install ross-rotordynamics==3.1.0
Run from the repository root:  python bench/ross_reference.py
"""
import json
import os

import numpy as np
import ross as rs

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(os.path.dirname(HERE), "python", "tests", "ross_data")
SPEEDS_RAD = [0.0, 300.0, 600.0, 900.0, 1200.0]


def main():
    os.makedirs(OUT, exist_ok=True)
    def rayleigh():
        r = rs.rotor_example()
        return rs.Rotor(r.shaft_elements, r.disk_elements, r.bearing_elements, alpha=5.0, beta=2e-5)

    def switches():
        # rotor_example's six elements, each with one of ROSS's per-element options changed
        r = rs.rotor_example()
        options = [
            dict(shear_effects=False),
            dict(rotary_inertia=False),
            dict(gyroscopic=False),
            dict(axial_force=3.0e4),
            dict(axial_force=-2.0e4, alpha=2.0, beta=1e-5),
            dict(beta=3e-5),
        ]
        shaft = [rs.ShaftElement(e.L, e.idl, e.odl, material=e.material, n=e.n, **o) for e, o in zip(r.shaft_elements, options)]
        return rs.Rotor(shaft, r.disk_elements, r.bearing_elements)

    def whirl_tables():
        # rotor_example on two bearings tabulated over speed and whirl frequency (2-D PCHIP)
        r = rs.rotor_example()
        speed = np.array([0.0, 300.0, 600.0, 900.0, 1200.0])
        freq = np.array([0.0, 200.0, 400.0, 800.0, 1600.0])
        s, f = np.meshgrid(speed, freq, indexing="ij")
        kxx = 1e6 * (1 + 0.3 * s / 1200 + 0.5 * (f / 1600) ** 1.5)
        kyy = 0.8e6 * (1 + 0.2 * s / 1200 + 0.4 * (f / 1600) ** 2)
        kxy = 1.5e5 * s / 1200 * (1 - 0.3 * f / 1600)
        cxx = 150 + 250 * f / 1600 + 50 * s / 1200
        b0 = rs.BearingElement(n=0, kxx=kxx, kyy=kyy, kxy=kxy, kyx=-kxy, cxx=cxx, cyy=cxx, speed=speed, frequency=freq)
        b1 = rs.BearingElement(n=6, kxx=kxx, kyy=kyy, cxx=cxx, frequency=freq, speed=speed)
        return rs.Rotor(r.shaft_elements, r.disk_elements, [b0, b1])

    builds = [("rotor_example", rs.rotor_example), ("compressor_example", rs.compressor_example), ("rotor_example_rayleigh", rayleigh), ("rotor_example_switches", switches), ("rotor_example_whirl", whirl_tables)]
    for name, build in builds:
        rotor = build()
        rotor.save(os.path.join(OUT, f"{name}.toml"))
        # each mode at its own whirl frequency (converged far below the tests' tolerance)
        matched = dict(matched_whirl=True, whirl_rtol=1e-12, whirl_max_iter=200) if name.endswith("_whirl") else {}
        camp = rotor.run_campbell(np.array(SPEEDS_RAD), frequencies=12, **matched)
        ref = {"ross_version": rs.__version__, "speeds_rad": SPEEDS_RAD, "wd": np.asarray(camp.wd).tolist(), "log_dec": np.asarray(camp.log_dec).tolist()}
        nodes = sorted(int(d.n) for d in rotor.disk_elements)
        speeds = np.linspace(50.0, 1300.0, 12)
        resp = rotor.run_unbalance_response(node=[nodes[0]], unbalance_magnitude=[1e-4], unbalance_phase=[np.pi / 6], speed_range=speeds)
        dof = rotor.number_dof
        ref["unbalance"] = {"node": nodes[0], "magnitude": 1e-4, "phase_deg": 30.0, "speeds_rad": speeds.tolist(), "probes": {
            str(n): {c: {"re": resp.forced_resp[dof * n + k].real.tolist(), "im": resp.forced_resp[dof * n + k].imag.tolist()} for k, c in enumerate("xy")}
            for n in nodes}}
        with open(os.path.join(OUT, f"{name}.json"), "w") as f:
            json.dump(ref, f, indent=1)
        print(name, "written")


if __name__ == "__main__":
    main()
