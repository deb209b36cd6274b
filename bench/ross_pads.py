#!/usr/bin/env python3
"""ROSS 3.1.0 references for isoviscous fixed-geometry (multi-pad) journal bearings: the load-matched
journal position and the eight synchronous coefficients of ROSS's finite-element Reynolds engine
(`ross.FixedGeometryBearing`, `ross/bearings/fluid_film/`), written as JSON in whirl's frame;
`tests/pads.rs` holds these references and compares whirl's pads with them. whirl is not needed.

Bearing (SI): journal D 0.1 m, pad axial length 0.05 m, bearing-set radial clearance 1e-4 m,
μ 0.02 Pa·s (isoviscous: `thermal_type=None`, laminar forced), 5000 N on the journal in −y, at
3000 and 6000 rpm. Pads (pivot θ_p, arc, preload m, offset):
  two_axial_groove  90° and 270°, 150°, m 0,   offset 0.5
  lemon             90° and 270°, 150°, m 0.5, offset 0.5
  partial_arc       270°,         150°, m 0,   offset 0.5
  offset_pads       90° and 270°, 150°, m 0.5, offset 0.7

Conventions, read from the engine and checked numerically: ROSS's frame is whirl's. θ is measured
from +x towards +y, the journal surface moves towards +θ (counter-clockwise), the film is
h = c/(1−m) − (c/(1−m) − c) cos(θ − θ_p) − x cos θ − y sin θ over θ_p − offset·arc … θ_p +
(1 − offset)·arc (leading edge first), the film force F on the journal is −∫p (cos θ, sin θ) dA,
and ROSS's kxx … cyy are K = −∂F/∂(x, y), C = −∂F/∂(ẋ, ẏ) (rows force x, force y) — so no
transformation is applied. The attitude angle is measured from the load (−y) to the journal's
displacement, positive towards the rotation.

Three things about the engine that the script works around or exposes:
  * Viscosity. The engine's lubricant is a two-point exponential law; both points at 0.02 Pa·s
    make it constant. Its cross-film trapezoid rule (n = `total_ey_film` intervals) makes the
    Poiseuille coefficient exactly (1 − 1/n²) times the true one, i.e. an effective viscosity
    μ_in/(1 − 1/n²), with no other dependence on n (checked to 1e-14). The script passes
    μ_in = 0.02·(1 − 1/n²) so that the engine solves the Reynolds equation for exactly 0.02 Pa·s,
    and uses n = 4 because the engine's 3-D node matching (|Δy| < 1e-6 m, no bounds check)
    overruns memory when the initial film's cross-film spacing falls below 1 µm (n ≳ 75 at the
    default start, fewer at an eccentric one).
  * Equilibrium. ROSS's `match_load` stops at a 2e-3 relative force residual and keeps the
    Jacobian of the previous Newton iterate; together they move the coefficients by ~0.4 %.
    The script keeps that result (`ross_match_load`) and polishes it: Newton steps with ROSS's
    own force and stiffness at a held position (`match_eccentricity`) until the residual is
    < 1e-9 W; the polished point is the reference.
  * Cavitation. The engine clamps p ≥ 0 during the banded back substitution (one sweep, not a
    complementarity solve) and, for `operating_type="regular_flooded"` (model "flooded", ROSS's
    default), also zeroes a pad whose thinnest film is at its leading edge and any converging
    film downstream of a pad's minimum. Model "clamp_only" drops those two rules
    (`operating_type="high_ambient_pressure"` with both ambient pressures 0, which for a
    fixed-geometry pad changes nothing else). Pad edges are at 0 (no groove or supply pressure).

Grid: `total_ex_film` × `total_ez_film` elements per pad (circumferential × axial), main grid
and a check grid; the JSON gives every coefficient's change between them, relative to itself
and to the largest entry of its matrix.

Set-up (Python >= 3.12):  pip install ross-rotordynamics==3.1.0
Run:  python bench/ross_pads.py [--out /tmp/ross_pads.json] [--grid 320x80] [--check-grid 160x40]
      [--cases lemon,...] [--speeds 3000,6000] [--models flooded,clamp_only] [--fd-check]
(10–15 minutes on one core with the defaults, 15 with --fd-check: 20–40 s per case, speed and model
on 320x80, 2–6 s on 160x40; one Python process, no worker pool).
"""
import argparse
import json
import math
import time
import warnings

