"""The open interface: a course declares its own GLSL names, versions and types, and is graded right.

A course folder is written here from scratch, with names and a GLSL version the shipped
course never uses (GLSL ES 3.00, an array of structs, ivec2, bool, mat3, a per-scene int),
and every verb runs on it through GRADER_HOME, as an instructor of another course would.
"""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest

from conftest import course_env, run_cli
from grader.course.parse import parse_assignment
from grader.course.yamlcheck import SceneError

YAML = textwrap.dedent("""\
    assignment: toon
    title: Banded diffuse under several directional lights
    interface:
      glsl: ["300 es"]
      attributes: {a_pos: position, a_nrm: normal}
      uniforms:
        u_mvp: {type: mat4, value: model_view_projection_matrix}
        u_nmat: {type: mat3, value: normal_matrix}
        "u_lights[i].dir": {type: vec3, count: 3, value: "lights[i].position_eye"}
        "u_lights[i].col": {type: vec3, count: 3, value: "lights[i].Id"}
        u_count: {type: int, value: num_lights}
        u_bands: {type: int, value: uniforms.bands}
        u_two_sided: {type: bool, value: uniforms.two_sided}
        u_offset: {type: ivec2, value: uniforms.offset}
        u_tint: {type: vec3, value: material.Kd}
      unused_light: {position: [0.0, 0.0, 1.0, 0.0], Id: [1.0, 0.0, 1.0]}
    defaults:
      resolution: [96, 96]
      camera: {eye: [1.2, 1.4, 3.2]}
      uniforms: {bands: 4, two_sided: false, offset: [3, 2]}
    scenes:
      - name: two_lights
        mesh: {kind: torus}
        model: {scale: [1.3, 0.6, 1.0]}
        lights:
          - {position: [1.0, 1.0, 1.0, 0.0], Id: [0.6, 0.5, 0.3]}
          - {position: [-1.0, 0.3, 0.6, 0.0], Id: [0.2, 0.3, 0.6]}
        material: {Kd: [0.9, 0.8, 0.7]}
      - name: one_light_three_bands
        mesh: {kind: uv_sphere, stacks: 24, slices: 48}
        light: {position: [0.4, 1.0, 0.8, 0.0], Id: [0.9, 0.9, 0.9]}
        material: {Kd: [0.5, 0.7, 0.9]}
        uniforms: {bands: 3, two_sided: false, offset: [3, 2]}
    """)

VERT = textwrap.dedent("""\
    #version 300 es
    in vec3 a_pos;
    in vec3 a_nrm;
    uniform mat4 u_mvp;
    uniform mat3 u_nmat;
    out vec3 v_n;
    void main() { v_n = u_nmat * a_nrm; gl_Position = u_mvp * vec4(a_pos, 1.0); }
    """)

FRAG = textwrap.dedent("""\
    #version 300 es
    precision mediump float;
    struct L { vec3 dir; vec3 col; };
    uniform L u_lights[3];
    uniform int u_count;
    uniform int u_bands;
    uniform bool u_two_sided;
    uniform ivec2 u_offset;
    uniform vec3 u_tint;
    in vec3 v_n;
    out vec4 o;
    void main() {
        vec3 n = normalize(v_n);
        vec3 c = vec3(0.0);
        for (int i = 0; i < 3; ++i) {
            if (i >= u_count) break;
            float d = dot(n, normalize(u_lights[i].dir));
            d = u_two_sided ? abs(d) : max(d, 0.0);
            float b = float(u_bands);
            c += u_lights[i].col * min(floor(d * b), b - 1.0) / (b - 1.0);
        }
        o = vec4(c * u_tint * float(u_offset.x - u_offset.y), 1.0);
    }
    """)


def _course(root: Path, yaml=YAML, vert=VERT, frag=FRAG) -> Path:
    (root / "assignments").mkdir(parents=True)
    (root / "assignments" / "toon.yaml").write_text(yaml)
    sol = root / "reference" / "solutions" / "toon"
    sol.mkdir(parents=True)
    (sol / "shader.vert").write_text(vert)
    (sol / "shader.frag").write_text(frag)
    return root



def _submission(root: Path, vert: str, frag: str) -> Path:
    (root / "toon").mkdir(parents=True)
    (root / "toon" / "shader.vert").write_text(vert)
    (root / "toon" / "shader.frag").write_text(frag)
    return root


