"""GLSL ES 1.00 (WebGL 1) and GLSL 1.10/1.20: the context each needs, gl_FragColor read back, the student's
own lines, the fixed-function state refused, portability warnings.

The example courses examples/webgl1_course/ and examples/legacy_course/ are graded end to end by
tests/test_courses.py; this file checks the mechanism beneath them, through the session's worker.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from conftest import COURSE, ROOT, lay_out
from grader import cli, runner
from grader.course import Course
from grader.result import Status

WEBGL1 = Course(ROOT / "examples" / "webgl1_course")
LEGACY = Course(ROOT / "examples" / "legacy_course")

# GLSL 1.20 in the legacy course's names, its colour handed on both ways: a varying of its own and the
# built-in gl_FrontColor, whose value a compatibility context clamps to [0, 1] per vertex (a core one has
# no such rule). The colours reach 3 at the vertices, so the two differ wherever they exceed 1.
CLAMP_VERT = """#version 120
attribute vec3 vertexPosition;
uniform mat4 modelViewMatrix, projectionMatrix;
varying vec4 mine;
void main()
{
    mine = vec4(abs(vertexPosition) * 3.0, 1.0);
    gl_FrontColor = mine;
    gl_Position = projectionMatrix * modelViewMatrix * vec4(vertexPosition, 1.0);
}
"""
CLAMP_FRAG = """#version 120
varying vec4 mine;
void main() { gl_FragData[0] = FRAGMENT; }
"""


def contexts_probe(state, progress) -> dict:
    """Worker job: a core program, GLSL 1.20 programs in between, the core program again; what each context is."""
    import time

    import numpy as np

    from grader.draw import render_scene
    from grader.jobs import assignment_for, solution_program

    renderer = state.renderer
    opened_before = dict(renderer.opened)
    core_assignment = assignment_for(state, COURSE, "blinn_phong")
    core, _ = solution_program(renderer, COURSE, core_assignment)
    legacy = assignment_for(state, LEGACY, "gouraud")
    webgl1 = assignment_for(state, WEBGL1, "phong_webgl1")
    out: dict = {"opened_before": sorted(opened_before)}
    try:
        before = render_scene(renderer, core, core_assignment.scenes[0].renders[0])
        es100, _ = solution_program(renderer, WEBGL1, webgl1)  # no #version line: GLSL ES 1.00
        out["es100_profile"] = es100.owner.profile
        out["opened_after_es100"] = sorted(renderer.opened)
        frame = render_scene(renderer, es100, webgl1.scenes[0].renders[0])
        out["es100_covered"] = int(frame.coverage.sum())
        out["es100_lit"] = float(frame.color[frame.coverage].max())
        renderer.release(es100)
        t0 = time.perf_counter()
        mine = renderer.build(CLAMP_VERT, CLAMP_FRAG.replace("FRAGMENT", "mine"))
        out["first_legacy_build_s"] = time.perf_counter() - t0
        builtin = renderer.build(CLAMP_VERT, CLAMP_FRAG.replace("FRAGMENT", "gl_Color"))
        scene = legacy.scenes[0].renders[0]
        a, b = render_scene(renderer, mine, scene), render_scene(renderer, builtin, scene)
        out["legacy_profile"] = mine.owner.profile
        out["legacy_version"] = mine.owner.ctx.info["GL_VERSION"]
        out["core_version"] = renderer.ctx.info["GL_VERSION"]
        out["varying_max"] = float(a.color[a.coverage].max())
        out["front_color_max"] = float(b.color[b.coverage].max())
        out["same_coverage"] = bool(np.array_equal(a.coverage, b.coverage))
        out["opened"] = {k: round(v, 4) for k, v in renderer.opened.items()}
        for p in (mine, builtin):
            renderer.release(p)
        after = render_scene(renderer, core, core_assignment.scenes[0].renders[0])
        out["core_identical"] = bool(np.array_equal(before.color, after.color, equal_nan=True)
                                     and np.array_equal(before.coverage, after.coverage))
    finally:
        renderer.release(core)
    return out


def test_each_version_gets_the_context_it_needs(worker):
    r = worker.call(contexts_probe, timeout=120)
    assert r.status == "ok", r.detail
    v = r.value
    # GLSL ES 1.00 compiles in the core context (ARB_ES2_compatibility): no second context for it
    assert v["es100_profile"] == "core" and "compatibility" not in v["opened_after_es100"]
    assert v["es100_covered"] > 1000 and v["es100_lit"] > 0.2  # gl_FragColor was read back
    # GLSL 1.20 opens the compatibility sibling once, where it is first needed
    assert v["legacy_profile"] == "compatibility" and sorted(v["opened"]) == ["compatibility", "core"]
    assert "Compatibility Profile" in v["legacy_version"] and "Core Profile" in v["core_version"]
    # compatibility rules hold there: gl_FrontColor is clamped per vertex, a varying of one's own is not;
    # gl_FragData[0] is the colour read back
    assert v["varying_max"] > 1.5 and v["front_color_max"] <= 1.0 and v["same_coverage"]
    # and the core context's renders are the same bits after it
    assert v["core_identical"]


def builtins_probe(state, progress) -> dict:
    """Worker job: the fixed-function state linked programs read, by the driver's own active lists."""
    vert = """#version 120
attribute vec3 vertexPosition;
varying vec3 n;
void unused() { n = (gl_TextureMatrix[0] * vec4(1.0)).xyz; }
void main()
{
    n = gl_NormalMatrix * gl_Normal + gl_LightSource[0].position.xyz;
    gl_Position = ftransform() + vec4(vertexPosition, 0.0) * gl_DepthRange.near;
}
"""
    frag = "#version 120\nvarying vec3 n;\nvoid main() { gl_FragColor = vec4(n, 1.0); }\n"
    plain = "#version 120\nattribute vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n"
    out = {}
    for name, (v, f) in {"fixed": (vert, frag), "plain": (plain, frag.replace("vec4(n, 1.0)", "vec4(1.0)"))}.items():
        program = state.renderer.build(v, f)
        out[name] = list(program.builtins)
        state.renderer.release(program)
    return out


