"""The grading engine end to end, with real renders (issue 2)."""

from __future__ import annotations

import re

import pytest

from conftest import ASSIGNMENTS, COURSE, ROOT, solution

from grader.handout import render_handout


def _mutate(text: str, old: str, new: str) -> str:
    assert old in text, f"mutation anchor {old!r} not in the solution"
    return text.replace(old, new)


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_reference_solution_passes_every_scene(grade_folder, write_submission, assignment):
    doc = grade_folder(write_submission({assignment: solution(assignment)}))
    [a] = doc["assignments"]
    assert a["status"] == "passed", a
    assert a["errors"] == [] and a["warnings"] == []
    assert a["score"] == a["max_score"] > 0
    assert len(a["scenes"]) >= 5
    for s in a["scenes"]:
        assert s["passed"] and s["ssim"] > 0.999 and s["failing_fraction"] == 0.0, s


# Three or more typical mistakes per assignment, each a one-line change of the solution.
FRAG_LIGHT_WORLD = ("vec4 lpos = view_matrix * light_position;", "vec4 lpos = light_position;")
FRAG_NO_RENORMALISE = ("vec3 n = normalize(enorm);", "vec3 n = enorm;")
VERT_NO_NORMAL_MATRIX = ("transpose(inverse(mat3(model_view))) * normal", "mat3(model_view) * normal")
MISTAKES = {
    "blinn_phong": [
        ("frag", *FRAG_LIGHT_WORLD), ("frag", *FRAG_NO_RENORMALISE), ("vert", *VERT_NO_NORMAL_MATRIX),
        ("frag", "pow(max(dot(n, h), 0.0), shininess)", "pow(max(dot(reflect(-l, n), v), 0.0), shininess)"),
        ("frag", "vec4 ambient  = Ka * Ia;", "vec4 ambient  = Kd * Ia;"),
    ],
    "phong": [
        ("frag", *FRAG_LIGHT_WORLD), ("frag", *FRAG_NO_RENORMALISE), ("vert", *VERT_NO_NORMAL_MATRIX),
        ("frag", "vec3 r = reflect(-l, n);", "vec3 r = reflect(l, n);"),
        ("frag", "pow(max(dot(r, v), 0.0), shininess)", "pow(max(dot(n, normalize(l + v)), 0.0), shininess)"),
    ],
    "cel": [
        ("frag", *FRAG_LIGHT_WORLD), ("frag", *FRAG_NO_RENORMALISE),
        ("frag", "floor(max(dot(l, n), 0.0) * levels)", "round(max(dot(l, n), 0.0) * levels)"),
        ("frag", "step(0.5, pow(max(dot(n, h), 0.0), shininess))", "pow(max(dot(n, h), 0.0), shininess)"),
        ("frag", "float levels = float(cel_levels);", "float levels = float(cel_levels + 1);"),
    ],
    "multi_light": [
        ("frag", "vec4 lpos = view_matrix * light_position[i];", "vec4 lpos = light_position[i];"),
        ("frag", "i < num_lights && i < MAX_LIGHTS", "i < 1"),
        ("frag", "(Ka * Ia[i]).rgb", "(Ka * Ia[0]).rgb"),
        ("frag", "i < num_lights && i < MAX_LIGHTS", "i < MAX_LIGHTS"),
    ],
}


@pytest.mark.parametrize("assignment,stage,old,new",
                         [(a, *m) for a, ms in MISTAKES.items() for m in ms],
                         ids=[f"{a}:{m[2][:40]}" for a, ms in MISTAKES.items() for m in ms])
def test_typical_mistake_fails(grade_folder, write_submission, assignment, stage, old, new):
    vert, frag = solution(assignment)
    if stage == "vert":
        vert = _mutate(vert, old, new)
    else:
        frag = _mutate(frag, old, new)
    doc = grade_folder(write_submission({assignment: (vert, frag)}))
    [a] = doc["assignments"]
    assert a["status"] == "failed" and not a["passed"]
    assert a["errors"] == []  # a wrong image is not an error
    assert a["score"] < a["max_score"]
    failed = [s for s in a["scenes"] if not s["passed"]]
    assert failed and all("This scene tests:" in s["message"] for s in failed)


