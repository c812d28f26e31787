"""The report in a real browser: headless Chromium opens index.html from disk.

Chromium is driven through its DevTools pipe (grader/bench/browser.py). The page must load every image (naturalWidth > 0), log no console error (a missing file shows
up as "Failed to load resource"), and its screenshot must not be blank. A second check
deletes one PNG and expects the same probe to notice, so the probe itself can fail.

Set REPORT_SCREENSHOT_DIR to keep the screenshots for a look.
"""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import ASSIGNMENTS, COURSE, lay_out, solution

from grader import runner
from grader.bench.browser import CHROMIUM, HEIGHT, WIDTH, Chromium
from grader.report import write_report

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium on PATH (Debian: apt-get install chromium; "
                                                          ".ci/run installs it)")


@pytest.fixture(scope="module")
def failing_report(worker, tmp_path_factory):
    """A submission that fails in three ways: NaN pixels, a wrong exponent, a compile error; one assignment passes."""
    root = tmp_path_factory.mktemp("browser") / "submission"
    vert, frag = solution("blinn_phong")
    # no clamp on the pow() base: undefined for n.h < 0, NaN on llvmpipe (measured: docs/security.md)
    frag = frag.replace("pow(max(dot(n, h), 0.0), shininess)", "pow(dot(n, h), shininess)")
    files = {"blinn_phong": (vert, frag)}
    vert, frag = solution("phong")
    files["phong"] = (vert, frag.replace("void main()", "// </pre><script>alert(1)</script>\nfloat f() { return y; }\n"
                                                        "void main()"))
    files["cel"] = solution("cel")
    lay_out(root, files)
    g = runner.grade_folder(root, None, runner.Options(COURSE, keep_images=True), worker=worker)
    statuses = {a.name: a.status.value for a in g.result.assignments}
    assert statuses == {"blinn_phong": "failed", "phong": "compile_error", "cel": "passed",
                        **{n: "not_submitted" for n in ASSIGNMENTS if n not in ("blinn_phong", "phong", "cel")}}
    assert any(s.nonfinite_pixels for s in g.result.assignments[0].scenes)
    return write_report(root.parent / "report", g.result, COURSE, g.images, submission=root)


@pytest.fixture(scope="module")
def browser():
    b = Chromium()
    yield b
    b.close()


def _keep(name: str, png: bytes):
    keep = os.environ.get("REPORT_SCREENSHOT_DIR")
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        (Path(keep) / name).write_bytes(png)


def test_report_loads_in_chromium(browser, failing_report):
    seen = browser.open(failing_report)
    _keep("report.png", seen["screenshot"])
    assert seen["images"], "the page shows no image"
    assert [i for i in seen["images"] if not (i["complete"] and i["width"] > 0)] == []
    assert seen["errors"] == []
    shot = np.asarray(Image.open(io.BytesIO(seen["screenshot"])).convert("RGB"))
    assert shot.shape[:2] == (HEIGHT, WIDTH)
    assert shot.std() > 10 and len(np.unique(shot.reshape(-1, 3), axis=0)) > 100, "the screenshot is blank"


PHONE = 420
OVERFLOW_PROBE = """JSON.stringify({page: document.documentElement.scrollWidth, view: document.documentElement.clientWidth,
    wide: Array.from(document.querySelectorAll('body *')).filter(e => {
        const r = e.getBoundingClientRect();
        return r.right > document.documentElement.clientWidth + 0.5;  // the code excerpt too: it wraps
    }).slice(0, 5).map(e => e.tagName + '.' + e.className),
    cut: Array.from(document.querySelectorAll('.source')).filter(e => e.scrollWidth > e.clientWidth + 0.5).length})"""


