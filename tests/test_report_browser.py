"""The report in a real browser: headless Chromium loads the page and every image on it.

The page is opened as a user would open it (``file://``), alone: it is copied into an empty
directory first, since it must work when sent without the files beside it. A probe page next to
it loads the report in a frame and, once the report has loaded, inspects every ``<img>`` of the
report's own document (the figures are embedded as PNG ``data:`` URIs, decoded by the browser)
and records which ones failed; Chromium's ``--dump-dom`` returns the result. A screenshot of the
report is written too, for the eye (``CDPR_REPORT_SCREENSHOT=path`` keeps it).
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
PROBE = """<!doctype html><html><body><pre id="out">pending</pre>
<iframe id="page" src="{page}" width="1200" height="800"></iframe><script>
const frame = document.getElementById("page");
frame.onload = () => {{
  let doc;
  try {{ doc = frame.contentDocument; }} catch (e) {{ doc = null; }}
  const out = document.getElementById("out");
  if (!doc) {{ out.textContent = "no access to the page"; return; }}
  const images = Array.from(doc.images);
  let left = images.length, bad = [];
  const done = () => {{ out.textContent = "loaded " + (images.length - bad.length) + " of " +
    images.length + (bad.length ? " failed: " + bad.join(", ") : "") +
    "; sections " + doc.querySelectorAll("h2").length; }};
  const check = (im, k) => {{ if (!(im.naturalWidth > 0)) bad.push(im.alt.slice(0, 40) || k);
    if (!--left) done(); }};
  if (!left) done();
  images.forEach((im, k) => {{
    if (im.complete) {{ check(im, k); return; }}
    im.onload = () => check(im, k);
    im.onerror = () => {{ bad.push(k); if (!--left) done(); }};
  }});
}};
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
    assert out.name == report.PAGE
    # Sent alone: the page without report.json or anything else beside it.
    alone = tmp_path / "mail"
    alone.mkdir()
    page = Path(shutil.copy(out, alone / "report.html"))
    text = page.read_text(encoding="utf-8")
    srcs = [html.unescape(n) for n in IMG.findall(text)]
    assert srcs, "the report has no image"
    # Every image is embedded (nothing to fetch, no external link).
    for n in srcs:
        assert n.startswith("data:image/png;base64,"), n[:60]
    probe = page.parent / "_probe.html"
    probe.write_text(PROBE.format(page=page.name), encoding="utf-8")
    dom = chromium("--virtual-time-budget=15000", "--dump-dom", probe.as_uri(), timeout=90)
    probe.unlink()
    result = re.search(r'<pre id="out">([^<]*)</pre>', dom.stdout)
    assert result, f"chromium did not run the probe: {dom.stderr[-500:]}"
    n_sections = text.count("<h2")
    expected = f"loaded {len(srcs)} of {len(srcs)}; sections {n_sections}"
    assert result.group(1) == expected, result.group(1)
    # And the page itself renders (a screenshot of some size is produced).
    shot = Path(os.environ.get("CDPR_REPORT_SCREENSHOT", tmp_path / "report.png"))
    run = chromium("--window-size=1400,3000", f"--screenshot={shot}", page.as_uri())
    assert shot.exists() and shot.stat().st_size > 20_000, run.stderr[-500:]


def test_measurement_page_and_every_image_load_in_chromium(tmp_path):
    """The comparison page of a fit of the example measurements: sent alone, every image loads."""
    from cdpr_fast import Robot
    from cdpr_fast import identification as I

    example = Path(__file__).resolve().parents[1] / "examples" / "cogiro_measurements"
    robot = Robot.example("cogiro")
    meas = I.read_measurements(example / "measurements.toml")
    res = I.fit(robot, meas, starts=1)
    out = report.measurement_report(robot, res, meas, tmp_path / "rep", command="cdpr-fast fit")
    assert out.name == report.MEASUREMENT_PAGE
    alone = tmp_path / "mail"
    alone.mkdir()
    page = Path(shutil.copy(out, alone / out.name))
    text = page.read_text(encoding="utf-8")
    srcs = [html.unescape(n) for n in IMG.findall(text)]
    assert len(srcs) == 1  # one measured FRF, one overlay
    assert all(n.startswith("data:image/png;base64,") for n in srcs)
    for key, _ in report.MEASUREMENT_SECTIONS:
        assert f'id="{key}"' in text
    probe = page.parent / "_probe.html"
    probe.write_text(PROBE.format(page=page.name), encoding="utf-8")
    dom = chromium("--virtual-time-budget=15000", "--dump-dom", probe.as_uri(), timeout=90)
    probe.unlink()
    result = re.search(r'<pre id="out">([^<]*)</pre>', dom.stdout)
    assert result, f"chromium did not run the probe: {dom.stderr[-500:]}"
    expected = f"loaded {len(srcs)} of {len(srcs)}; sections {text.count('<h2')}"
    assert result.group(1) == expected, result.group(1)
    shot = Path(os.environ.get("CDPR_MEASUREMENT_SCREENSHOT", tmp_path / "measurements.png"))
    run = chromium("--window-size=1400,3000", f"--screenshot={shot}", page.as_uri())
    assert shot.exists() and shot.stat().st_size > 20_000, run.stderr[-500:]
