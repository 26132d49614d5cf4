"""The :class:`Part`: one workpiece and the measurements made on it, resolved and checked.

A ``Part`` comes from :func:`thinwall.parts.load_part` (or
:func:`thinwall.parts.resolve_part`); every path in it is absolute, every
default filled in. The model objects (``stiffness.Wall``, thickness fields,
FRFs) are built by the adapter methods, each in one place
(:mod:`thinwall.parts.adapters`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:   # only in annotations: thinwall fit loads this module and no table
    import pandas as pd

__all__ = ["Part", "WallSpec", "PocketSpec", "MaterialSpec", "ModeSpec", "Measurements",
           "ProcessSpec", "SupportSpec"]


@dataclass(frozen=True, slots=True, kw_only=True)
class PocketSpec:
    """A rectangular pocket milled from the back face, workpiece frame. [mm]"""

    x_mm: tuple[float, float]
    y_mm: tuple[float, float]
    floor_mm: float


@dataclass(frozen=True, slots=True, kw_only=True)
class WallSpec:
    """Wall size [mm], thickness (uniform, pockets or a mesh) and clamped edges."""

    length_mm: float
    height_mm: float
    thickness_mm: float | None
    geometry: Path | None
    scale: float
    offset_mm: tuple[float, float, float]
    clamped: tuple[str, ...]
    pockets: tuple[PocketSpec, ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class MaterialSpec:
    """Elastic constants [MPa, -, t/mm^3], modal damping ratio [-] and FE damping model; ``name`` if from the table."""

    name: str | None
    E_MPa: float
    poisson: float
    density_t_per_mm3: float
    damping_ratio: float
    fe_damping: str = "modal"
    from_table: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True, kw_only=True)
class ModeSpec:
    """A single mode given inline: natural frequency [Hz], damping [-], modal stiffness [N/mm]."""

    x_mm: float
    y_mm: float
    fn_Hz: float
    damping_ratio: float
    stiffness_N_per_mm: float


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Measurements:
    """Files (absolute) and inline modes; ``tables`` holds the checked CSV contents."""

    stiffness: Path | None = None
    frf: Path | None = None
    modes: tuple[ModeSpec, ...] = ()
    sle: Path | None = None
    position_error: tuple[str | Path, ...] = ()
    tool_frf: Path | None = None
    cuts: Path | None = None
    #: supported tap tests: (force_N, file, x_mm, y_mm) each
    frf_supported: tuple[tuple[float, Path, float, float], ...] = ()
    tables: dict = field(default_factory=dict, repr=False)


@dataclass(frozen=True, slots=True, kw_only=True)
class ProcessSpec:
    """Cutting scenario (shipped name or TOML path), coefficients and the probe line [mm]."""

    scenario: str | Path | None
    coefficients: Path | None
    group: str | None
    inline_coefficients: tuple[tuple[str, float], ...] | None
    probe_y_mm: float
    #: form tolerance of the finished wall (|SLE|), or None. [mm]
    tolerance_mm: float | None = None
    #: spindle power [kW] and torque [N m], or None
    spindle_power_kW: float | None = None
    spindle_torque_Nm: float | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class SupportSpec:
    """Support robot: force limit [N], paths (names or CSV paths), contact stiffness [N/mm] and damping [N s/mm]."""

    force_limit_N: float
    paths: tuple[str | Path, ...]
    contact_stiffness_N_per_mm: float | None
    contact_damping_Ns_per_mm: float | None = None
    #: controller name -> (kp, ki, kd) in the units of ``thinwall control --kp/--ki/--kd``
    gains: tuple[tuple[str, float, float, float], ...] = ()
    #: a shipped support head (stiffness.contact.support_head) or None
    head: str | None = None
    #: the robot's own stiffness in series with the contact (None: rigid). [N/mm]
    robot_stiffness_N_per_mm: float | None = None
    #: "force" or "position" (stiffness.contact.CONTROL_MODES)
    control: str = "force"


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Part:
    """One workpiece: wall, material, measurements, process and support, all checked.

    ``wall_spec`` is the [wall] section as read; :meth:`wall` builds the model's
    ``stiffness.Wall``. ``defaults`` holds the dotted keys that were not in the file and took their
    default; ``warnings`` what the loader found doubtful but usable.
    """

    name: str
    file: Path
    label: str
    shipped: str | None
    note: str | None
    synthetic: bool
    wall_spec: WallSpec
    material: MaterialSpec
    #: the solid's [geometry], [[clamp]] and [machined] sections as read (thinwall.parts.solid_spec), or None
    solid_spec: object = None
    measurements: Measurements
    process: ProcessSpec
    support: SupportSpec
    defaults: frozenset = frozenset()
    warnings: tuple[str, ...] = ()

    def __repr__(self) -> str:
        w = self.wall_spec
        thickness = (f"{w.thickness_mm:g}" if w.thickness_mm is not None else f"mesh {w.geometry.name}")
        extras = [f"{len(w.pockets)} pocket(s)"] if w.pockets else []
        measured = [k for k in ("stiffness", "frf", "sle") if getattr(self.measurements, k) is not None]
        measured += ["modes"] if self.measurements.modes else []
        return (f"Part({self.name!r}: {w.length_mm:g} x {w.height_mm:g} x {thickness} mm, "
                f"{self.material.name or f'E={self.material.E_MPa:g} MPa'}, clamped {'+'.join(w.clamped)}"
                + (", " + ", ".join(extras) if extras else "")
                + (f", measured {'/'.join(measured)}" if measured else "")
                + (", SYNTHETIC" if self.synthetic else "") + ")")

    # ------------------------------------------------------------------ adapters (one place each)

    def wall(self):
        """The ``stiffness.Wall`` of this part (size, material, clamped edges)."""
        from thinwall.parts import adapters

        return adapters.build_wall(self)

    def thickness_field(self):
        """The wall's ``stiffness.ThicknessField`` (uniform, pockets or from the mesh). [mm]"""
        from thinwall.parts import adapters

        return adapters.build_thickness(self)

    def solid(self, **mesh_options):
        """The ``structure.SolidPart`` of this part: [geometry] (or the wall as a box with its pockets),
        [[clamp]] (or the clamped edges), the material; ``mesh_options`` go to ``structure.MeshOptions``."""
        from thinwall.parts.solid_spec import build_solid

        return build_solid(self, **mesh_options)

    def probe_points(self) -> pd.DataFrame:
        """Measured probe stiffness: columns point, x_mm, y_mm, stiffness_N_per_mm (a copy)."""
        return self._table("stiffness", "measurements.stiffness")

    def measured_sle(self) -> pd.DataFrame:
        """Measured form error: columns x_mm, y_mm, support_force_N, sle_mm (a copy). [mm, N]"""
        return self._table("sle", "measurements.sle")

    def frf_index(self) -> pd.DataFrame:
        """Tapped points and their FRF files: columns x_mm, y_mm, file (absolute paths)."""
        return self._table("frf", "measurements.frf")

    def frf_measurements(self, *, fmin_Hz: float | None = None, coherence_min: float | None = 0.8) -> list:
        """The measured FRFs (``stiffness.read_frf``) or the inline single modes (``ModalFRF``).

        ``fmin_Hz`` [Hz] and ``coherence_min`` [-] go to the reader: data below them are trimmed.
        """
        from thinwall.parts import adapters

        return adapters.build_frfs(self, fmin_Hz=fmin_Hz, coherence_min=coherence_min)

    def probe_point_arrays(self):
        """``(x_mm, y_mm, stiffness_N_per_mm)`` arrays of the probe points (``build_map(points=)``)."""
        from thinwall.parts import adapters

        return adapters.probe_point_arrays(self)

    def calibration_inputs(self) -> dict:
        """Keyword arguments for ``stiffness.calibrate_plate`` from the part's own points."""
        from thinwall.parts import adapters

        return adapters.calibration_inputs(self)

    def scenario(self):
        """The ``forcecoef`` scenario with the part's coefficients (JSON or inline) applied."""
        from thinwall.parts import adapters

        return adapters.build_scenario(self)

    def position_error(self, entry) -> pd.DataFrame | str:
        """A CSV position-error profile (x_mm, error_mm) or the name of a thesis case."""
        if isinstance(entry, Path):
            return self.measurements.tables[f"position_error:{entry}"].copy()
        return entry

    def _table(self, key: str, dotted: str) -> pd.DataFrame:
        from thinwall_base.errors import InputFileError

        if key not in self.measurements.tables:
            raise InputFileError(f"{self.label}: {dotted}: not given in this part file")
        return self.measurements.tables[key].copy()

    # ------------------------------------------------------------------ description

    def describe(self) -> dict:
        """What every model will use: records of key, value, unit, source, used_by, note.

        ``source`` is ``"file"`` (written in the part file, or looked up from a
        name written there: see ``note``) or ``"default"``.
        """
        from thinwall.parts.describe import describe_part

        return describe_part(self)

