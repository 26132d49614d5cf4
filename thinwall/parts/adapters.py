"""The one place where a :class:`~thinwall.parts.part.Part` becomes model objects.

Each function builds one object of :mod:`stiffness` or :mod:`forcecoef` from
the checked part: the wall (size, material, clamped edges, FE damping), its
thickness field (uniform, pockets, or a mesh placed with scale/offset), the
probe points for calibration and the measured FRFs.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path
from typing import NamedTuple

from thinwall_base.errors import InputFileError

__all__ = ["FRFMeasurement", "build_wall", "build_thickness", "build_frfs", "calibration_inputs",
           "probe_point_arrays", "build_scenario"]


class FRFMeasurement(NamedTuple):
    """One measured (or inline single-mode) FRF at a tapped point."""

    x_mm: float
    y_mm: float
    source: str          #: the FRF file, or "measurements.modes[i]"
    frf: object          #: a ``stiffness.MeasuredFRF``, or a ``stiffness.ModalFRF`` for an inline mode


def build_wall(part):
    """``stiffness.Wall`` with the part's size, material, clamped edges and FE damping.

    A part with a mesh gets the mesh's largest thickness as the nominal one
    (the thickness field carries the real distribution). [mm]
    """
    from stiffness import Wall

    spec, m = part.wall_spec, part.material
    kwargs = dict(length_mm=spec.length_mm, height_mm=spec.height_mm,
                  youngs_modulus_MPa=m.E_MPa, poisson_ratio=m.poisson,
                  density_t_per_mm3=m.density_t_per_mm3, clamped=spec.clamped,
                  damping_ratio=m.damping_ratio, fe_damping=m.fe_damping)
    if spec.thickness_mm is not None:
        kwargs["thickness_mm"] = spec.thickness_mm
    else:
        kwargs["thickness_mm"] = _mesh_field(part, Wall(**{**kwargs, "thickness_mm": 1.0})).max_mm
    return Wall(**kwargs)


def build_thickness(part):
    """The part's ``stiffness.ThicknessField``: uniform, pocketed, or ray-cast from its mesh."""
    from stiffness import Pocket, pocketed_thickness, uniform_thickness

    spec = part.wall_spec
    wall = build_wall(part)
    if spec.geometry is not None:
        return _mesh_field(part, wall)
    if not spec.pockets:
        return uniform_thickness(wall)
    return pocketed_thickness(wall, [Pocket(x_mm=p.x_mm, y_mm=p.y_mm, floor_mm=p.floor_mm) for p in spec.pockets])


def _mesh_field(part, wall):
    spec = part.wall_spec
    stat = spec.geometry.stat()
    return _cached_mesh_field(spec.geometry, stat.st_mtime_ns, spec.scale, spec.offset_mm, wall)


@functools.lru_cache(maxsize=4)
def _cached_mesh_field(path: Path, _mtime_ns: int, scale: float, offset_mm: tuple, wall):
    from stiffness.geometry import load_mesh, thickness_field_from_mesh

    return thickness_field_from_mesh(load_mesh(path), wall, name=str(path), scale=scale, offset_mm=offset_mm)


def build_frfs(part, *, fmin_Hz: float | None = None, coherence_min: float | None = 0.8) -> list[FRFMeasurement]:
    """Measured FRFs (one per tapped point) or the inline single modes.

    Parameters
    ----------
    part : Part
        The part. [-]
    fmin_Hz : float or None
        Lowest valid frequency of the measured FRFs, passed to ``stiffness.read_frf``. [Hz]
    coherence_min : float or None
        Points of lower coherence are trimmed (``stiffness.read_frf``; None keeps all). [-]

    Returns
    -------
    list of FRFMeasurement
    """
    import stiffness

    meas = part.measurements
    if meas.modes:
        return [FRFMeasurement(m.x_mm, m.y_mm, f"measurements.modes[{i}]",
                               stiffness.ModalFRF(natural_frequency_Hz=[m.fn_Hz],
                                                  damping_ratio=[m.damping_ratio],
                                                  modal_compliance_mm_per_N=[1.0 / m.stiffness_N_per_mm],
                                                  x_mm=m.x_mm, y_mm=m.y_mm))
                for i, m in enumerate(meas.modes)]
    if meas.frf is None:
        raise InputFileError(f"{part.label}: measurements.frf: not given in this part file "
                             "(give an FRF index CSV or inline measurements.modes)")
    index = part.frf_index()
    return [FRFMeasurement(float(row.x_mm), float(row.y_mm), str(row.file),
                           stiffness.read_frf(row.file, fmin_Hz=fmin_Hz, coherence_min=coherence_min)
                           .at_point(row.x_mm, row.y_mm))
            for row in index.itertuples(index=False)]


def probe_point_arrays(part):
    """The part's probe points as ``(x_mm, y_mm, stiffness_N_per_mm)`` arrays (``build_map(points=)``)."""
    points = part.probe_points()
    return (points["x_mm"].to_numpy(dtype=float), points["y_mm"].to_numpy(dtype=float),
            points["stiffness_N_per_mm"].to_numpy(dtype=float))


def calibration_inputs(part) -> dict:
    """``stiffness.calibrate_plate`` keyword arguments from the part's own probe points."""
    x, y, k = probe_point_arrays(part)
    return {"wall": build_wall(part), "x_mm": x, "y_mm": y, "stiffness_N_per_mm": k,
            "thickness": build_thickness(part)}


def build_scenario(part):
    """The ``forcecoef.scenario.Scenario`` of [process], coefficients from the JSON or inline."""
    from forcecoef.model import CuttingCoefficients
    from forcecoef.scenario import load_scenario

    proc = part.process
    if proc.scenario is None:
        raise InputFileError(f"{part.label}: process.scenario: not given in this part file")
    scenario = load_scenario(proc.scenario, coefficients_optional=proc.inline_coefficients is not None)
    if proc.inline_coefficients is None:
        return scenario
    values = dict(proc.inline_coefficients)
    coefficients = CuttingCoefficients(**{k.split("_")[0].lower(): values.get(k, 0.0)
                                          for k in ("Ktc_N_per_mm2", "Krc_N_per_mm2", "Kac_N_per_mm2",
                                                    "Kte_N_per_mm", "Kre_N_per_mm", "Kae_N_per_mm")})
    source = proc.coefficients or "inline [process] coefficients"
    return dataclasses.replace(scenario, coefficients=coefficients,
                               source=f"{scenario.source}; coefficients from {source}")
