"""Chatter stability on a user's part: its wall's dynamics at any point, with its support head.

``thinwall lobes --part``, ``thinwall lobes map --part`` and the part report's stability section all
take the wall's dynamics from here: the part's measured FRFs (fitted with ``stiffness.fit_modal``,
interpolated between the tapped points) when it has them, else the FE plate of its wall (or, with
``model="solid"``, the part's 3-D solid: ``thinwall.pipelines.control.part_stiffness_map``); and the
support head's contact stiffness and damping from the command line, else the part's ``[support]``.
"""

from __future__ import annotations

import dataclasses
import math

from thinwall_base.errors import InvalidParameterError

__all__ = ["FRF_SOURCES", "SupportContact", "support_contact", "frf_source", "PartDynamics"]

#: Where the wall's FRF comes from: the part's measurements if it has any, else FE ("auto").
FRF_SOURCES = ("auto", "measured", "fe")


@dataclasses.dataclass(frozen=True, slots=True)
class SupportContact:
    """The support head as a spring and damper: [N/mm], [N s/mm], and where each value came from.

    ``robot_stiffness_N_per_mm`` (inf: rigid) is in series with the contact and ``control`` says what
    the robot holds at 0 Hz; both matter to the coupled SLE (:meth:`coupling`), not to the lobes
    (the stability models take the contact to a rigid robot; a finite robot stiffness is warned).
    """

    stiffness_N_per_mm: float
    damping_Ns_per_mm: float
    source: str
    robot_stiffness_N_per_mm: float = math.inf
    control: str = "force"
    head: str | None = None

    @property
    def present(self) -> bool:
        return self.stiffness_N_per_mm > 0 or self.damping_Ns_per_mm > 0

    def coupling(self):
        """The head as ``stiffness.contact.SupportCoupling`` for the coupled FRF. [-]"""
        from stiffness.contact import SupportCoupling

        return SupportCoupling(self.stiffness_N_per_mm, self.damping_Ns_per_mm, self.robot_stiffness_N_per_mm,
                               self.control)


def support_contact(part, *, stiffness_N_per_mm: float | None = None, damping_Ns_per_mm: float | None = None,
                    force_N: float | None = None, control: str | None = None) -> SupportContact:
    """Contact stiffness and damping: the given values, else the part's ``[support]`` contact_*, else its
    ``head`` (its law at ``force_N``, default the head's own force), else 0 (unsupported)."""
    from stiffness.contact import support_head

    spec = part.support
    head = support_head(spec.head) if spec.head is not None else None
    push = force_N if force_N is not None else (head.force_N or head.reference_force_N) if head else None
    sources = []
    k = stiffness_N_per_mm
    if k is not None:
        sources.append("--support-stiffness")
    elif spec.contact_stiffness_N_per_mm is not None:
        k = spec.contact_stiffness_N_per_mm
        sources.append(f"{part.label}: support.contact_stiffness_N_per_mm")
    elif head is not None and head.stiffness_at_reference_N_per_mm is not None:
        k = float(head.stiffness_at(push))
        sources.append(f"{part.label}: support.head = {head.name} ({head.law} law, {k:.4g} N/mm at {push:g} N; "
                       f"{head.sources.get('stiffness_at_reference_N_per_mm', 'no source')})")
    else:
        k = 0.0
        sources.append("none (the part gives no support.contact_stiffness_N_per_mm"
                       + (f"; head {head.name} has no stiffness number" if head else "") + ")")
    c = damping_Ns_per_mm
    if c is None and spec.contact_damping_Ns_per_mm is not None:
        c = spec.contact_damping_Ns_per_mm
        sources.append(f"damping from {part.label}: support.contact_damping_Ns_per_mm")
    elif c is None and head is not None and head.damping_Ns_per_mm is not None and k > 0:
        c = head.damping_Ns_per_mm
        sources.append(f"damping from support.head = {head.name}")
    robot = spec.robot_stiffness_N_per_mm if spec.robot_stiffness_N_per_mm is not None else (
        head.robot_stiffness_N_per_mm if head else math.inf)
    return SupportContact(float(k), float(c or 0.0), "; ".join(sources), robot_stiffness_N_per_mm=float(robot),
                          control=control or spec.control, head=spec.head)


def frf_source(part, requested: str = "auto") -> str:
    """``measured`` or ``fe`` for ``requested`` in :data:`FRF_SOURCES`; refuses measured FRFs the part lacks."""
    has = part.measurements.frf is not None or bool(part.measurements.modes)
    if requested == "auto":
        return "measured" if has else "fe"
    if requested == "measured" and not has:
        raise InvalidParameterError(f"--frf measured: {part.label} has no measurements.frf or measurements.modes "
                                    "(use --frf fe)")
    return requested


