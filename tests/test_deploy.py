"""One list of system packages (grader/deploy/system-packages.txt) behind README, setup.sh, the Dockerfile and
the clean-machine test; the export writes the PrairieLearn image and questions; the PrairieLearn
entrypoint grades a fake /grade tree (Docker does not run on this machine: the image itself is built by
`make clean-machine-test`'s chroot, which runs the Dockerfile's one RUN line)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import COURSE, ROOT, run_cli, solution

from grader.export.command import system_packages

VISIBLE_PHONG = sum(not s.hidden for s in COURSE.load("phong").scenes)  # the tests a student sees


def test_one_list_of_system_packages():
    packages = system_packages()
    assert "libgl1" in packages  # glcontext's EGL backend loads libGL.so.1 (a minbase Debian lacks it)
    readme = (ROOT / "README.md").read_text()
    lines = re.findall(r"apt-get install ([a-z0-9 .+-]+)", readme)
    assert lines and all(line.split() == packages for line in lines), lines
    setup = (ROOT / "grader" / "deploy" / "setup.sh").read_text()
    assert "system-packages.txt" in setup and "apt-get install" in setup
    assert setup.rstrip().endswith("-m grader reference verify")
    assert "setup.sh" in (ROOT / "grader" / "deploy" / "Dockerfile").read_text()
    assert "export gradescope" in (ROOT / "scripts" / "clean_machine_test.sh").read_text()


@pytest.fixture(scope="module")
def prairielearn(tmp_path_factory):
    out = tmp_path_factory.mktemp("pl") / "pl"
    result = run_cli("export", "prairielearn", "--out", out, "--no-measure-memory")
    assert result.returncode == 0, result.stderr
    return out


def test_prairielearn_export_has_an_image_an_entrypoint_and_questions(prairielearn):
    image = prairielearn / "image"
    for name in ("Dockerfile", "setup.sh", "system-packages.txt", "requirements.txt", "run_prairielearn"):
        assert (image / name).is_file(), name
    assert os.access(image / "run_prairielearn", os.X_OK) and os.access(image / "setup.sh", os.X_OK)
    assert (image / "reference" / "solutions" / "cel" / "shader.frag").is_file()  # reference verify renders them
    info = json.loads((prairielearn / "questions" / "cel" / "info.json").read_text())
    options = info["externalGradingOptions"]
    assert options["enabled"] and options["entrypoint"] == "/grader/run_prairielearn" and options["timeout"] >= 60
    assert info["gradingMethod"] == "External" and options["image"]
    assert (prairielearn / "questions" / "cel" / "tests" / "assignment").read_text().strip() == "cel"
    assert 'file-names="shader.vert, shader.frag"' in (prairielearn / "questions" / "cel" / "question.html").read_text()
    assert (prairielearn / "questions" / "cel" / "tests" / "release_hidden").read_text().strip() == "false"


def test_every_question_info_json_has_only_the_fields_prairielearn_documents(prairielearn):
    """Each question is checked against PrairieLearn's question schema (its fields, types and required ones, by
    hand: grader/export/platforms.py info_problems), and the checker itself refuses what the schema does not
    allow and accepts what it does."""
    from grader.export.platforms import info_problems

    infos = {q.name: json.loads((q / "info.json").read_text()) for q in (prairielearn / "questions").iterdir()}
    assert set(infos) == set(COURSE.names())
    for name, info in infos.items():
        assert info_problems(info) == [], name
        assert info["title"] == COURSE.load(name).title and info["type"] == "v3" and info["singleVariant"] is True
    assert len({i["uuid"] for i in infos.values()}) == len(infos)
    good = infos["cel"]
    assert info_problems(dict(good, colour="red")) == ["unknown field 'colour'"]
    assert info_problems(dict(good, uuid="cel")) == ["uuid 'cel' is not a UUID"]
    assert info_problems({k: v for k, v in good.items() if k != "topic"}) == ["missing 'topic'",
                                                                             "topic must be a non-empty string"]
    options = dict(good["externalGradingOptions"], timeout="120")
    assert info_problems(dict(good, externalGradingOptions=options)) == [
        "externalGradingOptions.timeout must be an integer (seconds)"]
    options = {k: v for k, v in good["externalGradingOptions"].items() if k != "entrypoint"}
    assert info_problems(dict(good, externalGradingOptions=dict(options, memory=512))) == [
        "unknown externalGradingOptions field 'memory'", "externalGradingOptions.entrypoint must name the program to run"]
    assert info_problems(dict(good, type="Upload")) == ["type 'Upload'"]
    documented = dict(good, comment="x", partialCredit=True, externalGradingOptions=dict(
        good["externalGradingOptions"], serverFilesCourse=["shared/"], enableNetworking=False))
    assert info_problems(documented) == []  # fields the schema has that the export does not write
    # the topic and the tags the questions name, for the course's infoCourse.json
    additions = json.loads((prairielearn / "infoCourse-additions.json").read_text())
    assert {t["name"] for t in additions["topics"]} == {good["topic"]}
    assert {t["name"] for t in additions["tags"]} == set(good["tags"])
    assert all(set(t) == {"name", "color", "description"} for t in additions["topics"] + additions["tags"])
    readme = (prairielearn / "README.md").read_text()
    image = good["externalGradingOptions"]["image"]
    assert f"docker build -t {image} image/" in readme and f"docker push {image}" in readme
    assert json.dumps(additions["topics"][0]) in readme  # the line to add to infoCourse.json
    assert "YOURORG" not in json.dumps(infos)


def test_the_question_shows_the_handout_and_only_visible_pictures(prairielearn):
    from html.parser import HTMLParser

    question = prairielearn / "questions" / "phong"
    html = (question / "question.html").read_text()
    phong = COURSE.load("phong")
    for scene in phong.scenes:  # every scene of the handout, by name; the visible ones with their picture
        assert f"<h4>{scene.name} (" in html
    sources = re.findall(r'<img src="([^"]+)"', html)
    visible = [s for s in phong.scenes if not s.hidden]
    assert len(sources) == len(visible) and all(src.startswith("{{options.client_files_question_url}}/")
                                                 for src in sources)
    for src in sources:
        assert (question / "clientFilesQuestion" / src.split("}}/", 1)[1]).is_file()
    pictures = list((question / "clientFilesQuestion").rglob("*.png"))
    assert len(pictures) == len(visible) and not any("hidden" in p.name for p in pictures)
    assert "grader check . --assignment" not in html  # the local-grader section is left out
    assert "{{" not in html.replace("{{options.client_files_question_url}}", "")  # Mustache sees only that
    assert "<h2>Phong shading</h2>" in html and "<table" in html and "<pre><code>" in html

    class Balanced(HTMLParser):
        VOID = {"img", "br", "hr", "input", "meta", "link"}

        def __init__(self):
            super().__init__()
            self.open: list[str] = []

        def handle_starttag(self, tag, attrs):
            if tag not in self.VOID:
                self.open.append(tag)

        def handle_endtag(self, tag):
            assert self.open and self.open.pop() == tag, tag

    parser = Balanced()
    parser.feed(html)
    assert parser.open == []


def test_image_topic_and_course_id_are_written_and_uuids_stay_per_course(prairielearn, tmp_path):
    first = json.loads((prairielearn / "questions" / "cel" / "info.json").read_text())
    again = tmp_path / "again"
    result = run_cli("export", "prairielearn", "--out", again, "--assignment", "cel", "--no-measure-memory")
    assert result.returncode == 0, result.stderr
    assert json.loads((again / "questions" / "cel" / "info.json").read_text())["uuid"] == first["uuid"]  # stable
    marker = json.loads((prairielearn / "BUNDLE.json").read_text())
    assert marker["course_id"].startswith("course-") and marker["course_id"] in (prairielearn / "README.md").read_text()
    other = tmp_path / "other"
    result = run_cli("export", "prairielearn", "--out", other, "--assignment", "cel", "--course-id", "cs418-fall",
                     "--image", "ghcr.io/cs418/shader-grader:2025", "--topic", "Lighting", "--no-measure-memory",
                     "--release-hidden")
    assert result.returncode == 0, result.stderr
    assert (other / "questions" / "cel" / "tests" / "release_hidden").read_text().strip() == "true"
    info = json.loads((other / "questions" / "cel" / "info.json").read_text())
    assert info["uuid"] != first["uuid"]  # another course (id): another uuid for the same assignment
    assert info["externalGradingOptions"]["image"] == "ghcr.io/cs418/shader-grader:2025" and info["topic"] == "Lighting"
    assert json.loads((other / "infoCourse-additions.json").read_text())["topics"][0]["name"] == "Lighting"
    refused = run_cli("export", "prairielearn", "--out", tmp_path / "bad", "--image", "Not An Image",
                      "--no-measure-memory")
    assert refused.returncode == 2 and "is not a Docker image name" in refused.stderr
    assert not (tmp_path / "bad").exists()
    # a course of its own whose assignment is also called cel gets other uuids by default
    from conftest import linked_course

    course = linked_course(tmp_path / "course")
    (course.home / "assignments").unlink()
    (course.home / "assignments").mkdir()
    for path in (ROOT / "assignments").iterdir():
        if path.name in ("cel.yaml", "cel.md", "models", "textures"):
            (course.home / "assignments" / path.name).symlink_to(path, target_is_directory=path.is_dir())
    result = run_cli("--course", course.home, "export", "prairielearn", "--out", tmp_path / "own", "--no-measure-memory")
    assert result.returncode == 0, result.stderr
    own = json.loads((tmp_path / "own" / "questions" / "cel" / "info.json").read_text())
    assert own["uuid"] != first["uuid"]


def test_bad_image_topic_or_course_id_is_one_line_and_exit_2(tmp_path):
    from grader.export.platforms import check_image

    good = ["ghcr.io/cs418/shader-grader:2025", "localhost:5000/a/b:1", "youraccount/shader-grader:0.1.0",
            "registry.example.com:443/x/y", "shader-grader-course-0a1b:0.1.0"]
    bad = ["UPPER/x", "Not An Image", "a//b", "x:", "", "a/b:" + "t" * 129]  # a path in upper case: no host
    assert [n for n in good if check_image(n)] == [] and [n for n in bad if not check_image(n)] == []
    for flags, words in ((("--image", "UPPER/x"), "is not a Docker image name"), (("--topic", " "), "--topic is empty"),
                         (("--course-id", ""), "--course-id is empty"),
                         (("--image", "a/b"), None)):
        out = tmp_path / f"pl{len(words or '')}"
        result = run_cli("export", "prairielearn", "--out", out, "--assignment", "cel", "--no-measure-memory", *flags)
        if words is None:
            assert result.returncode == 0, result.stderr
            continue
        assert result.returncode == 2 and words in result.stderr and not out.exists()
        assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr
    result = run_cli("export", "gradescope", "--out", tmp_path / "a.zip", "--image", "a/b")
    assert result.returncode == 2 and "--image is for the prairielearn bundle" in result.stderr


def run_entrypoint(image: Path, grade: Path, python: str = sys.executable) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("GRADER_HOME", "GRADER_VIEW", "PYTHONPATH")}
    env.update(PL_GRADE=str(grade), GRADER_PYTHON=python)
    proc = subprocess.run([str(image / "run_prairielearn")], env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads((grade / "results" / "results.json").read_text())


def fake_grade(root: Path, assignment: str, vert: str, frag: str) -> Path:
    (root / "student").mkdir(parents=True)
    (root / "tests").mkdir()
    (root / "tests" / "assignment").write_text(assignment + "\n")
    (root / "student" / "shader.vert").write_text(vert)
    (root / "student" / "shader.frag").write_text(frag)
    return root


def test_a_submission_tuned_to_the_visible_scenes_has_full_marks_on_prairielearn_until_release(prairielearn,
                                                                                               tmp_path):
    """PrairieLearn shows the score at once: the question's release switch (tests/release_hidden) keeps it,
    and the message and the tests, to the visible scenes; switched on, the hidden scene's point is lost."""
    from test_formats import tuned_to_the_visible_scenes

    phong = COURSE.load("phong")
    visible_top = sum(s.points for s in phong.scenes if not s.hidden)
    grade = fake_grade(tmp_path / "g", "phong", *tuned_to_the_visible_scenes())
    (grade / "tests" / "release_hidden").write_text("false\n")  # as exported
    before = run_entrypoint(prairielearn / "image", grade)
    assert before["gradable"] and before["score"] == 1.0
    assert before["message"] == f"visible scenes: {visible_top:g}/{visible_top:g} points; hidden scenes are graded after the deadline"
    assert len(before["tests"]) == VISIBLE_PHONG and all(t["points"] == t["max_points"] for t in before["tests"])
    assert "FAIL" not in before["output"] and f"/{phong.max_score:g}" not in json.dumps(before)
    (grade / "tests" / "release_hidden").write_text("true\n")  # the instructor's release, then a regrade
    after = run_entrypoint(prairielearn / "image", grade)
    assert after["score"] == pytest.approx(visible_top / phong.max_score)  # 11/12
    assert after["message"].startswith(f"all scenes: {visible_top:g}/{phong.max_score:g} points")
    assert [t["status"] for t in after["tests"] if "hidden_" in t["name"]] == ["failed"]


