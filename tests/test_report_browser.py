"""The report in a real browser: headless Chromium loads the page and every image on it.

The page is opened as a user would open it (``file://``), alone: it is copied into an empty
directory first, since it must work when sent without the files beside it. A probe page next to
it loads the report in a frame and, once the report has loaded, inspects every ``<img>`` of the
report's own document (the figures are embedded as PNG ``data:`` URIs, decoded by the browser)
and records which ones failed; Chromium's ``--dump-dom`` returns the result. A screenshot of the
report is written too, for the eye (``CDPR_REPORT_SCREENSHOT=path`` keeps it). The same for the
page of a design study (:func:`cdpr_fast.report.design_report`).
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

STUDY = Path(__file__).resolve().parents[1] / "examples" / "studies" / "cogiro_design.toml"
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


def assert_page_loads(
    out: Path, tmp_path: Path, screenshot_env: str, name: str = report.PAGE
) -> str:
    """The page ``out``, sent alone, loads in Chromium with every image; a screenshot renders.

    Returns the page's text.
    """
    assert out.name == name
    # Sent alone: the page without report.json or anything else beside it.
    alone = tmp_path / "mail"
    alone.mkdir()
    page = Path(shutil.copy(out, alone / name))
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
    shot = Path(os.environ.get(screenshot_env, tmp_path / "report.png"))
    run = chromium("--window-size=1400,3000", f"--screenshot={shot}", page.as_uri())
    assert shot.exists() and shot.stat().st_size > 20_000, run.stderr[-500:]
    return text


def test_report_page_and_every_image_load_in_chromium(r8, tmp_path):
    out = report.write_report(r8, tmp_path / "rep", workspace_shape=(4, 4))
    assert_page_loads(out, tmp_path, "CDPR_REPORT_SCREENSHOT")


def test_design_report_and_every_image_load_in_chromium(tmp_path):
    """The design study's page (``CDPR_DESIGN_SCREENSHOT=path`` keeps its screenshot)."""
    from cdpr_fast import design

    ds = design.run_spec(design.load_spec(STUDY))
    out = report.design_report(ds, tmp_path / "study", command=["cdpr-fast", "design", "x.toml"])
    text = out.read_text(encoding="utf-8")
    for name in ("pareto_front", "objectives_vs_parameter", "chosen_first_platform_frequency_dsm"):
        assert f'<figure id="{name}"' in text, name
    assert_page_loads(out, tmp_path, "CDPR_DESIGN_SCREENSHOT")


def test_measurement_page_and_every_image_load_in_chromium(tmp_path):
    """The comparison page of a fit of the example measurements: sent alone, every image loads."""
    from cdpr_fast import Robot
    from cdpr_fast import identification as I

    example = Path(__file__).resolve().parents[1] / "examples" / "cogiro_measurements"
    robot = Robot.example("cogiro")
    meas = I.read_measurements(example / "measurements.toml")
    res = I.fit(robot, meas, starts=1)
    out = report.measurement_report(robot, res, meas, tmp_path / "rep", command="cdpr-fast fit")
    text = assert_page_loads(
        out, tmp_path, "CDPR_MEASUREMENT_SCREENSHOT", name=report.MEASUREMENT_PAGE
    )
    assert len(IMG.findall(text)) == 1  # the measured FRF with the model's before and after
    for key, _ in report.MEASUREMENT_SECTIONS:
        assert f'id="{key}"' in text
