"""Contact between the support and the wall, and the geometry that breaks it (thesis §4.3.4.3).

The support (a ball caster) can only push. Two things end the contact the
controllers rely on, and a run reports both instead of failing:

* ``support_force_zero``: the controller withdrew the push to zero (a
  caster cannot pull), so the support force Fs = k dz is 0;
* ``cutting_force_zero``: the cutting force that presses the wall onto the
  support (Fz > 0 with the negative helix, §3.2.3.2, §4.3.1) drops to zero
  between teeth. This is the FMM failure of §4.3.4.3 (Fig 4.23: "the cutting
  forces quickly oscillate between 53.5 N and 0 N"): with nothing pressing
  the wall onto the caster, a force-minimising controller withdraws the
  robot. The thesis counts it as a loss of contact only for the controllers
  that balance the cutting force (FMM; "not a problem with TCM"), so
  :attr:`ContactReport.contact_lost` does the same; the event is listed for
  every controller. (In peripheral milling the force comes in pulses and is
  zero between them for any cut narrower than the tooth pitch.)

Geometric criterion. A flute touches the work over its engaged arc
acos(1 - 2b/D) (up or down milling alike), and the helix spreads that contact
over a further lag 2 tan|beta| a/D along the depth (Eq 3.3). The cutting
force never vanishes while the next flute enters before the previous one has
left, i.e. while

    acos(1 - 2 b/D) + 2 tan|beta| a / D  >=  2 pi / N,

so the critical radial immersion is b/D = (1 - cos(2 pi/N - 2 tan|beta| a/D))/2.
For Table 4.2 (N = 3, beta = -35 deg, a = 2 mm, D = 12 mm) that is 64.31 %:
between the 64 % that failed and the 65 % that worked in Table 4.5. The
discretised force model cuts the depth into discs whose centres span
a - a/n_discs, so its own threshold is slightly higher and tends to 64.31 %
as the discs get thinner; :func:`min_force_over_period` evaluates it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["ContactEvent", "ContactReport", "EngagementGeometry", "engagement_geometry",
           "critical_radial_immersion_pct", "min_force_over_period", "monitor_contact", "CONTACT_EVENT_KINDS",
           "contact_force_needed_N"]

CONTACT_EVENT_KINDS = {
    "support_force_zero": "the support withdrew: push <= 0, support force 0 (a caster cannot pull)",
    "cutting_force_zero": "the cutting force pressing the wall onto the support reached 0",
    "tool_out_of_cut": "the wall was pushed out of the tool's reach (effective depth 0)",
}


@dataclass(frozen=True, slots=True, kw_only=True)
class ContactEvent:
    """One kind of contact loss during a run.

    Parameters
    ----------
    kind : str
        A key of :data:`CONTACT_EVENT_KINDS`. [-]
    first_time_s : float
        First time it happened, from the start of the pass. [s]
    first_s_mm, first_x_mm, first_y_mm : float
        Where: distance along the path and workpiece coordinates. [mm]
    samples : int
        Samples at which it held (0 if only the fine angle check found it). [-]
    fraction : float
        Fraction of the pass's samples. [-]
    detected_by : str
        "samples" or "fine angle check" (zero-force gaps narrower than the sampling). [-]
    """

    kind: str
    first_time_s: float
    first_s_mm: float
    first_x_mm: float
    first_y_mm: float
    samples: int
    fraction: float
    detected_by: str = "samples"

    @property
    def description(self) -> str:
        return CONTACT_EVENT_KINDS[self.kind]

    def as_dict(self) -> dict:
        return {"kind": self.kind, "description": self.description, "first_time_s": self.first_time_s,
                "first_s_mm": self.first_s_mm, "first_x_mm": self.first_x_mm, "first_y_mm": self.first_y_mm,
                "samples": self.samples, "fraction": self.fraction, "detected_by": self.detected_by}


@dataclass(frozen=True, slots=True, kw_only=True)
class ContactReport:
    """Contact monitoring of one run.

    Parameters
    ----------
    events : tuple of ContactEvent
        What happened (empty if contact held). [-]
    supported : bool
        False for the unsupported run, where there is no contact to lose. [-]
    relies_on_cutting_force : bool
        The controller balances the cutting force (FMM), so a zero cutting force
        loses the contact (module docstring). [-]
    """

    events: tuple = ()
    supported: bool = True
    relies_on_cutting_force: bool = False

    @property
    def contact_lost(self) -> bool:
        kinds = {"support_force_zero"} | ({"cutting_force_zero"} if self.relies_on_cutting_force else set())
        return self.supported and any(e.kind in kinds for e in self.events)

    def event(self, kind: str) -> ContactEvent | None:
        return next((e for e in self.events if e.kind == kind), None)

    def as_dict(self) -> dict:
        return {"contact_lost": self.contact_lost, "supported": self.supported,
                "relies_on_cutting_force": self.relies_on_cutting_force,
                "events": [e.as_dict() for e in self.events]}


@dataclass(frozen=True, slots=True, kw_only=True)
class EngagementGeometry:
    """Angular extent of one flute's contact against the tooth pitch. [deg]"""

    engaged_arc_deg: float
    helix_lag_deg: float
    pitch_deg: float

    @property
    def contact_span_deg(self) -> float:
        return self.engaged_arc_deg + self.helix_lag_deg

    @property
    def gap_deg(self) -> float:
        """Rotation per pitch with no flute in the cut (0 if the force never vanishes). [deg]"""
        return max(0.0, self.pitch_deg - self.contact_span_deg)

    @property
    def continuous(self) -> bool:
        return self.contact_span_deg >= self.pitch_deg


