"""One registry of the stiffness models, looked up by name (CLI, SLE models, controllers).

``build_map("beam")`` returns a :class:`~stiffness.maps.StiffnessMap`; every
model states the options it takes, and an option a model does not take is an
error rather than silently ignored. Heavy models (plate, calibrated) are
imported only when built.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from stiffness.maps import StiffnessMap, Wall
from thinwall_base.errors import InvalidParameterError, UnknownModelError

__all__ = ["build_map", "available_maps", "map_options", "MAP_OPTIONS"]

#: Every option :func:`build_map` knows, with its meaning and unit.
MAP_OPTIONS = {
    "n_elements": "beam elements along the height [-]",
    "base_stiffness_N_per_mm": "beam base spring (math.inf = rigid) [N/mm]",
    "degree": "degree of the polynomial through the measured points [-]",
    "reference_y_mm": "height where the separable map's height ratio is 1 [mm]",
    "mesh_size_mm": "plate element size [mm]",
    "thickness": "thickness: a ThicknessField over the wall (plate, beam) or per-element values (beam) [mm]",
    "solid": "the 3-D part (structure.SolidPart: geometry, material, clamps, mesh options); default the wall as a box",
    "patch_mm": "side of the solid's square load patch [mm]",
    "read_face": "where the solid's displacement is read: front (loaded face), back (opposite face), patch (mean)",
    "machined_normal": "outward normal of the solid's machined face, (0, 0, 1) or (0, 0, -1) [-]",
    "points": "the wall's own measured points (x_mm, y_mm, stiffness_N_per_mm); default D.2 Table 1 [mm, mm, N/mm]",
}


@dataclass(frozen=True, slots=True)
class _Entry:
    module: str
    factory: str
    options: tuple[str, ...]
    description: str
    #: a model that meshes and factorises a 3-D part (tens of seconds): left out of the all-model loops
    heavy: bool = False


_REGISTRY = {
    "beam": _Entry("stiffness.registry", "_build_beam", ("n_elements", "base_stiffness_N_per_mm", "thickness"),
                   "Euler-Bernoulli cantilever along the height on the dynamometer spring (App. B.4)"),
    "measured": _Entry("stiffness.registry", "_build_measured", ("degree", "points"),
                       "least-squares parabola through the measured points (D.2 Table 1) along Xw, constant over the height"),
    "separable": _Entry("stiffness.registry", "_build_separable",
                        ("degree", "n_elements", "base_stiffness_N_per_mm", "reference_y_mm", "points"),
                        "measured k(x) times the beam height ratio r(y) (thesis §4.3.4.1)"),
    "plate": _Entry("stiffness.plate", "_build_plate", ("mesh_size_mm", "thickness"),
                    "Kirchhoff plate FE (Bogner-Fox-Schmit), clamped on the wall's clamped edges (default: bottom)"),
    "calibrated": _Entry("stiffness.calibrated", "_build_calibrated", ("mesh_size_mm", "thickness", "points"),
                         "plate with fitted modulus scale (and bottom-clamp compliance), fitted to the measured "
                         "points (D.2 Table 1)"),
    "solid": _Entry("stiffness.solid_map", "_build_solid", ("solid", "patch_mm", "read_face", "mesh_size_mm",
                                                            "machined_normal"),
                    "3-D solid (quadratic tetrahedra, gmsh + scikit-fem) of the part's geometry, clamped on its "
                    "[[clamp]] faces, 1 N on a 4 x 4 mm patch: the model of record for 3-D parts", heavy=True),
}


def available_maps(*, include_heavy: bool = False) -> list[str]:
    """Names accepted by :func:`build_map`, sorted.

    ``include_heavy=False`` (the default, what the reports' all-model figures loop over) leaves out
    the 3-D solid, which meshes and factorises the part (tens of seconds); it is built by name. [-]
    """
    return sorted(k for k, e in _REGISTRY.items() if include_heavy or not e.heavy)


def map_options(name: str) -> tuple[str, ...]:
    """Options the model ``name`` takes (see :data:`MAP_OPTIONS`)."""
    return _lookup(name).options


def _lookup(name: str) -> _Entry:
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise UnknownModelError(
            f"unknown stiffness model {name!r}; known models: {', '.join(available_maps(include_heavy=True))}") from None


def build_map(name: str, *, wall: Wall | None = None, n_elements: int | None = None,
              base_stiffness_N_per_mm: float | None = None, degree: int | None = None,
              reference_y_mm: float | None = None, mesh_size_mm: float | None = None,
              thickness=None, points=None, solid=None, patch_mm: float | None = None,
              read_face: str | None = None, machined_normal=None) -> StiffnessMap:
    """Build a stiffness map by model name.

    Parameters
    ----------
    name : str
        One of :func:`available_maps` ("beam", "calibrated", "measured", "plate", "separable", "solid").
    wall : Wall or None
        The wall; None = the thesis's T-profile wall. [-]
    n_elements, base_stiffness_N_per_mm, degree, reference_y_mm, mesh_size_mm, thickness, points,
    solid, patch_mm, read_face, machined_normal
        Model options (see :data:`MAP_OPTIONS`); None = the model's default. Giving an
        option the model does not take raises. [see MAP_OPTIONS]

    Returns
    -------
    StiffnessMap

    Raises
    ------
    UnknownModelError
        Unknown ``name`` (the message lists the known ones).
    InvalidParameterError
        An option the model does not take, or an invalid value.
    """
    entry = _lookup(name)
    given = {"n_elements": n_elements, "base_stiffness_N_per_mm": base_stiffness_N_per_mm, "degree": degree,
             "reference_y_mm": reference_y_mm, "mesh_size_mm": mesh_size_mm, "thickness": thickness,
             "points": points, "solid": solid, "patch_mm": patch_mm, "read_face": read_face,
             "machined_normal": machined_normal}
    given = {k: v for k, v in given.items() if v is not None}
    extra = sorted(set(given) - set(entry.options))
    if extra:
        raise InvalidParameterError(
            f"stiffness model {name!r} does not take {', '.join(extra)} "
            f"(it takes: {', '.join(entry.options) or 'no options'})")
    factory = getattr(importlib.import_module(entry.module), entry.factory)
    return factory(wall if wall is not None else Wall(), **given)


def _build_beam(wall, *, n_elements=None, base_stiffness_N_per_mm=None, thickness=None):
    from stiffness.beam import BeamModel, BeamStiffnessMap
    options = {}
    if n_elements is not None:
        options["n_elements"] = n_elements
    if base_stiffness_N_per_mm is not None:
        options["base_stiffness_N_per_mm"] = base_stiffness_N_per_mm
    if thickness is not None:
        options["thickness_mm"] = _beam_thickness(thickness, wall, options.get("n_elements"))
    return BeamStiffnessMap(BeamModel(wall=wall, **options))


def _beam_thickness(thickness, wall, n_elements):
    """Per-element beam thickness from an array or a ThicknessField (mean over Xw per element)."""
    if hasattr(thickness, "beam_thickness_mm"):
        from stiffness.beam import THESIS_BEAM_ELEMENTS
        return thickness.beam_thickness_mm(THESIS_BEAM_ELEMENTS if n_elements is None else n_elements, wall)
    return thickness


def _build_measured(wall, *, degree=None, points=None):
    from stiffness.measured import measured_map_from_points
    return measured_map_from_points(wall, 2 if degree is None else degree, points)


def _build_separable(wall, *, degree=None, n_elements=None, base_stiffness_N_per_mm=None, reference_y_mm=None,
                     points=None):
    from stiffness.separable import separable_map
    degree = 2 if degree is None else degree
    return separable_map(wall, degree=degree, n_elements=n_elements,
                         base_stiffness_N_per_mm=base_stiffness_N_per_mm,
                         reference_y_mm=0.0 if reference_y_mm is None else reference_y_mm, points=points)
