"""ROSS rotors into whirl models: `load_ross` reads a rotor ROSS 3.x saved (`Rotor.save`, TOML or
JSON) without ROSS installed; `from_ross` takes a live `ross.Rotor` (it saves it to a temporary
file and reads that, so that both paths are one).

What is carried over (SI, as ROSS keeps it): shaft elements with their material (rho, E, G_s),
their switches (shear_effects, rotary_inertia, gyroscopic), axial force and own proportional
damping (alpha, beta), tapers and parallel elements (a further element on the same node interval
becomes a sleeve shaft tied rigidly to the main shaft at both of its nodes, which is how ROSS adds
parallel elements' matrices), disks (m, Id, Ip), point masses at shaft nodes, bearings and seals
with their stiffness, damping and mass coefficients over speed, whirl frequency or both,
interpolated as ROSS does (PCHIP or linear, the end slope continued outside the table). Where
ROSS has something whirl cannot express — a torque on an element, a shear
coefficient other than Cowper's, a connection to a node off the shaft, the rotor's modal damping —
the import fails with a message naming the element; it never approximates.
ROSS's axial and torsional coefficients (kzz, czz) are left out: whirl is lateral only.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from typing import Any, Dict, List

COEFFICIENTS = ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"]
MASSES = ["mxx", "mxy", "myx", "myy"]


class RossImportError(ValueError):
    """A ROSS rotor with something whirl cannot express (the message names the element)."""


def _read(path: str) -> Dict[str, Any]:
    with open(path, "rb") as f:
        raw = f.read()
    if path.lower().endswith(".json"):
        return json.loads(raw)
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib
    return tomllib.loads(raw.decode("utf-8"))


def _num(x) -> str:
    return repr(float(x))


def _list(xs) -> str:
    return "[" + ", ".join(_num(x) for x in xs) + "]"


def _nonzero(v) -> bool:
    if isinstance(v, (list, tuple)):
        return any(_nonzero(x) for x in v)
    return float(v) != 0.0


def _kind(key: str) -> str:
    return key.split("_", 1)[0]


def _coefficient(key: str, name: str, v, speed, freq) -> str:
    """One ROSS coefficient on its table's axes as a whirl model file value: a number, one per
    speed or whirl frequency, or a row of one per whirl frequency for each speed."""
    def flat(x):
        return [y for r in x for y in (r if isinstance(r, list) else [r])] if isinstance(x, list) else [x]

    values = flat(v)
    if len(set(values)) == 1:
        return _num(values[0])
    shape = [len(a) for a in (speed, freq) if a is not None]
    if not shape:
        raise RossImportError(f"{key}: {name} has {len(values)} values but the bearing has no speed or frequency axis")
    if len(shape) == 1:
        if len(values) != shape[0]:
            raise RossImportError(f"{key}: {name} has {len(values)} values, its axis {shape[0]}")
        return _list(values)
    rows = v if isinstance(v, list) and all(isinstance(r, list) for r in v) else None
    if rows is None or len(rows) != shape[0] or any(len(r) != shape[1] for r in rows):
        raise RossImportError(f"{key}: {name} is not a table of {shape[0]} speeds by {shape[1]} frequencies")
    return "[" + ", ".join(_list(r) for r in rows) + "]"


def ross_to_toml(data: Dict[str, Any], title: str = "") -> str:
    """The whirl model file (TOML) of a rotor as ROSS saves it (module docs)."""
    params = data.get("parameters", {})
    for p in ("default_damping_ratio", "modal_damping_ratio"):
        if params.get(p) is not None and _nonzero(params.get(p)):
            raise RossImportError(f"the rotor's {p} = {params[p]}: whirl has no modal damping of the whole rotor (its proportional damping is [rayleigh] alpha and beta)")
    alpha, beta = float(params.get("alpha") or 0.0), float(params.get("beta") or 0.0)
    shafts, disks, bearings, masses = [], [], [], []
    for key, el in data.items():
        if not isinstance(el, dict) or key == "parameters":
            continue
        kind = _kind(key)
        if kind == "ShaftElement":
            shafts.append((key, el))
        elif kind == "DiskElement":
            disks.append((key, el))
        elif kind == "PointMass":
            masses.append((key, el))
        elif kind.endswith("BearingElement") or kind == "SealElement" or all(c in el for c in ("kxx", "cxx")):
            bearings.append((key, el))
        else:
            raise RossImportError(f"{key}: ROSS element kind {kind} has no whirl counterpart")
    if not shafts:
        raise RossImportError("the rotor has no ShaftElement")

    out = [f'units = "si"\ntitle = {json.dumps(title or "rotor imported from ROSS")}\n']
    if alpha != 0.0 or beta != 0.0:
        # ROSS's proportional damping alpha M0 + beta K0 of the elements other than bearings
        out.append(f"[rayleigh]\nalpha = {_num(alpha)}\nbeta = {_num(beta)}\n")
    mats: Dict[str, tuple] = {}
    for key, e in shafts:
        if _nonzero(e.get("torque", 0.0)):
            raise RossImportError(f"{key}: torque = {e['torque']}: whirl has no element with a torque")
        if e.get("shear_method_calc", "cowper") != "cowper":
            raise RossImportError(f"{key}: shear_method_calc = {e['shear_method_calc']!r}: whirl's Timoshenko elements use Cowper's shear coefficient")
        m = e["material"]
        props = (float(m["rho"]), float(m["E"]), float(m["G_s"]))
        name = m.get("name", "material")
        while name in mats and mats[name] != props:
            name += "'"
        mats[name] = props
        e["_material"] = name
    # the shaft's beam theory is its elements' most common one; the others say their own
    shear = [bool(e.get("shear_effects", True)) for _, e in shafts]
    timoshenko = 2 * sum(shear) >= len(shear)
    beam = "timoshenko" if timoshenko else "euler-bernoulli"
    for name, (rho, e, g) in mats.items():
        out.append(f"[[material]]\nname = {json.dumps(name)}\ndensity = {_num(rho)}\ne = {_num(e)}\ng = {_num(g)}\n")

    by_n: Dict[int, List[Dict[str, Any]]] = {}
    for key, e in shafts:
        e["_key"] = key
        by_n.setdefault(int(e["n"]), []).append(e)
    ns = sorted(by_n)
    if ns != list(range(len(ns))):
        raise RossImportError("the shaft elements do not cover consecutive node intervals from node 0")
    n_nodes = len(ns) + 1
    main, extra = [], []
    for n in ns:
        els = sorted(by_n[n], key=lambda x: float(x["idl"]))
        main.append(els[0])
        extra.extend(els[1:])

    def element(e) -> str:
        s = f'  [[shaft.element]]\n  length = {_num(e["L"])}\n  material = {json.dumps(e["_material"])}\n'
        idl, odl = float(e["idl"]), float(e["odl"])
        idr = float(e["idr"]) if e.get("idr") is not None else idl
        odr = float(e["odr"]) if e.get("odr") is not None else odl
        if idl == idr and odl == odr:
            s += f"  od = {_num(odl)}\n  bore = {_num(idl)}\n"
        else:
            s += f"  od_left = {_num(odl)}\n  od_right = {_num(odr)}\n  bore_left = {_num(idl)}\n  bore_right = {_num(idr)}\n"
        if bool(e.get("shear_effects", True)) != timoshenko:
            s += '  beam = "%s"\n' % ("timoshenko" if not timoshenko else "euler-bernoulli")
        for p in ("rotary_inertia", "gyroscopic"):
            if not e.get(p, True):
                s += f"  {p} = false\n"
        if _nonzero(e.get("axial_force", 0.0)):
            s += f"  axial_force = {_num(e['axial_force'])}\n"
        a, b = float(e.get("alpha") or 0.0), float(e.get("beta") or 0.0)
        if a != 0.0 or b != 0.0:
            s += f"  rayleigh = {{ alpha = {_num(a)}, beta = {_num(b)} }}\n"
        return s

    out.append(f'[[shaft]]\nname = "rotor"\nbeam = "{beam}"\n' + "".join(element(e) for e in main))
    # node positions along the main shaft, for the sleeves' starts
    z = [0.0]
    for e in main:
        z.append(z[-1] + float(e["L"]))
    next_station = n_nodes + 1
    ties = []
    extra.sort(key=lambda e: int(e["n"]))
    runs: List[List[Dict[str, Any]]] = []
    for e in extra:
        alone = sum(1 for x in extra if int(x["n"]) == int(e["n"])) == 1
        if runs and int(runs[-1][-1]["n"]) + 1 == int(e["n"]) and alone:
            runs[-1].append(e)
        else:
            runs.append([e])
    for k, run in enumerate(runs):
        n0 = int(run[0]["n"])
        out.append(f'[[shaft]]\nname = "sleeve{k + 1}"\nbeam = "{beam}"\nstart = {_num(z[n0])}\n' + "".join(element(e) for e in run))
        for i in range(len(run) + 1):
            ties.append((n0 + i + 1, next_station + i))
        next_station += len(run) + 1

    def station(node, key) -> int:
        node = int(node)
        if not 0 <= node < n_nodes:
            raise RossImportError(f"{key}: node {node} is not on the shaft (nodes 0 to {n_nodes - 1}); whirl connects shaft stations only")
        return node + 1

    for key, d in disks:
        out.append(f"[[disk]]\nstation = {station(d['n'], key)}\nmass = {_num(d['m'])}\nit = {_num(d['Id'])}\nip = {_num(d['Ip'])}\n")
    for key, p in masses:
        mx, my = float(p.get("mx", p.get("m", 0.0))), float(p.get("my", p.get("m", 0.0)))
        if mx != my:
            raise RossImportError(f"{key}: mx = {mx} and my = {my} differ: whirl's point masses are the same in x and y")
        out.append(f"[[disk]]\nstation = {station(p['n'], key)}\nmass = {_num(mx)}\n")
    for key, b in bearings:
        missing = [c for c in COEFFICIENTS if c not in b]
        if missing:
            raise RossImportError(f"{key}: no {', '.join(missing)} table (a {_kind(key)} whose coefficients ROSS computes when built has no whirl counterpart; save it with BearingElement.save_coefficient_table)")
        i = station(b["n"], key)
        j = 0 if b.get("n_link") is None else station(b["n_link"], key)
        s = f"[[bearing]]\nname = {json.dumps(str(b.get('tag', key)))}\nstations = [{i}, {j}]\n"
        # the table's axes: rotor speed and whirl frequency (rad/s in ROSS), an axis of one
        # value being no axis
        speed = b.get("speed") if b.get("speed") is not None and len(b["speed"]) > 1 else None
        freq = b.get("frequency") if b.get("frequency") is not None and len(b["frequency"]) > 1 else None
        if speed is not None:
            s += f"speeds_rpm = {_list(w * 30.0 / math.pi for w in speed)}\n"
        if freq is not None:
            s += f"whirl_cpm = {_list(w * 30.0 / math.pi for w in freq)}\n"
        if speed is not None or freq is not None:
            if b.get("interpolation", "pchip") == "pchip":
                s += 'interpolation = "pchip"\n'
            s += 'extrapolate = "linear"\n'
        masses = [m for m in MASSES if m in b and _nonzero(b[m])]
        for c in COEFFICIENTS + masses:
            s += f"{c} = {_coefficient(key, c, b[c], speed, freq)}\n"
        out.append(s)
    for a, c in ties:
        out.append(f"[[tie]]\nstations = [{a}, {c}]\n")
    return "\n".join(out)


def load_ross(path, title: str = ""):
    """The whirl model of a rotor ROSS saved (`Rotor.save`, .toml or .json); ROSS is not needed."""
    from . import Model

    path = os.fspath(path)
    return Model.from_toml(ross_to_toml(_read(path), title or os.path.basename(path)), path)


def from_ross(rotor, title: str = ""):
    """The whirl model of a live ROSS 3.x `Rotor` (saved to a temporary file, then `load_ross`)."""
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "rotor.toml")
        rotor.save(p)
        return load_ross(p, title or "rotor imported from ROSS")
