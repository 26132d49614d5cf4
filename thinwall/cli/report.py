"""``thinwall report``: the whole comparison report from the shipped data, into a new folder."""

from __future__ import annotations

from thinwall.cli._common import add_common_options, emit
from thinwall_base.errors import InvalidParameterError


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "report", help="build the full HTML/Markdown report from the shipped calibration data",
        description="Fit the cutting-force coefficients from the shipped dynamometer recordings, build "
        "the stiffness maps, run the peripheral simulations, the SLE-model benchmark, the "
        "controller studies and the stability lobes with and without the support, and write index.html "
        "(self-contained, opening with a one-minute summary), report.md, figures/*.png (150 dpi), "
        "tables/*.csv and summary.json into the new folder --out. Everything is computed before "
        "anything is written; an existing folder is replaced only with --force.")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="folder to create (its parent must exist)")
    parser.add_argument("--part", metavar="NAME|FILE",
                        help="the report on a part (`thinwall part list` or a part file): its map, tap tests, "
                             "SLE models against its measurements and its controllers, opening with a summary; "
                             "without it, the thesis report")
    from thinwall.cli._solid import add_solid_model_options
    from thinwall.pipelines.solid import STIFFNESS_MODELS

    model = parser.add_argument_group("stiffness model with --part")
    model.add_argument("--model", choices=STIFFNESS_MODELS, default=None,
                       help="with --part: plate (the calibrated plate, the fast default; refused for a part with "
                       "[geometry]) or solid (the part's 3-D solid in every section, its modes the FRFs where the "
                       "part has no tap tests)")
    add_solid_model_options(model)
    parser.add_argument("--sections", metavar="KEY,KEY,...",
                        help="build only these comma-separated sections (default: all; an unknown key "
                             "lists the known ones)")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress on stderr (default: a bar on a terminal, one line per section in a log)")
    parser.add_argument("--serial", action="store_true",
                        help="compute everything in this process (default: the controller studies run in "
                             "a second process while the other sections build; same results)")
    add_common_options(parser)
    parser.set_defaults(func=run)


def _sections(text):
    from reports.sections import section_keys

    if text is None:
        return None
    keys = [k.strip() for k in text.split(",") if k.strip()]
    unknown = [k for k in keys if k not in section_keys()]
    if unknown or not keys:
        raise InvalidParameterError(f"--sections: unknown section(s) {', '.join(unknown) or '(none given)'}; "
                                    f"known: {', '.join(section_keys())}")
    return keys


def summary_lines(report, path) -> list[str]:
    """What ``thinwall report`` prints for ``report`` written to ``path``: totals, then one line per section."""
    missing = [s.key for s in report.sections if not s.available]
    lines = [f"wrote {path}/index.html ({len(report.images)} figures, "
             f"{sum(len(s.tables) for s in report.sections)} tables) in "
             f"{report.meta['build_time_s']:.1f} s"]
    for s in report.sections:
        state = "ok" if s.available else f"not available: {s.unavailable}"
        lines.append(f"  {s.title}: {state} ({report.meta['section_time_s'][s.key]:.1f} s)")
    if missing:
        lines.append(f"sections not available: {', '.join(missing)}")
    return lines


#: BLAS thread variables set to 1 for the report unless the user set them: the report's linear algebra
#: is many small problems (the stability section's Floquet matrices above all), where BLAS threads
#: only contend for the cores; measured on the 2-core machine, the stability lobes take 5 s
#: single-threaded against 26 s with threads. The worker process inherits them.
SINGLE_THREAD_BLAS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _single_thread_blas() -> None:
    """Ask for single-threaded BLAS before numpy loads (no effect once it has)."""
    import os
    import sys

    if "numpy" in sys.modules:
        return
    for name in SINGLE_THREAD_BLAS:
        os.environ.setdefault(name, "1")


def run(args) -> int:
    from pathlib import Path

    _single_thread_blas()

    from reports import build_report, summary_of, write_report
    from thinwall_base.errors import OutputExistsError

    out = Path(args.out)
    keys = _sections(args.sections) if args.part is None else None
    if args.part is None and args.model is not None:
        raise InvalidParameterError("--model: needs --part (the thesis report compares every model itself)")
    if args.part is not None and args.sections is not None:
        raise InvalidParameterError("--sections: not with --part (the part report has its own sections)")
    # Refuse an existing folder before minutes of work, not after.
    if out.exists() and not args.force:
        raise OutputExistsError(f"{out}: exists; pass --force to replace it")
    if not (out.parent if str(out.parent) else Path(".")).exists():
        raise OutputExistsError(f"{out}: folder {out.parent} does not exist")
    if args.part is not None:
        report = _part_report(args)
    else:
        # progress on stderr (a bar on a terminal, a line per section in a log), stdout stays clean
        report = build_report(keys, progress=not args.no_progress, parallel=not args.serial)
    path = write_report(report, out, force=args.force)
    summary = summary_of(report)
    lines = summary_lines(report, path)
    # one record per section; the report's meta (build times, versions) beside them
    results = [{"section": key, **entry} for key, entry in summary["sections"].items()]
    emit(args, results, "\n".join(lines), warnings=[f"section {s.key} not available: {s.unavailable}"
                                                   for s in report.sections if not s.available],
         report=summary["report"], folder=str(path),
         **({"inputs": {"part": args.part, "model": args.model or "plate"}} if args.part is not None else {}))
    return 0


def _part_report(args):
    """The report on ``--part``: one line per section on stderr (a log) unless --no-progress."""
    import sys

    from thinwall.parts import resolve_part
    from thinwall.pipelines.report import build_part_report

    part = resolve_part(args.part)

    def progress(line):
        if not args.no_progress:
            print(f"thinwall report: {line}", file=sys.stderr, flush=True)
    from thinwall.cli._solid import solid_options_from

    return build_part_report(part, progress=progress, model=args.model,
                             solid_options=solid_options_from(args, args.model))


__all__ = ["register", "run", "summary_lines"]
