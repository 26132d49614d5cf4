"""``thinwall fit``: cutting-force coefficients from dynamometer recordings.

Reads a trial table (one row per recording: file, cut and tool; see
:mod:`forcecoef.trials`), averages every recording over whole spindle
revolutions of steady cutting, maps the dynamometer channels to the force on
the tool in the tool frame, and regresses the averages on feed per group
(thesis §3.2.2.2, Fig 3.3): Kc from the slopes, Ke from the intercepts, with
95 % intervals, R^2, residuals and a linearity check whose warnings appear in
the text, the JSON and the plot.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
from pathlib import Path

from thinwall.cli._common import add_common_options, emit, to_jsonable, wrap
from thinwall_base.errors import InvalidParameterError, OutputExistsError

__all__ = ["register", "run", "build_payload", "format_table", "format_kienzle_table",
           "coefficients_csv"]

_PLOT_FORMATS = (".png", ".pdf", ".svg")


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "fit", help="fit cutting-force coefficients to dynamometer recordings",
        description="Fit the cutting (Ktc, Krc, Kac [N/mm^2]) and edge (Kte, Kre, Kae [N/mm]) "
        "coefficients of the linear edge-force model to dynamometer recordings listed in a "
        "trial table (CSV: file, rpm, feed_mm_per_tooth, axial_depth_mm, radial_depth_mm, "
        "milling, flutes, diameter_mm, helix_deg; optional start_s, end_s, group, dyno_axes, "
        "corner_radius_mm, air_start_s, air_end_s, offset_x_N, offset_y_N, offset_z_N, channels). "
        "Recordings: CSV, Kistler DynoWare ASCII export, NI TDMS or MATLAB .mat, "
        "detected from their content. Each is averaged over whole revolutions of steady "
        "cutting (detected, or start_s/end_s) and the averages are regressed on feed per group "
        "(default: per rpm).")
    parser.add_argument("trials", nargs="?", metavar="TRIALS.csv", help="trial table")
    parser.add_argument("--example", action="store_true",
                        help="fit the shipped SYNTHETIC example recordings (Table 3.3 cut)")
    parser.add_argument("--rate", metavar="HZ",
                        help="sampling rate for recordings without a time column [Hz]")
    parser.add_argument("--dyno-axes", metavar="X,Y,Z", default=None,
                        help="signed dynamometer channel measuring the tool-frame X, Y, Z of the "
                        "force on the tool (default -x,-y,-z: dynamometer aligned with the tool "
                        "frame, measuring the force on the workpiece); a trial-table dyno_axes "
                        "value overrides it")
    parser.add_argument("--allow-reflected-axes", action="store_true",
                        help="accept a --dyno-axes/dyno_axes mapping that is a reflection "
                        "(determinant +1, e.g. +y,+x,-z) without a warning: only for channels "
                        "inverted on purpose")
    parser.add_argument("--model", choices=("linear", "kienzle"), default="linear",
                        help="coefficient model: linear (default) edge-force model F = Kc h + Ke, or "
                        "kienzle: K(h) = K1 h^-m per direction, no edge force (needs 3 feeds per "
                        "group), reported with both models' AIC on the same trials; the forces, "
                        "SLE and controller models use the linear model")
    parser.add_argument("--curved", action="store_true",
                        help="also compare, per group and axis, the linear model with Kienzle "
                        "coefficients K(h) = K1 h^-m (AIC) and a quadratic (F-test); reports only")
    parser.add_argument("--channels", metavar="CX,CY,CZ",
                        help="names of the force channels (dynamometer X, Y, Z) in the "
                        "recordings, e.g. AFx,AFy,AFz (default Fx, Fy, Fz in any usual spelling)")
    parser.add_argument("--plot", metavar="FILE.png",
                        help="plot mean force vs feed with the fitted lines (.png, .pdf, .svg)")
    parser.add_argument("--out", metavar="DIR",
                        help="write coefficients.csv, coefficients.json and fit.png into this "
                        "new folder")
    add_common_options(parser)
    parser.set_defaults(func=run)


def _trials_path(args) -> Path:
    if args.example and args.trials:
        raise InvalidParameterError("give TRIALS.csv or --example, not both")
    if args.example:
        import calibration_data

        return calibration_data.recordings_path() / "trials.csv"
    if not args.trials:
        raise InvalidParameterError("no trial table: give TRIALS.csv, or --example for the "
                                    "shipped example recordings")
    return Path(args.trials)


def _rate(text):
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        raise InvalidParameterError(f"--rate: expected a number [Hz], got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise InvalidParameterError(f"--rate: must be > 0 Hz, got {text!r}")
    return value


def _check_outputs(args):
    from thinwall_base.outputs import check_writable

    plot = None
    if args.plot:
        plot = Path(args.plot)
        if plot.suffix.lower() not in _PLOT_FORMATS:
            raise InvalidParameterError(f"--plot: {plot}: use a .png, .pdf or .svg file name")
        check_writable(plot, force=args.force)
    out = None
    if args.out:
        out = Path(args.out)
        if out.exists() and not args.force:
            raise OutputExistsError(f"{out}: exists; pass --force to replace it")
        parent = out.parent if str(out.parent) else Path(".")
        if not parent.is_dir():
            raise OutputExistsError(f"{out}: folder {parent} does not exist")
    if plot is not None and out is not None and plot.resolve().parent == out.resolve():
        raise InvalidParameterError("--plot: put the plot outside the --out folder (it holds "
                                    "fit.png already)")
    return plot, out


def _progress():
    """A tqdm bar over the recordings on a terminal; nothing (and no tqdm import) otherwise."""
    if not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return lambda trials: tqdm(trials, desc="thinwall fit: reading", unit="file", file=sys.stderr,
                               leave=False)


def run(args) -> int:
    from forcecoef.axes import parse_dyno_axes
    from forcecoef.campaign import fit_trial_table
    from forcecoef.io import parse_channels

    table = _trials_path(args)
    axes = parse_dyno_axes(args.dyno_axes) if args.dyno_axes is not None else None
    channels = parse_channels(args.channels)
    rate = _rate(args.rate)
    plot, out = _check_outputs(args)
    result = fit_trial_table(table, dyno_axes=axes, channels=channels, rate_Hz=rate,
                             allow_reflected_axes=args.allow_reflected_axes, model=args.model,
                             progress=_progress())
    payload = build_payload(result, inputs=_inputs(args, table, channels, rate))
    text = format_kienzle_table(result) if args.model == "kienzle" else format_table(result)
    if args.curved:
        payload["feed_models"] = result.feed_models()
        text += "\n" + _format_feed_models(payload["feed_models"])
    figure, png = {}, None
    if plot is not None or out is not None:
        # the report's own figure (reports is below thinwall on the ladder); matplotlib
        # is imported only when a figure is asked for
        from reports.coefficient_figure import render_coefficient_fit_figure

        if plot is not None:
            figure[plot] = render_coefficient_fit_figure(result, fmt=plot.suffix.lower().lstrip("."))
        if out is not None:
            png = render_coefficient_fit_figure(result, fmt="png")
    _write(args, plot, out, figure, png, payload, result)
    emit(args, payload, text)
    return 0


def _inputs(args, table, channels, rate) -> dict:
    return {"trials": str(args.trials) if args.trials else str(table), "example": bool(args.example),
            "dyno_axes": args.dyno_axes, "allow_reflected_axes": args.allow_reflected_axes,
            "channels": channels, "rate_Hz": rate, "curved": args.curved, "model": args.model}


def _write(args, plot, out, figure, png, payload, result):
    from thinwall_base.outputs import atomic_write_bytes, atomic_write_text, new_output_dir

    if out is not None:
        tmp, publish, discard = new_output_dir(out, force=args.force)
        try:
            atomic_write_text(tmp / "coefficients.json",
                              json.dumps(to_jsonable(payload), indent=2) + "\n")
            atomic_write_text(tmp / "coefficients.csv", coefficients_csv(result))
            atomic_write_bytes(tmp / "fit.png", png)
            publish()
        except BaseException:
            discard()
            raise
    for path, data in figure.items():
        atomic_write_bytes(path, data, force=args.force)


# ----------------------------------------------------------------------------- payload and text

def _relative(file, table: Path) -> str:
    try:
        return os.path.relpath(file, table.parent)
    except ValueError:   # another drive on Windows
        return str(file)


def build_payload(result, *, inputs: dict) -> dict:
    """The ``--json`` document: ``{"results", "trials", "warnings", "inputs"}``.

    ``results`` holds one record per group with the units in the keys
    (``Ktc_N_per_mm2``, ``Ktc_ci95_N_per_mm2`` = [low, high], ``r2_Fx``, ...);
    ``trials`` one record per recording (file relative to the trial table).
    """
    trials = result.trial_records()
    for record in trials:
        record["file"] = _relative(record["file"], result.table)
    return {"results": result.group_records(), "trials": trials,
            "warnings": list(result.warnings), "inputs": inputs}


def _cell(value, low, high) -> str:
    """``value +- half-width``, with two significant digits of the half-width (2-4 decimals)."""
    half = 0.5 * (high - low)
    if not math.isfinite(half):
        return f"{value:.2f}"
    decimals = 2 if half <= 0 else min(4, max(2, 1 - math.floor(math.log10(half))))
    return f"{value:.{decimals}f} +- {half:.{decimals}f}"


def format_table(result) -> str:
    """Human output: coefficients (rows) by group (columns) with 95 % half-widths, R^2, warnings."""
    from forcecoef.fit import AXES, COEFFICIENT_NAMES, COEFFICIENT_UNITS

    head = [_heading(result),
            "Mean force on the tool (tool frame) over whole revolutions, regressed on feed per "
            "group: Kc from the slopes, Ke from the intercepts; +- is the 95 % interval "
            "half-width.", ""]
    labels = [f"{name} [{COEFFICIENT_UNITS[name]}]" for name in COEFFICIENT_NAMES]
    labels += [f"R^2 {axis}" for axis in AXES] + _TRIAL_LABELS
    columns = []
    for group in result.fits:
        c, d = group
        values = c.as_dict()
        cells = [_cell(values[n], *d.ci95[n]) for n in COEFFICIENT_NAMES]
        cells += _r2_cells(d.r2) + _trial_cells(d)
        columns.append([_column_title(group)] + cells)
    return "\n".join(head + _grid(labels, columns) + _edge_note(result) + _warning_lines(result.warnings))


def _edge_note(result) -> list[str]:
    """The edge-length convention of Ke and the factor to another code's (issue 20 §3)."""
    from forcecoef.model import EDGE_CONVENTION_NOTE

    helices = sorted({t.tool.helix_deg for t in result.trials})
    factors = ", ".join(f"cos({h:g} deg) = {math.cos(math.radians(h)):.4f}" for h in helices)
    return ["", wrap(f"note: {EDGE_CONVENTION_NOTE}: {factors}", subsequent="  ")]


