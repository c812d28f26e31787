"""`grader grade --shard I/N` and `grader merge`: three shards run as separate processes merge into the
gradebook one run writes, byte for byte; merge refuses shards that do not belong together."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ASSIGNMENTS, COURSE, ROOT, run_cli, solution

FULL = f"{COURSE.load('blinn_phong').max_score:g}"  # blinn_phong's points with every scene passed


def _put(folder: Path, vert: str, frag: str) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "shader.vert").write_text(vert)
    (folder / "shader.frag").write_text(frag)


@pytest.fixture(scope="module")
def klass(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("shards") / "class"
    vert, frag = solution("blinn_phong")
    _put(root / "alice" / "blinn_phong", vert, frag)
    _put(root / "bob" / "blinn_phong", vert, frag.replace("normalize(enorm)", "enorm"))
    _put(root / "carol" / "blinn_phong", vert, frag.replace("vec3 h = normalize(l + v);", "vec3 h = normalize(l + v)"))
    _put(root / "dave" / "phong", *solution("phong"))
    _put(root / "a b" / "blinn_phong", vert, frag)
    _put(root / "=frank" / "blinn_phong", vert, frag)
    _put(root / "gina" / "my-shaders" / "blinn_phong", vert, frag)  # one wrapping folder: looked through
    (root / "hugo").write_text("a file where a folder belongs")
    return root


@pytest.fixture(scope="module")
def single(klass, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("one") / "out"
    result = run_cli("grade", klass, "--out", out)
    assert result.returncode == 0, result.stderr + result.stdout
    return out


@pytest.fixture(scope="module")
def shards(klass, tmp_path_factory) -> list[Path]:
    base = tmp_path_factory.mktemp("three")
    outs = [base / f"shard-{i}" for i in (1, 2, 3)]
    procs = [subprocess.Popen([sys.executable, "-m", "grader", "grade", str(klass), "--out", str(out),
                               "--shard", f"{i}/3"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for i, out in zip((1, 2, 3), outs)]
    for p in procs:
        stdout, stderr = p.communicate(timeout=600)
        assert p.returncode == 0, stderr + stdout
    return outs


def test_three_shards_merge_to_the_single_run_gradebook(single, shards, tmp_path):
    merged = tmp_path / "merged"
    result = run_cli("merge", *shards, "--out", merged)
    assert result.returncode == 0, result.stderr
    assert (merged / "grades.csv").read_bytes() == (single / "grades.csv").read_bytes()
    with open(merged / "grades.csv", newline="") as f:
        book = list(csv.DictReader(f))
    maxima = book[0]  # the row right after the header: each assignment's maximum, as in one run
    assert maxima["student"] == "Points Possible" and maxima["blinn_phong"] == FULL
    assert maxima["total"] == f"{sum(COURSE.load(n).max_score for n in ASSIGNMENTS):g}"
    rows = {r["student"]: r for r in book[1:]}
    assert len(rows) == 8 and rows["alice"]["blinn_phong"] == FULL and rows["alice"]["phong"] == "0"
    assert rows["alice"]["not_submitted"] == " ".join(n for n in ASSIGNMENTS if n != "blinn_phong")
    assert rows["alice"]["status"] == "not_submitted"
    assert rows["gina"]["blinn_phong"] == FULL  # graded through its wrapping folder
    assert rows["hugo"]["status"] == "unusable" and rows["hugo"]["blinn_phong"] == ""
    assert rows["'=frank"]["total"] == FULL  # a spreadsheet formula stays text, as in one run
    for student in single.iterdir():
        if (student / "result.json").is_file():
            one = json.loads((student / "result.json").read_text())
            both = json.loads((merged / student.name / "result.json").read_text())
            assert [a["score"] for a in both["assignments"]] == [a["score"] for a in one["assignments"]]


def test_each_student_is_in_exactly_one_shard(klass, shards):
    listed = [s["raw"] for out in shards for s in json.loads((out / "shard.json").read_text())["students"]]
    assert sorted(listed) == sorted(p.name for p in klass.iterdir())


def test_the_shard_of_a_student_does_not_depend_on_the_rest_of_the_class():
    from grader.grade.gradebook import shard_of

    assert [shard_of(n, 3) for n in ("alice", "bob", "carol")] == [shard_of(n, 3) for n in ("alice", "bob", "carol")]
    spread = {shard_of(f"student{i}", 3) for i in range(60)}
    assert spread == {1, 2, 3}


def test_merge_refuses_a_missing_or_doubled_shard_and_a_bad_shard_argument(shards, klass, tmp_path):
    missing = run_cli("merge", shards[0], shards[1], "--out", tmp_path / "m1")
    assert missing.returncode == 2 and "shard 3/3 missing" in missing.stderr
    doubled = run_cli("merge", shards[0], shards[0], shards[1], "--out", tmp_path / "m2")
    assert doubled.returncode == 2 and "given twice" in doubled.stderr
    not_a_shard = run_cli("merge", tmp_path, "--out", tmp_path / "m3")
    assert not_a_shard.returncode == 2 and "shard.json" in not_a_shard.stderr
    old = tmp_path / "old"  # a shard of a grader before the Points Possible row: no maxima to write
    old.mkdir()
    manifest = json.loads((shards[0] / "shard.json").read_text())
    del manifest["max_points"]
    (old / "shard.json").write_text(json.dumps(manifest))
    older = run_cli("merge", old, shards[1], shards[2], "--out", tmp_path / "m4")
    assert older.returncode == 2 and "older grader" in older.stderr and "Traceback" not in older.stderr
    bad = run_cli("grade", klass, "--out", tmp_path / "x", "--shard", "0/3")
    assert bad.returncode == 2 and "between 1 and N" in bad.stderr


def test_the_documented_slurm_job_scripts_are_the_files_make_cluster_test_submits():
    """docs/batch-grading.md shows scripts/slurm/*.sbatch verbatim, and scripts/cluster_test.sh submits those
    very files (make cluster-test, opt-in: it runs a real Slurm, which this suite does not)."""
    doc = (ROOT / "docs" / "batch-grading.md").read_text()
    test = (ROOT / "scripts" / "cluster_test.sh").read_text()
    for name in ("grade_class.sbatch", "merge_class.sbatch"):
        script = (ROOT / "scripts" / "slurm" / name).read_text()
        assert f"```sh\n{script}```" in doc, name
        assert f"$ROOT/scripts/slurm/{name}" in test
    grade = (ROOT / "scripts" / "slurm" / "grade_class.sbatch").read_text()
    # the array is numbered like --shard (from 1): task I grades shard I of N
    assert '--shard "$SLURM_ARRAY_TASK_ID/$shards"' in grade and "--array=1-N" in grade
    makefile = (ROOT / "Makefile").read_text()
    assert "cluster-test:" in makefile
    # opt-in: neither make test nor CI runs it
    test_recipe = makefile.split("\ntest:", 1)[1].split("\n\n", 1)[0]
    assert "cluster" not in test_recipe and "cluster" not in (ROOT / ".ci" / "run").read_text()
