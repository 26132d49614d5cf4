"""Build a report: compute every section, render the figures, then write a new folder.

Two phases, as every thinwall writer: :func:`build_report` computes
everything (sections, PNG bytes, tables, summary) in memory and writes
nothing; :func:`write_report` turns that into file contents, fills a
temporary sibling folder (:func:`thinwall_base.outputs.new_output_dir`) and
publishes it under its final name only when every file is written. An
existing folder is refused unless ``force``; an error while writing leaves
nothing behind.

Folder layout::

    index.html      self-contained page (inline CSS, figures as data URIs)
    report.md       the same content in Markdown, figures linked
    figures/*.png   every figure
    tables/*.csv    every table (12 significant digits)
    summary.json    key numbers of every section
"""

from __future__ import annotations

import datetime
import json
import platform
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from reports.content import SectionResult
from reports.context import ReportContext
from reports.figures import DPI, REPORT_RC, render_png
from reports.sections import build_section, section_keys, section_title
from reports.tables import frame_to_csv

__all__ = ["BuiltReport", "build_report", "report_from_sections", "report_files", "write_report", "summary_of",
           "start_prefetch"]


@dataclass(frozen=True, slots=True)
class BuiltReport:
    """A computed report, not yet written.

    Attributes
    ----------
    sections : tuple of SectionResult
        In display order (figures already rendered into ``images``).
    images : dict
        Figure name -> PNG bytes.
    meta : dict
        thinwall version, UTC time, build time [s], Python version, section timings [s].
    """

    sections: tuple
    images: dict
    meta: dict


def _close(section: SectionResult) -> None:
    """Drop the figures' canvases (they are rendered; free the memory)."""
    for fig in section.figures:
        fig.figure.clear()


def start_prefetch(keys, context):
    """Run the controller studies (the longest, independent computations) in one worker process
    (all but :data:`reports.sections.controller_runs.LOCAL_STUDIES`, whose passes the figures draw).

    Parameters
    ----------
    keys : sequence of str
        Sections about to be built (nothing is started unless "controllers" is one). [-]
    context : ReportContext
        Receives the studies as deferred entries. [-]

    Returns the executor (the caller shuts it down) or None when there is nothing to do or
    only one CPU. The worker is a fresh ``spawn`` process (no fork of a
    process holding threads); it returns small tables, and the controllers
    section waits for them after building its own figures.
    """
    import os

    if "controllers" not in keys or (os.cpu_count() or 1) < 2:
        return None
    from reports.sections import controller_runs
    from reports.sections.controllers import STUDY_NAMES

    todo = [name for name in STUDY_NAMES if name not in controller_runs.LOCAL_STUDIES
            and not context.has(controller_runs.study_key(name))]
    if not todo:
        return None
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    executor = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"))
    for name in todo:
        context.defer(controller_runs.study_key(name), executor.submit(controller_runs.run_one_study, name))
    return executor


def build_report(sections=None, *, progress: bool = False, dpi: int = DPI,
                 context: ReportContext | None = None, parallel: bool = True) -> BuiltReport:
    """Compute every section and render its figures; writes nothing.

    Parameters
    ----------
    sections : sequence of str or None
        Section keys (:func:`reports.sections.section_keys`); None = all. [-]
    progress : bool
        Report progress on stderr, one step per section: a tqdm bar when stderr is a
        terminal, otherwise one line per finished section (quiet in a log). [-]
    dpi : int
        PNG resolution. [dots/inch]
    context : ReportContext or None
        Shared cache (a fresh one by default). [-]
    parallel : bool
        Compute the controller studies in a worker process while the other
        sections build (on a machine with two or more CPUs); the results are
        the same either way. [-]

    Returns
    -------
    BuiltReport

    Raises
    ------
    UnknownModelError
        An unknown section key (the message lists the known ones).
    """
    keys = section_keys() if sections is None else list(sections)
    context = ReportContext() if context is None else context
    start = time.perf_counter()
    results, images, timings = [], {}, {}
    for key in keys:
        section_title(key)  # unknown keys fail before any work
    executor = start_prefetch(keys, context) if parallel else None
    bar = None
    log = progress and not _is_terminal(sys.stderr)
    if progress and not log:
        from tqdm import tqdm

        bar = tqdm(total=len(keys), desc="thinwall report", unit="section", file=sys.stderr,
                   leave=True)
    try:
        for key in keys:
            if bar is not None:
                bar.set_postfix_str(key)
            t0 = time.perf_counter()
            result = build_section(key, context)
            _render(result, images, dpi)
            _close(result)
            timings[key] = time.perf_counter() - t0
            results.append(result)
            if bar is not None:
                bar.update(1)
            elif log:
                print(f"thinwall report: [{len(results)}/{len(keys)}] {key} "
                      f"{'ok' if result.available else 'not available'} ({timings[key]:.1f} s)",
                      file=sys.stderr, flush=True)
    finally:
        if bar is not None:
            bar.close()
        if executor is not None:
            executor.shutdown(wait=True, cancel_futures=True)
    return _assemble(results, images, dpi=dpi, build_time_s=time.perf_counter() - start, timings=timings,
                     parallel=executor is not None)


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def report_from_sections(sections, *, dpi: int = DPI) -> BuiltReport:
    """A report from sections already built (their figures are rendered, not changed). [-]"""
    start = time.perf_counter()
    results, images = list(sections), {}
    for result in results:
        _render(result, images, dpi)
    return _assemble(results, images, dpi=dpi, build_time_s=time.perf_counter() - start,
                     timings={r.key: 0.0 for r in results}, parallel=False)


