"""Open the report in headless Chromium and check that every image loads (skipped without Chromium).

The page has no scripts of its own; the test writes a copy with a small
inline script that, once the page has loaded, records for every <img>
whether it decoded (``complete`` and ``naturalWidth > 0``), then reads the
DOM Chromium dumps. Network access is disabled by the flags, so an image
that needed the network would fail.
"""

import re
import shutil
import subprocess
from pathlib import Path

import pytest


def _chromium():
    for candidate in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if candidate and Path(candidate).is_file():
            return candidate
    return None


CHROMIUM = _chromium()

_PROBE = """<script>
window.addEventListener("load", function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  var out = document.createElement("pre");
  out.id = "image-check";
  out.textContent = "IMAGES " + ok + "/" + imgs.length;
  document.body.appendChild(out);
});
</script>"""


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (/usr/bin/chromium or chromium on PATH)")
def test_every_image_loads_in_headless_chromium(report_dir, tmp_path):
    html = (report_dir / "index.html").read_text(encoding="utf-8")
    probe = report_dir / "_chromium_probe.html"
    probe.write_text(html.replace("</body>", _PROBE + "\n</body>"), encoding="utf-8")
    try:
        result = subprocess.run(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run",
             f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=10000", "--dump-dom",
             probe.as_uri()],
            capture_output=True, text=True, timeout=120)
    finally:
        probe.unlink()
    match = re.search(r"IMAGES (\d+)/(\d+)", result.stdout)
    assert match, f"no probe output from Chromium (rc {result.returncode}): {result.stderr[-2000:]}"
    ok, total = int(match.group(1)), int(match.group(2))
    assert total == len(list((report_dir / "figures").glob("*.png"))) > 0
    assert ok == total, f"{total - ok} of {total} images did not load"
