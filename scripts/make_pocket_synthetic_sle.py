"""Write SYNTHETIC measured floor and wall errors of the three D.1 parts for calibration_data/parts/pocket_profile.

The seed has no per-point form errors of the D.1 parts (D.1 gives maxima and percentages only), so
`thinwall pocket benchmark` has nothing real to run against. This script makes a stand-in, labelled
SYNTHETIC in its first line: the roughing-carried model of pocket_milling (pad held) on a 20 mm grid
with a softer pad than the part's chosen one (TRUE_PAD_N_PER_MM3), plus Gaussian probe noise
(NOISE_MM, seeded). It shows the method; it says nothing about which model is right for a real part.

Usage: python scripts/make_pocket_synthetic_sle.py [--force]
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

from pocket_milling.model import Pad, PocketPartModel
from pocket_milling.process import published_coefficients
from thinwall_base.outputs import atomic_write_text

TARGET = Path(__file__).resolve().parents[1] / "calibration_data" / "parts" / "pocket_profile" / "measured_sle.csv"
#: The stand-in truth: pad k_a [N/mm^3], probe noise [mm], grid [mm], seed.
TRUE_PAD_N_PER_MM3, NOISE_MM, ELEMENT_MM, SEED = 0.5, 0.005, 20.0, 17
#: Which carried case stands for each part.
CASES = {"AU": ("AU", "force-controlled"), "AS": ("AS", "held"), "CU": ("CU", "force-controlled")}


def measured_csv() -> str:
    from pocket_milling.cache import cached_pocket_study

    model = replace(PocketPartModel(), element_mm=ELEMENT_MM)
    pad = replace(Pad(), stiffness_N_per_mm3=TRUE_PAD_N_PER_MM3)
    coefficients, _ = published_coefficients()
    study = cached_pocket_study(model, pad, coefficients)
    rng = np.random.default_rng(SEED)
    lines = [f"# SYNTHETIC: pocket_milling roughing-carried model, pad k_a = {TRUE_PAD_N_PER_MM3:g} N/mm^3 (held), "
             f"{ELEMENT_MM:g} mm grid, noise {NOISE_MM * 1e3:g} um rms, seed {SEED} "
             "(scripts/make_pocket_synthetic_sle.py); not measured",
             "part,pocket,where,u_or_s_mm,v_or_h_mm,sle_mm"]
    for part, case in CASES.items():
        floors, walls = study["carried"][case]
        for f, c in zip(study["floors"], floors):
            for (u, v), e in zip(f.uv_mm, c.final_mm + rng.normal(0, NOISE_MM, c.final_mm.size)):
                lines.append(f"{part},{f.pocket},floor,{u:g},{v:g},{e:.4f}")
        for w, c in zip(study["walls"], walls):
            for (wall, s, h), e in zip(w.points, c.final_mm + rng.normal(0, NOISE_MM, c.final_mm.size)):
                lines.append(f"{part},{w.pocket},wall {wall},{s:g},{h:g},{e:.4f}")
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--force", action="store_true", help="overwrite the existing file")
    args = parser.parse_args(argv)
    if TARGET.exists() and not args.force:
        raise SystemExit(f"{TARGET} exists; --force to overwrite")
    atomic_write_text(TARGET, measured_csv(), force=args.force)
    print(f"wrote {TARGET}")


if __name__ == "__main__":
    main()
