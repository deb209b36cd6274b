#!/usr/bin/env python3
"""Compare whirl with ROSS 3.1.0 on the same Friswell models: frequencies and Campbell time.

Builds Friswell, Penny, Garvey & Lees (2010) Examples 5.9.1 (6 elements) and 5.9.2 (48
elements) in ROSS, runs `run_campbell` on 101 speeds from 0 to 4000 rpm, runs
`whirl campbell` on the shipped examples/friswell_5_9_*.toml with the same speeds, checks that
the damped frequencies agree to 1e-3 (relative) on the modes both report, and prints the time
ratio ROSS/whirl per model. whirl is timed as a whole process (start-up, parsing, JSON output
included); ROSS as the `run_campbell` call alone. ROSS memoizes `run_modal` per rotor, so a
second call on the same rotor and speeds solves nothing: every ROSS call here is on a freshly
built rotor with the cache cleared (`run_modal.cache_clear()`), and the two tools alternate,
one call each per round, so that both see the same machine load; the median of the rounds is
reported (never the best of memoized calls, which an earlier version of this script took and
which made ROSS look 10-100 times faster than it is).

Set-up (Python >= 3.12):  pip install ross-rotordynamics==3.1.0
Run from the repository root:  python bench/ross_compare.py [--whirl target/release/whirl]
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


def friswell_rotor(rs, n_sub, kyy):
    steel = rs.Material(name="Steel_friswell", rho=7810.0, E=211e9, G_s=81.2e9)
    n_el = 6 * n_sub
    le = 1.5 / n_el
    shaft = [
        rs.ShaftElement(L=le, idl=0.0, odl=0.05, material=steel, shear_effects=True,
                        rotary_inertia=True, gyroscopic=True)
        for _ in range(n_el)
    ]
    disks = [
        rs.DiskElement.from_geometry(n=2 * n_sub, material=steel, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=4 * n_sub, material=steel, width=0.07, i_d=0.05, o_d=0.35),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=kyy, cxx=0.0),
        rs.BearingElement(n=n_el, kxx=1e6, kyy=kyy, cxx=0.0),
    ]
    return rs.Rotor(shaft, disks, bearings)


def timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def fresh_campbell(rs, n_sub, kyy, speeds_rad, n_freq):
    """run_campbell on a rotor built for this call, with ROSS's run_modal cache cleared."""
    rotor = friswell_rotor(rs, n_sub, kyy)
    if hasattr(rotor.run_modal, "cache_clear"):
        rotor.run_modal.cache_clear()
    return rotor.run_campbell(speeds_rad, frequencies=n_freq)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--whirl", default=os.path.join(ROOT, "target", "release", "whirl"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    if not os.path.exists(args.whirl):
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    import ross as rs

    n_speeds, rpm_max, n_freq = 101, 4000.0, 6
    speeds_rad = np.linspace(0.0, rpm_max * np.pi / 30.0, n_speeds)
    step = rpm_max / (n_speeds - 1)
    cases = [
        ("Friswell 5.9.1 (6 elements)", "examples/friswell_5_9_1.toml", 1, 1e6),
        ("Friswell 5.9.2 (48 elements)", "examples/friswell_5_9_2.toml", 8, 0.8e6),
    ]
    ok = True
    print(f"{'model':<30} {'max rel diff':>12} {'ROSS (s)':>10} {'whirl (s)':>10} {'ROSS/whirl':>11}")
    for name, path, n_sub, kyy in cases:
        # ROSS's elements carry 6 coordinates per node (lateral, axial, torsional): ask for a
        # few more frequencies and keep the lateral ones (ROSS gives the others a NaN whirl)
        cmd = [args.whirl, "campbell", os.path.join(ROOT, path), "--speeds", f"0:{rpm_max}:{step}",
               "--modes", str(n_freq), "--json"]
        t_r, t_w = [], []
        for _ in range(args.repeat):
            dt, camp = timed(lambda: fresh_campbell(rs, n_sub, kyy, speeds_rad, n_freq + 4))
            t_r.append(dt)
            dt, proc = timed(lambda: subprocess.run(cmd, capture_output=True, check=True))
            t_w.append(dt)
        t_ross, t_whirl = float(np.median(t_r)), float(np.median(t_w))
        wd_all = np.asarray(camp.wd)
        lateral = ~np.isnan(np.asarray(camp.whirl_values))
        rows = [np.sort(wd_all[i][lateral[i]])[:n_freq] for i in range(n_speeds)]
        n_lat = min(len(r) for r in rows)
        wd_ross = np.array([r[:n_lat] for r in rows])  # rad/s, (speeds, lateral modes)
        res = json.loads(proc.stdout)
        wd_whirl = np.array([m["frequency_hz"] for m in res["modes"]]).T * 2 * np.pi
        wd_whirl = np.sort(wd_whirl, axis=1)
        k = min(wd_ross.shape[1], wd_whirl.shape[1])
        rel = np.abs(wd_ross[:, :k] - wd_whirl[:, :k]) / wd_ross[:, :k]
        worst = float(rel.max())
        ok &= worst <= 1e-3
        print(f"{name:<30} {worst:>12.2e} {t_ross:>10.3f} {t_whirl:>10.3f} {t_ross / t_whirl:>10.1f}x")
    print("agreement within 1e-3:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
