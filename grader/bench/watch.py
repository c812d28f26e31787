"""`grader watch` from the outside: a real process, real saves, the time until --json FILE is rewritten,
and with --report the time until the served page shows the save in headless Chromium.

The watched folder is a copy of one assignment's reference solution; each save writes
another version of shader.frag (the solution, or it with the pow() base unclamped: NaN
pixels, every scene failing, the known-mistake hint), so no save is answered from the
document cache and both the passing and the failing path are timed. A save (written aside
and renamed over shader.frag, as most editors do) is timed from just before the write to the
moment FILE holds that save's run number (polled every 2 ms: FILE is replaced atomically, so
a read sees the old or the new one; it is read only when its inode, mtime or size changed).

The page (:func:`save_to_page_latency`): the same saves under ``--report DIR``, the served page open in
headless Chromium (grader/bench/browser.py). A save is answered on the page when its headline says that
save's outcome (the two versions alternate: "1 of 1" and "0 of 1 assignment passed") and every image on it
has loaded; the page is asked every 10 ms once FILE holds the save (not while it grades: each question
costs Chromium and this process CPU the watch would lack), so that time is late by up to 10 ms and the
time a question takes. ``written`` is when DIR/index.html was replaced (its inode, polled every 2 ms), and where the page
stamps its own run (``window.__graderShown``: when it put that run on the screen), that time too, by the
browser's clock: after the machine's clock is stepped that clock can be seconds off ours (seen once: 5.0 s
stamped, 0.84 s asked), so the medians reported are the asked times.
"""

from __future__ import annotations

import json
import os
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path


POLL_S = 0.002
WAIT_S = 120.0  # for one result; a loaded machine is slow, never this slow


class WatchBenchError(Exception):
    pass


def _run_of(target: Path):
    try:
        return json.loads(target.read_text()).get("watch", {}).get("run")
    except (OSError, ValueError):
        return None


def _stamp(target: Path):
    try:
        st = target.stat()
    except OSError:
        return None
    return st.st_ino, st.st_mtime_ns, st.st_size


def _wait_for_run(target: Path, run: int, proc) -> float:
    """When FILE first holds run ``run``. FILE is parsed only when it was replaced (a new inode,
    mtime or size): parsing it every 2 ms took CPU from the two cores the watch itself runs on."""
    deadline = time.perf_counter() + WAIT_S
    seen = None
    while time.perf_counter() < deadline:
        stamp = _stamp(target)
        if stamp is not None and stamp != seen:
            seen = stamp
            if (_run_of(target) or 0) >= run:
                return time.perf_counter()
        if proc.poll() is not None:
            raise WatchBenchError(f"grader watch exited with status {proc.returncode}: "
                                  f"{proc.stderr.read()[-400:] if proc.stderr else ''}")
        time.sleep(POLL_S)
    raise WatchBenchError(f"grader watch did not write run {run} within {WAIT_S:.0f} s")


def _watched_folder(work: Path, course, assignment: str):
    """The folder the bench's watch grades, holding ``assignment``'s solution: (folder, the fragment shader's
    file name, the solution's fragment shader, a failing version of it: pow() of an unclamped n·h)."""
    folder = work / "watched"
    folder.mkdir(parents=True, exist_ok=True)
    vert_name, frag_name = course.shader_files(assignment)
    vert = (course.solutions_dir / assignment / vert_name).read_text()
    frag = (course.solutions_dir / assignment / frag_name).read_text()
    (folder / vert_name).write_text(vert)
    (folder / frag_name).write_text(frag)
    return folder, frag_name, frag, frag.replace("max(dot(n, h), 0.0)", "dot(n, h)")