def test_removed_uniforms_and_shrunk_arrays_are_tolerated(grade_folder, write_submission):
    # diffuse only: Ks, Is, shininess, Ia, Ka are removed by the compiler
    vert, _ = solution("blinn_phong")
    frag = """#version 330 core
in vec3 epos; in vec3 enorm; out vec4 c;
uniform mat4 view_matrix; uniform vec4 light_position, Ia, Id, Is, Ka, Kd, Ks; uniform float shininess;
void main() { vec3 l = normalize((view_matrix * light_position).xyz); c = vec4((Kd * Id).rgb * max(dot(normalize(enorm), l), 0.0), 1.0); }
"""
    # multi_light using only elements 0 and 2 of the arrays: moderngl reports array_length 3
    mvert, _ = solution("multi_light")
    mfrag = """#version 330 core
#define MAX_LIGHTS 8
in vec3 epos; in vec3 enorm; out vec4 c;
uniform mat4 view_matrix; uniform int num_lights;
uniform vec4 light_position[MAX_LIGHTS], Ia[MAX_LIGHTS], Id[MAX_LIGHTS], Is[MAX_LIGHTS];
uniform vec4 Ka, Kd, Ks; uniform float shininess;
void main() { c = vec4((Ka * (Ia[0] + Ia[2])).rgb + 0.1 * light_position[2].xyz, 1.0); }
"""
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag), "multi_light": (mvert, mfrag)}))
    for a in doc["assignments"]:
        assert a["status"] == "failed", a  # graded (wrong images), not an error
        assert a["errors"] == [], a["errors"]
        assert all(s["ssim"] is not None for s in a["scenes"])


def test_compile_error_is_reported_on_the_students_line(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    lines = frag.split("\n")
    target = next(i for i, ln in enumerate(lines) if "vec3 h = normalize(l + v);" in ln)
    lines[target] = lines[target].replace("normalize(l + v)", "normalise(l + v)")  # British spelling: undeclared
    doc = grade_folder(write_submission({"blinn_phong": (vert, "\n".join(lines))}))
    [a] = doc["assignments"]
    assert a["status"] == "compile_error"
    assert any(re.match(rf"blinn_phong/shader\.frag:{target + 1}: .*normalise", e) for e in a["errors"]), a["errors"]
    d = [d for d in a["diagnostics"] if d["line"] == target + 1]
    assert d and d[0]["file"] == "blinn_phong/shader.frag"
    assert all(s["ssim"] is None and s["points"] == 0 for s in a["scenes"])


def test_vertex_shader_error_names_the_vertex_file(grade_folder, write_submission):
    vert, frag = solution("phong")
    vert = vert.replace("epos = p.xyz;", "epos = p.xyzw;")
    line = vert.split("\n").index("    epos = p.xyzw;") + 1
    doc = grade_folder(write_submission({"phong": (vert, frag)}))
    [a] = doc["assignments"]
    assert a["status"] == "compile_error"
    assert any(e.startswith(f"phong/shader.vert:{line}:") for e in a["errors"]), a["errors"]


def test_missing_semicolon_points_at_the_line_that_lacks_it(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    frag = frag.replace("vec3 v = normalize(-epos);", "vec3 v = normalize(-epos)")
    line = next(i for i, ln in enumerate(frag.split("\n"), 1) if "vec3 v = normalize(-epos)" in ln)
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag)}))
    [a] = doc["assignments"]
    assert any(f"missing at the end of line {line}" in e for e in a["errors"]), a["errors"]
    # the driver names the next line; the line that lacks it is a field of the diagnostic
    assert [(d["line"], d.get("related_line")) for d in a["diagnostics"]] == [(line + 1, line)]