def test_report_has_no_horizontal_scroll_at_phone_width(browser, failing_report):
    """420 px wide (a phone): the page must not scroll sideways; only a code excerpt may, inside its box."""
    browser.resize(PHONE, 900)
    try:
        browser.events.clear()
        seen = browser.open(failing_report)
        widths = json.loads(browser.command("Runtime.evaluate", session=True, expression=OVERFLOW_PROBE,
                                         returnByValue=True)["result"]["value"])
        shot = browser.command("Page.captureScreenshot", session=True, format="png",
                            captureBeyondViewport=True)["data"]
    finally:
        browser.resize(WIDTH, HEIGHT)
    _keep("report-phone.png", base64.b64decode(shot))
    assert PHONE - 20 <= widths["view"] <= PHONE  # less the vertical scroll bar
    assert widths["page"] <= widths["view"] and widths["wide"] == [], widths
    assert widths["cut"] == 0, widths  # no source excerpt scrolls: its lines wrap
    assert seen["errors"] == []
    image = np.asarray(Image.open(io.BytesIO(base64.b64decode(shot))).convert("RGB"))
    assert image.shape[1] <= PHONE and image.std() > 10, "the screenshot is blank or wider than the phone"


def test_the_overflow_probe_notices_a_wide_page(browser, failing_report, tmp_path):
    """The same probe on a page made too wide (a fixed 800 px block): it must say so."""
    wide = tmp_path / "wide"
    shutil.copytree(failing_report.parent, wide)
    page = (wide / failing_report.name).read_text().replace("<body>", '<body><div style="width:800px">x</div>', 1)
    (wide / failing_report.name).write_text(page)
    browser.resize(PHONE, 900)
    try:
        browser.open(wide / failing_report.name)
        widths = json.loads(browser.command("Runtime.evaluate", session=True, expression=OVERFLOW_PROBE,
                                         returnByValue=True)["result"]["value"])
    finally:
        browser.resize(WIDTH, HEIGHT)
    assert widths["page"] > widths["view"] and widths["wide"], widths


def test_the_probe_notices_a_missing_image(browser, failing_report, tmp_path):
    broken = tmp_path / "broken"
    shutil.copytree(failing_report.parent, broken)
    victim = sorted(broken.glob("*.gate.png"))[0]
    victim.unlink()
    browser.events.clear()
    seen = browser.open(broken / failing_report.name)
    bad = [i["src"] for i in seen["images"] if i["width"] == 0]
    assert bad == [victim.name]
    assert any("Failed to load resource" in e for e in seen["errors"]), seen["errors"]


LAYOUT_PROBE = """JSON.stringify(Array.from(document.querySelectorAll('details.scene[open] .panels')).map(p =>
    Array.from(p.querySelectorAll('img')).map(i => {const r = i.getBoundingClientRect();
        return {alt: i.alt, left: r.left, right: r.right, top: r.top, bottom: r.bottom};})))"""


def test_at_phone_width_the_render_and_the_reference_sit_side_by_side(browser, failing_report):
    """420 px: your render and the reference on one row (two-up), the heat map and the gate on the row
    below, so the two pictures to compare are on the screen together."""
    browser.resize(PHONE, 900)
    try:
        browser.open(failing_report)
        scenes = json.loads(browser.command("Runtime.evaluate", session=True, expression=LAYOUT_PROBE,
                                         returnByValue=True)["result"]["value"])
        view = browser.command("Runtime.evaluate", session=True, returnByValue=True,
                            expression="document.documentElement.clientWidth")["result"]["value"]
    finally:
        browser.resize(WIDTH, HEIGHT)
    assert len(scenes) >= 5, scenes  # blinn_phong's failing scenes, unfolded
    for panels in scenes:
        student, reference, heat, gate = panels
        assert student["alt"] == "your render" and reference["alt"].startswith("reference")
        assert abs(student["top"] - reference["top"]) < 1 and student["right"] <= reference["left"]
        assert reference["right"] <= view and student["left"] >= 0
        assert student["right"] - student["left"] >= 150  # not shrunk to a stamp: about half the screen each
        assert abs(heat["top"] - gate["top"]) < 1 and heat["top"] >= student["bottom"]
        assert gate["bottom"] - student["top"] < 900  # the four panels fit on one phone screen
