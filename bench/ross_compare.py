#!/usr/bin/env python3
"""Compare whirl with ROSS 3.1.0 on the same models: Campbell time and frequencies.

Rows: Friswell, Penny, Garvey & Lees (2010) Examples 5.9.1 (6 elements) and 5.9.2 (48
elements) from the shipped examples/friswell_5_9_*.toml; ROSS's own `compressor_example()`
(91 elements, 7 disks, 2 bearings and 12 seals with speed-dependent coefficients); uniform steel
shafts of 100, 250, 500 and 1000 elements with two disks on two damped anisotropic bearings. The
compressor and the uniform shafts are built in ROSS and written to a whirl model file by
`ross_to_whirl` below (elements, parallel elements as rigidly tied sleeve shafts, disks, and
every bearing and seal coefficient sampled from ROSS's own interpolant at each Campbell speed, so
that both tools see the same numbers at every speed).

Each row runs `run_campbell` on 101 speeds from 0 to 4000 rpm with `frequencies=N + 4` (ROSS's
nodes also carry axial and torsional coordinates; the lateral modes are those with a whirl
value) and `whirl campbell --modes N`, and prints both times, the ratio and the largest relative
difference of the damped frequencies of the N lowest lateral modes at every speed. whirl is timed
as a whole process (start-up, parsing, JSON output included); ROSS as the `run_campbell` call
alone. ROSS memoizes `run_modal` per rotor, so every ROSS call is on a freshly built rotor with
the cache cleared (`run_modal.cache_clear()`), and the two tools alternate, one call each per
round, so that both see the same machine load; the median of the rounds is reported. whirl
runs one second after ROSS's call returns: ROSS's BLAS threads busy-wait for a while after a
call and would take one of the machine's two cores from whirl's sweep.

ROSS's cost is one independent modal solve per speed (a dense factorization of its full state
matrix), so on the 500- and 1000-element shafts, where 101 speeds would take it hours, ROSS is
timed on the first and last of the 101 speeds (500) or the last one (1000) and its time scaled
by 101/2 or 101; the row says so (`scaled`). On the 100- and 250-element shafts both are
measured in full.

Set-up (Python >= 3.12):  pip install ross-rotordynamics==3.1.0
Run from the repository root:  python bench/ross_compare.py [--whirl target/release/whirl]
      [--rows friswell,compressor,uniform100,uniform250,uniform500,uniform1000]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
N_SPEEDS, RPM_MAX = 101, 4000.0
SPEEDS_RPM = np.linspace(0.0, RPM_MAX, N_SPEEDS)
SPEEDS_RAD = SPEEDS_RPM * np.pi / 30.0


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


def uniform_rotor(rs, n_el):
    """A 1.5 m, 50 mm steel shaft in n_el elements, Friswell's two disks near 1/3 and 2/3,
    damped anisotropic bearings at the ends."""
    steel = rs.Material(name="Steel_uniform", rho=7810.0, E=211e9, G_s=81.2e9)
    shaft = [
        rs.ShaftElement(L=1.5 / n_el, idl=0.0, odl=0.05, material=steel, shear_effects=True,
                        rotary_inertia=True, gyroscopic=True)
        for _ in range(n_el)
    ]
    disks = [
        rs.DiskElement.from_geometry(n=n_el // 3, material=steel, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=2 * n_el // 3, material=steel, width=0.07, i_d=0.05, o_d=0.35),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=0.8e6, cxx=100.0, cyy=100.0),
        rs.BearingElement(n=n_el, kxx=1e6, kyy=0.8e6, cxx=100.0, cyy=100.0),
    ]
    return rs.Rotor(shaft, disks, bearings)


def ross_to_whirl(rotor, title):
    """A whirl model file of a ROSS rotor (SI). The elements of each node interval are one
    element of the main shaft (the one with the smallest bore) and, for each further parallel
    element, a sleeve shaft tied rigidly to the main shaft at both nodes (ROSS adds parallel
    elements' matrices, which a layered section would not reproduce exactly). Bearing and seal
    coefficients are tabulated at the Campbell speeds from ROSS's interpolants."""
    out = [f'units = "si"\ntitle = "{title}"\n']
    mats = {}
    for e in rotor.shaft_elements:
        m = e.material
        mats[m.name] = (m.rho, m.E, m.G_s)
    for name, (rho, e, g) in mats.items():
        out.append(f'[[material]]\nname = "{name}"\ndensity = {rho!r}\ne = {e!r}\ng = {g!r}\n')
    by_n = {}
    for e in rotor.shaft_elements:
        by_n.setdefault(e.n, []).append(e)
    ns = sorted(by_n)
    assert ns == list(range(len(ns))), "elements must cover consecutive node intervals"
    main, extra = [], []
    for n in ns:
        els = sorted(by_n[n], key=lambda e: e.idl)
        main.append(els[0])
        extra.extend(els[1:])

    def element(e):
        s = f"  [[shaft.element]]\n  length = {e.L!r}\n  material = \"{e.material.name}\"\n"
        if e.odl == e.odr and e.idl == e.idr:
            s += f"  od = {e.odl!r}\n  bore = {e.idl!r}\n"
        else:
            s += f"  od_left = {e.odl!r}\n  od_right = {e.odr!r}\n  bore_left = {e.idl!r}\n  bore_right = {e.idr!r}\n"
        return s

    out.append('[[shaft]]\nname = "rotor"\n' + "".join(element(e) for e in main))
    n_main = len(ns) + 1  # stations 1..n_main are ROSS nodes 0..n_main-1
    next_station = n_main + 1
    ties = []
    # contiguous runs of sleeve elements become one sleeve shaft each
    extra.sort(key=lambda e: e.n)
    runs = []
    for e in extra:
        if runs and runs[-1][-1].n + 1 == e.n and len([x for x in extra if x.n == e.n]) == 1:
            runs[-1].append(e)
        else:
            runs.append([e])
    for k, run in enumerate(runs):
        z0 = rotor.nodes_pos[run[0].n]
        out.append(f'[[shaft]]\nname = "sleeve{k + 1}"\nstart = {z0!r}\n' + "".join(element(e) for e in run))
        for i in range(len(run) + 1):
            ties.append((run[0].n + i + 1, next_station + i))
        next_station += len(run) + 1
    for d in rotor.disk_elements:
        out.append(f"[[disk]]\nstation = {d.n + 1}\nmass = {d.m!r}\nit = {d.Id!r}\nip = {d.Ip!r}\n")
    speeds = [float(s) for s in SPEEDS_RPM]
    for b in rotor.bearing_elements:
        j = 0 if b.n_link is None else b.n_link + 1
        s = f'[[bearing]]\nstations = [{b.n + 1}, {j}]\nspeeds_rpm = {speeds!r}\n'
        for c in ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"]:
            f = getattr(b, f"{c}_interpolated")
            s += f"{c} = {[float(f(w)) for w in SPEEDS_RAD]!r}\n"
        out.append(s)
    for a, b in ties:
        out.append(f"[[tie]]\nstations = [{a}, {b}]\n")
    return "\n".join(out)


def timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def fresh_campbell(build, speeds_rad, n_freq):
    """run_campbell on a rotor built for this call, with ROSS's run_modal cache cleared."""
    rotor = build()
    if hasattr(rotor.run_modal, "cache_clear"):
        rotor.run_modal.cache_clear()
    return rotor.run_campbell(speeds_rad, frequencies=n_freq)


def worst_difference(camp, wd_whirl):
    """The largest relative distance from a whirl frequency to the nearest ROSS frequency at the
    same speed. ROSS's list also holds its axial and torsional modes, which it usually but not
    always marks with a NaN whirl value (on the 500-element shaft it gives the first torsional
    mode, 103 Hz, a whirl value of 0.5), so every whirl mode is matched to the nearest of all
    of ROSS's."""
    wd_ross = np.asarray(camp.wd)
    worst = 0.0
    for i in range(wd_whirl.shape[0]):
        for w in wd_whirl[i]:
            worst = max(worst, float(np.min(np.abs(wd_ross[i] - w)) / w))
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--whirl", default=os.path.join(ROOT, "target", "release", "whirl"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rows", default="friswell,compressor,uniform100,uniform250,uniform500,uniform1000")
    args = ap.parse_args()
    if not os.path.exists(args.whirl):
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    import ross as rs

    rows = args.rows.split(",")
    tmp = tempfile.mkdtemp(prefix="whirl-ross-")
    # (name, ROSS builder, whirl model path, lateral modes compared, rounds, ROSS speed indices)
    cases = []
    if "friswell" in rows:
        cases.append(("Friswell 5.9.1, 6 elements", lambda: friswell_rotor(rs, 1, 1e6), os.path.join(ROOT, "examples/friswell_5_9_1.toml"), 6, args.repeat, None))
        cases.append(("Friswell 5.9.2, 48 elements", lambda: friswell_rotor(rs, 8, 0.8e6), os.path.join(ROOT, "examples/friswell_5_9_2.toml"), 6, args.repeat, None))
    if "compressor" in rows:
        p = os.path.join(tmp, "compressor.toml")
        with open(p, "w") as f:
            f.write(ross_to_whirl(rs.compressor_example(), "ROSS compressor_example()"))
        cases.append(("ROSS compressor_example, 91 el.", rs.compressor_example, p, 6, args.repeat, None))
    for n_el in [100, 250, 500, 1000]:
        if f"uniform{n_el}" not in rows:
            continue
        p = os.path.join(tmp, f"uniform{n_el}.toml")
        with open(p, "w") as f:
            f.write(ross_to_whirl(uniform_rotor(rs, n_el), f"uniform shaft, {n_el} elements"))
        rounds = args.repeat if n_el <= 100 else 1
        subset = None if n_el <= 250 else [0, N_SPEEDS - 1] if n_el <= 500 else [N_SPEEDS - 1]
        cases.append((f"uniform shaft, {n_el} elements", (lambda n=n_el: uniform_rotor(rs, n)), p, 10, rounds, subset))
    ok = True
    print(f"{'model':<34} {'max rel diff':>12} {'ROSS (s)':>10} {'whirl (s)':>10} {'ROSS/whirl':>11}")
    for name, build, path, n_modes, rounds, subset in cases:
        cmd = [args.whirl, "campbell", path, "--speeds", f"0:{RPM_MAX}:{RPM_MAX / (N_SPEEDS - 1)}", "--modes", str(n_modes), "--json", "--quiet"]
        t_r, t_w = [], []
        sp = SPEEDS_RAD if subset is None else SPEEDS_RAD[subset]
        for _ in range(rounds):
            dt, camp = timed(lambda: fresh_campbell(build, sp, n_modes + 4))
            t_r.append(dt * (1.0 if subset is None else N_SPEEDS / len(subset)))
            # ROSS's BLAS threads keep spinning for a while after its call and would take a core
            # from whirl's two (measured: 5.9.1 0.075 s right after, 0.045 s a second later)
            time.sleep(1.0)
            dt, proc = timed(lambda: subprocess.run(cmd, capture_output=True, check=True))
            t_w.append(dt)
        t_ross, t_whirl = float(np.median(t_r)), float(np.median(t_w))
        res = json.loads(proc.stdout)
        wd_whirl = np.sort(np.array([m["frequency_hz"] for m in res["modes"]]).T * 2 * np.pi, axis=1)
        if subset is not None:
            wd_whirl = wd_whirl[subset]
        worst = worst_difference(camp, wd_whirl)
        ok &= worst <= 1e-6
        note = f" (ROSS scaled from {len(subset)} speed{'s' if len(subset) > 1 else ''})" if subset is not None else ""
        print(f"{name:<34} {worst:>12.2e} {t_ross:>10.3f} {t_whirl:>10.3f} {t_ross / t_whirl:>10.1f}x{note}", flush=True)
    print("agreement within 1e-6:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
