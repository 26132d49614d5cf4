"""Virtual machining on a user's part or a scenario: ``thinwall simulate`` and the report's section.

Builds what :func:`simulation.simulate_pass` needs from a part file (its scenario, the FE plate of its
wall and the plate's modes, its support head's contact) or from a scenario and ``--mode`` values,
wraps the existing support controllers (``controllers.pid``: FCM, FMM, TCM with the thesis's gains,
``controllers.registry.default_gains``) in the simulation's controller interface, and evaluates the
shortcut SLE models (``sle_models`` registry) on the same line for comparison.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sle_models.simulated import shortcut_sle
from thinwall_base.errors import InvalidParameterError

__all__ = ["PIDSupportController", "LOOP_CONTROLLERS", "wall_from_part", "wall_from_modes", "modes_from_text",
           "with_tool_tip", "shortcut_sle",
           "support_head"]

#: The controllers that can run in the simulation's loop (a measured signal the simulation produces).
LOOP_CONTROLLERS = ("fcm", "fmm", "tcm")


class PIDSupportController:
    """A thesis controller (``controllers.pid`` discrete PID) in the simulation's loop.

    FCM holds the mean support force at ``target_force_N`` (default the preload); FMM drives the mean
    total force Fs - Fc to 0; TCM drives the mean SLE generated at the head's height to 0. The push
    starts at the head's initial push (the PID's feedforward) and is kept >= 0 (the head cannot pull).
    The measurement is the previous control period's (``algebraic=False``: a PLC reading a sensor).
    """

    def __init__(self, name: str, *, initial_push_mm: float = 0.0, target_force_N: float = 0.0,
                 period_s: float = 0.01, gains=None):
        from controllers.pid import DiscretePID, PIDState, check_gain_signs
        from controllers.registry import SIGNALS, controller_spec, default_gains

        if name not in LOOP_CONTROLLERS:
            raise InvalidParameterError(f"--controller must be one of {', '.join(LOOP_CONTROLLERS)} in the "
                                        f"simulation, got {name!r}")
        spec = controller_spec(name)
        self.name = name
        self.signal = spec.signal
        self.gains = gains or default_gains(name)
        check_gain_signs(self.gains, SIGNALS[spec.signal][1], controller=name, plant=SIGNALS[spec.signal][2])
        self.pid = DiscretePID(gains=self.gains, period_s=period_s)
        self.period_s = float(period_s)
        self.state = PIDState()
        self.feedforward = float(initial_push_mm)
        self.setpoint = float(target_force_N) if spec.signal == "support_force" else 0.0
        self.history: list[dict] = []

    def push_mm(self, measurement: dict) -> float:
        from controllers.pid import pid_output

        if self.signal == "support_force":
            value = measurement["support_force_N"]
        elif self.signal == "total_force":
            value = measurement["support_force_N"] - measurement["cutting_force_N"]
        else:
            value = measurement["sle_mm"]
        if not math.isfinite(value):  # no surface generated at the head's height this period: hold
            return self.feedforward + self.state.feedback_output
        push, error, self.state = pid_output(self.pid, self.state, setpoint=self.setpoint, offset=value, slope=0.0,
                                             lower=0.0, upper=math.inf, feedforward=self.feedforward,
                                             algebraic=False)
        self.history.append({"time_s": measurement["time_s"], "x_mm": measurement["x_mm"], "measured": value,
                             "error": error, "push_mm": push})
        return push


def modes_from_text(texts, option: str = "--mode") -> tuple[list, list, list]:
    """``FN,ZETA,K`` texts (repeatable option) -> (f [Hz], zeta [-], k [N/mm]) lists; errors name ``option``."""
    from thinwall.cli._common import parse_float_list

    rows = [parse_float_list(t, option=option, count=3) for t in texts]
    for fn, zeta, k in rows:
        if fn <= 0 or not 0 <= zeta < 1 or k <= 0:
            raise InvalidParameterError(f"{option} {fn:g},{zeta:g},{k:g}: need FN_HZ > 0, 0 <= ZETA < 1, K_N_PER_MM > 0")
    f, z, k = (list(v) for v in zip(*rows))
    return f, z, k


def wall_from_modes(texts) -> tuple:
    """``--mode FN,ZETA,K`` (repeatable) -> (ModalWall, ModalFRF) at the cutting point."""
    from simulation import ModalWall
    from stiffness.frf import ModalFRF

    f, z, k = modes_from_text(texts)
    frf = ModalFRF(natural_frequency_Hz=f, damping_ratio=z, modal_compliance_mm_per_N=[1.0 / v for v in k])
    return ModalWall.from_modes(f, z, k), frf


def with_tool_tip(wall, frf_at, *, tool_modes=None, tool_frf=None) -> tuple:
    """The wall plus the tool tip's modes (``--tool-mode`` texts or a tap-test file fitted by
    ``stability.tool``): (ModalWall, FRF function of the relative tool-wall receptance, description, warnings).

    ``frf_at(x) -> ModalFRF`` (or None) is the wall's FRF for the frequency model; the tool's modes are
    appended to it, so the shortcut sees the same relative FRF as the simulation.
    """
    import dataclasses as dc

    import numpy as np

    warnings = []
    if tool_modes and tool_frf:
        raise InvalidParameterError("give the tool tip as --tool-mode or as --tool-frf, not both")
    if tool_modes:
        f, z, k = modes_from_text(tool_modes, option="--tool-mode")
        described = "--tool-mode " + " ".join(tool_modes)
    else:
        from stability.tool import tool_dynamics_from_file

        _, modal, warnings = tool_dynamics_from_file(tool_frf)
        c = np.asarray(modal.modal_compliance_mm_per_N, dtype=float)
        if np.any(c <= 0):
            raise InvalidParameterError(f"--tool-frf {tool_frf}: a fitted mode has a modal compliance <= 0 mm/N "
                                        "(a direct tip FRF is needed)")
        f, z, k = list(modal.natural_frequency_Hz), list(modal.damping_ratio), list(1.0 / c)
        described = f"tool tip tap test {tool_frf} ({len(f)} fitted modes)"
    combined = wall.with_tool_modes(f, z, k)
    if frf_at is None:
        return combined, None, described, warnings

    def relative_frf(x):
        frf = frf_at(x)
        return dc.replace(frf, natural_frequency_Hz=np.concatenate([frf.natural_frequency_Hz, f]),
                          damping_ratio=np.concatenate([frf.damping_ratio, z]),
                          modal_compliance_mm_per_N=np.concatenate([frf.modal_compliance_mm_per_N,
                                                                    1.0 / np.asarray(k, dtype=float)]))

    return combined, relative_frf, described, warnings


def wall_from_part(part, n_modes: int):
    """The FE plate of the part's wall and its lowest ``n_modes`` modes as a ModalWall (and the PartDynamics)."""
    from simulation import ModalWall
    from thinwall.pipelines.stability import PartDynamics

    dyn = PartDynamics(part, "fe", n_modes)
    wall = ModalWall.from_fe(dyn.map, dyn.basis, dyn.damping_ratio,
                             source=f"FE plate of {part.label} ({n_modes} modes, modal damping {dyn.damping_ratio:g})")
    return wall, dyn


