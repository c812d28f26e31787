"""A headless Chromium spoken to over its DevTools pipe: the report's browser test and the bench's
save-to-page latency (grader/bench/watch.py) both drive it.

Chromium is driven through its DevTools protocol over ``--remote-debugging-pipe`` (file
descriptors 3 and 4, NUL-separated JSON; no websocket library, no network port). POSIX only.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

CHROMIUM = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--mute-audio", "--remote-debugging-pipe"]
WIDTH, HEIGHT = 1280, 1000
IMAGES_PROBE = """JSON.stringify(Array.from(document.images).map(i => ({src: i.getAttribute('src'), complete: i.complete,
            width: i.naturalWidth})))"""


class Chromium:
    """A headless Chromium and one page, spoken to over the DevTools pipe."""

    def __init__(self, timeout: float = 60.0):
        if CHROMIUM is None:
            raise RuntimeError("no Chromium on PATH (Debian: apt-get install chromium)")
        self.timeout = timeout  # for each answer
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
        self._buf, self._id = b"", 0
        self.events: list[dict] = []
        target = self.command("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.command("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.command(f"{domain}.enable", session=True)
        self.resize(WIDTH, HEIGHT)

    def resize(self, width: int, height: int, mobile: bool = False) -> None:
        self.command("Emulation.setDeviceMetricsOverride", session=True, width=width, height=height,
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

    def command(self, method: str, session: bool = False, **params):  # not call(): a worker job's name there
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        self.deadline = time.monotonic() + self.timeout
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._read()
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method: str):
        self.deadline = time.monotonic() + self.timeout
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
        self.command("Page.navigate", session=True, url=path.resolve().as_uri())
        self.wait_for("Page.loadEventFired")
        images = json.loads(self.command("Runtime.evaluate", session=True, expression=IMAGES_PROBE,
                                      returnByValue=True)["result"]["value"])
        shot = base64.b64decode(self.command("Page.captureScreenshot", session=True, format="png")["data"])
        return {"images": images, "errors": self.console_errors(), "screenshot": shot}

    def close(self):
        try:
            self.command("Browser.close")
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

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (JSON-serialisable)."""
        answer = self.command("Runtime.evaluate", session=True, expression=expression, returnByValue=True)
        return answer["result"].get("value")

    def navigate(self, url: str) -> None:
        """Go to ``url`` and wait for its load event."""
        self.command("Page.navigate", session=True, url=url)
        self.wait_for("Page.loadEventFired")