def format_kienzle_table(result) -> str:
    """Human output of ``--model kienzle``: K1 and m with 95 % half-widths, R^2, both AICs, warnings."""
    from forcecoef.fit import AXES
    from forcecoef.kienzle import KIENZLE_NAMES, KIENZLE_UNITS

    head = [_heading(result),
            "Kienzle coefficients K(h) = K1 h^-m per direction (t, r, a), no edge force, h = c "
            "sin(phi), fitted to the mean force on the tool over whole revolutions (variable "
            "projection); +- is the 95 % interval half-width. AIC of both models on the same "
            "trials: Gaussian, Fx, Fy, Fz residuals pooled, 6 coefficients each; smaller wins, "
            "|difference| < 2: either.", ""]
    labels = [f"{name} [{KIENZLE_UNITS[name]}]" for name in KIENZLE_NAMES]
    labels += [f"R^2 {axis}" for axis in AXES] + ["AIC linear", "AIC Kienzle", "data prefer"]
    labels += _TRIAL_LABELS
    columns = []
    for k in result.kienzle:
        values = k.coefficients.as_dict()
        cells = [_cell(values[n], *k.ci95[n]) for n in KIENZLE_NAMES]
        cells += _r2_cells(k.r2) + [f"{k.aic_linear:.2f}", f"{k.aic:.2f}", k.preferred]
        cells += _trial_cells(k.linear.diagnostics)
        columns.append([_column_title(k.linear)] + cells)
    return "\n".join(head + _grid(labels, columns) + _warning_lines(result.warnings))