def _check(course: Path, submission: Path, tmp: Path) -> tuple[int, dict]:
    out = tmp / f"{submission.name}.json"
    r = run_cli("check", submission, "--json", out, env=course_env(course))
    assert "Traceback" not in r.stderr + r.stdout, r.stderr
    return r.returncode, json.loads(out.read_text())["assignments"][0]


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    root = _course(tmp_path_factory.mktemp("course") / "toon_course")
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 0, r.stderr
    return root


def test_a_course_with_its_own_names_builds_and_its_solution_passes(course, tmp_path):
    manifest = json.loads((course / "reference" / "images" / "manifest.json").read_text())
    assert set(manifest["images"]) == {"toon/two_lights", "toon/one_light_three_bands"}
    handout = (course / "assignments" / "toon.md").read_text()
    assert "`#version 300 es`" in handout and "`in vec3 a_pos;`" in handout
    assert "`vec3 dir;` in a struct: `uniform <struct> u_lights[3];`" in handout and "| `u_offset` |" in handout
    code, doc = _check(course, _submission(tmp_path / "ok", VERT, FRAG), tmp_path)
    assert code == 0 and doc["status"] == "passed" and doc["score"] == doc["max_score"] == 2


def test_the_interface_s_values_reach_the_shader(course, tmp_path):
    # each of these ignores one declared value; each must fail
    mistakes = {
        "count_ignored": FRAG.replace("if (i >= u_count) break;", ""),  # the unused slot holds a magenta light
        "bands_ignored": FRAG.replace("float b = float(u_bands);", "float b = 4.0;"),
        "offset_ignored": FRAG.replace("float(u_offset.x - u_offset.y)", "(1.0 + unused_scale)").replace(
            "uniform ivec2 u_offset;", "uniform float unused_scale;"),
        "normal_matrix_ignored": None,
    }
    for name, frag in mistakes.items():
        vert = VERT if frag else VERT.replace("v_n = u_nmat * a_nrm;", "v_n = a_nrm;")
        code, doc = _check(course, _submission(tmp_path / name, vert, frag or FRAG), tmp_path)
        failing = [s["name"] for s in doc["scenes"] if not s["passed"]]
        if name == "count_ignored":  # the slots past num_lights hold a magenta light: every scene shows it
            assert failing == ["two_lights", "one_light_three_bands"], (name, doc)
        elif name == "normal_matrix_ignored":
            assert "two_lights" in failing, (name, doc)
        elif name == "bands_ignored":
            assert failing == ["one_light_three_bands"], (name, doc)
        else:
            assert code == 0, (name, doc)  # offset (3, 2) multiplies by 1: invisible, as designed
            line = frag.split("\n").index("uniform float unused_scale;") + 1
            assert doc["warnings"] == [f"toon/shader.frag:{line}: warning: uniform 'unused_scale' is not part of the "
                                       f"assignment's interface: the grader never sets it, so it stays 0"]


def test_a_uniform_of_the_wrong_type_names_its_file_and_line(course, tmp_path):
    frag = FRAG.replace("uniform vec3 u_tint;", "uniform vec4 u_tint;").replace("c * u_tint", "c * u_tint.rgb")
    code, doc = _check(course, _submission(tmp_path / "wrong_type", VERT, frag), tmp_path)
    line = frag.split("\n").index("uniform vec4 u_tint;") + 1
    assert code == 1 and doc["status"] == "compile_error"
    assert doc["errors"] == [f"toon/shader.frag:{line}: uniform 'u_tint' is declared as vec4; the grader sets it as "
                             f"vec3"]


def test_an_attribute_the_grader_does_not_provide_is_an_error_on_its_line(course, tmp_path):
    vert = VERT.replace("in vec3 a_nrm;", "in vec3 a_nrm;\nin vec2 a_uv;").replace(
        "v_n = u_nmat * a_nrm;", "v_n = u_nmat * a_nrm + vec3(a_uv, 0.0);")
    code, doc = _check(course, _submission(tmp_path / "attr", vert, FRAG), tmp_path)
    line = vert.split("\n").index("in vec2 a_uv;") + 1
    assert doc["status"] == "compile_error"
    assert doc["errors"] == [f"toon/shader.vert:{line}: vertex input 'a_uv' is not an attribute the grader provides "
                             f"(it provides: a_pos (position), a_nrm (normal))"]


