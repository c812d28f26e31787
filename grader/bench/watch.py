"""`grader watch` from the outside: a real process, real saves, the time until --json FILE is rewritten.

The watched folder is a copy of one assignment's reference solution; each save writes
another version of shader.frag (the solution, or it with the pow() base unclamped: NaN
pixels, every scene failing, the known-mistake hint), so no save is answered from the
document cache and both the passing and the failing path are timed. A save (written aside
and renamed over shader.frag, as most editors do) is timed from just before the write to the
moment FILE holds that save's run number (polled every 2 ms: FILE is replaced atomically, so
a read sees the old or the new one; it is read only when its inode, mtime or size changed).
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


def save_to_file_latency(work: Path, course, assignment: str = "blinn_phong", saves: int = 9, log=None) -> dict:
    """Median and max seconds from a save to the rewritten FILE, over ``saves`` saves (after the first grade),
    of `grader watch` on a solution of ``course`` (a grader.course.Course)."""
    folder = work / "watched"
    folder.mkdir(parents=True, exist_ok=True)
    vert_name, frag_name = course.shader_files(assignment)
    vert = (course.solutions_dir / assignment / vert_name).read_text()
    frag = (course.solutions_dir / assignment / frag_name).read_text()
    wrong = frag.replace("max(dot(n, h), 0.0)", "dot(n, h)")
    (folder / vert_name).write_text(vert)
    (folder / frag_name).write_text(frag)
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
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
    return {"assignment": assignment, "saves": len(latencies), "median_s": statistics.median(latencies),
            "max_s": max(latencies), "passing_median_s": statistics.median(passing),
            "failing_median_s": statistics.median(failing)}