import numpy as np

D = 0.1  # journal diameter, m
L = 0.05  # pad axial length, m
CB = 1e-4  # bearing-set radial clearance, m
MU = 0.02  # viscosity, Pa·s
W = 5000.0  # static load on the journal, N, in −y
SPEEDS = (3000.0, 6000.0)  # rpm
CASES = {
    "two_axial_groove": dict(pivot_deg=[90.0, 270.0], arc_deg=[150.0, 150.0], preload=[0.0, 0.0], offset=[0.5, 0.5]),
    "lemon": dict(pivot_deg=[90.0, 270.0], arc_deg=[150.0, 150.0], preload=[0.5, 0.5], offset=[0.5, 0.5]),
    "partial_arc": dict(pivot_deg=[270.0], arc_deg=[150.0], preload=[0.0], offset=[0.5]),
    "offset_pads": dict(pivot_deg=[90.0, 270.0], arc_deg=[150.0, 150.0], preload=[0.5, 0.5], offset=[0.7, 0.7]),
}
MODELS = {"flooded": "regular_flooded", "clamp_only": "high_ambient_pressure"}
KEYS = ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"]
NY = 4  # cross-film elements (see the docstring: compensated exactly, kept small for the node matching)
T_SUPPLY = 313.15  # K; irrelevant at constant viscosity
START = (0.15, -0.2)  # ROSS's default initial position, fractions of CB
TOL = 1e-9  # polished force residual, fraction of W
_rs = None


def ross():
    global _rs
    if _rs is None:
        warnings.filterwarnings("ignore")
        import ross as rs_module
        _rs = rs_module
    return _rs


def lubricant(ny=NY, mu=MU):
    """A constant-viscosity lubricant dict whose effective viscosity in the engine is exactly mu."""
    mu_in = mu * (1.0 - 1.0 / ny**2)
    return {
        "liquid_viscosity1": mu_in, "temperature1": T_SUPPLY,
        "liquid_viscosity2": mu_in, "temperature2": T_SUPPLY + 60.0,
        "liquid_density": 870.0, "liquid_specific_heat": 1950.0, "liquid_thermal_conductivity": 0.13,
    }


def film_min(geom, x, y):
    """Least film thickness over the pads at journal centre (x, y) in m (whirl's film formula)."""
    hmin = math.inf
    for piv, arc, m, a in zip(geom["pivot_deg"], geom["arc_deg"], geom["preload"], geom["offset"]):
        cp = CB / (1.0 - m)
        th = np.radians(piv) + np.radians(arc) * np.linspace(-a, 1.0 - a, 2001)
        h = cp - (cp - CB) * np.cos(th - np.radians(piv)) - x * np.cos(th) - y * np.sin(th)
        hmin = min(hmin, float(h.min()))
    return hmin


def ross_solve(geom, rpm, nx, nz, model, equilibrium, position, ny=NY):
    """One ROSS solver case; position in fractions of CB (the start, or the held point)."""
    # The engine builds its 3-D node matching at `position`; keep its cross-film spacing > 1 µm.
    spacing = film_min(geom, position[0] * CB, position[1] * CB) / ny
    if spacing < 2e-6:
        raise ValueError(f"cross-film spacing {spacing:.2e} m at the start would overrun ROSS's node matching")
    t0 = time.perf_counter()
    b = ross().FixedGeometryBearing(
        n=0, speed=[rpm * math.pi / 30.0], journal_diameter=D, radial_clearance=CB, pad_thickness=0.02,
        pivot_angle=np.radians(geom["pivot_deg"]), pad_arc=np.radians(geom["arc_deg"]),
        pad_axial_length=[L] * len(geom["pivot_deg"]), preload=geom["preload"], offset=geom["offset"],
        lubricant=lubricant(ny), oil_supply_temperature=T_SUPPLY, oil_flow_v=1e-4, weight=W,
        thermal_type=None, operating_type=MODELS[model], ambient_pressure_1=0.0, ambient_pressure_2=0.0,
        re_laminar=1e9, re_turbulent=2e9, equilibrium_type=equilibrium,
        initial_position=(float(position[0]), float(position[1])),
        total_ex_film=nx, total_ey_film=ny, total_ez_film=nz, total_ey_pad=2)
    dt = time.perf_counter() - t0
    o = b._results.outputs[0]
    out = {k: float(o[k][0]) for k in KEYS}
    out.update(x_cb=float(o["xj_cb"][0]), y_cb=float(o["yj_cb"][0]), fx=float(o["fx_hydro"][0]),
               fy=float(o["fy_hydro"][0]), pmax=float(o["y_max_p"][0]),
               h_min=[float(v) for v in o["h_min"][0]], seconds=dt)
    return out