def _fitted_frfs(part):
    """The part's measured FRFs as ModalFRFs at their tapped points, one mode count for all."""
    from stiffness import fit_modal
    from stiffness.frf import ModalFRF

    measured = part.frf_measurements()
    if all(isinstance(m.frf, ModalFRF) for m in measured):  # inline single modes
        return [m.frf for m in measured], "inline measurements.modes"
    fits = [fit_modal(m.frf) for m in measured]
    n = min(f.n_modes for f in fits)  # interpolation needs the same modes at every point
    fits = [f if f.n_modes == n else fit_modal(m.frf, n_modes=n) for f, m in zip(fits, measured)]
    return ([dataclasses.replace(f.modes, x_mm=m.x_mm, y_mm=m.y_mm) for f, m in zip(fits, measured)],
            f"{len(fits)} measured FRFs fitted with {n} mode(s) (stiffness.fit_modal), interpolated")


class PartDynamics:
    """The wall of a part at any point: its FRF and its modes, with or without the support head.

    ``source`` is ``measured`` (the part's tap tests, fitted once and interpolated between the tapped
    points) or ``fe`` (the FE model of the part and its lowest ``n_modes`` modes, computed once): the
    plate of its wall, or with ``model="solid"`` its 3-D solid (``solid_options``:
    ``thinwall.pipelines.solid.SolidOptions``). The plate is refused for a part with [geometry].
    """

    def __init__(self, part, source: str = "auto", n_modes: int = 6, model: str | None = None, solid_options=None):
        from thinwall.pipelines.solid import choose_model

        self.part = part
        self.wall = part.wall()
        self.model, self.model_reason = choose_model(part, model)
        if self.model == "solid" and source == "auto":
            source = "fe"   # --model solid asks for the solid's modes, not the tap tests
        self.source = frf_source(part, source)
        if self.source == "measured":
            self._frfs, self._how = _fitted_frfs(part)
        else:
            from stiffness.modal import modal_analysis
            from stiffness.registry import build_map

            if self.model == "solid":
                from thinwall.pipelines.control import part_stiffness_map

                self.map, self._how = part_stiffness_map(part, model="solid", solid_options=solid_options)
            else:
                self.map = build_map("plate", wall=self.wall, thickness=part.thickness_field())
            self.basis = modal_analysis(self.map, n_modes)
            # one damping setting per part, as `thinwall frf` uses it: material.fe_damping
            self.damping = part.material.fe_damping
            self.damping_ratio = float(part.material.damping_ratio)

    def check(self, x, y, option: str = "--x/--y") -> None:
        """Refuse points off the wall, on a clamped edge (FE) or outside the tapped points (measured)."""
        import numpy as np

        self.wall.check_points(x, y)
        if self.source == "fe" and self.model == "solid":
            # the solid at the point itself (one load case), not its whole sample grid
            for xi, yi in zip(np.atleast_1d(x), np.atleast_1d(y)):
                self.map.solid.face_points(float(xi), float(yi))   # refuses a point off the machined face
        elif self.source == "fe":
            for xi, yi in zip(np.atleast_1d(x), np.atleast_1d(y)):
                if math.isinf(float(self.map.stiffness_N_per_mm(float(xi), float(yi)))):
                    raise InvalidParameterError(f"{option} ({xi:g}, {yi:g}) mm lies on a clamped edge of "
                                                f"{self.part.label}: the wall does not move there")

    def frf(self, x: float, y: float):
        """The unsupported wall's direct receptance at (x, y) as a ``stiffness.frf.ModalFRF``."""
        if self.source == "measured":
            return self._measured(x, y)
        from stiffness.modal import point_frf

        return point_frf(self.map, x, y, modes=self.basis, damping=self.damping, damping_ratio=self.damping_ratio)

    def at(self, x: float, y: float, contact: SupportContact | None = None):
        """``(stability.WallDynamics, warnings)`` at (x, y), the support head coupled there if given."""
        k, c = (contact.stiffness_N_per_mm, contact.damping_Ns_per_mm) if contact is not None else (0.0, 0.0)
        if self.source == "measured":
            from stability import WallDynamics

            base, warned = WallDynamics.from_modal_frf(self._measured(x, y))
            return (base.with_support(k, c) if k > 0 or c > 0 else base), list(warned)
        from stability.support import wall_dynamics_from_fe

        zeta = self.damping_ratio if self.damping == "modal" else None  # None: Rayleigh, alpha = 1, beta = 2e-5
        return wall_dynamics_from_fe(self.map, x, y, modes=self.basis, damping_ratio=zeta,
                                     support_stiffness_N_per_mm=k, support_damping_Ns_per_mm=c)

    def describe(self) -> dict:
        if self.source == "measured":
            return {"frf": "measured", "frf_fit": self._how, "model": "measured"}
        fe_model = self._how if self.model == "solid" else f"plate of the part's wall ({self.map.name})"
        return {"frf": "fe", "model": self.model, "model_reason": self.model_reason, "fe_model": fe_model,
                "fe_modes": int(self.basis.natural_frequency_Hz.size),
                "damping": (f"modal {self.damping_ratio:g} (material.damping_ratio)" if self.damping == "modal"
                            else "Rayleigh alpha = 1 1/s, beta = 2e-5 s (material.fe_damping = rayleigh)")}

    def _measured(self, x: float, y: float):
        from stiffness import interpolate_modal
        from thinwall_base.errors import OutOfDomainError

        frfs = self._frfs
        if len(frfs) == 1:
            only = frfs[0]
            if (only.x_mm, only.y_mm) != (x, y):
                raise InvalidParameterError(f"--x {x:g} --y {y:g}: the part has one measured FRF, at "
                                            f"({only.x_mm:g}, {only.y_mm:g}) mm; nothing to interpolate (use --frf fe)")
            return only
        try:
            return interpolate_modal(frfs, x, y)
        except OutOfDomainError as exc:
            raise InvalidParameterError(f"--x {x:g} --y {y:g}: {str(exc).split('; pass')[0]} (use --frf fe for the "
                                        "FE model of the part's wall)") from None


