"""``thinwall frf``: receptance FRF of the wall at a point, from the beam or plate modal model."""

from __future__ import annotations

import argparse
import math

from thinwall.cli._common import add_common_options, emit, parse_float_list, positive_float, positive_int
from thinwall_base.errors import InvalidParameterError

MODELS = ("beam", "calibrated", "plate")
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
        "left out, so H(0) equals the static compliance. CSV columns: freq_Hz,re_mm_per_N,im_mm_per_N.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--model", required=True, choices=MODELS, help="FE model")
    parser.add_argument("--point", required=True, metavar="X,Y",
                        help="the point, workpiece frame [mm], e.g. --point -125,-6")
    parser.add_argument("--fmax", required=True, type=positive_float("--fmax"), help="highest frequency [Hz]")
    parser.add_argument("--fmin", type=float, default=0.0, help="lowest frequency [Hz]")
    parser.add_argument("--n-freq", type=positive_int("--n-freq"), default=2001,
                        help=f"frequencies, evenly spaced (at most {MAX_FREQUENCIES})")
    parser.add_argument("--modes", type=positive_int("--modes"),
                        help=f"modes kept (default: all below {MODE_MARGIN:g} x fmax)")
    parser.add_argument("--damping", choices=("rayleigh", "modal"), default="rayleigh", help="damping model")
    parser.add_argument("--zeta", type=float, default=0.02, help="modal damping ratio (--damping modal) [-]")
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

    from stiffness.maps import Wall
    from stiffness.modal import point_frf
    from thinwall.cli.stiffness import build_map_from_args
    from thinwall_base.outputs import atomic_write_text, check_writable

    if args.csv:
        check_writable(args.csv, force=args.force)
    x, y = parse_float_list(args.point, option="--point", count=2)
    if not (math.isfinite(args.fmin) and 0 <= args.fmin < args.fmax):
        raise InvalidParameterError(f"--fmin must lie in [0, --fmax), got {args.fmin!r}")
    for option, value in (("--zeta", args.zeta), ("--alpha", args.alpha), ("--beta", args.beta)):
        if not (math.isfinite(value) and value >= 0):
            raise InvalidParameterError(f"{option} must be >= 0, got {value!r}")
    if args.n_freq > MAX_FREQUENCIES:
        raise InvalidParameterError(f"--n-freq must be at most {MAX_FREQUENCIES}, got {args.n_freq}")
    wall = Wall()
    wall.check_points(x, y)
    smap = build_map_from_args(args, wall)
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
    modes = [{"mode": i + 1, "natural_frequency_Hz": float(fr), "damping_ratio": float(z),
              "modal_compliance_mm_per_N": float(a)} for i, (fr, z, a) in
             enumerate(zip(frf.natural_frequency_Hz, frf.damping_ratio, frf.modal_compliance_mm_per_N))]
    extra = {"model": smap.name, "point": {"x_mm": x, "y_mm": y}, "modes": modes,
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
    emit(args, results, "\n".join(lines), **extra)
    return 0
