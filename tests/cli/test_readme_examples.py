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

import pytest

from readme_transcripts import README, readme_examples, transcript_mismatch
from thinwall.cli import main
#: Commands that take more than a few seconds (the studies): marked slow.
SLOW_PREFIXES = (("control", "sweep"), ("control", "tune"), ("control", "--part"), ("sle", "benchmark"), ("sle", "reproduce"), ("lobes",),
                  ("stiffness", "--model", "solid"), ("frf", "--model", "solid"),
                  ("pocket", "stiffness"), ("pocket", "form-error"), ("pocket", "lobes"), ("simulate",))
#: Examples of a minute or more (FE-wall converged lobes, the Bayesian update, the pocket part's lobes):
#: marked heavy, run on demand with ``-m heavy``, outside .ci/run's 10-minute budget.
HEAVY_PREFIXES = (("lobes", "learn"), ("pocket", "lobes"), ("pocket", "control"), ("pocket", "frf"), ("pocket", "pad-fit"),
                  ("pocket", "benchmark"), ("lobes", "--x", "-125", "--y", "-6", "--rpm", "5000:20000:50"))
#: ``thinwall report`` is compared in tests/reports/test_build.py, on the report the slow run builds
#: once for every report test (``thinwall.cli.report.summary_lines`` of that report), not built again here.
ELSEWHERE = ("report",)


EXAMPLES = readme_examples(README.read_text(encoding="utf-8"))


def _params():
    params = []
    for line, argv, expected in EXAMPLES:
        if argv[0] in ELSEWHERE:
            continue
        slow = any(tuple(argv[:len(p)]) == p for p in SLOW_PREFIXES)
        heavy = any(tuple(argv[:len(p)]) == p for p in HEAVY_PREFIXES)
        params.append(pytest.param(argv, expected, id=f"README:{line}:{' '.join(argv[:3])}",
                                   marks=[pytest.mark.heavy] if heavy else [pytest.mark.slow] if slow else []))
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