def test_the_fixed_function_state_a_program_reads_comes_from_the_driver(worker):
    r = worker.call(builtins_probe, timeout=60)
    assert r.status == "ok", r.detail
    # ftransform() reads gl_Vertex and gl_ModelViewProjectionMatrix; dead code and gl_DepthRange do not count
    assert r.value["fixed"] == ["gl_LightSource", "gl_ModelViewProjectionMatrix", "gl_Normal", "gl_NormalMatrix",
                                "gl_Vertex"]
    assert r.value["plain"] == []


def _grade(course: Course, root: Path, assignment: str, worker, vert: str, frag: str):
    folder = lay_out(root, {assignment: (vert, frag)})
    graded = runner.grade_folder(folder / assignment, assignment, runner.Options(course), worker=worker)
    (a,) = graded.result.assignments
    return a


def _solution(course: Course, assignment: str) -> tuple[str, str]:
    folder = course.solutions_dir / assignment
    return (folder / "shader.vert").read_text(), (folder / "shader.frag").read_text()


def test_fixed_function_state_in_a_students_shader_is_a_compile_error_on_its_line(tmp_path, worker):
    vert, frag = _solution(LEGACY, "gouraud")
    vert = vert.replace("vec4 p = modelViewMatrix * vec4(vertexPosition, 1.0);",
                        "vec4 p = gl_ModelViewMatrix * gl_Vertex;")
    vert = vert.replace("gl_Position = projectionMatrix * p;", "gl_Position = ftransform();")
    lines = vert.split("\n")
    at_p = 1 + next(i for i, ln in enumerate(lines) if "gl_ModelViewMatrix" in ln)
    at_ftransform = 1 + next(i for i, ln in enumerate(lines) if "ftransform" in ln)
    a = _grade(LEGACY, tmp_path / "s", "gouraud", worker, vert, frag)
    assert a.status is Status.COMPILE_ERROR and a.score == 0
    text = [e.text for e in a.errors]
    assert text == [
        f"shader.vert:{at_p}: gl_ModelViewMatrix is fixed-function state, which the grader never sets (it sets "
        f"only the assignment's interface): use the interface's `uniform mat4 modelViewMatrix;` "
        f"(model_view_matrix) instead",
        f"shader.vert:{at_p}: gl_Vertex is fixed-function state, which the grader never sets (it sets only the "
        f"assignment's interface): use the interface's `attribute vec3 vertexPosition;` (position) instead",
        f"shader.vert:{at_ftransform}: ftransform() transforms gl_Vertex by gl_ModelViewProjectionMatrix, "
        f"fixed-function state the grader never sets (it sets only the assignment's interface): write "
        f"`gl_Position = projectionMatrix * modelViewMatrix * vec4(vertexPosition, 1.0);` with the interface's "
        f"own names"], text


