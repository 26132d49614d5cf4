"""The README's examples are what the commands print (issue 8 §3).

Every fenced block of README.md whose first line is ``$ thinwall ...`` is a
transcript: each ``$ thinwall ARGS`` line is run through ``thinwall.cli.main``
(in a fresh folder, so files it writes go there) and its stdout must equal the
lines below it, text and numbers to their printed digits. Two notations stand
for what differs between runs or what the README leaves out:

- ``…`` inside a line matches any text (a build time, an installation path);
- a line ``...`` skips output lines up to the next line that matches.

Updating an example is editing the README text only: the commands and the
expected output both come from it (fit and control outputs change when the
fit and loop rewrites land; paste the new output).
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from thinwall.cli import main

README = Path(__file__).resolve().parents[2] / "README.md"
#: Commands that take more than a few seconds (studies, the whole report): marked slow.
SLOW_PREFIXES = (("control", "sweep"), ("sle", "benchmark"), ("sle", "reproduce"), ("report",))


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


EXAMPLES = readme_examples(README.read_text(encoding="utf-8"))


def _params():
    params = []
    for line, argv, expected in EXAMPLES:
        slow = any(tuple(argv[:len(p)]) == p for p in SLOW_PREFIXES)
        params.append(pytest.param(argv, expected, id=f"README:{line}:{' '.join(argv[:3])}",
                                   marks=[pytest.mark.slow] if slow else []))
    return params


def test_the_readme_has_examples_of_every_everyday_command():
    commands = {tuple(argv[:2]) if argv[0] in ("sle", "data", "geometry") else (argv[0],)
                for _, argv, _ in EXAMPLES}
    assert {("fit",), ("forces",), ("stiffness",), ("frf",), ("geometry", "tprofile"), ("sle", "predict"),
            ("sle", "benchmark"), ("control",), ("data", "list"), ("report",)} <= commands


@pytest.mark.parametrize("argv, expected", _params())
def test_readme_example_is_the_real_output(argv, expected, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 0, err
    problem = transcript_mismatch(expected, out.splitlines())
    assert problem is None, f"thinwall {' '.join(argv)}: {problem}"


@pytest.mark.parametrize("expected, actual, ok", [
    (["a 1.5 b"], ["a 1.5 b"], True),
    (["a 1.5 b"], ["a 1.6 b"], False),                   # a number to its printed digits
    (["in … s"], ["in 19.5 s"], True),
    (["x", "...", "z"], ["x", "y1", "y2", "z"], True),
    (["x", "..."], ["x", "y"], True),
    (["x"], ["x", "y"], False),                          # output the README does not show
    (["x", "y"], ["x"], False),
])
def test_the_transcript_comparison(expected, actual, ok):
    assert (transcript_mismatch(expected, actual) is None) is ok
