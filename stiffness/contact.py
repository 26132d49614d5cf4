"""The support robot's head on the wall: contact laws and the coupled FRF.

The head touches the back face opposite the cut. At the contact there are three
things in series between the wall and the robot's flange: the contact itself
(stiffness k_s, damping c_s), and the robot's own compliance 1/k_r (a spring;
None or inf: a rigid robot). Their impedance at frequency f is::

    z(f) = 1 / (1 / (k_s + i 2 pi f c_s) + 1 / k_r)                       [N/mm]

and the wall's direct receptance with the head at the same point becomes::

    H_sup(f) = H(f) / (1 + z(f) H(f))                                       [mm/N]

(exact receptance coupling of a grounded impedance at the driving point: for one
mode with the head at the mode's point it is the single degree of freedom with
k + k_s and c + c_s, which the tests check).

What the head does at 0 Hz depends on how the robot is driven:

* ``control="force"``: the robot's force loop (10 ms, 100 ms settling, thesis
  §4.3.2) holds the mean contact force at Fs, so at 0 Hz the head adds no
  stiffness (z(0) = 0): the static deflection is (F_mean - Fs) H(0), the
  unsupported static compliance. The loop is far too slow to follow the tooth
  passing (hundreds of Hz), so every harmonic sees z(f).
* ``control="position"``: the robot holds its position; the head is a spring at
  0 Hz too (z(0) = series(k_s, k_r)), and Fs is the contact force set before the
  cut (the preload), which moves the wall by Fs H(0).

Contact laws (:data:`CONTACT_LAWS`): ``hertz`` (a ball on the flat back face:
F ~ delta^(3/2), so k(F) = k_ref (F / F_ref)^(1/3), or from the materials and the
ball radius, :func:`hertz_ball_stiffness`), ``linear`` (a rubber roller or pad: k
independent of the push, as a line contact and a bonded pad are to first
order). The shipped heads and the source of each number are in
``calibration_data`` (``support_heads``), read by :func:`support_head`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["CONTACT_LAWS", "CONTROL_MODES", "SupportCoupling", "SupportHead", "coupled_receptance_at_point",
           "hertz_ball_stiffness", "hertz_contact_stiffness", "support_head", "available_support_heads",
           "REFERENCE_FORCE_N"]

CONTACT_LAWS = ("hertz", "linear")
CONTROL_MODES = ("force", "position")
#: Push at which a contact stiffness is quoted (the thesis's lowest tapped support force). [N]
REFERENCE_FORCE_N = 120.0


def hertz_contact_stiffness(force_N, stiffness_at_reference_N_per_mm: float,
                            reference_force_N: float = REFERENCE_FORCE_N):
    """Hertzian point contact: k(F) = k_ref (F / F_ref)^(1/3). [N/mm]"""
    force = np.asarray(force_N, dtype=float)
    if np.any(force < 0) or not (stiffness_at_reference_N_per_mm >= 0 and reference_force_N > 0):
        raise InvalidParameterError("contact stiffness needs forces >= 0 N, k_ref >= 0 N/mm and F_ref > 0 N")
    return stiffness_at_reference_N_per_mm * np.cbrt(force / reference_force_N)


def hertz_ball_stiffness(force_N, *, ball_radius_mm: float, ball_E_MPa: float, ball_poisson: float,
                         flat_E_MPa: float, flat_poisson: float):
    """Tangent stiffness dF/d(delta) of a ball pressed on a flat: (6 F E*^2 R)^(1/3). [N/mm]

    Hertz: delta = (9 F^2 / (16 E*^2 R))^(1/3), 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
    """
    for name, v in (("ball_radius_mm", ball_radius_mm), ("ball_E_MPa", ball_E_MPa), ("flat_E_MPa", flat_E_MPa)):
        if not (math.isfinite(v) and v > 0):
            raise InvalidParameterError(f"{name} must be finite and > 0, got {v!r}")
    e_star = 1.0 / ((1 - ball_poisson**2) / ball_E_MPa + (1 - flat_poisson**2) / flat_E_MPa)
    force = np.asarray(force_N, dtype=float)
    if np.any(force < 0):
        raise InvalidParameterError("contact force must be >= 0 N")
    return np.cbrt(6.0 * force * e_star**2 * ball_radius_mm)


def _check_nonneg(name, value, unit):
    v = float(value)
    if not (math.isfinite(v) and v >= 0):
        raise InvalidParameterError(f"{name} must be finite and >= 0 {unit}, got {value!r}")
    return v


@dataclass(frozen=True, slots=True)
class SupportCoupling:
    """The head at one push: contact k_s, c_s, the robot's stiffness and how the robot is driven.

    Parameters
    ----------
    stiffness_N_per_mm, damping_Ns_per_mm : float
        Contact stiffness k_s and damping c_s. [N/mm], [N s/mm]
    robot_stiffness_N_per_mm : float
        The robot's own stiffness at the flange, in series with the contact (inf: rigid). [N/mm]
    control : {"force", "position"}
        What the robot holds at 0 Hz (module docstring). [-]
    """

    stiffness_N_per_mm: float
    damping_Ns_per_mm: float = 0.0
    robot_stiffness_N_per_mm: float = math.inf
    control: str = "force"

    def __post_init__(self):
        object.__setattr__(self, "stiffness_N_per_mm",
                           _check_nonneg("support stiffness", self.stiffness_N_per_mm, "N/mm"))
        object.__setattr__(self, "damping_Ns_per_mm", _check_nonneg("support damping", self.damping_Ns_per_mm,
                                                                    "N s/mm"))
        kr = float(self.robot_stiffness_N_per_mm)
        if not (kr > 0):
            raise InvalidParameterError(f"robot stiffness must be > 0 N/mm (inf: rigid), got {kr!r}")
        object.__setattr__(self, "robot_stiffness_N_per_mm", kr)
        if self.control not in CONTROL_MODES:
            raise InvalidParameterError(f"control must be one of {', '.join(CONTROL_MODES)}, got {self.control!r}")

    @property
    def present(self) -> bool:
        return self.stiffness_N_per_mm > 0 or self.damping_Ns_per_mm > 0

    def impedance_N_per_mm(self, freq_Hz) -> np.ndarray:
        """z(f): contact in series with the robot; z(0) follows :attr:`control`. [N/mm]"""
        f = np.asarray(freq_Hz, dtype=float)
        contact = self.stiffness_N_per_mm + 1j * 2.0 * math.pi * f * self.damping_Ns_per_mm
        if math.isinf(self.robot_stiffness_N_per_mm):
            z = contact
        else:
            z = np.divide(contact * self.robot_stiffness_N_per_mm, contact + self.robot_stiffness_N_per_mm,
                          out=np.zeros(np.broadcast(contact).shape, dtype=complex), where=contact != 0)
        if self.control == "force":
            z = np.where(f == 0, 0.0, z)
        return np.asarray(z, dtype=complex)

    def couple(self, receptance_mm_per_N, freq_Hz) -> np.ndarray:
        """H_sup = H / (1 + z H) for the wall's direct receptance H at the head's point. [mm/N]"""
        h = np.asarray(receptance_mm_per_N, dtype=complex)
        z = self.impedance_N_per_mm(freq_Hz)
        return h / (1.0 + z * h)

    def as_dict(self) -> dict:
        return {"stiffness_N_per_mm": self.stiffness_N_per_mm, "damping_Ns_per_mm": self.damping_Ns_per_mm,
                "robot_stiffness_N_per_mm": (None if math.isinf(self.robot_stiffness_N_per_mm)
                                             else self.robot_stiffness_N_per_mm), "control": self.control}


def coupled_receptance_at_point(frf, coupling: SupportCoupling, freq_Hz) -> np.ndarray:
    """The supported wall's direct receptance from an unsupported FRF (``receptance_mm_per_N``). [mm/N]"""
    f = np.asarray(freq_Hz, dtype=float)
    return coupling.couple(frf.receptance_mm_per_N(f), f)


