"""A pocketed part's ``[pocket]`` section: the profile, the pad and the solid model's inputs.

Shared by ``thinwall pocket`` and the pocket section of ``thinwall report --part``. ``part`` is a
:class:`thinwall.parts.Part` (duck-typed: ``file``, ``material``, ``solid_spec``, ``label``),
so this package stays below the CLI on the import ladder.
"""

from __future__ import annotations

import tomllib

from pocket_milling.layout import PocketProfile
from pocket_milling.model import Pad, PocketPartModel
from thinwall_base.errors import InvalidParameterError

__all__ = ["pocket_section", "pocket_setup", "PROFILE_KEYS"]

PROFILE_KEYS = ("length_mm", "width_mm", "height_mm", "pocket_length_mm", "pocket_width_mm", "pocket_depth_mm",
                "floor_mm", "wall_mm")


def pocket_section(part) -> dict | None:
    """The part file's ``[pocket]`` table, or None when the part is not pocketed."""
    doc = tomllib.loads(part.file.read_text(encoding="utf-8"))
    return doc.get("pocket")


def _pick(override, section, key, default) -> float:
    return float(section.get(key, default) if override is None else override)


def pocket_setup(part, *, pad_size_mm=None, pad_stiffness_N_per_mm3=None, support_force_N=None,
                 element_mm=None) -> tuple[PocketProfile, Pad, PocketPartModel]:
    """Profile, pad and solid-model inputs from the part's ``[pocket]`` and ``[[clamp]]``s (None = the part's)."""
    p = pocket_section(part)
    if p is None:
        raise InvalidParameterError(f"{part.label}: no [pocket] section; the pocket study needs a pocketed "
                                    "L-profile part (e.g. the shipped pocket_profile)")
    missing = [k for k in PROFILE_KEYS if k not in p]
    if missing:
        raise InvalidParameterError(f"{part.label}: [pocket] lacks {', '.join(missing)}")
    profile = PocketProfile(**{k: float(p[k]) for k in PROFILE_KEYS}, columns=int(p.get("columns", 4)),
                            rows=int(p.get("rows", 2)))
    pad = Pad(size_mm=_pick(pad_size_mm, p, "pad_size_mm", 40.0),
              stiffness_N_per_mm3=_pick(pad_stiffness_N_per_mm3, p, "pad_stiffness_N_per_mm3", 0.88),
              damping_N_s_per_mm3=float(p.get("pad_damping_Ns_per_mm3", Pad().damping_N_s_per_mm3)),
              force_N=_pick(support_force_N, p, "support_force_N", 60.0))
    model = PocketPartModel(profile=profile, element_mm=_pick(element_mm, p, "element_mm", 12.0),
                            youngs_modulus_MPa=part.material.E_MPa, poisson_ratio=part.material.poisson,
                            clamps=_clamp_boxes(part))
    return profile, pad, model


def _clamp_boxes(part) -> tuple:
    """The part's [[clamp]]s as closed boxes (a plane becomes a box 2 tolerances thick). [mm]"""
    if part.solid_spec is None:
        return ()
    out = []
    for c in part.solid_spec.clamps:
        if c.box is not None:
            out.append((c.box.lo_mm, c.box.hi_mm))
        else:
            axis = "xyz".index(c.plane)
            lo, hi = [-1e9] * 3, [1e9] * 3
            lo[axis], hi[axis] = c.at_mm - c.tolerance_mm, c.at_mm + c.tolerance_mm
            out.append((tuple(lo), tuple(hi)))
    return tuple(out)
