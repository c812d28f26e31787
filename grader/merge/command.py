"""The merge verb's work: check the shards belong together, copy their results, write the gradebook.

The gradebook is built by the same function as ``grader grade``'s (grader/grade/gradebook.py
``gradebook``), over the students in the order one run lists them (sorted folder names), so three
shards merged give byte for byte the grades.csv of one run.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..atomic import write_bytes, write_text
from ..grade.gradebook import (GRADEBOOK, RESULT, SHARD_AGREE, SHARD_FILE, gradebook, read_result, shard_students,
                               status_counts)

EXIT_MERGED, EXIT_INCOMPLETE, EXIT_REFUSED = 0, 1, 2


class MergeError(Exception):
    pass


def read_shard(folder: Path) -> dict:
    try:
        manifest = json.loads((folder / SHARD_FILE).read_text())
    except FileNotFoundError:
        raise MergeError(f"{folder}: no {SHARD_FILE} (is it the --out of 'grader grade --shard I/N'?)") from None
    except (OSError, ValueError) as exc:
        raise MergeError(f"{folder}/{SHARD_FILE}: unreadable ({exc})") from None
    if isinstance(manifest, dict) and "max_points" not in manifest and "data_hash" in manifest:
        raise MergeError(f"{folder}/{SHARD_FILE}: written by an older grader (no max_points for the gradebook's "
                         f"Points Possible row): grade that shard again with this grader, then merge")
    if not isinstance(manifest, dict) or not all(k in manifest for k in ("shard", "students", *SHARD_AGREE)):
        raise MergeError(f"{folder}/{SHARD_FILE}: not a shard manifest")
    return manifest


def check_together(shards: list[tuple[Path, dict]]) -> None:
    first_dir, first = shards[0]
    for folder, m in shards[1:]:
        for key in SHARD_AGREE:
            if m[key] != first[key]:
                what = {"class": "a different class (other student folders)", "data_hash":
                        "different grader data (assignments, references, solutions, options or code)"}.get(key, key)
                raise MergeError(f"{folder} and {first_dir} were graded with {what}: grade every shard of the "
                                 f"same class with the same grader, then merge")
    n = first["of"]
    seen: dict[int, Path] = {}
    for folder, m in shards:
        if m["shard"] in seen:
            raise MergeError(f"shard {m['shard']}/{n} given twice: {seen[m['shard']]} and {folder}")
        seen[m["shard"]] = folder
    missing = [i for i in range(1, n + 1) if i not in seen]
    if missing:
        raise MergeError(f"shard{'s' if len(missing) > 1 else ''} {', '.join(f'{i}/{n}' for i in missing)} "
                         f"missing: give all {n} shards' folders")
    listed = sum(len(m["students"]) for _, m in shards)
    if listed != first["class_size"]:
        raise MergeError(f"the shards list {listed} students, the class has {first['class_size']}")


def run(args) -> int:
    try:
        return _run(args)
    except MergeError as exc:
        print(f"grader: {exc}", file=sys.stderr)
        return EXIT_REFUSED


def _run(args) -> int:
    out = Path(args.out)
    folders = [Path(d) for d in args.shards]
    if any(out.resolve() == f.resolve() for f in folders):
        raise MergeError(f"{out}: --out is one of the shards; give a new folder")
    shards = [(f, read_shard(f)) for f in folders]
    check_together(shards)
    columns, maxima = shards[0][1]["columns"], shards[0][1]["max_points"]
    students, results, absent = [], {}, []
    for folder, m in shards:
        for st in shard_students(folder, m):
            students.append(st)
            doc = read_result(folder, st)
            if doc is None:
                absent.append(st.id)
                continue
            results[st.safe] = doc
    students.sort(key=lambda st: st.raw)  # as list_students orders one run's class
    out.mkdir(parents=True, exist_ok=True)
    for st in students:
        if st.safe in results:
            write_bytes(out / st.safe / RESULT, (st.path / RESULT).read_bytes())
    write_text(out / GRADEBOOK, gradebook(students, results, columns, maxima))
    print(f"merged {len(shards)} shards: {len(students)} students ({status_counts(students, results, always=())})")
    for sid in absent:
        print(f"  no result yet: {sid} (rerun its shard, then merge again)")
    print(f"gradebook: {out / GRADEBOOK}")
    return EXIT_INCOMPLETE if absent else EXIT_MERGED
