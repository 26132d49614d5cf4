"""The Markdown version of a report (``report.md``): figures linked from ``figures/``."""

from __future__ import annotations

from reports.citations import cite
from reports.digest import digest_lines
from reports.tables import frame_to_markdown, split_columns

__all__ = ["render_markdown"]


def _section_md(section) -> str:
    parts = [f"## {section.title}", ""]
    if not section.available:
        parts += [f"> **not available:** {section.unavailable}", ""]
        return "\n".join(parts)
    if section.answer:
        parts += [f"**Answer.** {section.answer}", ""]
    if section.intro:
        parts += [section.intro, ""]
    if section.notes:
        parts += ["### Findings and notes", ""]
        parts += [f"- {cite(note)}" for note in section.notes]
        parts.append("")
    if section.figures:
        parts += ["### Figures", ""]
        for fig in section.figures:
            parts += [f"![{fig.name}](figures/{fig.name}.png)", "",
                      f"*{fig.name}.* {fig.full_caption}", ""]
    if section.tables:
        parts += ["### Tables", ""]
        for table in section.tables:
            parts += [f"**{table.name}:** {table.full_caption} ([CSV](tables/{table.name}.csv))", ""]
            pieces = split_columns(table.frame)
            for i, piece in enumerate(pieces):
                if len(pieces) > 1:
                    parts += [f"*columns, part {i + 1} of {len(pieces)}*", ""]
                parts += [frame_to_markdown(piece, table.digits), ""]
    return "\n".join(parts)


def render_markdown(report) -> str:
    """The whole Markdown document for a :class:`reports.build.BuiltReport`. [-]"""
    meta = report.meta
    head = [
        f"# {meta.get('title', 'thinwall report: robotic-assisted milling of a thin wall')}", "",
        f"thinwall {meta['thinwall_version']}, generated {meta['generated_utc']}, built in "
        f"{meta['build_time_s']:.1f} s from {meta.get('data', 'the shipped calibration data alone')}. "
        "Units: mm, N, s, N/mm, "
        "N/mm^2; SLE > 0 is an undercut (material left).", "",
    ]
    if not any(s.key == "summary" for s in report.sections):  # a part report carries its own summary
        head += ["## Summary", ""]
        head += [f"- **{label}:** {text}" for label, text in digest_lines(report.sections)]
        head += [""]
    head += ["## Contents", ""]
    head += [f"- [{s.title}](#{s.key}){'' if s.available else ' (not available)'}"
             for s in report.sections]
    head.append("")
    body = []
    for s in report.sections:
        body += [f'<a id="{s.key}"></a>', "", _section_md(s)]
    return "\n".join(head + body) + "\n"