def test_a_solution_that_reads_fixed_function_state_is_refused_at_reference_build(tmp_path):
    home = tmp_path / "legacy"
    shutil.copytree(LEGACY.home, home, ignore=shutil.ignore_patterns("images", "mistakes"))
    vert = home / "reference" / "solutions" / "gouraud" / "shader.vert"
    text = vert.read_text().replace("vec3 n = normalize(normalMatrix * vertexNormal);",
                                    "vec3 n = normalize(gl_NormalMatrix * vertexNormal);")
    vert.write_text(text)
    line = 1 + text.split("\n").index("    vec3 n = normalize(gl_NormalMatrix * vertexNormal);")
    with pytest.raises(SystemExit) as exc:  # as a solution that does not build: status 1, the message on stderr
        cli.main(["--course", str(home), "reference", "build"])
    err = str(exc.value.code)
    assert err.startswith("grader: the reference solution for gouraud reads fixed-function state: "), err
    assert f"reference/solutions/gouraud/shader.vert:{line}: gl_NormalMatrix is fixed-function state" in err, err
    assert "use the interface's `uniform mat3 normalMatrix;` (normal_matrix) instead" in err
    assert not (home / "reference" / "images" / "gouraud").exists()


def test_a_compile_error_lands_on_the_students_own_line(tmp_path, worker):
    """WebGL 1 (no #version line: the grader prepends one) and GLSL 1.20 alike."""
    for course, assignment, stage, needle in (
            (WEBGL1, "phong_webgl1", "frag", "    vec3 normal = normalize(vTransformedNormal);"),
            (WEBGL1, "phong_webgl1", "vert", "    vTransformedNormal = uNMatrix * aVertexNormal;"),
            (LEGACY, "gouraud", "vert", "    vec3 v = normalize(-p.xyz);")):
        vert, frag = _solution(course, assignment)
        texts = {"vert": vert, "frag": frag}
        assert needle in texts[stage]
        texts[stage] = texts[stage].replace(needle, needle.replace(" = ", " = undeclared_name + "))
        line = 1 + texts[stage].split("\n").index(needle.replace(" = ", " = undeclared_name + "))
        a = _grade(course, tmp_path / f"{assignment}-{stage}", assignment, worker, texts["vert"], texts["frag"])
        assert a.status is Status.COMPILE_ERROR, a.to_json()
        assert any(e.text.startswith(f"shader.{stage}:{line}:") and "undeclared_name" in e.text
                   for e in a.errors), (line, [e.text for e in a.errors])


def test_portability_warnings_keep_working_without_a_version_line(tmp_path, worker):
    """glslang reads a WebGL 1 shader as the driver does (GLSL ES 1.00, the same #version line given), so its
    findings land on the student's lines: `1.0f` is accepted by Mesa, refused by ES 1.00 and WebGL 1 browsers."""
    vert, frag = _solution(WEBGL1, "phong_webgl1")
    needle = "    float diffuseLightWeighting = max(dot(normal, lightDirection), 0.0);"
    frag = frag.replace(needle, needle.replace("0.0)", "0.0f)"))
    line = 1 + frag.split("\n").index(needle.replace("0.0)", "0.0f)"))
    a = _grade(WEBGL1, tmp_path / "s", "phong_webgl1", worker, vert, frag)
    assert a.status is Status.PASSED, a.to_json()
    found = [w.text for w in a.warnings if "portability" in w.text]
    assert found and found[0].startswith(f"shader.frag:{line}: warning: portability:") and \
        "floating-point suffix" in found[0], found