@dataclass(frozen=True, slots=True)
class SupportHead:
    """A support head: its contact law, its numbers and where each number comes from.

    ``stiffness_at_reference_N_per_mm`` is None when no source gives one (then the part's tap tests
    or the command line must). ``sources`` maps each field to its source text.
    """

    name: str
    description: str
    law: str
    reference_force_N: float
    stiffness_at_reference_N_per_mm: float | None
    damping_Ns_per_mm: float | None
    force_N: float | None = None
    force_limit_N: float | None = None
    robot_stiffness_N_per_mm: float = math.inf
    sources: dict = field(default_factory=dict)
    notes: str = ""

    def __post_init__(self):
        if self.law not in CONTACT_LAWS:
            raise InvalidParameterError(f"support head {self.name}: law must be one of {', '.join(CONTACT_LAWS)}, "
                                        f"got {self.law!r}")

    def stiffness_at(self, force_N) -> np.ndarray:
        """Contact stiffness at the push ``force_N`` by the head's law. [N/mm]"""
        if self.stiffness_at_reference_N_per_mm is None:
            raise InvalidParameterError(f"support head {self.name}: no contact stiffness is known (no source gives "
                                        "one); identify it from supported tap tests or give it")
        if self.law == "hertz":
            return hertz_contact_stiffness(force_N, self.stiffness_at_reference_N_per_mm, self.reference_force_N)
        force = np.asarray(force_N, dtype=float)
        if np.any(force < 0):
            raise InvalidParameterError("contact force must be >= 0 N")
        return np.where(force > 0, self.stiffness_at_reference_N_per_mm, 0.0)  # no push, no contact

    def coupling(self, force_N: float, *, control: str = "force") -> SupportCoupling:
        """The :class:`SupportCoupling` at one push. [-]"""
        return SupportCoupling(float(self.stiffness_at(force_N)), float(self.damping_Ns_per_mm or 0.0),
                               self.robot_stiffness_N_per_mm, control)


