"""grader stress and the undefined-behaviour probe, on real renders in the sandbox worker.

The lecture's shader (tests/data/lecture_shader, a verbatim copy of its fragment shader)
passes ``grader check`` on Mesa because max() swallows the NaN of pow(negative, s); the
probe must flag it, and every reference solution must give no findings. Mutants of the
reference solution show that each kind of finding can fire.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import ASSIGNMENTS, COURSE, ROOT, SOLUTIONS, run_cli, solution
from grader import ubprobe
from grader.stress.command import stress_folder
from grader.stress.jobs import probe_build_messages

LECTURE = ROOT / "tests" / "data" / "lecture_shader"
VERT, FRAG = solution("blinn_phong")


@pytest.fixture(scope="module")
def lecture_doc(worker):
    return stress_folder(LECTURE, "blinn_phong", COURSE, worker=worker)


def _kinds(doc):
    return {f["kind"] for f in doc["findings"]}


def test_lecture_shader_is_flagged(lecture_doc):
    assert not lecture_doc["errors"]
    ub = [f for f in lecture_doc["findings"] if f["kind"] == "undefined_behaviour"]
    assert ub, lecture_doc["findings"]
    pows = [f for f in ub if f["operation"] == "pow"]
    assert pows and all(f["pixels"] > 0 for f in pows)
    assert any("x < 0" in f["message"] for f in pows)
    # ... on the lecture's specular line, named in the student's numbering
    line = next(i for i, t in enumerate((LECTURE / "shader.frag").read_text().split("\n"), 1) if "Irs = max(" in t)
    assert all(f["line"] == line and f"shader.frag:{line}" in f["message"] for f in ub)
    # the NaN it makes is swallowed by max(): the same pixels, reported as such
    assert any(f["operation"] == "max" for f in ub)
    # the assignment's own scenes already show it, not only the adversarial ones
    assert any(f["scene"] == "rotated_camera" for f in pows)
    # and on Mesa its images are finite: nothing but the probe could have found it
    assert "nonfinite" not in _kinds(lecture_doc)


def test_lecture_shader_passes_check_on_mesa(grade_folder):
    doc = grade_folder(LECTURE, "blinn_phong")
    assert doc["assignments"][0]["passed"]


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_reference_solutions_have_no_findings(worker, assignment):
    doc = stress_folder(SOLUTIONS / assignment, assignment, COURSE, worker=worker)
    assert not doc["errors"]
    assert len(doc["scenes"]) >= 60
    assert doc["findings"] == []


VARIANTS = sorted((a, v.name) for a in ASSIGNMENTS for v in COURSE.load(a).variants)


@pytest.mark.parametrize("assignment, variant", VARIANTS, ids=lambda x: str(x))
def test_accepted_variants_have_no_findings(worker, assignment, variant, tmp_path):
    """An accepted variant is a reference too: it must be as robust as the model solution."""
    folder = tmp_path / assignment
    folder.mkdir()
    own = SOLUTIONS / assignment / "variants" / variant
    for name in ("shader.vert", "shader.frag"):
        (folder / name).write_bytes(((own / name) if (own / name).is_file() else SOLUTIONS / assignment / name)
                                    .read_bytes())
    doc = stress_folder(folder, assignment, COURSE, worker=worker)
    assert not doc["errors"] and len(doc["scenes"]) >= 60
    assert doc["findings"] == []


def _mutant(tmp_path, name, *replacements):
    frag = FRAG
    for old, new in replacements:
        assert old in frag
        frag = frag.replace(old, new)
    folder = tmp_path / name
    folder.mkdir()
    (folder / "shader.vert").write_text(VERT)
    (folder / "shader.frag").write_text(frag)
    return folder


MUTANTS = {
    # unclamped pow base: NaN on the dark side, not swallowed
    "nonfinite": [("pow(max(dot(n, h), 0.0), shininess)", "pow(dot(n, h), shininess)")],
    # diffuse without max(): negative light, hidden by clamping
    "out_of_range": [("max(Kd * dot(l, n) * Id, 0.0)", "Kd * dot(l, n) * Id")],
    # inverse-square attenuation the lighting model does not have: depends on the scene's scale
    "scale_dependence": [("vec4 diffuse  = max(", "float att = lpos.w == 0.0 ? 1.0 : 4.0 / dot(lpos.xyz - epos, "
                                                  "lpos.xyz - epos);\n    vec4 diffuse  = att * max(")],
    # a colour that hangs on fract() of a uniform: jumps under a 1e-5 change of shininess
    "discontinuity": [("fragColor = vec4(", "fragColor = vec4(0.3 * step(0.5, fract(shininess * 1000.0)) + ")],
}


@pytest.mark.parametrize("kind", MUTANTS)
def test_each_kind_of_finding_fires(worker, tmp_path, kind):
    doc = stress_folder(_mutant(tmp_path, kind, *MUTANTS[kind]), "blinn_phong", COURSE, worker=worker)
    assert kind in _kinds(doc), doc["findings"][:5]
    f = next(f for f in doc["findings"] if f["kind"] == kind)
    assert f["pixels"] > 0 and f["scene"] and f["message"]


def test_check_fails_a_scene_with_nan_pixels(grade_folder, tmp_path):
    """grader check: NaN on part of the object fails the scene and says how many pixels."""
    folder = _mutant(tmp_path, "nan", *MUTANTS["nonfinite"])
    a = grade_folder(folder, "blinn_phong")["assignments"][0]
    assert not a["passed"]
    bad = [s for s in a["scenes"] if s["nonfinite_pixels"]]
    assert bad
    for s in bad:
        assert not s["passed"] and s["points"] == 0
        assert f"{s['nonfinite_pixels']} pixel" in s["message"] and "NaN" in s["message"]
    # the lit side is finite: only part of the object is NaN
    assert all(s["nonfinite_pixels"] < 0.5 * s["resolution"][0] * s["resolution"][1] for s in bad)


# --------------------------------------------------------------------------- the rewriter

def test_rewriter_keeps_comments_strings_and_members():
    src = ('#version 330 core\n// pow(x, 2) in a comment\n/* normalize(v) */\nstruct S { float max; };\n'
           'void main() { float a = pow(2.0, 3.0); S s; s.max = max (a, 1.0); }\n')
    out = ubprobe.rewrite_calls(src)
    assert "// pow(x, 2) in a comment" in out and "/* normalize(v) */" in out
    assert "_ub_pow(5, 2.0, 3.0)" in out and "_ub_max (5, a, 1.0)" in out  # with the call site's line
    assert "s.max =" in out and "float max;" in out
    assert "void _ub_student_main()" in out
    assert ubprobe.tokens(src) and "".join(t for _, t in ubprobe.tokens(src)) == src


def test_fragment_output_is_found():
    assert ubprobe.fragment_output("layout(location = 0) out vec4 colour;\nvoid f(out vec4 x) {}") == ("vec4", "colour")
    with pytest.raises(ubprobe.ProbeError):
        ubprobe.fragment_output("void main() {}")


def test_probe_keeps_the_students_line_numbers(worker):
    frag = FRAG.replace("vec3 v = normalize(-epos);", "vec3 v = normalize(-epos)")  # missing ';'
    line = next(i for i, t in enumerate(frag.split("\n"), 1) if "normalize(-epos)" in t)
    result = worker.call(probe_build_messages, vertex=VERT, fragment=frag)
    assert result.status == "ok"
    lines = {d.line for d in result.value if d.severity == "error"}
    assert lines and lines <= {line, line + 1}, (line, result.value)
    ok = worker.call(probe_build_messages, vertex=VERT, fragment=FRAG)
    assert ok.value == []


def test_decode_counts_each_operation():
    S, B = ubprobe.SENTINEL, ubprobe.SITE_BASE
    color = np.zeros((4, 4, 3), np.float32)
    # pow(x < 0) first on line 5, then max() swallowing its NaN on line 6
    color[0, :2] = (S, (1 | 8) + 64 * (6 * 8 + 3), B - (5 * 64 + 0))
    color[1, 0] = (S, 4 + 64 * (9 * 8 + 2), B - (9 * 64 + 2))  # normalize(0) on line 9 only
    color[2, 0] = (S, 4, 0.0)  # not the sentinel
    hits = {h.flag: h for h in ubprobe.decode(color, np.ones((4, 4), bool))}
    assert {f: h.pixels for f, h in hits.items()} == {1: 2, 8: 2, 4: 1}
    assert hits[1].lines == ((5, 2),) and hits[8].lines == ((6, 2),) and hits[4].lines == ((9, 1),)


# --------------------------------------------------------------------------- the verb

def test_cli_exit_status_and_json(tmp_path):
    """Exit 1 with findings (exit 0 for a clean solution: the in-process test above), 2 when nothing ran."""
    out = tmp_path / "findings.json"
    proc = run_cli("stress", LECTURE, "--assignment", "blinn_phong", "--json", out, timeout=120)
    assert proc.returncode == 1, proc.stderr
    doc = json.loads(out.read_text())
    assert doc["findings"] and {"scene", "kind", "message"} <= set(doc["findings"][0])
    missing = run_cli("stress", tmp_path / "nowhere", "--assignment", "phong", timeout=60)
    assert missing.returncode == 2 and "no such folder" in missing.stdout + missing.stderr
    assert "Traceback" not in missing.stdout + missing.stderr


def test_nothing_runs_for_a_program_that_does_not_build(worker, tmp_path):
    folder = _mutant(tmp_path, "broken", ("void main()", "void main("))
    doc = stress_folder(folder, "blinn_phong", COURSE, worker=worker)
    assert doc["errors"] and not doc["scenes"]
    from grader.stress.command import exit_status

    assert exit_status(doc) == 2


def test_probe_sees_every_operation(worker, tmp_path):
    """normalize(0), and NaN swallowed by min() and clamp(): each reported by name, with pixels."""
    folder = _mutant(tmp_path, "ops", ("vec4 ambient", "float bad = sqrt(dot(l, n));  // NaN on the dark side\n"
                                                       "    vec3 zero = normalize(l - l);\n"
                                                       "    float extra = min(bad, 1.0) + clamp(bad, 0.0, 1.0);\n"
                                                       "    vec4 ambient"),
                     ("fragColor = vec4(", "fragColor = vec4(0.0 * (zero.x + extra) + "))
    doc = stress_folder(folder, "blinn_phong", COURSE, worker=worker)
    ops = {f["operation"] for f in doc["findings"] if f["kind"] == "undefined_behaviour"}
    assert {"normalize", "min", "clamp"} <= ops, ops
    zero = [f for f in doc["findings"] if f.get("operation") == "normalize" and f["scene"] == "rotated_camera"]
    assert zero and zero[0]["pixels"] > 1000  # every pixel of the object
    frag = (folder / "shader.frag").read_text().split("\n")
    assert zero[0]["line"] == next(i for i, t in enumerate(frag, 1) if "normalize(l - l)" in t)


def test_probe_keeps_extension_directives_first(worker):
    extension = "#extension GL_ARB_shading_language_420pack : enable\n"
    frag = FRAG.replace("#version 330 core\n", "#version 330 core\n" + extension)
    probed = ubprobe.instrument(frag)
    assert probed.index("#extension") < probed.index("_ub_flags")
    frag = frag.replace("vec3 v = normalize(-epos);", "vec3 v = normalize(-epos)")
    line = next(i for i, t in enumerate(frag.split("\n"), 1) if "normalize(-epos)" in t)
    result = worker.call(probe_build_messages, vertex=VERT, fragment=frag)
    lines = {d.line for d in result.value if d.severity == "error"}
    assert lines and lines <= {line, line + 1}, result.value


def test_light_opposite_the_viewer_gives_h_of_zero(worker, tmp_path):
    """With v taken as (0, 0, 1) (a corpus mistake), the opposite light makes l + v exactly 0."""
    folder = _mutant(tmp_path, "v_constant", ("vec3 v = normalize(-epos);", "vec3 v = vec3(0.0, 0.0, 1.0);"))
    doc = stress_folder(folder, "blinn_phong", COURSE, worker=worker)
    zero = [f for f in doc["findings"] if f.get("operation") == "normalize"]
    assert zero and all(f["scene"].endswith("/light_opposite_viewer") for f in zero)
    line = next(i for i, t in enumerate((folder / "shader.frag").read_text().split("\n"), 1) if "normalize(l + v)" in t)
    assert zero[0]["line"] == line


def test_hostile_submission_is_stopped(worker, tmp_path):
    """stress runs the student's program in the same sandbox: a preprocessor hang is a timeout, exit 2."""
    from test_hostile import macro_bomb

    from grader.stress.command import exit_status

    folder = _mutant(tmp_path, "bomb")
    (folder / "shader.frag").write_text(macro_bomb())
    doc = stress_folder(folder, "blinn_phong", COURSE, timeout=3, worker=worker)
    assert exit_status(doc) == 2 and not doc["findings"]
    assert "timed out after 3 s" in doc["errors"][0] and "Traceback" not in json.dumps(doc)
