"""The HTML report (grader check --report DIR) and the terminal view, on real renders.

Every submission is graded through the session's one worker (tests/conftest.py) with
``keep_images=True``, exactly as ``grader check --report`` does; the report is then
written and read back: files, pixels, escaping, the highlighted compile-error line.
"""

from __future__ import annotations

import io
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import ASSIGNMENTS, COURSE, run_cli, solution

from grader import runner
from grader.report import INDEX, ReportError, write_report
from grader.report.panels import FAILING, HEAT_STOPS, NONFINITE, heat_colour
from grader.terminal import print_table

HOSTILE = "</pre><script>alert('owned')</script><img src=x onerror=alert(1)>&amp;"


class _Page(HTMLParser):
    """Collects what the checks look at: img sources, script tags, highlighted rows."""

    def __init__(self):
        super().__init__()
        self.images, self.scripts, self.rows, self._row = [], 0, [], None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a.get("src"))
        if tag == "script":
            self.scripts += 1
        if tag == "tr":
            self._row = {"class": a.get("class") or "", "cells": []}
            self.rows.append(self._row)
        if tag == "td" and self._row is not None:
            self._row["cells"].append("")

    def handle_data(self, data):
        if self._row is not None and self._row["cells"]:
            self._row["cells"][-1] += data


def parse(index: Path) -> _Page:
    p = _Page()
    p.feed(index.read_text(encoding="utf-8"))
    return p


def graded(worker, path: Path, only=None):
    return runner.grade_folder(path, only, runner.Options(COURSE, keep_images=True), worker=worker)


def report(tmp_path, worker, submission, only=None):
    g = graded(worker, submission, only)
    index = write_report(tmp_path / "report", g.result, COURSE, g.images, submission=submission)
    return g, index


def assert_images_exist(index: Path):
    page = parse(index)
    assert page.images, "the report shows no image"
    sizes = set()
    for src in page.images:
        assert "/" not in src and not src.startswith(("http", "data:")), src  # beside index.html, offline
        with Image.open(index.parent / src) as im:
            im.load()
            sizes.add(im.size)
    return page, sizes


def test_passing_submission_report(tmp_path, worker, write_submission):
    sub = write_submission({"blinn_phong": solution("blinn_phong")})
    g, index = report(tmp_path, worker, sub)
    doc = g.result.to_json()["assignments"][0]
    assert doc["passed"]
    page, sizes = assert_images_exist(index)
    assert sizes == {(256, 256)}  # the three panels (and the gate's) at the same size
    html = index.read_text()
    assert page.scripts == 0
    shown = [s for s in doc["scenes"] if not s["hidden"]]
    assert len(page.images) == 4 * len(shown)
    assert f"1 of {len(ASSIGNMENTS)} assignments passed" in html
    assert html.count("not submitted") >= len(ASSIGNMENTS) - 1


def test_failing_submission_marks_the_rejected_pixels(tmp_path, worker, write_submission):
    vert, frag = solution("blinn_phong")
    frag = frag.replace("vec4 lpos = view_matrix * light_position;", "vec4 lpos = light_position;")
    sub = write_submission({"blinn_phong": (vert, frag)})
    g, index = report(tmp_path, worker, sub)
    scene = next(s for s in g.result.to_json()["assignments"][0]["scenes"] if s["name"] == "rotated_camera")
    assert not scene["passed"] and scene["failing_fraction"] > 0.05
    kept = g.images["blinn_phong"]["rotated_camera"]
    gate = np.asarray(Image.open(index.parent / "blinn_phong.rotated_camera.gate.png").convert("RGB"))
    magenta = (gate == FAILING).all(axis=2)
    assert magenta.sum() == kept.failing.sum() > 0  # exactly the gate's pixels, in their own colour
    assert not magenta[~kept.failing].any()
    # the heat map: the same pixel's largest channel difference, on the legend's scale
    heat = np.asarray(Image.open(index.parent / "blinn_phong.rotated_camera.difference.png").convert("RGB"))
    units = np.abs(np.round(kept.image * 255).astype(int) - np.round(kept.reference * 255).astype(int)).max(axis=2)
    objects = kept.coverage | kept.reference_coverage
    assert np.array_equal(heat[objects], heat_colour(units)[objects])
    html = index.read_text()
    assert 'id="r-blinn_phong--rotated_camera" open' in html  # a failed scene is unfolded
    assert f"{scene['ssim']:.4f}" in html and "at least 0.9" in html  # value and threshold
    assert f"{100 * scene['failing_fraction']:.2f} %" in html and "at most 1.00 %" in html
    assert scene["tests"] in html
    assert "0 1 3 7 15 31 63 127 255".replace(" ", "</span><span>") in html  # the legend's ticks in 1/255


