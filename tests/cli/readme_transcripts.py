"""Reading the README's transcripts (``$ thinwall ...`` blocks) and comparing them with real output.

Used by tests/cli/test_readme_examples.py and, for ``thinwall report``, tests/reports/test_build.py.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_examples(text: str) -> list[tuple[int, list[str], list[str]]]:
    """``(line number, argv, expected stdout lines)`` of every ``$ thinwall`` line in a transcript block."""
    examples = []
    blocks = re.finditer(r"^```[^\n]*\n(.*?)^```", text, re.S | re.M)
    for block in blocks:
        lines = block.group(1).splitlines()
        if not lines or not lines[0].startswith("$ thinwall "):
            continue
        first = text.count("\n", 0, block.start()) + 2
        current = None
        for offset, line in enumerate(lines):
            if line.startswith("$ thinwall "):
                current = (first + offset, shlex.split(line[len("$ thinwall "):]), [])
                examples.append(current)
            elif current is not None:
                current[2].append(line)
    for _, _, expected in examples:       # a blank line separates two commands of one block
        while expected and not expected[-1].strip():
            expected.pop()
    return examples


def _line_matches(expected: str, actual: str) -> bool:
    pattern = ".*".join(re.escape(part) for part in expected.rstrip().split("…"))
    return re.fullmatch(pattern, actual.rstrip()) is not None


def transcript_mismatch(expected: list[str], actual: list[str]) -> str | None:
    """None if ``actual`` matches the README lines ``expected``, else a description of the first difference."""
    i = j = 0
    while i < len(expected):
        if expected[i].strip() == "...":
            if i + 1 == len(expected):
                return None
            while j < len(actual) and not _line_matches(expected[i + 1], actual[j]):
                j += 1
            if j == len(actual):
                return f"README line {expected[i + 1]!r} not found after '...'"
            i += 1
            continue
        if j >= len(actual):
            return f"output ends before README line {expected[i]!r}"
        if not _line_matches(expected[i], actual[j]):
            return f"README: {expected[i]!r}\n  output: {actual[j]!r}"
        i, j = i + 1, j + 1
    if j < len(actual):
        return f"output goes on after the README's last line: {actual[j]!r}"
    return None
