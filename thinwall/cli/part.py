"""``thinwall part``: write, check, show and list part files.

``part new FILE`` writes a commented template; ``part check NAME|FILE``
validates a part and prints what every model will use (defaults marked);
``part show NAME|FILE`` prints the part file; ``part list`` the shipped parts.
"""

from __future__ import annotations

from thinwall.cli._common import add_common_options, emit

__all__ = ["register"]


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "part", help="write, check, show and list part files (your workpiece and its measurements)",
        description="A part file (TOML) describes one workpiece - wall, material, clamps, "
                    "thickness, process, support - and the measurements made on it. Every "
                    "model reads its inputs from it; the shipped 'thesis' part is the default.")
    actions = parser.add_subparsers(dest="part_action", metavar="ACTION")
    actions.required = True

    new = actions.add_parser("new", help="write a commented template part file",
                             description="Write a commented template part file (it passes "
                                         "`thinwall part check`).")
    new.add_argument("file", metavar="FILE", help="the part file to write (.toml)")
    new.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    new.set_defaults(func=_run_new)

    check = actions.add_parser("check", help="validate a part and print what every model will use",
                               description="Validate a part file (or shipped part) and print every "
                                           "value the models will use, with defaults marked.")
    check.add_argument("part", metavar="NAME|FILE", help="shipped part name or part file")
    add_common_options(check, force=False)
    check.set_defaults(func=_run_check)

    show = actions.add_parser("show", help="print a part file (shipped name or file)",
                              description="Print a part file: a shipped part by name, or a file.")
    show.add_argument("part", metavar="NAME|FILE", help="shipped part name or part file")
    add_common_options(show, force=False)
    show.set_defaults(func=_run_show)

    listing = actions.add_parser("list", help="list the shipped parts",
                                 description="List the shipped parts (use them with --part NAME).")
    add_common_options(listing, force=False)
    listing.set_defaults(func=_run_list)


def _run_new(args) -> int:
    from thinwall.parts import TEMPLATE
    from thinwall_base.outputs import atomic_write_text

    atomic_write_text(args.file, TEMPLATE, force=args.force)
    print(f"wrote {args.file}; edit it, then run: thinwall part check {args.file}")
    return 0


def _run_check(args) -> int:
    from thinwall.parts import resolve_part

    part = resolve_part(args.part)
    info = part.describe()
    warnings = list(info["warnings"])
    payload = {"results": info["records"], "warnings": warnings,
               "inputs": {"part": args.part, "file": info["file"]},
               "part": {k: info[k] for k in ("name", "shipped", "synthetic", "note", "not_given")}}
    emit(args, payload, _check_text(part, info, warnings))
    return 0


def _value(value) -> str:
    if isinstance(value, dict) and set(value) == {"x_mm", "y_mm", "floor_mm"}:   # a pocket, compactly
        return f"x {_value(value['x_mm'])}, y {_value(value['y_mm'])}, floor {value['floor_mm']:g}"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, dict):
        return ", ".join(f"{k}={_value(v)}" for k, v in value.items())
    if isinstance(value, list):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    return str(value)


def _check_text(part, info, warnings) -> str:
    from thinwall.cli.data import _format_rows

    from thinwall.cli._common import wrap

    # the source column of --json is folded into the value ("(default)"): the table fits 100 columns
    rows = [[r["key"], _value(r["value"]) + (" (default)" if r["source"] == "default" else ""), r["unit"],
             r["used_by"]] for r in info["records"]]
    lines = [f"{part.label}: OK", wrap(repr(part), indent="  ")]
    if part.note:
        lines.append(wrap(part.note, subsequent=""))
    if part.synthetic and "synthetic" not in (part.note or "").lower():
        lines.append("SYNTHETIC measurements")
    lines += ["", _format_rows(["key", "value", "unit", "used by"], rows)]
    notes = [f"{r['key']}: {r['note']}" for r in info["records"] if r["note"]]
    if notes:
        lines += ["", "notes:"] + [wrap(n, indent="  ", subsequent="      ") for n in notes]
    if info["not_given"]:
        lines += ["", "not given: " + ", ".join(info["not_given"])]
    lines += ["", wrap("'used by' names the commands that read these values through --part.", subsequent="")]
    lines += [wrap(f"warning: {w}") for w in warnings]
    return "\n".join(lines)


def _run_show(args) -> int:
    from thinwall.parts import resolve_part

    part = resolve_part(args.part)
    text = part.file.read_text(encoding="utf-8")
    payload = {"results": [{"name": part.name, "shipped": part.shipped, "synthetic": part.synthetic,
                            "file": str(part.file), "text": text}],
               "warnings": list(part.warnings), "inputs": {"part": args.part}}
    shown = f"# {part.label}\n{text}"
    if part.solid_spec is not None:      # a part with solid sections: what the solid model found
        solid = _solid_summary(part)
        payload["results"][0]["solid"] = solid
        lo, hi = solid["bounding_box_mm"]
        shown += (f"\n# solid: bounding box x {lo[0]:g}..{hi[0]:g}, y {lo[1]:g}..{hi[1]:g}, z {lo[2]:g}..{hi[2]:g} mm; "
                  f"clamps: {'; '.join(solid['clamps'])}\n# largest flat faces:\n"
                  + "\n".join(f"#   {f}" for f in solid["faces"]))
    emit(args, payload, shown)
    return 0


def _solid_summary(part) -> dict:
    """Bounding box, largest flat faces and clamps of the part's solid (workpiece frame). [mm]"""
    from structure import flat_faces, surface_of

    solid = part.solid()
    surface = surface_of(solid.geometry)
    faces = flat_faces(surface.vertices, surface.faces, surface.face_normals, limit=8)
    return {"bounding_box_mm": surface.bounds.tolist(), "faces": [f.describe() for f in faces],
            "face_records": [{"plane": f.plane, "at_mm": f.at_mm, "normal_sign": f.normal_sign,
                              "area_mm2": f.area_mm2} for f in faces],
            "clamps": [c.describe() for c in solid.clamps]}


def _run_list(args) -> int:
    from thinwall.cli.data import _format_rows
    from thinwall.parts import resolve_part, shipped_parts

    parts = [resolve_part(name) for name in shipped_parts()]
    records = [{"name": name, "title": p.name, "synthetic": p.synthetic, "file": str(p.file)}
               for name, p in zip(shipped_parts(), parts)]
    measured = [bool(p.measurements.tables or p.measurements.modes) for p in parts]
    rows = [[r["name"], "synthetic" if r["synthetic"] else ("measured" if m else "none"), r["title"]]
            for r, m in zip(records, measured)]
    emit(args, {"results": records, "warnings": [], "inputs": {}},
         _format_rows(["name", "data", "part"], rows))
    return 0