def test_a_fragment_input_no_vertex_output_writes_is_named(course, tmp_path):
    vert = VERT.replace("out vec3 v_n;", "out vec3 v_normal;").replace("v_n = ", "v_normal = ")
    code, doc = _check(course, _submission(tmp_path / "varying", vert, FRAG), tmp_path)
    line = FRAG.split("\n").index("in vec3 v_n;") + 1
    assert doc["status"] == "compile_error"
    assert doc["errors"] == [f"toon/shader.frag:{line}: input 'v_n' is never written: toon/shader.vert declares no "
                             f"'out vec3 v_n' (it has v_normal)"]
    # of another type: the driver refuses to link; the message lands on the student's line
    vert = VERT.replace("out vec3 v_n;", "out vec4 v_n;").replace("v_n = u_nmat * a_nrm;", "v_n = vec4(u_nmat * a_nrm, 0.0);")
    code, doc = _check(course, _submission(tmp_path / "varying_type", vert, FRAG), tmp_path)
    assert doc["status"] == "compile_error"
    assert doc["errors"] == [f"toon/shader.frag:{line}: input 'v_n' is vec3 here but vec4 in toon/shader.vert:6"]


def test_a_desktop_version_line_is_refused_by_an_es_course(course, tmp_path):
    frag = FRAG.replace("#version 300 es\nprecision mediump float;", "#version 330 core")
    code, doc = _check(course, _submission(tmp_path / "desktop", VERT, frag), tmp_path)
    assert doc["status"] == "compile_error"
    assert doc["errors"] == ["toon/shader.frag:1: unsupported '#version 330 core': this assignment uses "
                             "'#version 300 es'"]
    # ES precision rules hold: no default precision in the fragment shader is a compile error on its line
    frag = FRAG.replace("precision mediump float;\n", "")
    code, doc = _check(course, _submission(tmp_path / "no_precision", VERT, frag), tmp_path)
    assert doc["status"] == "compile_error" and all(e.startswith("toon/shader.frag:") for e in doc["errors"])


# --------------------------------------------------------------------------- reference safety

def test_a_solution_that_draws_nothing_is_refused_and_never_graded_against(tmp_path):
    empty = VERT.replace("gl_Position = u_mvp * vec4(a_pos, 1.0);", "gl_Position = vec4(2.0, 2.0, 2.0, 1.0) + "
                         "0.0 * u_mvp * vec4(a_pos, 1.0);")
    root = _course(tmp_path / "empty_course", vert=empty)
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert "refusing toon/every scene: the object covers 0 of 9216 pixels (at least 64 needed)" in r.stderr, r.stderr
    assert not (root / "reference" / "images" / "manifest.json").exists()
    assert not list((root / "reference").rglob("*.png"))
    # a student shader that draws nothing as well: never full marks, never passed
    code, doc = _check(root, _submission(tmp_path / "nothing", empty, FRAG), tmp_path)
    assert doc["status"] == "error" and doc["score"] == 0 and not doc["passed"]
    assert all(s["graded"] is False and "unusable" in s["message"] for s in doc["scenes"])
    assert doc["errors"] and "covers 0 of 9216 pixels" in doc["errors"][0]


def test_a_solution_written_for_other_names_is_refused(tmp_path):
    frag = FRAG.replace("u_tint", "u_colour")  # the solution's own name: the declared u_tint is never used
    root = _course(tmp_path / "names_course", frag=frag)
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 1
    assert ("refusing toon/every scene: the solution does not use uniform u_tint (declared in the interface): are "
            "its names the interface's?") in r.stderr, r.stderr


def test_a_solution_with_nan_pixels_is_refused(tmp_path):
    frag = FRAG.replace("o = vec4(", "o = vec4(vec3(sqrt(-1.0 - u_tint.x)) + ")
    root = _course(tmp_path / "nan_course", frag=frag)
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 1 and "NaN or Inf" in r.stderr, r.stderr


# --------------------------------------------------------------------------- the YAML

def _parse_error(tmp_path, text) -> str:
    path = tmp_path / "assignments" / "toon.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    with pytest.raises(SceneError) as exc:
        parse_assignment(path)
    assert str(exc.value).startswith(f"{path}:"), exc.value
    return str(exc.value)


def _line(text: str, needle: str) -> int:
    return next(i for i, ln in enumerate(text.split("\n"), 1) if needle in ln)


