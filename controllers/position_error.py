"""Machining-robot position errors: the disturbance on the depth of cut (thesis §4.3.3).

delta_pe enters the face-milling plant a' = a0 + (Fs - Fc)/k + delta_pe; a
negative error is an undercut (the tool sits short of the programmed depth,
material is left). It is a function of the distance travelled along the path
(the robot's error as the pass proceeds), so the same profile serves the
straight pass and the §4.3.4.2 paths.

* Case 0: no error.
* Case 1: a constant -0.1161 mm, the mean error measured on an ABB IRB6640 by
  Onawumi et al. (thesis ref. [141]).
* Case 2: a varying error between -0.204 and -0.054 mm. The thesis draws it
  (Fig 4.13) but does not tabulate it, so :func:`reconstruct_case2` builds a
  **RECONSTRUCTED** profile; every result that uses it says so.

The reconstruction (deterministic, generated at run time, no data file)
-------------------------------------------------------------------------
A smooth profile: a slow trend along the pass, one dip, one crest and a
37 mm ripple (robot errors vary with the arm's pose)::

    delta(s) = c0 + c1 cos(pi s / 250) + a1 G(s; 70, 18) + a2 G(s; 205, 15)
               + 0.012 sin(2 pi s / 37 + 0.3)           G(s; m, w) = exp(-(s - m)^2 / (2 w^2))

Its four amplitudes c0, c1, a1, a2 are solved so that the profile meets the
four numbers the thesis gives about it:

1. minimum -0.204 mm and 2. maximum -0.054 mm over the 250 mm pass (§4.3.3);
3. the mean over the pass reproduces the unsupported SLE of Table 4.3: to
   first order the unsupported SLE is mean(Fc/k) - mean(delta), so Case 2's
   mean error is Case 1's minus the difference of their unsupported SLE,
   -0.1161 - (0.131 - 0.129) = -0.1181 mm (from the thesis's own numbers, not
   from our force model, so our Case 2 unsupported SLE stays a prediction);
4. the mean over the first 150 mm is -0.128 mm, the "position error" Table
   4.4 reports for the 150 mm rectangular path - which only makes sense if
   the path runs used this profile against the distance travelled (an
   assumption; the thesis does not say which profile Fig 6.4/6.5 used).

The shape choices (dip at 70 mm, crest at 205 mm, widths, ripple) are free
and were fixed by hand, not fitted to any result. Two thesis numbers remain
checks: the 157 mm circle's mean error (Table 4.4: -0.127 mm) and the peak
TCM support force in Case 2 ("just under 900 N", §4.3.3.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from thinwall_base.errors import InputFileError, InvalidParameterError, UnknownModelError

__all__ = ["PositionErrorProfile", "position_error_case", "reconstruct_case2", "available_cases", "check_case",
           "CASE2_PASS_LENGTH_MM", "Case2Targets", "case2_targets"]

#: Length over which the Case 2 profile is defined: the straight pass. [mm]
CASE2_PASS_LENGTH_MM = 250.0
_SPACING_MM = 0.1
_DIP = (70.0, 18.0)           # centre, width [mm]
_CREST = (205.0, 15.0)        # centre, width [mm]
_RIPPLE = (0.012, 37.0, 0.3)  # amplitude [mm], wavelength [mm], phase [rad]


@dataclass(frozen=True, slots=True, kw_only=True)
class PositionErrorProfile:
    """A position error delta_pe(s) along the distance travelled s.

    Parameters
    ----------
    name : str
        "case0", "case1", "case2" or a user name. [-]
    s_mm : ndarray
        Distance travelled, increasing from 0. [mm]
    error_mm : ndarray
        delta_pe at ``s_mm`` (negative = undercut). [mm]
    reconstructed : bool
        True if the profile is a reconstruction, not thesis data. [-]
    source : str
        Where it comes from. [-]
    """

    name: str
    s_mm: np.ndarray
    error_mm: np.ndarray
    reconstructed: bool
    source: str

    def __post_init__(self):
        s = np.array(self.s_mm, dtype=float).reshape(-1)
        e = np.array(self.error_mm, dtype=float).reshape(-1)
        if s.shape != e.shape or s.size < 1:
            raise InvalidParameterError("PositionErrorProfile: s_mm and error_mm must be equal-length, non-empty")
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(e))):
            raise InvalidParameterError("PositionErrorProfile: s_mm [mm] and error_mm [mm] must be finite")
        if s.size > 1 and np.any(np.diff(s) <= 0):
            raise InvalidParameterError("PositionErrorProfile.s_mm must increase strictly [mm]")
        for arr in (s, e):
            arr.flags.writeable = False
        object.__setattr__(self, "s_mm", s)
        object.__setattr__(self, "error_mm", e)

    def at(self, s_mm) -> np.ndarray:
        """delta_pe at distances ``s_mm`` (held constant beyond the ends). [mm]"""
        s = np.asarray(s_mm, dtype=float)
        if self.s_mm.size == 1:
            return np.full(s.shape, self.error_mm[0])
        return np.interp(s, self.s_mm, self.error_mm)

    def mean_mm(self, length_mm: float | None = None) -> float:
        """Mean over the first ``length_mm`` of travel (default: the whole profile). [mm]"""
        if self.s_mm.size == 1:
            return float(self.error_mm[0])
        end = self.s_mm[-1] if length_mm is None else float(length_mm)
        s = np.linspace(0.0, end, max(2, int(math.ceil(end / _SPACING_MM)) + 1))
        return float(np.trapezoid(self.at(s), s) / end) if end > 0 else float(self.at(0.0))

    @property
    def label(self) -> str:
        return f"{self.name} (RECONSTRUCTED)" if self.reconstructed else self.name


@dataclass(frozen=True, slots=True, kw_only=True)
class Case2Targets:
    """What the thesis says about the Case 2 profile (all from calibration_data). [mm]"""

    min_mm: float
    max_mm: float
    mean_pass_mm: float
    mean_rectangle_mm: float
    rectangle_length_mm: float
    mean_circle_mm: float
    circle_length_mm: float


def _params(name: str) -> dict:
    import calibration_data

    params, _meta = calibration_data.load_parameters(name)
    return params


def case2_targets() -> Case2Targets:
    """The reconstruction targets, read from the shipped thesis tables (see module docstring)."""
    from calibration_data.load import load_columns
    from stiffness.paths import circle_path, rectangle_path

    cases = _params("position_error_cases")
    # two small thesis tables read without pandas (start-up time of ``thinwall control``, issue 20 §4)
    table = load_columns("face_sle_cases", ("case", "unsupported_mm"))
    paths = load_columns("paths_force_limits", ("path", "position_error_mm"))
    try:
        unsup = dict(zip(table["case"].astype(int).tolist(), table["unsupported_mm"].tolist()))
        delta1 = float(cases["case1"]["position_error_mm"])
        mean_pass = delta1 - (float(unsup[2]) - float(unsup[1]))
        errors = dict(zip(paths["path"].tolist(), paths["position_error_mm"].tolist()))
        return Case2Targets(min_mm=float(cases["case2"]["min_mm"]), max_mm=float(cases["case2"]["max_mm"]),
                            mean_pass_mm=mean_pass, mean_rectangle_mm=float(errors["rectangle"]),
                            rectangle_length_mm=rectangle_path().length_mm,
                            mean_circle_mm=float(errors["circle"]),
                            circle_length_mm=circle_path().length_mm)
    except KeyError as exc:
        raise InputFileError(f"calibration data lacks an entry the Case 2 reconstruction needs: {exc}") from None


#: Most rounds of the Case 2 solve (it settles in two or three). [-]
_CASE2_ROUNDS = 20


def _shape_terms(s: np.ndarray) -> np.ndarray:
    """The four shape functions multiplied by c0, c1, a1, a2, and the fixed ripple."""
    def bump(centre, width):
        return np.exp(-0.5 * ((s - centre) / width) ** 2)

    amplitude, wavelength, phase = _RIPPLE
    return (np.stack([np.ones_like(s), np.cos(math.pi * s / CASE2_PASS_LENGTH_MM), bump(*_DIP), bump(*_CREST)]),
            amplitude * np.sin(2 * math.pi * s / wavelength + phase))


@lru_cache(maxsize=1)
def _solve_case2(targets: Case2Targets) -> tuple[np.ndarray, np.ndarray]:
    """The four coefficients that meet the four targets exactly (min, max, pass mean, rectangle mean).

    The profile is linear in the coefficients, so with the samples where the minimum and the maximum
    fall held fixed the targets are a 4 x 4 linear system; it is solved, the extremes are found again,
    and so on until they stay put (two or three rounds; no optimiser needed).
    """
    s = np.linspace(0.0, CASE2_PASS_LENGTH_MM, int(round(CASE2_PASS_LENGTH_MM / _SPACING_MM)) + 1)
    basis, ripple = _shape_terms(s)
    n_rect = int(round(targets.rectangle_length_mm / _SPACING_MM)) + 1

    def mean(values, n=None):
        """Trapezoidal mean over the pass (or its first n samples), along the last axis."""
        v = values[..., :n] if n else values
        return np.trapezoid(v, s[:v.shape[-1]], axis=-1) / s[v.shape[-1] - 1]

    p = np.array([targets.mean_pass_mm, -0.02, targets.min_mm - targets.mean_pass_mm,
                  targets.max_mm - targets.mean_pass_mm])
    goal = np.array([targets.min_mm, targets.max_mm, targets.mean_pass_mm, targets.mean_rectangle_mm])
    extremes = None
    for _ in range(_CASE2_ROUNDS):
        d = p @ basis + ripple
        now = (int(np.argmin(d)), int(np.argmax(d)))
        if now == extremes:
            break
        extremes = now
        i, k = now
        A = np.stack([basis[:, i], basis[:, k], mean(basis), mean(basis, n_rect)])
        b = goal - np.array([ripple[i], ripple[k], mean(ripple), mean(ripple, n_rect)])
        p = np.linalg.solve(A, b)
    d = p @ basis + ripple
    residual = np.array([d.min(), d.max(), mean(d), mean(d, n_rect)]) - goal
    if np.max(np.abs(residual)) > 1e-7:
        raise InvalidParameterError(
            f"Case 2 reconstruction could not meet its targets (residuals {residual.tolist()} mm)")
    return s, d


def reconstruct_case2(targets: Case2Targets | None = None) -> PositionErrorProfile:
    """The RECONSTRUCTED Case 2 profile (module docstring), deterministic. [mm]"""
    targets = case2_targets() if targets is None else targets
    s, error = _solve_case2(targets)
    return PositionErrorProfile(
        name="case2", s_mm=s, error_mm=error, reconstructed=True,
        source="RECONSTRUCTED from thesis §4.3.3 bounds (-0.204..-0.054 mm), the Table 4.3 unsupported SLE "
               "(mean -0.1181 mm) and the Table 4.4 rectangle mean (-0.128 mm over 150 mm); Fig 4.13 "
               "is not tabulated")


def available_cases() -> list[int]:
    """The position-error cases of thesis §4.3.3: 0 (none), 1 (constant), 2 (RECONSTRUCTED profile). [-]"""
    return [0, 1, 2]


def check_case(case) -> int:
    """``case`` if it is one of :func:`available_cases`, else UnknownModelError naming them."""
    if isinstance(case, bool) or case not in available_cases():
        raise UnknownModelError(f"unknown position-error case {case!r}; known cases: "
                                f"{', '.join(map(str, available_cases()))}")
    return case


def position_error_case(case: int) -> PositionErrorProfile:
    """The position-error profile of thesis Case 0, 1 or 2 (§4.3.3)."""
    check_case(case)
    if case == 2:
        return reconstruct_case2()
    value = float(_params("position_error_cases")[f"case{case}"]["position_error_mm"])
    source = "thesis §4.3.3: no position error" if case == 0 else \
        "thesis §4.3.3: constant, the mean error measured by Onawumi et al. [141]"
    return PositionErrorProfile(name=f"case{case}", s_mm=np.array([0.0]), error_mm=np.array([value]),
                                reconstructed=False, source=source)
