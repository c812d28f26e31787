"""The peak resident memory of a command and every process it starts, summed (Linux /proc).

    python scripts/peak_memory.py -- bash run_autograder

Samples every 20 ms the memory of the command's whole process tree (the grader's parent and its
spawned workers) and prints the largest sums: PSS (shared pages counted once: close to what a
container's memory limit charges) and RSS (shared pages counted in every process: an upper bound). The figures in docs/batch-grading.md and grader/export/platforms.py come from it.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time


def tree(root: int) -> list[int]:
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


def main(argv: list[str]) -> int:
    command = argv[argv.index("--") + 1:] if "--" in argv else argv
    proc = subprocess.Popen(command)
    peak = {"Rss": 0, "Pss": 0}
    while proc.poll() is None:
        pids = tree(proc.pid)
        for field in peak:
            peak[field] = max(peak[field], sum(memory_kb(p, field) for p in pids))
        time.sleep(0.02)
    print(f"peak of the process tree: PSS {peak['Pss'] / 1024:.0f} MB, RSS {peak['Rss'] / 1024:.0f} MB "
          f"(exit status {proc.returncode})", file=sys.stderr)
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
