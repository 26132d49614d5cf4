"""``thinwall report``: options, refusal of existing folders, --json."""

import json

from thinwall.cli import main


def test_existing_folder_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "rep"
    out.mkdir()
    assert main(["report", "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("thinwall report: error: ") and "exists; pass --force" in err
    assert list(out.iterdir()) == []


def test_unknown_section_is_a_one_line_error(tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path / "rep"), "--sections", "forces,bogus"]) == 2
    err = capsys.readouterr().err
    assert "unknown section(s) bogus" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "rep").exists()


def test_json_prints_the_summary_only(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["report", "--out", str(out), "--sections", "forces", "--json"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert [record["section"] for record in summary["results"]] == ["forces"]
    assert summary["results"][0]["numbers"]["peripheral_max_Fy_rigid_N"] > 0
    assert summary["warnings"] == [] and summary["folder"] == str(out) and "build_time_s" in summary["report"]
    assert "thinwall report" in captured.err  # the tqdm bar goes to stderr
    assert (out / "index.html").is_file()
    # --force replaces it
    assert main(["report", "--out", str(out), "--sections", "forces", "--force", "--no-progress"]) == 0
