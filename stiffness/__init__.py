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

from stiffness.beam import (BeamModel, BeamStiffnessMap, beam_height_profile, beam_map,
                            beam_static_compliance)
from stiffness.calibrated import (CalibratedStiffnessMap, CalibrationResult, calibrate_plate,
                                  calibrated_map)
from stiffness.frf import ModalFRF
from stiffness.frf_measured import MeasuredFRF, read_frf, read_frf_points, write_frf_csv, write_frf_uff
from stiffness.maps import CLAMP_EDGES, ScaledStiffnessMap, StiffnessMap, Wall
from stiffness.measured import MeasuredStiffnessMap, measured_map, measured_points
from stiffness.modal import ModalBasis, modal_analysis, point_frf
from stiffness.modal_fit import ModalFit, fit_modal
from stiffness.modal_interp import interpolate_modal
from stiffness.paths import ToolPath, available_paths, path_by_name
from stiffness.plate import PlateModel, PlateStiffnessMap, edge_line_stiffness, plate_map, top_edge_line_stiffness
from stiffness.registry import available_maps, build_map
from stiffness.separable import (SeparableStiffnessMap, path_mean_stiffness, path_means,
                                 separable_map)
from stiffness.thickness import Pocket, ThicknessField, pocketed_thickness, uniform_thickness

__all__ = ["Wall", "CLAMP_EDGES", "Pocket", "pocketed_thickness", "edge_line_stiffness", "StiffnessMap", "ScaledStiffnessMap", "ModalFRF", "ToolPath", "path_by_name",
           "available_paths", "build_map", "available_maps",
           "MeasuredStiffnessMap", "measured_map", "measured_points",
           "BeamModel", "BeamStiffnessMap", "beam_map", "beam_static_compliance", "beam_height_profile",
           "SeparableStiffnessMap", "separable_map", "path_mean_stiffness", "path_means",
           "PlateModel", "PlateStiffnessMap", "plate_map", "top_edge_line_stiffness",
           "CalibratedStiffnessMap", "CalibrationResult", "calibrate_plate", "calibrated_map",
           "ModalBasis", "modal_analysis", "point_frf", "ThicknessField", "uniform_thickness",
           "MeasuredFRF", "read_frf", "read_frf_points", "write_frf_csv", "write_frf_uff", "ModalFit", "fit_modal",
           "interpolate_modal"]
