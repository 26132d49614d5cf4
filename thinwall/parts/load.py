"""Read and check a part file (TOML) into a :class:`~thinwall.parts.part.Part`.

Every problem is one :class:`~thinwall_base.errors.InputFileError` line naming
the file, the dotted key and what is wrong; the first problem found stops the
load, so nothing runs on a bad part. Paths in the file are relative to it.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

from thinwall.parts import _tables
from thinwall.parts._keys import (Problem, check_keys, number, pair, positive, string,
                                  string_list, table, table_list)
from thinwall.parts.part import (MaterialSpec, Measurements, ModeSpec, Part, PocketSpec,
                                 ProcessSpec, SupportSpec, WallSpec)
from thinwall.parts.schema import CLAMP_EDGES, COEFFICIENT_KEYS, MODE_KEYS, POCKET_KEYS, SCHEMA
from thinwall_base.errors import InputFileError, ThinwallError
from thinwall_base.units import GPA_TO_MPA, KG_PER_M3_TO_T_PER_MM3

__all__ = ["load_part", "material_table", "read_fit_coefficients"]

#: Shortest metre-looking length: a wall shorter or lower than 1 mm is a length in metres.
_METRES_BELOW_MM = 1.0
#: A thickness below this is taken for metres (0.005 m = 5 mm) rather than a 20 um foil.
_THICKNESS_METRES_BELOW_MM = 0.05
#: A modulus below this is a value in GPa (the softest structural metals are ~40 GPa).
_E_LOOKS_LIKE_GPA_BELOW_MPA = 1000.0
#: FE damping models a part may choose (stiffness.Wall.fe_damping).
FE_DAMPING = ("modal", "rayleigh")
#: 1 g/cm^3 = 1000 kg/m^3.
_G_PER_CM3_TO_T_PER_MM3 = 1e3 * KG_PER_M3_TO_T_PER_MM3
_MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off", ".glb", ".gltf", ".3mf")


def load_part(path, *, label: str | None = None, shipped: str | None = None) -> Part:
    """Load and check a part file.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file; relative paths inside it are relative to its folder. [-]
    label : str or None
        How messages name the file (default: ``path`` as given). [-]
    shipped : str or None
        Name of the shipped part this file is, if it is one. [-]

    Returns
    -------
    Part

    Raises
    ------
    InputFileError
        One line: file, dotted key, what is wrong.
    """
    path = Path(path)
    problem = Problem(label or str(path))
    if not path.is_file():
        raise InputFileError(f"{problem.label}: part file does not exist"
                             + (" (it is a folder)" if path.is_dir() else ""))
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputFileError(f"{problem.label}: not valid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise InputFileError(f"{problem.label}: not a UTF-8 text file") from None
    base = path.resolve().parent
    defaults: set[str] = set()
    check_keys(doc, {**{k: u for k, (u, _, _) in SCHEMA[""].items()},
                     **{s: "" for s in SCHEMA if s}}, "", problem)
    name = string(_need(doc, "name", "", problem), "name", problem)
    note = doc.get("note")
    if note is not None:
        string(note, "note", problem)
    synthetic = doc.get("synthetic", False)
    if not isinstance(synthetic, bool):
        raise problem("synthetic", f"must be true or false, got {synthetic!r}")
    if "wall" not in doc:
        raise problem("wall", "missing section [wall]")
    if "material" not in doc:
        raise problem("material", "missing section [material] (give name = \"Al 6082-T6\" or "
                                  "E_MPa, poisson, density_t_per_mm3)")
    wall = _wall(table(doc["wall"], "wall", problem), base, problem, defaults)
    material = _material(table(doc["material"], "material", problem), problem, defaults)
    process = _process(table(doc.get("process", {}), "process", problem), base, problem, defaults)
    if not -wall.height_mm <= process.probe_y_mm <= 0:
        raise problem("process.probe_y_mm", f"{process.probe_y_mm:g} mm is not on the wall: the workpiece frame "
                                            f"runs from y = 0 (top edge) down to -{wall.height_mm:g} mm "
                                            "(wall.height_mm); a probe line below the top edge is negative")
    support = _support(table(doc.get("support", {}), "support", problem), base, wall, problem, defaults)
    from thinwall.parts.solid_spec import read_solid_spec
    solid_spec = read_solid_spec(doc, base, problem)
    measurements, warnings = _measurements(table(doc.get("measurements", {}), "measurements", problem),
                                           base, wall, process, problem)
    return Part(name=name, file=path, label=problem.label, shipped=shipped, note=note,
                synthetic=synthetic, wall_spec=wall, material=material, solid_spec=solid_spec, measurements=measurements,
                process=process, support=support, defaults=frozenset(defaults),
                warnings=tuple(warnings))


# ----------------------------------------------------------------------------- helpers

def _known(section: str) -> dict[str, str]:
    return {k: unit for k, (unit, _, _) in SCHEMA[section].items()}


def _need(section: dict, key: str, where: str, problem: Problem, why: str = ""):
    if key not in section:
        dotted = f"{where}.{key}" if where else key
        raise problem(dotted, f"missing{why}")
    return section[key]


def _get(section: dict, key: str, where: str, defaults: set):
    """Value of ``key`` or its schema default (recorded as a default)."""
    if key in section:
        return section[key]
    defaults.add(f"{where}.{key}")
    default = SCHEMA[where][key][1]
    return list(default) if isinstance(default, list) else default


def _file(value, key: str, base: Path, problem: Problem) -> Path:
    path = (base / string(value, key, problem)).resolve()
    return _tables.existing_file(path, key, problem)


# ----------------------------------------------------------------------------- [wall]

def _wall(section: dict, base: Path, problem: Problem, defaults: set) -> WallSpec:
    check_keys(section, _known("wall"), "wall", problem)
    length = positive(_need(section, "length_mm", "wall", problem), "wall.length_mm", problem, "mm",
                      metres_below=_METRES_BELOW_MM)
    height = positive(_need(section, "height_mm", "wall", problem), "wall.height_mm", problem, "mm",
                      metres_below=_METRES_BELOW_MM)
    has_t, has_geo = "thickness_mm" in section, "geometry" in section
    if has_t and has_geo:
        raise problem("wall.geometry", "give either thickness_mm or geometry, not both "
                                       "(the mesh sets the thickness)")
    if not (has_t or has_geo):
        raise problem("wall.thickness_mm", "missing (give thickness_mm or geometry)")
    thickness = geometry = None
    if has_t:
        thickness = positive(section["thickness_mm"], "wall.thickness_mm", problem, "mm",
                             metres_below=_THICKNESS_METRES_BELOW_MM)
        if thickness >= min(length, height):
            raise problem("wall.thickness_mm", f"{thickness:g} mm is not thin against the wall "
                                               f"({length:g} x {height:g} mm): a plate model does not apply")
        for key in ("scale", "offset_mm"):
            if key in section:
                raise problem(f"wall.{key}", "only applies to wall.geometry")
    else:
        geometry = _file(section["geometry"], "wall.geometry", base, problem)
        if geometry.suffix.lower() not in _MESH_SUFFIXES:
            raise problem("wall.geometry", f"file {geometry}: unknown mesh format {geometry.suffix!r}; "
                                           f"use one of {', '.join(_MESH_SUFFIXES)}")
    scale = positive(_get(section, "scale", "wall", defaults), "wall.scale", problem)
    offset = _get(section, "offset_mm", "wall", defaults)
    if not isinstance(offset, list) or len(offset) != 3:
        raise problem("wall.offset_mm", f"must be [x, y, z] in mm, got {offset!r}")
    offset = tuple(number(v, "wall.offset_mm", problem, "mm") for v in offset)
    clamped = _clamps(_get(section, "clamped", "wall", defaults), problem)
    pockets = _pockets(_get(section, "pockets", "wall", defaults), length, height, thickness,
                       geometry, problem)
    return WallSpec(length_mm=length, height_mm=height, thickness_mm=thickness, geometry=geometry,
                    scale=scale, offset_mm=offset, clamped=clamped, pockets=pockets)


def _clamps(value, problem: Problem) -> tuple[str, ...]:
    import difflib

    names = string_list(value, "wall.clamped", problem)
    for i, edge in enumerate(names):
        if edge == "top":
            raise problem(f"wall.clamped[{i}]", "the top edge (Yw = 0) is the free edge being cut; it "
                                                f"cannot be clamped (edges: {', '.join(CLAMP_EDGES)})")
        if edge not in CLAMP_EDGES:
            unused = [e for e in CLAMP_EDGES if e not in names]
            close = difflib.get_close_matches(edge.lower(), unused, n=1, cutoff=0.4)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise problem(f"wall.clamped[{i}]", f"no edge {edge!r}; edges: {', '.join(CLAMP_EDGES)} "
                                                f"(bottom: Yw = -height, left: Xw = -length, "
                                                f"right: Xw = 0){hint}")
    if len(set(names)) != len(names):
        raise problem("wall.clamped", f"an edge is listed twice: {list(names)}")
    if "bottom" not in names:
        raise problem("wall.clamped", "the models need the bottom edge clamped (Yw = -height); "
                                      f"got {list(names)}")
    return tuple(e for e in CLAMP_EDGES if e in names)


def _pockets(value, length: float, height: float, thickness: float | None, geometry,
             problem: Problem) -> tuple[PocketSpec, ...]:
    pockets = table_list(value, "wall.pockets", problem)
    if pockets and geometry is not None:
        raise problem("wall.pockets", "pockets reduce a uniform thickness_mm; with wall.geometry "
                                      "model them in the mesh")
    out = []
    for i, entry in enumerate(pockets):
        where = f"wall.pockets[{i}]"
        check_keys(entry, POCKET_KEYS, where, problem)
        for key in POCKET_KEYS:
            _need(entry, key, where, problem)
        x = pair(entry["x_mm"], f"{where}.x_mm", problem, "mm")
        y = pair(entry["y_mm"], f"{where}.y_mm", problem, "mm")
        if max(abs(v) for v in x + y) < 1 and min(length, height) > 10:
            raise problem(where, f"x_mm = {list(x)}, y_mm = {list(y)} look like metres; the part file "
                                 "takes mm")
        for key, (lo, hi), extent in (("x_mm", x, length), ("y_mm", y, height)):
            if lo < -extent or hi > 0:
                hint = (f"; workpiece coordinates are <= 0, did you mean [{-hi:g}, {-lo:g}]?"
                        if lo >= 0 else "")
                raise problem(f"{where}.{key}", f"[{lo:g}, {hi:g}] mm lies outside the wall "
                                                f"([{-extent:g}, 0] mm){hint}")
        floor = positive(entry["floor_mm"], f"{where}.floor_mm", problem, "mm",
                         metres_below=_THICKNESS_METRES_BELOW_MM)
        if floor >= thickness:
            raise problem(f"{where}.floor_mm", f"{floor:g} mm must be thinner than the wall "
                                               f"(thickness_mm = {thickness:g} mm)")
        out.append(PocketSpec(x_mm=x, y_mm=y, floor_mm=floor))
    for i, a in enumerate(out):
        for j in range(i):
            b = out[j]
            if a.x_mm[0] < b.x_mm[1] and b.x_mm[0] < a.x_mm[1] and a.y_mm[0] < b.y_mm[1] and b.y_mm[0] < a.y_mm[1]:
                raise problem(f"wall.pockets[{i}]", f"overlaps wall.pockets[{j}]")
    return tuple(out)


# ----------------------------------------------------------------------------- [material]

def material_table() -> dict[str, dict]:
    """The shipped material table (thesis Table 3.1) keyed by its full names."""
    import calibration_data

    # without pandas: reading a part file should not cost its import (start-up time, issue 20 §4)
    columns = calibration_data.load_columns("material_properties", ("material", "youngs_modulus_GPa",
                                                                    "poisson_ratio", "density_g_per_cm3"))
    source = calibration_data.table_metadata("material_properties")["source"]
    return {name: {"E_MPa": float(e) * GPA_TO_MPA, "poisson": float(nu),
                   "density_t_per_mm3": float(rho) * _G_PER_CM3_TO_T_PER_MM3, "source": source}
            for name, e, nu, rho in zip(*(columns[c].tolist() for c in columns))}


_ABBREVIATIONS = {"al": "aluminium", "aluminum": "aluminium", "ti": "titanium", "ss": "stainlesssteel",
                  "aisi": "stainlesssteel", "inox": "stainlesssteel"}


def _normalise(name: str) -> str:
    words = "".join(ch if ch.isalnum() else " " for ch in name.lower()).split()
    return "".join(_ABBREVIATIONS.get(w, w) for w in words)


def _lookup_material(name: str, problem: Problem) -> tuple[str, dict]:
    import difflib

    materials = material_table()
    wanted = _normalise(name)
    for full, values in materials.items():
        key = _normalise(full)
        # "Al 6082-T6", "6082-T6", "Ti-6Al-4V", "304" all name one row
        if wanted == key or (len(wanted) >= 3 and key.endswith(wanted)) or _normalise(full.split()[-1]) == wanted:
            return full, values
    close = difflib.get_close_matches(name, list(materials), n=1, cutoff=0.3)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise problem("material.name", f"unknown material {name!r}; the shipped table (thesis "
                                   f"Table 3.1) has {', '.join(materials)}{hint}")


def _material(section: dict, problem: Problem, defaults: set) -> MaterialSpec:
    check_keys(section, _known("material"), "material", problem)
    table_name, from_table = None, {}
    given = all(k in section for k in ("E_MPa", "poisson", "density_t_per_mm3"))
    if "name" in section and given:  # every value given: the name is only a label (need not be in the table)
        table_name = string(section["name"], "material.name", problem)
    elif "name" in section:
        table_name, from_table = _lookup_material(string(section["name"], "material.name", problem), problem)
    values = {}
    for key in ("E_MPa", "poisson", "density_t_per_mm3"):
        if key in section:
            values[key] = number(section[key], f"material.{key}", problem, SCHEMA["material"][key][0])
        elif from_table:
            values[key] = from_table[key]
        else:
            raise problem(f"material.{key}", "missing (or give material.name from the shipped table)")
    if values["E_MPa"] <= 0:
        raise problem("material.E_MPa", f"must be > 0 MPa, got {values['E_MPa']:g}")
    if values["E_MPa"] < _E_LOOKS_LIKE_GPA_BELOW_MPA:
        raise problem("material.E_MPa", f"{values['E_MPa']:g} MPa looks like GPa "
                                        f"({values['E_MPa']:g} GPa = {values['E_MPa'] * GPA_TO_MPA:g} MPa)")
    if not -1 < values["poisson"] < 0.5:
        raise problem("material.poisson", f"must lie in (-1, 0.5), got {values['poisson']:g}")
    rho = values["density_t_per_mm3"]
    if not 1e-10 < rho < 1e-7:
        raise problem("material.density_t_per_mm3",
                      f"{rho:g} t/mm^3 is not a metal's density (steel 7.9e-9, aluminium 2.7e-9); "
                      "1 g/cm^3 = 1e-9 t/mm^3")
    zeta = number(_get(section, "damping_ratio", "material", defaults), "material.damping_ratio", problem)
    if not 0 < zeta < 1:
        raise problem("material.damping_ratio", f"must lie in (0, 1) (0.02 = 2 %), got {zeta:g}")
    fe_damping = string(_get(section, "fe_damping", "material", defaults), "material.fe_damping", problem)
    if fe_damping not in FE_DAMPING:
        raise problem("material.fe_damping", f"must be one of {', '.join(FE_DAMPING)}, got {fe_damping!r}")
    return MaterialSpec(name=table_name, E_MPa=values["E_MPa"], poisson=values["poisson"],
                        density_t_per_mm3=rho, damping_ratio=zeta, fe_damping=fe_damping,
                        from_table=tuple(k for k in values if k not in section))


# ----------------------------------------------------------------------------- [process], [support]

def _process(section: dict, base: Path, problem: Problem, defaults: set) -> ProcessSpec:
    check_keys(section, _known("process"), "process", problem)
    scenario = None
    inline = {k: number(section[k], f"process.{k}", problem, u)
              for k, u in COEFFICIENT_KEYS.items() if k in section}
    if "scenario" in section:  # the part's coefficients (JSON or inline) stand in for a missing [coefficients]
        scenario = _scenario(string(section["scenario"], "process.scenario", problem), base, problem,
                             coefficients_given=bool(inline) or "coefficients" in section)
    coefficients, group = None, section.get("group")
    if group is not None and "coefficients" not in section:
        raise problem("process.group", "only applies to process.coefficients (a `thinwall fit` JSON)")
    if "coefficients" in section:
        if inline:
            raise problem("process.coefficients", f"give a coefficients JSON or inline "
                                                  f"{', '.join(inline)}, not both")
        path = _file(section["coefficients"], "process.coefficients", base, problem)
        group, inline = _fit_json(path, None if group is None else str(group), problem)
        coefficients = path
    elif inline:
        for key in ("Ktc_N_per_mm2", "Krc_N_per_mm2"):
            if key not in inline:
                raise problem(f"process.{key}", "missing (inline coefficients need at least "
                                                "Ktc_N_per_mm2 and Krc_N_per_mm2)")
    probe_y = number(_get(section, "probe_y_mm", "process", defaults), "process.probe_y_mm", problem, "mm")
    tolerance = section.get("tolerance_mm")
    if tolerance is not None:
        tolerance = positive(tolerance, "process.tolerance_mm", problem, "mm")
        if tolerance >= 1.0:  # a form tolerance of a millimetre or more is a unit slip (um for mm)
            raise problem("process.tolerance_mm", f"{tolerance:g} mm is not a form tolerance of a finished wall "
                                                  f"(in micrometres? {tolerance:g} um = {tolerance / 1000:g} mm)")
    spindle = {key: (positive(section[key], f"process.{key}", problem, unit) if key in section else None)
               for key, unit in (("spindle_power_kW", "kW"), ("spindle_torque_Nm", "N*m"))}
    return ProcessSpec(scenario=scenario, coefficients=coefficients, group=group,
                       inline_coefficients=tuple(inline.items()) if inline else None,
                       probe_y_mm=probe_y, tolerance_mm=tolerance, **spindle)


def _scenario(text: str, base: Path, problem: Problem, *, coefficients_given: bool = False):
    """A shipped scenario name, or a TOML file relative to the part; checked by loading it.

    With ``coefficients_given`` (the part supplies them) the file may lack [coefficients].
    """
    from forcecoef.scenario import SCENARIO_NAMES, load_scenario

    if text in SCENARIO_NAMES:
        target = text
    else:
        target = (base / text).resolve()
        if target.suffix.lower() != ".toml" or not target.is_file():
            raise problem("process.scenario", f"{text!r} is neither a shipped scenario "
                                              f"({', '.join(SCENARIO_NAMES)}) nor a TOML file "
                                              f"({target} does not exist)")
    try:
        load_scenario(target, coefficients_optional=coefficients_given)
    except ThinwallError as exc:
        raise problem("process.scenario", str(exc)) from None
    return target


def read_fit_coefficients(path, group: str | None = None, *, option: str = "--coefficients"):
    """One group of a ``thinwall fit --out`` coefficients.json as ``forcecoef.CuttingCoefficients``.

    The same reader the part file's ``[process] coefficients`` uses; errors are one line naming
    ``option``, the file and the group.

    Returns
    -------
    group : str
    coefficients : forcecoef.model.CuttingCoefficients
    """
    from forcecoef.model import CuttingCoefficients

    path = Path(path)
    if not path.is_file():
        raise InputFileError(f"{option}: {path}: no such file")
    try:
        name, values = _fit_json(path, group, Problem(option))
    except InputFileError as exc:  # the part file's key names become the command's options
        raise InputFileError(str(exc).replace(f"{option}: process.group", "--group")
                             .replace("process.group", "--group")) from None
    return name, CuttingCoefficients(**{key.split("_")[0].lower(): value for key, value in values.items()})


def _fit_json(path: Path, group: str | None, problem: Problem) -> tuple[str, dict]:
    """Pick one group of a ``thinwall fit --out`` coefficients.json."""
    where = f"process.coefficients ({path})"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise problem(where, f"not valid JSON: {exc}") from None
    # today's `thinwall fit --out` writes {"results": [{"group", "Ktc_N_per_mm2", ...}]}; older files
    # {"groups": [{"group", "Ktc", ...}]}
    groups = None
    if isinstance(doc, dict):
        groups = doc.get("results", doc.get("groups"))
    if not isinstance(groups, list) or not groups or not all(isinstance(g, dict) for g in groups):
        raise problem(where, "expected the coefficients.json of `thinwall fit --out` "
                             "({\"results\": [{\"group\": ..., \"Ktc_N_per_mm2\": ...}]})")
    inputs = doc.get("inputs") if isinstance(doc.get("inputs"), dict) else {}
    if inputs.get("model") == "kienzle" or any(g.get("model") == "kienzle" for g in groups):
        # K1 h^-m is not Kc h + Ke: reading its keys as the linear coefficients would be wrong
        raise problem(where, "holds Kienzle coefficients (thinwall fit --model kienzle), but the "
                             "force, SLE and controller models use the linear edge-force model; "
                             "refit with --model linear")
    names = [str(g.get("group")) for g in groups]
    if group is None:
        if len(groups) > 1:
            raise problem("process.group", f"{path.name} holds groups {', '.join(names)}: say which "
                                           "one with process.group")
        chosen = groups[0]
    elif group in names:
        chosen = groups[names.index(group)]
    else:
        raise problem("process.group", f"no group {group!r} in {path}; groups: {', '.join(names)}")
    values = {}
    for key, unit in COEFFICIENT_KEYS.items():
        short = key.split("_")[0]
        value = chosen.get(key, chosen.get(short))
        if value is None and short in ("Kac", "Kae", "Kte", "Kre"):
            value = 0.0
        values[key] = number(value, f"process.coefficients ({path}) group {names[groups.index(chosen)]} {short}",
                             problem, unit)
    return names[groups.index(chosen)], values


def _support(section: dict, base: Path, wall: WallSpec, problem: Problem, defaults: set) -> SupportSpec:
    from stiffness.paths import available_paths

    check_keys(section, _known("support"), "support", problem)
    limit = positive(_get(section, "force_limit_N", "support", defaults), "support.force_limit_N", problem, "N")
    paths = []
    for i, entry in enumerate(string_list(_get(section, "paths", "support", defaults), "support.paths", problem)):
        key = f"support.paths[{i}]"
        if entry in available_paths():
            paths.append(entry)
        elif entry.lower().endswith(".csv"):
            target = (base / entry).resolve()
            _tables.path_polyline(target, key, problem, wall.length_mm, wall.height_mm)
            paths.append(target)
        else:
            raise problem(key, f"{entry!r} is neither a named path ({', '.join(available_paths())}) "
                               "nor a CSV polyline (x_mm,y_mm)")
    contact = section.get("contact_stiffness_N_per_mm")
    if contact is not None:
        contact = positive(contact, "support.contact_stiffness_N_per_mm", problem, "N/mm")
    damping = section.get("contact_damping_Ns_per_mm")
    if damping is not None:
        damping = number(damping, "support.contact_damping_Ns_per_mm", problem, "N*s/mm")
        if damping < 0:
            raise problem("support.contact_damping_Ns_per_mm", f"must be >= 0 N*s/mm, got {damping:g}")
    gains = _gains(section.get("gains"), problem)
    from stiffness.contact import CONTROL_MODES, available_support_heads

    head = section.get("head")
    if head is not None:
        head = string(head, "support.head", problem)
        if head not in available_support_heads():
            raise problem("support.head", f"no support head {head!r}; shipped: {', '.join(available_support_heads())}")
    robot = section.get("robot_stiffness_N_per_mm")
    if robot is not None:
        robot = positive(robot, "support.robot_stiffness_N_per_mm", problem, "N/mm")
    control = string(_get(section, "control", "support", defaults), "support.control", problem)
    if control not in CONTROL_MODES:
        raise problem("support.control", f"must be one of {', '.join(CONTROL_MODES)}, got {control!r}")
    return SupportSpec(force_limit_N=limit, paths=tuple(paths), contact_stiffness_N_per_mm=contact,
                       contact_damping_Ns_per_mm=damping, gains=gains, head=head, robot_stiffness_N_per_mm=robot,
                       control=control)


def _gains(table, problem: Problem) -> tuple:
    """``[support] gains = {tcm = {kp, ki, kd}}``: finite numbers for feedback controllers."""
    import math

    from controllers.registry import available_controllers, controller_spec

    if table is None:
        return ()
    if not isinstance(table, dict) or not table:
        raise problem("support.gains", "expected a table of controllers, e.g. {tcm = {kp = -0.192, ki = -38.3}}")
    out = []
    for name, entry in table.items():
        key = f"support.gains.{name}"
        if name not in available_controllers():
            raise problem(key, f"no controller {name!r}; known: {', '.join(available_controllers())}")
        if not controller_spec(name).has_feedback:
            raise problem(key, f"controller {name!r} has no feedback loop, so no gains")
        if not isinstance(entry, dict):
            raise problem(key, "expected {kp = ..., ki = ..., kd = ...}")
        check_keys(entry, {"kp": "", "ki": "", "kd": ""}, key, problem)
        values = []
        for gain in ("kp", "ki", "kd"):
            value = entry.get(gain, 0.0)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise problem(f"{key}.{gain}", f"must be a finite number, got {value!r}")
            values.append(float(value))
        out.append((name, *values))
    return tuple(out)


# ----------------------------------------------------------------------------- [measurements]

def _measurements(section: dict, base: Path, wall: WallSpec, process: ProcessSpec,
                  problem: Problem) -> tuple[Measurements, list[str]]:
    check_keys(section, _known("measurements"), "measurements", problem)
    L, H = wall.length_mm, wall.height_mm
    warnings = []
    stiffness = frf = sle = None
    tables = {}
    if "stiffness" in section:
        stiffness = (base / string(section["stiffness"], "measurements.stiffness", problem)).resolve()
        tables["stiffness"] = _tables.stiffness_points(stiffness, "measurements.stiffness", problem, L, H)
    if "frf" in section and "modes" in section:
        raise problem("measurements.modes", "give measured FRFs (measurements.frf) or inline modes, not both")
    if "frf" in section:
        frf = (base / string(section["frf"], "measurements.frf", problem)).resolve()
        tables["frf"] = _tables.frf_index(frf, "measurements.frf", problem, L, H)
    modes = _modes(section["modes"], wall, problem) if "modes" in section else ()
    if "sle" in section:
        sle = (base / string(section["sle"], "measurements.sle", problem)).resolve()
        frame = _tables.sle_table(sle, "measurements.sle", problem, L, H, process.probe_y_mm)
        tables["sle"] = frame
        thickness = wall.thickness_mm if wall.thickness_mm is not None else math.inf
        biggest = float(frame["sle_mm"].abs().max())
        if biggest > thickness:  # a form error deeper than the wall is a unit slip, not a measurement
            raise problem("measurements.sle", f"({sle}): column 'sle_mm' reaches {biggest:g} mm, more than the "
                                              f"wall's thickness_mm = {thickness:g} mm; are the values in um? "
                                              f"({biggest:g} um = {biggest / 1000:g} mm)")
        if biggest > 1.0:
            warnings.append(f"measurements.sle ({sle}): form errors up to {biggest:g} mm; "
                            "are they in um? the column is sle_mm")
        if frame["support_force_N"].nunique() < 3:
            warnings.append(f"measurements.sle: {frame['support_force_N'].nunique()} support force(s); "
                            "leave-one-force-out scoring needs at least 3")
    position = []
    if "position_error" in section:
        cases = _position_cases()
        for i, entry in enumerate(string_list(section["position_error"], "measurements.position_error", problem)):
            key = f"measurements.position_error[{i}]"
            if entry in cases:
                position.append(entry)
            elif entry.lower().endswith(".csv"):
                target = (base / entry).resolve()
                tables[f"position_error:{target}"] = _tables.position_error_table(target, key, problem, L)
                position.append(target)
            else:
                raise problem(key, f"{entry!r} is neither a named case ({', '.join(cases)}) nor a "
                                   "CSV file x_mm,error_mm")
    tool_frf = cuts = None
    if "tool_frf" in section:
        tool_frf = (base / string(section["tool_frf"], "measurements.tool_frf", problem)).resolve()
        if not tool_frf.is_file():
            raise problem("measurements.tool_frf", f"{tool_frf}: no such file")
    if "cuts" in section:
        cuts = (base / string(section["cuts"], "measurements.cuts", problem)).resolve()
        from stability.cuts import read_cuts
        from thinwall_base.errors import InputFileError

        try:
            tables["cuts"] = read_cuts(cuts)
        except InputFileError as exc:
            raise problem("measurements.cuts", str(exc)) from None
    supported = _frf_supported(section.get("frf_supported"), base, wall, problem) if "frf_supported" in section \
        else ()
    return Measurements(stiffness=stiffness, frf=frf, modes=modes, sle=sle, tool_frf=tool_frf, cuts=cuts,
                        frf_supported=supported,
                        position_error=tuple(position), tables=tables), warnings


def _frf_supported(entries, base: Path, wall: WallSpec, problem: Problem) -> tuple:
    """``frf_supported = [{force_N, file, x_mm, y_mm}]``: tap tests with the head in contact."""
    from thinwall.parts._tables import check_frf_csv, check_uff58, existing_file

    if not isinstance(entries, list) or not entries:
        raise problem("measurements.frf_supported", "expected a list of tables [{force_N, file, x_mm, y_mm}]")
    out = []
    for i, entry in enumerate(entries):
        key = f"measurements.frf_supported[{i}]"
        if not isinstance(entry, dict):
            raise problem(key, "expected a table {force_N, file, x_mm, y_mm}")
        check_keys(entry, {"force_N": "N", "file": "", "x_mm": "mm", "y_mm": "mm"}, key, problem)
        for name in ("force_N", "file", "x_mm", "y_mm"):
            if name not in entry:
                raise problem(f"{key}.{name}", "missing (each supported tap test needs force_N, file, x_mm, y_mm)")
        force = positive(entry["force_N"], f"{key}.force_N", problem, "N")
        x = number(entry["x_mm"], f"{key}.x_mm", problem, "mm")
        y = number(entry["y_mm"], f"{key}.y_mm", problem, "mm")
        if not (-wall.length_mm <= x <= 0 and -wall.height_mm <= y <= 0):
            raise problem(key, f"({x:g}, {y:g}) mm is off the wall (Xw 0 .. {-wall.length_mm:g}, "
                               f"Yw 0 .. {-wall.height_mm:g} mm)")
        target = (base / string(entry["file"], f"{key}.file", problem)).resolve()
        existing_file(target, f"{key}.file", problem)
        if target.suffix.lower() == ".csv":
            check_frf_csv(target, f"{key}.file", problem)
        elif target.suffix.lower() in (".uff", ".unv"):
            check_uff58(target, f"{key}.file", problem)
        else:
            raise problem(f"{key}.file", f"file {target}: unknown FRF format {target.suffix!r}; use .csv or .uff")
        out.append((force, target, x, y))
    return tuple(out)


def _position_cases() -> list[str]:
    import calibration_data

    params, _ = calibration_data.load_parameters("position_error_cases")
    return list(params)


def _modes(value, wall: WallSpec, problem: Problem) -> tuple[ModeSpec, ...]:
    out = []
    for i, entry in enumerate(table_list(value, "measurements.modes", problem)):
        where = f"measurements.modes[{i}]"
        check_keys(entry, MODE_KEYS, where, problem)
        for key in MODE_KEYS:
            _need(entry, key, where, problem)
        x = number(entry["x_mm"], f"{where}.x_mm", problem, "mm")
        y = number(entry["y_mm"], f"{where}.y_mm", problem, "mm")
        _tables.check_on_wall([x], [y], where, problem, wall.length_mm, wall.height_mm)
        fn = positive(entry["fn_Hz"], f"{where}.fn_Hz", problem, "Hz")
        zeta = number(entry["damping_ratio"], f"{where}.damping_ratio", problem)
        if not 0 < zeta < 1:
            raise problem(f"{where}.damping_ratio", f"must lie in (0, 1) (0.02 = 2 %), got {zeta:g}")
        k = positive(entry["stiffness_N_per_mm"], f"{where}.stiffness_N_per_mm", problem, "N/mm")
        out.append(ModeSpec(x_mm=x, y_mm=y, fn_Hz=fn, damping_ratio=zeta, stiffness_N_per_mm=k))
    if not out:
        raise problem("measurements.modes", "an empty list; give at least one mode or leave the key out")
    return tuple(out)
