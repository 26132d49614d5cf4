"""Benchmark and table: the Kirchhoff plate against the 3-D solid model (issue 9 §2), with timings.

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/solid_vs_plate.py

Prints, for the walls of tests/stiffness/test_solid.py (the single source of the cases), the plate
and solid stiffness at each point, the difference, the distance to the nearest clamp in
thicknesses and the solid model's size and times; then the thesis wall's near-clamp band and a
solid mesh-convergence check.
"""

from __future__ import annotations

import importlib.util
import time
from pathlib import Path

import numpy as np

from stiffness.maps import Wall
from stiffness.plate import plate_map
from stiffness.solid import SolidModel, solid_stiffness_N_per_mm


def _cases():
    path = Path(__file__).resolve().parents[1] / "tests" / "stiffness" / "test_solid.py"
    spec = importlib.util.spec_from_file_location("test_solid_cases", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module, [module.FAST_CASE] + module.SLOW_CASES


def main() -> None:
    module, cases = _cases()
    print(f"{'wall':36s} {'x_mm':>8s} {'y_mm':>8s} {'d/t':>5s} {'plate_N_per_mm':>15s} {'solid_N_per_mm':>15s} "
          f"{'diff_%':>7s}")
    for case in cases:
        t0 = time.perf_counter()
        x, y, kp, ks, diff = module.compare(case)
        dt = time.perf_counter() - t0
        wall = case[1]
        d = wall.clamp_distance_mm(x, y) / wall.thickness_mm
        for i in range(x.size):
            print(f"{case[0]:36s} {x[i]:8.1f} {y[i]:8.1f} {d[i]:5.1f} {kp[i]:15.1f} {ks[i]:15.1f} "
                  f"{100 * diff[i]:7.2f}")
        print(f"{'':36s} plate + solid time {dt:.1f} s")
    wall = Wall()
    y = np.array([-95.6, -85.0, -67.6, -54.1, -40.0, -6.0])
    x = np.full(y.size, -125.0)
    kp = plate_map(wall).stiffness_N_per_mm(x, y)
    for h, layers in ((None, 1), (wall.thickness_mm / 2, 1), (None, 2)):
        ks, info = solid_stiffness_N_per_mm(SolidModel(wall=wall, mesh_size_mm=h, layers=layers), x, y,
                                            return_info=True)
        print(f"thesis wall, solid h={info['mesh_size_mm']:g} mm, {layers} layer(s): {info['dofs']} DOFs, "
              f"assembly {info['assembly_s']:.1f} s, factorisation {info['factor_s']:.1f} s, "
              f"total {info['total_s']:.1f} s")
        for yi, a, b in zip(y, kp, ks):
            print(f"   x=-125 y={yi:7.1f}  clamp distance {yi + wall.height_mm:5.1f} mm "
                  f"({(yi + wall.height_mm) / wall.thickness_mm:4.1f} t): plate {a:10.1f}  solid {b:10.1f}  "
                  f"plate/solid-1 = {100 * (a / b - 1):6.1f} %")


if __name__ == "__main__":
    main()
