"""The flexible tool: its tip FRF and the relative tool-wall dynamics.

The cutting force acts on the tool and, opposite, on the wall; the chip sees
their relative displacement along the wall's normal (tool-frame Y). With the
tool and the wall two independent structures, the relative receptance is the
sum of the two direct receptances::

    G_rel(omega) = G_wall(omega) + G_tool(omega)          [mm/N]

In modal form that is the union of the two mode sets (a tool mode does not
move the wall, so it has no shape at the support point): the support head
couples to the wall's modes only. :func:`relative_dynamics` builds that
``WallDynamics``; the stability methods then use it unchanged.

The tool's modes come from ``--tool-mode FN,ZETA,K`` or from a tap test of
the tool tip (UFF58 or the team CSV, read by ``stiffness.read_frf`` and fitted
by ``stiffness.fit_modal``): :func:`tool_dynamics_from_frf`.
"""

from __future__ import annotations

import numpy as np

from stability.dynamics import WallDynamics
from thinwall_base.errors import InvalidParameterError

__all__ = ["relative_dynamics", "tool_dynamics_from_frf", "tool_dynamics_from_file"]


def relative_dynamics(wall: WallDynamics, tool: WallDynamics | None) -> WallDynamics:
    """The tool and the wall as one modal model of their relative displacement (``tool`` None: the wall)."""
    if tool is None:
        return wall
    if tool.has_support:
        raise InvalidParameterError("the tool's dynamics cannot carry a support; give the tool's modes alone")
    support_shape = None
    if wall.has_support:
        s = wall.shape_at_cut if wall.shape_at_support is None else wall.shape_at_support
        support_shape = np.concatenate([s, np.zeros(tool.n_modes)])
    return WallDynamics(natural_frequency_Hz=np.concatenate([wall.natural_frequency_Hz, tool.natural_frequency_Hz]),
                        damping_ratio=np.concatenate([wall.damping_ratio, tool.damping_ratio]),
                        shape_at_cut=np.concatenate([wall.shape_at_cut, tool.shape_at_cut]),
                        shape_at_support=support_shape,
                        support_stiffness_N_per_mm=wall.support_stiffness_N_per_mm,
                        support_damping_Ns_per_mm=wall.support_damping_Ns_per_mm)


def tool_dynamics_from_frf(measured, *, n_modes: int | None = None) -> tuple[WallDynamics, object, list[str]]:
    """Modes of a measured tool-tip FRF (``stiffness.MeasuredFRF``): (dynamics, ModalFRF, warnings)."""
    from stiffness import fit_modal

    fit = fit_modal(measured, n_modes=n_modes)
    dyn, warnings = WallDynamics.from_modal_frf(fit.modes)
    return dyn, fit.modes, [f"tool FRF: {w}" for w in warnings]


def tool_dynamics_from_file(path, *, n_modes: int | None = None) -> tuple[WallDynamics, object, list[str]]:
    """Read a tool tap test (UFF58 ``.uff``/``.unv`` or CSV) and fit its modes, as :func:`tool_dynamics_from_frf`."""
    from stiffness import read_frf

    return tool_dynamics_from_frf(read_frf(path), n_modes=n_modes)
