"""Surface-location-error (form error) models of a supported thin wall.

Six models behind one registry (``available_sle_models()``), one dispatcher
(``predict_sle(model, case, support_force_N)``) and one result record
(:class:`SLEPrediction`): ``static``, ``frequency``, ``hybrid`` (paper D.2),
``epm``, ``npm``, ``npm-m`` (thesis). Each is also a public function in its
own module. :mod:`sle_models.simulations` runs the thesis's peripheral
simulations (support-force sweep, optimal support), :mod:`sle_models.benchmark`
scores the models against the measured Table 6.3.
"""

from sle_models.coupling import DeflectedDepth, solve_deflected_depth
from sle_models.prediction import MeasuredSLE, SLECase, SLEPrediction
from sle_models._registry import (SLEModelSpec, available_sle_models, predict_sle, register_sle_model,
                                  sle_model_spec)
from sle_models.static import static
from sle_models.frequency import frequency
from sle_models.hybrid import hybrid
from sle_models.epm import epm
from sle_models.npm import (NPMIdentification, identify_npm, npm, npm_identified_stiffness,
                            npm_stiffness_table)
from sle_models.npm_m import npm_m
from sle_models.frfs import fe_wall_frfs, frf_modes, frf_modes_frame, scale_frf_to_stiffness, wall_frfs
from sle_models.simulations import (ConstantSupport, SupportProfile, SupportSweep, measured_null_support_profile,
                                    null_mean_support_force, optimal_constant_support_force, sle_curves,
                                    support_force_profile, support_sweep)
from sle_models.benchmark import (BenchmarkResult, compare_with_d2, run_benchmark, score_errors, thesis_claims,
                                  training_case)
from sle_models.thesis import measured_sle_table, probe_positions_mm, thesis_case, wall_positions_mm

__all__ = ["DeflectedDepth", "solve_deflected_depth", "MeasuredSLE", "SLECase",
           "SLEPrediction", "SLEModelSpec", "available_sle_models", "predict_sle", "register_sle_model",
           "sle_model_spec", "static", "frequency", "hybrid", "epm", "npm", "npm_m", "NPMIdentification",
           "identify_npm", "npm_identified_stiffness", "npm_stiffness_table", "frf_modes", "frf_modes_frame",
           "scale_frf_to_stiffness", "wall_frfs", "fe_wall_frfs",
           "SupportSweep", "support_sweep", "null_mean_support_force", "ConstantSupport",
           "optimal_constant_support_force", "SupportProfile", "support_force_profile",
           "measured_null_support_profile", "sle_curves",
           "BenchmarkResult", "run_benchmark", "training_case", "score_errors", "compare_with_d2", "thesis_claims",
           "thesis_case", "measured_sle_table", "probe_positions_mm", "wall_positions_mm"]
