"""Cutting forces of end milling and cutting-force coefficients from dynamometer files.

The public names are imported from their modules on first use (:func:`thinwall_base.lazy.lazy_exports`):
a command that needs the force model does not pay for the dynamometer readers, the averaging and the
fits (issue 20 §4, start-up time). ``forcecoef.fit`` is the fitting module (its ``fit`` function is
``forcecoef.fit.fit``): a lazy package cannot give a submodule's name to a function.
"""

from thinwall_base.lazy import lazy_exports

_EXPORTS = {
    "forcecoef.model": ("Cut", "CuttingCoefficients", "ForceHistory", "Tool", "average_force_matrices",
                        "average_forces", "cutting_forces", "helix_sign", "immersion_angles", "simulate_forces"),
    # dynamometer recordings (forcecoef.io) and axis mapping (forcecoef.axes)
    "forcecoef.io": ("Recording", "read_csv_recording", "read_dynoware", "read_recording", "read_tdms"),
    "forcecoef.axes": ("DEFAULT_DYNO_AXES", "DynoAxes", "parse_dyno_axes"),
    # trial table, steady windows and whole-revolution averages
    "forcecoef.trials": ("Trial", "read_trial_table"),
    "forcecoef.averaging": ("Baseline", "SteadyWindow", "TrialAverage", "average_trial", "detect_steady_window",
                            "estimate_baseline", "given_window", "revolution_average"),
    # coefficient fitting (forcecoef.fit) and synthetic recordings (forcecoef.synthetic)
    "forcecoef.fit": ("CoefficientFit", "FitDiagnostics", "fit_group"),
    "forcecoef.synthetic": ("simulate_recording",),
    # the whole pipeline of a trial table (forcecoef.campaign)
    "forcecoef.campaign": ("TrialTableFit", "fit_trial_table"),
    # chip-thickness-dependent (Kienzle) coefficients (forcecoef.kienzle)
    "forcecoef.kienzle": ("KienzleCoefficients", "KienzleFit", "chip_power_matrix"),
}
__all__ = [name for names in _EXPORTS.values() for name in names]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
