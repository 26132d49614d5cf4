"""What every model will use from a part: one record per key, with its source.

A record is ``{"key", "value", "unit", "source", "used_by", "note"}``;
``source`` is ``"file"`` (written in the part file, or looked up from a name
written there — the note says which table) or ``"default"``.
"""

from __future__ import annotations

from pathlib import Path

from thinwall.parts.schema import NOT_YET_USED, SCHEMA, USED_BY

__all__ = ["describe_part"]

_NOT_YET = "none yet (issue 10)"


def _used_by(dotted: str) -> str:
    for prefix in NOT_YET_USED:
        if dotted == prefix or dotted.startswith(prefix + "."):
            return _NOT_YET
    for prefix in sorted(USED_BY, key=len, reverse=True):
        if dotted == prefix or dotted.startswith(prefix + "."):
            return USED_BY[prefix]
    return ""


def _shown(value, base: Path):
    """Paths relative to the part file where they sit below it (what the user wrote)."""
    if isinstance(value, Path):
        try:
            return str(value.relative_to(base))
        except ValueError:
            return str(value)
    if isinstance(value, tuple):
        return [_shown(v, base) for v in value]
    return value


def describe_part(part) -> dict:
    """``{"name", "file", "synthetic", "note", "records": [...], "warnings": [...]}``."""
    base = part.file.resolve().parent
    records = []

    def add(dotted, value, unit="", note=""):
        section, _, key = dotted.rpartition(".")
        default = dotted in part.defaults
        records.append({"key": dotted, "value": _shown(value, base), "unit": unit,
                        "source": "default" if default else "file", "used_by": _used_by(dotted),
                        "note": note})

    w, m = part.wall_spec, part.material
    add("name", part.name)
    for key in ("length_mm", "height_mm"):
        add(f"wall.{key}", getattr(w, key), "mm")
    if w.geometry is not None:
        add("wall.geometry", w.geometry, "", "thickness ray-cast from the mesh along Zw")
        add("wall.scale", w.scale)
        add("wall.offset_mm", list(w.offset_mm), "mm")
    else:
        add("wall.thickness_mm", w.thickness_mm, "mm", "uniform" if not w.pockets else "outside the pockets")
    add("wall.clamped", list(w.clamped), "", "free edges: " + ", ".join(
        e for e in ("top", "left", "right") if e not in w.clamped))
    for i, p in enumerate(w.pockets):
        add(f"wall.pockets[{i}]", {"x_mm": list(p.x_mm), "y_mm": list(p.y_mm), "floor_mm": p.floor_mm},
            "mm", "thickness reduced from the back face to floor_mm")
    for key in ("E_MPa", "poisson", "density_t_per_mm3", "damping_ratio", "fe_damping"):
        note = ""
        if key in m.from_table:
            note = f"from material.name = {m.name!r} (shipped table, thesis Table 3.1)"
        elif key == "damping_ratio":
            note = ("every FE mode (issue 9 §3)" if m.fe_damping == "modal"
                    else "not used by the FE FRFs: fe_damping = rayleigh")
        add(f"material.{key}", getattr(m, key), SCHEMA["material"][key][0], note)
    meas = part.measurements
    tables = meas.tables
    if meas.stiffness is not None:
        add("measurements.stiffness", meas.stiffness, "", f"{len(tables['stiffness'])} probe points")
    if meas.frf is not None:
        add("measurements.frf", meas.frf, "", f"{len(tables['frf'])} tapped points")
    for i, mode in enumerate(meas.modes):
        add(f"measurements.modes[{i}]", {"x_mm": mode.x_mm, "y_mm": mode.y_mm, "fn_Hz": mode.fn_Hz,
                                         "damping_ratio": mode.damping_ratio,
                                         "stiffness_N_per_mm": mode.stiffness_N_per_mm}, "")
    if meas.sle is not None:
        sle = tables["sle"]
        forces = sorted(sle["support_force_N"].unique())
        add("measurements.sle", meas.sle, "", f"{len(sle)} rows at support forces "
                                              f"{', '.join(f'{f:g}' for f in forces)} N")
    if meas.position_error:
        add("measurements.position_error", meas.position_error)
    p = part.process
    if p.scenario is not None:
        add("process.scenario", p.scenario)
    if p.coefficients is not None:
        add("process.coefficients", p.coefficients, "", f"group {p.group}")
    if p.inline_coefficients is not None:
        for key, value in p.inline_coefficients:
            add(f"process.{key}", value, SCHEMA["process"][key][0],
                "from the coefficients JSON" if p.coefficients is not None else "")
    add("process.probe_y_mm", p.probe_y_mm, "mm")
    if p.tolerance_mm is not None:
        add("process.tolerance_mm", p.tolerance_mm, "mm")
    for key, unit in (("spindle_power_kW", "kW"), ("spindle_torque_Nm", "N*m")):
        if getattr(p, key) is not None:
            add(f"process.{key}", getattr(p, key), unit)
    s = part.support
    add("support.force_limit_N", s.force_limit_N, "N")
    add("support.paths", s.paths)
    if s.contact_stiffness_N_per_mm is not None:
        add("support.contact_stiffness_N_per_mm", s.contact_stiffness_N_per_mm, "N/mm")
    if s.contact_damping_Ns_per_mm is not None:
        add("support.contact_damping_Ns_per_mm", s.contact_damping_Ns_per_mm, "N*s/mm")
    for name, kp, ki, kd in s.gains:
        add(f"support.gains.{name}", f"kp={kp:g}, ki={ki:g}, kd={kd:g}", "", "control --kp/--ki/--kd units")
    absent = [f"measurements.{k}" for k in ("stiffness", "frf", "sle")
              if getattr(meas, k) is None and not (k == "frf" and meas.modes)]
    return {"name": part.name, "file": str(part.file), "shipped": part.shipped,
            "synthetic": part.synthetic, "note": part.note, "records": records,
            "not_given": absent, "warnings": list(part.warnings)}
