"""The report in a real browser: headless Chromium loads the page and every image on it.

The page is opened as a user would open it (``file://``); a probe page next to it loads each
image the report references with the browser's own decoder and records which ones failed, and
Chromium's ``--dump-dom`` returns the result. A screenshot of the report is written too, for
the eye (``CDPR_REPORT_SCREENSHOT=path`` keeps it).
"""

from __future__ import annotations

import html
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from cdpr_fast import report

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None and os.environ.get("CI"):
    pytest.fail("chromium is required in CI (.ci/run installs it)", pytrace=False)
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed")

IMG = re.compile(r'<img\s[^>]*src="([^"]+)"')
PROBE = """<!doctype html><html><body><pre id="out">pending</pre><script>
const names = {names};
let left = names.length, bad = [];
function done() {{ document.getElementById("out").textContent =
  "loaded " + (names.length - bad.length) + " of " + names.length +
  (bad.length ? " failed: " + bad.join(", ") : ""); }}
if (!left) done();
for (const n of names) {{
  const im = new Image();
  im.onload = () => {{ if (!(im.naturalWidth > 0)) bad.push(n); if (!--left) done(); }};
  im.onerror = () => {{ bad.push(n); if (!--left) done(); }};
  im.src = n;
}}
</script></body></html>"""


def chromium(*args: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    assert CHROMIUM is not None
    return subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--allow-file-access-from-files",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def test_report_page_and_every_image_load_in_chromium(r8, tmp_path):
    out = report.write_report(r8, tmp_path / "rep", workspace_shape=(4, 4))
    page = out if out.suffix == ".html" else out / "index.html"
    text = page.read_text(encoding="utf-8")
    names = [html.unescape(n) for n in IMG.findall(text)]
    assert names, "the report has no image"
    # Every image is a file the report wrote (no external link).
    for n in names:
        assert not re.match(r"^[a-z]+://", n) or n.startswith("data:"), n
    probe = page.parent / "_probe.html"
    probe.write_text(PROBE.format(names=repr(names)), encoding="utf-8")
    dom = chromium("--virtual-time-budget=10000", "--dump-dom", probe.as_uri())
    probe.unlink()
    result = re.search(r'<pre id="out">([^<]*)</pre>', dom.stdout)
    assert result, f"chromium did not run the probe: {dom.stderr[-500:]}"
    assert result.group(1) == f"loaded {len(names)} of {len(names)}", result.group(1)
    # And the page itself renders (a screenshot of some size is produced).
    shot = Path(os.environ.get("CDPR_REPORT_SCREENSHOT", tmp_path / "report.png"))
    run = chromium("--window-size=1400,3000", f"--screenshot={shot}", page.as_uri())
    assert shot.exists() and shot.stat().st_size > 20_000, run.stderr[-500:]