def whirl_frame(r):
    """ROSS's output in whirl's conventions (identity on frame and signs, see the docstring)."""
    x, y = r["x_cb"] * CB, r["y_cb"] * CB
    att = math.degrees(math.atan2(y, x)) + 90.0  # from the load direction (−y), positive towards +θ
    att = (att + 180.0) % 360.0 - 180.0
    return {
        "eps": math.hypot(x, y) / CB, "attitude_deg": att, "x": x, "y": y,
        "K": [[r["kxx"], r["kxy"]], [r["kyx"], r["kyy"]]],
        "C": [[r["cxx"], r["cxy"]], [r["cyx"], r["cyy"]]],
        **{k: r[k] for k in KEYS},
        "peak_pressure": r["pmax"], "h_min_per_pad": r["h_min"],
        "force_residual": [r["fx"], r["fy"] - W],
    }


def ross_point(geom, rpm, nx, nz, model, tol=TOL):
    """ROSS's match_load result and its polished equilibrium on one grid."""
    raw = ross_solve(geom, rpm, nx, nz, model, "match_load", START)
    q = np.array([raw["x_cb"], raw["y_cb"]])
    seconds, steps = raw["seconds"], 0
    while True:
        r = ross_solve(geom, rpm, nx, nz, model, "match_eccentricity", q)
        seconds += r["seconds"]
        steps += 1
        f = np.array([r["fx"], r["fy"] - W])
        if math.hypot(*f) < tol * W:
            break
        if steps >= 20:
            raise RuntimeError(f"polishing did not converge: residual {f} N at {q}")
        k = np.array([[r["kxx"], r["kxy"]], [r["kyx"], r["kyy"]]]) * CB  # N per unit of x/CB
        q = q + np.linalg.solve(k, f)  # F(q + dq) ≈ F(q) − K dq = (0, W)
    return raw, r, {"match_load_s": raw["seconds"], "total_s": seconds, "polish_steps": steps}


def fd_stiffness(geom, rpm, nx, nz, model, x_cb, y_cb, step=1e-3):
    """Central differences of ROSS's own film force (held positions, step in fractions of CB)."""
    f = {}
    for name, (dx, dy) in {"+x": (step, 0), "-x": (-step, 0), "+y": (0, step), "-y": (0, -step)}.items():
        r = ross_solve(geom, rpm, nx, nz, model, "match_eccentricity", (x_cb + dx, y_cb + dy))
        f[name] = np.array([r["fx"], r["fy"]])
    h = 2.0 * step * CB
    kx, ky = -(f["+x"] - f["-x"]) / h, -(f["+y"] - f["-y"]) / h
    return [[float(kx[0]), float(ky[0])], [float(kx[1]), float(ky[1])]]


def grid_change(main, check):
    """Each coefficient's change from the check grid: relative to itself and to its matrix's largest entry."""
    own, scaled = {}, {}
    for mat in ("k", "c"):
        keys = [k for k in KEYS if k[0] == mat]
        scale = max(abs(main[k]) for k in keys)
        for k in keys:
            own[k] = abs(main[k] - check[k]) / abs(main[k])
            scaled[k] = abs(main[k] - check[k]) / scale
    for k in ("eps", "peak_pressure"):
        own[k] = abs(main[k] - check[k]) / abs(main[k])
    return {"relative": own, "of_matrix_max": scaled}


