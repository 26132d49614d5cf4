"""NPM-m of the thesis: the NPM with the mean supported stiffness profile (§5.2.1.2, Fig 5.12, 5.15-5.16).

For every support force Fs > 0 the stiffness is the mean, position by
position, of the k_s profiles identified at the measured supported forces
(the blue dotted "average stiffness profile for supported cases" of Fig
5.12, the mean of Table 6.5's 60-280 N columns); the unsupported case uses
the identified 0 N profile (or, when no 0 N column was identified, the
unsupported stiffness map). The thesis proposes it to avoid measuring the
stiffness at every support force. Everything else is the NPM
(:mod:`sle_models.npm`), including the printed-equation caveat.

The mean is of stiffness, as the thesis plots it; Table 6.5's 280 N column
(up to 126795 N/mm where the measured SLE nearly vanishes) dominates it.
"""

from __future__ import annotations

from sle_models._registry import register_sle_model
from sle_models.npm import npm_prediction
from sle_models.prediction import MEASUREMENT_HEIGHT_MM, SLEPrediction

__all__ = ["npm_m"]


@register_sle_model("npm-m", requires=("measured_sle",))
def npm_m(*, tool, cut, coefficients, x_mm, measured_sle, support_force_N=0.0, y_mm=MEASUREMENT_HEIGHT_MM,
          stiffness=None, wall=None, identification_force_N: float | None = None,
          cutting_force: str = "identification", degree: int = 2, n_discs: int | None = None,
          steps_per_tooth: int = 360) -> SLEPrediction:
    """NPM-m: the NPM with the mean of the identified supported stiffness profiles for every Fs > 0.

    Parameters
    ----------
    tool, cut, coefficients : Tool, Cut, CuttingCoefficients
        Cutter, peripheral down-milling conditions, edge-force coefficients.
    x_mm : array_like
        Positions along the wall, workpiece frame. [mm]
    measured_sle : MeasuredSLE or DataFrame
        Measurements to identify from. [mm]
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    y_mm : float
        Height of the evaluated line. [mm]
    stiffness : StiffnessMap, optional
        Unsupported stiffness for Fs = 0 when no 0 N column is identified. [N/mm]
    wall : Wall, optional
        The wall. [-]
    identification_force_N : float, optional
        F_id (default 467 N, Table 6.5). [N]
    cutting_force : {"identification", "epm"}
        Force that generates the surface (see :mod:`sle_models.npm`). [-]
    degree : int
        Degree of the SLE fit per column. [-]
    n_discs : int, optional
        Axial discs for ``cutting_force="epm"``. [-]
    steps_per_tooth : int
        Angular samples per tooth for ``cutting_force="epm"``. [-]

    Returns
    -------
    SLEPrediction
    """
    return npm_prediction(model="npm-m", mean_supported=True, tool=tool, cut=cut, coefficients=coefficients,
                          x_mm=x_mm, measured_sle=measured_sle, support_force_N=support_force_N, y_mm=y_mm,
                          stiffness=stiffness, wall=wall, identification_force_N=identification_force_N,
                          cutting_force=cutting_force, degree=degree, n_discs=n_discs,
                          steps_per_tooth=steps_per_tooth)
