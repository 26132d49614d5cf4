"""FRFs of the wall along the tool path, for the frequency-domain and hybrid models.

The thesis's tap-test FRFs (D.2 Fig 5-6, thesis App. C.5) are not
tabulated, so the toolkit uses modal FRFs from the stiffness package's FE
models and scales each one so that its static limit equals the measured
static stiffness at that position::

    H_x(f) = H_FE(x, f) / (k(x) H_FE(x, 0))        so  H_x(0) = 1 / k(x)

The natural frequencies and damping ratios are the FE model's; only the
modal compliances are scaled. :func:`frf_modes` lists the parameters so a
report can state them.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from stiffness.frf import ModalFRF
from stiffness.maps import StiffnessMap
from thinwall_base.errors import InvalidParameterError

__all__ = ["frfs_per_position", "receptance_matrix", "frf_modes", "scale_frf_to_stiffness", "wall_frfs", "fe_wall_frfs",
           "frf_modes_frame"]


def frfs_per_position(frf, n_positions: int) -> tuple[ModalFRF, ...]:
    """One FRF per position: a single FRF is used everywhere."""
    if isinstance(frf, ModalFRF):
        return (frf,) * n_positions
    frfs = tuple(frf)
    if len(frfs) != n_positions or not all(isinstance(f, ModalFRF) for f in frfs):
        raise InvalidParameterError(
            f"frf: expected a ModalFRF or {n_positions} of them (one per position), got {len(frfs)} item(s)")
    return frfs


def receptance_matrix(frfs: Sequence[ModalFRF], freq_Hz: np.ndarray) -> np.ndarray:
    """H of every position at the frequencies, shape (positions, frequencies). [mm/N]"""
    out = np.empty((len(frfs), np.asarray(freq_Hz).size), dtype=complex)
    cache: dict[int, np.ndarray] = {}
    for i, frf in enumerate(frfs):  # one evaluation per distinct FRF (often the same object)
        key = id(frf)
        if key not in cache:
            cache[key] = frf.receptance_mm_per_N(freq_Hz)
        out[i] = cache[key]
    return out


def scale_frf_to_stiffness(frf: ModalFRF, stiffness_N_per_mm: float) -> ModalFRF:
    """The same modes with the compliance scaled so that H(0) = 1/k. [mm/N]"""
    k = float(stiffness_N_per_mm)
    if not (np.isfinite(k) and k > 0):
        raise InvalidParameterError(f"stiffness to scale an FRF to must be finite and > 0 N/mm, got {k!r}")
    h0 = frf.static_compliance_mm_per_N
    if not h0 > 0:
        raise InvalidParameterError(f"FRF static compliance must be > 0 mm/N to be scaled, got {h0!r}")
    return frf.scaled_compliance(1.0 / (k * h0))


def wall_frfs(x_mm, y_mm: float, stiffness: StiffnessMap | None,
              point_frf: Callable[[float, float], ModalFRF]) -> tuple[ModalFRF, ...]:
    """FRFs at positions along the wall, scaled to a static-stiffness map.

    Parameters
    ----------
    x_mm : array_like
        Positions, workpiece frame. [mm]
    y_mm : float
        Height of the line. [mm]
    stiffness : StiffnessMap or None
        Map the static limits are scaled to (None: keep the FE static limit). [N/mm]
    point_frf : callable
        ``point_frf(x_mm, y_mm) -> ModalFRF``, e.g. a modal FE model's point
        receptance (stiffness package). [mm/N]

    Returns
    -------
    tuple of ModalFRF
        One per position.
    """
    x = np.asarray(x_mm, dtype=float).reshape(-1)
    raw = [point_frf(float(xi), float(y_mm)) for xi in x]
    if stiffness is None:
        return tuple(raw)
    k = stiffness.stiffness_N_per_mm(x, y_mm)
    return tuple(scale_frf_to_stiffness(f, ki) for f, ki in zip(raw, k))


def frf_modes(frfs: Sequence[ModalFRF]) -> list[dict]:
    """Modal parameters of each FRF, for reports and --json (units in the keys)."""
    return [{"x_mm": float(f.x_mm), "y_mm": float(f.y_mm),
             "natural_frequency_Hz": f.natural_frequency_Hz.tolist(),
             "damping_ratio": f.damping_ratio.tolist(),
             "modal_compliance_mm_per_N": f.modal_compliance_mm_per_N.tolist(),
             "residual_mm_per_N": float(f.residual_mm_per_N),
             "static_stiffness_N_per_mm": 1.0 / f.static_compliance_mm_per_N
             if f.static_compliance_mm_per_N > 0 else float("inf")} for f in frfs]


def frf_modes_frame(x_mm, frfs: Sequence[ModalFRF]):
    """Tidy table of modal parameters: one row per (position, mode)."""
    import pandas as pd

    rows = []
    for x, f in zip(np.asarray(x_mm, dtype=float).reshape(-1), frfs):
        for r, (fn, z, a) in enumerate(zip(f.natural_frequency_Hz, f.damping_ratio, f.modal_compliance_mm_per_N)):
            rows.append({"x_mm": float(x), "mode": r + 1, "natural_frequency_Hz": float(fn),
                         "damping_ratio": float(z), "modal_compliance_mm_per_N": float(a),
                         "residual_mm_per_N": float(f.residual_mm_per_N),
                         "static_stiffness_N_per_mm": 1.0 / f.static_compliance_mm_per_N})
    return pd.DataFrame(rows, columns=["x_mm", "mode", "natural_frequency_Hz", "damping_ratio",
                                       "modal_compliance_mm_per_N", "residual_mm_per_N",
                                       "static_stiffness_N_per_mm"])


def fe_wall_frfs(x_mm, y_mm: float, *, fe_model, scale_to: StiffnessMap | None,
                 n_modes: int = 20) -> tuple[ModalFRF, ...]:
    """Modal FRFs of an FE model of the wall (stiffness package) at positions, scaled to a map.

    Parameters
    ----------
    x_mm : array_like
        Positions, workpiece frame. [mm]
    y_mm : float
        Height of the line. [mm]
    fe_model : StiffnessMap
        An FE stiffness map with modal data (``stiffness.build_map("plate")`` or
        ``"beam"``); its natural frequencies and Rayleigh damping
        (C = 1 M + 2e-5 K, thesis App. B.4) are kept. [-]
    scale_to : StiffnessMap or None
        Static stiffness the FRFs are scaled to (the measured map); None keeps
        the FE model's own static limit. [N/mm]
    n_modes : int
        Modes kept (the rest enter the static correction). [-]

    Returns
    -------
    tuple of ModalFRF
        One per position.
    """
    from stiffness.modal import modal_analysis, point_frf

    basis = modal_analysis(fe_model, n_modes)
    return wall_frfs(x_mm, y_mm, scale_to, lambda x, y: point_frf(fe_model, x, y, modes=basis))
