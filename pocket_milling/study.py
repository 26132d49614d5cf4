"""The D.1 comparison: AU / AS / CU maximum floor and wall errors over every pocket, next to D.1's numbers.

D.1 (and thesis §5.2.2) report the maximum of the 72 floor probe points of
each part (AS about 40 um, 63 % below CU) and, for the side walls, that CU
was 6 % better and support only 1 % better (Fig 5.19; the walls' probe
points are not given: here 3 points near the top of every side wall).
"""

from __future__ import annotations

import numpy as np

from pocket_milling.carried import carried_floor, carried_wall
from pocket_milling.form_error import floor_errors, wall_errors
from pocket_milling.model import Pad, PocketSolver

__all__ = ["pocket_study", "d1_comparison", "carried_comparison", "CARRIED_CASES", "D1_NUMBERS"]

#: What D.1 / thesis §5.2.2 report (calibration_data reported_values): max AS floor error [mm],
#: AS vs CU floor decrease [%], walls: CU and AS decreases [%], productivity [%].
D1_NUMBERS = {"floor_max_as_mm": 0.040, "floor_decrease_as_vs_cu_pct": 63.0, "wall_decrease_cu_pct": 6.0,
              "wall_decrease_as_pct": 1.0, "productivity_pct": 37.0}


def pocket_study(solver: PocketSolver, tool, coefficients, pad: Pad, *, pockets=None) -> dict:
    """Floor and wall errors of every pocket (each pocket with the pad under its own floor)."""
    numbers = range(1, len(solver.model.profile.pockets()) + 1) if pockets is None else pockets
    floors = [floor_errors(solver, int(p), tool, coefficients, pad) for p in numbers]
    walls = [wall_errors(solver, int(p), tool, coefficients, pad) for p in numbers]
    carried = {case: ([carried_floor(f, tool, coefficients, *case) for f in floors],
                      [carried_wall(w, tool, coefficients, *case) for w in walls]) for case in CARRIED_CASES}
    return {"floors": floors, "walls": walls, "carried": carried}


#: The D.1 parts with roughing carried into finishing: (part, how the pad carries the force change).
CARRIED_CASES = (("AU", "force-controlled"), ("CU", "force-controlled"), ("AS", "force-controlled"), ("AS", "held"))


def _max_abs(arrays) -> float:
    return float(np.max(np.abs(np.concatenate([np.asarray(a).reshape(-1) for a in arrays]))))


def d1_comparison(study: dict) -> list[dict]:
    """Records: quantity, model value, D.1 value, and why they differ where they must."""
    floors, walls = study["floors"], study["walls"]
    fu = _max_abs([f.unsupported_mm for f in floors])
    fh = _max_abs([f.pad_held_mm for f in floors])
    fc = _max_abs([f.pad_force_controlled_mm for f in floors])
    wu = _max_abs([w.unsupported_mm for w in walls])
    ws = _max_abs([w.pad_mm for w in walls])
    same = "AU = CU: both parts finish at 0.075 mm/tooth; a model of the finishing pass cannot tell them apart"
    return [
        {"quantity": "floor max |error| CU (= AU)", "unit": "mm", "model": fu, "d1": None, "note": same},
        {"quantity": "floor max |error| AS, force-controlled pad", "unit": "mm", "model": fc,
         "d1": D1_NUMBERS["floor_max_as_mm"], "note": "pad pushes 60 N; ideal force control adds no static stiffness"},
        {"quantity": "floor max |error| AS, pad held in place", "unit": "mm", "model": fh,
         "d1": D1_NUMBERS["floor_max_as_mm"], "note": "pad as a preloaded spring bed; its 60 N push overcuts"},
        {"quantity": "floor decrease AS vs CU, force-controlled", "unit": "%", "model": 100 * (1 - fc / fu),
         "d1": D1_NUMBERS["floor_decrease_as_vs_cu_pct"], "note": ""},
        {"quantity": "floor decrease AS vs CU, pad held", "unit": "%", "model": 100 * (1 - fh / fu),
         "d1": D1_NUMBERS["floor_decrease_as_vs_cu_pct"], "note": ""},
        {"quantity": "wall max |error| AU (= CU)", "unit": "mm", "model": wu, "d1": None, "note": same},
        {"quantity": "wall decrease AS vs AU", "unit": "%", "model": 100 * (1 - ws / wu),
         "d1": D1_NUMBERS["wall_decrease_as_pct"], "note": "the pad pushes normal to the floor, the walls bend normal to themselves"},
        {"quantity": "wall decrease CU vs AU", "unit": "%", "model": 0.0, "d1": D1_NUMBERS["wall_decrease_cu_pct"],
         "note": same},
    ]


def carried_comparison(study: dict) -> list[dict]:
    """Records as :func:`d1_comparison`, with roughing's error carried into finishing (AU and CU now differ)."""
    c = study["carried"]
    floor = {k: _max_abs([x.final_mm for x in v[0]]) for k, v in c.items()}
    wall = {k: _max_abs([x.final_mm for x in v[1]]) for k, v in c.items()}
    au, cu = ("AU", "force-controlled"), ("CU", "force-controlled")
    fc, held = ("AS", "force-controlled"), ("AS", "held")
    bound = "roughing on the finished part's compliance: an upper bound on its error (pocket_milling.carried)"
    rows = [{"quantity": f"floor max |error| {name}", "unit": "mm", "model": floor[k],
             "d1": D1_NUMBERS["floor_max_as_mm"] if k[0] == "AS" else None, "note": bound}
            for name, k in (("AU", au), ("CU", cu), ("AS, force-controlled pad", fc), ("AS, pad held", held))]
    rows += [
        {"quantity": "floor decrease AS vs CU, force-controlled", "unit": "%", "model": 100 * (1 - floor[fc] / floor[cu]),
         "d1": D1_NUMBERS["floor_decrease_as_vs_cu_pct"], "note": ""},
        {"quantity": "floor decrease AS vs CU, pad held", "unit": "%", "model": 100 * (1 - floor[held] / floor[cu]),
         "d1": D1_NUMBERS["floor_decrease_as_vs_cu_pct"], "note": ""},
        {"quantity": "wall max |error| AU", "unit": "mm", "model": wall[au], "d1": None, "note": bound},
        {"quantity": "wall max |error| CU", "unit": "mm", "model": wall[cu], "d1": None, "note": bound},
        {"quantity": "wall decrease AS (held) vs AU", "unit": "%", "model": 100 * (1 - wall[held] / wall[au]),
         "d1": D1_NUMBERS["wall_decrease_as_pct"], "note": "the pad pushes normal to the floor"},
        {"quantity": "wall decrease CU vs AU", "unit": "%", "model": 100 * (1 - wall[cu] / wall[au]),
         "d1": D1_NUMBERS["wall_decrease_cu_pct"], "note": "the roughing feed leaves more wall stock for AU"},
    ]
    return rows
