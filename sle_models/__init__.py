"""Surface-location-error (form error) models of a supported thin wall."""

from sle_models.coupling import DeflectedDepth, solve_deflected_depth

__all__ = ["DeflectedDepth", "solve_deflected_depth"]
