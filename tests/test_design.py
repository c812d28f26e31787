"""grader design: scenes searched from an assignment's own ranges, on a course written from scratch here.

The course (half-Lambert "wrap" shading with a Blinn-Phong highlight, a model the oracle does not know,
in its own GLSL names) has a solution, a correct variant, four mistakes and three hand-written scenes.
The designed scenes must parse, calibrate with no uncaught mistake when pasted into the assignment, and
reach a calibrated margin at least that of the hand-written ones (issue 15's "done when").
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml

from conftest import course_env, run_cli
from grader.design.select import select

VERT = """#version 330 core
in vec3 a_pos;
in vec3 a_nrm;
uniform mat4 u_model, u_view, u_proj;
out vec3 v_eye;
out vec3 v_nrm;
void main() {
    mat4 mv = u_view * u_model;
    vec4 p = mv * vec4(a_pos, 1.0);
    v_eye = p.xyz;
    v_nrm = transpose(inverse(mat3(mv))) * a_nrm;
    gl_Position = u_proj * p;
}
"""

FRAG = """#version 330 core
in vec3 v_eye;
in vec3 v_nrm;
out vec4 frag;
uniform vec4 u_lamp;        // eye space; w = 0 directional
uniform vec3 u_lamp_color, u_ambient, u_kd, u_ks;
uniform float u_gloss;
void main() {
    vec3 n = normalize(v_nrm);
    vec3 l = u_lamp.w == 0.0 ? normalize(u_lamp.xyz) : normalize(u_lamp.xyz - v_eye);
    vec3 v = normalize(-v_eye);
    vec3 h = normalize(l + v);
    float wrap = 0.5 * dot(n, l) + 0.5;
    vec3 c = u_ambient * u_kd + u_lamp_color * u_kd * wrap * wrap
           + u_lamp_color * u_ks * pow(max(dot(n, h), 0.0), u_gloss);
    frag = vec4(c, 1.0);
}
"""

# (name, expect, family, the edit of FRAG)
CASES = [
    ("ok_helpers", "pass", None, [("vec3 h = normalize(l + v);", "vec3 h = (l + v) * inversesqrt(dot(l + v, l + v));"),
                                  ("float wrap = 0.5 * dot(n, l) + 0.5;", "float wrap = clamp(0.5 + 0.5 * dot(l, n), 0.0, 1.0);")]),
    ("lambert_not_wrap", "fail", "model", [("float wrap = 0.5 * dot(n, l) + 0.5;",
                                            "float wrap = sqrt(max(dot(n, l), 0.0));")]),
    ("w_ignored", "fail", "light_kind", [("vec3 l = u_lamp.w == 0.0 ? normalize(u_lamp.xyz) : normalize(u_lamp.xyz - v_eye);",
                                          "vec3 l = normalize(u_lamp.xyz - v_eye);")]),
    ("v_constant", "fail", "space", [("vec3 v = normalize(-v_eye);", "vec3 v = vec3(0.0, 0.0, 1.0);")]),
    ("no_renormalise", "fail", "normalisation", [("vec3 n = normalize(v_nrm);", "vec3 n = v_nrm;")]),
]

ASSIGNMENT = """# written from scratch by tests/test_design.py
assignment: wrap
title: Wrap shading
interface:
  glsl: ["330 core"]
  attributes: {a_pos: position, a_nrm: normal}
  uniforms:
    u_model: {type: mat4, value: model_matrix}
    u_view: {type: mat4, value: view_matrix}
    u_proj: {type: mat4, value: projection_matrix}
    u_lamp: {type: vec4, value: light.position_eye}
    u_lamp_color: {type: vec3, value: light.Id}
    u_ambient: {type: vec3, value: light.Ia}
    u_kd: {type: vec3, value: material.Kd}
    u_ks: {type: vec3, value: material.Ks}
    u_gloss: {type: float, value: material.shininess}
defaults:
  resolution: [128, 128]
  camera: {eye: [0.0, 0.0, 3.6], fov_y: 40, near: 0.5, far: 20}
design:
  fov_y: [35, 55]
  light_kinds: [directional, point]
