"""The wall's dynamics normal to itself at the cutting point, with or without the support.

A :class:`WallDynamics` holds mass-normalised modes: natural frequencies,
damping ratios and the mode shapes at the cutting point (and, with a support,
at the support point). In modal coordinates q (unit modal masses)::

    q'' + C q' + K q = phi_c F,     y = phi_c . q,
    K = diag(omega_r^2) + k_s phi_s phi_s^T,   C = diag(2 zeta_r omega_r) + c_s phi_s phi_s^T

The support is a spring k_s [N/mm] and a damper c_s [N s/mm] from the wall's
support point to a rigid robot. Adding it to the modal model is exact
receptance coupling of the truncated modal model: the direct receptance at
the cut becomes ``H_cc - H_cs H_sc / (H_ss + 1/(k_s + i omega c_s))``
(:func:`coupled_receptance` checks it in the tests).

Modes given as (f_r, zeta_r, k_r) at the cutting point have
phi_c,r = omega_r / sqrt(k_r), so that the modal compliance phi^2 / omega^2 = 1/k_r.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["WallDynamics", "coupled_receptance", "RESIDUAL_WARNING_FRACTION"]

#: A dropped static correction above this fraction of the static compliance earns a warning. [-]
RESIDUAL_WARNING_FRACTION = 0.05


def _array(name, value, *, positive: bool) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(value, dtype=float)).copy()
    if arr.ndim != 1 or arr.size == 0 or np.any(~np.isfinite(arr)):
        raise InvalidParameterError(f"WallDynamics.{name} must be a non-empty list of finite numbers, got {value!r}")
    if positive and np.any(arr <= 0):
        raise InvalidParameterError(f"WallDynamics.{name} must be > 0, got {value!r}")
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, slots=True, kw_only=True)
class WallDynamics:
    """Mass-normalised modes at the cutting point, optionally with a support spring-damper.

    Parameters
    ----------
    natural_frequency_Hz : array_like
        Natural frequencies of the unsupported wall f_r. [Hz]
    damping_ratio : array_like
        Modal damping ratios zeta_r. [-]
    shape_at_cut : array_like
        Mass-normalised mode shapes at the cutting point, normal to the wall. [mm^0.5 N^-0.5 s^-1]
    shape_at_support : array_like or None
        The same at the support point (None: no support, or the support at the cutting point). [mm^0.5 N^-0.5 s^-1]
    support_stiffness_N_per_mm : float
        Contact stiffness of the support head k_s. [N/mm]
    support_damping_Ns_per_mm : float
        Contact damping of the support head c_s. [N s/mm]
    """

    natural_frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    shape_at_cut: np.ndarray
    shape_at_support: np.ndarray | None = None
    support_stiffness_N_per_mm: float = 0.0
    support_damping_Ns_per_mm: float = 0.0

    def __post_init__(self):
        f = _array("natural_frequency_Hz", self.natural_frequency_Hz, positive=True)
        z = _array("damping_ratio", np.broadcast_to(self.damping_ratio, f.shape), positive=False)
        phi = _array("shape_at_cut", self.shape_at_cut, positive=False)
        if np.any(z < 0) or phi.shape != f.shape:
            raise InvalidParameterError("WallDynamics: damping ratios must be >= 0 and there must be one shape "
                                        "value per mode")
        object.__setattr__(self, "natural_frequency_Hz", f)
        object.__setattr__(self, "damping_ratio", z)
        object.__setattr__(self, "shape_at_cut", phi)
        if self.shape_at_support is not None:
            s = _array("shape_at_support", self.shape_at_support, positive=False)
            if s.shape != f.shape:
                raise InvalidParameterError("WallDynamics.shape_at_support needs one value per mode")
            object.__setattr__(self, "shape_at_support", s)
        for name, unit in (("support_stiffness_N_per_mm", "N/mm"), ("support_damping_Ns_per_mm", "N*s/mm")):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value >= 0):
                raise InvalidParameterError(f"{name} must be finite and >= 0 {unit}, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        if np.all(phi == 0):
            raise InvalidParameterError("WallDynamics: no mode moves the cutting point (all shapes 0 there)")

    @classmethod
    def from_modes(cls, natural_frequency_Hz, damping_ratio, stiffness_N_per_mm) -> "WallDynamics":
        """Modes given as (f_r [Hz], zeta_r [-], k_r [N/mm]) at the cutting point."""
        f = _array("natural_frequency_Hz", natural_frequency_Hz, positive=True)
        k = _array("stiffness_N_per_mm", np.broadcast_to(stiffness_N_per_mm, f.shape), positive=True)
        return cls(natural_frequency_Hz=f, damping_ratio=np.broadcast_to(damping_ratio, f.shape),
                   shape_at_cut=2.0 * math.pi * f / np.sqrt(k))

    @classmethod
    def from_modal_frf(cls, frf) -> tuple["WallDynamics", list[str]]:
        """From a ``stiffness.frf.ModalFRF``; returns the dynamics and warnings.

        The static correction (``residual_mm_per_N``) is a massless compliance; the time-domain
        methods cannot hold it, so both methods drop it (they then agree with each other) and
        a warning says how much of the static compliance that is.
        """
        a = np.asarray(frf.modal_compliance_mm_per_N, dtype=float)
        keep = a > 0
        if not np.any(keep):
            raise InvalidParameterError("the FRF has no mode with a positive modal compliance at this point")
        warnings = []
        fraction = frf.residual_mm_per_N / frf.static_compliance_mm_per_N
        if fraction > RESIDUAL_WARNING_FRACTION:
            warnings.append(f"the FRF's static correction ({100 * fraction:.0f} % of the static compliance) is "
                            "dropped by the stability models; keep more modes")
        dyn = cls.from_modes(np.asarray(frf.natural_frequency_Hz)[keep], np.asarray(frf.damping_ratio)[keep],
                             1.0 / a[keep])
        return dyn, warnings

    @property
    def n_modes(self) -> int:
        return int(self.natural_frequency_Hz.size)

    @property
    def has_support(self) -> bool:
        return self.support_stiffness_N_per_mm > 0 or self.support_damping_Ns_per_mm > 0

    def with_support(self, stiffness_N_per_mm: float, damping_Ns_per_mm: float = 0.0,
                     shape_at_support=None) -> "WallDynamics":
        """The same wall with a support spring-damper (at ``shape_at_support``, default the cutting point)."""
        shape = self.shape_at_cut if shape_at_support is None else shape_at_support
        return WallDynamics(natural_frequency_Hz=self.natural_frequency_Hz, damping_ratio=self.damping_ratio,
                            shape_at_cut=self.shape_at_cut, shape_at_support=shape,
                            support_stiffness_N_per_mm=stiffness_N_per_mm, support_damping_Ns_per_mm=damping_Ns_per_mm)

    def _support_shape(self) -> np.ndarray:
        return self.shape_at_cut if self.shape_at_support is None else self.shape_at_support

    def modal_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Modal stiffness K [1/s^2] and damping C [1/s] (unit modal masses)."""
        omega = 2.0 * math.pi * self.natural_frequency_Hz
        K = np.diag(omega**2)
        C = np.diag(2.0 * self.damping_ratio * omega)
        if self.has_support:
            s = self._support_shape()
            K = K + self.support_stiffness_N_per_mm * np.outer(s, s)
            C = C + self.support_damping_Ns_per_mm * np.outer(s, s)
        return K, C

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, b, c): x' = A x + b F_y, y = c . x, state [q, q'] in modal coordinates."""
        K, C = self.modal_matrices()
        n = self.n_modes
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
        b = np.concatenate([np.zeros(n), self.shape_at_cut])
        c = np.concatenate([self.shape_at_cut, np.zeros(n)])
        return A, b, c

    def receptance_mm_per_N(self, freq_Hz) -> np.ndarray:
        """Direct receptance at the cutting point, support included. [mm/N]"""
        f = np.asarray(freq_Hz, dtype=float)
        w = 2.0 * math.pi * f
        phi = self.shape_at_cut
        if not self.has_support:
            omega = 2.0 * math.pi * self.natural_frequency_Hz
            den = omega**2 - w[..., None] ** 2 + 2j * self.damping_ratio * omega * w[..., None]
            return np.sum(phi**2 / den, axis=-1)
        K, C = self.modal_matrices()
        Z = K - (w[..., None, None] ** 2) * np.eye(self.n_modes) + 1j * w[..., None, None] * C
        sol = np.linalg.solve(Z, np.broadcast_to(phi.astype(complex), Z.shape[:-1])[..., None])[..., 0]
        return sol @ phi

    def as_dict(self) -> dict:
        out = {"natural_frequency_Hz": self.natural_frequency_Hz, "damping_ratio": self.damping_ratio,
               "modal_stiffness_at_cut_N_per_mm": (2 * math.pi * self.natural_frequency_Hz) ** 2
               / np.where(self.shape_at_cut == 0, np.nan, self.shape_at_cut**2)}
        if self.has_support:
            out["support_stiffness_N_per_mm"] = self.support_stiffness_N_per_mm
            out["support_damping_Ns_per_mm"] = self.support_damping_Ns_per_mm
            out["support_at_cutting_point"] = self.shape_at_support is None or bool(
                np.array_equal(self.shape_at_support, self.shape_at_cut))
        return out


def coupled_receptance(h_cc, h_cs, h_ss, stiffness_N_per_mm: float, damping_Ns_per_mm: float, freq_Hz):
    """Receptance coupling of a spring-damper to ground at the support point. [mm/N]

    ``H_cc - H_cs^2 / (H_ss + 1 / (k_s + i omega c_s))`` (reciprocity: H_sc = H_cs).
    """
    w = 2.0 * math.pi * np.asarray(freq_Hz, dtype=float)
    z = stiffness_N_per_mm + 1j * w * damping_Ns_per_mm
    return h_cc - h_cs * h_cs * z / (1.0 + z * h_ss)
