"""Point receptance FRFs from modal parameters.

A :class:`ModalFRF` is what the frequency-domain and hybrid SLE models
consume: the direct receptance at one point of the wall, normal to it,
written as a sum of modes plus a residual compliance of the modes left out::

    H(f) = sum_r A_r / (1 - (f/f_r)^2 + 2 i zeta_r f/f_r) + residual   [mm/N]

``A_r`` is the static compliance of mode r at that point
(phi_r(p)^2 / k_r, mass-normalised: phi_r(p)^2 / omega_r^2). The static limit
H(0) = sum A_r + residual equals the static compliance 1/k of the FE model
when the residual is the static correction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from thinwall_base.errors import InvalidParameterError

__all__ = ["ModalFRF"]


@dataclass(frozen=True, slots=True, kw_only=True)
class ModalFRF:
    """Direct receptance at one point, from modal parameters.

    Parameters
    ----------
    natural_frequency_Hz : ndarray
        Natural frequencies f_r. [Hz]
    damping_ratio : ndarray
        Modal damping ratios zeta_r. [-]
    modal_compliance_mm_per_N : ndarray
        Static compliance of each mode at the point, A_r. [mm/N]
    residual_mm_per_N : float
        Compliance of the modes above the last one kept (static correction). [mm/N]
    x_mm, y_mm : float
        The point, workpiece frame. [mm]
    """

    natural_frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    modal_compliance_mm_per_N: np.ndarray
    residual_mm_per_N: float = 0.0
    x_mm: float = float("nan")
    y_mm: float = float("nan")

    def __post_init__(self):
        f = np.asarray(self.natural_frequency_Hz, dtype=float).reshape(-1)
        z = np.broadcast_to(np.asarray(self.damping_ratio, dtype=float), f.shape).copy()
        a = np.asarray(self.modal_compliance_mm_per_N, dtype=float).reshape(-1)
        if a.shape != f.shape:
            raise InvalidParameterError("ModalFRF: one modal compliance per natural frequency expected")
        if np.any(~np.isfinite(f)) or np.any(f <= 0):
            raise InvalidParameterError("ModalFRF.natural_frequency_Hz must be finite and > 0 Hz")
        if np.any(~np.isfinite(z)) or np.any(z < 0):
            raise InvalidParameterError("ModalFRF.damping_ratio must be finite and >= 0")
        for name, value in (("natural_frequency_Hz", f), ("damping_ratio", z),
                            ("modal_compliance_mm_per_N", a)):
            value.flags.writeable = False
            object.__setattr__(self, name, value)

    @classmethod
    def single_mode(cls, fn_Hz: float, damping_ratio: float, stiffness_N_per_mm: float, *,
                    x_mm: float = float("nan"), y_mm: float = float("nan")) -> "ModalFRF":
        """One mode, for a quick study: H(f) = (1/k) / (1 - (f/fn)^2 + 2 i zeta f/fn).

        Parameters
        ----------
        fn_Hz : float
            Natural frequency. [Hz]
        damping_ratio : float
            Modal damping ratio. [-]
        stiffness_N_per_mm : float
            Static stiffness of the mode at the point, 1/H(0). [N/mm]
        x_mm, y_mm : float
            The point, workpiece frame. [mm]
        """
        k = float(stiffness_N_per_mm)
        if not (np.isfinite(k) and k > 0):
            raise InvalidParameterError(f"stiffness_N_per_mm must be finite and > 0 N/mm, got {stiffness_N_per_mm!r}")
        return cls(natural_frequency_Hz=[float(fn_Hz)], damping_ratio=[float(damping_ratio)],
                   modal_compliance_mm_per_N=[1.0 / k], residual_mm_per_N=0.0, x_mm=x_mm, y_mm=y_mm)

    @property
    def static_compliance_mm_per_N(self) -> float:
        """H(0): the static compliance at the point. [mm/N]"""
        return float(np.sum(self.modal_compliance_mm_per_N) + self.residual_mm_per_N)

    def receptance_mm_per_N(self, freq_Hz) -> np.ndarray:
        """Complex receptance at frequencies ``freq_Hz`` (any shape). [mm/N]"""
        f = np.asarray(freq_Hz, dtype=float)
        r = f[..., None] / self.natural_frequency_Hz
        modes = self.modal_compliance_mm_per_N / (1.0 - r * r + 2j * self.damping_ratio * r)
        return modes.sum(axis=-1) + self.residual_mm_per_N

    def scaled_compliance(self, factor: float) -> "ModalFRF":
        """The same modes with every compliance times ``factor`` (stiffness / factor)."""
        return ModalFRF(natural_frequency_Hz=self.natural_frequency_Hz, damping_ratio=self.damping_ratio,
                        modal_compliance_mm_per_N=self.modal_compliance_mm_per_N * factor,
                        residual_mm_per_N=self.residual_mm_per_N * factor, x_mm=self.x_mm, y_mm=self.y_mm)
