"""The wall's modes where the simulation needs them: at every disc of the cut and at the support head.

A :class:`ModalWall` holds mass-normalised modes (unit modal masses): natural
frequencies f_r, damping ratios zeta_r, and a function giving the mode shapes
at any point (x, y) of the wall, normal to it, in mm^0.5 N^-0.5 s^-1 (the
convention of ``stability.dynamics.WallDynamics``). Two sources:

* :meth:`ModalWall.from_modes`: modes given as (f_r, zeta_r, k_r) at the cutting
  point, the same everywhere (a tool-tip or wall FRF of one point: the cut
  moves rigidly over its height, and the support, if any, acts at the cutting point);
* :meth:`ModalWall.from_fe`: the FE model's modes (``stiffness.modal.modal_analysis``),
  whose shapes vary over the height of the cut and along the pass, so the
  machined surface varies over the height by the wall's own bending as well
  as by the helix.

The displacement w is the wall's, normal to it and **away from the tool**
(tool frame -Y in down milling), so w > 0 leaves material: SLE = w at the
instant a flute generates the point (DESIGN.md sign conventions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["ModalWall", "MIN_STEPS_PER_MODE_PERIOD", "check_time_step", "zoh_matrices"]

#: Fewest time steps per period of the highest retained mode that a simulation accepts. [-]
MIN_STEPS_PER_MODE_PERIOD = 20


@dataclass(frozen=True, slots=True, kw_only=True)
class ModalWall:
    """Mass-normalised modes of the wall and their shapes at any point.

    Parameters
    ----------
    natural_frequency_Hz : ndarray (n,)
        Natural frequencies f_r. [Hz]
    damping_ratio : ndarray (n,)
        Modal damping ratios zeta_r. [-]
    shape_at : callable (x_mm, y_mm) -> ndarray (..., n)
        Mode shapes normal to the wall at workpiece points (broadcast arrays). [mm^0.5 N^-0.5 s^-1]
    source : str
        Where the modes come from, for the outputs. [-]
    uniform : bool
        True when the shapes are the same at every point (``from_modes``). [-]
    n_tool_modes : int
        The last modes are the tool tip's (:meth:`with_tool_modes`): they move the cut, not the
        wall, so the support head does not see them (:meth:`head_shape_at`). [-]
    """

    natural_frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    shape_at: Callable
    source: str = ""
    uniform: bool = False
    n_tool_modes: int = 0

    def __post_init__(self):
        f = np.atleast_1d(np.asarray(self.natural_frequency_Hz, dtype=float))
        z = np.broadcast_to(np.asarray(self.damping_ratio, dtype=float), f.shape).copy()
        if f.ndim != 1 or f.size == 0 or np.any(~np.isfinite(f)) or np.any(f <= 0):
            raise InvalidParameterError(f"ModalWall.natural_frequency_Hz must be finite and > 0 Hz, got {f}")
        if np.any(~np.isfinite(z)) or np.any(z < 0) or np.any(z >= 1):
            raise InvalidParameterError(f"ModalWall.damping_ratio must lie in [0, 1), got {z}")
        object.__setattr__(self, "natural_frequency_Hz", f)
        object.__setattr__(self, "damping_ratio", z)

    @classmethod
    def from_modes(cls, natural_frequency_Hz, damping_ratio, stiffness_N_per_mm) -> "ModalWall":
        """Modes (f_r [Hz], zeta_r [-], k_r [N/mm]) at the cutting point, the same at every point."""
        f = np.atleast_1d(np.asarray(natural_frequency_Hz, dtype=float))
        k = np.broadcast_to(np.asarray(stiffness_N_per_mm, dtype=float), f.shape)
        if np.any(~np.isfinite(k)) or np.any(k <= 0):
            raise InvalidParameterError(f"modal stiffness must be finite and > 0 N/mm, got {k}")
        phi = 2.0 * math.pi * f / np.sqrt(k)  # so that phi^2 / omega^2 = 1 / k_r
        phi.flags.writeable = False

        def shape_at(x_mm, y_mm):
            shape = np.broadcast_shapes(np.shape(x_mm), np.shape(y_mm))
            return np.broadcast_to(phi, shape + phi.shape)

        described = ", ".join(f"{a:g} Hz/{b:g}/{c:g} N/mm" for a, b, c in
                              zip(f, np.broadcast_to(damping_ratio, f.shape), k))
        return cls(natural_frequency_Hz=f, damping_ratio=damping_ratio, shape_at=shape_at,
                   source=f"modes at the cutting point ({described})", uniform=True)

    @classmethod
    def from_fe(cls, stiffness_map, basis, damping_ratio, *, source: str = "") -> "ModalWall":
        """The FE model's modes: ``basis`` from ``stiffness.modal.modal_analysis(stiffness_map, n)``.

        ``damping_ratio`` is one ratio for all modes or one per mode. The shapes at a point are
        ``basis.shapes.T @ stiffness_map.load_vector(x, y)`` (the same load vector the FRFs use).
        """
        shapes = np.asarray(basis.shapes)

        def shape_at(x_mm, y_mm):
            x, y = np.broadcast_arrays(np.asarray(x_mm, dtype=float), np.asarray(y_mm, dtype=float))
            if hasattr(stiffness_map, "load_matrix"):
                # all points as one set: one sparse product, and the map's unit checks see the set
                # (a single disc near the free corner is not "a point typed in metres")
                flat = (stiffness_map.load_matrix(x.ravel(), y.ravel()).T @ shapes)
            else:
                flat = [shapes.T @ stiffness_map.load_vector(float(a), float(b))
                        for a, b in zip(x.ravel(), y.ravel())]
            return np.asarray(flat).reshape(x.shape + (shapes.shape[1],))

        f = basis.natural_frequency_Hz
        return cls(natural_frequency_Hz=f, damping_ratio=np.broadcast_to(damping_ratio, f.shape),
                   shape_at=shape_at, source=source or f"FE modes ({getattr(stiffness_map, 'name', 'FE')})")

    def with_tool_modes(self, natural_frequency_Hz, damping_ratio, stiffness_N_per_mm) -> "ModalWall":
        """The wall and the tool tip as one modal model of their relative displacement at the cut.

        The tool's modes (f_r [Hz], zeta_r [-], k_r [N/mm] normal to the wall, e.g. a tap test of the
        tip fitted by ``stability.tool``) add to the wall's: the chip sees the sum of the two
        deflections (the force pushes the tool away from the wall and the wall away from the tool, so
        both leave material), uniform over the cut's height (a rigid tool bending at its tip), and
        none at the support head.
        """
        tool = ModalWall.from_modes(natural_frequency_Hz, damping_ratio, stiffness_N_per_mm)
        phi_tool = np.asarray(tool.shape_at(0.0, 0.0), dtype=float)
        wall_shape = self.shape_at

        def shape_at(x_mm, y_mm):
            w = np.asarray(wall_shape(x_mm, y_mm), dtype=float)
            return np.concatenate([w, np.broadcast_to(phi_tool, w.shape[:-1] + phi_tool.shape)], axis=-1)

        return ModalWall(natural_frequency_Hz=np.concatenate([self.natural_frequency_Hz, tool.natural_frequency_Hz]),
                         damping_ratio=np.concatenate([self.damping_ratio, tool.damping_ratio]), shape_at=shape_at,
                         source=f"{self.source} + tool tip {tool.source.removeprefix('modes at the cutting point ')}",
                         uniform=self.uniform, n_tool_modes=self.n_tool_modes + tool.n_modes)

    def head_shape_at(self, x_mm, y_mm) -> np.ndarray:
        """Mode shapes at the support head: the wall's, zero for the tool's modes. [mm^0.5 N^-0.5 s^-1]"""
        shape = np.array(self.shape_at(x_mm, y_mm), dtype=float)
        if self.n_tool_modes:
            shape[..., -self.n_tool_modes:] = 0.0
        return shape

    def head_compliance_mm_per_N(self, x_mm: float, y_mm: float) -> float:
        """Static compliance of the wall's modes at the head, sum phi^2 / omega^2 (no tool modes). [mm/N]"""
        return float(np.sum(self.head_shape_at(x_mm, y_mm) ** 2 / self.omega_rad_per_s**2))

    @property
    def n_modes(self) -> int:
        return int(self.natural_frequency_Hz.size)

    @property
    def omega_rad_per_s(self) -> np.ndarray:
        return 2.0 * math.pi * self.natural_frequency_Hz

    def static_compliance_mm_per_N(self, x_mm: float, y_mm: float) -> float:
        """Direct static compliance of the retained modes at a point, sum phi^2 / omega^2. [mm/N]"""
        phi = self.shape_at(x_mm, y_mm)
        return float(np.sum(phi**2 / self.omega_rad_per_s**2))

    def receptance_mm_per_N(self, freq_Hz, x_mm: float, y_mm: float) -> np.ndarray:
        """Direct receptance at a point, sum phi^2 / (omega^2 - w^2 + 2 i zeta omega w). [mm/N]"""
        phi = self.shape_at(x_mm, y_mm)
        w = 2.0 * math.pi * np.asarray(freq_Hz, dtype=float)[..., None]
        om = self.omega_rad_per_s
        return np.sum(phi**2 / (om**2 - w**2 + 2j * self.damping_ratio * om * w), axis=-1)