scenes:
  - name: front_sphere
    tests: "A sphere lit from the front by a point light."
    mesh: {kind: uv_sphere, stacks: 32, slices: 64}
    camera: {eye: [1.2, 0.8, 3.2]}
    light: {position: [1.5, 2.0, 2.5, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.9, 0.9, 0.9]}
    material: {Kd: [0.7, 0.4, 0.3], Ks: [0.5, 0.5, 0.5], shininess: 24}
  - name: coarse_sphere
    tests: "A coarse sphere under a directional light."
    mesh: {kind: uv_sphere, stacks: 6, slices: 8}
    light: {position: [0.8, 1.2, 1.5, 0.0], Ia: [0.15, 0.15, 0.15], Id: [0.8, 0.8, 0.8]}
    material: {Kd: [0.3, 0.6, 0.8], Ks: [0.4, 0.4, 0.4], shininess: 12}
  - name: torus_side_light
    tests: "A torus, tilted, lit from the side."
    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.4}
    model: {rotate: [{axis: [1, 0, 0], degrees: 50}], scale: [1.2, 0.8, 1.0]}
    camera: {eye: [0.5, 1.5, 4.5], fov_y: 45}
    light: {position: [-2.5, 1.0, 1.0, 1.0], Ia: [0.25, 0.25, 0.25], Id: [0.85, 0.85, 0.8]}
    material: {Kd: [0.4, 0.7, 0.4], Ks: [0.6, 0.6, 0.7], shininess: 40}
"""


def write_course(root: Path) -> Path:
    (root / "assignments").mkdir(parents=True)
    (root / "assignments" / "wrap.yaml").write_text(ASSIGNMENT)
    solution = root / "reference" / "solutions" / "wrap"
    solution.mkdir(parents=True)
    (solution / "shader.vert").write_text(VERT)
    (solution / "shader.frag").write_text(FRAG)
    for name, expect, family, edits in CASES:
        folder = root / "corpus" / "wrap" / name
        folder.mkdir(parents=True)
        frag = FRAG
        for old, new in edits:
            assert old in frag, old
            frag = frag.replace(old, new)
        (folder / "shader.vert").write_text(VERT)
        (folder / "shader.frag").write_text(frag)
        meta = {"description": name.replace("_", " "), "expect": expect}
        if family:
            meta["family"] = family
        (folder / "case.yaml").write_text(yaml.safe_dump(meta))
    return root



def _calibrate(course: Path, out: Path) -> dict:
    r = run_cli("calibrate", "--json", out, env=course_env(course))
    assert "Traceback" not in r.stderr + r.stdout, r.stderr
    (report,) = json.loads(out.read_text())["assignments"]
    return report


def paste(course: Path, designed: Path) -> None:
    """Replace the assignment's scenes by the designed ones, as an instructor pastes them."""
    path = course / "assignments" / "wrap.yaml"
    text = path.read_text()
    items = designed.read_text().split("\nscenes:\n", 1)[1]
    path.write_text(text[:text.index("\nscenes:\n")] + "\nscenes:\n" + items)


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    root = write_course(tmp_path_factory.mktemp("design") / "course")
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 0, r.stdout + r.stderr
    return root


def test_designed_scenes_beat_the_hand_written_ones(course, tmp_path):
    hand = _calibrate(course, tmp_path / "hand.json")
    assert hand["ok"] and not hand["uncaught"], hand["uncaught"]
    out = tmp_path / "designed.yaml"
    r = run_cli("design", "--assignment", "wrap", "--budget", "40", "--out", out, env=course_env(course))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "margin, the designed scenes" in r.stdout and "Traceback" not in r.stderr
    doc = yaml.safe_load(out.read_text())
    scenes = doc["scenes"]
    assert 1 <= len(scenes) <= 8 and all(s["name"].startswith("designed_") for s in scenes)
    # every scene name the report prints is one the file holds (it used to print "added designed_c0012", a
    # candidate's name, for a scene written as designed_4)
    printed = set(re.findall(r"\bdesigned_\w+", r.stdout + r.stderr))
    assert printed and printed <= {s["name"] for s in scenes}, (printed, r.stdout)
    # the design: key's explicit ranges hold
    assert all(35 <= s["camera"]["fov_y"] <= 55 for s in scenes)
    assert "# catches" in out.read_text() and "margin of the assignment's own scenes" in out.read_text()

    pasted = tmp_path / "pasted"
    import shutil

    shutil.copytree(course, pasted)
    paste(pasted, out)
    designed = _calibrate(pasted, tmp_path / "designed.json")
    assert [s["name"] for s in designed["scenes"]] == [s["name"] for s in scenes]
    assert designed["ok"] and not designed["uncaught"] and not designed["correct_failures"]
    got, had = designed["margin"]["failing_fraction"], hand["margin"]["failing_fraction"]
    assert got["weakest_mistake"] >= had["weakest_mistake"], (got, had)
    assert got["worst_correct"] <= 0.5 * got["threshold"]
    # the margins the file states are what calibrate measures on the pasted scenes
    assert f"margin of these scenes: weakest mistake {100 * got['weakest_mistake']:.2f} %" in out.read_text()