@pytest.mark.parametrize("old, new, words", [
    ("value: uniforms.bands}", "value: uniform.bands}", "unknown value 'uniform.bands'"),
    ("{type: mat3, value: normal_matrix}", "{type: mat5, value: normal_matrix}", "unknown type 'mat5'"),
    ('{type: vec3, count: 3, value: "lights[i].Id"}', '{type: vec3, value: "lights[i].Id"}', "needs 'count: N'"),
    ("u_tint: {type: vec3, value: material.Kd}", "u_tint: {type: sampler2D, value: material.Kd}", "sampler"),
    ('glsl: ["300 es"]', 'glsl: ["130"]', "GLSL 130 is not supported"),
    ("attributes: {a_pos: position, a_nrm: normal}", "attributes: {a_pos: position, a_nrm: normals}",
     "unknown mesh stream 'normals'"),
])
def test_interface_mistakes_name_the_line(tmp_path, old, new, words):
    text = YAML.replace(old, new)
    assert text != YAML
    m = _parse_error(tmp_path, text)
    assert f":{_line(text, new)}:" in m and words in m, m


def test_scene_values_are_checked_against_the_declared_types(tmp_path):
    text = YAML.replace("uniforms: {bands: 3, two_sided: false, offset: [3, 2]}",
                        "uniforms: {bands: 2.5, two_sided: false, offset: [3, 2]}")
    m = _parse_error(tmp_path, text)
    assert f":{_line(text, 'bands: 2.5')}:" in m and "u_bands" in m and "whole numbers" in m, m
    text = YAML.replace("uniforms: {bands: 3, two_sided: false, offset: [3, 2]}",
                        "uniforms: {bands: 3, two_sided: false, offset: [3, 2, 1]}")
    m = _parse_error(tmp_path, text)
    assert "u_offset" in m and "a ivec2 needs 2 numbers, got 3" in m, m
    text = YAML.replace("material: {Kd: [0.5, 0.7, 0.9]}", "material: {Ks: [0.5, 0.7, 0.9]}")
    m = _parse_error(tmp_path, text)
    assert "unknown key 'Ks'" in m and f":{_line(text, 'material: {Ks')}:" in m, m
    text = YAML.replace("    material: {Kd: [0.5, 0.7, 0.9]}\n", "")
    m = _parse_error(tmp_path, text)
    assert "missing required key 'material'" in m, m


def test_lights_are_checked_against_the_arrays(tmp_path):
    four = ("lights:\n" + "".join("          - {position: [1.0, 1.0, 1.0, 0.0], Id: [0.1, 0.1, 0.1]}\n"
                                  for _ in range(4)))
    text = YAML.replace("light: {position: [0.4, 1.0, 0.8, 0.0], Id: [0.9, 0.9, 0.9]}\n", four)
    m = _parse_error(tmp_path, text)
    assert "expected a list of 1 to 3 lights" in m, m
    text = YAML.replace("Id: [0.9, 0.9, 0.9]}", "Id: [0.9, 0.9, 0.9], spot: 3}")
    m = _parse_error(tmp_path, text)
    assert "unknown key 'spot'" in m and f":{_line(text, 'spot: 3')}:" in m, m
    text = YAML.replace(", Id: [0.9, 0.9, 0.9]}", "}")
    m = _parse_error(tmp_path, text)
    assert "missing required key 'Id' (uniform u_lights[i].col reads lights[i].Id)" in m, m


def test_values_are_what_the_interface_says(tmp_path):
    import numpy as np

    path = tmp_path / "assignments" / "toon.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(YAML)
    scene = parse_assignment(path).scene("one_light_three_bands")
    u = scene.uniforms()
    mv = scene.view_matrix @ scene.model_matrix
    assert np.allclose(u["u_mvp"], scene.projection_matrix @ mv) and "u_mv" not in u
    assert np.allclose(u["u_nmat"], np.linalg.inv(mv[:3, :3]).T)
    light = scene.view_matrix[:3, :3] @ np.array([0.4, 1.0, 0.8])
    assert np.allclose(u["u_lights[0].dir"], light)  # a direction (w = 0): xyz of the eye-space vec4
    assert u["u_lights[1].col"].tolist() == [1.0, 0.0, 1.0]  # past num_lights: the declared unused light
    assert u["u_count"] == 1 and u["u_bands"] == 3 and u["u_two_sided"] == 0 and u["u_offset"].tolist() == [3, 2]
    assert u["u_bands"].dtype.kind == "i" and u["u_tint"].tolist() == [0.5, 0.7, 0.9]