def engagement_geometry(tool, radial_depth_mm: float, axial_depth_mm: float) -> EngagementGeometry:
    """Engaged arc acos(1 - 2b/D), helix lag 2 tan|beta| a/D and the largest tooth pitch. [deg]"""
    if not (radial_depth_mm > 0 and axial_depth_mm > 0):
        raise InvalidParameterError("engagement geometry needs radial and axial depths > 0 mm")
    ratio = min(1.0, radial_depth_mm / tool.diameter_mm)
    arc = math.acos(1.0 - 2.0 * ratio)
    lag = 2.0 * math.tan(math.radians(abs(tool.helix_deg))) * axial_depth_mm / tool.diameter_mm
    pitch = max(tool.pitch_deg) if tool.pitch_deg is not None else 360.0 / tool.flutes
    return EngagementGeometry(engaged_arc_deg=math.degrees(arc), helix_lag_deg=math.degrees(lag), pitch_deg=pitch)


def critical_radial_immersion_pct(tool, axial_depth_mm: float) -> float:
    """Radial immersion b/D below which the cutting force drops to zero between teeth. [%]

    0 if the helix lag alone covers the pitch; 100 if even slotting leaves a gap.
    """
    pitch = math.radians(max(tool.pitch_deg) if tool.pitch_deg is not None else 360.0 / tool.flutes)
    lag = 2.0 * math.tan(math.radians(abs(tool.helix_deg))) * axial_depth_mm / tool.diameter_mm
    needed = pitch - lag   # engaged arc the flute must cover itself
    if needed <= 0:
        return 0.0
    if needed >= math.pi:
        return 100.0
    return 100.0 * (1.0 - math.cos(needed)) / 2.0


def min_force_over_period(process, depth_mm: float, *, angle_step_deg: float = 0.02,
                          disc_height_mm: float = 0.01) -> float:
    """Smallest deflecting force over one force period at a constant depth, finely sampled. [N]

    Calls :func:`forcecoef.model.cutting_forces` directly (not the table), with
    angle steps far below the zero-force gaps of §4.3.4.3 (a fraction of a degree).

    Parameters
    ----------
    process : controllers.process.Process
        The cut (its depth of the deflecting kind is replaced by ``depth_mm``). [-]
    depth_mm : float
        Effective axial (face) or radial (peripheral) depth. [mm]
    angle_step_deg : float
        Angle spacing. [deg]
    disc_height_mm : float
        Axial disc height of the force model. [mm]
    """
    from forcecoef.scenario import force_period_rad

    if depth_mm <= 0:
        return 0.0
    period = force_period_rad(process.tool)
    phi = np.arange(int(math.ceil(math.degrees(period) / angle_step_deg))) * math.radians(angle_step_deg)
    n_discs = process.disc_count(disc_height_mm, depth_mm)
    return float(np.min(process.deflecting_force_N(phi, depth_mm, n_discs=n_discs)))


def _first_event(kind: str, mask: np.ndarray, samples, detected_by: str = "samples") -> ContactEvent:
    i = int(np.flatnonzero(mask)[0])
    return ContactEvent(kind=kind, first_time_s=float(samples.time_s[i]), first_s_mm=float(samples.s_mm[i]),
                        first_x_mm=float(samples.x_mm[i]), first_y_mm=float(samples.y_mm[i]),
                        samples=int(np.count_nonzero(mask)) if detected_by == "samples" else 0,
                        fraction=float(np.mean(mask)) if detected_by == "samples" else 0.0,
                        detected_by=detected_by)


