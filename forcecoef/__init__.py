"""Cutting forces of end milling and cutting-force coefficients from dynamometer files."""

from forcecoef.model import (Cut, CuttingCoefficients, ForceHistory, Tool, average_force_matrices,
                             average_forces, cutting_forces, helix_sign, immersion_angles,
                             simulate_forces)

__all__ = ["Tool", "Cut", "CuttingCoefficients", "ForceHistory", "cutting_forces", "simulate_forces",
           "average_forces", "average_force_matrices", "immersion_angles", "helix_sign"]
