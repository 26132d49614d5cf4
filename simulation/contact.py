"""The support head as the simulation sees it: a unilateral spring-damper, and its controller.

The contact law is kept behind one small record, :class:`SupportHead` (stiffness
k_s, damping c_s, preload F_s, unilateral or not, moving with the tool or fixed),
so that a richer law (issue 18's support heads as data: roller, pad, ball caster)
can replace the numbers without touching the integrator. The numbers default
to the project's existing contact model: ``stability.support`` (the anchored
ball-caster pair ``ANCHORED_CONTACT_*``) and the thesis's robot that can only
push (``controllers.contact``: "a caster cannot pull").

Law (w_s: wall displacement at the head, away from the tool, i.e. into the head;
p: the head's push toward the tool, set so that p0 = F_s / k_s)::

    F = k_s (w_s + p) + c_s w_s'           in contact (F >= 0)
    F = 0                                  when that would be < 0 (unilateral): contact lost

The head is set before the tool enters so that it pushes with F_s on the wall in
its static equilibrium: w_s0 = -F_s G_ss (G_ss the wall's static compliance at the
head) and p0 = F_s / k_s - w_s0. While the cut goes on, a head under position
control (no controller) is a spring: the mean cutting force compresses it further. While in contact the head's
spring and damper are part of the linear system the integrator propagates
exactly; out of contact they are not, and the head's base push k_s p is the
only thing that changes between the two.

A force controller (FCM, TCM of ``controllers``) moves p every control period.
The simulation sits below ``controllers`` on the import ladder, so it does not
build one: the caller passes any object with ``period_s`` and
``push_mm(measurement) -> float`` (:class:`SupportController`); the ``thinwall``
layer wraps the existing ``controllers.pid`` code in that shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from thinwall_base.errors import InvalidParameterError

__all__ = ["SupportHead", "SupportController", "HEAD_MOTIONS"]

#: How the head moves: with the tool (the support robot opposite the cut) or fixed (a pocket pad).
HEAD_MOTIONS = ("with-tool", "fixed")


@dataclass(frozen=True, slots=True, kw_only=True)
class SupportHead:
    """Contact of the support head with the wall's back face.

    Parameters
    ----------
    stiffness_N_per_mm : float
        Contact stiffness k_s (> 0). [N/mm]
    damping_Ns_per_mm : float
        Contact damping c_s (>= 0). [N s/mm]
    preload_N : float
        Push on the wall at rest, F_s (>= 0). [N]
    unilateral : bool
        The head can only push (True: it loses contact instead of pulling). [-]
    motion : {"with-tool", "fixed"}
        The head follows the cutting point (at ``height_mm``) or stays at ``fixed_x_mm``. [-]
    height_mm : float or None
        Yw of the contact point (None: the middle of the cut's height). [mm]
    fixed_x_mm : float or None
        Xw of a fixed head (default: the middle of the pass). [mm]
    source : str
        Where the numbers come from, for the outputs. [-]
    """

    stiffness_N_per_mm: float
    damping_Ns_per_mm: float = 0.0
    preload_N: float = 0.0
    unilateral: bool = True
    motion: str = "with-tool"
    height_mm: float | None = None
    fixed_x_mm: float | None = None
    source: str = ""

    def __post_init__(self):
        for name, unit, positive in (("stiffness_N_per_mm", "N/mm", True), ("damping_Ns_per_mm", "N*s/mm", False),
                                     ("preload_N", "N", False)):
            value = float(getattr(self, name))
            if not math.isfinite(value) or value < 0 or (positive and value == 0):
                need = "> 0" if positive else ">= 0"
                raise InvalidParameterError(f"support {name} must be finite and {need} {unit}, got {value!r}")
            object.__setattr__(self, name, value)
        if self.motion not in HEAD_MOTIONS:
            raise InvalidParameterError(f"support motion must be one of {', '.join(HEAD_MOTIONS)}, got {self.motion!r}")

    def initial_push_mm(self, static_compliance_mm_per_N: float) -> float:
        """The push p0 that gives the preload on the wall at rest, F_s (1 / k_s + G_ss). [mm]"""
        return self.preload_N * (1.0 / self.stiffness_N_per_mm + float(static_compliance_mm_per_N))

    def as_dict(self) -> dict:
        return {"stiffness_N_per_mm": self.stiffness_N_per_mm, "damping_Ns_per_mm": self.damping_Ns_per_mm,
                "preload_N": self.preload_N, "unilateral": self.unilateral, "motion": self.motion,
                "height_mm": self.height_mm, "fixed_x_mm": self.fixed_x_mm, "source": self.source}


class SupportController(Protocol):
    """A support-force controller in the loop, called once per control period.

    ``push_mm`` receives the period's measurement, a dict with ``support_force_N`` (mean
    contact force), ``sle_mm`` (mean surface location error generated in the period at the
    head's height, nan if none), ``time_s`` and ``x_mm``, and returns the head's push p for
    the next period. [mm]
    """

    period_s: float
    name: str

    def push_mm(self, measurement: dict) -> float: ...