def test_hidden_scenes_leak_nothing(tmp_path, worker, write_submission):
    vert, frag = solution("blinn_phong")
    frag = frag.replace("normalize(enorm)", "enorm")
    sub = write_submission({"blinn_phong": (vert, frag)})
    # a stale image of the hidden scene from an earlier, careless run must disappear too
    (tmp_path / "report").mkdir()
    stale = tmp_path / "report" / "blinn_phong.hidden_second_light_position.student.png"
    stale.write_bytes(b"old")
    g, index = report(tmp_path, worker, sub)
    hidden = [s for s in g.result.to_json()["assignments"][0]["scenes"] if s["hidden"]]
    assert hidden
    html = index.read_text()
    for s in hidden:
        assert s["name"] in html
        assert s["tests"] not in html
        assert not any(s["name"] in p.name for p in index.parent.iterdir())
        block = html[html.index(f'id="r-blinn_phong--{s["name"]}"'):]
        block = block[: block.index("</div>")]
        assert "SSIM" not in block and "<img" not in block
        assert ("passed" if s["passed"] else "failed") in block
    assert not stale.exists()


@pytest.mark.parametrize("newline", ["\n", "\r\n"])
def test_compile_error_shows_the_line_and_escapes_the_source(tmp_path, worker, write_submission, newline):
    vert, frag = solution("phong")
    lines = frag.split("\n")
    at = next(i for i, line in enumerate(lines) if line.startswith("void main"))
    lines[at:at] = [f"// {HOSTILE}", "float broken() { return undefined_thing; }"]
    sub = write_submission({"phong": (vert, newline.join(lines))})
    g, index = report(tmp_path, worker, sub)
    doc = g.result.to_json()["assignments"][0]
    assert doc["status"] == "not_submitted"  # blinn_phong: the submission holds phong only
    doc = next(a for a in g.result.to_json()["assignments"] if a["name"] == "phong")
    assert doc["status"] == "compile_error"
    want = at + 2  # 1-based line of broken()
    assert any(d["line"] == want for d in doc["diagnostics"])
    html = index.read_text()
    page = parse(index)
    assert page.scripts == 0 and page.images == []  # nothing the student wrote became markup
    assert "<script>" not in html and "onerror=alert" not in html.replace("onerror=alert(1)&gt;", "")
    assert "&lt;/pre&gt;&lt;script&gt;" in html and "&amp;amp;" in html
    hl = [r for r in page.rows if "hl" in r["class"].split()]
    assert [r["cells"][0] for r in hl] == [str(want)]  # the student's own line number
    assert hl[0]["cells"][1] == "float broken() { return undefined_thing; }"
    assert [str(want - 1), f"// {HOSTILE}"] in [r["cells"] for r in page.rows]  # shown as text, verbatim
    assert "undeclared" in html


def test_a_missing_semicolon_highlights_both_lines(tmp_path, worker, write_submission):
    """The driver names the line after the one that lacks the ';' and the message points at the one before:
    both are highlighted, the second from the diagnostic's related_line, not from the message's words."""
    vert, frag = solution("blinn_phong")
    frag = frag.replace("vec4 ambient  = Ka * Ia;", "vec4 ambient  = Ka * Ia")
    lacking = next(i for i, ln in enumerate(frag.split("\n"), 1) if "vec4 ambient  = Ka * Ia" in ln)
    g, index = report(tmp_path, worker, write_submission({"blinn_phong": (vert, frag)}), "blinn_phong")
    [d] = g.result.to_json()["assignments"][0]["diagnostics"]
    assert (d["line"], d["related_line"]) == (lacking + 1, lacking)
    assert f"missing at the end of line {lacking}" in d["message"]
    page = parse(index)
    hl = [r["cells"][0] for r in page.rows if "hl" in r["class"].split()]
    assert hl == [str(lacking), str(lacking + 1)]
    notes = [r["cells"][1] for r in page.rows if "related" in r["class"].split()]
    assert notes == [f"the error on line {lacking + 1} points at this line"]


