"""``thinwall frf``: receptance FRF of the wall at a point: FE modal model, or the part's tap tests fitted."""

from __future__ import annotations

import argparse
import math

import sys

from thinwall.cli._common import (add_common_options, emit, nonnegative_float, parse_float_list, positive_float,
                                  positive_int, wrap)
from thinwall.parts import add_part_option
from thinwall_base.errors import InputFileError, InvalidParameterError

MODELS = ("beam", "calibrated", "plate", "solid")
#: Modes are added until the highest exceeds this multiple of --fmax (the rest is static correction).
MODE_MARGIN = 2.0
MAX_MODES = 400
#: Modal compliances below this fraction of the largest are round-off (a node at the point). [-]
ROUND_OFF = 1e-15
#: Most frequencies one call evaluates (the JSON lists every one). [-]
MAX_FREQUENCIES = 200_000


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "frf", help="direct receptance FRF of the wall at a point (modal beam or plate model)",
        description="Direct receptance H(f) [mm/N] at a point of the wall, force and displacement normal to it, "
        "from a sparse modal analysis of the beam or plate FE model, with Rayleigh (C = alpha M + beta K, "
        "thesis alpha = 1 1/s, beta = 2e-5 s) or modal damping, plus the static correction of the modes "
        "left out, so H(0) equals the static compliance. CSV columns: freq_Hz,re_mm_per_N,im_mm_per_N. "
        "With --measured: the part's tap-test FRFs (measurements.frf) fitted with modal parameters at every "
        "tapped point (or its inline measurements.modes), each FRF keeping its own H(0); with --point, the "
        "modal model interpolated to that point.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--model", choices=MODELS,
                        help="FE model (required without --measured); with --measured the map whose 1/k "
                             "H(0) is compared with (default: calibrated if the part has probe points, else plate)")
    add_part_option(parser)
    parser.add_argument("--point", metavar="X,Y",
                        help="the point, workpiece frame [mm], e.g. --point -125,-6 (with --measured: "
                             "interpolate the tapped points' modes to it)")
    parser.add_argument("--fmax", type=positive_float("--fmax"), help="highest frequency (required without "
                        "--measured) [Hz]")
    parser.add_argument("--fmin", type=float, default=0.0, help="lowest frequency [Hz]")
    parser.add_argument("--n-freq", type=positive_int("--n-freq"), default=2001,
                        help=f"frequencies, evenly spaced (at most {MAX_FREQUENCIES})")
    parser.add_argument("--modes", type=positive_int("--modes"),
                        help=f"modes kept (default: all below {MODE_MARGIN:g} x fmax)")
    parser.add_argument("--damping", choices=("rayleigh", "modal"),
                        help="FE damping model (default: the part's material.fe_damping; thesis: rayleigh)")
    parser.add_argument("--zeta", type=float,
                        help="modal damping ratio for --damping modal (default: the part's material.damping_ratio) [-]")
    parser.add_argument("--alpha", type=float, default=1.0, help="Rayleigh mass coefficient [1/s]")
    parser.add_argument("--beta", type=float, default=2e-5, help="Rayleigh stiffness coefficient [s]")
    parser.add_argument("--elements", type=positive_int("--elements"), help="beam elements (default 21)")
    parser.add_argument("--mesh-size", type=positive_float("--mesh-size"), help="plate element size [mm]")
    parser.add_argument("--base-stiffness", type=positive_float("--base-stiffness"),
                        help="beam base spring (default 2e6) [N/mm]")
    parser.add_argument("--rigid-base", action="store_true", help="clamp the beam base rigidly")
    parser.add_argument("--geometry", metavar="FILE.stl", help="watertight part mesh: its thickness field")
    parser.add_argument("--thickness-grid", type=positive_float("--thickness-grid"), default=2.0,
                        help="ray-casting grid for --geometry [mm]")
    parser.add_argument("--csv", metavar="FILE", help="write freq_Hz,re_mm_per_N,im_mm_per_N")
    measured = parser.add_argument_group("measured FRFs (--measured)")
    measured.add_argument("--measured", action="store_true",
                          help="fit the part's tap tests (measurements.frf) or use its measurements.modes")
    measured.add_argument("--fmin-Hz", dest="fmin_Hz", type=nonnegative_float("--fmin-Hz"),
                          help="trim the measured FRFs below this frequency [Hz]")
    measured.add_argument("--fmax-Hz", dest="fmax_Hz", type=positive_float("--fmax-Hz"),
                          help="fit only up to this frequency [Hz] (the band's upper limit)")
    measured.add_argument("--extrapolate", action="store_true",
                          help="--point outside the tapped points: use the nearest tapped point's modes "
                               "(with a warning giving the distance) instead of refusing")
    measured.add_argument("--coherence-min", type=float, default=0.8,
                          help="trim points of lower coherence (0 keeps all) [-]")
    measured.add_argument("--n-modes", type=positive_int("--n-modes"),
                          help="modes fitted per FRF (default: chosen by the fit error)")
    measured.add_argument("--static-from", choices=("frfs", "map"), default="frfs",
                          help="H(0) of the interpolated model at --point: from the FRFs or the stiffness map")
    measured.add_argument("--png", metavar="FILE", help="measured vs fitted FRFs, magnitude and phase")
    add_common_options(parser)
    parser.set_defaults(func=run)


