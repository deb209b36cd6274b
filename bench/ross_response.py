#!/usr/bin/env python3
"""Compare whirl's unbalance response and Level I screen with ROSS 3.1.0 on Friswell 5.9.1.

Unbalance response: ROSS `run_unbalance_response` (node 2, 1e-4 kg·m at phase 0, 101 speeds
from 0 to 4000 rpm) against `whirl response examples/friswell_5_9_1.toml --unbalance 3:1e-4:0`
on every station; both use the complex amplitude convention `F_x = m e w² e^{iψ}`,
`F_y = −i F_x`, so the complex x and y responses are compared directly, relative to the largest
response at each speed.

Level I: ROSS `run_level1` (the log decrement of the first non-backward mode at the rated speed
with k_xy = Q, k_yx = −Q at one node) on the Q values of `whirl level1`'s curve, against that
curve.

Set-up (Python >= 3.12):  pip install ross-rotordynamics==3.1.0
Run from the repository root:  python bench/ross_response.py [--whirl target/release/whirl]
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from ross_compare import friswell_rotor  # noqa: E402  (the same 5.9.1 rotor)


def whirl_json(exe, args):
    out = subprocess.run([exe] + args + ["--json"], capture_output=True, check=True, cwd=ROOT)
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--whirl", default=os.path.join(ROOT, "target", "release", "whirl"))
    args = ap.parse_args()
    if not os.path.exists(args.whirl):
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    import ross as rs

    ok = True
    rotor = friswell_rotor(rs, 1, 1e6)
    n_speeds, rpm_max = 101, 4000.0
    speeds_rad = np.linspace(0.0, rpm_max * np.pi / 30.0, n_speeds)
    resp = rotor.run_unbalance_response(node=2, unbalance_magnitude=1e-4, unbalance_phase=0.0, speed_range=speeds_rad)
    fr = np.asarray(resp.forced_resp)
    ndof = rotor.number_dof
    w = whirl_json(args.whirl, ["response", "examples/friswell_5_9_1.toml", "--unbalance", "3:1e-4:0",
                                "--speeds", f"0:{rpm_max}:{rpm_max / (n_speeds - 1)}"])
    worst = 0.0
    for p in w["probes"]:
        node = p["station"] - 1
        qx = np.array(p["x_amplitude"]) * np.exp(1j * np.radians(p["x_phase_deg"]))
        qy = np.array(p["y_amplitude"]) * np.exp(1j * np.radians(p["y_phase_deg"]))
        rx, ry = fr[ndof * node + 0], fr[ndof * node + 1]
        scale = np.maximum(np.abs(fr[0::ndof]).max(axis=0), 1e-300)
        d = np.maximum(np.abs(qx - rx), np.abs(qy - ry))[1:] / scale[1:]
        worst = max(worst, float(d.max()))
    ok &= worst <= 1e-6
    print(f"unbalance response, Friswell 5.9.1, 7 stations x 100 speeds: max |whirl - ROSS| / max |response| = {worst:.2e}")

    # Level I at 4000 rpm, cross-coupling at the first disk (station 3, ROSS node 2)
    lv = whirl_json(args.whirl, ["level1", "examples/friswell_5_9_1.toml", "--speed", "4000", "--stage", "3:2000:0.3:0.02:1.5"])
    qs = [p[0] for p in lv["curve"][:41]]
    rotor.rated_w = 4000.0 * np.pi / 30.0
    l1 = rotor.run_level1(n=2, stiffness_range=(qs[0], qs[-1]), num=len(qs))
    ld_ross = np.asarray(l1.log_dec)
    ld_whirl = np.array([p[1] for p in lv["curve"][:41]])
    dl = float(np.abs(ld_ross - ld_whirl).max())
    ok &= dl <= 1e-6
    print(f"Level I, first non-backward mode's log dec at 41 Q from 0 to {qs[-1]:.4g} N/m: max difference {dl:.2e}")
    print("agreement within 1e-6:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