def ross_case(name, rpm, grid=(320, 80), check_grid=(160, 40), model="flooded", fd_check=False):
    """ROSS's reference numbers for one case, speed and cavitation model, in whirl's frame.

    Returns a dict: "reference" (polished equilibrium on `grid`), "ross_match_load" (ROSS's own
    equilibrium, unpolished, same grid), "check_grid" (polished, on `check_grid`, if given),
    "grid_change", "seconds" and optionally "fd_stiffness" (finite differences of ROSS's force).
    """
    geom = CASES[name]
    raw, ref, seconds = ross_point(geom, rpm, *grid, model)
    out = {"reference": whirl_frame(ref), "ross_match_load": whirl_frame(raw), "seconds": {"grid": seconds}}
    if check_grid:
        _, chk, s2 = ross_point(geom, rpm, *check_grid, model)
        out["check_grid"] = whirl_frame(chk)
        out["seconds"]["check_grid"] = s2
        out["grid_change"] = grid_change(out["reference"], out["check_grid"])
    if fd_check:
        out["fd_stiffness"] = fd_stiffness(geom, rpm, *grid, model, ref["x_cb"], ref["y_cb"])
    return out


def ross_references(cases, speeds, models, grid, check_grid, fd_check=False, log=print):
    rs = ross()
    result = {
        "meta": {
            "ross_version": rs.__version__,
            "bearing": {"diameter": D, "pad_length": L, "radial_clearance": CB, "viscosity": MU,
                        "load": [0.0, -W], "speeds_rpm": list(speeds)},
            "viscosity_passed_to_ross": lubricant()["liquid_viscosity1"],
            "effective_viscosity": MU,
            "total_ey_film": NY,
            "grid": {"total_ex_film": grid[0], "total_ez_film": grid[1]},
            "check_grid": None if not check_grid else {"total_ex_film": check_grid[0], "total_ez_film": check_grid[1]},
            "models": {m: f"operating_type={MODELS[m]!r}" for m in models},
            "conventions": "whirl's frame = ROSS's frame: theta from +x to +y, rotation towards +theta, "
                           "load -y; K = -dF/dq, C = -dF/dqdot, rows force x/y; attitude from -y towards "
                           "the rotation; lengths m, forces N, K N/m, C N s/m, pressure Pa",
        },
        "cases": {},
    }
    for name in cases:
        result["cases"][name] = {"geometry": CASES[name], "speeds": {}}
        for rpm in speeds:
            entry = {}
            for model in models:
                entry[model] = r = ross_case(name, rpm, grid, check_grid, model, fd_check)
                ref = r["reference"]
                change = max(r["grid_change"]["of_matrix_max"].values()) if check_grid else float("nan")
                log(f"{name:17s} {rpm:6.0f} rpm {model:10s} eps {ref['eps']:.5f} att {ref['attitude_deg']:7.3f}°"
                    f"  K {ref['kxx']:.4e} {ref['kxy']:.4e} {ref['kyx']:.4e} {ref['kyy']:.4e}"
                    f"  C {ref['cxx']:.4e} {ref['cxy']:.4e} {ref['cyx']:.4e} {ref['cyy']:.4e}"
                    f"  pmax {ref['peak_pressure']:.4e}  grid Δ {change:.1e}  {r['seconds']['grid']['total_s']:.1f}s",
                    flush=True)
            result["cases"][name]["speeds"][f"{rpm:g}"] = entry
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="/tmp/ross_pads.json")
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--speeds", default=",".join(f"{s:g}" for s in SPEEDS))
    ap.add_argument("--models", default=",".join(MODELS))
    ap.add_argument("--grid", default="320x80", help="total_ex_film x total_ez_film, per pad")
    ap.add_argument("--check-grid", default="160x40", help="a second grid for the convergence check, or 'none'")
    ap.add_argument("--fd-check", action="store_true", help="also difference ROSS's force for K")
    args = ap.parse_args()
    grid = tuple(int(v) for v in args.grid.split("x"))
    check = None if args.check_grid == "none" else tuple(int(v) for v in args.check_grid.split("x"))
    res = ross_references(args.cases.split(","), [float(s) for s in args.speeds.split(",")],
                          args.models.split(","), grid, check, args.fd_check)
    with open(args.out, "w") as f:
        json.dump(res, f, indent=1)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
