"""`grader grade`: a class of mixed submissions grades to a complete gradebook; kill -9 resumes; reruns are lazy.

Real runs of the console entry point with real workers: a correct submission, a wrong one, a
compile error, a shader that segfaults Mesa's compiler (100,000-term expression), one that
hangs its preprocessor (40-level macro bomb, stopped by --timeout), a file, a link and an
empty folder instead of a submission.
"""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from conftest import ASSIGNMENTS, ROOT, run_cli, solution

TIMEOUT = "10"  # seconds per grading job (compiling, and the backstop of the scenes' own limits)

def _full_marks(name: str) -> str:
    """An assignment's points when every scene passes, as the gradebook writes them (from its YAML)."""
    from grader.course import Course

    return f"{sum(s.points for s in Course(ROOT).load(name).scenes):g}"


def _put(folder: Path, vert: str, frag: str) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "shader.vert").write_text(vert)
    (folder / "shader.frag").write_text(frag)


def _bob_blinn_phong() -> tuple[str, str]:
    """Bob's shader (the interpolated normal not re-normalised): his blinn_phong score as `grader check`
    gives it alone, which the gradebook must repeat; and the shader itself."""
    import json
    import tempfile

    vert, frag = solution("blinn_phong")
    frag = frag.replace("normalize(enorm)", "enorm")
    with tempfile.TemporaryDirectory() as tmp:
        _put(Path(tmp) / "blinn_phong", vert, frag)
        r = run_cli("check", tmp, "--assignment", "blinn_phong", "--json", Path(tmp) / "r.json")
        doc = json.loads((Path(tmp) / "r.json").read_text())
    assert r.returncode == 1
    score = doc["assignments"][0]["score"]
    assert 0 < score < float(_full_marks("blinn_phong"))  # some scenes show the mistake, not all
    return f"{score:g}", frag


BOB_SCORE, BOB_FRAG = _bob_blinn_phong()

EXPECTED = {  # student -> (blinn_phong score, phong score, status); an absent assignment scores 0
    "alice": (_full_marks("blinn_phong"), _full_marks("phong"), "not_submitted"),  # both passed; the rest not submitted
    "bob": (BOB_SCORE, "0", "failed"),
    "carol": ("0", "0", "compile_error"),
    "dave": ("0", "0", "crashed"),
    # a render that runs away (llvmpipe's 65,535-iteration cap makes it seconds per scene): stopped by each
    # scene's time limit. (A compiler that hangs is test_hostile's: its macro bomb also grows its memory,
    # so under load the address-space limit may stop it first, and one outcome must be expected.)
    "erin": ("0", "0", "timed_out"),
    "frank": ("", "", "unusable"),
    "gina": ("", "", "unusable"),
    "hugo": ("", "", "unusable"),
}


def crashing(frag: str) -> str:
    """A 100,000-term sum (200 KB, under the size limit) segfaults Mesa's compiler (measured: docs/security.md)."""
    expr = "+".join(["q"] * 100_000)
    return frag.replace("fragColor = vec4(", f"float q = n.x;\n    float boom = {expr};\n    fragColor = boom * vec4(")


def hanging(frag: str) -> str:
    """A loop with no end: every fragment runs until llvmpipe's iteration cap, far past any scene's limit."""
    return frag.replace("fragColor = vec4(", "float x = 0.0;\n    while (x >= 0.0) x += 1.0;\n    fragColor = vec4(x + ")


def make_class(root: Path, unusable: bool = True) -> Path:
    vert, frag = solution("blinn_phong")
    _put(root / "alice" / "blinn_phong", vert, frag)
    _put(root / "alice" / "phong", *solution("phong"))
    _put(root / "bob" / "blinn_phong", vert, frag.replace("normalize(enorm)", "enorm"))
    _put(root / "carol" / "blinn_phong", vert, frag.replace("vec3 h = normalize(l + v);", "vec3 h = normalize(l + v)"))
    _put(root / "dave" / "blinn_phong", vert, crashing(frag))
    _put(root / "erin" / "blinn_phong", vert, hanging(frag))
    if unusable:
        (root / "frank").write_text("a file where a folder belongs")
        os.symlink(root / "alice", root / "gina")
        (root / "hugo").mkdir()
    return root


