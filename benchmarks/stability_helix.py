"""Helix corrections measured: straight-flute sdm against sdm with axial discs (run on demand).

    .venv/bin/python benchmarks/stability_helix.py [--steps 60] [--discs 100]

Cases (the report's FE plate of the thesis wall, 6 modes; Rayleigh damping as in the report, and for
the thesis cut also the 2 % modal damping that `thinwall lobes --part thesis` uses): the thesis cut (scenario_peripheral: 2 flutes, D20, helix 25 deg, b = 2 mm, down milling) at 7000 rpm at
Xw = -125 mm (mid-wall) and -10 mm (near the free corner), and Table 5.1's roughing (3 flutes, D16,
helix 30 deg, b = 2 mm, 4000 rpm) unsupported and with the anchored ball-caster contact (1e4 N/mm at
120 N, 0.3 N s/mm) at (-125, -6) mm. Prints each limit with straight flutes and with the helix, the
relative change, and the CPU time.

Measured on this machine (steps 60, discs 100, shared 2 cores):

    (filled in from a run; see the README section "Helix")
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=60)
    parser.add_argument("--discs", type=int, default=100)
    args = parser.parse_args(argv)
    import calibration_data
    from forcecoef.scenario import load_scenario
    from stability import CuttingProcess, process_from_scenario
    from stability.lobes import stability_lobes
    from stability.support import (ANCHORED_CONTACT_DAMPING_NS_PER_MM, ANCHORED_CONTACT_STIFFNESS_N_PER_MM,
                                   wall_dynamics_from_fe)
    from stiffness.maps import Wall
    from stiffness.modal import modal_analysis
    from stiffness.registry import build_map

    smap = build_map("plate", wall=Wall())
    basis = modal_analysis(smap, 6)
    sc = load_scenario("scenario_peripheral")
    thesis = process_from_scenario(sc)
    pocket, _ = calibration_data.load_parameters("pocket_conditions")
    tool, rough = pocket["tool"], pocket["aggressive"]
    table51 = CuttingProcess(flutes=int(tool["flutes"]), ktc_N_per_mm2=float(sc.coefficients.ktc),
                             krc_N_per_mm2=float(sc.coefficients.krc),
                             radial_immersion=float(rough["roughing_radial_depth_mm"]) / float(tool["diameter_mm"]),
                             milling=sc.cut.milling, helix_deg=float(tool["helix_deg"]),
                             diameter_mm=float(tool["diameter_mm"]))
    cases = []
    for damping, zeta in (("Rayleigh", None), ("modal 2 %", 0.02)):  # the report's and `lobes --part thesis`'s
        for x in (-125.0, -10.0):
            dyn, _ = wall_dynamics_from_fe(smap, x, -6.0, modes=basis, damping_ratio=zeta)
            cases.append((f"thesis cut 7000 rpm, x = {x:g} mm, {damping}", thesis, dyn, float(sc.cut.rpm), 30.0))
    for label, k, c in (("unsupported", 0.0, 0.0),
                        ("supported", ANCHORED_CONTACT_STIFFNESS_N_PER_MM, ANCHORED_CONTACT_DAMPING_NS_PER_MM)):
        dyn, _ = wall_dynamics_from_fe(smap, -125.0, -6.0, modes=basis, support_stiffness_N_per_mm=k,
                                       support_damping_Ns_per_mm=c)
        cases.append((f"Table 5.1 4000 rpm, {label}", table51, dyn, float(rough["rpm"]), 200.0))
    print(f"{'case':52s} {'straight mm':>12s} {'helix mm':>10s} {'change':>8s} {'cpu s':>6s}")
    for label, process, dyn, rpm, top in cases:
        start = time.process_time()
        kw = dict(method="sdm", depth_max_mm=top, n_depths=200, steps=args.steps)
        straight = stability_lobes(process, dyn, [rpm], **kw)
        helix = stability_lobes(process, dyn, [rpm], axial_discs=args.discs, **kw)
        a, b = float(straight.depth_limit_mm[0]), float(helix.depth_limit_mm[0])
        print(f"{label:52s} {a:12.3f} {b:10.3f} {100 * (b / a - 1):+7.1f}% {time.process_time() - start:6.1f}"
              f"  ({straight.kind[0]} -> {helix.kind[0]})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
