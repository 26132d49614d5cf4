"""Static-stiffness maps and FRFs of the thin wall (beam, plate, measured, separable, calibrated)."""

from stiffness.frf import ModalFRF
from stiffness.maps import ScaledStiffnessMap, StiffnessMap, Wall
from stiffness.paths import ToolPath, available_paths, path_by_name

__all__ = ["Wall", "StiffnessMap", "ScaledStiffnessMap", "ModalFRF", "ToolPath", "path_by_name",
           "available_paths"]
