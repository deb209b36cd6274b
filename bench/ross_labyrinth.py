#!/usr/bin/env python3
"""ROSS 3.1.0 references for the labyrinth gas seal: leakage and the coefficients of
`ross.seals.labyrinth_seal.LabyrinthSeal` (its ideal-gas path, the thermodynamic inputs given by
hand), written as JSON; `tests/labyrinth.rs` holds these references and compares whirl's
labyrinth with them. whirl is not needed.

Seal (ROSS's own test case, `ross/tests/test_labyrinth.py`): 16 teeth, rotor diameter 145 mm,
radial clearance 0.3 mm, pitch and tooth height 3.175 mm, tooth tip width 0.1524 mm, 308 kPa to
94.3 kPa, 283.15 K, preswirl 0.98, 8000 rpm; air as a perfect gas of molar mass 28.96807 kg/kmol
(ROSS's R = 8314/M) and γ = 1.41, its viscosity a Sutherland law fitted by ROSS through
(283.15 K, 1.7746561138374613e-05 Pa·s) and (282.60903080958565 K, 1.7687886306966975e-05 Pa·s).
The teeth on both sides (ROSS's "inter"), on the rotor and on the stator; the interlocking seal
also at whirl frequencies of 0.5 and 2 times the speed (ROSS's `solver.solve(speed, frequency)`).

What ROSS's model is, read from its solver (whirl reproduces it with
`CavityTemperature::Isentropic` and `fixed_kinematic_viscosity`): each cavity keeps its throat's
isentropic temperature, the viscosity follows the fitted Sutherland law there (the fit through two
points 0.5 K apart gives S ≈ −1503 K), and the perturbed shear holds the base flow's kinematic
viscosity.

    PYENV_VERSION=3.13.0 python3 -m venv /tmp/rossenv && /tmp/rossenv/bin/pip install ross-rotordynamics==3.1.0
    /tmp/rossenv/bin/python bench/ross_labyrinth.py
"""
import json
import os
import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore")
# ROSS's gas library announces its backends on the process's stdout: keep the JSON clean
saved = os.dup(1)
os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
from ross.seals.labyrinth_seal import LabyrinthSeal  # noqa: E402
from ross.units import Q_  # noqa: E402

sys.stdout.flush()
os.dup2(saved, 1)

RPM = 8000.0
COMMON = dict(
    n=0,
    inlet_pressure=308000,
    outlet_pressure=94300,
    inlet_temperature=283.15,
    preswirl=0.98,
    speed=Q_([RPM], "RPM"),
    n_teeth=16,
    shaft_diameter=Q_(145, "mm"),
    radial_clearance=Q_(0.3, "mm"),
    pitch=Q_(3.175, "mm"),
    tooth_height=Q_(3.175, "mm"),
    tooth_width=Q_(0.1524, "mm"),
    molar_mass=28.96807,
    reference_temperatures=[283.15, 282.60903080958565],
    reference_viscosities=[1.7746561138374613e-05, 1.7687886306966975e-05],
    gamma=1.41,
)

out = {}
for kind in ["inter", "rotor", "stator"]:
    seal = LabyrinthSeal(**COMMON, seal_type=kind)
    w = RPM * np.pi / 30.0
    row = {}
    for ratio in ([0.5, 1.0, 2.0] if kind == "inter" else [1.0]):
        r = seal.solver.solve(w, ratio * w)
        row[str(ratio)] = {k: float(r[k]) for k in ["kxx", "kxy", "cxx", "cxy"]}
    row["leakage"] = float(seal.seal_leakage[0])
    row["pressure"] = [float(p) for p in seal.solver.p]
    out[kind] = row
print(json.dumps(out, indent=1))