def rows(out: Path) -> list[dict]:
    """The students' rows of grades.csv: the row right after the header is each assignment's maximum
    (Points Possible), checked here against the YAML, then skipped."""
    with open(out / "grades.csv", newline="") as f:
        book = list(csv.DictReader(f))
    maxima, students = book[0], book[1:]
    assert maxima["student"] == "Points Possible" and maxima["status"] == maxima["not_submitted"] == ""
    columns = [c for c in maxima if c not in ("student", "total", "status", "not_submitted")]
    assert all(maxima[c] == _full_marks(c) for c in columns), maxima
    assert float(maxima["total"]) == sum(float(maxima[c]) for c in columns)
    return students


def assert_gradebook(out: Path, expected=EXPECTED) -> None:
    book = rows(out)
    assert [r["student"] for r in book] == sorted(expected)  # every student once, no row lost or doubled
    assert list(book[0]) == ["student", *ASSIGNMENTS, "total", "status", "not_submitted"]  # in order
    for r in book:
        bp, ph, status = expected[r["student"]]
        assert (r["blinn_phong"], r["phong"], r["status"]) == (bp, ph, status), r
        assert float(r["total"]) == sum(float(x) for x in (bp, ph) if x)
        doc = json.loads((out / r["student"] / "result.json").read_text())
        assert doc["student"] == r["student"] and len(doc["content_hash"]) == 64
        assert {"grader_version", "renderer", "assignments"} <= set(doc)
        # the Points Possible row is the maximum every result carries
        assert all(f"{a['max_score']:g}" == _full_marks(a["name"]) for a in doc["assignments"])


_ENV: dict = {}


@pytest.fixture(scope="module", autouse=True)
def frozen_data(tmp_path_factory):
    """A snapshot of the assignments, references and solutions (GRADER_HOME): the batch rightly regrades
    everyone when they change, and in a shared working tree someone may be editing them meanwhile."""
    import shutil

    home = tmp_path_factory.mktemp("home")
    shutil.copytree(ROOT / "assignments", home / "assignments")
    for name in ("images", "solutions"):
        shutil.copytree(ROOT / "reference" / name, home / "reference" / name)
    if (ROOT / "reference" / "mistakes").is_dir():
        os.symlink(ROOT / "reference" / "mistakes", home / "reference" / "mistakes")
    _ENV.update({k: v for k, v in os.environ.items() if k != "GRADER_VIEW"}, GRADER_HOME=str(home),
                GRADER_NO_CACHE="1")
    yield home
    _ENV.clear()


def cli(*args, timeout=300):
    return run_cli(*args, env=_ENV, timeout=timeout)


@pytest.fixture(scope="module")
def graded_class(tmp_path_factory, frozen_data):
    """One full run over the mixed class with two workers; shared by the tests that only read it."""
    base = tmp_path_factory.mktemp("batch")
    subs, out = make_class(base / "class"), base / "out"
    result = cli("grade", subs, "--out", out, "--timeout", TIMEOUT, "--jobs", "2", timeout=600)
    return subs, out, result


