"""Chatter stability of milling a thin wall: zero-order and discretization lobes, support coupling.

Rung 3 of the import ladder (beside ``sle_models``): uses ``forcecoef`` for the
cut and coefficients and ``stiffness`` for the wall's modal FRFs.
"""

from stability.dynamics import WallDynamics, coupled_receptance
from stability.process import CuttingProcess, process_from_scenario

__all__ = ["CuttingProcess", "process_from_scenario", "WallDynamics", "coupled_receptance"]
