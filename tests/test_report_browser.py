"""The report in a real browser: headless Chromium opens index.html from disk.

Chromium is driven through its DevTools protocol over ``--remote-debugging-pipe`` (file
descriptors 3 and 4, NUL-separated JSON; no websocket library, no network port). The
page must load every image (naturalWidth > 0), log no console error (a missing file shows
up as "Failed to load resource"), and its screenshot must not be blank. A second check
deletes one PNG and expects the same probe to notice, so the probe itself can fail.

Set REPORT_SCREENSHOT_DIR to keep the screenshots for a look.
"""

from __future__ import annotations

import base64
import fcntl
import io
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import ASSIGNMENTS, COURSE, lay_out, solution

from grader import runner
from grader.report import write_report

CHROMIUM = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium on PATH (Debian: apt-get install chromium; "
                                                          ".ci/run installs it)")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--mute-audio", "--remote-debugging-pipe"]
WIDTH, HEIGHT = 1280, 1000
PROBE = """JSON.stringify(Array.from(document.images).map(i => ({src: i.getAttribute('src'), complete: i.complete,
            width: i.naturalWidth})))"""


class Chromium:
    """A headless Chromium and one page, spoken to over the DevTools pipe."""

    def __init__(self, timeout: float = 60.0):
        self.deadline = time.monotonic() + timeout
        self.profile = tempfile.mkdtemp(prefix="grader-chromium-")
        to_child, self._w = os.pipe()
        self._r, from_child = os.pipe()
        # the child reads commands on fd 3 and writes answers on fd 4: move both ends out of the way first
        hi_in, hi_out = fcntl.fcntl(to_child, fcntl.F_DUPFD, 10), fcntl.fcntl(from_child, fcntl.F_DUPFD, 10)
        os.close(to_child)
        os.close(from_child)

        def wire():
            os.dup2(hi_in, 3)
            os.dup2(hi_out, 4)

        self.proc = subprocess.Popen([CHROMIUM, *FLAGS, f"--user-data-dir={self.profile}", "about:blank"],
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     pass_fds=(3, 4), preexec_fn=wire)
        os.close(hi_in)
        os.close(hi_out)
        self._buf, self._id, self.events = b"", 0, []
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable", session=True)
        self.resize(WIDTH, HEIGHT)

    def resize(self, width: int, height: int, mobile: bool = False) -> None:
        self.call("Emulation.setDeviceMetricsOverride", session=True, width=width, height=height,
                  deviceScaleFactor=1, mobile=mobile)

    def _read(self) -> dict:
        while b"\0" not in self._buf:
            left = self.deadline - time.monotonic()
            if left <= 0 or not select.select([self._r], [], [], left)[0]:
                raise TimeoutError("Chromium did not answer in time")
            chunk = os.read(self._r, 1 << 20)
            if not chunk:
                raise RuntimeError(f"Chromium exited (status {self.proc.poll()})")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, session: bool = False, **params):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._read()
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method: str):
        while True:
            for i, m in enumerate(self.events):
                if m.get("method") == method:
                    return self.events.pop(i)
            self.events.append(self._read())

    def console_errors(self) -> list[str]:
        out = []
        for m in self.events:
            p = m.get("params", {})
            if m.get("method") == "Runtime.exceptionThrown":
                out.append(p["exceptionDetails"].get("text", "exception"))
            elif m.get("method") == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append(" ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif m.get("method") == "Log.entryAdded" and p["entry"].get("level") == "error":
                out.append(f"{p['entry'].get('text')} {p['entry'].get('url', '')}")
        return out

    def open(self, path: Path) -> dict:
        """Load a file, wait for its load event (images included), return what the probe saw."""
        self.call("Page.navigate", session=True, url=path.resolve().as_uri())
        self.wait_for("Page.loadEventFired")
        images = json.loads(self.call("Runtime.evaluate", session=True, expression=PROBE,
                                      returnByValue=True)["result"]["value"])
        shot = base64.b64decode(self.call("Page.captureScreenshot", session=True, format="png")["data"])
        return {"images": images, "errors": self.console_errors(), "screenshot": shot}

    def close(self):
        try:
            self.call("Browser.close")
        except Exception:
            pass
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._r)
        os.close(self._w)
        shutil.rmtree(self.profile, ignore_errors=True)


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
        widths = json.loads(browser.call("Runtime.evaluate", session=True, expression=OVERFLOW_PROBE,
                                         returnByValue=True)["result"]["value"])
        shot = browser.call("Page.captureScreenshot", session=True, format="png",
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
        widths = json.loads(browser.call("Runtime.evaluate", session=True, expression=OVERFLOW_PROBE,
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
        scenes = json.loads(browser.call("Runtime.evaluate", session=True, expression=LAYOUT_PROBE,
                                         returnByValue=True)["result"]["value"])
        view = browser.call("Runtime.evaluate", session=True, returnByValue=True,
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
