"""The head's contact identified from supported tap tests: the whole coupled FRF, magnitude and phase.

Each supported tap test i (support force F_i, the head at the tapped point) is fitted with::

    H_i(f) = H(f) / (1 + z_i(f) H(f)),   z_i = series(k_s(F_i) + i 2 pi f c_s, k_r)

with H the unsupported wall's receptance at that point (the part's own tap test, fitted, or the
FE wall), k_s(F) the head's law (``linear``: k_s = k; ``hertz``: k (F / F_ref)^(1/3)), c_s the
contact damping and k_r the robot's stiffness (fitted only when asked, and only identifiable
when the tests span forces at which k_s changes, or the robot is soft enough to show).
The residual is the complex misfit relative to |H_meas| (real and imaginary parts: magnitude
and phase together), so every frequency counts alike whatever the amplitude. Parameters are
fitted in log space (they are positive and span decades); the intervals are the 95 % ranges of
the linearised least-squares covariance, s^2 (J^T J)^-1, mapped back, with the correlation of
log k and log c, which says how far one number can trade against the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stiffness.contact import CONTACT_LAWS, REFERENCE_FORCE_N, SupportCoupling
from thinwall_base.errors import InvalidParameterError

__all__ = ["SupportedTap", "ContactFit", "fit_contact"]

_Z95 = 1.959963984540054


@dataclass(frozen=True, slots=True)
class SupportedTap:
    """One supported tap test: the push [N], frequencies [Hz] and the measured receptance [mm/N]."""

    force_N: float
    freq_Hz: np.ndarray
    receptance_mm_per_N: np.ndarray
    source: str = ""


@dataclass(frozen=True, slots=True)
class ContactFit:
    """Identified contact: values, 95 % intervals [(low, high)], correlation and the fit's misfit.

    ``stiffness_N_per_mm`` is k at ``reference_force_N`` (the law scales it to other pushes);
    ``robot_stiffness_N_per_mm`` is inf when not fitted. ``rms_relative_misfit`` is the rms of
    |H_model - H_meas| / |H_meas| over every point. [N/mm], [N s/mm], [-]
    """

    law: str
    reference_force_N: float
    stiffness_N_per_mm: float
    damping_Ns_per_mm: float
    robot_stiffness_N_per_mm: float
    intervals: dict
    correlation_k_c: float
    rms_relative_misfit: float
    n_points: int
    forces_N: tuple

    def coupling(self, force_N: float, *, control: str = "force", stiffness_N_per_mm: float | None = None,
                 damping_Ns_per_mm: float | None = None) -> SupportCoupling:
        """The contact at push ``force_N`` (optionally with k or c replaced, e.g. by an interval end)."""
        k = self.stiffness_N_per_mm if stiffness_N_per_mm is None else stiffness_N_per_mm
        if self.law == "hertz":
            k = k * (force_N / self.reference_force_N) ** (1.0 / 3.0)
        c = self.damping_Ns_per_mm if damping_Ns_per_mm is None else damping_Ns_per_mm
        return SupportCoupling(k, c, self.robot_stiffness_N_per_mm, control)

    def as_dict(self) -> dict:
        return {"law": self.law, "reference_force_N": self.reference_force_N,
                "stiffness_N_per_mm": self.stiffness_N_per_mm, "damping_Ns_per_mm": self.damping_Ns_per_mm,
                "robot_stiffness_N_per_mm": None if math.isinf(self.robot_stiffness_N_per_mm)
                else self.robot_stiffness_N_per_mm,
                "intervals_95": {k: list(v) for k, v in self.intervals.items()},
                "correlation_log_k_log_c": self.correlation_k_c, "rms_relative_misfit": self.rms_relative_misfit,
                "points": self.n_points, "forces_N": list(self.forces_N)}


def _force_factor(law, force, reference):
    return 1.0 if law == "linear" else (force / reference) ** (1.0 / 3.0)


def fit_contact(wall_receptance, taps, *, law: str = "linear", reference_force_N: float = REFERENCE_FORCE_N,
                fit_robot: bool = False, initial_stiffness_N_per_mm: float = 1e4,
                initial_damping_Ns_per_mm: float = 0.3) -> ContactFit:
    """Fit the head's k, c (and k_r) to supported tap tests (module docstring).

    Parameters
    ----------
    wall_receptance : callable
        ``f [Hz] -> H(f) [mm/N]``, the unsupported wall at the tapped point (e.g. a ModalFRF's
        ``receptance_mm_per_N``). [-]
    taps : sequence of SupportedTap
        One or more supported tap tests at the same point. [-]
    law : {"linear", "hertz"}
        How the contact stiffness follows the push. [-]
    fit_robot : bool
        Also fit the robot's stiffness in series with the contact. [-]
    """
    from scipy.optimize import least_squares

    if law not in CONTACT_LAWS:
        raise InvalidParameterError(f"law must be one of {', '.join(CONTACT_LAWS)}, got {law!r}")
    taps = list(taps)
    if not taps:
        raise InvalidParameterError("fit_contact: no supported tap test given")
    data = []
    for tap in taps:
        f = np.asarray(tap.freq_Hz, dtype=float)
        h = np.asarray(tap.receptance_mm_per_N, dtype=complex)
        keep = (f > 0) & np.isfinite(h) & (np.abs(h) > 0)
        if np.count_nonzero(keep) < 4:
            raise InvalidParameterError(f"supported tap test {tap.source or tap.force_N}: fewer than 4 usable "
                                        "points above 0 Hz")
        if not tap.force_N > 0:
            raise InvalidParameterError(f"supported tap test {tap.source}: force_N must be > 0 N")
        f, h = f[keep], h[keep]
        data.append((float(tap.force_N), f, h, np.asarray(wall_receptance(f), dtype=complex)))
    n_points = sum(d[1].size for d in data)
    n_par = 3 if fit_robot else 2
    if 2 * n_points <= n_par:
        raise InvalidParameterError("fit_contact: not enough points for the parameters")

    def model(p):
        k, c = math.exp(p[0]), math.exp(p[1])
        kr = math.exp(p[2]) if fit_robot else math.inf
        out = []
        for force, f, _, hw in data:
            ks = k * _force_factor(law, force, reference_force_N)
            out.append(SupportCoupling(ks, c, kr, "position").couple(hw, f))
        return out

    def residual(p):
        parts = [(hm - h) / np.abs(h) for hm, (_, _, h, _) in zip(model(p), data)]
        r = np.concatenate(parts)
        return np.concatenate([r.real, r.imag])

    x0 = [math.log(initial_stiffness_N_per_mm), math.log(max(initial_damping_Ns_per_mm, 1e-6))]
    if fit_robot:
        x0.append(math.log(10 * initial_stiffness_N_per_mm))
    best = None
    for shift in (0.0, math.log(10.0), -math.log(10.0)):  # a few starts: the misfit has shallow valleys
        start = np.array(x0) + np.array([shift, -shift] + ([0.0] if fit_robot else []))
        sol = least_squares(residual, start, method="trf", x_scale=1.0)
        if best is None or sol.cost < best.cost:
            best = sol
    p, J = best.x, best.jac
    dof = max(1, 2 * n_points - n_par)
    s2 = 2.0 * best.cost / dof
    try:
        cov = s2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        cov = np.full((n_par, n_par), np.inf)
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    names = ["stiffness_N_per_mm", "damping_Ns_per_mm"] + (["robot_stiffness_N_per_mm"] if fit_robot else [])
    intervals = {n: (float(math.exp(p[i] - _Z95 * sd[i])), float(math.exp(p[i] + _Z95 * sd[i])))
                 for i, n in enumerate(names)}
    corr = float(cov[0, 1] / math.sqrt(cov[0, 0] * cov[1, 1])) if cov[0, 0] > 0 and cov[1, 1] > 0 else math.nan
    rel = np.concatenate([np.abs(hm - h) / np.abs(h) for hm, (_, _, h, _) in zip(model(p), data)])
    return ContactFit(law=law, reference_force_N=float(reference_force_N), stiffness_N_per_mm=float(math.exp(p[0])),
                      damping_Ns_per_mm=float(math.exp(p[1])),
                      robot_stiffness_N_per_mm=float(math.exp(p[2])) if fit_robot else math.inf,
                      intervals=intervals, correlation_k_c=corr, rms_relative_misfit=float(np.sqrt(np.mean(rel**2))),
                      n_points=int(n_points), forces_N=tuple(d[0] for d in data))
