"""Benchmark: the time-domain simulation of the thesis's cut against Table 6.3, next to the shortcut models.

Run on demand (not part of the tests; about a minute)::

    .venv/bin/python benchmarks/simulation_table63.py

The SLE benchmark's thesis case (``sle_models.thesis.thesis_case``): Table 3.4's cut, the probing line
Yw = -6 mm, at each of Table 6.3's 12 positions the FE plate's FRF with its static limit scaled to the
measured stiffness (D.2 Table 1), Rayleigh damping. The simulation takes the four lowest of those
modes (to 3.2 kHz; the rest, about 3 % of the static compliance, is dropped: the time step would
otherwise have to resolve 20 kHz) at each position as uniform modes, runs 80 tooth periods there
(280 steps per tooth, 20 per period of the 3.2 kHz mode) and reads the settled surface at Yw = -6 mm.

The support is a soft head (10 N/mm) pushing Table 6.3's force: a nearly constant force, which is
how the shortcut models take the support (through H(0)); the anchored 1e4 N/mm ball caster would
stiffen the wall, which none of them models (issue 18). Why this is a script and not a model of the
benchmark registry: the registry's models take an SLECase, whose FRFs hold no mode shapes at the
support point and whose measured-points stiffness has no modes at all; the simulation needs both,
and 60 runs of it take about a minute, too slow for the benchmark's every-model loop.
"""

from __future__ import annotations

import time

import numpy as np

from simulation import ModalWall, SupportHead, simulate_pass
from sle_models import predict_sle
from sle_models.thesis import thesis_case

KEEP_MODES = 4
STEPS = 280
TEETH = 80


def main():
    case = thesis_case()
    measured = case.measured_sle
    scenario = case.scenario
    t0 = time.perf_counter()
    print(f"{'Fs_N':>6} {'x_mm':>7} {'measured':>9} {'simulation':>10} {'frequency':>9} {'static':>8} {'chatter':>7}")
    rows = []
    for force in measured.forces_N:
        xm, sle = measured.column(force)
        freq = predict_sle("frequency", case, float(force)).sle_mm
        static = predict_sle("static", case, float(force)).sle_mm
        for x, value in zip(xm, sle):
            i = int(np.flatnonzero(case.x_mm == x)[0])
            frf = case.frf[i]
            wall = ModalWall.from_modes(frf.natural_frequency_Hz[:KEEP_MODES], frf.damping_ratio[:KEEP_MODES],
                                        1.0 / np.asarray(frf.modal_compliance_mm_per_N[:KEEP_MODES]))
            head = (SupportHead(stiffness_N_per_mm=10.0, preload_N=float(force)) if force > 0 else None)
            r = simulate_pass(scenario, wall, x_start_mm=float(x), x_stop_mm=float(x) - TEETH * 0.107, head=head,
                              steps_per_tooth=STEPS, reference_y_mm=case.y_mm)
            d = int(np.argmin(np.abs(r.surface_y_mm - case.y_mm)))
            m = int(r.events["count"][d])
            # settled: the deepest flute of the last revolution; chattering: the mean over the last 20 revolutions
            # of that (the surface then changes from tooth to tooth; a probe sees its average)
            last = r.events["sle_mm"][d, m - 40:m].reshape(-1, 2).min(axis=1)
            sim = float(last[-1] if not r.chatter.chatter else np.mean(last))
            rows.append((force, x, value, sim, freq[i], static[i], r.chatter.chatter))
            print(f"{force:6.0f} {x:7.1f} {value:9.4f} {sim:10.4f} {freq[i]:9.4f} {static[i]:8.4f} "
                  f"{'yes' if r.chatter.chatter else 'no':>7}")
    chatter = np.array([r[6] for r in rows])
    rows = np.array([r[:6] for r in rows], dtype=float)
    print(f"\n{len(rows)} points in {time.perf_counter() - t0:.0f} s; RMS error against Table 6.3 [mm]:")
    for name, col in (("simulation", 3), ("frequency", 4), ("static", 5)):
        err = rows[:, col] - rows[:, 2]
        per_force = ", ".join(f"{f:g} N {np.sqrt(np.mean(err[rows[:, 0] == f] ** 2)):.4f}"
                              for f in np.unique(rows[:, 0]))
        print(f"  {name:<10} all {np.sqrt(np.mean(err**2)):.4f}  ({per_force})")
    stable = ~chatter
    print(f"chatter at {chatter.sum()} of {chatter.size} (position, force) points: the thesis cut this wall at 10 mm "
          "and reported no chatter")
    if stable.any():
        err = rows[stable, 3] - rows[stable, 2]
        gap = np.abs(rows[stable, 3] - rows[stable, 4])
        print(f"stable points only: simulation RMS error {np.sqrt(np.mean(err**2)):.4f} mm; simulation vs frequency "
              f"model (same FRF, {KEEP_MODES} modes) max |difference| {gap.max() * 1e3:.1f} um")


if __name__ == "__main__":
    main()
