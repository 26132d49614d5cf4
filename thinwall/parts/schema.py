"""The part-file schema: every key, its unit, its default and which models use it.

One table drives the loader's unknown-key checks, ``Part.describe()`` and
``thinwall part check``. A default of :data:`REQUIRED` means the key must be
given (or, for the material, come from ``material.name``); ``None`` means the
key is optional and nothing stands in for it.
"""

from __future__ import annotations

__all__ = ["SCHEMA", "REQUIRED", "POCKET_KEYS", "MODE_KEYS", "COEFFICIENT_KEYS", "CLAMP_EDGES",
           "USED_BY", "NOT_YET_USED"]

REQUIRED = object()

#: Edges that can be clamped, workpiece frame (bottom: Yw = -height; left: Xw = -length; right: Xw = 0).
CLAMP_EDGES = ("bottom", "left", "right")

#: Inline cutting coefficients of [process] (units as in calibration_data and `thinwall fit`).
COEFFICIENT_KEYS = {"Ktc_N_per_mm2": "N/mm^2", "Krc_N_per_mm2": "N/mm^2", "Kac_N_per_mm2": "N/mm^2",
                    "Kte_N_per_mm": "N/mm", "Kre_N_per_mm": "N/mm", "Kae_N_per_mm": "N/mm"}

#: section -> {key: (unit, default, description)}; section "" is the top level.
SCHEMA: dict[str, dict[str, tuple[str, object, str]]] = {
    "": {
        "name": ("", REQUIRED, "name of the part (free text)"),
        "note": ("", None, "free-text note (where the data come from)"),
        "synthetic": ("", False, "true if the measurements are synthetic (made by a script)"),
    },
    "wall": {
        "length_mm": ("mm", REQUIRED, "length along Xw (0 .. -length)"),
        "height_mm": ("mm", REQUIRED, "height along Yw (0 = free top edge .. -height)"),
        "thickness_mm": ("mm", None, "uniform thickness (or geometry)"),
        "geometry": ("", None, "mesh file (STL, OBJ, PLY) of the wall; instead of thickness_mm"),
        "scale": ("", 1.0, "factor from mesh units to mm (1000 for a mesh in metres)"),
        "offset_mm": ("mm", [0.0, 0.0, 0.0], "translation placing the scaled mesh in the workpiece frame"),
        "pockets": ("", [], "thickness reduced from the back face: [{x_mm, y_mm, floor_mm}]"),
        "clamped": ("", ["bottom"], "clamped edges, any of bottom, left, right"),
    },
    "material": {
        "name": ("", None, "a material of the shipped table (thesis Table 3.1)"),
        "E_MPa": ("MPa", REQUIRED, "Young's modulus"),
        "poisson": ("1", REQUIRED, "Poisson's ratio"),
        "density_t_per_mm3": ("t/mm^3", REQUIRED, "density (2.70 g/cm^3 = 2.70e-9 t/mm^3)"),
        "damping_ratio": ("1", 0.02, "modal damping ratio of the FE FRFs, every mode"),
        "fe_damping": ("", "modal", "FE FRF damping: modal (damping_ratio for every mode) or rayleigh "
                                    "(the thesis beam's alpha = 1 1/s, beta = 2e-5 s; 5-20 % on plate modes)"),
    },
    "measurements": {
        "stiffness": ("", None, "probe points CSV: x_mm,y_mm,stiffness_N_per_mm (or force_N,displacement_mm)"),
        "frf": ("", None, "tap tests CSV: x_mm,y_mm,file (one FRF per point, UFF58 or CSV)"),
        "modes": ("", None, "inline single modes: [{x_mm, y_mm, fn_Hz, damping_ratio, stiffness_N_per_mm}]"),
        "sle": ("", None, "measured form error CSV: x_mm,support_force_N,sle_mm (optional y_mm)"),
        "position_error": ("", None, "robot position error: CSV x_mm,error_mm or case0/case1/case2 (list allowed)"),
        "tool_frf": ("", None, "tap test of the tool tip (UFF58 or FRF CSV): its receptance adds to the wall's"),
        "cuts": ("", None, "cuts already made, CSV rpm,axial_depth_mm,radial_depth_mm,result (stable|chatter), "
                           "optional chatter_frequency_Hz, x_mm, y_mm: `thinwall lobes learn`"),
        "frf_supported": ("", None, "tap tests with the head in contact: [{force_N, file, x_mm, y_mm}] (UFF58 or "
                                    "CSV, at a tapped point of measurements.frf or with the FE wall)"),
    },
    "process": {
        "scenario": ("", None, "tool and cut: a shipped scenario name or a TOML file"),
        "coefficients": ("", None, "coefficients JSON written by `thinwall fit --out`"),
        "group": ("", None, "group of the coefficients JSON to use"),
        **{k: (u, None, "inline cutting coefficient") for k, u in COEFFICIENT_KEYS.items()},
        "probe_y_mm": ("mm", -6.0, "line (Yw) on which the form error is measured"),
        "tolerance_mm": ("mm", None, "form tolerance of the finished wall (|SLE|): the report's speed windows"),
        "spindle_power_kW": ("kW", None, "spindle power: a depth limit over speed on the lobe chart"),
        "spindle_torque_Nm": ("N*m", None, "spindle torque: a depth limit on the lobe chart"),
    },
    "geometry": {
        "file": ("", None, "STEP/IGES or STL/PLY/OBJ file of the 3-D part (the solid model's geometry)"),
        "scale": ("", 1.0, "factor from file units to mm (1000 for metres, 25.4 for inches)"),
        "offset_mm": ("mm", [0.0, 0.0, 0.0], "translation after scaling and rotating"),
        "rotation_deg": ("deg", [0.0, 0.0, 0.0], "rotations about x, then y, then z of the workpiece frame"),
        "box": ("", [], "[[geometry.box]] corners_mm = [[x0, y0, z0], [x1, y1, z1]]: the part is their union"),
        "cut": ("", [], "[[geometry.cut]] corners_mm = [[x0, y0, z0], [x1, y1, z1]]: removed from the union"),
        "write": ("", None, "also write the built solid to this .step or .stl file (parametric parts)"),
    },
    "clamp": {
        "plane": ("", None, "x | y | z: every boundary face on the plane plane = at_mm is fixed"),
        "at_mm": ("mm", None, "position of the clamp plane"),
        "box_mm": ("mm", None, "or: every boundary face inside this box [[x0, y0, z0], [x1, y1, z1]]"),
    },
    "machined": {
        "normal": ("", [0.0, 0.0, 1.0], "outward normal of the face the tool finishes (the solid map's face)"),
    },
    "pocket": {
        "length_mm": ("mm", None, "pocket-milling parts (thinwall pocket): overall length of the L-profile"),
        "width_mm": ("mm", None, "overall width of the L-profile"),
        "height_mm": ("mm", None, "overall height of the L-profile (its standing leg)"),
        "pocket_length_mm": ("mm", None, "pocket length (along x)"),
        "pocket_width_mm": ("mm", None, "pocket width (along y)"),
        "pocket_depth_mm": ("mm", None, "pocket depth"),
        "floor_mm": ("mm", None, "floor thickness"),
        "wall_mm": ("mm", None, "side-wall and rib thickness"),
        "columns": ("1", 4, "pockets per row along x"),
        "rows": ("1", 2, "rows of pockets along y"),
        "pad_size_mm": ("mm", 40.0, "side of the square rubber support pad under the floor being cut"),
        "pad_stiffness_N_per_mm3": ("N/mm^3", 0.88, "pad stiffness per unit area (spring bed)"),
        "pad_damping_Ns_per_mm3": ("N*s/mm^3", 2.1e-5, "pad damping per unit area"),
        "support_force_N": ("N", 60.0, "force the pad is pressed with"),
        "element_mm": ("mm", 12.0, "in-plane element edge of the pocket solid"),
    },
    "support": {
        "force_limit_N": ("N", 350.0, "support-force limit (the thesis's ball caster: 350 N)"),
        "paths": ("", ["straight"], "named paths or CSV polylines x_mm,y_mm"),
        "contact_stiffness_N_per_mm": ("N/mm", None, "stiffness of the support contact"),
        "contact_damping_Ns_per_mm": ("N*s/mm", None, "damping of the support contact"),
        "head": ("", None, "a shipped support head (rubber_roller, rubber_pad, ball_caster_acetal, "
                           "ball_caster_steel): its contact law and numbers where contact_* are not given"),
        "robot_stiffness_N_per_mm": ("N/mm", None, "the robot's own stiffness, in series with the contact "
                                                   "(absent: rigid)"),
        "control": ("", "force", "what the robot holds: force (at 0 Hz the head adds no stiffness, the mean "
                                 "contact force is the support force) or position (the head is a spring)"),
        "gains": ("", None, "PID gains per controller, e.g. {tcm = {kp = -0.192, ki = -38.3, kd = 0.0}} "
                            "(units of thinwall control --kp/--ki/--kd)"),
    },
}

