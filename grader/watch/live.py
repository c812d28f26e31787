"""The watched report, served on 127.0.0.1: an open page reloads itself after each re-grade.

The report on disk stays what ``grader check --report`` writes (plain HTML, no JavaScript).
Only when this server hands out ``index.html`` does it add a few lines of script that ask
``/__generation`` every 400 ms and reload the page when the number changed: a file:// page
cannot ask anything (browsers refuse fetch() there), so watching needs the server. Every
answer says ``Cache-Control: no-store``, so a reload shows the new PNGs, not cached ones.
The server binds the loopback address only, on a port the system picks, and serves the
report folder and nothing else (http.server refuses paths outside it).
"""

from __future__ import annotations

import functools
import http.server
import threading
from pathlib import Path

GENERATION_PATH = "/__generation"
POLL_MS = 400

RELOAD_SCRIPT = """<script>
(function () {  // added by grader watch: reload when the report was rewritten
  var seen = "%s";
  function poll() {
    fetch("%s", {cache: "no-store"}).then(function (r) { return r.text(); }).then(function (t) {
      if (t.trim() !== seen) { location.reload(); } else { setTimeout(poll, %d); }
    }).catch(function () { setTimeout(poll, 2000); });  // the watch stopped: keep the page, try later
  }
  setTimeout(poll, %d);
})();
</script>"""


class _Handler(http.server.SimpleHTTPRequestHandler):
    server_version = "grader-watch"
    live: "LiveReport"

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format, *args):  # the student's terminal shows the table, not a request log
        pass

    def do_GET(self):
        path = self.path.split("?", 1)[0]
        if path == GENERATION_PATH:
            return self._send(str(self.live.generation).encode(), "text/plain; charset=utf-8")
        if path in ("/", "/index.html"):
            try:
                page = (Path(self.directory) / "index.html").read_text(encoding="utf-8")
            except OSError:
                return self._send(b"<p>the report is being written; this page reloads itself</p>"
                                  + self.live.script().encode(), "text/html; charset=utf-8")
            script = self.live.script()
            page = page.replace("</body>", script + "</body>", 1) if "</body>" in page else page + script
            return self._send(page.encode("utf-8"), "text/html; charset=utf-8")
        return super().do_GET()

    def _send(self, body: bytes, kind: str):
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)


class LiveReport:
    """Serve ``directory`` on 127.0.0.1:<free port> from a daemon thread; ``bump()`` after each rewrite."""

    def __init__(self, directory: Path):
        self.directory = Path(directory)
        self.generation = 0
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

    def script(self) -> str:
        return RELOAD_SCRIPT % (self.generation, GENERATION_PATH, POLL_MS, POLL_MS)

    def bump(self) -> None:
        self.generation += 1

    def close(self) -> None:
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(5)