def _render(result, images: dict, dpi: int) -> None:
    import matplotlib

    with matplotlib.rc_context(REPORT_RC):  # ticks are made at draw time: same fonts as the build
        for fig in result.figures:
            if fig.name in images:
                raise RuntimeError(f"two report figures are named {fig.name!r}")
            images[fig.name] = render_png(fig.figure, dpi)


def _assemble(results, images, *, dpi, build_time_s, timings, parallel) -> BuiltReport:
    from thinwall_base import __version__

    _check_unique_tables(results)
    meta = {
        "thinwall_version": __version__,
        "generated_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        "build_time_s": build_time_s,
        "section_time_s": timings,
        "python": platform.python_version(),
        "dpi": dpi,
        "parallel_worker": parallel,
    }
    return BuiltReport(sections=tuple(results), images=images, meta=meta)


def _check_unique_tables(results) -> None:
    seen = set()
    for section in results:
        for table in section.tables:
            if table.name in seen:
                raise RuntimeError(f"two report tables are named {table.name!r}")
            seen.add(table.name)


def summary_of(report: BuiltReport) -> dict:
    """The content of ``summary.json``: meta plus every section's key numbers. [-]"""
    from thinwall_base.jsonable import to_jsonable

    sections = {}
    for s in report.sections:
        entry = {"title": s.title, "available": s.available}
        if not s.available:
            entry["unavailable"] = s.unavailable
        entry["figures"] = [f.name for f in s.figures]
        entry["tables"] = [t.name for t in s.tables]
        entry["numbers"] = s.summary
        sections[s.key] = entry
    return to_jsonable({"report": dict(report.meta), "sections": sections})


def report_files(report: BuiltReport) -> dict[str, bytes]:
    """Every file of the report folder: relative path -> content. [-]"""
    from reports.html import render_html
    from reports.markdown import render_markdown

    files = {"index.html": render_html(report).encode("utf-8"),
             "report.md": render_markdown(report).encode("utf-8"),
             "summary.json": (json.dumps(summary_of(report), indent=2) + "\n").encode("utf-8")}
    for name, png in report.images.items():
        files[f"figures/{name}.png"] = png
    for section in report.sections:
        for table in section.tables:
            files[f"tables/{table.name}.csv"] = frame_to_csv(table.frame).encode("utf-8")
    return files


def write_report(report: BuiltReport, out_dir, *, force: bool = False) -> Path:
    """Write the report into a new folder ``out_dir`` (replace it only with ``force``).

    Parameters
    ----------
    report : BuiltReport
    out_dir : path-like
        Folder to create; its parent must exist. [-]
    force : bool
        Replace an existing folder. [-]

    Returns
    -------
    pathlib.Path
        The published folder.

    Raises
    ------
    OutputExistsError
        ``out_dir`` exists and ``force`` is False, or its parent folder does not exist.
    """
    from thinwall_base.outputs import atomic_write_bytes, new_output_dir

    files = report_files(report)            # everything computed before the first write
    tmp, publish, discard = new_output_dir(out_dir, force=force)
    try:
        for sub in sorted({Path(rel).parent for rel in files} - {Path(".")}):
            (tmp / sub).mkdir(parents=True, exist_ok=True)
        for rel, data in files.items():
            atomic_write_bytes(tmp / rel, data)
        return publish()
    except BaseException:
        discard()
        raise
