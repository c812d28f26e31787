"""Copy the skeleton (grader/init/skeleton/) into a new course folder, all or nothing."""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

SKELETON = Path(__file__).resolve().parent / "skeleton"
EXIT_WRITTEN, EXIT_REFUSED = 0, 2


def run(args) -> int:
    target = Path(args.dir)
    if target.is_symlink() or (target.exists() and (not target.is_dir() or any(target.iterdir()))):
        print(f"grader: {target} exists and is not an empty folder; nothing was written", file=sys.stderr)
        return EXIT_REFUSED
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    except OSError as exc:
        print(f"grader: cannot write {target}: {exc.strerror or exc}; nothing was written", file=sys.stderr)
        return EXIT_REFUSED
    try:
        for path in sorted(SKELETON.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                dest = tmp / path.relative_to(SKELETON)
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, dest)
        for d in (tmp / "reference" / "images",):
            d.mkdir(parents=True, exist_ok=True)
        os.chmod(tmp, 0o755)
        if target.exists():
            target.rmdir()  # empty, checked above
        os.replace(tmp, target)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        print(f"grader: cannot write {target}: {exc.strerror or exc}; nothing was written", file=sys.stderr)
        return EXIT_REFUSED
    print(f"wrote the course skeleton {target}/ (assignment 'lambert'). Next (or give each verb --course {target}):\n"
          f"  export GRADER_HOME={target.resolve()}\n"
          f"  grader reference build && grader check {target}/reference/solutions")
    return EXIT_WRITTEN