_TRIAL_LABELS = ["trials", "feeds [mm/tooth]", "revolutions averaged"]


def _heading(result) -> str:
    return (f"thinwall fit: {len(result.trials)} trials in {len(result.fits)} group(s) from "
            f"{result.table}")


def _r2_cells(r2) -> list[str]:
    return [f"{v:.5f}" if math.isfinite(v) else "n/a" for v in r2]


def _trial_cells(d) -> list[str]:
    """Trials, feed range and revolutions averaged of a group's diagnostics."""
    methods = sorted({t.window.method for t in d.trials})
    return [str(len(d.files)), f"{d.feeds_mm_per_tooth.min():g}-{d.feeds_mm_per_tooth.max():g}",
            f"{min(d.revolutions)}-{max(d.revolutions)} ({'/'.join(methods)})"]


def _column_title(group) -> str:
    rpm = group.diagnostics.rpm
    title = f"{rpm:g} rpm" if rpm is not None else "mixed rpm"
    return title if group.group == f"{rpm:g}" else f"{group.group} ({title})"


def _grid(labels, columns) -> list[str]:
    """Rows of ``labels`` against one right-aligned column per group (title first)."""
    width0 = max(len(s) for s in labels + ["group"])
    widths = [max(len(s) for s in col) for col in columns]
    lines = ["  ".join(["group".ljust(width0)] + [col[0].rjust(w) for col, w in zip(columns, widths)])]
    for i, label in enumerate(labels, start=1):
        lines.append("  ".join([label.ljust(width0)] + [col[i].rjust(w) for col, w in zip(columns, widths)]))
    return lines