def available_support_heads() -> list[str]:
    """Names of the shipped support heads. [-]"""
    import calibration_data

    params, _ = calibration_data.load_parameters("support_heads")
    return sorted(k for k, v in params.items() if isinstance(v, dict))


def support_head(name: str) -> SupportHead:
    """A shipped support head by name (``calibration_data`` ``support_heads``), with its sources."""
    import calibration_data

    params, _ = calibration_data.load_parameters("support_heads")
    heads = {k: v for k, v in params.items() if isinstance(v, dict)}
    if name not in heads:
        raise InvalidParameterError(f"unknown support head {name!r}; known: {', '.join(sorted(heads))}")
    h = heads[name]
    sources = {k[:-len('_source')]: v for k, v in h.items() if k.endswith("_source")}
    k_ref = h.get("stiffness_at_reference_N_per_mm")
    if k_ref is None and "ball_radius_mm" in h:
        k_ref = float(hertz_ball_stiffness(h["reference_force_N"], ball_radius_mm=h["ball_radius_mm"],
                                           ball_E_MPa=h["ball_E_MPa"], ball_poisson=h["ball_poisson"],
                                           flat_E_MPa=h["flat_E_MPa"], flat_poisson=h["flat_poisson"]))
        sources["stiffness_at_reference_N_per_mm"] = "Hertz ball on flat from the ball and wall materials (above)"
    return SupportHead(name=name, description=h["description"], law=h["law"],
                       reference_force_N=float(h["reference_force_N"]),
                       stiffness_at_reference_N_per_mm=None if k_ref is None else float(k_ref),
                       damping_Ns_per_mm=h.get("damping_Ns_per_mm"), force_N=h.get("force_N"),
                       force_limit_N=h.get("force_limit_N"),
                       robot_stiffness_N_per_mm=float(h.get("robot_stiffness_N_per_mm", math.inf)),
                       sources=sources, notes=h.get("notes", ""))