POCKET_KEYS = {"x_mm": "mm", "y_mm": "mm", "floor_mm": "mm"}
MODE_KEYS = {"x_mm": "mm", "y_mm": "mm", "fn_Hz": "Hz", "damping_ratio": "1", "stiffness_N_per_mm": "N/mm"}

#: Which commands use each section; sections in NOT_YET_USED are validated only.
USED_BY = {
    "wall": "stiffness, frf, geometry",
    "material": "stiffness, frf",
    "material.density_t_per_mm3": "frf (FE modes)",
    "material.damping_ratio": "frf (FE modes)",
    "material.fe_damping": "frf (FE modes)",
    "measurements.stiffness": "stiffness (point models)",
    "measurements.frf": "frf --measured",
    "measurements.modes": "frf (single modes)",
    "measurements.sle": "sle benchmark, report",
    "measurements.position_error": "control",
    "measurements.tool_frf": "lobes (relative tool-wall FRF)",
    "measurements.cuts": "lobes learn (Bayesian lobes)",
    "process.spindle_power_kW": "lobes (spindle limit, recommendation)",
    "process.spindle_torque_Nm": "lobes (spindle limit, recommendation)",
    "process": "forces, sle, control, lobes, report",
    "process.probe_y_mm": "sle, control (straight path)",
    "support": "control, lobes, report",
    "geometry": "stiffness/frf --model solid, part show",
    "clamp": "stiffness/frf --model solid",
    "machined": "stiffness/frf --model solid",
    "process.tolerance_mm": "lobes, report (speed windows)",
    "support.contact_stiffness_N_per_mm": "lobes, report (support coupling)",
    "support.contact_damping_Ns_per_mm": "lobes, report (support coupling)",
    "support.gains": "control (gains of the part's loop)",
    "pocket": "pocket (floor and wall stiffness, form error, cycle time of pocketed L-profiles)",
    "support.head": "lobes, sle, report (support coupling)",
    "support.robot_stiffness_N_per_mm": "lobes --sle-depth, sle, report (coupled SLE)",
    "support.control": "lobes --sle-depth, sle, report (coupled SLE)",
    "measurements.frf_supported": "lobes, report (contact identified from supported tap tests)",
}
#: Sections checked but read by no command (none today).
NOT_YET_USED: tuple[str, ...] = ()