def test_the_prairielearn_entrypoint_grades_a_fake_grade_tree(prairielearn, tmp_path):
    image = prairielearn / "image"
    vert, frag = solution("phong")
    right = run_entrypoint(image, fake_grade(tmp_path / "ok", "phong", vert, frag))
    assert right["gradable"] and right["score"] == 1.0
    assert "hidden scenes are graded after the deadline" in right["message"]
    assert not any("hidden" in t["name"] for t in right["tests"]) and len(right["tests"]) == VISIBLE_PHONG
    wrong = run_entrypoint(image, fake_grade(tmp_path / "bad", "phong", vert, frag.replace("normalize(enorm)", "enorm")))
    assert wrong["gradable"] and 0 < wrong["score"] < 1.0
    assert any(t["images"] for t in wrong["tests"])  # the failing scenes show the renders


def test_an_infrastructure_failure_is_not_gradable_and_shows_no_details(prairielearn, tmp_path):
    image = prairielearn / "image"
    vert, frag = solution("phong")
    broken = run_entrypoint(image, fake_grade(tmp_path / "g", "phong", vert, frag), python="/bin/false")
    assert broken["gradable"] is False and "not in your submission" in broken["message"]
    sub = tmp_path / "sub"
    (sub / "phong").mkdir(parents=True)
    (sub / "phong" / "shader.vert").write_text(vert)
    (sub / "phong" / "shader.frag").write_text(frag)
    env = dict(os.environ, GRADER_EGL_DEVICE="99")  # no such EGL device: no OpenGL context
    result = run_cli("check", sub, "--gradescope", tmp_path / "gs.json", "--prairielearn", tmp_path / "pl.json",
                     env=env)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    pl = json.loads((tmp_path / "pl.json").read_text())
    assert pl["gradable"] is False and "apt-get" not in json.dumps(pl)
    gs = json.loads((tmp_path / "gs.json").read_text())
    assert "apt-get" not in gs["output"] and "autograder failed" in gs["output"] and gs["score"] == 0
    staff = [t for t in gs["tests"] if t["visibility"] == "hidden"]
    assert len(gs["tests"]) == 1 and "apt-get install" in staff[0]["output"]  # the details, for staff only


