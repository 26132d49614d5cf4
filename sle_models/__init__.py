"""Surface-location-error (form error) models of a supported thin wall.

Eight models behind one registry (``available_sle_models()``), one dispatcher
(``predict_sle(model, case, support_force_N)``) and one result record
(:class:`SLEPrediction`): ``static``, ``frequency``, ``hybrid`` (paper D.2),
``epm``, ``npm``, ``npm-m`` (thesis), ``ours-shape`` (ours, not the thesis's:
the map's shape with two identified parameters, :mod:`sle_models.ours`) and
``simulation`` (the time-domain simulation of the cut, :mod:`sle_models.simulated`). Each is also a public function in its
own module. :mod:`sle_models.simulations` runs the thesis's peripheral
simulations (support-force sweep, optimal support), :mod:`sle_models.benchmark`
scores the models against a measured table (Table 6.3, or a part's), and
:mod:`sle_models.intervals` gives every prediction its 95 % interval.
"""

from thinwall_base.lazy import lazy_exports

from sle_models.coupling import DeflectedDepth, solve_deflected_depth
from sle_models.prediction import MeasuredSLE, SLECase, SLEPrediction
from sle_models._registry import (SLEModelSpec, available_sle_models, predict_sle, register_sle_model,
                                  sle_model_spec)
# the models register themselves on import (and their names must be the functions, not the modules)
from sle_models.static import static
from sle_models.frequency import frequency
from sle_models.hybrid import hybrid
from sle_models.epm import epm
from sle_models.npm import (NPMIdentification, identify_npm, npm, npm_identified_stiffness,
                            npm_stiffness_table)
from sle_models.npm_m import npm_m
from sle_models.ours import OURS_MODELS, ours_shape
from sle_models.simulated import simulation
from sle_models.intervals import InputUncertainty, predict_with_interval
from sle_models.frfs import fe_wall_frfs, frf_modes, frf_modes_frame, scale_frf_to_stiffness, wall_frfs

#: public name -> submodule, for the studies built on the models: imported on first use
#: (PEP 562), so that the controllers' plant (``sle_models.coupling``) does not import them.
_LAZY = {
    "sle_models.simulations": ("ConstantSupport", "SupportProfile", "SupportSweep", "measured_null_support_profile",
                               "null_mean_support_force", "optimal_constant_support_force", "sle_curves",
                               "support_force_profile", "support_sweep"),
    "sle_models.benchmark": ("BenchmarkResult", "compare_with_d2", "run_benchmark", "score_errors", "thesis_claims",
                             "training_case"),
    "sle_models.thesis": ("measured_sle_table", "probe_positions_mm", "thesis_case", "wall_positions_mm"),
}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)


__all__ = ["DeflectedDepth", "solve_deflected_depth", "MeasuredSLE", "SLECase",
           "SLEPrediction", "SLEModelSpec", "available_sle_models", "predict_sle", "register_sle_model",
           "sle_model_spec", "static", "frequency", "hybrid", "epm", "npm", "npm_m", "ours_shape", "OURS_MODELS", "simulation",
           "InputUncertainty", "predict_with_interval", "NPMIdentification",
           "identify_npm", "npm_identified_stiffness", "npm_stiffness_table", "frf_modes", "frf_modes_frame",
           "scale_frf_to_stiffness", "wall_frfs", "fe_wall_frfs",
           *(name for names in _LAZY.values() for name in names)]
