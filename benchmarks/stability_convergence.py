"""Converged sdm lobes: accuracy against a fine reference and the time of the report's stability section.

    .venv/bin/python benchmarks/stability_convergence.py [--quick]

1. The report's stability section (thesis wall at (-125, -6) mm, plate FE, 6 modes, Table 3.4 cut,
   5000-20000 rpm every 200 rpm, unsupported and with the rubber roller; Table 5.1 at 4000 rpm):
   the old settings (40 depths, 20 steps, no refinement) against the new ones (40 depths, steps from
   the modes, islands searched, every limit checked with twice the steps), each against a reference
   (120 steps, 400 depths, refined). Process CPU time (the machine is shared), best of one run.
2. Issue 18's example: `thinwall lobes --mode 875,0.02,2500 --rpm 3000:30000:150` at 21 600 rpm.
"""

from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def _errors(test, ref, depth_max):
    import numpy as np

    a = np.where(np.isfinite(test.depth_limit_mm), test.depth_limit_mm, depth_max)
    b = np.where(np.isfinite(ref.depth_limit_mm), ref.depth_limit_mm, depth_max)
    both_top = (a >= depth_max) & (b >= depth_max)
    rel = np.where(both_top, 0.0, np.abs(a / b - 1.0))
    return float(rel.max()), int(np.sum(rel > 0.02)), int(np.argmax(rel))


def main() -> int:
    import numpy as np

    from forcecoef.scenario import load_scenario
    from reports.sections.stability import N_MODES, POINT_MM, RPM, SUPPORT_FORCE_N
    from stability import WallDynamics, process_from_scenario
    from stability.lobes import stability_lobes
    from stability.support import wall_dynamics_from_fe
    from stiffness.contact import support_head
    from stiffness.maps import Wall
    from stiffness.modal import modal_analysis
    from stiffness.registry import build_map

    quick = "--quick" in sys.argv
    smap = build_map("plate", wall=Wall())
    basis = modal_analysis(smap, N_MODES)
    x, y = POINT_MM
    bare, _ = wall_dynamics_from_fe(smap, x, y, modes=basis)
    coupling = support_head("rubber_roller").coupling(SUPPORT_FORCE_N)
    held, _ = wall_dynamics_from_fe(smap, x, y, modes=basis, support_stiffness_N_per_mm=coupling.stiffness_N_per_mm,
                                    support_damping_Ns_per_mm=coupling.damping_Ns_per_mm)
    process = process_from_scenario(load_scenario("scenario_peripheral"))
    rpm = RPM[::4] if quick else RPM
    print(f"1. report section: {rpm.size} speeds, unsupported and supported (k = {coupling.stiffness_N_per_mm:g} N/mm, "
          f"c = {coupling.damping_Ns_per_mm:g} N s/mm)")
    settings = {"old (40 depths, 20 steps)": dict(n_depths=40, steps=20, refine=False),
                "new (40 depths, auto steps, refined)": dict(n_depths=40)}
    for label, dyn in (("unsupported", bare), ("supported", held)):
        ref = stability_lobes(process, dyn, rpm, n_depths=400, steps=120)
        top = ref.depth_max_mm
        for name, kw in settings.items():
            t0 = time.process_time()
            got = stability_lobes(process, dyn, rpm, **kw)
            dt = time.process_time() - t0
            err, bad, i = _errors(got, ref, top)
            print(f"   {label:11} {name:38} {dt:6.1f} s CPU, worst {100 * err:6.2f} % at {rpm[i]:g} rpm "
                  f"({got.depth_limit_mm[i]:.4g} vs {ref.depth_limit_mm[i]:.4g} mm), {bad} speed(s) > 2 %, "
                  f"lowest {np.nanmin(np.where(np.isfinite(got.depth_limit_mm), got.depth_limit_mm, np.nan)):.4g} mm")
    # Table 5.1 at 4000 rpm (as reports.sections.stability._table_5_1)
    import calibration_data
    from stability import CuttingProcess

    pocket, _ = calibration_data.load_parameters("pocket_conditions")
    sc = load_scenario("scenario_peripheral")
    tool, rough = pocket["tool"], pocket["aggressive"]
    t51 = CuttingProcess(flutes=int(tool["flutes"]), ktc_N_per_mm2=float(sc.coefficients.ktc),
                         krc_N_per_mm2=float(sc.coefficients.krc),
                         radial_immersion=float(rough["roughing_radial_depth_mm"]) / float(tool["diameter_mm"]),
                         milling=sc.cut.milling, helix_deg=float(tool["helix_deg"]))
    print("   Table 5.1, 4000 rpm, depth grid 200 mm / 200:")
    for label, dyn in (("unsupported", bare), ("supported", held)):
        row = []
        for name, kw in (("20 steps", dict(steps=20, refine=False)), ("auto", {}), ("120 steps", dict(steps=120))):
            r = stability_lobes(t51, dyn, [4000.0], depth_max_mm=200.0, n_depths=200, **kw)
            row.append(f"{name}: {r.depth_limit_mm[0]:.4g} mm ({r.kind[0]})")
        print(f"     {label:11} " + "; ".join(row))
    print("2. --mode 875,0.02,2500 at 21600 rpm (grid 5.67 mm as the CLI's 3000:30000:150):")
    p = process_from_scenario(load_scenario("scenario_peripheral"))
    d = WallDynamics.from_modes([875.0], [0.02], [2500.0])
    for name, kw in (("30 steps, no refinement", dict(steps=30, refine=False)), ("auto, refined", {}),
                     ("40 steps, grid to 10 mm", dict(steps=40, refine=False, depth_max_mm=10.0))):
        kw.setdefault("depth_max_mm", 5.669496297757169)
        r = stability_lobes(p, d, [21450.0, 21600.0, 21750.0], **kw)
        print(f"   {name:26}: " + ", ".join(f"{v:.4g} mm ({k})" for v, k in zip(r.depth_limit_mm, r.kind)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