def _warning_lines(warnings) -> list[str]:
    return ["", "warnings:" if warnings else "warnings: none"] + [f"  - {w}" for w in warnings]


def _format_feed_models(records) -> str:
    lines = ["", "curved in feed? linear F = b0 + b1 c against Kienzle F = a c^(1-m) (AIC, smaller "
             "wins, |difference| < 2: either) and a quadratic term (F-test); the coefficients "
             "above stay linear:"]
    for r in records:
        lines.append(f"  group {r['group']} {r['axis']}: AIC linear {r['aic_linear']:.2f}, Kienzle "
                     f"{r['aic_kienzle']:.2f} (m = {r['kienzle_m']:.3f}) -> {r['preferred']}; "
                     f"quadratic p = {r['quadratic_p']:.2g}")
    return "\n".join(lines)


def coefficients_csv(result) -> str:
    """One row per group: coefficients, 95 % bounds, R^2, warnings (Kienzle: also both AICs)."""
    from forcecoef.fit import AXES, COEFFICIENT_KEY_UNITS, COEFFICIENT_NAMES

    if result.model == "kienzle":
        from forcecoef.kienzle import KIENZLE_KEY_UNITS, KIENZLE_NAMES

        keys = {name: KIENZLE_KEY_UNITS[name] for name in KIENZLE_NAMES}
        groups = [(k, k.ci95, k.r2, k.linear.diagnostics, k.warnings,
                   ["kienzle", repr(k.aic_linear), repr(k.aic), k.preferred]) for k in result.kienzle]
        extra = ["model", "aic_linear", "aic_kienzle", "preferred"]
    else:
        keys = {name: "_" + COEFFICIENT_KEY_UNITS[name] for name in COEFFICIENT_NAMES}
        groups = [(g, g.diagnostics.ci95, g.diagnostics.r2, g.diagnostics, g.warnings, [])
                  for g in result.fits]
        extra = []
    header = ["group", "rpm"]
    for name, unit in keys.items():
        header += [f"{name}{unit}", f"{name}_ci95_low{unit}", f"{name}_ci95_high{unit}"]
    header += [f"r2_{axis}" for axis in AXES] + extra + ["n_trials", "warnings"]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for group, ci95, r2, d, warnings, cells in groups:
        values = group.coefficients.as_dict()
        row = [group.group, "" if d.rpm is None else f"{d.rpm:g}"]
        for name in keys:
            row += [repr(float(values[name])), repr(ci95[name][0]), repr(ci95[name][1])]
        row += [repr(float(v)) for v in r2] + cells + [len(d.files), "; ".join(warnings)]
        writer.writerow(row)
    return buffer.getvalue()