def test_crashed_submission_still_gets_a_report(tmp_path, worker, write_submission):
    vert, frag = solution("blinn_phong")
    # a 100,000-term expression segfaults Mesa's compiler (measured: docs/security.md)
    frag = frag.replace("void main()", "float big(float x) { return " + "+".join(["x"] * 100_000) + "; }\nvoid main()")
    sub = write_submission({"blinn_phong": (vert, frag)})
    g, index = report(tmp_path, worker, sub)
    doc = g.result.to_json()["assignments"][0]
    assert doc["status"] == "crashed"
    html = index.read_text()
    assert "crashed" in html and "SIGSEGV" in html
    assert parse(index).images == []


def test_report_folder_that_is_a_file(tmp_path):
    target = tmp_path / "taken"
    target.write_text("x")
    with pytest.raises(ReportError, match="not a folder"):
        write_report(target, runner.new_result(), COURSE)


def test_cli_report_for_unusable_and_failing_submissions(tmp_path, write_submission):
    empty = tmp_path / "empty"
    empty.mkdir()
    r = run_cli("check", empty, "--report", tmp_path / "r1")
    assert r.returncode == 2
    assert "no assignment folders found" in (tmp_path / "r1" / INDEX).read_text()
    assert f"report: {tmp_path / 'r1' / INDEX}" in r.stderr
    r = run_cli("check", tmp_path / "nowhere", "--report", tmp_path / "r2")
    assert r.returncode == 2 and not (tmp_path / "r2").exists()  # no PATH, no report

    vert, frag = solution("cel")
    sub = write_submission({"cel": (vert, frag.replace("normalize(enorm)", "enorm"))})
    r = run_cli("check", sub, "--report", tmp_path / "r3", env={"NO_COLOR": "1", "PATH": "/usr/bin:/bin"})
    assert r.returncode == 1, r.stderr
    assert r.stdout.rstrip().splitlines()[-1] == f"report: {tmp_path / 'r3' / INDEX}"
    assert "\033[" not in r.stdout
    assert_images_exist(tmp_path / "r3" / INDEX)


class _Tty(io.StringIO):
    def isatty(self):
        return True


def typed(document: dict):
    """The writers read the typed result (the one reader loads a document back)."""
    from grader.result import SubmissionResult

    return SubmissionResult.from_json(document)


def _doc():
    scene = {"name": "s", "passed": False, "ssim": 0.5, "points": 0.0, "max_points": 1.0, "message": "too dark",
             "failing_fraction": 0.2, "hidden": False}
    hidden = dict(scene, name="secret", ssim=0.123456, message="secret message", hidden=True)
    return {"renderer": "r", "assignments": [{
        "name": "phong", "passed": False, "status": "compile_error", "score": 0.0, "max_score": 2.0,
        "errors": ["phong/shader.frag:7: `x' undeclared"], "warnings": [],
        "diagnostics": [{"file": "phong/shader.frag", "line": 7, "column": 3, "severity": "error",
                         "message": "`x' undeclared"}], "scenes": [scene, hidden],
        # where the error is, stored beside its text (the reader matches no text against diagnostics)
        "located": {"errors": [{"file": "phong/shader.frag", "line": 7, "column": 3, "severity": "error",
                                "message": "`x' undeclared"}], "warnings": None}}]}