def test_a_misspelt_built_in_gets_a_did_you_mean(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    frag = frag.replace("vec3 n = normalize(enorm);", "vec3 n = normalise(enorm);")
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag)}))
    [a] = doc["assignments"]
    assert any("normalise" in e and "(did you mean 'normalize'?)" in e for e in a["errors"]), a["errors"]


def test_wrong_uniform_type_names_the_uniform_and_the_expected_type(grade_folder, write_submission):
    vert, frag = solution("blinn_phong")
    frag = frag.replace("uniform float shininess;", "uniform int shininess;").replace(
        "pow(max(dot(n, h), 0.0), shininess)", "pow(max(dot(n, h), 0.0), float(shininess))")
    doc = grade_folder(write_submission({"blinn_phong": (vert, frag)}))
    [a] = doc["assignments"]
    assert a["status"] == "compile_error"
    assert any("'shininess'" in e and "int" in e and "float" in e for e in a["errors"]), a["errors"]


def test_missing_file_is_a_graded_failure(grade_folder, write_submission):
    vert, _ = solution("cel")
    doc = grade_folder(write_submission({"cel": (vert, None)}))
    [a] = doc["assignments"]
    assert a["status"] == "missing" and a["score"] == 0
    assert any("cel/shader.frag: missing" in e for e in a["errors"])


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_template_compiles_renders_and_fails_cleanly(grade_folder, assignment):
    doc = grade_folder(ROOT / "student_template", assignment)
    [a] = doc["assignments"]
    assert a["status"] == "failed", a
    assert a["errors"] == [] and a["warnings"] == [], (a["errors"], a["warnings"])
    assert all(s["ssim"] is not None for s in a["scenes"])
    assert a["score"] < a["max_score"]


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_handout_is_generated_from_the_yaml(assignment):
    a = COURSE.load(assignment)
    stored = (ROOT / "assignments" / f"{assignment}.md").read_text()
    assert stored == render_handout(a), "run 'grader reference build' to regenerate the handout"
    # every uniform the grader binds is listed (the lecture's names; pbr's material has no shininess)
    names = {d.name for d in a.interface.declarations}
    assert {"model_matrix", "light_position"} <= names
    for name in names:
        assert f"`{name}`" in stored, name


def test_shift_of_half_a_pixel_passes_while_a_small_shininess_mistake_fails():
    """The measured reason for the gate (NOTES.md): SSIM alone would rank these the wrong way round."""
    import numpy as np

    from dataclasses import replace

    from grader import compare as cmp
    from grader.jobs import render_with_solution, renderer_info
    from grader.rule import Rule
    from grader.sandbox import inline_state, run_inline

    def render(scene, jitter_px=0.0, shininess_factor=1.0):
        s = replace(scene, material=replace(scene.material, shininess=scene.material.shininess * shininess_factor))
        if jitter_px:
            p = s.projection_matrix.copy()
            p[0, 2] += 2 * jitter_px / s.resolution[0]
            s.__dict__["projection_matrix"] = p
        image, coverage, _, problems = render_with_solution(state.renderer, COURSE, s, assignment)
        assert problems == []
        return image, coverage

    assert run_inline(renderer_info)
    state = inline_state()
    assignment = COURSE.load("blinn_phong")
    scene = assignment.scene("rotated_camera")
    ref, ref_cov = render(scene)
    shifted, shifted_cov = render(scene, jitter_px=0.5)
    wrong, wrong_cov = render(scene, shininess_factor=0.75)
    r_shift = cmp.compare(shifted, shifted_cov, ref, ref_cov, scene.thresholds)
    r_wrong = cmp.compare(wrong, wrong_cov, ref, ref_cov, scene.thresholds)
    rule = Rule.of(scene)
    assert rule.passes(r_shift) and not rule.passes(r_wrong)
    assert np.isfinite([r_shift.ssim, r_wrong.ssim]).all()