# --------------------------------------------------------------------------- light directions

DIRECTIONS = YAML.replace(
    '    u_tint: {type: vec3, value: material.Kd}\n',
    '    u_tint: {type: vec3, value: material.Kd}\n'
    '    u_towards: {type: vec3, value: light.direction}\n'
    '    u_towards_eye: {type: vec4, value: light.direction_eye}\n'
    '    u_travel: {type: vec3, value: light.travel}\n'
    '    "u_travel_eye[i]": {type: vec3, count: 3, value: "lights[i].travel_eye"}\n')
assert DIRECTIONS != YAML


def test_light_directions_are_derived_from_the_one_position(tmp_path):
    """light.direction(_eye) points to a directional light, light.travel(_eye) the way its light goes: unit
    vectors of its position's xyz (w = 0), in world and eye space; nothing else states them."""
    import numpy as np

    path = tmp_path / "assignments" / "toon.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(DIRECTIONS)
    a = parse_assignment(path)
    scene = a.scene("two_lights")
    u = scene.uniforms()
    towards = np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)
    eye = scene.view_matrix[:3, :3] @ towards
    assert np.allclose(u["u_towards"], towards) and np.allclose(u["u_travel"], -towards)
    assert np.allclose(u["u_towards_eye"], [*eye, 0.0]) and u["u_towards_eye"][3] == 0.0
    second = scene.view_matrix[:3, :3] @ (np.array([-1.0, 0.3, 0.6]) / np.linalg.norm([-1.0, 0.3, 0.6]))
    assert np.allclose(u["u_travel_eye[0]"], -eye) and np.allclose(u["u_travel_eye[1]"], -second)
    assert np.allclose(u["u_travel_eye[2]"], -scene.view_matrix[:3, 2])  # the unused light's (0, 0, 1, 0)
    # a direction is read from position: a light gives no key for it, and one given is refused
    m = _parse_error(tmp_path, DIRECTIONS.replace("Id: [0.9, 0.9, 0.9]}", "Id: [0.9, 0.9, 0.9], direction: [0, 1, 0]}"))
    assert "'direction' is not a light field" in m and "position" in m, m
    # the oracle's l of a directional light is the same computation
    import dataclasses

    from grader.oracle.models.common import light_vectors

    lit = dataclasses.replace(scene, lights=tuple(dataclasses.replace(li, Ia=(0.0,) * 4, Is=(0.0,) * 4)
                                                  for li in scene.lights))
    l, *_ = next(light_vectors(lit, np.zeros((1, 3)), np.ones((1, 3))))
    assert np.array_equal(l[0], u["u_towards_eye"][:3].astype(np.float64))


def test_a_direction_bound_for_a_point_light_is_refused_on_its_line(tmp_path):
    text = DIRECTIONS.replace("- {position: [-1.0, 0.3, 0.6, 0.0], Id: [0.2, 0.3, 0.6]}",
                              "- {position: [-1.0, 0.3, 0.6, 1.0], Id: [0.2, 0.3, 0.6]}")
    m = _parse_error(tmp_path, text)
    assert f":{_line(text, '[-1.0, 0.3, 0.6, 1.0]')}: scenes[two_lights].lights[1].position:" in m, m
    assert "u_travel_eye[i] reads lights[i].travel_eye" in m and "light 1 is a point light (position w = 1)" in m, m
    text = DIRECTIONS.replace("light: {position: [0.4, 1.0, 0.8, 0.0]", "light: {position: [0.4, 1.0, 0.8, 1.0]")
    m = _parse_error(tmp_path, text)
    assert f":{_line(text, '[0.4, 1.0, 0.8, 1.0]')}: scenes[one_light_three_bands].light" in m, m
    assert "u_towards reads light.direction" in m and "point light" in m, m
    text = DIRECTIONS.replace("unused_light: {position: [0.0, 0.0, 1.0, 0.0]", "unused_light: {position: [0.0, 0.0, 1.0, 1.0]")
    m = _parse_error(tmp_path, text)
    assert f":{_line(text, 'unused_light:')}: interface.unused_light.position:" in m and "point light" in m, m
