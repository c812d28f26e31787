"""The watched report, served on 127.0.0.1: an open page shows each re-grade in place, as soon as it is written.

The report on disk stays what ``grader check --report`` writes (plain HTML, no JavaScript).
Only when this server hands out the page does it add a few lines of script. The script asks
``/__page?since=G``, which the server holds until the report's generation is no longer G (a
long poll: the page hears of a rewrite the moment it is published, and an idle page costs one
request every ``HOLD_S`` seconds) and answers with the new index.html, its generation in a
header; the script loads every image the new page names, and only then puts the new page in
place of the old one in one step. A page is never a mix of two runs: each run's panels
have their own file names (grader/report/write.py, PanelStore), the HTML and its generation
are kept together in memory (``publish``), and an image missing because a later run already
replaced it sends the script back to ask again. A file:// page cannot ask anything (browsers
refuse fetch() there), so watching needs the server.

Answers say ``Cache-Control: no-store``, but for the panels, whose names change with their
pixels: those are kept by the browser, so a re-grade loads only the pictures that changed.
The server binds the loopback address only, on a port the system picks, and serves the
report folder and nothing else (http.server refuses paths outside it).
"""

from __future__ import annotations

import functools
import http.server
import json
import re
import threading
import time
from pathlib import Path

GENERATION_PATH = "/__generation"  # the generation as a number (scripts and tests that only ask)
STATE_PATH = "/__state"  # ?since=G: {"generation", "run", "written_at"}, once the generation is not G
PAGE_PATH = "/__page"  # ?since=G: index.html as published once the generation is not G, its generation in
#                        X-Grader-Generation (without since: at once)
HOLD_S = 20.0  # the longest a request with since= is held
IMMUTABLE = re.compile(r"^/[A-Za-z0-9_-]+\.[A-Za-z0-9_-]+\.[0-9a-f]{16}\.[a-z]+\.png$")  # a panel named by its pixels

RELOAD_SCRIPT = """<script>
(function () {  // added by grader watch: each re-grade shown in place once its page and pictures are loaded
  var seen = %d;
  function stamp(received) {  // which run is on the screen since when, and when its page came (the bench reads it)
    window.__graderShown = {generation: seen, run: Number(document.body.dataset.run || 0), at: Date.now(),
                            received: received || null};
  }
  function show(html, generation) {
    var received = Date.now();
    var doc = new DOMParser().parseFromString(html, "text/html");
    var loads = Array.from(doc.images).map(function (i) {
      var image = new Image();
      image.src = new URL(i.getAttribute("src"), location.href).href;
      return image.decode();  // rejected when the file is gone: a later run replaced it
    });
    return Promise.all(loads).then(function () {
      document.title = doc.title;
      document.body.replaceWith(document.adoptNode(doc.body));
      seen = generation;
      stamp(received);
    });
  }
  function poll() {  // held by the server until the page is not the one seen
    fetch("%s?since=" + seen, {cache: "no-store"}).then(function (r) {
      var generation = Number(r.headers.get("X-Grader-Generation"));
      return r.text().then(function (html) { return generation === seen ? null : show(html, generation); });
    }).then(poll, function () { setTimeout(poll, 200); });  // the watch stopped, or an image of a run
  }                                                         // already replaced: ask again
  stamp();
  poll();
})();
</script>"""

PLACEHOLDER = "<!DOCTYPE html><html><body><p>the report is being written; this page shows it when it is</p></body></html>"


def _since(query: str) -> int | None:
    since = dict(p.partition("=")[::2] for p in query.split("&")).get("since", "")
    return int(since) if since.lstrip("-").isdigit() else None


class _Handler(http.server.SimpleHTTPRequestHandler):
    server_version = "grader-watch"
    protocol_version = "HTTP/1.1"  # connections kept open: a re-grade's pictures need no new ones
    # the headers and the body are two writes: with Nagle's algorithm the body waited for the browser's
    # delayed ACK of the headers, 40 ms on Linux, on every answer of a kept-open connection
    disable_nagle_algorithm = True
    live: "LiveReport"
    _cache = "no-store"

    def end_headers(self):
        self.send_header("Cache-Control", self._cache)
        super().end_headers()

    def log_message(self, format, *args):  # the student's terminal shows the table, not a request log
        pass

    def do_GET(self):
        self._cache = "no-store"  # one handler answers every request of a kept-open connection: reset each time
        path, _, query = self.path.partition("?")
        if path == GENERATION_PATH:
            return self._send(str(self.live.generation).encode(), "text/plain; charset=utf-8")
        if path == STATE_PATH:
            state = self.live.wait(_since(query))
            return self._send(json.dumps(state).encode(), "application/json")
        if path == PAGE_PATH:
            self.live.wait(_since(query))
            page, generation = self.live.current()
            return self._send(page, "text/html; charset=utf-8", generation)
        if path in ("/", "/index.html"):
            page, generation = self.live.current()
            text = page.decode("utf-8")
            script = RELOAD_SCRIPT % (generation, PAGE_PATH)
            text = text.replace("</body>", script + "</body>", 1) if "</body>" in text else text + script
            return self._send(text.encode("utf-8"), "text/html; charset=utf-8", generation)
        if path == "/favicon.ico":  # none: said without an error in the page's console
            self.send_response(204)
            self.send_header("Content-Length", "0")
            return self.end_headers()
        if IMMUTABLE.match(path):
            self._cache = "max-age=31536000, immutable"
        return super().do_GET()

    def _send(self, body: bytes, kind: str, generation: int | None = None):
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        if generation is not None:
            self.send_header("X-Grader-Generation", str(generation))
        self.end_headers()
        self.wfile.write(body)


class LiveReport:
    """Serve ``directory`` on 127.0.0.1:<free port> from a daemon thread; ``publish()`` after each rewrite."""

    def __init__(self, directory: Path):
        self.directory = Path(directory)
        self.generation = 0
        self.run = 0
        self.written_at = 0.0  # time.time() of the last publish
        self._page = b""
        self._changed = threading.Condition()
        self._closing = False
        handler = type("Handler", (_Handler,), {"live": self})
        self._server = http.server.ThreadingHTTPServer(
            ("127.0.0.1", 0), functools.partial(handler, directory=str(self.directory)))
        self._server.daemon_threads = True
        self._thread = threading.Thread(target=self._server.serve_forever, name="grader-watch-report",
                                        kwargs={"poll_interval": 0.2}, daemon=True)
        self._thread.start()

    @property
    def url(self) -> str:
        host, port = self._server.server_address[:2]  # the address bound above: a str, not bytes
        return f"http://{host!s}:{port}/"

    def current(self) -> tuple[bytes, int]:
        """The page last published and its generation, read together."""
        with self._changed:
            return (self._page or PLACEHOLDER.encode()), self.generation

    def state(self) -> dict:
        return {"generation": self.generation, "run": self.run, "written_at": self.written_at}

    def wait(self, since: int | None, hold: float = HOLD_S) -> dict:
        """The state once the generation is not ``since`` (at once where it is not), or after ``hold`` s."""
        with self._changed:
            if since is not None:
                self._changed.wait_for(lambda: self.generation != since or self._closing, hold)
            return self.state()

    def publish(self, index: Path, run: int = 0) -> None:
        """``index`` was just written: it is the page from now on, a new generation, told to every waiting page."""
        page = Path(index).read_bytes()
        with self._changed:
            self._page, self.run, self.written_at = page, run, time.time()
            self.generation += 1
            self._changed.notify_all()

    def close(self) -> None:
        with self._changed:
            self._closing = True
            self._changed.notify_all()
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(5)