def test_the_platform_entrypoints_grade_each_assignment_in_a_fresh_worker(tmp_path):
    """Memory then peaks at one assignment's, not the sum (docs/batch-grading.md, Gradescope settings)."""
    from grader import runner
    from grader.sandbox import Worker

    for script in ("run_autograder", "run_prairielearn"):
        assert "--worker-per-assignment" in (ROOT / "grader" / "deploy" / script).read_text()
    sub = tmp_path / "sub"
    for name in ("blinn_phong", "phong"):
        (sub / name).mkdir(parents=True)
        vert, frag = solution(name)
        (sub / name / "shader.vert").write_text(vert)
        (sub / name / "shader.frag").write_text(frag)
    worker, pids = Worker(), []
    start = worker.start

    def counted_start():
        start()
        pids.append(worker.pid)

    worker.start = counted_start
    try:
        options = runner.Options(COURSE, worker_per_assignment=True)
        doc = runner.grade_folder(sub, None, options, worker=worker).result.to_json()
    finally:
        worker.close()
    graded = [a for a in doc["assignments"] if a["status"] != "not_submitted"]
    assert [a["status"] for a in graded] == ["passed", "passed"]
    assert len(pids) == 2 and pids[0] != pids[1]


def test_the_export_measures_the_memory_of_the_course_it_exports(tmp_path):
    """The README's memory figures are measured at export, on this course (its template and its solutions graded
    as the entrypoint grades them), and BUNDLE.json keeps them; a figure is printed only when measured."""
    out = tmp_path / "pl"
    result = run_cli("export", "prairielearn", "--out", out, "--assignment", "phong")
    assert result.returncode == 0, result.stderr
    memory = json.loads((out / "BUNDLE.json").read_text())["memory"]
    assert memory["measured"] is True and set(memory["runs"]) == {"failing", "passing"}, memory
    for run in memory["runs"].values():
        assert run["assignments"] == ["phong"] and 50 < run["pss_mb"] <= run["rss_mb"] < 4096
    failing = memory["runs"]["failing"]
    readme = (out / "README.md").read_text()
    assert f"{failing['pss_mb']} MB PSS ({failing['rss_mb']} MB RSS) grading `student_template/`" in readme
    assert "measured when this bundle was exported" in readme and memory["renderer"] in readme
    assert f"{failing['pss_mb']} MB PSS" in result.stdout  # and said when exporting


def test_the_memory_advice_follows_the_measurement_only():
    from grader.export.platforms import gradescope_readme, memory_words, recommended_memory_mb

    def measured(rss):
        return {"measured": True, "python": "3.11", "renderer": "llvmpipe",
                "runs": {"failing": {"pss_mb": rss - 90, "rss_mb": rss, "assignments": ["phong"]}}}

    assert recommended_memory_mb(measured(318)) == 768  # the default fits: under 3/4 of it
    assert recommended_memory_mb(measured(900)) == 1536  # 1.5 x the peak, rounded up to 256 MB
    assert recommended_memory_mb(None) is None and recommended_memory_mb({"measured": False}) is None
    words = memory_words({"measured": False, "reason": "no OpenGL here"})
    assert words.startswith("not measured (no OpenGL here)") and not re.search(r"\d+ MB", words)
    readme = gradescope_readme(["phong"], "phong", measured=measured(900))
    assert "| Memory | at least 1536 MB |" in readme and "810 MB PSS (900 MB RSS)" in readme