def test_mixed_class_grades_to_a_complete_gradebook(graded_class):
    subs, out, result = graded_class
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr + result.stdout
    assert_gradebook(out)  # the hang and the crash do not take the batch down
    erin = json.loads((out / "erin" / "result.json").read_text())["assignments"][0]
    # stopped by the scenes' own limits (grader/pacing.py), each scene said once, none earning a point
    assert erin["status"] == "timed_out" and all(s["points"] == 0 for s in erin["scenes"])
    assert any(s.get("timed_out") and s["time_limit_s"] >= 0.5 for s in erin["scenes"])
    assert sum("did not finish rendering" in e for e in erin["errors"]) == 1
    dave = json.loads((out / "dave" / "result.json").read_text())["assignments"][0]
    assert "the shader compiler crashed" in dave["errors"][0]
    frank = json.loads((out / "frank" / "result.json").read_text())
    assert frank["assignments"] == [] and "not a folder" in frank["errors"][0]
    assert str(subs) not in frank["errors"][0]  # the TA's paths do not leak into a student's result
    summary = result.stdout
    for words in ("0 passed", "1 incomplete (not everything submitted)", "1 failed", "1 compile error",
                  "3 unusable folder"):
        assert words in summary, summary
    assert "1 crashed, 1 timed out" in summary, summary
    assert "grade: 8/8" in result.stderr  # not a terminal: one plain progress line per student


def test_unchanged_rerun_grades_nothing_and_changing_one_student_regrades_only_them(graded_class, tmp_path):
    subs, out, _ = graded_class
    before = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("*/result.json")}
    again = cli("grade", subs, "--out", out, "--timeout", TIMEOUT)
    assert again.returncode == 0, again.stderr
    assert "graded 0, kept 8 unchanged" in again.stdout
    assert {p.parent.name: p.stat().st_mtime_ns for p in out.glob("*/result.json")} == before
    assert_gradebook(out)

    vert, frag = solution("blinn_phong")  # bob fixes his shader
    (subs / "bob" / "blinn_phong" / "shader.frag").write_text(frag)
    fixed = cli("grade", subs, "--out", out, "--timeout", TIMEOUT)
    assert fixed.returncode == 0, fixed.stderr
    assert "graded 1, kept 7 unchanged" in fixed.stdout
    after = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("*/result.json")}
    assert [s for s in after if after[s] != before[s]] == ["bob"]
    assert_gradebook(out, {**EXPECTED, "bob": (_full_marks("blinn_phong"), "0", "not_submitted")})
    (subs / "bob" / "blinn_phong" / "shader.frag").write_text(frag.replace("normalize(enorm)", "enorm"))


def test_a_run_killed_with_sigkill_resumes_to_the_same_gradebook(tmp_path):
    subs, out = make_class(tmp_path / "class"), tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "grader", "grade", str(subs), "--out", str(out), "--timeout",
                             TIMEOUT], cwd=ROOT, env=_ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while not (out / "dave" / "result.json").exists():  # erin's hang is being graded now
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.05)
        time.sleep(0.3)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(10)
    assert not (out / "erin" / "result.json").exists()
    done_before = {p.parent.name for p in out.glob("*/result.json")}
    assert {"alice", "bob", "carol", "dave"} <= done_before
    resumed = cli("grade", subs, "--out", out, "--timeout", TIMEOUT)
    assert resumed.returncode == 0, resumed.stderr
    assert f"kept {len(done_before)} unchanged" in resumed.stdout
    assert_gradebook(out)  # the table an uninterrupted run gives (EXPECTED, as in the first test)
    assert not list(out.glob("**/*.tmp"))


def test_a_zip_of_the_class_folder_grades_like_the_folder(tmp_path):
    subs = make_class(tmp_path / "class", unusable=False)
    archive = tmp_path / "class.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        for path in sorted(subs.rglob("*")):
            if path.is_file() and path.parent.parent.name in ("alice", "bob", "carol"):
                zf.write(path, f"submissions/{path.relative_to(subs)}")
    out = tmp_path / "out"
    result = cli("grade", archive, "--out", out, "--assignment", "blinn_phong")
    assert result.returncode == 0, result.stderr
    book = rows(out)
    assert list(book[0]) == ["student", "blinn_phong", "total", "status", "not_submitted"]
    assert [(r["student"], r["blinn_phong"], r["status"]) for r in book] == [
        ("alice", _full_marks("blinn_phong"), "passed"), ("bob", BOB_SCORE, "failed"), ("carol", "0", "compile_error")]


