"""``thinwall data``: list and show the shipped calibration tables.

``thinwall data list`` prints one line per table (name, kind, source,
description); ``thinwall data show NAME`` prints a table with its units and
source, or a parameter set key by key; ``--csv FILE`` writes it out.
"""

from __future__ import annotations

import json
import math

from thinwall.cli._common import TEXT_WIDTH, add_common_options, emit, to_jsonable

__all__ = ["register"]


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "data", help="list and show the calibration tables taken from the thesis",
        description="List and show the calibration tables and parameter sets transcribed from "
                    "the thesis and papers D.1/D.2, with their units and sources.")
    actions = parser.add_subparsers(dest="data_action", metavar="ACTION")
    actions.required = True

    list_parser = actions.add_parser(
        "list", help="one line per table: name, kind, source, description",
        description="List every calibration table and parameter set.")
    add_common_options(list_parser, force=False)
    list_parser.set_defaults(func=_run_list)

    show_parser = actions.add_parser(
        "show", help="print one table (with units and source) or parameter set",
        description="Print a calibration table with its units, source and notes, or a "
                    "parameter set key by key.")
    show_parser.add_argument("name", metavar="NAME", help="table name (see 'thinwall data list')")
    show_parser.add_argument("--csv", metavar="FILE", default=None,
                             help="also write the table to FILE as CSV (a parameter set is "
                                  "written as key,value,unit rows, reported_values as "
                                  "entry,value,unit,source,note rows)")
    add_common_options(show_parser, force=True)
    show_parser.set_defaults(func=_run_show)


def _run_list(args) -> int:
    from calibration_data import list_tables, table_metadata, table_spec

    names = list_tables()
    records = [table_metadata(name) for name in names]
    rows = [[name, table_spec(name).kind + (" (synthetic)" if table_spec(name).synthetic else ""),
             table_spec(name).short_source()] for name in names]
    header = ["name", "kind", "source"]
    # the source takes what the name and kind columns leave of the line; the description gets a
    # line of its own under each entry (the full texts are in `data show` and --json)
    used = sum(max(len(h), *(len(r[i]) for r in rows)) + 2 for i, h in enumerate(header[:2]))
    for row in rows:
        row[2] = _clip(row[2], TEXT_WIDTH - used)
    lines = _format_rows(header, rows).splitlines()
    text = lines[:2]
    for line, name in zip(lines[2:], names):
        text += [line, _clip("    " + table_spec(name).description, TEXT_WIDTH)]
    emit(args, records, "\n".join(text))
    return 0


def _run_show(args) -> int:
    from calibration_data import load_parameters, load_table, table_spec
    from thinwall_base.outputs import atomic_write_text, check_writable

    spec = table_spec(args.name)          # unknown name -> one-line error listing the names
    if args.csv is not None:
        check_writable(args.csv, force=args.force)   # before any work
    if spec.kind == "table":
        frame, meta = load_table(args.name)
        results = frame.to_dict(orient="records")
        extra = {"metadata": meta}
        csv_text = frame.to_csv(index=False, lineterminator="\n")
        header = [f"{c} [{meta['units'][c]}]" for c in frame.columns]
        body = _format_rows(header, [[_fmt(v) for v in row]
                                     for row in frame.itertuples(index=False)])
    else:
        params, meta = load_parameters(args.name)
        # results: the flat rows the text shows; "parameters" keeps the nested set as loaded
        # (lists and sections that the flat rows spell out key by key)
        extra = {"metadata": meta, "parameters": params}
        if spec.entry_keys:
            # A set of entries (reported_values): one row per entry.
            header = ["entry", "value", "unit", "source", "note"]
            rows = [[entry, _fmt(body.get("value")), _fmt(body.get("unit")),
                     _fmt(body.get("source")), _fmt(body.get("note"))]
                    for entry, body in params.items()]
        else:
            header = ["key", "value", "unit"]
            rows = [[key, _fmt(value), _unit(meta["units"], key)]
                    for key, value in _flatten(params)]
        csv_text = "\n".join([",".join(header)]
                             + [",".join(_csv_cell(c) for c in row) for row in rows]) + "\n"
        body = _format_rows(header, rows)
    text = "\n".join([f"{meta['name']} ({meta['kind']}{', SYNTHETIC' if meta['synthetic'] else ''})"
                      f": {meta['description']}",
                      f"source: {meta['source']}",
                      f"file: calibration_data/{meta['file']}"]
                     + ([f"notes: {meta['notes']}"] if meta["notes"] else [])
                     + ["", body])
    if args.csv is not None:
        atomic_write_text(args.csv, csv_text, force=args.force)
        if not args.json:
            text += f"\nwrote {args.csv}"
    if spec.kind != "table":
        results = [dict(zip(header, row)) for row in rows]
    emit(args, results, text, **extra)
    return 0


def _clip(text: str, width: int) -> str:
    return text if len(text) <= width else text[: width - 3].rstrip() + "..."


def _flatten(params: dict, prefix: str = "") -> list[tuple[str, object]]:
    """Nested TOML dict -> [("section.key", value), ...] in file order."""
    items = []
    for key, value in params.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict):
            items.extend(_flatten(value, dotted + "."))
        else:
            items.append((dotted, value))
    return items


def _unit(units: dict, dotted: str) -> str:
    """Unit of a dotted key; ``*.x`` patterns match any first component."""
    if dotted in units:
        return units[dotted]
    tail = dotted.split(".", 1)[-1]
    return units.get(f"*.{tail}", "")


def _fmt(value) -> str:
    """Shortest faithful text of a cell: all printed digits, no padding."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    if isinstance(value, (list, tuple)):
        return json.dumps(to_jsonable(value))
    if hasattr(value, "item"):       # numpy scalar
        return _fmt(value.item())
    return str(value)


def _csv_cell(text: str) -> str:
    if any(ch in text for ch in ',"\n'):
        return '"' + text.replace('"', '""') + '"'
    return text


def _format_rows(header: list[str], rows: list[list[str]]) -> str:
    """Left-aligned columns separated by two spaces, with a rule under the header."""
    widths = [max([len(h)] + [len(str(r[i])) for r in rows]) for i, h in enumerate(header)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip(),
             "  ".join("-" * w for w in widths)]
    lines += ["  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]
    return "\n".join(lines)