def _modes_for(smap, fmax, n_modes):
    from stiffness.modal import modal_analysis

    if n_modes is not None:
        return modal_analysis(smap, n_modes)
    n = 10
    while True:
        basis = modal_analysis(smap, n)
        if basis.natural_frequency_Hz[-1] > MODE_MARGIN * fmax or basis.natural_frequency_Hz.size < n or n >= MAX_MODES:
            return basis
        n = min(2 * n, MAX_MODES)


def run(args) -> int:
    import numpy as np

    from stiffness.modal import point_frf
    from thinwall.cli.stiffness import build_map_from_args, part_inputs
    from thinwall.parts import resolve_part
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.measured:
        return run_measured(args)
    for option, value in (("--model", args.model), ("--point", args.point), ("--fmax", args.fmax)):
        if value is None:
            raise InvalidParameterError(f"{option} is required (without --measured)")
    for option in ("png", "fmin_Hz", "n_modes"):
        if getattr(args, option) is not None:
            raise InvalidParameterError(f"--{option.replace('_', '-')} only applies with --measured")
    if args.csv:
        check_writable(args.csv, force=args.force)
    part = resolve_part(args.part)
    x, y = parse_float_list(args.point, option="--point", count=2)
    if not (math.isfinite(args.fmin) and 0 <= args.fmin < args.fmax):
        raise InvalidParameterError(f"--fmin must lie in [0, --fmax), got {args.fmin!r}")
    for option, value in (("--zeta", args.zeta), ("--alpha", args.alpha), ("--beta", args.beta)):
        if value is not None and not (math.isfinite(value) and value >= 0):
            raise InvalidParameterError(f"{option} must be >= 0, got {value!r}")
    if args.n_freq > MAX_FREQUENCIES:
        raise InvalidParameterError(f"--n-freq must be at most {MAX_FREQUENCIES}, got {args.n_freq}")
    wall = part.wall()
    wall.check_points(x, y)
    smap = build_map_from_args(args, wall, part)
    if math.isinf(float(smap.stiffness_N_per_mm(x, y))):
        raise InvalidParameterError(f"--point {x:g},{y:g} lies on the rigidly clamped edge: the wall does not move "
                                    f"there (receptance 0)")
    basis = _modes_for(smap, args.fmax, args.modes)
    frf = point_frf(smap, x, y, damping=args.damping, damping_ratio=args.zeta, rayleigh_mass_per_s=args.alpha,
                    rayleigh_stiffness_s=args.beta, modes=basis)
    f = np.linspace(args.fmin, args.fmax, args.n_freq)
    h = frf.receptance_mm_per_N(f)
    if args.csv:
        rows = ["freq_Hz,re_mm_per_N,im_mm_per_N"] + [f"{a:.8g},{b.real:.10g},{b.imag:.10g}" for a, b in zip(f, h)]
        atomic_write_text(args.csv, "\n".join(rows) + "\n", force=args.force)
    results = [{"freq_Hz": float(a), "re_mm_per_N": float(b.real), "im_mm_per_N": float(b.imag)}
               for a, b in zip(f, h)]
    modes = _modes_records(frf, x, y, f"{smap.name} FE model")
    warnings = list(part.warnings) + smap.warnings_for(x, y)
    extra = {"model": smap.name, "point": {"x_mm": x, "y_mm": y}, "modes": modes,
             "damping": args.damping or wall.fe_damping,
             "residual_mm_per_N": frf.residual_mm_per_N,
             "static_compliance_mm_per_N": frf.static_compliance_mm_per_N}
    peak = int(np.argmax(np.abs(h)))
    lines = [f"model {smap.name} at (x={x:g}, y={y:g}) mm: {frf.natural_frequency_Hz.size} modes, "
             f"static compliance {frf.static_compliance_mm_per_N:.6g} mm/N "
             f"(stiffness {1 / frf.static_compliance_mm_per_N:.6g} N/mm), residual {frf.residual_mm_per_N:.3g} mm/N",
             f"{'mode':>4} {'f_Hz':>12} {'zeta':>8} {'A_mm_per_N':>12}"]
    # a mode with a node at the point has a modal compliance of round-off size (1e-27 of the largest):
    # print it as 0, not as digits that change with the BLAS (--json keeps the computed value)
    amplitude = np.asarray(frf.modal_compliance_mm_per_N)
    floor = ROUND_OFF * float(np.max(np.abs(amplitude))) if amplitude.size else 0.0
    lines += [f"{i + 1:4d} {fr:12.2f} {z:8.4f} {a if abs(a) > floor else 0.0:12.4g}" for i, (fr, z, a) in
              enumerate(zip(frf.natural_frequency_Hz, frf.damping_ratio, amplitude)) if i < 12]
    lines.append(f"largest |H| in [{args.fmin:g}, {args.fmax:g}] Hz: {abs(h[peak]):.4g} mm/N at {f[peak]:.1f} Hz")
    if args.csv:
        lines.append(f"wrote {args.csv}")
    _print_warnings(args, warnings)
    emit(args, results, "\n".join(lines), warnings=warnings, inputs=part_inputs(part), **extra)
    return 0