def support_head(*, stiffness_N_per_mm, damping_Ns_per_mm, preload_N, fixed_x_mm=None, bilateral=False,
                 height_mm=None, source=""):
    """A :class:`simulation.SupportHead`, or None when there is no head (no preload and no stiffness)."""
    from simulation import SupportHead
    from stability.support import ANCHORED_CONTACT_DAMPING_NS_PER_MM, ANCHORED_CONTACT_STIFFNESS_N_PER_MM

    if not preload_N and not stiffness_N_per_mm:
        return None
    if not stiffness_N_per_mm:
        # a push without a contact law: the project's anchored ball-caster pair (stability.support)
        stiffness_N_per_mm, damping_Ns_per_mm = ANCHORED_CONTACT_STIFFNESS_N_PER_MM, (
            damping_Ns_per_mm if damping_Ns_per_mm is not None else ANCHORED_CONTACT_DAMPING_NS_PER_MM)
        source = "stability.support anchored ball-caster contact (k, c not measured)"
    return SupportHead(stiffness_N_per_mm=stiffness_N_per_mm, damping_Ns_per_mm=damping_Ns_per_mm or 0.0,
                       preload_N=preload_N or 0.0, unilateral=not bilateral,
                       motion="fixed" if fixed_x_mm is not None else "with-tool", fixed_x_mm=fixed_x_mm,
                       height_mm=height_mm, source=source)


def scenario_at(scenario, *, rpm=None, depth_mm=None, radial_depth_mm=None):
    """``scenario`` with the cut's speed and depths replaced where given."""
    changes = {k: float(v) for k, v in (("rpm", rpm), ("axial_depth_mm", depth_mm),
                                         ("radial_depth_mm", radial_depth_mm)) if v is not None}
    return dataclasses.replace(scenario, cut=dataclasses.replace(scenario.cut, **changes)) if changes else scenario
