"""The self-contained HTML page of a report (``index.html``).

No network, no external CSS or JavaScript: the style sheet is inline and
every figure is embedded as a ``data:image/png;base64`` URI (and links to its
PNG in ``figures/`` for full size), so the page renders the same whether it
is opened from the report folder or copied on its own.
"""

from __future__ import annotations

import base64
import html

from reports.citations import cite
from reports.digest import digest_lines
from reports.tables import frame_to_html, split_columns

__all__ = ["render_html"]

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 1100px; padding: 1em 2em 4em; color: #222; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { font-size: 1.35em; border-bottom: 2px solid #ccd; padding-bottom: 0.2em; margin-top: 2.2em; }
h3 { font-size: 1.05em; margin-top: 1.6em; }
.meta { color: #555; font-size: 0.9em; }
nav ul { columns: 2; font-size: 0.95em; list-style: none; padding-left: 1em; }
figure { margin: 1.5em 0; text-align: center; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; text-align: left; margin-top: 0.4em; }
table { border-collapse: collapse; font-size: 0.82em; margin: 0.5em 0 1.5em; max-width: 100%; }
td { overflow-wrap: anywhere; }
.part { font-size: 0.8em; color: #555; margin: 0.6em 0 0; }
th, td { border: 1px solid #ccc; padding: 2px 6px; vertical-align: top; }
th { background: #eef; position: sticky; top: 0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr:nth-child(even) td { background: #fafafc; }
.caption { font-size: 0.9em; margin-top: 1.2em; }
.notes li { margin-bottom: 0.4em; }
.unavailable { background: #fff3cd; border: 1px solid #e0c36a; padding: 0.6em 1em; }
.csv { font-size: 0.8em; color: #555; }
.digest { background: #f4f7fb; border: 1px solid #ccd; padding: 0.6em 1.2em; }
.digest dt { font-weight: bold; margin-top: 0.5em; }
.digest dd { margin-left: 1.2em; }
.answer { font-size: 1.02em; border-left: 4px solid #335; padding-left: 0.7em; }
summary { cursor: pointer; color: #335; font-size: 0.9em; margin-bottom: 0.5em; }
"""


def _figure_html(fig, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    name = html.escape(fig.name)
    return (f'<figure id="{name}">\n<a href="figures/{name}.png">'
            f'<img src="data:image/png;base64,{data}" alt="{html.escape(fig.caption)}"></a>\n'
            f"<figcaption><b>{name}.</b> {html.escape(fig.full_caption)}</figcaption>\n</figure>")


#: Tables longer than this are folded into a <details> element (no script needed).
FOLD_ROWS = 40


def _table_html(table) -> str:
    name = html.escape(table.name)
    parts = split_columns(table.frame)
    body = "\n".join((f'<p class="part">columns, part {i + 1} of {len(parts)}</p>\n' if len(parts) > 1 else "")
                     + frame_to_html(part, table.digits) for i, part in enumerate(parts))
    if len(table.frame) > FOLD_ROWS:
        body = f"<details><summary>show all {len(table.frame)} rows</summary>\n{body}\n</details>"
    return (f'<p class="caption" id="{name}"><b>{name}:</b> {html.escape(table.full_caption)} '
            f'<span class="csv">(<a href="tables/{name}.csv">CSV</a>)</span></p>\n{body}')


def _section_html(section, images) -> str:
    parts = [f'<h2 id="{html.escape(section.key)}">{html.escape(section.title)}</h2>']
    if not section.available:
        parts.append(f'<p class="unavailable">not available: {html.escape(section.unavailable)}</p>')
        return "\n".join(parts)
    if section.answer:
        parts.append(f'<p class="answer"><b>Answer.</b> {inline(section.answer)}</p>')
    if section.intro:
        parts.append(f"<p>{inline(section.intro)}</p>")
    if section.notes:
        items = "\n".join(f"<li>{inline(cite(n))}</li>" for n in section.notes)
        parts.append(f'<h3>Findings and notes</h3>\n<ul class="notes">\n{items}\n</ul>')
    if section.figures:
        parts.append("<h3>Figures</h3>")
        parts.extend(_figure_html(fig, images[fig.name]) for fig in section.figures)
    if section.tables:
        parts.append("<h3>Tables</h3>")
        parts.extend(_table_html(t) for t in section.tables)
    return "\n".join(parts)


def _digest_html(sections) -> str:
    items = "\n".join(f"<dt>{html.escape(label)}</dt><dd>{html.escape(text)}</dd>"
                      for label, text in digest_lines(sections))
    return f'<section class="digest" id="summary">\n<h2>Summary</h2>\n<dl>\n{items}\n</dl>\n</section>'


def _data_sentence(meta) -> str:
    """What the report is computed from: the shipped data, or (a part report) the part file's."""
    if "data" in meta:
        return html.escape(meta["data"])
    return ("the data shipped in <code>calibration_data</code> (the thesis's tables and the synthetic "
            "dynamometer recordings)")


def inline(text: str) -> str:
    """Escaped text with Markdown **bold** rendered as <b> (the summaries are written for both outputs)."""
    import re

    return re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", html.escape(text))


def render_html(report) -> str:
    """The whole page for a :class:`reports.build.BuiltReport`. [-]"""
    toc = "\n".join(f'<li><a href="#{html.escape(s.key)}">{html.escape(s.title)}</a>'
                    f'{"" if s.available else " (not available)"}</li>' for s in report.sections)
    body = "\n\n".join(_section_html(s, report.images) for s in report.sections)
    meta = report.meta
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>thinwall report</title>
<style>{_CSS}</style>
</head>
<body>
<h1>{html.escape(meta.get('title', 'thinwall report: robotic-assisted milling of a thin wall'))}</h1>
<p class="meta">thinwall {html.escape(str(meta['thinwall_version']))} &middot; generated
{html.escape(meta['generated_utc'])} &middot; built in {meta['build_time_s']:.1f} s from
{html.escape(meta.get('data', 'the shipped calibration data alone'))} &middot; {len(report.images)} figures, {sum(len(s.tables) for s in report.sections)}
tables (CSV in <code>tables/</code>, key numbers in <code>summary.json</code>)</p>
<p>Every figure and table below is computed from {_data_sentence(meta)} with the toolkit's own models;
captions name the data source. Units: mm, N, s, N/mm, N/mm&sup2;; SLE &gt; 0 is an undercut (material left).</p>
{"" if any(s.key == "summary" for s in report.sections) else _digest_html(report.sections)}
<nav><ul>
{toc}
</ul></nav>
{body}
</body>
</html>
"""