def _stop(proc) -> None:
    """Stop a bench's grader watch as Ctrl-C does, killed after 30 s."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def save_to_file_latency(work: Path, course, assignment: str = "blinn_phong", saves: int = 9, log=None) -> dict:
    """Median and max seconds from a save to the rewritten FILE, over ``saves`` saves (after the first grade),
    of `grader watch` on a solution of ``course`` (a grader.course.Course)."""
    folder, frag_name, frag, wrong = _watched_folder(work, course, assignment)
    target = work / "watch.json"
    env = dict(os.environ, GRADER_NO_CACHE="1")
    proc = subprocess.Popen([sys.executable, "-m", "grader", "--course", str(course.home), "watch", str(folder),
                             "--assignment", assignment,
                             "--json", str(target)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, env=env, start_new_session=True)
    latencies: list[float] = []
    passing: list[float] = []
    failing: list[float] = []
    try:
        _wait_for_run(target, 1, proc)
        time.sleep(0.5)  # the watcher is installed after the first grade
        for k in range(saves + 1):
            # a unique trailing comment: the bytes differ every time, whatever version this is
            text = (wrong if k % 2 else frag) + f"\n// save {k}\n"
            t0 = time.perf_counter()
            tmp = folder / f".{frag_name}.saving"  # as editors save: written aside, renamed over (one event)
            tmp.write_text(text)
            os.replace(tmp, folder / frag_name)
            t1 = _wait_for_run(target, k + 2, proc)
            if k == 0:
                continue  # the first save after start-up: llvmpipe and Python still warming
            latencies.append(t1 - t0)
            (failing if k % 2 else passing).append(t1 - t0)
            if log:
                log(f"watch: save {k}: {1e3 * (t1 - t0):.0f} ms ({'failing' if k % 2 else 'passing'} version)")
            time.sleep(0.3)
    finally:
        _stop(proc)
    return {"assignment": assignment, "saves": len(latencies), "median_s": statistics.median(latencies),
            "max_s": max(latencies), "passing_median_s": statistics.median(passing),
            "failing_median_s": statistics.median(failing)}


PAGE_PROBE = """JSON.stringify({headline: (document.querySelector('.headline') || {}).textContent || '',
  loaded: Array.from(document.images).every(i => i.complete && i.naturalWidth > 0),
  shown: window.__graderShown || null})"""
PAGE_POLL_S = 0.010
PAGE_TARGET_S = 0.3  # grader/bench/report.py's WATCH_PAGE_TARGET_S


def _url_of(out: Path, proc, deadline: float) -> str:
    while time.perf_counter() < deadline:
        text = out.read_text() if out.exists() else ""
        if "http://127.0.0.1:" in text:
            return text[text.index("http://127.0.0.1:"):].split()[0]
        if proc.poll() is not None:
            raise WatchBenchError(f"grader watch exited with status {proc.returncode}")
        time.sleep(0.05)
    raise WatchBenchError("grader watch printed no report address")


def save_to_page_latency(work: Path, course, assignment: str = "blinn_phong", saves: int = 9, log=None) -> dict:
    """Seconds from a save to (a) the rewritten --json FILE, (b) the rewritten DIR/index.html and (c) the
    served page in headless Chromium showing that save's outcome with all its images, over ``saves`` saves
    alternating a passing and a failing version; medians and maxima. Raises WatchBenchError, and
    RuntimeError where Chromium cannot be started (the caller says so and goes on)."""
    from .browser import CHROMIUM, Chromium

    if CHROMIUM is None:
        raise RuntimeError("no Chromium on PATH")
    folder, frag_name, frag, wrong = _watched_folder(work, course, assignment)
    target, report, out = work / "watch.json", work / "report", work / "watch.out"
    env = dict(os.environ, GRADER_NO_CACHE="1")
    with open(out, "w") as stdout:
        proc = subprocess.Popen([sys.executable, "-m", "grader", "--course", str(course.home), "watch",
                                 str(folder), "--assignment", assignment, "--json", str(target),
                                 "--report", str(report)], stdout=stdout, stderr=subprocess.PIPE,
                                text=True, env=env, start_new_session=True)
    browser = None
    rows: list[dict] = []
    try:
        _wait_for_run(target, 1, proc)
        url = _url_of(out, proc, time.perf_counter() + WAIT_S)
        browser = Chromium()
        browser.navigate(url)
        time.sleep(0.5)
        for k in range(saves + 1):
            failing = bool(k % 2)
            text = (wrong if failing else frag) + f"\n// save {k}\n"
            expected = "0 of 1 assignment passed" if failing else "1 of 1 assignment passed"
            index = report / "index.html"
            before = _stamp(index)
            tmp = folder / f".{frag_name}.saving"
            tmp.write_text(text)
            t0, w0 = time.perf_counter(), time.time()
            os.replace(tmp, folder / frag_name)
            t_json: float | None = None
            t_written: float | None = None
            t_page: float | None = None
            seen_json = None
            shown = None
            deadline = t0 + WAIT_S
            next_probe = t0
            while t_page is None:
                now = time.perf_counter()
                if now > deadline:
                    raise WatchBenchError(f"the page did not show save {k} within {WAIT_S:.0f} s")
                if proc.poll() is not None:
                    raise WatchBenchError(f"grader watch exited with status {proc.returncode}")
                if t_json is None:
                    stamp = _stamp(target)
                    if stamp is not None and stamp != seen_json:
                        seen_json = stamp
                        if (_run_of(target) or 0) >= k + 2:
                            t_json = now
                if t_written is None and t_json is not None and _stamp(index) != before:
                    t_written = now
                if t_json is not None and now >= next_probe:  # not while it grades: the probe costs Chromium CPU
                    seen = json.loads(browser.evaluate(PAGE_PROBE))
                    if seen["headline"].startswith(expected) and seen["loaded"]:
                        t_page = time.perf_counter()
                        shown = seen.get("shown")
                    next_probe = time.perf_counter() + PAGE_POLL_S
                time.sleep(POLL_S)
            assert t_json is not None  # the page is taken as answered only once FILE was
            if t_written is None:
                t_written = t_page
            row = {"save": k, "failing": failing, "json_s": t_json - t0, "written_s": t_written - t0,
                   "page_s": t_page - t0}
            if shown and shown.get("run") == k + 2:  # the page's own time: when it swapped that run in
                row["page_own_s"] = shown["at"] / 1e3 - w0
                if shown.get("received"):  # when the page's new HTML had arrived, before its pictures
                    row["page_received_s"] = shown["received"] / 1e3 - w0
            if k == 0:
                continue  # the first save after start-up: llvmpipe and Python still warming
            rows.append(row)
            if log:
                log(f"watch --report: save {k}: json {1e3 * row['json_s']:.0f} ms, index.html "
                    f"{1e3 * row['written_s']:.0f} ms, page {1e3 * row['page_s']:.0f} ms"
                    + (f" (page's own {1e3 * row['page_own_s']:.0f} ms)" if "page_own_s" in row else "")
                    + f" ({'failing' if failing else 'passing'} version)")
            time.sleep(0.3)
    finally:
        if browser is not None:
            browser.close()
        _stop(proc)

    def stats(key, which=None):
        values = [r[key] for r in rows if key in r and (which is None or r["failing"] == which)]
        return (statistics.median(values), max(values)) if values else (None, None)

    result: dict = {"assignment": assignment, "saves": len(rows), "rows": rows}
    for key in ("json_s", "written_s", "page_s", "page_own_s", "page_received_s"):
        result[f"{key[:-2]}_median_s"], result[f"{key[:-2]}_max_s"] = stats(key)
    result["page_passing_median_s"], _ = stats("page_s", False)
    result["page_failing_median_s"], _ = stats("page_s", True)
    result["late_at_target"] = sum(r["page_s"] > PAGE_TARGET_S for r in rows)
    return result
