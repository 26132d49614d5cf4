"""Benchmark: throughput of the vectorised force model against a plain triple loop.

Run on demand (not part of the tests)::

    .venv/bin/python benchmarks/force_model.py

Reports tooth*disc*angle evaluations per second of ``forcecoef.cutting_forces``
and of a plain Python triple loop over angle x tooth x disc implementing the
same equations (thesis Eq 3.1-3.8, as App. B.1 does), and the time of a
250 mm peripheral pass of Table 3.4 at 1 deg resolution.
"""

from __future__ import annotations

import math
import time

import numpy as np

from forcecoef.model import Cut, CuttingCoefficients, Tool, cutting_forces, helix_sign, simulate_forces

TOOL = Tool(flutes=2, diameter_mm=20.0, helix_deg=25.0)
CUT = Cut(feed_mm_per_tooth=0.107, axial_depth_mm=10.0, radial_depth_mm=2.0, rpm=7000.0, milling="down")
COEFFS = CuttingCoefficients(ktc=1168.0, krc=632.0, kte=0.75, kre=0.27)
DISCS = 100


def triple_loop(phi_values, tool, cut, k, n_discs):
    """The same equations, one tooth, disc and angle at a time (reference speed)."""
    n, d = tool.flutes, tool.diameter_mm
    beta = math.radians(tool.helix_deg)
    s = helix_sign(tool.helix_deg)
    dz = cut.axial_depth_mm / n_discs
    arc = math.acos(1 - 2 * cut.radial_depth_mm / d)
    start, exit_ = (math.pi - arc, math.pi) if cut.milling == "down" else (0.0, arc)
    out = []
    for phi in phi_values:
        fx = fy = fz = 0.0
        for j in range(n):
            for m in range(n_discs):
                z = (m + 0.5) * dz
                p = (phi + j * 2 * math.pi / n - 2 * math.tan(beta) * z / d) % (2 * math.pi)
                if start < p <= exit_:
                    h = cut.feed_mm_per_tooth * math.sin(p)
                    if h > 0:
                        ft = (k.ktc * h + k.kte) * dz
                        fr = (k.krc * h + k.kre) * dz
                        fa = (s * k.kac * h + k.kae) * dz
                        fx += -ft * math.cos(p) - fr * math.sin(p)
                        fy += ft * math.sin(p) - fr * math.cos(p)
                        fz += -fa
        out.append((fx, fy, fz))
    return np.array(out)


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return min(times), result


def main() -> None:
    n_loop = 3600  # ten revolutions at 1 deg for the loop; it is slow
    phi = np.arange(n_loop) * (2 * math.pi / 360)
    t_loop, ref = best_of(lambda: triple_loop(phi, TOOL, CUT, COEFFS, DISCS), repeat=1)
    t_vec, fast = best_of(lambda: cutting_forces(
        phi, tool=TOOL, coefficients=COEFFS, feed_mm_per_tooth=CUT.feed_mm_per_tooth,
        axial_depth_mm=CUT.axial_depth_mm, radial_depth_mm=CUT.radial_depth_mm,
        milling=CUT.milling, n_discs=DISCS))
    assert np.allclose(np.column_stack(fast[:3]), ref, atol=1e-8), "loop and vectorised model disagree"
    evals = n_loop * TOOL.flutes * DISCS
    pass_revs = 250.0 / (CUT.feed_mm_per_tooth * TOOL.flutes)
    t_pass, hist = best_of(lambda: simulate_forces(TOOL, CUT, COEFFS, steps_per_rev=360,
                                                   revolutions=pass_revs, n_discs=DISCS))
    pass_evals = hist.time_s.size * TOOL.flutes * DISCS
    print("force model (Table 3.4, 2 flutes x 100 discs)")
    print(f"{'':28}{'evaluations/s':>16}{'time':>12}")
    print(f"{'plain triple loop':28}{evals / t_loop:16.3e}{t_loop:11.3f}s   ({n_loop} angles)")
    print(f"{'vectorised cutting_forces':28}{evals / t_vec:16.3e}{t_vec:11.4f}s   ({n_loop} angles)")
    print(f"speed-up: {t_loop / t_vec:.0f}x")
    print(f"250 mm peripheral pass at 1 deg: {hist.time_s.size} angles ({pass_revs:.0f} rev, "
          f"{hist.time_s[-1]:.2f} s of cutting), {pass_evals:.3e} evaluations in {t_pass:.3f} s "
          f"({pass_evals / t_pass:.3e}/s); the loop would take ~{pass_evals / (evals / t_loop):.0f} s")
    # issue 20 §4: the same pass at 0.1 deg, discs against the closed-form axial integral
    phi_fine = np.arange(int(round(pass_revs * 3600))) * (2 * math.pi / 3600)
    kw = dict(tool=TOOL, coefficients=COEFFS, feed_mm_per_tooth=CUT.feed_mm_per_tooth,
              axial_depth_mm=CUT.axial_depth_mm, radial_depth_mm=CUT.radial_depth_mm, milling=CUT.milling)
    t_discs, discs = best_of(lambda: cutting_forces(phi_fine, n_discs=DISCS, **kw), repeat=2)
    t_closed, closed = best_of(lambda: cutting_forces(phi_fine, axial="closed-form", **kw), repeat=2)
    gap = np.abs(np.array(discs[:3]) - np.array(closed[:3])).max() / np.abs(np.array(closed[:3])).max()
    loop_s = phi_fine.size * TOOL.flutes * DISCS / (evals / t_loop)
    print(f"250 mm pass at 0.1 deg ({phi_fine.size} angles): discs {t_discs:.2f} s ({loop_s / t_discs:.0f}x the "
          f"loop), closed-form axial integral {t_closed:.2f} s ({loop_s / t_closed:.0f}x the loop, "
          f"{t_discs / t_closed:.1f}x the discs); 100 discs differ from it by {100 * gap:.2f} % of the peak")


if __name__ == "__main__":
    main()
