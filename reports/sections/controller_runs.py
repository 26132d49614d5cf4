"""Closed-loop passes behind the controller figures (section 6), memoised in the report context.

The controller studies (:mod:`controllers.studies`) return tables; the
figures need the per-sample histories. The cases and paths studies run in
this process and keep the passes their figures draw (``keep_passes``); the
few short passes of the other figures (first 5 mm at three stiffness
multiples, the immersion close-up) are run here through
:func:`controllers.loop.simulate_pass` with the same inputs the studies use.
"""

from __future__ import annotations


__all__ = ["study", "study_key", "run_one_study", "case_runs", "multiple_runs", "path_runs", "immersion_runs",
           "CASE_CONTROLLERS", "FIGURE_CASES", "PATHS", "PATH_LABELS", "LOCAL_STUDIES", "MULTIPLES", "IMMERSIONS_PCT",
           "FIRST_MM"]

#: Controllers drawn in the Case 1/2 figures: the thesis's three and two beyond it.
CASE_CONTROLLERS = ("none", "fmm", "tcm", "tcm-ff", "planner")
#: Position-error cases drawn (Fig 4.15-4.18).
FIGURE_CASES = (1, 2)
#: Paths and rows drawn in Fig 6.4/6.5.
PATHS = ("rectangle", "circle")
PATH_LABELS = ("fmm", "fmm_safe", "tcm", "tcm_safe")
#: Studies computed in the report's own process rather than the worker: the figures draw
#: their passes, which are too large (megabytes each) to send back from a worker.
LOCAL_STUDIES = ("cases", "paths")
#: Stiffness multiples of Fig 4.21 (1/5, 1, 5). [-]
MULTIPLES = (0.2, 1.0, 5.0)
#: Radial immersions of the Fig 4.23 close-up: the last that works and the first that fails. [%]
IMMERSIONS_PCT = (65.0, 64.0)
#: Length of the Fig 4.21 stretch (the thesis shows the first 5 mm). [mm]
FIRST_MM = 5.0


def _api():
    from controllers import loop
    from controllers.position_error import position_error_case
    from controllers.process import face_process
    from controllers.runs import stiffness_for
    from stiffness import paths
    return loop, position_error_case, face_process, stiffness_for, paths


def study_key(name: str) -> str:
    """Context key of a study (``reports.build`` may compute it in a worker process)."""
    return f"controllers:study:{name}"


def run_one_study(name: str):
    """One study with default settings: the job a worker process runs (picklable result)."""
    from controllers.studies import run_study
    return run_study(name)


def _local_study(name: str):
    """A study of :data:`LOCAL_STUDIES`, keeping the passes its figures draw (default settings)."""
    from controllers import studies
    if name == "cases":
        return studies.case_study(keep_passes=[(case, c) for case in FIGURE_CASES for c in CASE_CONTROLLERS])
    return studies.path_study(keep_passes=[(p, label) for p in PATHS for label in PATH_LABELS])


def study(context, name: str):
    """A controller study table by name (``thinwall control sweep NAME``), default settings."""
    if name in LOCAL_STUDIES:
        return context.memo(study_key(name), lambda: _local_study(name))
    return context.memo(study_key(name), lambda: run_one_study(name))


def case_runs(context, case: int):
    """{controller: PassResult} on the straight pass with a position-error case (the cases study's passes)."""
    passes = study(context, "cases").passes
    return {c: passes[(case, c)] for c in CASE_CONTROLLERS}


def multiple_runs(context):
    """{(multiple, controller): PassResult} over the first mm of the pass, Case 1 error (Fig 4.21)."""
    loop, position_error_case, face_process, stiffness_for, paths = _api()

    def run():
        process, error = face_process(), position_error_case(1)
        path = paths.straight_path(x_end_mm=-250.0 + FIRST_MM)
        return {(m, c): loop.simulate_pass(process, stiffness_for("measured", m), path, position_error=error,
                                           controller=loop.ControllerConfig(controller=c))
                for m in MULTIPLES for c in ("fmm", "tcm")}

    return context.memo("controllers:multiples", run)


def path_runs(context, force_limit_N: float):
    """{(path, label): PassResult} on the rectangle and circle, separable map, Case 2 (Fig 6.4, 6.5).

    The paths study's passes; its safe mode uses the ``controller_gains`` limit, which
    ``force_limit_N`` must be (the figure draws that limit). [N]
    """
    passes = study(context, "paths").passes
    for (_path, label), r in passes.items():
        if label.endswith("_safe") and r.force_limit_N != force_limit_N:
            raise ValueError(f"path_runs: the paths study ran at {r.force_limit_N} N, not {force_limit_N} N")
    return dict(passes)


def immersion_runs(context):
    """{immersion %: PassResult} of FMM over a short stretch (Fig 4.23 close-up)."""
    loop, position_error_case, face_process, stiffness_for, paths = _api()

    def run():
        path = paths.straight_path(x_end_mm=-245.0)
        return {p: loop.simulate_pass(face_process(p), stiffness_for("measured"), path,
                                      controller=loop.ControllerConfig(controller="fmm"))
                for p in IMMERSIONS_PCT}

    return context.memo("controllers:immersion", run)