def test_coverage_of_an_assignment_the_oracle_does_not_know(course, tmp_path):
    report = _calibrate(course, tmp_path / "c.json")
    cov = report["coverage"]
    by = {c["name"]: c for c in cov["configurations"]}
    assert by["point_light"]["shown_by"] == ["front_sphere", "torus_side_light"]
    assert by["directional_light"]["shown_by"] == ["coarse_sphere"]
    assert by["coarse_mesh"]["shown_by"] == ["coarse_sphere"]
    assert by["non_uniform_scale"]["shown_by"] == ["torus_side_light"]
    # no lighting_model: the geometric configurations are measured, a model's own ones are "not measured", never
    # a hole (the light behind the object is Blinn-Phong's |n·h|^shininess, which the grader cannot know here)
    assert not by["light_behind"]["hole"] and by["light_behind"]["not_measured"] and "light_behind" not in cov["holes"]
    from grader.coverage import GEOMETRIC

    assert all(c["measured"] == (c["name"] in GEOMETRIC) for c in cov["configurations"])


def test_a_bad_design_key_is_refused_with_its_line(tmp_path):
    root = write_course(tmp_path / "bad")
    path = root / "assignments" / "wrap.yaml"
    path.write_text(path.read_text().replace("fov_y: [35, 55]", "fov_y: [55, 35]"))
    r = run_cli("design", "--assignment", "wrap", env=course_env(root))
    assert r.returncode == 2 and f"{path}:" in r.stderr and "design.fov_y" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    r = run_cli("check", root / "reference" / "solutions", env=course_env(root))
    assert r.returncode == 2 and "design.fov_y" in r.stderr, r.stdout + r.stderr


def test_greedy_cover_takes_the_largest_weakest_margin():
    # mistake -> (failing fraction, caught) per candidate
    table = {
        "a": {"m1": (0.30, True), "m2": (0.02, True), "m3": (0.0, False)},
        "b": {"m1": (0.05, True), "m2": (0.25, True), "m3": (0.20, True)},
        "c": {"m1": (0.40, True), "m2": (0.40, True), "m3": (0.06, True)},
        "d": {"m1": (0.90, True), "m2": (0.90, True), "m3": (0.90, True)},  # not eligible: a correct variant fails it
    }
    s = select(table, ["a", "b", "c"], ["m1", "m2", "m3", "m4"])
    assert s.level == pytest.approx(0.20)  # m3's best eligible candidate is b
    # b and c each cover two mistakes at >= 0.20; c's weaker of its two (0.40) beats b's (0.20), then b for m3
    assert s.chosen == ("c", "b") and s.uncatchable == ("m4",)
    assert s.strongest == {"m1": ("c", 0.40), "m2": ("c", 0.40), "m3": ("b", 0.20)}
    assert select(table, [], ["m1"]).chosen == ()


def _angle(a, b) -> float:
    import numpy as np

    a, b = np.asarray(a, float)[:3], np.asarray(b, float)[:3]
    return float(np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))))