def zoh_matrices(A: np.ndarray, B: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation of x' = A x + B u with u held over the step: (e^{A dt}, int_0^dt e^{A s} ds B)."""
    import scipy.linalg

    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A * dt_s
    M[:n, n:] = B * dt_s
    E = scipy.linalg.expm(M)
    return E[:n, :n], E[:n, n:]


def check_time_step(frequencies_Hz, dt_s: float, *, names=None, steps_per_tooth: int | None = None) -> None:
    """Refuse a step with fewer than :data:`MIN_STEPS_PER_MODE_PERIOD` steps per period of any mode.

    ``names`` labels each frequency in the message (default "mode r"); with ``steps_per_tooth``
    the message says how many steps per tooth would do. The exact modal state transition is
    exact for any step, but the force is held over a step, so a mode that sees a few steps per
    period is driven by a staircase (and the chip is sampled too coarsely for its vibration).
    """
    f = np.asarray(frequencies_Hz, dtype=float)
    steps = 1.0 / (f * dt_s)
    worst = int(np.argmin(steps))
    if steps[worst] < MIN_STEPS_PER_MODE_PERIOD:
        name = names[worst] if names is not None else f"mode {worst + 1}"
        factor = MIN_STEPS_PER_MODE_PERIOD / steps[worst]
        fix = (f"--steps-per-tooth >= {math.ceil(steps_per_tooth * factor - 1e-9)}" if steps_per_tooth
               else f"{factor:.2f} times more steps")
        raise InvalidParameterError(
            f"time step {dt_s * 1e6:.3g} us gives {steps[worst]:.1f} steps per period of {name} "
            f"({f[worst]:.1f} Hz); at least {MIN_STEPS_PER_MODE_PERIOD} are needed: use {fix} or drop that mode")
