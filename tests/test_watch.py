"""grader watch: a real process watching a real folder; each save is a real re-grade.

Every wait is for a condition (the JSON file holding the next run number, a process gone),
with a deadline far above what a loaded machine needs; no test measures speed (that is
grader bench's). The run number in the document's ``watch`` field says which save a
result belongs to, so a slow machine only makes the test wait longer.
"""

from __future__ import annotations

import http.client
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from conftest import ROOT, solution

from test_hostile import macro_bomb

DEADLINE_S = 120.0
VERT, FRAG = solution("blinn_phong")
NAN_FRAG = FRAG.replace("pow(max(dot(n, h), 0.0), shininess)", "pow(dot(n, h), shininess)")
BROKEN_FRAG = FRAG.replace("void main()", "float broken() { return y; }\nvoid main()")


def session_processes(sid: int) -> list[int]:
    """Pids of the live (not zombie) processes of session ``sid``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        state, session = fields[0], int(fields[3])  # after "pid (comm)": state ppid pgrp session
        if session == sid and state != "Z":
            found.append(int(entry.name))
    return found


class Watch:
    """``grader watch`` in its own session (as a terminal would run it), read through its --json FILE."""

    def __init__(self, folder: Path, json_file: Path, *extra):
        self.json_file = json_file
        self.out_file, self.err_file = json_file.with_suffix(".out"), json_file.with_suffix(".err")
        env = dict(os.environ, GRADER_NO_CACHE="1")
        with open(self.out_file, "w") as out, open(self.err_file, "w") as err:  # files: a pipe could fill up
            self.proc = subprocess.Popen([sys.executable, "-m", "grader", "watch", str(folder), "--assignment",
                                          "blinn_phong", "--json", str(json_file), *map(str, extra)],
                                         cwd=ROOT, stdout=out, stderr=err, text=True, env=env,
                                         start_new_session=True)

    @property
    def stdout(self) -> str:
        return self.out_file.read_text()

    @property
    def stderr(self) -> str:
        return self.err_file.read_text()

    def document(self, run: int) -> dict:
        """The document of run ``run`` (1: the first grade), once FILE holds it."""
        deadline = time.monotonic() + DEADLINE_S
        while time.monotonic() < deadline:
            try:
                doc = json.loads(self.json_file.read_text())
                if doc.get("watch", {}).get("run", 0) >= run:
                    assert doc["watch"]["run"] == run, doc["watch"]  # one re-grade per save
                    return doc
            except (OSError, ValueError):
                pass
            assert self.proc.poll() is None, self.finish()
            time.sleep(0.02)
        raise AssertionError(f"no run {run} within {DEADLINE_S} s: {self.finish()}")

    def interrupt(self) -> int:
        os.killpg(self.proc.pid, signal.SIGINT)  # what Ctrl-C sends: the whole foreground group
        return self.proc.wait(60)

    def __enter__(self) -> "Watch":
        return self

    def __exit__(self, *exc) -> None:
        """Ctrl-C where it still runs (it must stop cleanly, exit 0); the output stays readable."""
        if self.proc.poll() is None:
            assert self.interrupt() == 0
        self.finish()

    def finish(self) -> str:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(60)
        return f"exit {self.proc.returncode}\nstdout:\n{self.stdout[-3000:]}\nstderr:\n{self.stderr[-3000:]}"


@pytest.fixture
def folder(tmp_path):
    d = tmp_path / "mine"
    d.mkdir()
    (d / "shader.vert").write_text(VERT)
    (d / "shader.frag").write_text(FRAG)
    return d


def wait_for(condition):
    deadline = time.monotonic() + DEADLINE_S
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.02)


def save(path: Path, text: str) -> None:
    """As most editors save: a temporary file renamed over the shader, one event however loaded the
    machine is (a write in place can reach the watcher as two changes, truncation then content)."""
    tmp = path.with_name(f".{path.name}.saving")
    tmp.write_text(text)
    os.replace(tmp, path)


def test_each_save_is_graded_and_ctrl_c_leaves_no_process(folder, tmp_path):
    report = tmp_path / "report"
    w = Watch(folder, tmp_path / "result.json", "--report", report)
    try:
        doc = w.document(1)
        assert doc["assignments"][0]["status"] == "passed"
        # the worker and Python's resource tracker run beside the watch, in its session
        assert len(session_processes(w.proc.pid)) >= 2

        save(folder / "shader.frag", BROKEN_FRAG)  # a compile error, on the student's own line
        doc = w.document(2)
        (a,) = doc["assignments"]
        assert a["status"] == "compile_error" and doc["watch"]["changed"] == ["shader.frag"]
        line = BROKEN_FRAG.splitlines().index("float broken() { return y; }") + 1
        assert any(d["file"] == "shader.frag" and d["line"] == line for d in a["diagnostics"]), a["diagnostics"]
        # the report follows FILE: the compile error on its line, and no image left from the passing run
        wait_for(lambda: "compile error" in (report / "index.html").read_text())
        assert "<img" not in (report / "index.html").read_text()
        wait_for(lambda: not list(report.glob("*.png")))  # removed once the new page is in place
        wait_for(lambda: "run 2 (shader.frag): compile error," in w.stdout)  # the status's own words

        save(folder / "shader.frag", NAN_FRAG)
        doc = w.document(3)
        (a,) = doc["assignments"]
        assert a["status"] == "failed" and any(s["nonfinite_pixels"] for s in a["scenes"])
        wait_for(lambda: list(report.glob("blinn_phong.*.gate.png")))  # the report follows FILE
        assert "<script" not in (report / "index.html").read_text()  # the report on disk stays plain HTML
        wait_for(lambda: "run 3 (shader.frag): failed," in w.stdout)

        save(folder / "shader.frag", FRAG)
        assert w.document(4)["assignments"][0]["status"] == "passed"
        wait_for(lambda: "run 4 (shader.frag): all passed" in w.stdout)  # the table follows FILE
    except BaseException:
        print(w.finish())
        raise
    sid = w.proc.pid
    assert w.interrupt() == 0
    err = w.stderr
    assert "Traceback" not in err and "stopped" in err, err
    deadline = time.monotonic() + 30  # the resource tracker leaves once its pipe closes
    while session_processes(sid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert session_processes(sid) == []


def test_live_report_reloads_after_a_save(folder, tmp_path):
    report = tmp_path / "report"
    with Watch(folder, tmp_path / "result.json", "--report", report) as w:
        w.document(1)
        wait_for(lambda: "run 1 (start)" in w.stdout)  # the address is printed with the first table
        text = w.stdout
        assert "http://127.0.0.1:" in text, w.finish()
        url = text[text.index("http://127.0.0.1:"):].split()[0]

        def get(path):
            with urllib.request.urlopen(url + path, timeout=30) as r:
                return r.read().decode(errors="replace"), r.headers

        page, headers = get("")
        generation, _ = get("__generation")
        assert f"var seen = {generation};" in page and "/__page?since=" in page and 'data-run="1"' in page
        assert headers["Cache-Control"] == "no-store" and headers["X-Grader-Generation"] == generation
        # a panel is named by its pixels: the browser may keep it; the page itself never
        panel = next(p.name for p in report.glob("blinn_phong.*.gate.png"))
        # on one kept-open connection, as a browser asks: a panel is immutable, the page after it is not
        connection = http.client.HTTPConnection(url.split("//")[1].rstrip("/"), timeout=30)
        for path, expected in ((panel, "max-age=31536000, immutable"), ("", "no-store"), ("__page", "no-store")):
            connection.request("GET", "/" + path)
            answer = connection.getresponse()
            answer.read()
            assert answer.getheader("Cache-Control") == expected, path
        connection.close()
        state, _ = get(f"__state?since={int(generation) - 1}")  # not the generation asked about: at once
        assert json.loads(state)["generation"] == int(generation) and json.loads(state)["run"] == 1
        save(folder / "shader.frag", NAN_FRAG)
        w.document(2)
        # held until the report of run 2 is published (the page is rewritten after FILE)
        state = json.loads(get(f"__state?since={generation}")[0])
        while state["run"] < 2:
            state = json.loads(get(f"__state?since={state['generation']}")[0])
        assert state["generation"] > int(generation)
        page, headers = get(f"__page?since={generation}")  # held until a newer page, then that page
        assert "<script" not in page and 'data-run="2"' in page and "failed" in page  # the page as written
        assert int(headers["X-Grader-Generation"]) == state["generation"]
        assert "watch run 2 (shader.frag)" in page
        with pytest.raises(urllib.error.HTTPError):
            get("../result.json")  # only the report folder is served


def test_a_hung_worker_is_replaced(folder, tmp_path):
    with Watch(folder, tmp_path / "result.json", "--timeout", "3") as w:
        w.document(1)
        save(folder / "shader.frag", macro_bomb())  # hangs Mesa's preprocessor: the worker is killed
        (a,) = w.document(2)["assignments"]
        assert a["status"] == "timed_out" and "timed out" in a["errors"][0]
        wait_for(lambda: "worker was stopped (blinn_phong timed out); a fresh one is ready" in w.stdout)
        save(folder / "shader.frag", FRAG)
        (a,) = w.document(3)["assignments"]
        assert a["status"] == "passed"


def test_unusable_path_exits_2(tmp_path):
    p = subprocess.run([sys.executable, "-m", "grader", "watch", str(tmp_path / "nowhere")], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "no such folder" in p.stderr and "Traceback" not in p.stderr


SHOWN_PROBE = """JSON.stringify({shown: window.__graderShown || null, run: document.body.dataset.run || null,
    badges: Array.from(document.querySelectorAll('section.assignment h2 .badge')).map(b => b.textContent),
    images: Array.from(document.images).map(i => ({src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0}))})"""


CHROMIUM = next((n for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)


@pytest.mark.skipif(CHROMIUM is None or os.name != "posix",
                    reason="no Chromium on PATH (Debian: apt-get install chromium), or not POSIX (its driver's pipes)")
def test_the_served_page_shows_each_save_in_chromium(folder, tmp_path):
    """A real watch, its page open in headless Chromium: after each save the page shows that save's run
    (its outcome, and exactly the pictures its index.html names, all loaded), never one of another run,
    and the generation the writer published for it. The times are printed, not asserted (grader bench's job):
    from the save to the report published (the writer's own clock) and to the page showing it."""
    from grader.bench.browser import Chromium

    report = tmp_path / "report"
    with Watch(folder, tmp_path / "result.json", "--report", report) as w:
        w.document(1)
        wait_for(lambda: "run 1 (start)" in w.stdout)
        text = w.stdout
        url = text[text.index("http://127.0.0.1:"):].split()[0]
        browser = Chromium()
        try:
            browser.navigate(url)

            def seen():
                return json.loads(browser.evaluate(SHOWN_PROBE))

            def until_run(run):
                deadline = time.monotonic() + DEADLINE_S
                while (page := seen())["shown"] is None or page["shown"]["run"] < run:
                    assert time.monotonic() < deadline, f"the page never showed run {run}: {page}"
                    time.sleep(0.02)
                return page

            until_run(1)
            timings = []
            steps = [(NAN_FRAG, "failed"), (FRAG, "passed"), (BROKEN_FRAG, "compile error"), (FRAG, "passed")]
            for run, (source, badge) in enumerate(steps, start=2):
                t0 = time.time()
                save(folder / "shader.frag", source)
                w.document(run)
                page = until_run(run)
                assert page["shown"]["run"] == run and page["run"] == str(run), page  # that save's run, not a later one
                assert page["badges"] == [badge], page
                named = re.findall(r'<img src="([^"]+)"', (report / "index.html").read_text())
                assert sorted(i["src"] for i in page["images"]) == sorted(named), page  # that run's pictures only
                assert all(i["ok"] for i in page["images"]), page  # every one of them loaded
                state = json.loads(urllib.request.urlopen(url + "__state", timeout=30).read())
                assert state["run"] == run
                # what the writer published for that run, not an earlier or a half-written state of it (compared by
                # generation: the browser's clock and ours can disagree by seconds after a clock step)
                assert page["shown"]["generation"] == state["generation"], (page["shown"], state)
                timings.append((run, state["written_at"] - t0, page["shown"]["at"] / 1e3 - t0))
            assert browser.console_errors() == []
            # two saves in a row, the second before the first one's report: the page ends on the second
            save(folder / "shader.frag", NAN_FRAG)
            save(folder / "shader.frag", FRAG + "\n// again\n")

            def final():
                doc = json.loads(w.json_file.read_text())
                return doc["watch"]["run"] > run and doc["assignments"][0]["status"] == "passed"
            wait_for(final)
            page = until_run(json.loads(w.json_file.read_text())["watch"]["run"])
            assert page["badges"] == ["passed"] and all(i["ok"] for i in page["images"]), page
        finally:
            browser.close()
    for run, written, shown in timings:
        print(f"run {run}: report published {1e3 * written:.0f} ms after the save, shown {1e3 * shown:.0f} ms")
