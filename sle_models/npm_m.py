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
from sle_models.prediction import SLECase, SLEPrediction

__all__ = ["npm_m"]


@register_sle_model("npm-m", requires=("measured_sle",))
def npm_m(case: SLECase, support_force_N=0.0, *, identification_force_N: float | None = None,
          cutting_force: str = "identification", degree: int = 2, n_discs: int | None = None,
          steps_per_tooth: int = 360) -> SLEPrediction:
    """NPM-m: the NPM with the mean of the identified supported stiffness profiles for every Fs > 0.

    Parameters and result as :func:`sle_models.npm.npm`; only the stiffness
    used for Fs > 0 differs (module docstring).
    """
    return npm_prediction(case, support_force_N, model="npm-m", mean_supported=True,
                          identification_force_N=identification_force_N, cutting_force=cutting_force,
                          degree=degree, n_discs=n_discs, steps_per_tooth=steps_per_tooth)
