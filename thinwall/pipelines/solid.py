"""Which stiffness model a part's pipelines run on, plate or solid, and the solid as a sampled map.

Every pipeline of a part (``sle``, ``control``, ``lobes``, ``report --part``) takes its map from
:func:`thinwall.pipelines.control.part_stiffness_map`, which calls :func:`choose_model` here:

* ``plate`` (the fast default) where the part's wall is a flat plate: no ``[geometry]`` section;
* a part with ``[geometry]`` (ribs, pockets, an L-profile) is refused for the plate with a
  message naming ``--model solid``: a plate answer there would be the wrong part;
* ``solid``: the part's 3-D model (:class:`stiffness.solid_map.SolidStiffnessMap`), valid up to
  the clamps, sampled by :class:`SampledSolidMap`.

The solid costs one load case (and a solve) per point, and the controllers query thousands of
path samples, so :class:`SampledSolidMap` evaluates the solid once on a grid over the machined
face (every ``grid_mm``, inset half a patch from the edges, where the patch would leave the face)
and interpolates the *compliance* between (bicubic spline); the half-patch band at the edges takes the
value at the grid's edge (a patch-averaged model resolves nothing finer). The grid's points go through
``structure.stiffness_at``'s disk cache, so a second command on the part re-solves nothing.
The FE interface (modes, load and read-out vectors) is the solid's own, so FRFs, SLE and lobes see
the 3-D modes. Calibrated to the part's probe points (:func:`stiffness.solid_calibration.calibrate_solid`),
a modulus scale alone is applied exactly without a new factorisation (K -> s K, k -> s k,
f -> sqrt(s) f); an identified clamp compliance makes the sampled solid the spring-clamped one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stiffness.maps import StiffnessMap
from thinwall_base.errors import InvalidParameterError

__all__ = ["STIFFNESS_MODELS", "SolidOptions", "SampledSolidMap", "choose_model", "plate_refusal", "solid_part_map"]

#: The stiffness models a part's pipelines run on (``--model``). [-]
STIFFNESS_MODELS = ("plate", "solid")
#: Default spacing of the solid's sample grid over the machined face. [mm]
GRID_MM = 10.0
#: Load cases per solve call (bounds the dense load matrix: n_dofs x this x 8 bytes). [-]
CHUNK = 48


@dataclass(frozen=True, slots=True)
class SolidOptions:
    """Mesh and sampling of ``--model solid`` in the part pipelines.

    ``mesh_size_mm`` (None: 4 x the thinnest section), ``elements_through`` quadratic tetrahedra through
    every thin section, ``patch_mm`` side of the 1 N load patch, ``grid_mm`` spacing of the sample grid.
    """

    mesh_size_mm: float | None = None
    elements_through: int = 2
    patch_mm: float = 4.0
    grid_mm: float = GRID_MM

    def __post_init__(self):
        options = {"patch_mm": "--patch-mm", "grid_mm": "--solid-grid", "mesh_size_mm": "--mesh-size"}
        for name, option in options.items():
            v = getattr(self, name)
            if v is None and name == "mesh_size_mm":
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidParameterError(f"{option} must be > 0 mm, got {v!r}")
        if not (isinstance(self.elements_through, int) and self.elements_through >= 1):
            raise InvalidParameterError(f"--elements-through must be an integer >= 1, got {self.elements_through!r}")

    @classmethod
    def from_args(cls, args) -> "SolidOptions":
        """From the CLI options of :func:`thinwall.cli._solid.add_solid_model_options` (defaults where absent)."""
        return cls(mesh_size_mm=getattr(args, "mesh_size", None),
                   elements_through=getattr(args, "elements_through", None) or 2,
                   patch_mm=getattr(args, "patch_mm", None) or 4.0,
                   grid_mm=getattr(args, "solid_grid", None) or GRID_MM)

    def describe(self) -> str:
        size = f"{self.mesh_size_mm:g} mm" if self.mesh_size_mm is not None else "4 x the thinnest section"
        return (f"{self.elements_through} quadratic tetrahedra through each thin section, largest {size}; "
                f"1 N on a {self.patch_mm:g} mm patch; sampled every {self.grid_mm:g} mm")


def plate_refusal(part) -> str | None:
    """Why the plate cannot answer for ``part`` (None if it can): a part described by its [geometry]."""
    spec = getattr(part, "solid_spec", None)
    if spec is None or spec.geometry is None:
        return None
    return (f"{part.label}: the part is described by its [geometry] (a 3-D solid: ribs, pockets or a profile), "
            "which the plate models cannot represent; use --model solid")


def choose_model(part, model: str | None) -> tuple[str, str]:
    """``(model, why)`` for ``--model`` (None = the fast default); refuses the plate where it is not valid."""
    if model is not None and model not in STIFFNESS_MODELS:
        raise InvalidParameterError(f"--model must be one of {', '.join(STIFFNESS_MODELS)}, got {model!r}")
    refusal = plate_refusal(part)
    if model in (None, "plate"):
        if refusal is not None:
            raise InvalidParameterError(refusal)
        return "plate", ("the fast default: the part's wall is a flat plate (no [geometry]); it overstates the "
                         "stiffness within about 5 thicknesses of a clamp, --model solid covers that band")
    return "solid", ("--model solid: the 3-D solid of the part, the model of record, valid up to the clamps"
                     + ("" if refusal else " (the wall as a box with its pockets and clamped edges)"))


class SampledSolidMap(StiffnessMap):
    """The part's solid sampled on a grid over the machined face, compliance interpolated. [N/mm]

    ``solid`` is a :class:`stiffness.solid_map.SolidStiffnessMap`; ``modulus_scale`` multiplies the
    modulus (every stiffness by it, every natural frequency by its square root).
    """

    name = "solid"
    near_clamp_band = False

    def __init__(self, solid, *, grid_mm: float = GRID_MM, modulus_scale: float = 1.0):
        super().__init__(solid.wall)
        if not (math.isfinite(modulus_scale) and modulus_scale > 0):
            raise InvalidParameterError(f"modulus scale must be > 0, got {modulus_scale!r}")
        self.solid = solid
        self.grid_mm = float(grid_mm)
        self.modulus_scale = float(modulus_scale)
        self._interp = None
        #: the stiffness.solid_calibration.SolidCalibration of solid_part_map, None if nominal
        self.solid_calibration = None

    # --- the sampled map -------------------------------------------------------------------------------
    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """The sample lines in x and y: the wall inset by half a patch, at most ``grid_mm`` apart. [mm]"""
        w, inset = self.wall, self.solid.patch_mm / 2

        def line(lo, hi):
            n = max(4, int(math.ceil((hi - lo) / self.grid_mm)) + 1)   # >= 4 for the cubic
            return np.linspace(lo, hi, n)
        return line(-w.length_mm + inset, -inset), line(-w.height_mm + inset, -inset)

    def solid_stiffness(self, x_mm, y_mm) -> np.ndarray:
        """The solid itself at points of the machined face, in chunks through the disk cache. [N/mm]"""
        x, y = np.asarray(x_mm, float).reshape(-1), np.asarray(y_mm, float).reshape(-1)
        k = np.concatenate([np.asarray(self.solid.stiffness_N_per_mm(x[i:i + CHUNK], y[i:i + CHUNK]), float)
                            for i in range(0, x.size, CHUNK)]) if x.size else np.zeros(0)
        return self.modulus_scale * k

    def _interpolator(self):
        if self._interp is None:
            from scipy.interpolate import RectBivariateSpline

            gx, gy = self.grid()
            X, Y = np.meshgrid(gx, gy, indexing="ij")
            c = 1.0 / self.solid_stiffness(X.ravel(), Y.ravel()).reshape(X.shape)
            self._interp = (RectBivariateSpline(gx, gy, c, kx=3, ky=3, s=0), (gx[0], gx[-1]), (gy[0], gy[-1]))
        return self._interp

    def _evaluate(self, x_mm, y_mm):
        spline, (x0, x1), (y0, y1) = self._interpolator()
        x, y = np.broadcast_arrays(np.asarray(x_mm, float), np.asarray(y_mm, float))
        # the half-patch band at the edges takes the edge's value: the solid averages over a patch, so it
        # resolves nothing finer than that band anyway
        c = spline.ev(np.clip(x.ravel(), x0, x1), np.clip(y.ravel(), y0, y1))
        c = np.clip(c, 0.0, None)
        with np.errstate(divide="ignore"):
            return (1.0 / c).reshape(x.shape)

    # --- FE interface (stiffness.modal.point_frf, stability.support.wall_dynamics_from_fe) -------------
    def fe_matrices(self):
        K, M = self.solid.fe_matrices()
        return self.modulus_scale * K, M

    def solve(self, rhs):
        return self.solid.solve(rhs) / self.modulus_scale

    def load_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        return self.solid.load_vector(x_mm, y_mm)

    def readout_vector(self, x_mm: float, y_mm: float) -> np.ndarray:
        return self.solid.readout_vector(x_mm, y_mm)

    def modal_basis(self, n_modes: int):
        import dataclasses

        if not hasattr(self.solid, "modal_basis"):   # the spring-clamped solid: shift-invert on its own K
            from stiffness.modal import modal_analysis
            basis = modal_analysis(self.solid, n_modes)
        else:
            basis = self.solid.modal_basis(n_modes)   # mass-normalised shapes do not change with E
        return dataclasses.replace(basis, natural_frequency_Hz=np.sqrt(self.modulus_scale)
                                   * np.asarray(basis.natural_frequency_Hz))

    @property
    def part(self):
        return self.solid.part

    def describe(self) -> dict:
        gx, gy = self.grid()
        return {**self.solid.describe(), "modulus_scale": self.modulus_scale,
                "sample_grid": f"{gx.size} x {gy.size} points every <= {self.grid_mm:g} mm, compliance cubic"}


def _check_wall_on_face(part, solid) -> None:
    """Refuse, before any mesh, a part whose [wall] rectangle is not over its machined face (wall frame)."""
    from thinwall_base.errors import OutOfDomainError

    w, inset = part.wall(), solid.patch_mm / 2
    xs, ys = [-w.length_mm + inset, -inset, -inset, -w.length_mm + inset], [-inset, -inset, -w.height_mm + inset,
                                                                              -w.height_mm + inset]
    try:
        solid.face_points(xs, ys)
    except (OutOfDomainError, IndexError) as exc:   # IndexError: face_points when no ray at all hits the part
        exc = exc if isinstance(exc, OutOfDomainError) else "no corner of the rectangle is over it"
        lo, hi = solid.surface.bounds
        raise InvalidParameterError(
            f"{part.label}: the [wall] rectangle (x {-w.length_mm:g}..0, y {-w.height_mm:g}..0 mm, the frame of the "
            f"sle, control, lobes and report pipelines) is not over the part's machined face ({exc}); the geometry "
            f"spans x {lo[0]:g}..{hi[0]:g}, y {lo[1]:g}..{hi[1]:g} mm: give the [wall] as the machined face in the "
            "geometry's frame (or move the geometry with geometry.offset_mm)") from None


def solid_part_map(part, options: SolidOptions | None = None, *, calibrate: bool = True):
    """``(SampledSolidMap, calibration or None, text)``: the part's solid, calibrated to its probe points
    (``measurements.stiffness``) where it has them and ``calibrate``: a modulus scale and, with three
    points or more, the clamp compliance as boundary springs (:func:`stiffness.solid_calibration.calibrate_solid`)."""
    from stiffness.registry import build_map
    from stiffness.solid_calibration import SpringClampedSolid, calibrate_solid
    from thinwall.parts.solid_spec import machined_normal

    o = options or SolidOptions()
    mesh = {"elements_through": o.elements_through}
    if o.mesh_size_mm is not None:
        mesh["max_size_mm"] = o.mesh_size_mm
    solid = build_map("solid", wall=part.wall(), solid=part.solid(**mesh), patch_mm=o.patch_mm,
                      machined_normal=machined_normal(part))
    _check_wall_on_face(part, solid)
    calibration = None
    if calibrate and "stiffness" in part.measurements.tables:
        calibration = calibrate_solid(solid, *part.probe_point_arrays())
    if calibration is None:
        smap = SampledSolidMap(solid, grid_mm=o.grid_mm)
    elif calibration.clamp_compliance_mm3_per_N > 0:
        smap = SampledSolidMap(SpringClampedSolid(solid, calibration.clamp_compliance_mm3_per_N,
                                                  calibration.modulus_scale), grid_mm=o.grid_mm)
    else:
        smap = SampledSolidMap(solid, grid_mm=o.grid_mm, modulus_scale=calibration.modulus_scale)
    smap.solid_calibration = calibration
    text = "solid (" + o.describe()
    if calibration is not None:
        c = calibration
        if "clamp_compliance" in c.free and "clamp_compliance" not in c.at_bound:
            clamp = f"clamp compliance {c.clamp_compliance_mm3_per_N:.3g} mm^3/N (boundary springs)"
        elif "clamp_compliance" in c.at_bound:
            clamp = "rigid clamps (clamp compliance at its bound 0)"
        else:
            clamp = "rigid clamps (clamp compliance not identified by the points)"
        text += (f"; fitted to {c.measured_N_per_mm.size} probe points: modulus scale {c.modulus_scale:.4g} +- "
                 f"{c.standard_deviation['modulus_scale']:.2g}, {clamp}, chi2/dof = {c.chi_square:.3g}/"
                 f"{c.degrees_of_freedom}")
    else:
        text += "; nominal modulus and rigid clamps (no probe points)"
    return smap, calibration, text + ")"
