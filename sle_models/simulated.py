"""The time-domain simulation of the cut (``simulation``) as one more SLE model of the registry (issue 19 §2).

At every position the wall's FRF there (``case.frf``) becomes uniform modes at the cutting point
(:meth:`simulation.ModalWall.from_modes`), and :func:`simulation.simulate_pass` cuts ``teeth`` tooth
periods of the pass there, starting on the nominal cut's periodic orbit: the regenerative chip of
every disc of every flute, the tool leaving the cut where the chip would be negative, chatter if the
cut is unstable. The SLE is what a probe reads on the line ``case.y_mm`` once the cut has settled
(:meth:`simulation.PassResult.settled_sle`: the last revolution's deepest flute, or the mean of the
last 20 revolutions when the cut chatters).

Which modes are simulated: those up to ``max_mode_Hz`` (default 4 kHz: on the thesis wall its four
lowest, to 3.2 kHz, 96-99 % of the static compliance; the modes above are Rayleigh-damped by more
than 30 % and would need a time step resolving 20 kHz). The modes left out, and the FRF's residual,
enter quasi-statically: their compliance times the nominal cutting force when the flute generates
the point (the static model's force, ``sle_models.static.nominal_forces``). A wall with no mode
below ``max_mode_Hz`` is therefore the static model (the registry's static-limit contract).

The support force: a constant force Fs, as every other model of the registry takes it. On the linear
modal wall a constant force shifts the wall, and every surface it leaves, by Fs H(0); the chip, a
difference between the surface now and the one the previous flute left, does not change, so neither
does the rest of the simulation, chatter and the tool leaving the cut included. One simulation per
position therefore serves every support force (SLE = simulated SLE at Fs = 0 - Fs H(0)), exactly;
``tests/simulation/test_sle_model.py`` checks it against a simulated soft head pushing Fs.
The head's stiffness and contact loss are not part of this model: ``thinwall simulate`` has them.

Cost: one simulation per position and distinct FRF (0.3-0.6 s each on the thesis cut), kept in
memory and on disk (``structure.cache.versioned_cache_dir``, keyed by the inputs and the code of
``simulation``, ``forcecoef`` and this module), so the benchmark's validations, its intervals and
the report reuse them.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np

from sle_models._common import check_steps, prepare_inputs, resolve_discs
from sle_models._registry import register_sle_model
from sle_models.frfs import frf_modes, frfs_per_position
from sle_models.prediction import SLECase, SLEPrediction
from sle_models.static import nominal_forces
from thinwall_base.errors import InvalidParameterError

__all__ = ["simulation", "shortcut_sle", "DEFAULT_MAX_MODE_HZ", "DEFAULT_TEETH", "MIN_STEPS_PER_TOOTH", "SETTLE_REVOLUTIONS"]

#: Highest natural frequency simulated; the modes above enter quasi-statically (module doc). [Hz]
DEFAULT_MAX_MODE_HZ = 4000.0
#: Tooth periods simulated at each position (the start is on the periodic orbit: a stable cut has settled
#: at once; an unstable one has grown into chatter well before, at the small seed of the start). [-]
DEFAULT_TEETH = 80
#: Fewest steps per tooth period (more when the highest simulated mode needs 20 per its period). [-]
MIN_STEPS_PER_TOOTH = 64
#: Revolutions averaged at the end of a chattering cut (what a probe sees of a surface that varies). [-]
SETTLE_REVOLUTIONS = 20

_GENERATING = ("time-domain simulation (regenerative chip of every disc and flute, exact modal update); the SLE "
               "the settled cut leaves; cutting_force_N is the nominal force when the flute generates the point")

_MEMORY: dict[str, tuple[float, bool, float]] = {}


@register_sle_model("simulation", requires=("frf",))
def simulation(case: SLECase, support_force_N=0.0, *, max_mode_Hz: float = DEFAULT_MAX_MODE_HZ,
               teeth: int = DEFAULT_TEETH, steps_per_tooth: int | None = None,
               n_discs: int | None = None) -> SLEPrediction:
    """Time-domain simulation of the cut at every position, the support as a constant force (module doc).

    Parameters
    ----------
    case : SLECase
        Tool, cut (peripheral down milling), coefficients, positions, line and the FRF at each position.
    support_force_N : float or array_like
        Support force, constant or one value per position (>= 0). [N]
    max_mode_Hz : float
        Highest natural frequency simulated; the modes above enter quasi-statically. [Hz]
    teeth : int
        Tooth periods simulated at each position (>= 2 revolutions). [-]
    steps_per_tooth : int, optional
        Time steps per tooth period (default: >= 64 and 20 per period of the highest simulated mode). [-]
    n_discs : int, optional
        Axial discs (default 0.1 mm thick). [-]

    Returns
    -------
    SLEPrediction
        ``stiffness_N_per_mm`` = 1/H(0), ``support_deflection_mm`` = Fs H(0); ``info``: per position
        ``chatter`` and ``chatter_frequency_Hz``, the simulated modes and the quasi-static share.
    """
    fs = prepare_inputs("simulation", case, support_force_N)
    if not (isinstance(max_mode_Hz, (int, float)) and math.isfinite(max_mode_Hz) and max_mode_Hz > 0):
        raise InvalidParameterError(f"simulation: max_mode_Hz must be a number > 0 Hz, got {max_mode_Hz!r}")
    if isinstance(teeth, bool) or not isinstance(teeth, (int, np.integer)) or teeth < 2 * case.tool.flutes:
        raise InvalidParameterError(f"simulation: teeth must be an integer >= {2 * case.tool.flutes} "
                                    f"(two revolutions), got {teeth!r}")
    n_discs = resolve_discs(case, n_discs)
    disc_height = case.cut.axial_depth_mm / n_discs
    frfs = frfs_per_position(case.frf, case.x_mm.size)
    at_generation, peak = nominal_forces(case, n_discs=n_discs, steps_per_tooth=360)
    force = float(np.min(at_generation))      # the deepest flute's, as the static model
    tooth_period = 60.0 / (case.tool.flutes * case.cut.rpm)
    cutting = np.empty(case.x_mm.size)
    chatter = np.zeros(case.x_mm.size, dtype=bool)
    chatter_Hz = np.full(case.x_mm.size, np.nan)
    quasi_static = np.empty(case.x_mm.size)
    steps_used = []
    for i, (x, frf) in enumerate(zip(case.x_mm, frfs)):
        f = np.asarray(frf.natural_frequency_Hz, dtype=float)
        keep = f <= max_mode_Hz
        comp = np.asarray(frf.modal_compliance_mm_per_N, dtype=float)
        rest = float(np.sum(comp[~keep]) + frf.residual_mm_per_N)
        quasi_static[i] = rest / float(np.sum(comp) + frf.residual_mm_per_N)
        dynamic = 0.0
        if np.any(keep):
            if np.any(np.asarray(frf.damping_ratio)[keep] >= 1) or np.any(comp[keep] <= 0):
                raise InvalidParameterError(
                    f"simulation: the FRF at x = {x:g} mm has a mode below {max_mode_Hz:g} Hz with damping >= 1 or "
                    "a modal compliance <= 0 (a direct FRF of an underdamped wall is needed); lower max_mode_Hz")
            steps = (check_steps(steps_per_tooth) if steps_per_tooth is not None else
                     max(MIN_STEPS_PER_TOOTH, math.ceil(20.0 * float(f[keep].max()) * tooth_period)))
            steps_used.append(steps)
            dynamic, chatter[i], chatter_Hz[i] = _settled(case, float(x), f[keep],
                                                          np.asarray(frf.damping_ratio, dtype=float)[keep],
                                                          comp[keep], teeth, steps, disc_height)
        cutting[i] = dynamic + force * rest
    static_compliance = np.array([float(np.sum(f.modal_compliance_mm_per_N) + f.residual_mm_per_N) for f in frfs])
    if np.any(static_compliance <= 0):
        raise InvalidParameterError("frf: the static limit H(0) must be > 0 mm/N at every position")
    return SLEPrediction.from_deflections(
        case, "simulation", fs, cutting_deflection_mm=cutting, support_deflection_mm=fs * static_compliance,
        cutting_force_N=np.full(case.x_mm.size, force), peak_cutting_force_N=np.full(case.x_mm.size, peak),
        stiffness_N_per_mm=1.0 / static_compliance, generating_force=_GENERATING,
        info={"frf_modes": frf_modes(frfs), "max_mode_Hz": float(max_mode_Hz), "teeth": int(teeth),
              "steps_per_tooth": sorted(set(steps_used)), "n_discs": n_discs,
              "quasi_static_share": quasi_static.tolist(), "chatter": chatter.tolist(),
              "chatter_frequency_Hz": [None if not c else float(h) for c, h in zip(chatter, chatter_Hz)]})


def _settled(case, x_mm, f_Hz, zeta, compliance, teeth, steps, disc_height_mm) -> tuple[float, bool, float]:
    """(settled SLE at Fs = 0 [mm], chatter, chatter frequency [Hz]) of one position, from the caches."""
    key = _key(case, f_Hz, zeta, compliance, teeth, steps, disc_height_mm)
    if key not in _MEMORY:
        _MEMORY[key] = _disk(key, case, x_mm, f_Hz, zeta, compliance, teeth, steps, disc_height_mm)
    return _MEMORY[key]


def _key(case, *values) -> str:
    """Digest of everything the settled cut depends on (not the position: the modes are uniform)."""
    h = hashlib.sha256()
    h.update(repr((case.tool, case.cut, case.coefficients.as_dict(), case.y_mm)).encode())
    for v in values:
        h.update(np.asarray(v, dtype=float).tobytes())
    return h.hexdigest()[:32]


def _disk(key, case, x_mm, f_Hz, zeta, compliance, teeth, steps, disc_height_mm):
    from structure.cache import versioned_cache_dir

    folder = versioned_cache_dir("simulation", "forcecoef")
    if folder is None:
        return _simulate(case, x_mm, f_Hz, zeta, compliance, teeth, steps, disc_height_mm)
    folder = folder / "sle_model" / hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:12]
    path = folder / f"{key}.npy"
    try:
        value = np.load(path)
        return float(value[0]), bool(value[1]), float(value[2])
    except (OSError, ValueError, IndexError):
        pass
    result = _simulate(case, x_mm, f_Hz, zeta, compliance, teeth, steps, disc_height_mm)
    try:   # a cache that cannot be written (read-only home) costs time, never the result
        folder.mkdir(parents=True, exist_ok=True)
        tmp = folder / f"{key}.{np.random.default_rng().integers(1 << 30)}.tmp.npy"
        np.save(tmp, np.array(result, dtype=float))
        tmp.replace(path)
    except OSError:
        pass
    return result


def _simulate(case, x_mm, f_Hz, zeta, compliance, teeth, steps, disc_height_mm):
    from simulation import ModalWall, simulate_pass

    wall = ModalWall.from_modes(f_Hz, zeta, 1.0 / compliance)
    length = teeth * case.cut.feed_mm_per_tooth
    result = simulate_pass(case.scenario, wall, x_start_mm=x_mm, x_stop_mm=x_mm - length, steps_per_tooth=steps,
                           disc_height_mm=disc_height_mm, reference_y_mm=case.y_mm, max_steps=(teeth + 2) * steps)
    if result.diverged:
        raise InvalidParameterError(f"simulation at x = {x_mm:g} mm diverged (a numerical blow-up, not chatter): "
                                    f"{result.warnings[0] if result.warnings else ''}")
    sle = result.settled_sle(case.y_mm, revolutions=SETTLE_REVOLUTIONS)
    return sle, bool(result.chatter.chatter), float(result.chatter.frequency_Hz or np.nan)


def shortcut_sle(scenario, x_mm, y_mm: float, support_force_N: float, *, stiffness_map=None, frf_at=None):
    """The static, frequency and EPM models on the simulated cut's line (those whose inputs exist). [mm]

    ``stiffness_map`` (a ``stiffness.StiffnessMap``) feeds static and EPM, ``frf_at(x) -> ModalFRF``
    the frequency model. Returns {model: SLE array}.
    """
    from sle_models._registry import predict_sle

    x = np.asarray(x_mm, dtype=float)
    out = {}
    frfs = tuple(frf_at(float(v)) for v in x) if frf_at is not None else None
    for model, needs in (("static", stiffness_map), ("frequency", frfs), ("epm", stiffness_map)):
        if needs is None:
            continue
        case = SLECase(scenario=scenario, x_mm=x, y_mm=float(y_mm), stiffness=stiffness_map,
                       frf=frfs if model == "frequency" else None)
        out[model] = np.asarray(predict_sle(model, case, support_force_N).sle_mm, dtype=float)
    return out
