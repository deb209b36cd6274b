#!/usr/bin/env python3
"""Compare `whirl simulate` with ROSS 3.1.0 `run_time_response` on the same linear rotor.

The row: Friswell, Penny, Garvey & Lees (2010) Example 5.9.1 (examples/friswell_5_9_1.toml; the
ROSS rotor is `friswell_rotor` of bench/ross_compare.py) at 4000 rpm for 1 s, starting at rest,
with an unbalance of 1e-4 kg·m at phase 0 on the first disk (station 3, ROSS node 2):
`f_x = m e Ω² cos Ωt`, `f_y = m e Ω² sin Ωt` sampled every 1e-4 s (10 001 samples). ROSS
integrates its state space with `scipy.signal.lsim` (the input interpolated linearly between
samples); whirl takes its exact method (a linear model at constant speed).

whirl is timed as a whole process (start-up, parsing, JSON output included) and, when the whirl
Python package is installed (`pip install .`), as the `Model.simulate` call alone in this
process on a freshly loaded model (its result converted to NumPy arrays included); ROSS as the
`run_time_response` call alone on a freshly built rotor; the two alternate, one call each per
round, whirl one second after ROSS returns (ROSS's BLAS threads busy-wait for a while after a
call) and right after an untimed `whirl --version`, so that it starts on a CPU as awake as the
one ROSS's call found (the first process after an idle second takes 10-40 ms longer); the median of the rounds is reported with the largest difference of the two x and y
traces of both disks, relative to the largest amplitude of each.

Set-up (Python >= 3.12):  pip install ross-rotordynamics==3.1.0
Run from the repository root:  python bench/ross_time_response.py [--whirl target/release/whirl] [--repeat 5]
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from ross_compare import friswell_rotor  # noqa: E402

RPM, DURATION, DT, ME = 4000.0, 1.0, 1e-4, 1e-4


def ross_run(rs):
    rotor = friswell_rotor(rs, 1, 1e6)
    w = RPM * np.pi / 30.0
    t = np.linspace(0.0, DURATION, int(round(DURATION / DT)) + 1)
    f = np.zeros((len(t), rotor.ndof))
    f[:, 6 * 2 + 0] = ME * w * w * np.cos(w * t)
    f[:, 6 * 2 + 1] = ME * w * w * np.sin(w * t)
    t0 = time.perf_counter()
    resp = rotor.run_time_response(w, f, t)
    return time.perf_counter() - t0, resp


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--whirl", default=os.path.join(ROOT, "target", "release", "whirl"))
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    import ross as rs

    model = os.path.join(ROOT, "examples", "friswell_5_9_1.toml")
    cmd = [args.whirl, "simulate", model, "--speed", str(RPM), "--duration", str(DURATION), "--dt", str(DT),
           "--unbalance", f"3:{ME}:0", "--probes", "3,5", "--json"]
    try:
        import whirl as wp  # the Python package (pip install .), timed in this process as ROSS is
    except ImportError:
        wp = None
    t_ross, t_whirl, t_inproc = [], [], []
    for _ in range(args.repeat):
        dt, resp = ross_run(rs)
        t_ross.append(dt)
        time.sleep(1.0)
        subprocess.run([args.whirl, "--version"], capture_output=True, check=True)
        t0 = time.perf_counter()
        out = subprocess.run(cmd, capture_output=True, check=True)
        t_whirl.append(time.perf_counter() - t0)
        if wp is not None:
            time.sleep(1.0)
            m = wp.load(model)
            t0 = time.perf_counter()
            inproc = m.simulate(RPM, DURATION, DT, unbalance=[(3, ME, 0.0)], probes=[3, 5])
            t_inproc.append(time.perf_counter() - t0)
    sim = json.loads(out.stdout)
    y = resp.yout
    worst = 0.0
    for k, node in enumerate([2, 4]):
        for c, key in enumerate(["x", "y"]):
            a = np.array(sim["probes"][k][key])
            b = y[:, 6 * node + c]
            worst = max(worst, np.max(np.abs(a - b)) / np.max(np.abs(b)))
    r, w = np.median(t_ross), np.median(t_whirl)
    print(f"Friswell 5.9.1, 1 s at 4000 rpm, 10 001 samples: ROSS run_time_response {r:.4f} s, "
          f"whirl simulate ({sim['method']}) {w:.4f} s, ratio {r / w:.1f}x, largest difference {worst:.2e}")
    if t_inproc:
        same = max(float(np.max(np.abs(np.asarray(inproc.probe(st)[k]) - np.asarray(sim["probes"][i][k]))))
                   for i, st in enumerate([3, 5]) for k in ("x", "y"))
        p = np.median(t_inproc)
        print(f"  in this process (the whirl Python package, Model.simulate): {p:.4f} s, ratio {r / p:.1f}x, "
              f"largest difference from the command's output {same:.1e} m")


if __name__ == "__main__":
    main()
