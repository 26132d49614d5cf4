"""One registry of the support controllers, looked up by name.

=========  ==========================================================  =====================
name       what it does                                                 source
=========  ==========================================================  =====================
none       no support (Fs = 0): the benchmark                           thesis §4.2.1, §4.3.1
fcm        PID holding the support force at a target                    thesis §3.4.2, §4.2.2
fmm        PID driving the total force Fw = Fs - Fc to 0                thesis §3.4.3, Eq 4.1
tcm        PID driving the thickness error (= SLE) to 0                 thesis §3.4.4, Eq 4.2
fmm-gs     FMM with its gains scheduled on k(x): k_ref/k(x)             beyond the thesis (b)
tcm-ff     TCM plus the planner's push as feedforward                   beyond the thesis (c)
planner    the planned push alone (feedforward, no feedback)            beyond the thesis (a)
=========  ==========================================================  =====================

Every controller outputs the support robot's push dz [mm]; Fs = k(x) dz.
"""

from __future__ import annotations

from dataclasses import dataclass

from controllers.pid import PIDGains
from thinwall_base.errors import InputFileError, UnknownModelError

__all__ = ["ControllerSpec", "controller_spec", "available_controllers", "default_gains", "SIGNALS",
           "THESIS_CONTROLLERS"]

#: Measured signals: name -> (unit, plant sign d(signal)/d(push), why, for error messages)
SIGNALS = {
    "support_force": ("N", +1, "the support force grows with the push (dFs/ddz = k > 0)"),
    "total_force": ("N", +1, "the total force Fw = Fs - Fc grows with the push (dFw/ddz = k^2/(k + dFc/da) > 0)"),
    "thickness_error": ("mm", -1, "pushing the wall into the tool removes material, so the thickness "
                                  "error falls as the push grows (dSLE/ddz = -k/(k + dFc/da) < 0)"),
}

#: The controllers the thesis itself simulates.
THESIS_CONTROLLERS = ("none", "fcm", "fmm", "tcm")


@dataclass(frozen=True, slots=True, kw_only=True)
class ControllerSpec:
    """What a controller measures and how it acts.

    Parameters
    ----------
    name : str
        Registry name. [-]
    description : str
        One line. [-]
    signal : str or None
        Measured signal (a key of :data:`SIGNALS`), None without feedback. [-]
    gains_key : str or None
        Section of the ``controller_gains`` parameter set giving the default gains. [-]
    feedforward : bool
        Adds the planner's push profile. [-]
    scheduled : bool
        Gains scaled by k_ref / k(x) every period. [-]
    source : str
        Thesis section or "beyond the thesis". [-]
    """

    name: str
    description: str
    signal: str | None
    gains_key: str | None
    feedforward: bool = False
    scheduled: bool = False
    source: str = ""

    @property
    def has_feedback(self) -> bool:
        return self.signal is not None

    @property
    def plant_sign(self) -> int:
        return SIGNALS[self.signal][1] if self.signal else 0

    @property
    def supported(self) -> bool:
        """False only for "none" (no support robot). [-]"""
        return self.signal is not None or self.feedforward


_REGISTRY = {spec.name: spec for spec in (
    ControllerSpec(name="none", description="unsupported wall (no support robot)", signal=None,
                   gains_key=None, source="thesis §4.2.1, §4.3.1"),
    ControllerSpec(name="fcm", description="force control: PID holding the support force at a target",
                   signal="support_force", gains_key="fmm", source="thesis §3.4.2, §4.2.2"),
    ControllerSpec(name="fmm", description="force minimisation: PID driving Fw = Fs - Fc to 0",
                   signal="total_force", gains_key="fmm", source="thesis §3.4.3, Eq 4.1"),
    ControllerSpec(name="tcm", description="thickness control: PID driving the thickness error (SLE) to 0",
                   signal="thickness_error", gains_key="tcm", source="thesis §3.4.4, Eq 4.2"),
    ControllerSpec(name="fmm-gs", description="FMM with gains scheduled on the stiffness map, k_ref/k(x)",
                   signal="total_force", gains_key="fmm", scheduled=True, source="beyond the thesis (b)"),
    ControllerSpec(name="tcm-ff", description="TCM plus the planned push as feedforward",
                   signal="thickness_error", gains_key="tcm", feedforward=True, source="beyond the thesis (c)"),
    ControllerSpec(name="planner", description="planned push from the stiffness map, the force model and a "
                   "position-error estimate, within the force limit (no feedback)", signal=None,
                   gains_key=None, feedforward=True, source="beyond the thesis (a)"),
)}


def available_controllers() -> list[str]:
    """Registry names, in the order of the table above."""
    return list(_REGISTRY)


def controller_spec(name: str) -> ControllerSpec:
    """The spec of ``name``; an unknown name lists the known ones."""
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise UnknownModelError(
            f"unknown controller {name!r}; known controllers: {', '.join(available_controllers())}") from None


def default_gains(name: str) -> PIDGains | None:
    """Eq 4.1 (fmm, fmm-gs and fcm) or Eq 4.2 (tcm, tcm-ff) from ``controller_gains``; None without feedback.

    FCM has no usable gains in the thesis: the D.1/§5.2.1.1 values (Kp = 0.00021,
    Ti = 0.0004 s, Td = 50 s at T = 4 ms) give a derivative gain Kp*Td/T = 2.6 mm/N
    per sample and are implausible as printed. FCM maps a force error to a push
    through the same plant gain k as FMM, so it uses Eq 4.1.
    """
    spec = controller_spec(name)
    if spec.gains_key is None:
        return None
    import calibration_data

    params, _meta = calibration_data.load_parameters("controller_gains")
    try:
        section = params[spec.gains_key]
        unit = SIGNALS[spec.signal][0]
        return PIDGains(kp=float(section["kp"]), ki=float(section["ki"]), kd=float(section["kd"]),
                        input_unit=unit, output_unit="mm")
    except KeyError as exc:
        raise InputFileError(f"controller_gains lacks {exc} in [{spec.gains_key}]") from None
