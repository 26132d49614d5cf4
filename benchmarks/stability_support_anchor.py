"""The support head against the thesis tap tests, and what the unseparable k and c do (on demand).

    .venv/bin/python benchmarks/stability_support_anchor.py [--quick]

1. Tap-test anchor (App. C.5; D.2 Fig 6): at point 1 (Xw = -10, Yw = -6 mm) of the plate FE wall,
   the (k, c) pairs of a rubber roller (linear law: k independent of the push) that lower the peak
   |H| by 95 % (stability.support.anchor_family), with the thesis's Rayleigh damping and, for
   comparison, with 2 % modal damping (what `--part thesis` used before issue 18), where the shipped
   pair gives a different drop.
2. The lobe band: for each pair of the family, the converged sdm lobes at the report's point
   (Xw = -125, Yw = -6 mm) for the Table 3.4 cut, 5000-20000 rpm: lowest supported limit.
3. Supported SLE before and after (issue 18 §1): at 7000 rpm (the thesis cut) and 13 150 rpm (a
   tooth-passing resonance), Table 3.4 cut at 10 mm, 120 N: the support as its static force only
   (before) against the head through the coupled FRF (after), for each pair of the family.
4. Table 5.1 (aggressive roughing, 4000 rpm, a = 29.5 mm) with converged limits, for each pair.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main() -> int:
    import numpy as np

    import calibration_data
    from forcecoef.scenario import load_scenario
    from reports.sections.stability import N_MODES, POINT_MM, RPM, SUPPORT_FORCE_N
    from sle_models.frequency import sle_at_speeds
    from stability import CuttingProcess, process_from_scenario
    from stability.lobes import stability_lobes
    from stability.support import (ANCHOR_POINT_MM, anchor_family, peak_receptance, wall_dynamics_from_fe)
    from stiffness.contact import SupportCoupling, support_head
    from stiffness.maps import Wall
    from stiffness.modal import modal_analysis, point_frf
    from stiffness.registry import build_map

    quick = "--quick" in sys.argv
    smap = build_map("plate", wall=Wall())
    basis20 = modal_analysis(smap, 20)
    head = support_head("rubber_roller")
    print("1. App. C.5 anchor at point 1: (k, c) of the rubber roller giving a 95 % lower peak |H|")
    p1, _ = wall_dynamics_from_fe(smap, *ANCHOR_POINT_MM, modes=basis20)
    family = anchor_family(p1)
    for row in family:
        print(f"   c = {row['damping_Ns_per_mm']:4.1f} N s/mm  ->  k = {row['stiffness_N_per_mm']:8.0f} N/mm "
              f"(supported peak at {row['peak_Hz']:.0f} Hz)")
    p1_modal, _ = wall_dynamics_from_fe(smap, *ANCHOR_POINT_MM, modes=basis20, damping_ratio=0.02)
    k0, c0 = head.stiffness_at_reference_N_per_mm, head.damping_Ns_per_mm
    for label, dyn in (("Rayleigh (thesis)", p1), ("2 % modal", p1_modal)):
        bare, _ = peak_receptance(dyn, 6000.0)
        red = 1 - peak_receptance(dyn.with_support(k0, c0), 6000.0)[0] / bare
        print(f"   shipped pair k = {k0:g} N/mm, c = {c0:g} N s/mm with {label} damping: {100 * red:.1f} % drop")

    x, y = POINT_MM
    basis = modal_analysis(smap, N_MODES)
    bare, _ = wall_dynamics_from_fe(smap, x, y, modes=basis)
    frf = point_frf(smap, x, y, modes=basis)
    scenario = load_scenario("scenario_peripheral")
    process = process_from_scenario(scenario)
    rpm = RPM[::3] if quick else RPM
    pocket, _ = calibration_data.load_parameters("pocket_conditions")
    tool, rough = pocket["tool"], pocket["aggressive"]
    t51 = CuttingProcess(flutes=int(tool["flutes"]), ktc_N_per_mm2=float(scenario.coefficients.ktc),
                         krc_N_per_mm2=float(scenario.coefficients.krc),
                         radial_immersion=float(rough["roughing_radial_depth_mm"]) / float(tool["diameter_mm"]),
                         milling=scenario.cut.milling, helix_deg=float(tool["helix_deg"]))
    kw = dict(depth_mm=10.0, x_mm=x, y_mm=y)
    speeds = np.array([7000.0, 13150.0])
    static = sle_at_speeds(scenario, frf, speeds, support_force_N=SUPPORT_FORCE_N, **kw)
    unsup = sle_at_speeds(scenario, frf, speeds, **kw)
    print(f"\n2-4. at ({x:g}, {y:g}) mm, Table 3.4 cut; lobes {rpm[0]:g}-{rpm[-1]:g} rpm ({rpm.size} speeds), converged")
    print(f"   unsupported SLE at 7000 / 13150 rpm: {1e3 * unsup[0]:8.1f} / {1e3 * unsup[1]:8.1f} um; supported, "
          f"static force only (before): {1e3 * static[0]:8.1f} / {1e3 * static[1]:8.1f} um")
    low_bare = stability_lobes(process, bare, rpm)
    t51_bare = stability_lobes(t51, bare, [4000.0], depth_max_mm=200.0, n_depths=200)
    print(f"   unsupported: lowest limit {np.nanmin(low_bare.depth_limit_mm):.3f} mm; Table 5.1 limit "
          f"{t51_bare.depth_limit_mm[0]:.2f} mm")
    print(f"   {'c [N s/mm]':>10} {'k [N/mm]':>9} {'lowest limit [mm]':>18} {'Table 5.1 [mm]':>15} "
          f"{'SLE 7000 / 13150 rpm, coupled [um]':>36}")
    for row in family:
        k, c = row["stiffness_N_per_mm"], row["damping_Ns_per_mm"]
        if not np.isfinite(k):
            continue
        held, _ = wall_dynamics_from_fe(smap, x, y, modes=basis, support_stiffness_N_per_mm=k,
                                        support_damping_Ns_per_mm=c)
        lb = stability_lobes(process, held, rpm)
        finite = lb.depth_limit_mm[np.isfinite(lb.depth_limit_mm)]
        t = stability_lobes(t51, held, [4000.0], depth_max_mm=200.0, n_depths=200)
        sle = sle_at_speeds(scenario, frf, speeds, support_force_N=SUPPORT_FORCE_N, support=SupportCoupling(k, c),
                            **kw)
        print(f"   {c:10.1f} {k:9.0f} {finite.min() if finite.size else float('inf'):18.1f} "
              f"{t.depth_limit_mm[0]:15.2f} {1e3 * sle[0]:17.1f} / {1e3 * sle[1]:8.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
