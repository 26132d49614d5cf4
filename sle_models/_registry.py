"""One registry and one dispatcher for the SLE models (STYLE.md §2.3).

Each model is a public function ``model(case, support_force_N=0.0, *, options...)``
in its own module, decorated with :func:`register_sle_model`, which records
its name, the optional inputs of the :class:`~sle_models.prediction.SLECase`
it cannot work without (``requires``) and its model-specific options (the
keyword parameters after ``case`` and ``support_force_N``). :func:`predict_sle` checks the
requirements and the options before calling it, so a missing FRF or a
misspelt option fails with a message naming the model, never deep inside.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Callable, Mapping

from thinwall_base.errors import InvalidParameterError, UnknownModelError

__all__ = ["SLEModelSpec", "register_sle_model", "available_sle_models", "sle_model_spec",
           "predict_sle", "check_required", "SHARED_INPUTS", "OPTIONAL_INPUTS"]

#: The parameters every model takes first: the case and the support force.
SHARED_INPUTS = ("case", "support_force_N")

#: Inputs a model may require, with what to pass (used in the error messages).
OPTIONAL_INPUTS = {
    "stiffness": "a static-stiffness map (stiffness.StiffnessMap, e.g. stiffness.measured_map())",
    "frf": "the wall's FRF at each position (stiffness.frf.ModalFRF, e.g. from sle_models.wall_frfs)",
    "measured_sle": "measured SLE to identify the model from (sle_models.MeasuredSLE, e.g. "
                    "sle_models.measured_sle_table())",
}


@dataclass(frozen=True, slots=True)
class SLEModelSpec:
    """A registered model: its name, function, required inputs and options."""

    name: str
    function: Callable
    requires: tuple[str, ...]
    options: tuple[str, ...]
    summary: str


_REGISTRY: dict[str, SLEModelSpec] = {}

#: The modules whose models register themselves on import, in the registry's order. The registry
#: imports them on its first query, so ``import sle_models`` (and the controllers' plant,
#: ``sle_models.coupling``) does not load pandas and every model.
MODEL_MODULES = ("sle_models.static", "sle_models.frequency", "sle_models.hybrid", "sle_models.epm",
                 "sle_models.npm", "sle_models.npm_m", "sle_models.ours", "sle_models.simulated")


def _load_models() -> None:
    import importlib

    for module in MODEL_MODULES:
        importlib.import_module(module)


def register_sle_model(name: str, *, requires: tuple[str, ...] = ()):
    """Decorator registering an SLE model function under ``name``.

    Parameters
    ----------
    name : str
        Lowercase model name (unique). [-]
    requires : tuple of str
        Optional inputs the model needs: any of ``stiffness``, ``frf``, ``measured_sle``. [-]

    Raises
    ------
    InvalidParameterError
        Duplicate name, unknown requirement, or a function whose first
        parameters are not ``case, support_force_N``.
    """
    if not isinstance(name, str) or not name or name != name.lower():
        raise InvalidParameterError(f"SLE model name must be a non-empty lowercase string, got {name!r}")
    unknown = [r for r in requires if r not in OPTIONAL_INPUTS]
    if unknown:
        raise InvalidParameterError(f"register_sle_model({name!r}): unknown requirement(s) {unknown}; "
                                    f"known: {', '.join(OPTIONAL_INPUTS)}")

    def decorate(func: Callable) -> Callable:
        if name in _REGISTRY:
            raise InvalidParameterError(f"SLE model {name!r} is already registered")
        params = inspect.signature(func).parameters
        if any(p.kind in (p.VAR_KEYWORD, p.VAR_POSITIONAL) for p in params.values()):
            raise InvalidParameterError(f"SLE model {name!r}: *args/**kwargs are not allowed")
        if tuple(params)[:len(SHARED_INPUTS)] != SHARED_INPUTS:
            raise InvalidParameterError(f"SLE model {name!r} must take ({', '.join(SHARED_INPUTS)}, *, options...), "
                                        f"got ({', '.join(params)})")
        options = tuple(p for p in params if p not in SHARED_INPUTS)
        doc = inspect.getdoc(func) or ""
        _REGISTRY[name] = SLEModelSpec(name=name, function=func, requires=tuple(requires),
                                       options=options, summary=doc.splitlines()[0] if doc else "")
        return func

    return decorate


def check_required(model: str, **inputs) -> None:
    """Raise the dispatcher's message if a model function is called directly without a required input."""
    for need, value in inputs.items():
        if value is None:
            raise InvalidParameterError(f"model {model!r} requires {need}: {OPTIONAL_INPUTS[need]}")


def available_sle_models() -> list[str]:
    """Names of the registered SLE models: the shipped ones in ``MODEL_MODULES`` order, then any other
    in registration order (so the order does not depend on which module was imported first)."""
    _load_models()
    rank = {module: i for i, module in enumerate(MODEL_MODULES)}
    names = list(_REGISTRY)
    return sorted(names, key=lambda n: (rank.get(_REGISTRY[n].function.__module__, len(rank)), names.index(n)))


def sle_model_spec(model: str) -> SLEModelSpec:
    """The registry entry of ``model``.

    Raises
    ------
    UnknownModelError
        The name is not registered; the message lists the known names.
    """
    _load_models()
    try:
        return _REGISTRY[model]
    except (KeyError, TypeError):
        raise UnknownModelError(f"unknown SLE model {model!r}; known models: "
                                f"{', '.join(available_sle_models())}") from None


def predict_sle(model: str, case, support_force_N=0.0, *, options: Mapping[str, object] | None = None):
    """Predict the SLE along the wall with the model called ``model``.

    Parameters
    ----------
    model : str
        A name from :func:`available_sle_models`. [-]
    case : SLECase
        Tool, cut, coefficients, positions and the optional inputs. [-]
    support_force_N : float or array_like
        Support force, constant or one value per position. [N]
    options : mapping, optional
        Model-specific options (e.g. ``{"generating_force": "peak"}``); an
        option the model does not take is an error. [-]

    Returns
    -------
    SLEPrediction

    Raises
    ------
    UnknownModelError
        Unknown model name (the message lists the known ones).
    InvalidParameterError
        A required input is missing from ``case`` or an option is unknown.
    """
    spec = sle_model_spec(model)
    check_required(spec.name, **{need: getattr(case, need) for need in spec.requires})
    options = dict(options or {})
    bad = sorted(set(options) - set(spec.options))
    if bad:
        raise InvalidParameterError(
            f"model {spec.name!r} has no option(s) {', '.join(bad)}; its options: "
            f"{', '.join(spec.options) if spec.options else '(none)'}")
    return spec.function(case, support_force_N, **options)
