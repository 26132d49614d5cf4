"""thinwall: milling thin-walled parts with a support robot.

The installable distribution holds the top-level packages ``forcecoef``,
``stiffness``, ``sle_models``, ``controllers``, ``calibration_data`` and
``reports`` on the ground package ``thinwall_base`` (errors, units, atomic
output, JSON encoding); this package is the roof: the ``thinwall`` command,
the pipelines and the public API.

The public API (README, "Python API"), imported on first use so that
``import thinwall`` loads none of the numerical packages:

===========================  ===============================================================
``fit_trial_table``          cutting-force coefficients from a trial table (``forcecoef``)
``build_map``                a stiffness map by name (``stiffness``)
``load_part``                read and check a part file (or a shipped part) for ``part=``
``stiffness_at``             stiffness at points, as records / a DataFrame
``sle_case``                 the inputs of an SLE prediction (scenario, map, FRFs)
``predict_sle``              SLE along the wall for one model and support force
``run_controller``           one closed-loop pass of a support controller and its baseline
``build_report``             the whole comparison report in memory (``reports``)
``write_report``             write a built report into a new folder
``check_installation``       verify that no other package shadows one of the distribution's
===========================  ===============================================================

Every result has ``to_frame()`` (pandas, units in the column names) and a
short ``repr``.
"""

from thinwall_base import __version__

__all__ = ["__version__", "fit_trial_table", "build_map", "load_part", "stiffness_at", "sle_case", "predict_sle",
           "run_controller", "build_report", "write_report", "check_installation", "Result", "StiffnessResult",
           "SLEResult", "ControllerResult"]

#: public name -> (module, attribute), imported on first access (PEP 562)
_LAZY = {
    "fit_trial_table": ("forcecoef", "fit_trial_table"),
    "build_map": ("stiffness", "build_map"),
    "load_part": ("thinwall.api", "load_part"),
    "stiffness_at": ("thinwall.api", "stiffness_at"),
    "sle_case": ("thinwall.api", "sle_case"),
    "predict_sle": ("thinwall.api", "predict_sle"),
    "run_controller": ("thinwall.api", "run_controller"),
    "Result": ("thinwall.api", "Result"),
    "StiffnessResult": ("thinwall.api", "StiffnessResult"),
    "SLEResult": ("thinwall.api", "SLEResult"),
    "ControllerResult": ("thinwall.api", "ControllerResult"),
    "build_report": ("reports", "build_report"),
    "write_report": ("reports", "write_report"),
    "check_installation": ("thinwall._installation", "check_installation"),
}
_CHECKED = [False]


def __getattr__(name: str):
    try:
        module_name, attribute = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'thinwall' has no attribute {name!r}") from None
    import importlib

    if not _CHECKED[0]:  # once, before the first package of the distribution is imported
        from thinwall._installation import check_installation

        check_installation()
        _CHECKED[0] = True
    value = getattr(importlib.import_module(module_name), attribute)  # no fallback: a missing name is an error
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