def test_hostile_archive_and_missing_folder_are_clear_messages(tmp_path):
    bad = tmp_path / "class.zip"
    with zipfile.ZipFile(bad, "w") as zf:
        zf.writestr("../escape/shader.frag", "x")
    result = cli("grade", bad, "--out", tmp_path / "out")
    assert result.returncode == 2
    assert "class.zip: refused" in result.stderr and "Traceback" not in result.stderr
    assert not list(tmp_path.rglob("escape")) and not list((tmp_path / "out").rglob("shader.frag"))
    missing = cli("grade", tmp_path / "nope", "--out", tmp_path / "out2")
    assert missing.returncode == 2 and "no such folder" in missing.stderr


def test_one_submission_given_as_the_class_is_told_so(tmp_path):
    """A TA who hands grade one student's folder (its folders named after the assignments) is told what grade
    takes; a class whose students' folders merely include one such name is not."""
    one = tmp_path / "my-shaders"
    for name in ("phong", "cel"):
        (one / name).mkdir(parents=True)
        for file, text in zip(("shader.vert", "shader.frag"), solution(name)):
            (one / name / file).write_text(text)
    result = cli("grade", one, "--out", tmp_path / "out")
    assert "2 of the 2 student folders are named after this course's assignments (cel, phong)" in result.stderr
    assert "'grader check'" in result.stderr and "Traceback" not in result.stderr
    (one / "alice").mkdir()
    (one / "bob").mkdir()
    (one / "cel").rename(one / "carol")
    again = cli("grade", one, "--out", tmp_path / "out2")
    assert "named after this course's assignments" not in again.stderr, again.stderr


def test_student_ids_are_sanitised_and_unique():
    from grader.grade.gradebook import safe_id

    assert safe_id("alice") == "alice"
    hostile = ["../../etc", "a/b", ".hidden", "-rf", "Zoë", "a b", "x" * 300, ""]
    names = [safe_id(n) for n in hostile]
    assert len(set(names)) == len(names)
    for n in names:
        assert n and "/" not in n and not n.startswith((".", "-")) and len(n) <= 109
        assert all(c.isascii() and (c.isalnum() or c in "._@+-") for c in n)
    assert safe_id("a b") != safe_id("a_b")  # two ids never share a folder


def test_gradebook_cells_cannot_become_spreadsheet_formulas():
    from grader.grade.gradebook import Student, gradebook

    st = Student("=HYPERLINK(1)", "=HYPERLINK(1)", "x", Path("."))
    from grader.result import SubmissionResult

    # an assignment's score is the sum of its scenes' points (grader.result), never a number read on its own
    scene = {"name": "s", "passed": False, "points": 2.5, "max_points": 11.0, "ssim": 0.9, "resolution": [8, 8]}
    doc = SubmissionResult.from_json({"assignments": [{"name": "phong", "score": 2.5, "status": "failed",
                                                       "passed": False, "max_score": 11.0, "scenes": [scene]}]})
    book = list(csv.reader(io.StringIO(gradebook([st], {"x": doc}, ["blinn_phong", "phong"],
                                                 {"blinn_phong": 44.0, "phong": 11.0}))))
    assert book[1] == ["Points Possible", "44", "11", "55", "", ""]  # the maxima, Canvas's row
    assert book[2] == ["'=HYPERLINK(1)", "", "2.5", "2.5", "failed", ""]


def test_progress_bar_on_a_terminal_shows_counts_and_eta():
    from grader.grade.command import Progress
    from grader.grade.gradebook import Student

    class Tty(io.StringIO):
        def isatty(self):
            return True

    stream = Tty()
    p = Progress(total=4, kept=2, stream=stream)
    p.step(Student("a", "a", "a", Path(".")), "passed", 0.1)
    p.finish()
    text = stream.getvalue()
    assert "\r" in text and "1/4 graded, 2 unchanged" in text and "ETA" in text and "#" * 6 in text


