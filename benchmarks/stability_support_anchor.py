"""The support head's contact values against the thesis tap tests, and what they do to the lobes (on demand).

    .venv/bin/python benchmarks/stability_support_anchor.py

1. Tap-test anchor (App. C.5; D.2 section 3.2, Fig 6): peak |H| at point 1
   (Xw = -10, Yw = -6 mm) of the plate FE wall (thesis Rayleigh damping) with the
   support head at the same point, as a Hertzian contact k(F) = k_120 (F/120 N)^(1/3)
   with damping c: the reduction from the unsupported peak for 120/200/280 N over a
   grid of (k_120, c). The thesis: about 95 % at 120 N, little change to 280 N.
2. Lobes at points 1 and 2 (Xw = -125) for the thesis peripheral cut
   (scenario_peripheral, b/D = 0.1, 2 flutes) without and with the support
   (k_120 = 1e4 N/mm, c = 0.3 N s/mm), zoa and sdm, 5000-20000 rpm.
3. Table 5.1 (aggressive vs conservative pocket roughing, 4000 rpm, 3 flutes,
   D = 16 mm, a = 29.5 mm, b = 2 mm): the two sets differ only in feed per tooth,
   which does not enter linear chatter stability; the depth limit at 4000 rpm of the
   thesis wall (a stand-in: the pocketed Al7075 part is not modelled; the Al6082
   coefficients of Table 3.2 are used) with and without the support.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main() -> int:
    import numpy as np

    from forcecoef.scenario import load_scenario
    from stability import CuttingProcess, process_from_scenario
    from stability.lobes import stability_lobes
    from stability.support import hertz_contact_stiffness, peak_receptance, wall_dynamics_from_fe
    from stiffness.maps import Wall
    from stiffness.modal import modal_analysis
    from stiffness.registry import build_map

    smap = build_map("plate", wall=Wall())
    basis = modal_analysis(smap, 20)
    p1, _ = wall_dynamics_from_fe(smap, -10.0, -6.0, modes=basis)
    bare, f_bare = peak_receptance(p1, 6000.0)
    print(f"1. point 1 unsupported: peak |H| = {bare:.4g} mm/N at {f_bare:.0f} Hz")
    print(f"{'k_120 [N/mm]':>12} {'c [N s/mm]':>10}   reduction at 120 / 200 / 280 N")
    for k120 in (3e3, 5e3, 1e4, 2e4, 5e4):
        for c in (0.0, 0.3, 1.0):
            red = []
            for force in (120.0, 200.0, 280.0):
                k = float(hertz_contact_stiffness(force, k120))
                red.append(1 - peak_receptance(p1.with_support(k, c), 6000.0)[0] / bare)
            print(f"{k120:12.0f} {c:10.1f}   " + " / ".join(f"{100 * r:5.1f} %" for r in red))

    process = process_from_scenario(load_scenario("scenario_peripheral"))
    rpm = np.linspace(5000, 20000, 151)
    print("\n2. lobes, scenario_peripheral (2 flutes, b/D = 0.1, down), 5000-20000 rpm: lowest limit [mm]")
    for name, (x, y) in {"point 1": (-10.0, -6.0), "point 2": (-125.0, -6.0)}.items():
        modes = modal_analysis(smap, 6)
        for k120 in (0.0, 3e3, 1e4):
            dyn, _ = wall_dynamics_from_fe(smap, x, y, modes=modes, support_stiffness_N_per_mm=k120,
                                           support_damping_Ns_per_mm=0.3 if k120 else 0.0)
            z = stability_lobes(process, dyn, rpm, method="zoa")
            s = stability_lobes(process, dyn, rpm, method="sdm", n_depths=60, steps=20)
            print(f"  {name} k_120 = {k120:7.0f} N/mm: zoa {np.nanmin(z.depth_limit_mm):8.3f}, "
                  f"sdm {np.nanmin(s.depth_limit_mm):8.3f} ({np.sum(s.kind == 'flip')} flip speeds)")

    table51 = CuttingProcess(flutes=3, ktc_N_per_mm2=1168.0, krc_N_per_mm2=632.0, radial_immersion=2.0 / 16.0,
                             milling="down", helix_deg=30.0)
    print("\n3. Table 5.1 roughing at 4000 rpm (a = 29.5 mm), thesis wall at point 2 as stand-in:")
    modes = modal_analysis(smap, 6)
    for k120 in (0.0, 1e4):
        dyn, _ = wall_dynamics_from_fe(smap, -125.0, -6.0, modes=modes, support_stiffness_N_per_mm=k120,
                                       support_damping_Ns_per_mm=0.3 if k120 else 0.0)
        s = stability_lobes(table51, dyn, [4000.0], method="sdm", depth_max_mm=400.0, n_depths=400, steps=20)
        print(f"  k_120 = {k120:7.0f} N/mm: limit {s.depth_limit_mm[0]:.3f} mm ({s.kind[0]}) -> 29.5 mm is "
              f"{'stable' if s.depth_limit_mm[0] > 29.5 else 'unstable'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
