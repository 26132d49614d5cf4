"""The solid against CalculiX (an independent FE code) on the same quadratic-tetrahedron mesh.

Writes the mesh of a shipped part as C3D10 elements (scikit-fem's P2 node order is CalculiX's:
corners, then edges 1-2, 2-3, 3-1, 1-4, 2-4, 3-4), the clamped nodes as *BOUNDARY, one patch
load case as *CLOAD (the same consistent nodal forces), and asks ccx for the static
displacement and the first six natural frequencies. Compares the load's work-conjugate
compliance f.u and the frequencies, and times both codes.

CalculiX reads at most 20 characters of a number in a deck line: the first version of this
script wrote nodal forces with ``%.15g``, and three of them, ~1e-18 N, came out 21 characters
long ("-6.13559827944051e-18"), which ccx read as "-6.13559827944051e-1" = -0.61 N; its compliance
was then 1.85x ours (2.9x on another part) while the frequencies agreed to 1e-6 %. Every number
is now written with at most 17 characters (``%.10e``), and forces below 1e-12 of the largest are
dropped (they are round-off of the patch integration).

Run:  .venv/bin/python benchmarks/structure_calculix.py [--part ribbed_wall] [--through 1]
Needs ``ccx`` (Debian: apt-get install calculix-ccx).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--part", default="ribbed_wall")
    ap.add_argument("--through", type=int, default=1)
    ap.add_argument("--point", default="-100,-10")
    ap.add_argument("--keep", help="copy the CalculiX deck and output to this folder")
    ap.add_argument("--modes", type=int, default=6, help="natural frequencies to compare")
    ap.add_argument("--wall-size", type=float, default=None,
                    help="instead of --part: the thesis wall as a box with this largest element [mm] (sets the DOFs)")
    a = ap.parse_args()
    ccx = shutil.which("ccx")
    if ccx is None:
        raise SystemExit("ccx not found (apt-get install calculix-ccx)")
    from stiffness.solid_map import SolidStiffnessMap
    from structure import SolidModel
    from thinwall.parts import resolve_part

    if a.wall_size is not None:
        from stiffness.maps import Wall
        from stiffness.solid_map import wall_solid

        wall = Wall()
        solid = wall_solid(wall, max_size_mm=a.wall_size)
        a.part = f"thesis wall, {a.wall_size:g} mm elements"
    else:
        part = resolve_part(a.part)
        wall, solid = part.wall(), part.solid(elements_through=a.through)
    t0 = time.perf_counter()
    model = SolidModel(solid)
    x, y = map(float, a.point.split(","))
    pts = SolidStiffnessMap(wall, solid).face_points(x, y)
    F, _, _ = model.load_cases(pts, read="patch")
    u = model.solve(F)
    F = F.toarray()
    ours_c = float(F[:, 0] @ u[:, 0])
    modes = model.modes(a.modes)
    ours_s = time.perf_counter() - t0
    basis = model.basis
    full = np.zeros(model.n_dofs)
    full[model.free] = F[:, 0]
    fixed_nodes = np.setdiff1d(np.arange(basis.N), model.free[::3] // 3)
    xyz = basis.doflocs.T
    conn = basis.element_dofs.T + 1
    m = solid.material
    with tempfile.TemporaryDirectory() as tmp:
        deck = Path(tmp) / "part.inp"
        with open(deck, "w") as f:
            f.write("*NODE, NSET=NALL\n")
            f.writelines(f"{i + 1},{p[0]:.10e},{p[1]:.10e},{p[2]:.10e}\n" for i, p in enumerate(xyz))
            f.write("*ELEMENT, TYPE=C3D10, ELSET=EALL\n")
            f.writelines(f"{e + 1}," + ",".join(map(str, c)) + "\n" for e, c in enumerate(conn))
            f.write("*NSET, NSET=FIX\n")
            f.writelines(f"{n + 1},\n" for n in fixed_nodes)
            f.write(f"*MATERIAL, NAME=AL\n*ELASTIC\n{m.E_MPa:.10e},{m.poisson:.10e}\n*DENSITY\n{m.density_t_per_mm3:.10e}\n")
            f.write("*SOLID SECTION, ELSET=EALL, MATERIAL=AL\n*BOUNDARY\nFIX,1,3\n")
            f.write("*STEP\n*STATIC\n*CLOAD\n")
            nz = np.flatnonzero(np.abs(full) > 1e-12 * np.abs(full).max())
            f.writelines(f"{d // 3 + 1},{d % 3 + 1},{full[d]:.10e}\n" for d in nz)
            f.write("*NODE PRINT, NSET=NALL\nU\n*END STEP\n")
            f.write(f"*STEP\n*FREQUENCY\n{a.modes}\n*END STEP\n")
        t1 = time.perf_counter()
        threads = str(len(os.sched_getaffinity(0)))     # both codes may use every core
        env = {**os.environ, "OMP_NUM_THREADS": threads, "CCX_NPROC_EQUATION_SOLVER": threads}
        r = subprocess.run([ccx, "-i", "part"], cwd=tmp, capture_output=True, text=True, env=env)
        ccx_s = time.perf_counter() - t1
        dat = (Path(tmp) / "part.dat").read_text()
        (Path(tmp) / "ccx_stdout.txt").write_text(r.stdout)
        if a.keep:
            shutil.copytree(tmp, a.keep, dirs_exist_ok=True)
    if r.returncode:
        raise SystemExit(r.stdout[-2000:])
    disp = np.zeros((basis.N, 3))
    block = dat.split("displacements")[1].split("E I G E N")[0] if "E I G E N" in dat else dat.split("displacements")[1]
    for line in block.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0].isdigit():
            disp[int(parts[0]) - 1] = [float(v) for v in parts[1:]]
    ccx_c = float(full @ disp.reshape(-1))
    eig = re.findall(r"^\s+(\d+)\s+([-\d.E+]+)\s+([-\d.E+]+)\s+([-\d.E+]+)\s+([-\d.E+]+)\s*$",
                     dat.split("E I G E N V A L U E   O U T P U T")[1], flags=re.M) if "E I G E N V A L U E" in dat else []
    ccx_f = [float(e[3]) for e in eig[:a.modes]]   # columns: mode, eigenvalue, rad/time, cycles/time, imaginary
    print(json.dumps({"part": a.part, "dofs": int(model.free.size), "point_mm": pts[0].tolist(),
                      "compliance_ours_mm_per_N": ours_c, "compliance_ccx_mm_per_N": ccx_c,
                      "compliance_diff_pct": 100 * (ours_c / ccx_c - 1),
                      "f_ours_Hz": modes.natural_frequency_Hz.tolist(), "f_ccx_Hz": ccx_f,
                      "f_diff_pct": [100 * (o / c - 1) for o, c in zip(modes.natural_frequency_Hz, ccx_f)],
                      "ours_s": ours_s, "ccx_s": ccx_s}, indent=1))


if __name__ == "__main__":
    main()