def _print_warnings(args, warnings) -> None:
    if not args.json:
        for w in warnings:
            print(f"warning: {w}", file=sys.stderr)



# --------------------------------------------------------------------------- --measured

#: Keys of every record of the top-level ``modes`` of ``frf --json``, FE or measured (issue 20 §3: one
#: shape): the point and where the modes come from, then one mode.
MODE_KEYS = ("x_mm", "y_mm", "source", "mode", "natural_frequency_Hz", "damping_ratio", "modal_compliance_mm_per_N",
             "modal_stiffness_N_per_mm")


def _modes_records(modes, x_mm: float | None = None, y_mm: float | None = None,
                   source: str | None = None) -> list[dict]:
    return [{"x_mm": x_mm, "y_mm": y_mm, "source": source, "mode": i + 1, "natural_frequency_Hz": float(f),
             "damping_ratio": float(z), "modal_compliance_mm_per_N": float(a),
             "modal_stiffness_N_per_mm": (1.0 / float(a) if a else None)}
            for i, (f, z, a) in enumerate(zip(modes.natural_frequency_Hz, modes.damping_ratio,
                                               modes.modal_compliance_mm_per_N))]


def _modes_table(modes, indent: str = "  ") -> list[str]:
    lines = [f"{indent}{'mode':>4} {'f_Hz':>10} {'zeta':>8} {'A_mm_per_N':>12} {'k_N_per_mm':>12}"]
    lines += [f"{indent}{r['mode']:4d} {r['natural_frequency_Hz']:10.2f} {r['damping_ratio']:8.4f} "
              f"{r['modal_compliance_mm_per_N']:12.4g} {r['modal_stiffness_N_per_mm'] or math.inf:12.5g}"
              for r in _modes_records(modes)]
    return lines


def _comparison_map(args, part):
    """The static map H(0) is compared with (and the interpolated H(0) scaled to, --static-from map)."""
    from thinwall.cli.stiffness import build_map_from_args

    model = args.model or ("calibrated" if "stiffness" in part.measurements.tables else "plate")
    return build_map_from_args(argparse.Namespace(**{**vars(args), "model": model}), part.wall(), part)