@pytest.mark.parametrize("course", ["attenuation", "custom"])
def test_a_designed_spotlight_points_at_the_object(course, tmp_path):
    """The issue: design copied a custom spotlight's direction while it moved the light, so the spots pointed
    away from the object. A light's direction field (the model's spot_direction, or a field the design: key's
    light_directions names) turns with its light and a spotlight stays aimed at the same place on the object:
    every template spot is aimed at its object, and so is every designed one (its axis through the object's
    bounding sphere), in drawn candidates and mutations alike."""
    import numpy as np

    from conftest import COURSE
    from grader.coverage import light_kinds
    from grader.course.parse import parse_assignment
    from grader.design.candidates import candidate, mutate
    from grader.design.ranges import _plain, derive, extent
    from grader.design.writer import assignment_text, scene_block
    from grader.course.yamlcheck import load_yaml
    from grader.lighting import model as lighting_model

    path = COURSE.file("attenuation")
    field = "spot_direction"
    if course == "custom":  # the same assignment as a course without a lighting model writes it
        text = path.read_text().replace("lighting_model: attenuation\n", "").replace(
            "\nscenes:\n", "\ndesign:\n  light_directions: [spot_direction]\n\nscenes:\n", 1)
        path = tmp_path / "attenuation.yaml"
        path.write_text(text)
        (tmp_path / "models").symlink_to(COURSE.assignments_dir / "models")
    a = parse_assignment(path)
    assert a.light_directions == (field,)
    doc = _plain(load_yaml(path))
    meshes = {}

    def positions_of(spec):
        return meshes.setdefault(spec.key(), spec.build()).positions

    ranges = derive(a, doc, positions_of, light_kinds(a, lighting_model(a.lighting_model)))
    for s in a.scenes:  # what the rule keeps: the hand-written spots are aimed at their objects
        centre, radius = extent(positions_of(s.mesh), s.model_matrix)
        for li in s.lights:
            if li.fields()["spot_cutoff"] != 180.0:
                towards = centre - np.asarray(li.position[:3])
                assert _angle(li.fields()[field], towards) < np.degrees(np.arcsin(min(1.0, radius / np.linalg.norm(
                    towards)))), s.name
    rng = np.random.default_rng(0)
    spots, offsets = 0, []
    for k in range(24):
        raw = candidate(ranges, rng, f"c{k}", positions_of, a.light_directions, back_lit=k % 4 == 3)
        scene = parse_assignment(path, assignment_text(doc, [scene_block(raw)])).scenes[0]
        raw = mutate(ranges, rng, raw, scene, f"m{k}", positions_of, a.light_directions)
        scene = parse_assignment(path, assignment_text(doc, [scene_block(raw)])).scenes[0]
        centre, radius = extent(positions_of(scene.mesh), scene.model_matrix)
        for li, written in zip(scene.lights, raw["lights"]):
            if li.is_directional or li.fields()["spot_cutoff"] == 180.0:
                continue
            spots += 1
            towards = centre - np.asarray(li.position[:3])
            reach = np.degrees(np.arcsin(min(1.0, radius / np.linalg.norm(towards))))
            offsets.append(_angle(li.fields()[field], towards))
            assert offsets[-1] <= reach + 0.5, (k, written, offsets[-1], reach)
    assert spots >= 6
    assert max(offsets) > 2.0  # turned with the light, not all re-aimed: the templates' spots aim off the centre
    # without the declaration the field is copied as written while the light moves: the spots miss
    rng = np.random.default_rng(0)
    missed = 0
    for k in range(24):
        raw = candidate(ranges, rng, f"c{k}", positions_of, ())
        scene = parse_assignment(path, assignment_text(doc, [scene_block(raw)])).scenes[0]
        centre, _ = extent(positions_of(scene.mesh), scene.model_matrix)
        missed += sum(_angle(li.fields()[field], centre - np.asarray(li.position[:3])) > li.fields()["spot_cutoff"]
                      for li in scene.lights if li.fields()["spot_cutoff"] != 180.0)
    assert missed >= 5


def test_a_spotlight_stays_aimed_at_the_same_place_on_the_object():
    import math

    import numpy as np

    from grader.design.candidates import _direction

    towards = np.array([0.0, 0.0, -4.0])  # from the moved light to the object's centre
    # the template saw its object 30 degrees wide (radius) and aimed 10 off its centre; the moved light sees it
    # 15 degrees wide: the axis is now 5 off the centre, on the same side, with the direction's length kept
    d = _direction([math.sin(math.radians(10)), 0.0, -math.cos(math.radians(10))], np.eye(3), towards,
                   (math.radians(30), math.radians(15)))
    assert d == pytest.approx([math.sin(math.radians(5)), 0.0, -math.cos(math.radians(5))], abs=1e-3)
    d = _direction([0.0, 2.0, -2.0], np.eye(3), towards, (math.radians(60), math.radians(15)))  # 45 of 60: 11.25
    assert d == pytest.approx([0.0, 2.828 * math.sin(math.radians(11.25)), -2.828 * math.cos(math.radians(11.25))],
                              abs=2e-3)
    # a direction the template did not aim at its object only turns, and so does a directional light's
    assert _direction([1.0, 0.0, 0.0], np.eye(3), towards, (math.radians(30), math.radians(15))) == [1.0, 0.0, 0.0]
    assert _direction([1.0, 0.0, -1.0, 0.0], np.eye(3)) == [1.0, 0.0, -1.0, 0.0]
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # a quarter turn about z
    assert _direction([1.0, 0.0, 0.0], turn) == [0.0, 1.0, 0.0]