def test_terminal_view(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    out = _Tty()
    print_table(typed(_doc()), out, report=Path("/x/index.html"))
    text = out.getvalue()
    assert "\033[31m" in text  # colour on a terminal
    assert "phong/shader.frag:7:3: `x' undeclared" in text  # file:line:column
    assert "0.1235" not in text and "secret message" not in text  # hidden: name and outcome only
    assert re.search(r"secret\s+fail \(hidden\)", re.sub(r"\033\[\d+m", "", text))
    assert text.rstrip().endswith("/x/index.html\033[0m")
    monkeypatch.setenv("NO_COLOR", "1")
    out = _Tty()
    print_table(typed(_doc()), out)
    assert "\033[" not in out.getvalue() and "report:" not in out.getvalue()
    plain = io.StringIO()
    monkeypatch.delenv("NO_COLOR")
    print_table(typed(_doc()), plain)
    assert "\033[" not in plain.getvalue()  # not a terminal: plain text


def test_ungraded_and_partial_scenes_on_the_page(tmp_path):
    doc = _doc()
    doc["assignments"][0]["scenes"][1].update(graded=False, passed=False)
    doc["assignments"][0]["scenes"][0].update(points=0.5)
    html = write_report(tmp_path / "r", typed(doc), COURSE).read_text()
    assert "not graded" in html and "partial credit" in html
    assert "secret message" not in html and "0.1235" not in html


def test_heat_scale_hits_its_stops():
    assert np.array_equal(heat_colour(np.array([0, 1, 3, 255])), HEAT_STOPS[[0, 1, 2, 8]].astype(np.uint8))
    assert tuple(NONFINITE) not in {tuple(c) for c in heat_colour(np.arange(256))}


def test_the_scene_block_shows_reasons_tests_and_hint_each_once():
    from grader.report.page import scene_block
    from grader.result import AssignmentResult, Hint, Reason, SceneResult, Status

    t = "A point light: shows v."
    scene = SceneResult("s", 2.0, (256, 256), tests=t, ssim=0.95, failing_fraction=0.024,
                        reasons=[Reason.gate(0.024, 0.01)],
                        hint=Hint("mistake", "pow_of_negative", "looks like pow() of a negative base", 0.0, 0.3))
    assert scene.message == (f"2.4 % of the object's pixels differ from the reference (allowed 1.0 %). This scene "
                             f"tests: {t} Hint: the render looks like pow() of a negative base.")
    html = scene_block(AssignmentResult("phong", Status.FAILED, 2.0, [scene]), scene, {})
    assert html.count("A point light: shows v.") == 1 and "This scene tests" not in html
    assert "2.4 % of the object&#x27;s pixels differ" in html
    assert html.count("Hint: the render looks like pow() of a negative base.") == 1


def test_terminal_says_a_shared_hint_once_naming_its_scenes():
    """Several scenes with the same known-mistake hint: one line naming them; a hint of its own stays inline.
    The hint is the scene's own field, and its margins are never printed."""
    from grader.result import AssignmentResult, Hint, Reason, SceneResult, Status, SubmissionResult

    def scene(name, hint, fraction):
        return SceneResult(name, 1.0, (256, 256), ssim=0.8, failing_fraction=0.4, points=0.0,
                           reasons=[Reason.gate(0.4, 0.01)],
                           hint=Hint("mistake", "case", hint, fraction, 0.5) if hint else None)

    shared = "looks like the light was left in world space"
    result = SubmissionResult("v", "r", assignments=[AssignmentResult("blinn_phong", Status.FAILED, 3.0, [
        scene("a", shared, 0.01), scene("b", shared, 0.02), scene("c", "looks like v is a constant", 0.03)])])
    assert result.assignments[0].scenes[0].to_json()["hint"]["matched_fraction"] == 0.01
    out = io.StringIO()
    print_table(result, out)
    text = out.getvalue()
    assert text.count(shared) == 1
    assert f"blinn_phong: Hint for a, b: the render {shared}." in text
    assert "blinn_phong/c:" in text and "Hint: the render looks like v is a constant." in text
    assert "Hint: the render looks like the light" not in text  # not repeated inline
    assert "% of its pixels differ from that known" not in text


def test_a_warning_line_is_marked_as_a_warning_not_an_error():
    from grader.report.page import source_block

    lines = ["#version 330 core", "void main()", "{", "    gl_FragColor = vec4(1.0);", "}"]
    warn = {"file": "shader.frag", "line": 4, "column": None, "severity": "warning",
            "message": "portability: gl_FragColor is deprecated"}
    html = source_block("shader.frag", lines, [warn], "blinn_phong")
    assert '<tr class="hl warn"' in html and '<tr class="note warn">' in html and "warning: portability" in html
    error = dict(warn, severity="error", message="boom")
    html = source_block("shader.frag", lines, [warn, error], "blinn_phong")
    assert '<tr class="hl" ' in html  # an error on the line: the line is an error's


def test_quick_png_is_a_lossless_png():
    from grader.images import quick_png_bytes

    rng = np.random.default_rng(7)
    for shape in ((256, 256, 3), (1, 1, 3), (3, 7, 3), (211, 200, 3)):
        a = rng.integers(0, 256, shape).astype(np.uint8)
        with Image.open(io.BytesIO(quick_png_bytes(a))) as im:
            assert im.format == "PNG" and im.mode == "RGB" and np.array_equal(np.asarray(im), a)


def test_the_panels_are_the_pixels_they_were():
    """codes() and the table-driven heat map give what to_u8 and heat_colour give, on a quantised image."""
    from grader.compare import quantize
    from grader.images import to_u8
    from grader.report.panels import BACKGROUND, HEAT_TABLE, codes, heat_map

    rng = np.random.default_rng(3)
    image = quantize(rng.uniform(-0.2, 1.2, (32, 32, 3)).astype(np.float32))
    reference = quantize(rng.uniform(0, 1, (32, 32, 3)).astype(np.float32))
    raw = image.copy()
    raw[0, 0] = np.nan
    assert np.array_equal(codes(image), to_u8(image)) and np.array_equal(codes(raw), to_u8(raw))
    assert np.array_equal(HEAT_TABLE, heat_colour(np.arange(256)))
    cover = rng.uniform(size=(32, 32)) < 0.5
    none = np.zeros((32, 32), bool)
    heat, largest = heat_map(image, reference, cover, none, none)
    units = np.abs(to_u8(image).astype(int) - to_u8(reference).astype(int)).max(axis=2)
    assert np.array_equal(heat[cover], heat_colour(units)[cover]) and (heat[~cover] == BACKGROUND).all()
    assert largest == units[cover].max()


def test_under_watch_only_changed_panels_are_written_under_new_names(tmp_path, worker, write_submission):
    """grader watch's PanelStore: the second write of the same result encodes nothing; another render
    gives the changed panels new names (its reference keeps its file) and removes the old ones."""
    from grader.report import PanelStore

    vert, frag = solution("blinn_phong")
    wrong = frag.replace("pow(max(dot(n, h), 0.0), shininess)", "pow(dot(n, h), shininess)")
    first = graded(worker, write_submission({"blinn_phong": (vert, frag)}), "blinn_phong")
    second = graded(worker, write_submission({"blinn_phong": (vert, wrong)}, tmp_path / "second"), "blinn_phong")
    folder, store = tmp_path / "watched", PanelStore()
    write_report(folder, first.result, COURSE, first.images, store=store)
    before = {p.name: p.stat().st_mtime_ns for p in folder.glob("*.png")}
    assert store.encoded == len(before) > 0
    assert all(re.fullmatch(r"blinn_phong\.[A-Za-z0-9_]+\.[0-9a-f]{16}\.[a-z]+\.png", n) for n in before), before
    write_report(folder, first.result, COURSE, first.images, store=store)
    assert store.encoded == 0 and {p.name: p.stat().st_mtime_ns for p in folder.glob("*.png")} == before
    index = write_report(folder, second.result, COURSE, second.images, store=store)
    after = {p.name for p in folder.glob("*.png")}
    page, _ = assert_images_exist(index)
    assert set(page.images) == after  # the old run's panels are gone, every panel the page names is there
    kept = after & set(before)
    assert kept and all(n.endswith(".reference.png") for n in kept)  # the references, unchanged
    assert store.encoded == len(after - set(before))
    # the one-off report keeps its documented names
    plain = write_report(tmp_path / "plain", second.result, COURSE, second.images)
    assert (plain.parent / "blinn_phong.rotated_camera.gate.png").is_file()


def test_scene_images_cross_the_pipe_compactly_and_unchanged():
    """SceneImages pickle as 8-bit codes and bits (the worker's pipe under --report) and come back equal,
    dtype and all; an image that is not exactly codes / 255 (NaN, an unquantised value) goes as it is."""
    import pickle

    from grader.compare import quantize
    from grader.grading import SceneImages

    rng = np.random.default_rng(5)
    image = quantize(rng.uniform(-0.1, 1.1, (64, 48, 3)).astype(np.float32))
    odd = image.copy()
    odd[1, 2, 0] = np.float32(0.5)  # not k/255
    nan = image.copy()
    nan[3, 3, 1] = np.nan
    masks = [rng.uniform(size=(64, 48)) < p for p in (0.5, 0.4, 0.1, 0.01)]
    for picture in (image, odd, nan):
        kept = SceneImages(picture, quantize(rng.uniform(0, 1, (64, 48, 3)).astype(np.float32)), *masks)
        data = pickle.dumps(kept, protocol=pickle.HIGHEST_PROTOCOL)
        back = pickle.loads(data)
        for name in ("image", "reference", "coverage", "reference_coverage", "failing", "nonfinite"):
            a, b = getattr(kept, name), getattr(back, name)
            assert a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=True), name
        if picture is image:
            assert len(data) < 0.3 * sum(getattr(kept, n).nbytes for n in vars(kept))