def _largest_gap_depth(process, candidates: np.ndarray) -> float:
    """Largest of the sorted candidate depths at which the force reaches 0 in a period (bisection:
    a smaller depth has a shorter helix lag, hence a wider gap). The smallest must have a gap. [mm]"""
    lo, hi = 0, candidates.size - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if min_force_over_period(process, float(candidates[mid])) <= 0.0:
            lo = mid
        else:
            hi = mid - 1
    return float(candidates[lo])


def monitor_contact(*, supported: bool, relies_on_cutting_force: bool, process, samples, push_mm,
                    cutting_force_N, depth_mm, fine_check: bool) -> ContactReport:
    """Contact events of a simulated pass (module docstring).

    Parameters
    ----------
    supported : bool
        The run has a support (False for the unsupported run). [-]
    relies_on_cutting_force : bool
        The controller balances the cutting force (FMM). [-]
    process : controllers.process.Process
        The cut. [-]
    samples : controllers.sampling.PassSamples
        Times, places and control periods of the samples. [-]
    push_mm, cutting_force_N, depth_mm : ndarray
        Per sample: push [mm], deflecting force on the tool [N], effective depth [mm].
    fine_check : bool
        Also look for zero-force gaps narrower than the sampling (:func:`min_force_over_period`). [-]
    """
    events = []
    if supported:
        no_push = push_mm <= 0.0
        if np.any(no_push):
            events.append(_first_event("support_force_zero", no_push, samples))
    depth = depth_mm
    zero_force = (cutting_force_N <= 0.0) & (depth > 0)
    if np.any(zero_force):
        events.append(_first_event("cutting_force_zero", zero_force, samples))
    elif fine_check and np.any(depth > 0):
        # gaps narrower than the sampling: the smallest depth has the shortest helix lag, the widest gap
        positive = depth[depth > 0]
        if min_force_over_period(process, float(positive.min())) <= 0.0:
            period_min = np.minimum.reduceat(np.where(depth > 0, depth, np.inf), samples.starts)
            candidates = np.unique(period_min[np.isfinite(period_min)])
            gap_periods = period_min <= _largest_gap_depth(process, candidates)
            mask = gap_periods[samples.period]
            events.append(_first_event("cutting_force_zero", mask, samples, detected_by="fine angle check"))
    out_of_cut = depth <= 0
    if np.any(out_of_cut):
        events.append(_first_event("tool_out_of_cut", out_of_cut, samples))
    return ContactReport(events=tuple(events), supported=supported, relies_on_cutting_force=relies_on_cutting_force)


def contact_force_needed_N(process, stiffness_N_per_mm, *, contact_stiffness_N_per_mm: float | None = None,
                           disc_height_mm: float = 0.025, angle_step_deg: float = 0.1) -> float:
    """Smallest mean support force that keeps the caster on the wall over the pass. [N]

    The robot holds its push over a control period while the cutting force pulses
    with the teeth. With the caster held, the contact force follows the cutting force,
    P(t) = P_mean - c (Fc_mean - Fc(t)), c = kc/(k + kc) for a contact stiffness kc
    (1 for a rigid contact). It stays >= 0 through the lowest force of the tooth
    period only if P_mean >= c (Fc_mean - Fc_min), at the nominal depth; the pass needs
    the largest of these along the path.

    Parameters
    ----------
    process : controllers.Process
        The cut. [-]
    stiffness_N_per_mm : array_like
        Wall stiffness along the path. [N/mm]
    contact_stiffness_N_per_mm : float or None
        Caster contact stiffness kc; None = rigid. [N/mm]
    disc_height_mm, angle_step_deg : float
        Force model discretisation [mm] and angle spacing over one force period [deg].
    """
    from forcecoef.scenario import force_period_rad

    d0 = process.nominal_depth_mm
    period = force_period_rad(process.tool)
    phi = np.arange(int(math.ceil(math.degrees(period) / angle_step_deg))) * math.radians(angle_step_deg)
    force = process.deflecting_force_N(phi, d0, n_discs=process.disc_count(disc_height_mm, d0))
    swing = float(np.mean(force) - np.min(force))
    if contact_stiffness_N_per_mm is None:
        return swing
    k = np.asarray(stiffness_N_per_mm, dtype=float)
    kc = float(contact_stiffness_N_per_mm)
    return float(np.max(swing * kc / (k + kc)))
