"""The one place where a :class:`~thinwall.parts.part.Part` becomes model objects.

Each function builds one object of :mod:`stiffness` or :mod:`forcecoef`. The
stiffness features a part can ask for — clamped sides, pockets, a mesh placed
with scale/offset, measured-FRF files — are looked up on the installed
``stiffness`` package; where one is missing, only a part that uses it is
refused, with :class:`FeatureUnavailableError` naming the feature.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from pathlib import Path
from typing import NamedTuple

from thinwall_base.errors import InputFileError, ThinwallError

__all__ = ["FeatureUnavailableError", "FRFMeasurement", "build_wall", "build_thickness",
           "build_frfs", "calibration_inputs", "build_scenario", "stiffness_supports"]


class FeatureUnavailableError(ThinwallError, NotImplementedError):
    """The part uses a model feature the installed ``stiffness`` package does not have."""


class FRFMeasurement(NamedTuple):
    """One measured (or inline single-mode) FRF at a tapped point."""

    x_mm: float
    y_mm: float
    source: str          #: the FRF file, or "measurements.modes[i]"
    frf: object          #: what ``stiffness.read_frf`` returns, or a ``stiffness.ModalFRF``


def stiffness_supports() -> dict[str, bool]:
    """Which optional stiffness features this installation has (for ``part check``)."""
    import stiffness
    import stiffness.thickness as thickness

    mesh_parameters = _mesh_parameters()
    return {
        "clamped": "clamped" in {f.name for f in dataclasses.fields(stiffness.Wall)},
        "pockets": hasattr(thickness, "Pocket") and hasattr(thickness, "pocketed_thickness"),
        "mesh_scale_offset": {"scale", "offset_mm"} <= mesh_parameters,
        "read_frf": hasattr(stiffness, "read_frf"),
    }


def _mesh_parameters() -> set[str]:
    from stiffness.geometry import thickness_field_from_mesh

    return set(inspect.signature(thickness_field_from_mesh).parameters)


def _unavailable(part, key: str, feature: str) -> FeatureUnavailableError:
    return FeatureUnavailableError(
        f"{part.label}: {key}: needs the {feature} support in stiffness, which this build does "
        "not have yet (issue 9 §2/§3); the part file itself is valid")


def build_wall(part):
    """``stiffness.Wall`` with the part's size, material and clamped edges.

    A part with a mesh gets the mesh's largest thickness as the nominal one
    (the thickness field carries the real distribution). [mm]
    """
    from stiffness import Wall

    spec, m = part.wall_spec, part.material
    kwargs = dict(length_mm=spec.length_mm, height_mm=spec.height_mm,
                  youngs_modulus_MPa=m.E_MPa, poisson_ratio=m.poisson,
                  density_t_per_mm3=m.density_t_per_mm3)
    if spec.clamped != ("bottom",):
        if not stiffness_supports()["clamped"]:
            raise _unavailable(part, "wall.clamped", "clamped-sides (Wall(clamped=...))")
    if stiffness_supports()["clamped"]:
        kwargs["clamped"] = spec.clamped
    if spec.thickness_mm is not None:
        kwargs["thickness_mm"] = spec.thickness_mm
    else:
        kwargs["thickness_mm"] = _mesh_field(part, Wall(**{**kwargs, "thickness_mm": 1.0})).max_mm
    return Wall(**kwargs)


def build_thickness(part):
    """The part's ``stiffness.ThicknessField``: uniform, pocketed, or ray-cast from its mesh."""
    import stiffness.thickness as thickness

    spec = part.wall_spec
    wall = build_wall(part)
    if spec.geometry is not None:
        return _mesh_field(part, wall)
    if not spec.pockets:
        return thickness.uniform_thickness(wall)
    if not stiffness_supports()["pockets"]:
        raise _unavailable(part, "wall.pockets", "pockets (stiffness.thickness.Pocket)")
    pockets = [thickness.Pocket(x_mm=p.x_mm, y_mm=p.y_mm, floor_mm=p.floor_mm) for p in spec.pockets]
    return thickness.pocketed_thickness(wall, pockets)


def _mesh_field(part, wall):
    spec = part.wall_spec
    placed = spec.scale != 1.0 or any(spec.offset_mm)
    if placed and not stiffness_supports()["mesh_scale_offset"]:
        raise _unavailable(part, "wall.scale/offset_mm", "mesh placement (scale=, offset_mm=)")
    stat = spec.geometry.stat()
    return _cached_mesh_field(spec.geometry, stat.st_mtime_ns, spec.scale, spec.offset_mm, wall, placed)


@functools.lru_cache(maxsize=4)
def _cached_mesh_field(path: Path, _mtime_ns: int, scale: float, offset_mm: tuple, wall, placed: bool):
    from stiffness.geometry import load_mesh, thickness_field_from_mesh

    mesh = load_mesh(path)
    extra = {"scale": scale, "offset_mm": offset_mm} if placed else {}
    return thickness_field_from_mesh(mesh, wall, name=str(path), **extra)


def build_frfs(part, *, fmin_Hz: float | None = None) -> list[FRFMeasurement]:
    """Measured FRFs (one per tapped point) or the inline single modes.

    Parameters
    ----------
    part : Part
        The part. [-]
    fmin_Hz : float or None
        Lowest valid frequency of the measured FRFs, passed to ``stiffness.read_frf``. [Hz]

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
    reader = getattr(stiffness, "read_frf", None)
    if reader is None:
        raise _unavailable(part, "measurements.frf", "measured-FRF reader (stiffness.read_frf)")
    index = part.frf_index()
    return [FRFMeasurement(float(row.x_mm), float(row.y_mm), str(row.file), reader(row.file, fmin_Hz=fmin_Hz))
            for row in index.itertuples(index=False)]


def calibration_inputs(part) -> dict:
    """``stiffness.calibrate_plate`` keyword arguments from the part's own probe points."""
    points = part.probe_points()
    return {"wall": build_wall(part), "x_mm": points["x_mm"].to_numpy(),
            "y_mm": points["y_mm"].to_numpy(),
            "stiffness_N_per_mm": points["stiffness_N_per_mm"].to_numpy(),
            "thickness": build_thickness(part)}


def build_scenario(part):
    """The ``forcecoef.scenario.Scenario`` of [process], coefficients from the JSON or inline."""
    from forcecoef.model import CuttingCoefficients
    from forcecoef.scenario import load_scenario

    proc = part.process
    if proc.scenario is None:
        raise InputFileError(f"{part.label}: process.scenario: not given in this part file")
    scenario = load_scenario(proc.scenario)
    if proc.inline_coefficients is None:
        return scenario
    values = dict(proc.inline_coefficients)
    coefficients = CuttingCoefficients(**{k.split("_")[0].lower(): values.get(k, 0.0)
                                          for k in ("Ktc_N_per_mm2", "Krc_N_per_mm2", "Kac_N_per_mm2",
                                                    "Kte_N_per_mm", "Kre_N_per_mm", "Kae_N_per_mm")})
    source = proc.coefficients or "inline [process] coefficients"
    return dataclasses.replace(scenario, coefficients=coefficients,
                               source=f"{scenario.source}; coefficients from {source}")
