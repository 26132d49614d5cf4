"""Generate the shipped example dynamometer recordings (SYNTHETIC).

Sixteen full-slot passes of the thesis's face-milling calibration (§3.2.2.2,
Table 3.3): 3-flute D12 end mill with 35 deg helix, 2 mm axial depth, feeds
0.05/0.1/0.15/0.2 mm/tooth at 1300/2300/3300/4300 rpm, simulated with the
toolkit's own force model (``forcecoef.model.cutting_forces``) from the Table
3.3 coefficients, plus what a real table dynamometer adds:

* air cutting before and after the pass, entry into and exit from the
  workpiece from the tool geometry (``forcecoef.synthetic``);
* radial runout of 3 um (see RUNOUT_MM below for why not more);
* white sensor noise, a zero offset and a linear drift on every channel;
* the dynamometer turned 90 deg about Z: its X axis along the tool-frame +Y,
  its Y along -X, measuring the force on the workpiece, so the force on the
  tool is ``(+dyno_y, -dyno_x, -dyno_z)``: ``dyno_axes = "+y,-x,-z"``;
* the Kistler DynoWare 2.5 ASCII layout (18 header lines, channel and unit
  rows), each file an exported window that starts at a non-zero time;
  the sampling rate is chosen per spindle speed (2-5 kHz, 70-104 samples per
  revolution) to keep the folder under 5 MB.

Everything is drawn from one seeded generator, so the output is the same
byte for byte on every run. Usage::

    python scripts/make_example_recordings.py [--out DIR] [--force]

The default folder is ``calibration_data/recordings`` next to this script;
an existing folder is only replaced with ``--force``.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from pathlib import Path

import numpy as np

from forcecoef.axes import parse_dyno_axes
from forcecoef.io import format_dynoware
from forcecoef.model import Cut, CuttingCoefficients, Tool
from forcecoef.synthetic import simulate_recording
from thinwall_base.outputs import new_output_dir

SEED = 20240611
FEEDS_MM_PER_TOOTH = (0.05, 0.10, 0.15, 0.20)
FLUTES, DIAMETER_MM, HELIX_DEG = 3, 12.0, 35.0
AXIAL_DEPTH_MM = 2.0
#: Radial runout. The model's runout is memoryless (chip = c sin(phi) + R_j -
#: R_ahead; a flute lifted out of the cut leaves nothing for the next), so in a
#: slot, where the chip thins to zero at both ends of the arc, runout makes the
#: averages slightly non-linear in feed: the Krc recovered at 1300 rpm is
#: biased by about +0.4 % at 3 um, +1 % at 5 um and +4 % at 10 um. 3 um (a good
#: shrink-fit holder) keeps that bias well inside the 1 % target; it still moves
#: the tiny Kae of 3300/4300 rpm (-0.11 N/mm) by about +0.01 N/mm (~9 %).
RUNOUT_MM = 0.003
RUNOUT_ANGLE_DEG = 40.0
NOISE_N = 0.3
OFFSET_RANGE_N = 3.0
DRIFT_RANGE_N_PER_S = 0.5
AIR_S = 0.2
STEADY_REVOLUTIONS = 20
SAMPLE_RATE_HZ = {1300: 2000.0, 2300: 4000.0, 3300: 5000.0, 4300: 5000.0}
TIME_DECIMALS = {2000.0: 4, 4000.0: 5, 5000.0: 4}
FORCE_DECIMALS = 2
DYNO_AXES = "+y,-x,-z"
TRIAL_COLUMNS = ("file", "rpm", "feed_mm_per_tooth", "axial_depth_mm", "radial_depth_mm",
                 "milling", "flutes", "diameter_mm", "helix_deg", "dyno_axes", "group")


def _coefficients():
    import calibration_data

    frame, meta = calibration_data.load_table("coefficients_face")
    table = {}
    for row in frame.itertuples(index=False):
        table[int(row.rpm)] = CuttingCoefficients(
            ktc=float(row.Ktc_N_per_mm2), krc=float(row.Krc_N_per_mm2),
            kac=float(row.Kac_N_per_mm2), kte=float(row.Kte_N_per_mm),
            kre=float(row.Kre_N_per_mm), kae=float(row.Kae_N_per_mm))
    return table, meta


def build() -> dict[str, bytes]:
    """All files of the example folder, name -> content (nothing is written)."""
    rng = np.random.default_rng(SEED)
    coefficients, meta = _coefficients()
    axes = parse_dyno_axes(DYNO_AXES)
    tool = Tool(flutes=FLUTES, diameter_mm=DIAMETER_MM, helix_deg=HELIX_DEG,
                runout_mm=RUNOUT_MM, runout_angle_deg=RUNOUT_ANGLE_DEG)
    files: dict[str, bytes] = {}
    trials = []
    records = []
    for rpm in sorted(coefficients):
        rate = SAMPLE_RATE_HZ[rpm]
        for feed in FEEDS_MM_PER_TOOTH:
            name = f"slot_n{rpm}_fz{feed:.2f}.csv"
            cut = Cut(feed_mm_per_tooth=feed, axial_depth_mm=AXIAL_DEPTH_MM,
                      radial_depth_mm=DIAMETER_MM, rpm=rpm, milling="down")
            offset = rng.uniform(-OFFSET_RANGE_N, OFFSET_RANGE_N, 3)
            drift = rng.uniform(-DRIFT_RANGE_N_PER_S, DRIFT_RANGE_N_PER_S, 3)
            start = float(np.round(rng.uniform(0.5, 3.0) * rate) / rate)
            angle = float(rng.uniform(0.0, 360.0))
            recording = simulate_recording(
                tool, cut, coefficients[rpm], sample_rate_Hz=rate,
                steady_revolutions=STEADY_REVOLUTIONS, air_s=AIR_S, dyno_axes=axes,
                noise_N=NOISE_N, offset_N=offset, drift_N_per_s=drift, start_s=start,
                start_angle_deg=angle, decimals=FORCE_DECIMALS, rng=rng, source=name)
            header = {"Path": "C:\\thinwall\\SYNTHETIC\\", "Filename": name[:-4] + ".dwd",
                      "Config ID": "SYNTHETIC example, scripts/make_example_recordings.py",
                      "Delay time [s]": "0"}
            files[name] = format_dynoware(recording, header=header,
                                          time_decimals=TIME_DECIMALS[rate],
                                          force_decimals=FORCE_DECIMALS).encode("ascii")
            trials.append((name, rpm, f"{feed:.2f}", AXIAL_DEPTH_MM, DIAMETER_MM, "down", FLUTES,
                           DIAMETER_MM, HELIX_DEG, DYNO_AXES, str(rpm)))
            records.append({"file": name, "rpm": rpm, "feed_mm_per_tooth": feed,
                            "sample_rate_Hz": rate, "start_s": start,
                            "spindle_angle_at_start_deg": angle,
                            "offset_N": offset.round(6).tolist(),
                            "drift_N_per_s": drift.round(6).tolist(),
                            "n_samples": recording.n_samples})
    table = io.StringIO()
    writer = csv.writer(table, lineterminator="\n")
    writer.writerow(TRIAL_COLUMNS)
    writer.writerows(trials)
    files["trials.csv"] = table.getvalue().encode("ascii")
    readme = {
        "synthetic": True,
        "description": "SYNTHETIC dynamometer recordings, not measurements: full-slot passes of "
                       "the face-milling coefficient trials of thesis section 3.2.2.2, simulated "
                       "with thinwall's force model from the Table 3.3 coefficients.",
        "generator": "scripts/make_example_recordings.py",
        "seed": SEED,
        "model": "forcecoef.model.cutting_forces (linear edge-force model, thesis Eq 3.1-3.8), "
                 "entry/exit from the tool geometry (forcecoef.synthetic.simulate_recording)",
        "true_coefficients_source": meta.get("source"),
        "true_coefficients": {str(rpm): c.as_dict() for rpm, c in coefficients.items()},
        "units": {"Ktc/Krc/Kac": "N/mm^2", "Kte/Kre/Kae": "N/mm", "time": "s", "force": "N"},
        "tool": {"flutes": FLUTES, "diameter_mm": DIAMETER_MM, "helix_deg": HELIX_DEG,
                 "runout_mm": RUNOUT_MM, "runout_angle_deg": RUNOUT_ANGLE_DEG},
        "cut": {"axial_depth_mm": AXIAL_DEPTH_MM, "radial_depth_mm": DIAMETER_MM,
                "milling": "full slot", "feeds_mm_per_tooth": list(FEEDS_MM_PER_TOOTH)},
        "effects": {
            "sensor_noise_N": NOISE_N,
            "zero_offset_N": f"uniform in +-{OFFSET_RANGE_N} per channel and file",
            "drift_N_per_s": f"linear, uniform in +-{DRIFT_RANGE_N_PER_S} per channel and file",
            "air_cutting_s": AIR_S,
            "steady_revolutions": STEADY_REVOLUTIONS,
            "entry_exit": "tool geometry: a flute cuts where 0 < x_c + R sin(phi) < L",
            "dyno_axes": DYNO_AXES,
            "dyno_axes_meaning": "dynamometer turned 90 deg about Z: its X along tool +Y, its Y "
                                 "along tool -X, force on the workpiece; force on the tool = "
                                 "(+dyno_y, -dyno_x, -dyno_z)",
            "rounding": f"{FORCE_DECIMALS} decimals",
        },
        "format": "Kistler DynoWare 2.5 ASCII layout (comma delimiter, decimal point), "
                  "each file an exported window starting at start_s",
        "recordings": records,
    }
    files["README.json"] = (json.dumps(readme, indent=2) + "\n").encode("ascii")
    return files


def write(out: Path, *, force: bool = False) -> Path:
    """Build everything, then publish it as the folder ``out`` atomically."""
    files = build()
    tmp, publish, discard = new_output_dir(out, force=force)
    try:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        return publish()
    except BaseException:
        discard()
        raise


def main(argv=None) -> int:
    default = Path(__file__).resolve().parent.parent / "calibration_data" / "recordings"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=default, help=f"folder (default {default})")
    parser.add_argument("--force", action="store_true", help="replace an existing folder")
    args = parser.parse_args(argv)
    out = write(args.out, force=args.force)
    total = sum(p.stat().st_size for p in out.iterdir())
    print(f"wrote {len(list(out.iterdir()))} files, {total / 1e6:.2f} MB, to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