def run_measured(args) -> int:
    """``thinwall frf --measured``: the part's tap tests fitted, compared with the map, interpolated."""
    import numpy as np

    from stiffness import ModalFRF, fit_modal, interpolate_modal
    from stiffness.modal_interp import static_limit_warning
    from thinwall.cli.stiffness import part_inputs
    from thinwall.parts import resolve_part
    from thinwall_base.outputs import atomic_write_bytes, check_writable

    if args.csv:
        raise InvalidParameterError("--csv writes an FE FRF; with --measured use --json (fitted modes) or --png")
    if args.fmax is not None or args.modes is not None:
        raise InvalidParameterError("--fmax and --modes apply to FE FRFs; with --measured use --fmin-Hz, "
                                    "--fmax-Hz, --coherence-min and --n-modes")
    if args.fmax_Hz is not None and args.fmin_Hz is not None and args.fmax_Hz <= args.fmin_Hz:
        raise InvalidParameterError(f"--fmax-Hz {args.fmax_Hz:g} must exceed --fmin-Hz {args.fmin_Hz:g}")
    if not 0.0 <= args.coherence_min < 1.0:
        raise InvalidParameterError(f"--coherence-min must lie in [0, 1), got {args.coherence_min!r}")
    if args.png:
        if not args.png.lower().endswith(".png"):
            raise InvalidParameterError(f"--png: {args.png}: file name must end in .png")
        check_writable(args.png, force=args.force)
    part = resolve_part(args.part)
    if part.measurements.frf is None and not part.measurements.modes:
        raise InputFileError(f"{part.label}: measurements.frf: not given in this part file (give an FRF index "
                             "CSV x_mm,y_mm,file or inline measurements.modes)")
    query = None
    if args.point is not None:
        query = parse_float_list(args.point, option="--point", count=2)
        part.wall().check_points(*query)
    items = part.frf_measurements(fmin_Hz=args.fmin_Hz, coherence_min=args.coherence_min or None)
    smap = _comparison_map(args, part)
    warnings = list(part.warnings)
    records, lines, figure_data, all_modes, mode_records = [], [], [], [], []
    px = np.array([it.x_mm for it in items])
    py = np.array([it.y_mm for it in items])
    k_map = smap.stiffness_N_per_mm(px, py)
    warnings += smap.warnings_for(px, py)
    lines.append(f"{part.label}: {len(items)} tapped point(s)")
    lines.append(f"H(0) is each FRF's own static limit, compared with 1/k of the {smap.name} map")
    for item, k in zip(items, k_map):
        name = item.source if item.source.startswith("measurements.modes") else _short(item.source, part)
        if isinstance(item.frf, ModalFRF):          # an inline single mode: nothing to fit
            modes, fit, notes = item.frf, None, ()
        else:
            fit = fit_modal(item.frf, n_modes=args.n_modes, fmax_Hz=args.fmax_Hz)
            modes, notes = fit.modes, item.frf.notes
            warnings += [w if w.startswith(item.frf.source) else f"{name}: {w}" for w in fit.warnings]
            f = np.asarray(item.frf.freq_Hz)
            f_fit = np.linspace(max(f[0], 1e-3 * f[-1]), f[-1], 2000)
            figure_data.append((f"({item.x_mm:g}, {item.y_mm:g})", f, np.asarray(item.frf.receptance_mm_per_N),
                                f_fit, fit.receptance_mm_per_N(f_fit)))
        all_modes.append(modes)
        h0 = float(modes.static_compliance_mm_per_N)
        ratio = h0 * float(k)
        slip = static_limit_warning(modes, float(k), name)
        if slip:
            warnings.append(slip)
        mode_records += _modes_records(modes, item.x_mm, item.y_mm, name)   # top-level, as for an FE FRF
        record = {"x_mm": item.x_mm, "y_mm": item.y_mm, "source": name, "n_modes": int(modes.natural_frequency_Hz.size),
                  "upper_residual_mm_per_N": float(modes.residual_mm_per_N),
                  "static_compliance_mm_per_N": h0, "map_compliance_mm_per_N": 1.0 / float(k),
                  "static_ratio": ratio, "notes": list(notes),
                  "fit_error": None if fit is None else fit.error,
                  "band_Hz": None if fit is None else list(fit.band_Hz),
                  "fit_warnings": [] if fit is None else list(fit.warnings)}
        records.append(record)
        lines.append("")
        head = f"({item.x_mm:g}, {item.y_mm:g}) mm, {name}"
        if fit is None:
            lines.append(f"{head}: single mode given in the part file")
        else:
            lines.append(f"{head}: {fit.n_modes} mode(s) fitted over {fit.band_Hz[0]:.4g}-{fit.band_Hz[1]:.4g} Hz "
                         f"({fit.n_points} points), fit error {100 * fit.error:.2f} %")
        lines += [wrap(f"note: {n}", indent="  ", subsequent="    ") for n in notes]
        lines += _modes_table(modes)
        lines.append(f"  H(0) {h0:.4g} mm/N (upper residual {modes.residual_mm_per_N:.3g} mm/N)")
        lines.append(f"  {smap.name} map: k {k:.5g} N/mm, 1/k {1 / k:.4g} mm/N; H(0)*k = {ratio:.3g}")
    extra = {"model": "measured", "map_model": smap.name, "modes": mode_records}
    fitted = [f for m in all_modes for f in np.asarray(m.natural_frequency_Hz)]
    if fitted and hasattr(smap, "fe_matrices"):  # the FE model's first mode against the taps (issue 20 §3)
        from stiffness.modal import modal_analysis
        from stiffness.modal_interp import first_mode_warning

        fe_first = float(modal_analysis(smap, 1).natural_frequency_Hz[0])
        extra["fe_first_mode_Hz"] = fe_first
        lines += ["", f"{smap.name} FE model: first mode {fe_first:.1f} Hz; tap tests' lowest fitted "
                      f"{min(fitted):.1f} Hz"]
        mismatch = first_mode_warning(fe_first, fitted, f"{smap.name} map")
        if mismatch:
            warnings.append(mismatch)
    if query is not None:
        qx, qy = query
        import warnings as _w

        with _w.catch_warnings(record=True) as caught:
            _w.simplefilter("always")
            interpolated = interpolate_modal(all_modes, qx, qy, static_from=args.static_from, stiffness_map=smap,
                                             extrapolate=args.extrapolate)
        warnings += [str(c.message).replace("interpolate_modal: ", "--point: ") for c in caught]
        warnings += smap.warnings_for(qx, qy)
        k_q = float(smap.stiffness_N_per_mm(qx, qy))
        mode_records += _modes_records(interpolated, qx, qy, "interpolated")
        extra["interpolated"] = {"x_mm": qx, "y_mm": qy, "static_from": args.static_from,
                                 "upper_residual_mm_per_N": float(interpolated.residual_mm_per_N),
                                 "static_compliance_mm_per_N": float(interpolated.static_compliance_mm_per_N),
                                 "map_compliance_mm_per_N": 1.0 / k_q}
        lines += ["", wrap(f"interpolated at ({qx:g}, {qy:g}) mm (frequency and damping linear between the "
                           f"tapped points; H(0) from the "
                           f"{'FRFs' if args.static_from == 'frfs' else smap.name + ' map'}):")]
        lines += _modes_table(interpolated)
        lines.append(f"  H(0) {interpolated.static_compliance_mm_per_N:.4g} mm/N; {smap.name} map 1/k {1 / k_q:.4g} mm/N")
    png_data = None
    if args.png:
        if not figure_data:
            raise InvalidParameterError(f"--png: {part.label} has no measured FRF to draw (inline modes only)")
        from reports.figures import render_png
        from reports.figures_part import PART_DPI, frf_fit_figure

        png_data = render_png(frf_fit_figure(figure_data, title=f"{part.name}: measured vs fitted receptance"),
                              dpi=PART_DPI)
        atomic_write_bytes(args.png, png_data, force=args.force)
        lines += ["", f"wrote {args.png}"]
    _print_warnings(args, warnings)
    emit(args, records, "\n".join(lines), warnings=warnings, inputs=part_inputs(part), **extra)
    return 0


def _short(source: str, part) -> str:
    """An FRF file as the part file names it (relative to the part's folder)."""
    from pathlib import Path

    try:
        return str(Path(source).relative_to(part.file.parent))
    except ValueError:
        return source
