"""Mechanistic cutting-force model of end milling.

The linear edge-force model of Altintas [1] as the thesis states it (Eq 3.1 to
3.8): the tool is cut into axial discs; on each disc and flute the tangential,
radial and axial forces are ``dF = (Kc * h + Ke) * db`` with the chip
thickness ``h = c * sin(phi_j)`` inside the engagement arc; the disc forces are
projected on the tool frame and summed over flutes and discs.

Frames and signs (see DESIGN.md): tool frame X = feed, Y = normal to the
machined wall, Z = tool axis; immersion angle from +Y, clockwise with the
rotation. Every force returned here is the force **on the tool**; the force on
the workpiece is its negative.

Everything is vectorised over angle samples x flutes x discs with NumPy
(chunked along the angle axis to bound memory); there is no Python loop over
samples, flutes or discs.

References
----------
[1] Y. Altintas, *Manufacturing Automation*, 2nd ed., Cambridge University
    Press, 2012, ch. 2 (mechanics of milling, average-force identification).
[2] P. L. Fomo Kengne, thesis, ch. 3 §3.2.1 (Eq 3.1-3.8), App. B.1, B.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from thinwall_base.errors import InvalidParameterError
from thinwall_base.units import N_MM_PER_S_TO_W, RPM_TO_RAD_PER_S, SECONDS_PER_MINUTE

__all__ = [
    "Tool",
    "Cut",
    "CuttingCoefficients",
    "ForceHistory",
    "immersion_angles",
    "helix_sign",
    "default_disc_count",
    "disc_count",
    "DEFAULT_DISC_HEIGHT_MM",
    "disc_weights",
    "element_forces",
    "MIN_DISCS",
    "cutting_forces",
    "AXIAL_METHODS",
    "simulate_forces",
    "average_force_matrices",
    "average_forces",
    "edge_coefficients_per_helical_length",
    "EDGE_CONVENTION_NOTE",
]

#: How the edge coefficients are defined here, and how to take them to another code.
EDGE_CONVENTION_NOTE = (
    "Kte, Kre, Kae are per unit of meridian edge length db = dz / sin(kappa) (dz on a flat end mill); a code "
    "that takes the helical edge length ds = db / cos(beta) (e.g. leekunhwee/ForceCalculation) needs them "
    "times cos(beta) (forcecoef.edge_coefficients_per_helical_length), so coefficients are not portable as "
    "they stand")

TWO_PI = 2.0 * math.pi
#: Elements (angle x flute x disc) evaluated per chunk: small enough to stay in
#: cache and to bound memory whatever the length of the pass.
_CHUNK_ELEMENTS = 400_000
#: (sample, flute) pairs per chunk of the disc-range path.
_RANGE_CHUNK = 16384


def _finite(name: str, value, unit: str) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} must be a number [{unit}], got {value!r}") from None
    if not math.isfinite(value):
        raise InvalidParameterError(f"{name} must be finite [{unit}], got {value!r}")
    return value


@dataclass(frozen=True, slots=True, kw_only=True)
class Tool:
    """End-mill geometry.

    Parameters
    ----------
    flutes : int
        Number of flutes N. [-]
    diameter_mm : float
        Cutter diameter D. [mm]
    helix_deg : float
        Helix angle beta. Its value sets the helix lag (Eq 3.3); its sign
        multiplies the axial cutting term Kac (thesis §3.2.3.2, App. B.1 line
        104): a negative helix turns the axial force on the tool positive.
        A zero helix counts as positive. [deg]
    pitch_deg : tuple of float, optional
        Uneven pitch: the N angles from each flute to the next, summing to
        360. Default: even pitch 360/N. [deg]
    corner_radius_mm : float
        Corner (bull-nose) radius; 0 for a flat end mill. [mm]
    runout_mm : float
        Radial runout: offset of the cutter axis from the spindle axis. [mm]
    runout_angle_deg : float
        Angle of that offset measured from flute 1. [deg]
    """

    flutes: int
    diameter_mm: float
    helix_deg: float = 0.0
    pitch_deg: tuple[float, ...] | None = None
    corner_radius_mm: float = 0.0
    runout_mm: float = 0.0
    runout_angle_deg: float = 0.0

    def __post_init__(self):
        if isinstance(self.flutes, bool) or not isinstance(self.flutes, (int, np.integer)) or self.flutes < 1:
            raise InvalidParameterError(f"Tool.flutes must be an integer >= 1, got {self.flutes!r}")
        diameter = _finite("Tool.diameter_mm", self.diameter_mm, "mm")
        if diameter <= 0:
            raise InvalidParameterError(f"Tool.diameter_mm must be > 0 mm, got {self.diameter_mm!r}")
        helix = _finite("Tool.helix_deg", self.helix_deg, "deg")
        if not -89.0 < helix < 89.0:
            raise InvalidParameterError(f"Tool.helix_deg must lie in (-89, 89) deg, got {self.helix_deg!r}")
        corner = _finite("Tool.corner_radius_mm", self.corner_radius_mm, "mm")
        if not 0.0 <= corner <= diameter / 2:
            raise InvalidParameterError(
                f"Tool.corner_radius_mm must lie in [0, D/2 = {diameter / 2:g}] mm, got {self.corner_radius_mm!r}")
        runout = _finite("Tool.runout_mm", self.runout_mm, "mm")
        if runout < 0:
            raise InvalidParameterError(f"Tool.runout_mm must be >= 0 mm, got {self.runout_mm!r}")
        _finite("Tool.runout_angle_deg", self.runout_angle_deg, "deg")
        if self.pitch_deg is not None:
            pitch = tuple(float(p) for p in self.pitch_deg)
            if len(pitch) != self.flutes:
                raise InvalidParameterError(
                    f"Tool.pitch_deg must have one angle per flute ({self.flutes}), got {len(pitch)}")
            if any(not math.isfinite(p) or p <= 0 for p in pitch) or abs(sum(pitch) - 360.0) > 1e-6:
                raise InvalidParameterError(
                    f"Tool.pitch_deg must be positive angles summing to 360 deg, got {self.pitch_deg!r}")
            object.__setattr__(self, "pitch_deg", pitch)

    @property
    def radius_mm(self) -> float:
        return self.diameter_mm / 2.0

    def flute_angles_rad(self) -> np.ndarray:
        """Angular position of each flute relative to flute 1 (theta_j in Eq 3.3). [rad]"""
        if self.pitch_deg is None:
            return np.arange(self.flutes) * (TWO_PI / self.flutes)
        return np.deg2rad(np.concatenate(([0.0], np.cumsum(self.pitch_deg)[:-1])))

    def chip_load_factors(self) -> np.ndarray:
        """Feed of each flute relative to the mean feed per tooth. [-]

        Flute j removes the material left by the flute ahead of it (j+1),
        which passed the same angle ``pitch_j / omega`` earlier, so its feed
        is ``c * N * pitch_j / 2pi``; 1 for every flute at even pitch.
        """
        theta = self.flute_angles_rad()
        ahead = np.roll(theta, -1)
        pitch = np.mod(ahead - theta, TWO_PI)
        pitch[pitch == 0] = TWO_PI  # single flute: it follows itself one turn later
        return pitch * self.flutes / TWO_PI

    def runout_offsets_mm(self) -> np.ndarray:
        """Extra chip thickness of each flute from radial runout, R_j - R_ahead. [mm]"""
        if self.runout_mm == 0.0:
            return np.zeros(self.flutes)
        theta = self.flute_angles_rad()
        radius = self.runout_mm * np.cos(theta - math.radians(self.runout_angle_deg))
        return radius - np.roll(radius, -1)


@dataclass(frozen=True, slots=True, kw_only=True)
class Cut:
    """Cutting conditions.

    Parameters
    ----------
    feed_mm_per_tooth : float
        Feed per tooth c. [mm]
    axial_depth_mm : float
        Axial depth of cut a. [mm]
    radial_depth_mm : float
        Radial depth of cut b (equal to the diameter for slotting). [mm]
    rpm : float
        Spindle speed n. [rev/min]
    milling : {"down", "up"}
        Down milling (climb, Eq 3.6) or up milling (conventional, Eq 3.5).
    """

    feed_mm_per_tooth: float
    axial_depth_mm: float
    radial_depth_mm: float
    rpm: float
    milling: str = "down"

    def __post_init__(self):
        for name, unit in (("feed_mm_per_tooth", "mm"), ("axial_depth_mm", "mm"),
                           ("radial_depth_mm", "mm"), ("rpm", "rev/min")):
            value = _finite(f"Cut.{name}", getattr(self, name), unit)
            if value <= 0:
                raise InvalidParameterError(f"Cut.{name} must be > 0 {unit}, got {getattr(self, name)!r}")
        if self.milling not in ("up", "down"):
            raise InvalidParameterError(f"Cut.milling must be 'up' or 'down', got {self.milling!r}")

    def check_tool(self, tool: Tool) -> None:
        """Raise if this cut is impossible with ``tool`` (radial depth > diameter)."""
        if self.radial_depth_mm > tool.diameter_mm * (1 + 1e-12):
            raise InvalidParameterError(
                f"Cut.radial_depth_mm ({self.radial_depth_mm:g} mm) exceeds the tool diameter "
                f"({tool.diameter_mm:g} mm)")

    def feed_speed_mm_per_s(self, tool: Tool) -> float:
        """Table feed speed c * N * n / 60. [mm/s]"""
        return self.feed_mm_per_tooth * tool.flutes * self.rpm / SECONDS_PER_MINUTE


@dataclass(frozen=True, slots=True, kw_only=True)
class CuttingCoefficients:
    """Linear edge-force coefficients (Eq 3.1).

    ``ktc, krc, kac`` are the cutting (shearing) coefficients [N/mm^2];
    ``kte, kre, kae`` the edge (ploughing) coefficients [N/mm].
    """

    ktc: float
    krc: float
    kac: float = 0.0
    kte: float = 0.0
    kre: float = 0.0
    kae: float = 0.0

    def __post_init__(self):
        for name in ("ktc", "krc", "kac"):
            _finite(f"CuttingCoefficients.{name}", getattr(self, name), "N/mm^2")
        for name in ("kte", "kre", "kae"):
            _finite(f"CuttingCoefficients.{name}", getattr(self, name), "N/mm")

    @property
    def cutting(self) -> np.ndarray:
        """[Ktc, Krc, Kac]. [N/mm^2]"""
        return np.array([self.ktc, self.krc, self.kac])

    @property
    def edge(self) -> np.ndarray:
        """[Kte, Kre, Kae]. [N/mm]"""
        return np.array([self.kte, self.kre, self.kae])

    def as_dict(self) -> dict[str, float]:
        return {"Ktc": self.ktc, "Krc": self.krc, "Kac": self.kac,
                "Kte": self.kte, "Kre": self.kre, "Kae": self.kae}


@dataclass(frozen=True, slots=True)
class ForceHistory:
    """Force, torque and power histories on the tool (tool frame).

    Attributes: ``angle_deg`` (cumulative spindle rotation of flute 1's tip),
    ``time_s``, ``Fx_N``, ``Fy_N``, ``Fz_N``, ``torque_Nmm``, ``power_W``.
    """

    angle_deg: np.ndarray
    time_s: np.ndarray
    Fx_N: np.ndarray
    Fy_N: np.ndarray
    Fz_N: np.ndarray
    torque_Nmm: np.ndarray
    power_W: np.ndarray
    n_discs: int = field(default=0)

    def __post_init__(self):
        for name in ("angle_deg", "time_s", "Fx_N", "Fy_N", "Fz_N", "torque_Nmm", "power_W"):
            getattr(self, name).flags.writeable = False

    def summary(self) -> dict[str, dict[str, float]]:
        """Mean, min and max of each force component. [N]"""
        return {name: {"mean": float(np.mean(v)), "min": float(np.min(v)), "max": float(np.max(v))}
                for name, v in (("Fx_N", self.Fx_N), ("Fy_N", self.Fy_N), ("Fz_N", self.Fz_N))}


def helix_sign(helix_deg: float) -> float:
    """Sign multiplying Kac (thesis §3.2.3.2); a zero helix counts as +1.

    MATLAB's ``sign(0) = 0`` in App. B.1 would silently drop Kac for a
    straight-flute tool, which is not what the model means.
    """
    return -1.0 if helix_deg < 0 else 1.0


def immersion_angles(radial_depth_mm, diameter_mm: float, milling: str):
    """Start and exit angles of the engagement arc (Eq 3.5, 3.6). [rad]

    Works on arrays of radial depth (for a time-varying depth of cut); depths
    are clipped to [0, D], where 0 gives an empty arc and D full slotting.
    """
    ratio = np.clip(1.0 - 2.0 * np.asarray(radial_depth_mm, dtype=float) / diameter_mm, -1.0, 1.0)
    arc = np.arccos(ratio)
    if milling == "up":
        return np.zeros_like(arc), arc
    if milling == "down":
        return math.pi - arc, np.full_like(arc, math.pi)
    raise InvalidParameterError(f"milling must be 'up' or 'down', got {milling!r}")


#: Default axial disc height of the force model (the thesis used 100 discs for a 10 mm cut). [mm]
DEFAULT_DISC_HEIGHT_MM = 0.1
#: Fewest discs a depth is cut into, however shallow: below ten the helix lag is resolved too coarsely. [-]
MIN_DISCS = 10
#: A depth within this fraction of a disc of a whole number of discs does not get one more. [-]
_DISC_ROUNDING = 1e-9


def disc_count(axial_depth_mm: float, disc_height_mm: float = DEFAULT_DISC_HEIGHT_MM, *,
               minimum: int = MIN_DISCS) -> int:
    """Discs of at most about ``disc_height_mm`` over ``axial_depth_mm``, at least ``minimum``. [-]"""
    return max(int(minimum), int(math.ceil(float(axial_depth_mm) / disc_height_mm - _DISC_ROUNDING)))


def default_disc_count(axial_depth_mm: float) -> int:
    """Discs for an axial depth: 0.1 mm thick, at least 10 (the thesis used 100 for 10 mm)."""
    return disc_count(axial_depth_mm)


@dataclass(frozen=True, slots=True)
class _DiscWeights:
    """Integrals over each axial disc of the kappa-dependent factors of the element forces.

    An element of edge length ``db = dz / sin(kappa)`` carries ``(Kc h + Ke) db``
    with ``h = c sin(phi) sin(kappa) + rho``, projected with sin(kappa) and
    cos(kappa) (:func:`cutting_forces`); every term is a constant times one of
    these integrals over the disc, so the disc sum is the integral over the
    edge exactly, whatever the disc height. On the torus (z < r_c)
    ``z = r_c (1 - cos kappa)``, hence ``db = r_c dkappa`` and each integral
    has a closed form in kappa; above it kappa = 90 deg and ``db = dz``. A
    midpoint rule would not do: 1/sin(kappa) is singular at the tip (about 4 %
    off in the edge forces of a 1 mm corner at 0.1 mm discs).

    Attributes, each of shape (n_discs,): ``length`` = int db, ``height`` =
    int sin(kappa) db (= dz), ``cos`` = int cos(kappa) db, ``sin_sin`` =
    int sin^2(kappa) db, ``sin_cos`` = int sin(kappa) cos(kappa) db [mm];
    ``radius_length`` = int R db / int db and ``radius_height`` =
    int R sin(kappa) db / dz, the mean local radius R(kappa) = R - r_c +
    r_c sin(kappa) along the edge and over the height (torque arms) [mm];
    ``mid_sin_k`` = sin(kappa) at mid-height, used only to decide whether a
    flute lifted by runout cuts the disc at all (h > 0) [-].
    """

    length: np.ndarray
    height: np.ndarray
    cos: np.ndarray
    sin_sin: np.ndarray
    sin_cos: np.ndarray
    radius_length: np.ndarray
    radius_height: np.ndarray
    mid_sin_k: np.ndarray

    @classmethod
    def of(cls, tool: Tool, n_discs: int, dz: float) -> "_DiscWeights":
        rc, radius = tool.corner_radius_mm, tool.radius_mm
        if rc == 0.0:  # flat end mill: kappa = 90 deg everywhere (kept exact: dz, not a difference)
            one = np.ones(n_discs)
            zero = np.zeros(n_discs)
            return cls(dz * one, dz * one, zero, dz * one, zero, radius * one, radius * one, one)
        edges = np.arange(n_discs + 1) * dz
        zc = np.minimum(edges, rc)                   # the part of each disc edge on the torus
        kappa = 2.0 * np.arcsin(np.sqrt(zc / (2.0 * rc)))   # 1 - cos k = 2 sin^2(k/2), exact near the tip
        sin_k, cos_k = np.sin(kappa), np.cos(kappa)
        cylinder = np.diff(np.maximum(edges, rc))    # height of each disc above the torus
        corner_height = np.diff(zc)
        length = rc * np.diff(kappa) + cylinder
        height = corner_height + cylinder
        sin_sin = rc * np.diff(0.5 * kappa - 0.5 * sin_k * cos_k) + cylinder
        radius_db = (radius - rc) * length + rc * height       # int (R - r_c + r_c sin k) r_c dk
        radius_dz = (radius - rc) * height + rc * sin_sin
        mid = (np.arange(n_discs) + 0.5) * dz
        mid_sin_k = np.where(mid < rc, np.sqrt(np.clip(mid * (2.0 * rc - mid), 0.0, None)) / rc, 1.0)
        return cls(length=length, height=height, cos=rc * np.diff(sin_k), sin_sin=sin_sin,
                   sin_cos=rc * np.diff(0.5 * sin_k * sin_k), radius_length=radius_db / length,
                   radius_height=radius_dz / height, mid_sin_k=mid_sin_k)


#: Axial integrations of :func:`cutting_forces`. [-]
AXIAL_METHODS = ("discs", "closed-form")


def cutting_forces(phi_rad, *, tool: Tool, coefficients: CuttingCoefficients,
                   feed_mm_per_tooth, axial_depth_mm, radial_depth_mm, milling: str,
                   n_discs: int | None = None, axial: str = "discs"):
    """Instantaneous forces on the tool at rotation angles ``phi_rad``.

    ``feed_mm_per_tooth``, ``axial_depth_mm`` and ``radial_depth_mm`` may be
    scalars or arrays broadcastable to ``phi_rad``, which is how the SLE and
    controller models feed a time-varying depth of cut.

    ``axial="closed-form"`` (flat end mill without runout only) integrates
    the linear model over the axial depth exactly, per flute and engagement
    interval (:func:`_closed_form_forces`): the continuous model the discs
    approximate, with no disc count.

    Returns
    -------
    Fx, Fy, Fz : ndarray
        Force on the tool in the tool frame. [N]
    torque : ndarray
        Cutting torque about the tool axis. [N*mm]

    Notes
    -----
    Per disc of height dz at height z and flute j (Eq 3.1-3.3, 3.7; with the
    sin(phi) on the radial term of dFx as in App. B.1 and [1], not as Eq 3.7
    prints it)::

        phi_j = phi + theta_j - 2 tan(beta) z / D
        h     = c_j sin(phi_j) sin(kappa) + (R_j - R_ahead)       if phi_st < phi_j <= phi_ex
        dFt   = (Ktc h + Kte) dz / sin(kappa)
        dFr   = (Krc h + Kre) dz / sin(kappa)
        dFa   = (sign(beta) Kac h + Kae) dz / sin(kappa)
        dFx   = -dFt cos(phi_j) - dFr sin(kappa) sin(phi_j) - dFa cos(kappa) sin(phi_j)
        dFy   = +dFt sin(phi_j) - dFr sin(kappa) cos(phi_j) - dFa cos(kappa) cos(phi_j)
        dFz   = +dFr cos(kappa) - dFa sin(kappa)

    kappa = 90 deg on a flat end mill. A flute touches the work only where
    h > 0 (runout can lift a flute out of the cut). The helix lag uses the
    constant-lead helix of the cylindrical part along the whole flute.

    On each disc the kappa-dependent factors (1/sin(kappa) and the
    projections) are integrated over the disc in closed form
    (:class:`_DiscWeights`), not taken at mid-height, which converges slowly
    at a corner-radius tip where 1/sin(kappa) is singular; the phase phi_j
    and the h > 0 test are taken at mid-height.

    The discs sit on one grid of height ``max(a) / n_discs``; where the axial
    depth varies from sample to sample, a disc above the local depth does not
    cut and the top one cuts the fraction of its height below it.

    The sum over flutes and discs is evaluated exactly, not approximated:
    each term is a product of a per-(flute, disc) constant and sin/cos of
    ``phi + delta_jm`` (delta_jm = theta_j - lag(z_m)); the angle-addition
    identities turn them into sums of a (flute-discs x 16) table over the
    engaged flute-discs. Because the helix lag is linear in z, the engaged
    discs of one flute at one instant form contiguous index ranges (one per
    2 pi wrap of the lag), so each sum is a difference of two prefix sums:
    O(samples x flutes) work instead of O(samples x flutes x discs), for
    the very same discretised model. (With both runout and a corner radius
    the engaged set is not a range; a dense mask times the table is used.
    :func:`_forces_direct` is the plain element-wise reference.)
    """
    if axial not in AXIAL_METHODS:
        raise InvalidParameterError(f"axial must be one of {', '.join(AXIAL_METHODS)}, got {axial!r}")
    if axial == "closed-form":
        if tool.corner_radius_mm > 0 or tool.runout_mm > 0:
            raise InvalidParameterError("axial='closed-form' needs a flat end mill without runout (corner radius "
                                        f"{tool.corner_radius_mm:g} mm, runout {tool.runout_mm:g} mm): use the discs")
        phi, feed, depth, radial, shape, _, _ = _prepare(phi_rad, feed_mm_per_tooth, axial_depth_mm,
                                                         radial_depth_mm, 1)
        out = _closed_form_forces(phi, feed, depth, radial, tool, coefficients, milling)
        return tuple(component.reshape(shape) for component in out)
    phi, feed, depth, radial, shape, n_discs, dz = _prepare(
        phi_rad, feed_mm_per_tooth, axial_depth_mm, radial_depth_mm, n_discs)
    columns = _FluteDiscTable(tool, coefficients, n_discs, dz)
    out = np.zeros((4, phi.size))
    if tool.corner_radius_mm > 0 and tool.runout_mm > 0:
        # runout on a torus: whether h > 0 depends on the disc, so no index ranges
        chunk = max(1, min(phi.size, _CHUNK_ELEMENTS // (tool.flutes * n_discs)))
        buffers = _Buffers(chunk, tool.flutes * n_discs)
        for start in range(0, phi.size, chunk):  # chunks bound memory; the physics is vectorised
            sl = slice(start, start + chunk)
            sums = _engaged_sums_dense(phi[sl], feed[sl], depth[sl], radial[sl], tool, milling, columns,
                                       buffers)
            out[:, sl] = _combine(sums, phi[sl], feed[sl])
    else:
        chunk = max(1, min(phi.size, _RANGE_CHUNK // tool.flutes))
        for start in range(0, phi.size, chunk):
            sl = slice(start, start + chunk)
            sums = _engaged_sums_ranges(phi[sl], feed[sl], depth[sl], radial[sl], tool, milling, columns)
            out[:, sl] = _combine(sums, phi[sl], feed[sl])
    return tuple(component.reshape(shape) for component in out)


def _closed_form_forces(phi, feed, depth, radial, tool: Tool, c: CuttingCoefficients, milling: str):
    """Exact axial integral of the flat end mill's linear model, per flute and engagement interval.

    On a flat end mill (kappa = 90 deg, no runout) the element forces per unit
    height at immersion p = phi + theta_j - k z (k = 2 tan(beta)/D) are
    trigonometric polynomials of degree 2 in p (h = c_j sin p)::

        dFx/dz = -Ktc c sin p cos p - Kte cos p - Krc c sin^2 p - Kre sin p
        dFy/dz = +Ktc c sin^2 p + Kte sin p - Krc c sin p cos p - Kre cos p
        dFz/dz = -(s Kac c sin p + Kae),    dT/dz = R (Ktc c sin p + Kte)

    so over each z-interval where flute j is engaged (st + 2 pi m < p <= ex +
    2 pi m, clipped to [0, a]) the integral is (G(p(z_lo)) - G(p(z_hi))) / k
    with G the antiderivative in p (a k = 0 flute: the integrand times the
    engaged depth). Work O(samples x flutes x helix wraps), no discs.

    Returns
    -------
    ndarray, shape (4, samples)
        Fx, Fy, Fz [N], torque [N mm].
    """
    n_flutes, n = tool.flutes, phi.size
    kac = helix_sign(tool.helix_deg) * c.kac
    k = 2.0 * math.tan(math.radians(tool.helix_deg)) / tool.diameter_mm
    a_max = float(np.max(depth)) if depth.size else 0.0
    if abs(k) * a_max < 1e-12:
        k = 0.0
    if radial.size and np.all(radial == radial[0]):  # the usual constant immersion: scalar arc
        st, ex = (float(np.reshape(v, -1)[0]) for v in immersion_angles(radial[:1], tool.diameter_mm, milling))
    else:
        start, exit_ = immersion_angles(radial, tool.diameter_mm, milling)
        st, ex = start[:, None], exit_[:, None]
    # immersion of each flute's bottom, in [0, 2 pi): one conditional subtraction instead of a mod
    phi0 = np.mod(phi, TWO_PI)[:, None] + tool.flute_angles_rad()[None, :]
    phi0 -= TWO_PI * (phi0 >= TWO_PI)
    load = tool.chip_load_factors()
    out = np.zeros((4, n))
    if k == 0.0:  # straight flutes: the whole depth at one immersion
        on = (phi0 > st) & (phi0 <= ex)
        sample, flute = np.nonzero(on)
        p0 = phi0[sample, flute]
        chip, s1, c1 = feed[sample] * load[flute], np.sin(phi0[sample, flute]), np.cos(p0)
        per = (-(c.ktc * chip * s1 + c.kte) * c1 - (c.krc * chip * s1 + c.kre) * s1,
               (c.ktc * chip * s1 + c.kte) * s1 - (c.krc * chip * s1 + c.kre) * c1,
               -(kac * chip * s1 + c.kae), tool.radius_mm * (c.ktc * chip * s1 + c.kte))
        for i in range(4):
            out[i] = np.bincount(sample, weights=per[i] * depth[sample], minlength=n)
        return out
    # pairs whose immersion range over the depth meets the arc (mod 2 pi) at all: a few in ten
    reach = (ex - st) + abs(k) * (depth[:, None] if np.ndim(st) else a_max)
    offset = phi0 - st if k > 0 else ex - phi0
    offset += TWO_PI * (offset < 0)
    sample, flute = np.nonzero(offset < reach)
    p0 = phi0[sample, flute]
    off = offset[sample, flute]
    arc = (ex - st) if not np.ndim(st) else (ex - st)[sample, 0]
    span = abs(k) * depth[sample]            # the immersion swept along the depth [rad]
    chip = feed[sample] * load[flute]
    # the arc window nearest the bottom's immersion in the direction of the lag, then one more
    # 2 pi away while any pair still reaches it (only when arc + |k| a exceeds 2 pi)
    if k > 0:   # p runs from p0 (z = 0) down to p0 - k a
        window_start, low_end, high_end = p0 - off, p0 - span, p0
    else:       # p runs from p0 up to p0 + |k| a
        window_start, low_end, high_end = p0 + off - arc, p0, p0 + span
    shift = -TWO_PI if k > 0 else TWO_PI
    for wrap in range(int(math.ceil((float(np.max(reach)) if np.size(reach) else 0.0) / TWO_PI)) + 1):
        p_lo = np.maximum(window_start + wrap * shift, low_end)
        p_hi = np.minimum(window_start + wrap * shift + arc, high_end)
        idx = np.flatnonzero(p_hi > p_lo)
        if idx.size == 0:
            break
        cj = chip[idx]
        g_hi = _flat_antiderivative(p_hi[idx], cj, c, kac, tool.radius_mm)
        g_lo = _flat_antiderivative(p_lo[idx], cj, c, kac, tool.radius_mm)
        where = sample[idx]
        for i in range(4):   # int over z of g(p(z)) dz = int g dp / |k|
            out[i] += np.bincount(where, weights=(g_hi[i] - g_lo[i]) / abs(k), minlength=n)
    return out


def _flat_antiderivative(p, chip, c: CuttingCoefficients, kac: float, radius_mm: float):
    """G(p) of (Fx, Fy, Fz, T) per unit height of a flat end mill, integrated in p (_closed_form_forces)."""
    s1, c1 = np.sin(p), np.cos(p)
    ssq = 0.5 * p - 0.5 * s1 * c1                # int sin^2 = p/2 - sin(2p)/4
    sc = 0.5 * s1 * s1                            # int sin cos
    fx = -c.ktc * chip * sc - c.kte * s1 - c.krc * chip * ssq + c.kre * c1
    fy = c.ktc * chip * ssq - c.kte * c1 - c.krc * chip * sc - c.kre * s1
    fz = kac * chip * c1 - c.kae * p
    torque = radius_mm * (-c.ktc * chip * c1 + c.kte * p)
    return fx, fy, fz, torque


def _prepare(phi_rad, feed_mm_per_tooth, axial_depth_mm, radial_depth_mm, n_discs):
    phi = np.asarray(phi_rad, dtype=float)
    feed, depth, radial = np.broadcast_arrays(phi, np.asarray(feed_mm_per_tooth, dtype=float),
                                              np.asarray(axial_depth_mm, dtype=float),
                                              np.asarray(radial_depth_mm, dtype=float))[1:]
    shape = phi.shape
    phi, feed, depth, radial = (np.ascontiguousarray(a).reshape(-1) for a in (phi, feed, depth, radial))
    depth = np.clip(depth, 0.0, None)
    max_depth = float(np.max(depth)) if depth.size else 0.0
    if n_discs is None:
        n_discs = default_disc_count(max_depth if max_depth > 0 else 1.0)
    n_discs = int(n_discs)
    if n_discs < 1:
        raise InvalidParameterError(f"n_discs must be >= 1, got {n_discs!r}")
    dz = max_depth / n_discs if max_depth > 0 else 1.0
    return phi, feed, depth, radial, shape, n_discs, dz


class _FluteDiscTable:
    """Per (flute, disc) constants of the disc model, flattened to columns."""

    def __init__(self, tool: Tool, c: CuttingCoefficients, n_discs: int, dz: float):
        z = (np.arange(n_discs) + 0.5) * dz
        lag = 2.0 * math.tan(math.radians(tool.helix_deg)) / tool.diameter_mm * z
        theta = tool.flute_angles_rad()
        shape = (tool.flutes, n_discs)
        self.kappa = 2.0 * math.tan(math.radians(tool.helix_deg)) / tool.diameter_mm  # lag per mm [rad/mm]
        if abs(self.kappa) * n_discs * dz < 1e-12:  # lag over the whole depth below rounding: straight flute
            self.kappa = 0.0
        self.delta = (theta[:, None] - lag[None, :]).reshape(-1)
        self.delta_wrapped = np.mod(self.delta, TWO_PI)
        self.n_discs = n_discs
        self.full_depth = n_discs * dz * (1 - 1e-12)
        self.disc = np.broadcast_to(np.arange(n_discs)[None, :], shape).reshape(-1)
        self.dz = dz
        self.load = np.broadcast_to(tool.chip_load_factors()[:, None], shape).reshape(-1)
        self.rho = np.broadcast_to(tool.runout_offsets_mm()[:, None], shape).reshape(-1)
        disc = _DiscWeights.of(tool, n_discs, dz)

        def per_column(v):
            return np.broadcast_to(v[None, :], shape).reshape(-1)

        self.sin_k = per_column(disc.mid_sin_k)
        length, height, cos_db = per_column(disc.length), per_column(disc.height), per_column(disc.cos)
        ss_db, sc_db = per_column(disc.sin_sin), per_column(disc.sin_cos)
        s = helix_sign(tool.helix_deg)
        kac = s * c.kac
        rho, load = self.rho, self.load
        # u_*: multiply the feed (chip-thickness terms), v_*: feed-independent terms; each is
        # the integral over the disc (_DiscWeights) of the element's factor, e.g.
        # u_q = int c_j sin(kappa) (Krc sin(kappa) + s Kac cos(kappa)) db / c. Written so that a
        # flat end mill (sin = 1, cos = 0) rounds exactly as the midpoint form did.
        u_t = height * c.ktc * load
        v_t = length * (c.ktc * rho + c.kte)
        u_q = ss_db * load * c.krc + sc_db * load * kac
        v_q = height * (c.krc * rho + c.kre) + cos_db * (kac * rho + c.kae)
        u_z = sc_db * load * c.krc - ss_db * load * kac
        v_z = cos_db * (c.krc * rho + c.kre) - height * (kac * rho + c.kae)
        u_T = u_t * per_column(disc.radius_height)
        v_T = v_t * per_column(disc.radius_length)
        c1, s1 = np.cos(self.delta), np.sin(self.delta)
        c2, s2 = np.cos(2 * self.delta), np.sin(2 * self.delta)
        self.table = np.stack([
            u_t * c2, u_t * s2, u_t,          # 0-2
            v_t * c1, v_t * s1,               # 3-4
            u_q * c2, u_q * s2, u_q,          # 5-7
            v_q * c1, v_q * s1,               # 8-9
            u_z * c1, u_z * s1, v_z,          # 10-12
            u_T * c1, u_T * s1, v_T,          # 13-15
        ], axis=1)
        # prefix sums over the discs of each flute, with a leading zero row:
        # prefix[j * (M + 1) + i] = sum of the table over discs 0..i-1 of flute j
        per_flute = self.table.reshape(tool.flutes, n_discs, -1)
        prefix = np.concatenate([np.zeros((tool.flutes, 1, per_flute.shape[2])),
                                 np.cumsum(per_flute, axis=1)], axis=1)
        self.prefix = prefix.reshape(tool.flutes * (n_discs + 1), -1)


class _Buffers:
    """Work arrays reused across chunks (fresh large arrays cost page faults)."""

    def __init__(self, rows: int, cols: int):
        self.angle = np.empty((rows, cols))
        self.mask = np.empty((rows, cols), dtype=bool)
        self.tmp = np.empty((rows, cols), dtype=bool)
        self.weight = np.empty((rows, cols))

    def view(self, rows: int):
        return self.angle[:rows], self.mask[:rows], self.tmp[:rows], self.weight[:rows]


def _engaged_sums_dense(phi, feed, depth, radial, tool, milling, cols: "_FluteDiscTable",
                        buffers: _Buffers):
    """Table sums over engaged flute-discs from a dense (samples x flute-discs) mask."""
    angle, mask, tmp, weight = buffers.view(phi.size)
    # both terms in [0, 2pi), so one conditional subtraction replaces np.mod
    np.add(np.mod(phi, TWO_PI)[:, None], cols.delta_wrapped[None, :], out=angle)
    np.greater_equal(angle, TWO_PI, out=tmp)
    np.subtract(angle, TWO_PI, out=angle, where=tmp)
    start, exit_ = immersion_angles(radial, tool.diameter_mm, milling)
    np.greater(angle, start[:, None], out=mask)
    np.less_equal(angle, exit_[:, None], out=tmp)
    mask &= tmp
    if tool.runout_mm > 0:  # a flute lifted out of the cut by runout does not touch
        h = feed[:, None] * cols.load * cols.sin_k * np.sin(angle) + cols.rho
        mask &= h > 0.0
    np.copyto(weight, mask)
    if np.any(depth < cols.full_depth):  # partly covered discs where the depth varies
        covered = np.clip(depth[:, None] / cols.dz - np.arange(cols.n_discs)[None, :], 0.0, 1.0)
        weight *= covered[:, cols.disc]
    return weight @ cols.table


def _runout_arcs(start, exit_, feed, tool):
    """Engagement arc of each flute, narrowed where runout lifts it out (h <= 0).

    On a flat end mill h = c_j sin(phi) + rho_j; a flute with rho_j < 0 cuts only
    where sin(phi) > -rho_j / c_j. Returns (samples x flutes) start and exit. [rad]
    """
    st = np.broadcast_to(start[:, None], (start.size, tool.flutes)).copy()
    ex = np.broadcast_to(exit_[:, None], (start.size, tool.flutes)).copy()
    rho = tool.runout_offsets_mm()
    if tool.runout_mm == 0.0 or not np.any(rho < 0):
        return st, ex
    load = feed[:, None] * tool.chip_load_factors()[None, :]
    q = np.where(rho[None, :] < 0, -rho[None, :] / np.where(load > 0, load, np.inf), 0.0)
    lifted = np.arcsin(np.clip(q, 0.0, 1.0))
    st = np.maximum(st, lifted)
    ex = np.minimum(ex, math.pi - lifted)
    ex = np.where(q >= 1.0, st, ex)  # never thick enough: empty arc
    return st, ex


def _engaged_sums_ranges(phi, feed, depth, radial, tool, milling, cols: "_FluteDiscTable"):
    """Table sums over engaged flute-discs as differences of prefix sums over disc ranges."""
    n_samples, n_flutes, m = phi.size, tool.flutes, cols.n_discs
    start, exit_ = immersion_angles(radial, tool.diameter_mm, milling)
    st, ex = _runout_arcs(start, exit_, feed, tool)
    phi0 = np.mod(np.mod(phi, TWO_PI)[:, None] + tool.flute_angles_rad()[None, :], TWO_PI)
    full = np.clip(np.floor(depth / cols.dz + 1e-9), 0, m).astype(np.int64)  # fully covered discs
    base = (np.arange(n_flutes) * (m + 1))[None, :]
    kappa = cols.kappa
    sums = np.zeros((n_samples, cols.table.shape[1]))

    def add_range(lo, hi):
        lo = np.clip(lo, 0, full[:, None])
        hi = np.clip(hi, lo, full[:, None])
        sample, flute = np.nonzero(hi > lo)  # gather only the (sample, flute) pairs that cut
        if sample.size:
            flat = base[0, flute]
            contrib = cols.prefix[flat + hi[sample, flute]] - cols.prefix[flat + lo[sample, flute]]
            # nonzero() lists pairs sample by sample: sum each sample's run in one call
            first = np.flatnonzero(np.r_[True, sample[1:] != sample[:-1]])
            sums[sample[first]] += np.add.reduceat(contrib, first, axis=0)

    if kappa == 0.0:
        engaged = (phi0 > st) & (phi0 <= ex)
        add_range(np.zeros_like(full)[:, None] + 0 * base, np.where(engaged, full[:, None], 0))
    else:
        a_max = float(np.max(depth)) if depth.size else 0.0
        k_min = math.floor((-max(kappa, 0.0) * a_max - math.pi) / TWO_PI)
        k_max = math.ceil((TWO_PI + max(-kappa, 0.0) * a_max) / TWO_PI)
        inv = 1.0 / (kappa * cols.dz)
        for k in range(k_min, k_max + 1):  # one disc range per 2 pi wrap of the helix lag
            upper_z = (phi0 - st - TWO_PI * k) * inv   # in units of dz
            lower_z = (phi0 - ex - TWO_PI * k) * inv
            if kappa > 0:   # st + 2pi k < phi0 - kappa z <= ex + 2pi k
                lo = np.ceil(lower_z - 0.5)
                hi = np.ceil(upper_z - 0.5)
            else:
                lo = np.floor(upper_z - 0.5) + 1
                hi = np.floor(lower_z - 0.5) + 1
            # clip before the cast: a tiny helix puts the bounds far outside the discs
            add_range(np.clip(lo, -1, m + 1).astype(np.int64), np.clip(hi, -1, m + 1).astype(np.int64))
    partial = depth / cols.dz - full
    top = (partial > 1e-9) & (full < m)
    if np.any(top):  # the disc cut by a time-varying depth counts for its covered fraction
        idx = np.flatnonzero(top)
        disc = full[idx]
        angle = np.mod(phi0[idx] - kappa * (disc[:, None] + 0.5) * cols.dz, TWO_PI)
        engaged = (angle > st[idx]) & (angle <= ex[idx])
        rows = np.arange(n_flutes)[None, :] * m + disc[:, None]
        sums[idx] += (engaged[..., None] * partial[idx][:, None, None] * cols.table[rows]).sum(axis=1)
    return sums


def _combine(P, phi, feed):
    """Forces and torque from the table sums (angle-addition identities)."""
    s1, c1 = np.sin(phi), np.cos(phi)
    s2, c2 = np.sin(2 * phi), np.cos(2 * phi)

    def sum_sin(i):   # sum of g * sin(phi + delta), g cos(delta) in column i, g sin(delta) in i+1
        return s1 * P[:, i] + c1 * P[:, i + 1]

    def sum_cos(i):
        return c1 * P[:, i] - s1 * P[:, i + 1]

    def sum_sin2(i):
        return s2 * P[:, i] + c2 * P[:, i + 1]

    def sum_cos2(i):
        return c2 * P[:, i] - s2 * P[:, i + 1]

    # sin*cos = sin(2phi)/2 and sin^2 = (1 - cos(2phi))/2
    t_sc, t_ss = 0.5 * sum_sin2(0), 0.5 * (P[:, 2] - sum_cos2(0))
    q_sc, q_ss = 0.5 * sum_sin2(5), 0.5 * (P[:, 7] - sum_cos2(5))
    fx = -feed * t_sc - sum_cos(3) - feed * q_ss - sum_sin(8)
    fy = feed * t_ss + sum_sin(3) - feed * q_sc - sum_cos(8)
    fz = feed * sum_sin(10) + P[:, 12]
    torque = feed * sum_sin(13) + P[:, 15]
    return np.stack([fx, fy, fz, torque])


def _forces_direct(phi_rad, *, tool, coefficients, feed_mm_per_tooth, axial_depth_mm,
                   radial_depth_mm, milling, n_discs=None):
    """Element-wise reference of :func:`cutting_forces` (same equations, no identities).

    Kept for the tests that check the fast path; it holds the whole
    (samples x flutes x discs) array in memory, so use it on short histories.
    """
    phi, feed, depth, radial, shape, n_discs, dz = _prepare(
        phi_rad, feed_mm_per_tooth, axial_depth_mm, radial_depth_mm, n_discs)
    c = coefficients
    z = (np.arange(n_discs)[None, None, :] + 0.5) * dz
    disc = _DiscWeights.of(tool, n_discs, dz)
    lag = 2.0 * math.tan(math.radians(tool.helix_deg)) / tool.diameter_mm * z
    phi_j = np.mod(phi[:, None, None] + tool.flute_angles_rad()[None, :, None] - lag, TWO_PI)
    start, exit_ = immersion_angles(radial, tool.diameter_mm, milling)
    engaged = (phi_j > start[:, None, None]) & (phi_j <= exit_[:, None, None])
    covered = np.clip(depth[:, None, None] / dz - np.arange(n_discs)[None, None, :], 0.0, 1.0)
    sin_p, cos_p = np.sin(phi_j), np.cos(phi_j)
    chip = feed[:, None, None] * tool.chip_load_factors()[None, :, None] * sin_p  # h = chip sin(k) + rho
    rho = tool.runout_offsets_mm()[None, :, None]
    if tool.runout_mm > 0:
        engaged &= chip * disc.mid_sin_k + rho > 0.0
    on = np.where(engaged, covered, 0.0)
    d_ft, lateral, d_fz, torque = element_forces(chip, rho, disc, c, tool.helix_deg)
    d_fx = -d_ft * cos_p - lateral * sin_p          # lateral: dFr sin(kappa) + dFa cos(kappa)
    d_fy = d_ft * sin_p - lateral * cos_p
    return tuple((on * d).sum(axis=(1, 2)).reshape(shape) for d in (d_fx, d_fy, d_fz, torque))


def disc_weights(tool: Tool, n_discs: int, disc_height_mm: float) -> _DiscWeights:
    """The per-disc integrals of the edge over ``n_discs`` discs of ``disc_height_mm`` from the tip.

    See :class:`_DiscWeights`; what :func:`cutting_forces` uses, for models that evaluate
    the element forces themselves (the time-domain simulation's regenerative chip).
    """
    return _DiscWeights.of(tool, int(n_discs), float(disc_height_mm))


def element_forces(chip_mm, rho_mm, disc: _DiscWeights, coefficients: CuttingCoefficients, helix_deg: float):
    """Element forces of engaged flute-discs for an in-plane chip ``chip_mm`` (broadcast over discs last).

    ``chip_mm`` is the chip in the tool's plane before the edge inclination (c_j sin(phi_j)
    for the nominal cut; plus the regenerative term in a dynamic model), ``rho_mm`` the
    runout offset R_j - R_ahead; the chip normal to the edge is h = chip sin(kappa) + rho
    (:func:`cutting_forces`, Notes). Returns ``(dFt, lateral, dFz, torque)`` per element:
    the tangential force, the in-plane radial force dFr sin(kappa) + dFa cos(kappa) (both
    before projection on X, Y with phi_j), the axial force and the torque. [N], [N*mm]
    """
    c = coefficients

    def element(k_cut, k_edge, f_db, sin_f_db):
        """int (K_cut h + K_edge) f(kappa) db over the disc, from int f db and int sin(k) f db."""
        return k_cut * chip_mm * sin_f_db + (k_cut * rho_mm + k_edge) * f_db

    kac = helix_sign(helix_deg) * c.kac
    d_ft = element(c.ktc, c.kte, disc.length, disc.height)
    lateral = element(c.krc, c.kre, disc.height, disc.sin_sin) + element(kac, c.kae, disc.cos, disc.sin_cos)
    d_fz = element(c.krc, c.kre, disc.cos, disc.sin_cos) - element(kac, c.kae, disc.height, disc.sin_sin)
    torque = (c.ktc * chip_mm * disc.height * disc.radius_height
              + (c.ktc * rho_mm + c.kte) * disc.length * disc.radius_length)
    return d_ft, lateral, d_fz, torque


def simulate_forces(tool: Tool, cut: Cut, coefficients: CuttingCoefficients, *,
                    steps_per_rev: int = 360, revolutions: float = 1.0,
                    n_discs: int | None = None) -> ForceHistory:
    """Force histories over ``revolutions`` spindle turns at constant conditions.

    Parameters
    ----------
    steps_per_rev : int
        Angular samples per revolution (360 gives 1 deg). [-]
    revolutions : float
        Length of the history in spindle revolutions. [-]
    n_discs : int, optional
        Axial discs; default :func:`default_disc_count`. [-]
    """
    cut.check_tool(tool)
    if int(steps_per_rev) < 4:
        raise InvalidParameterError(f"steps_per_rev must be >= 4, got {steps_per_rev!r}")
    if not (math.isfinite(revolutions) and revolutions > 0):
        raise InvalidParameterError(f"revolutions must be > 0, got {revolutions!r}")
    n_samples = max(1, int(round(steps_per_rev * revolutions)))
    phi = np.arange(n_samples) * (TWO_PI / steps_per_rev)
    if n_discs is None:
        n_discs = default_disc_count(cut.axial_depth_mm)
    fx, fy, fz, torque = cutting_forces(
        phi, tool=tool, coefficients=coefficients, feed_mm_per_tooth=cut.feed_mm_per_tooth,
        axial_depth_mm=cut.axial_depth_mm, radial_depth_mm=cut.radial_depth_mm,
        milling=cut.milling, n_discs=n_discs)
    omega = cut.rpm * RPM_TO_RAD_PER_S
    return ForceHistory(angle_deg=np.rad2deg(phi), time_s=phi / omega, Fx_N=fx, Fy_N=fy, Fz_N=fz,
                        torque_Nmm=torque, power_W=torque * omega * N_MM_PER_S_TO_W,
                        n_discs=int(n_discs))


def average_force_matrices(tool: Tool, cut: Cut) -> tuple[np.ndarray, np.ndarray]:
    """Matrices A, B of the average force over a tooth period: F = c A Kc + B Ke.

    ``A`` (3x3) maps [Ktc, Krc, Kac] per unit feed and ``B`` (3x3) maps
    [Kte, Kre, Kae] to the mean [Fx, Fy, Fz] on the tool. They depend only on
    the flutes, depth and immersion angles, not on the feed, which is why a
    regression of measured averages on feed identifies the coefficients.

    Notes
    -----
    Flat end mill (Altintas [1], eq. 2.29 generalised to any immersion,
    integrated from phi_st to phi_ex)::

        Fx = N a c/(8 pi) [Ktc cos 2phi - Krc (2phi - sin 2phi)] + N a/(2 pi) [-Kte sin phi + Kre cos phi]
        Fy = N a c/(8 pi) [Ktc (2phi - sin 2phi) + Krc cos 2phi] - N a/(2 pi) [Kte cos phi + Kre sin phi]
        Fz = N a/(2 pi) [s Kac c cos phi - Kae phi]

    with s the helix sign. The helix, uneven pitch and runout change the
    history but not this average (as long as no flute leaves the cut through
    runout). With a corner radius the element forces of :func:`cutting_forces`
    are averaged the same way: the immersion integrals are those above, the
    height integrals those of :class:`_DiscWeights` over the whole depth
    (closed forms on the torus), so A and B are the continuous model's and
    its disc model's revolution averages, whatever the disc height.
    """
    cut.check_tool(tool)
    if tool.corner_radius_mm > 0:
        return _corner_average_matrices(tool, cut)
    start, exit_ = (float(v) for v in immersion_angles(cut.radial_depth_mm, tool.diameter_mm, cut.milling))
    n, a, s = tool.flutes, cut.axial_depth_mm, helix_sign(tool.helix_deg)

    def span(f):
        return f(exit_) - f(start)

    k_c = n * a / (8.0 * math.pi)
    k_e = n * a / (2.0 * math.pi)
    A = np.array([
        [span(lambda p: math.cos(2 * p)), -span(lambda p: 2 * p - math.sin(2 * p)), 0.0],
        [span(lambda p: 2 * p - math.sin(2 * p)), span(lambda p: math.cos(2 * p)), 0.0],
        [0.0, 0.0, 4.0 * s * span(math.cos)],
    ]) * k_c
    B = np.array([
        [-span(math.sin), span(math.cos), 0.0],
        [-span(math.cos), -span(math.sin), 0.0],
        [0.0, 0.0, -(exit_ - start)],
    ]) * k_e
    return A, B


def _corner_average_matrices(tool: Tool, cut: Cut) -> tuple[np.ndarray, np.ndarray]:
    """A and B of a corner-radius tool (average_force_matrices, Notes).

    An element ``h^p db`` (p = 1 for A, 0 for B; h = c sin(phi) sin(kappa))
    averages to ``N / (2 pi)`` times the integral over the arc of sin^p(phi)
    times ``[cos phi, sin phi, 1]`` and the integral over the edge of
    ``sin^p(kappa) [1, sin kappa, cos kappa] db``, projected as in
    :func:`cutting_forces` (the chip loads of uneven pitch sum to N).
    """
    start, exit_ = (float(v) for v in immersion_angles(cut.radial_depth_mm, tool.diameter_mm, cut.milling))
    depth = _DiscWeights.of(tool, 1, cut.axial_depth_mm)  # one "disc": the integrals over the depth
    length, height, cos_db = float(depth.length[0]), float(depth.height[0]), float(depth.cos[0])
    ss_db, sc_db = float(depth.sin_sin[0]), float(depth.sin_cos[0])

    def span(f):
        return f(exit_) - f(start)

    def matrix(arc_cos, arc_sin, arc_one, w_one, w_sin, w_cos, sign):
        # columns: tangential, radial, axial element force on X, Y, Z
        return np.array([
            [-arc_cos * w_one, -arc_sin * w_sin, -sign * arc_sin * w_cos],
            [arc_sin * w_one, -arc_cos * w_sin, -sign * arc_cos * w_cos],
            [0.0, arc_one * w_cos, -sign * arc_one * w_sin],
        ]) * (tool.flutes / TWO_PI)

    A = matrix(span(lambda p: 0.5 * math.sin(p) ** 2), span(lambda p: 0.5 * p - 0.25 * math.sin(2 * p)),
               -span(math.cos), height, ss_db, sc_db, helix_sign(tool.helix_deg))
    B = matrix(span(math.sin), -span(math.cos), exit_ - start, length, height, cos_db, 1.0)
    return A, B


def edge_coefficients_per_helical_length(coefficients: CuttingCoefficients, helix_deg: float) -> CuttingCoefficients:
    """The same edge forces per unit *helical* edge length ds = db / cos(beta): Ke cos(beta). [N/mm]

    Here an element of height dz carries Ke db (db = dz / sin(kappa), the
    meridian edge length); a model that writes Ke' ds over the helical edge
    gives the same force when Ke' = Ke cos(beta). The cutting coefficients
    multiply the chip area h db and are returned unchanged (convert them the
    same way only if the other code also takes ds as the chip width).
    """
    scale = math.cos(math.radians(float(helix_deg)))
    return CuttingCoefficients(ktc=coefficients.ktc, krc=coefficients.krc, kac=coefficients.kac,
                               kte=coefficients.kte * scale, kre=coefficients.kre * scale,
                               kae=coefficients.kae * scale)


def average_forces(tool: Tool, cut: Cut, coefficients: CuttingCoefficients) -> np.ndarray:
    """Closed-form mean [Fx, Fy, Fz] on the tool over a tooth period. [N]"""
    A, B = average_force_matrices(tool, cut)
    return cut.feed_mm_per_tooth * A @ coefficients.cutting + B @ coefficients.edge