def identify_contact(part, wall: PartDynamics):
    """The head's k and c fitted to the part's ``measurements.frf_supported`` (None if it has none).

    The unsupported wall at the tapped point comes from ``wall`` (the part's own tap tests, fitted,
    or its FE plate); the contact law from ``support.head`` (default linear, as a roller or pad).
    Every supported test must be at the same point.
    """
    from stiffness import read_frf
    from stiffness.contact import support_head
    from stiffness.contact_fit import SupportedTap, fit_contact

    taps = part.measurements.frf_supported
    if not taps:
        return None
    points = {(x, y) for _, _, x, y in taps}
    if len(points) > 1:
        raise InvalidParameterError(f"{part.label}: measurements.frf_supported: tests at {len(points)} points; "
                                    "give them at one tapped point")
    (x, y), = points
    head = support_head(part.support.head) if part.support.head else None
    law = head.law if head else "linear"
    reference = head.reference_force_N if head else min(f for f, *_ in taps)
    measured = [(force, read_frf(path)) for force, path, _, _ in taps]
    fit = fit_contact(wall.frf(x, y).receptance_mm_per_N,
                      [SupportedTap(force, m.freq_Hz, m.receptance_mm_per_N, str(m.source)) for force, m in measured],
                      law=law, reference_force_N=reference)
    return fit, (x, y)


def contact_interval_lobes(process, wall: PartDynamics, x: float, y: float, fit, force_N: float, rpm, **kw) -> list:
    """Lowest sdm limit at (x, y) with the identified contact and at each end of each parameter's interval.

    Returns records {parameter, end, stiffness_N_per_mm, damping_Ns_per_mm, lowest_limit_mm}. [N/mm], [N s/mm], [mm]
    """
    import numpy as np

    from stability.lobes import stability_lobes

    base = fit.coupling(force_N)
    cases = [("identified", "", base.stiffness_N_per_mm, base.damping_Ns_per_mm)]
    for name, (lo, hi) in fit.intervals.items():
        if name == "robot_stiffness_N_per_mm":
            continue
        for end, value in (("low", lo), ("high", hi)):
            c = fit.coupling(force_N, **{name: value})
            cases.append((name, end, c.stiffness_N_per_mm, c.damping_Ns_per_mm))
    out = []
    for name, end, k, c in cases:
        contact = SupportContact(k, c, "identified")
        dyn, _ = wall.at(x, y, contact)
        lb = stability_lobes(process, dyn, rpm, **kw)
        d = lb.depth_limit_mm[np.isfinite(lb.depth_limit_mm)]
        out.append({"parameter": name, "end": end, "stiffness_N_per_mm": k, "damping_Ns_per_mm": c,
                    "lowest_limit_mm": float(d.min()) if d.size else None})
    return out
