"""The report's opening summary: what a colleague reads in a minute.

Every line is computed from the sections' own results (their ``summary``
numbers, ``answer`` and ``undecided`` fields), never typed in: the
recommended support force (peripheral section) and controller (controller
section) with the form error they leave, the best SLE model out of sample
(benchmark section), whether the supported wall can be cut aggressively
(stability section), and what the data could not decide. A section that was
not built says so in its line.
"""

from __future__ import annotations

__all__ = ["part_name", "digest_lines"]

def part_name() -> str:
    """Name of the part the shipped data describe (``calibration_data/parts/thesis/part.toml``). [-]"""
    import tomllib
    from importlib.resources import files

    text = (files("calibration_data") / "parts" / "thesis" / "part.toml").read_text(encoding="utf-8")
    return str(tomllib.loads(text)["name"])


def _by_key(sections) -> dict:
    return {s.key: s for s in sections}


def _answer_or_missing(section, what: str) -> str:
    if section is None:
        return f"{what}: section not built."
    if not section.available:
        return f"{what}: not available ({section.unavailable})."
    return section.answer or f"{what}: the section gives no single answer."


def digest_lines(sections) -> list[tuple[str, str]]:
    """(label, sentence) pairs of the opening summary, in reading order.

    Parameters
    ----------
    sections : sequence of SectionResult
        The built sections (any subset). [-]

    Returns
    -------
    list of (str, str)
        Labels "Part", "Support force", "Controller", "Best model out of sample", "Stability",
        then one "Not decided" line per undecided question (or one saying there is none). [-]
    """
    by_key = _by_key(sections)
    lines = [("Part", f"{part_name()}, from P. L. Fomo Kengne's PhD thesis and Sun et al. (2019)")]
    for key, label in (("peripheral", "Support force (peripheral cut)"), ("controllers", "Controller (face cut)"),
                       ("benchmark", "Best model out of sample"), ("stability", "Stability")):
        if key in by_key:
            lines.append((label, _answer_or_missing(by_key[key], label)))
    undecided = [text for s in sections if s.available for text in s.undecided]
    lines += [("Not decided", text) for text in undecided] or [("Not decided", "nothing flagged by the sections built")]
    return lines
