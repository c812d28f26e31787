"""The peak memory of grading, measured: the sampler behind scripts/peak_memory.py, and the measurement
``grader export gradescope|prairielearn`` runs on the course it exports (the figures its README gives).

:func:`peak` runs a command and samples, every 20 ms, the memory of its whole process tree (the grader's
parent and its spawned workers) from Linux's /proc: PSS (shared pages counted once: close to what a
container's memory limit charges) and RSS (shared pages counted in every process: an upper bound).
:func:`measure_course` grades, as the platform's entrypoint does (``check --view instructor
--worker-per-assignment`` and the platform's file), the course's ``student_template/`` (every scene
fails: the comparison and the hint matching are the costly path) and its solutions (every scene
passes), with the document cache off. Where it cannot measure it says why: a figure is printed only
when it was measured.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SAMPLE_S = 0.02
MEASURE_TIMEOUT_S = 900  # one run over the whole course; the lecture's eleven assignments take 10-20 s


def tree(root: int) -> list[int]:
    """``root`` and every process below it."""
    children: dict[int, list[int]] = {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(ppid, []).append(int(name))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += children.get(pid, [])
    return out


def memory_kb(pid: int, field: str) -> int:
    """Rss (every page the process maps) or Pss (shared pages split between their users: summed over
    a tree, each page counts once, as a container's memory limit counts it), from smaps_rollup."""
    try:
        with open(f"/proc/{pid}/smaps_rollup") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def available() -> str | None:
    """Why this machine cannot measure (no /proc/self/smaps_rollup: not Linux, or a kernel before 4.14), or None."""
    if not Path("/proc/self/smaps_rollup").is_file():
        return "this machine has no /proc/PID/smaps_rollup (Linux 4.14 or later) to sample"
    return None


def peak(command: list[str], timeout: float | None = None, **popen) -> tuple[int, float, float]:
    """Run ``command`` (``popen``: Popen's keywords) and return (exit status, peak PSS MB, peak RSS MB) of its
    process tree; a run past ``timeout`` seconds is killed (exit status -9)."""
    proc = subprocess.Popen(command, **popen)
    peaks = {"Rss": 0, "Pss": 0}
    start = time.monotonic()
    while proc.poll() is None:
        pids = tree(proc.pid)
        for field in peaks:
            peaks[field] = max(peaks[field], sum(memory_kb(p, field) for p in pids))
        if timeout is not None and time.monotonic() - start > timeout:
            proc.kill()
            proc.wait()
            break
        time.sleep(SAMPLE_S)
    return proc.returncode, peaks["Pss"] / 1024, peaks["Rss"] / 1024


def _submission(course, assignments: list[str], kind: str, into: Path) -> list[str]:
    """Lay out the course's template ("failing") or solutions ("passing") of ``assignments`` as one submission
    under ``into`` (copied: the grader follows no link inside a submission); the assignments it holds."""
    import shutil

    source = course.template_dir if kind == "failing" else course.solutions_dir
    into.mkdir(parents=True)
    held = []
    for name in assignments:
        if (source / name).is_dir():
            shutil.copytree(source / name, into / name)
            held.append(name)
    return held


def measure_course(course, assignments: list[str], only: str | None, platform: str) -> dict:
    """The measured peaks of grading ``course``'s template and solutions as ``platform`` ("gradescope" or
    "prairielearn") grades a submission, or why not: {"measured": bool, "reason", "runs": {kind: {...}},
    "renderer", "python", "command"}. Each run grades every assignment exported (``only``: that one) in one
    process tree, a fresh worker per assignment, as the entrypoints do."""
    out: dict = {"measured": False, "python": sys.version.split()[0], "runs": {}}
    why = available()
    if why:
        out["reason"] = why
        return out
    package_root = str(Path(__file__).resolve().parent.parent.parent)
    # --course names the course below, which wins over any GRADER_HOME of the caller's
    env = {k: v for k, v in os.environ.items() if k != "GRADER_VIEW"}
    # the same package as this export, no cached documents (the cache would answer from disk)
    env.update(GRADER_NO_CACHE="1", PYTHONPATH=os.pathsep.join([package_root, env.get("PYTHONPATH", "")]).rstrip(
        os.pathsep))
    flag = "--gradescope" if platform == "gradescope" else "--prairielearn"
    reasons = []
    with tempfile.TemporaryDirectory(prefix="grader-memory-") as tmp:
        for kind in ("failing", "passing"):
            sub = Path(tmp) / kind
            held = _submission(course, assignments, kind, sub)
            if not held:
                where = "student_template/" if kind == "failing" else "reference/solutions/"
                reasons.append(f"{kind}: the course's {where} holds none of the exported assignments")
                continue
            command = [sys.executable, "-m", "grader", "--course", str(course.home), "check", str(sub), "--view",
                       "instructor", "--worker-per-assignment", flag, str(Path(tmp) / f"{kind}.results.json"),
                       "--json", str(Path(tmp) / f"{kind}.json")]
            if only:
                command += ["--assignment", only]
            out["command"] = ("python -m grader check SUBMISSION --view instructor --worker-per-assignment "
                              f"{flag} FILE" + (f" --assignment {only}" if only else ""))
            status, pss, rss = peak(command, timeout=MEASURE_TIMEOUT_S, cwd=tmp, env=env, stdout=subprocess.DEVNULL,
                                    stderr=subprocess.PIPE)
            if status not in (0, 1):  # 0 every assignment passed, 1 some did not; else nothing was graded
                reasons.append(f"{kind}: grading stopped with exit status {status} (is there an OpenGL context "
                               f"here? 'grader check' on the solutions must run)")
                continue
            try:
                document = json.loads((Path(tmp) / f"{kind}.json").read_text())
            except (OSError, ValueError):
                document = {}
            out["renderer"] = document.get("renderer") or out.get("renderer", "")
            out["runs"][kind] = {"pss_mb": round(pss), "rss_mb": round(rss), "assignments": held,
                                 "source": "student_template/" if kind == "failing" else "reference/solutions/"}
    out["measured"] = bool(out["runs"])
    if reasons:
        out["reason"] = "; ".join(reasons)
    return out


def worst_rss_mb(measured: dict) -> int | None:
    """The largest measured RSS peak (MB), or None when nothing was measured."""
    runs = measured.get("runs") or {}
    return max((r["rss_mb"] for r in runs.values()), default=None)


def main(argv: list[str]) -> int:
    """``python -m grader.export.memory -- COMMAND...``: the peak of COMMAND's process tree (scripts/peak_memory.py)."""
    command = argv[argv.index("--") + 1:] if "--" in argv else argv
    status, pss, rss = peak(command)
    print(f"peak of the process tree: PSS {pss:.0f} MB, RSS {rss:.0f} MB (exit status {status})", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
