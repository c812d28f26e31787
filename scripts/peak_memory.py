"""The peak resident memory of a command and every process it starts, summed (Linux /proc).

    python scripts/peak_memory.py -- bash run_autograder

Samples every 20 ms the memory of the command's whole process tree (the grader's parent and its
spawned workers) and prints the largest sums: PSS (shared pages counted once: close to what a
container's memory limit charges) and RSS (shared pages counted in every process: an upper bound).
The sampler is grader/export/memory.py's, the one 'grader export gradescope|prairielearn' runs on the
course it exports; the lecture course's figures in docs/batch-grading.md come from it.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # this checkout's package

from grader.export.memory import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
