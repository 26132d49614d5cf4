"""Static-stiffness maps and FRFs of the thin wall (beam, plate, measured, separable, calibrated).

Build any model by name with :func:`build_map` (``available_maps()`` lists the
names); every model is a :class:`StiffnessMap` answering k(x, y) [N/mm] in
the workpiece frame [mm]. ``point_frf`` gives the receptance FRF of the beam
and plate models; measured FRFs are read with :func:`read_frf` (UFF 58, CSV),
fitted with :func:`fit_modal` and interpolated between tapped points with
:func:`interpolate_modal`. Geometry (trimesh: T-profile mesh, thickness fields from
meshes, coloured map meshes) lives in :mod:`stiffness.geometry`, imported on
use because trimesh is slow to import. :mod:`stiffness.solid` is an
independent 3-D solid FE model of the wall, the reference the plate is
checked against (not a default model).

Any wall: ``Wall(length_mm=..., height_mm=..., thickness_mm=..., clamped=("bottom", "left"))``;
pockets through :func:`pocketed_thickness`; every map refuses points off the wall or
in metres and reports points in the near-clamp band with ``warnings_for``.
"""

# Names are imported from their modules on first use (PEP 562): ``import stiffness.paths`` or a
# CLI command that needs one map must not pay for scipy.optimize, the beam and the FRF readers.
_EXPORTS = {
    "BeamModel": "stiffness.beam",
    "BeamStiffnessMap": "stiffness.beam",
    "beam_height_profile": "stiffness.beam",
    "beam_map": "stiffness.beam",
    "beam_static_compliance": "stiffness.beam",
    "CalibratedStiffnessMap": "stiffness.calibrated",
    "CalibrationResult": "stiffness.calibrated",
    "calibrate_plate": "stiffness.calibrated",
    "calibrated_map": "stiffness.calibrated",
    "ModalFRF": "stiffness.frf",
    "MeasuredFRF": "stiffness.frf_measured",
    "read_frf": "stiffness.frf_measured",
    "read_frf_points": "stiffness.frf_measured",
    "write_frf_csv": "stiffness.frf_measured",
    "write_frf_uff": "stiffness.frf_measured",
    "CLAMP_EDGES": "stiffness.maps",
    "ScaledStiffnessMap": "stiffness.maps",
    "StiffnessMap": "stiffness.maps",
    "Wall": "stiffness.maps",
    "MeasuredStiffnessMap": "stiffness.measured",
    "measured_map": "stiffness.measured",
    "measured_points": "stiffness.measured",
    "ModalBasis": "stiffness.modal",
    "modal_analysis": "stiffness.modal",
    "point_frf": "stiffness.modal",
    "ModalFit": "stiffness.modal_fit",
    "fit_modal": "stiffness.modal_fit",
    "interpolate_modal": "stiffness.modal_interp",
    "ToolPath": "stiffness.paths",
    "available_paths": "stiffness.paths",
    "path_by_name": "stiffness.paths",
    "PlateModel": "stiffness.plate",
    "PlateStiffnessMap": "stiffness.plate",
    "edge_line_stiffness": "stiffness.plate",
    "plate_map": "stiffness.plate",
    "top_edge_line_stiffness": "stiffness.plate",
    "available_maps": "stiffness.registry",
    "build_map": "stiffness.registry",
    "SeparableStiffnessMap": "stiffness.separable",
    "path_mean_stiffness": "stiffness.separable",
    "path_means": "stiffness.separable",
    "separable_map": "stiffness.separable",
    "Pocket": "stiffness.thickness",
    "ThicknessField": "stiffness.thickness",
    "pocketed_thickness": "stiffness.thickness",
    "uniform_thickness": "stiffness.thickness",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'stiffness' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
