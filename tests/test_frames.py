"""Animated scenes end to end (docs/assignments.md, "Animations"): a small course under tmp_path with an
orbiting light and per-frame overrides, its references built by the real CLI, graded by the real CLI.

A correct shader passes every frame; a shader whose light is frozen at frame 0 fails exactly the frames
where the light moved away, marked in the scene's ``frames`` list and in the report's strip; a ``pass:``
fraction is respected on both sides of its limit; the frame uniforms (frame.index, frame.count,
frame.time) reach the shader; a bad ``frames:`` block is an error naming the file and line.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from conftest import course_env, run_cli, write_files
from grader.course.parse import parse_assignment
from grader.course.yamlcheck import SceneError

VERT = """#version 330 core
in vec3 position;
in vec3 normal;
uniform mat4 model_matrix, view_matrix, projection_matrix;
out vec3 epos;
out vec3 enorm;
void main()
{
    vec4 p = view_matrix * model_matrix * vec4(position, 1.0);
    epos = p.xyz;
    enorm = transpose(inverse(mat3(view_matrix * model_matrix))) * normal;
    gl_Position = projection_matrix * p;
}
"""
FRAG = """#version 330 core
in vec3 epos;
in vec3 enorm;
out vec4 colour;
uniform mat4 view_matrix;
uniform vec4 lamp;
uniform vec3 kd;
void main()
{
    vec3 l = normalize((view_matrix * LIGHT).xyz - epos);
    colour = vec4(0.1 + kd * max(dot(normalize(enorm), l), 0.0), 1.0);
}
"""
FIRST_LIGHT = (0.0, 0.5, 3.0)  # where the orbit puts the light in frame 0 (start 0: on +z)
MOVED = [(3.0, 0.5, 0.0), (-2.0, 2.0, -1.0)]  # the last two frames of the mostly still scenes


def _overrides(still: int) -> str:
    positions = [FIRST_LIGHT] * still + MOVED
    return "\n".join(f"        - {{light: {{position: [{x}, {y}, {z}, 1.0]}}}}" for x, y, z in positions)


LAMP = f"""assignment: lamp
title: A lamp that moves
interface:
  attributes: {{position: position, normal: normal}}
  uniforms:
    model_matrix: {{type: mat4, value: model_matrix}}
    view_matrix: {{type: mat4, value: view_matrix}}
    projection_matrix: {{type: mat4, value: projection_matrix}}
    lamp: {{type: vec4, value: light.position}}
    kd: {{type: vec3, value: material.Kd}}
defaults:
  resolution: [64, 64]
  mesh: {{kind: uv_sphere, stacks: 24, slices: 48}}
  camera: {{eye: [1.5, 1.0, 3.0]}}
  light: {{position: [0.0, 0.5, 3.0, 1.0]}}
  material: {{Kd: [0.8, 0.6, 0.3]}}
scenes:
  - name: orbit
    frames:
      count: 8
      light_orbit: {{radius: 3.0, height: 0.5}}
  - name: mostly_still_075
    frames:
      count: 8
      pass: 0.75
      overrides:
{_overrides(6)}
  - name: mostly_still_080
    frames:
      count: 8
      pass: 0.8
      overrides:
{_overrides(6)}
"""

PULSE = """assignment: pulse
title: What the frame uniforms hold
interface:
  attributes: {position: position}
  uniforms:
    mvp: {type: mat4, value: model_view_projection_matrix}
    frame_index: {type: int, value: frame.index}
    frame_count: {type: int, value: frame.count}
    seconds: {type: float, value: frame.time}
defaults:
  resolution: [32, 32]
  mesh: {kind: uv_sphere, stacks: 12, slices: 24}
  camera: {eye: [0.0, 0.0, 3.0]}
scenes:
  - name: clock
    frames:
      count: 4
      time_step: 0.1
      overrides: [{background: [0, 0, 0]}, {background: [0, 0, 0]}, {background: [0, 0, 0]}, {background: [0, 0, 0]}]
"""
PULSE_VERT = """#version 330 core
in vec3 position;
uniform mat4 mvp;
void main() { gl_Position = mvp * vec4(position, 1.0); }
"""
PULSE_FRAG = """#version 330 core
out vec4 colour;
uniform int frame_index, frame_count;
uniform float seconds;
void main() { colour = vec4(float(frame_index) / float(frame_count), SECONDS, 0.5, 1.0); }
"""



@pytest.fixture(scope="module")
def course(tmp_path_factory):
    """The course with its references built by `grader reference build`."""
    root = tmp_path_factory.mktemp("frames_course")
    write_files(root, {
        "assignments/lamp.yaml": LAMP, "assignments/pulse.yaml": PULSE,
        "reference/solutions/lamp/shader.vert": VERT,
        "reference/solutions/lamp/shader.frag": FRAG.replace("LIGHT", "lamp"),
        "reference/solutions/pulse/shader.vert": PULSE_VERT,
        "reference/solutions/pulse/shader.frag": PULSE_FRAG.replace("SECONDS", "seconds"),
    })
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 0, r.stdout + r.stderr
    return root


def _check(course: Path, submission: Path, out: Path, *extra) -> tuple[int, dict]:
    r = run_cli("check", submission, "--json", out, *extra, env=course_env(course))
    assert "Traceback" not in r.stdout + r.stderr, r.stderr
    doc = json.loads(out.read_text())
    return r.returncode, {a["name"]: {s["name"]: s for s in a["scenes"]} for a in doc["assignments"]}


def _passed(scene: dict) -> list:
    return [f["passed"] for f in scene["frames"]]


def test_references_are_built_per_frame(course):
    manifest = json.loads((course / "reference" / "images" / "manifest.json").read_text())["images"]
    labels = [f"lamp/orbit@{k}" for k in range(8)] + [f"pulse/clock@{k}" for k in range(4)]
    for label in labels:
        assert (course / "reference" / "images" / f"{label}.png").is_file(), label
        assert label in manifest
    assert "lamp/orbit" not in manifest  # an animation is its frames
    # each frame has its own hash: the orbit moves the light, so no two frames share a reference
    assert len({manifest[f"lamp/orbit@{k}"]["scene_hash"] for k in range(8)}) == 8


def test_the_handout_describes_the_frames(course):
    text = (course / "assignments" / "lamp.md").read_text()
    assert "- animation: 8 frames drawn by the same shader, each graded against its own reference; every frame must pass" in text
    assert "at least 6 of them must pass" in text and "at least 7 of them must pass" in text
    assert "- light position, frame by frame: (0, 0.5, 3, 1), (2.12, 0.5, 2.12, 1), (3, 0.5, 0, 1)," in text
    for image in re.findall(r"\]\(\.\./(reference/images/[^)]+)\)", text):
        assert (course / image).is_file(), image  # frame 0's reference, name@0.png
    assert "orbit@0.png" in text


def test_a_correct_shader_passes_every_frame(course, tmp_path):
    submission = write_files(tmp_path / "ok", {
        "lamp/shader.vert": VERT, "lamp/shader.frag": FRAG.replace("LIGHT", "lamp"),
        "pulse/shader.vert": PULSE_VERT, "pulse/shader.frag": PULSE_FRAG.replace("SECONDS", "seconds")})
    code, scenes = _check(course, submission, tmp_path / "ok.json")
    assert code == 0
    for name, count in (("orbit", 8), ("mostly_still_075", 8), ("mostly_still_080", 8)):
        s = scenes["lamp"][name]
        assert s["passed"] and s["points"] == s["max_points"]
        assert [f["index"] for f in s["frames"]] == list(range(count)) and all(_passed(s))
        assert all(f["failing_fraction"] == 0.0 and f["ssim"] > 0.999 for f in s["frames"])
    assert _passed(scenes["pulse"]["clock"]) == [True] * 4


def test_a_frozen_light_fails_the_frames_where_the_light_moved(course, tmp_path):
    frozen = FRAG.replace("LIGHT", "vec4(%.1f, %.1f, %.1f, 1.0)" % FIRST_LIGHT)
    submission = write_files(tmp_path / "frozen", {"lamp/shader.vert": VERT, "lamp/shader.frag": frozen})
    report = tmp_path / "report"
    code, scenes = _check(course, submission, tmp_path / "frozen.json", "--assignment", "lamp", "--report", report)
    assert code == 1
    orbit = scenes["lamp"]["orbit"]
    # frame 0 is drawn with the light where the shader froze it; every later frame moved it away
    assert _passed(orbit) == [True] + [False] * 7
    assert not orbit["passed"] and orbit["points"] == 0
    assert orbit["frames"][0]["failing_fraction"] == 0.0
    assert min(f["failing_fraction"] for f in orbit["frames"][1:]) > orbit["limits"]["max_failing_fraction"]
    assert orbit["failing_fraction"] == max(f["failing_fraction"] for f in orbit["frames"])  # the worst frame
    (frames_reason,) = [r for r in orbit["reasons"] if r["kind"] == "frames"]
    assert (frames_reason["value"], frames_reason["limit"]) == (7, 8)
    assert "frames 1, 2, 3, 4, 5, 6, 7 of 8 fail (all must pass)" in orbit["message"]

    # the light stays put for six frames and moves for two: 6 of 8 is enough for pass 0.75, not for 0.8
    lenient, strict = scenes["lamp"]["mostly_still_075"], scenes["lamp"]["mostly_still_080"]
    assert _passed(lenient) == _passed(strict) == [True] * 6 + [False] * 2
    assert lenient["passed"] and lenient["points"] == lenient["max_points"]
    assert not strict["passed"] and strict["points"] == 0
    assert "frames 6, 7 of 8 fail (at least 7 must pass)" in strict["message"]

    # the report: a strip of every frame of the orbit, the seven failing ones marked
    page = (report / "index.html").read_text()
    strip = re.findall(r'<figure class="frame f-(\w+)"><img src="([^"]+)"', page)
    orbit_cells = [(mark, src) for mark, src in strip if ".orbit_" in src]
    assert [mark for mark, _ in orbit_cells] == ["pass"] + ["fail"] * 7
    assert all((report / src).is_file() for _, src in orbit_cells)
    # the panels show the orbit's worst frame, and say which
    worst = max(orbit["frames"], key=lambda f: f["failing_fraction"])["index"]
    assert f"frame {worst}, the one furthest from the reference" in page


def test_the_frame_uniforms_reach_the_shader(course, tmp_path):
    """frame.time is index × time_step (0.1 here), not index / count: a shader using the latter fails
    every frame but the first."""
    wrong = PULSE_FRAG.replace("SECONDS", "float(frame_index) / float(frame_count)")
    submission = write_files(tmp_path / "clock", {"pulse/shader.vert": PULSE_VERT, "pulse/shader.frag": wrong})
    code, scenes = _check(course, submission, tmp_path / "clock.json", "--assignment", "pulse")
    assert code == 1
    assert _passed(scenes["pulse"]["clock"]) == [True, False, False, False]


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


@pytest.mark.parametrize("change,needle,message", [
    (("      count: 8\n      light_orbit", "      count: 1\n      light_orbit"), "count: 1",
     "scenes[orbit].frames.count: 1 is outside [2, 64]"),
    (("      count: 8\n      light_orbit", "      count: 65\n      light_orbit"), "count: 65",
     "scenes[orbit].frames.count: 65 is outside [2, 64]"),
    (("      count: 8\n      pass: 0.75", "      count: 9\n      pass: 0.75"), "overrides:",
     "scenes[mostly_still_075].frames.overrides: expected a list of 9 frames (one mapping each)"),
    (("      pass: 0.75", "      pass: 1.5"), "pass: 1.5", "scenes[mostly_still_075].frames.pass: 1.5 is outside"),
    (("      light_orbit: {radius: 3.0, height: 0.5}", "      light_orbit: {radius: 3.0, hieght: 0.5}"),
     "hieght", "scenes[orbit].frames.light_orbit: unknown key 'hieght'"),
    (("      light_orbit: {radius: 3.0, height: 0.5}", "      time_step: 0.5"), "    frames:",
     "scenes[orbit].frames: an animation moves something"),
    (("        - {light: {position: [3.0, 0.5, 0.0, 1.0]}}",
      "        - {light: {position: [3.0, 0.5, 0.0, 1.0]}, resolution: [8, 8]}"), "resolution: [8, 8]",
     "scenes[mostly_still_075].frames.overrides[6]: unknown key 'resolution'"),
])
def test_a_bad_frames_block_names_the_file_and_line(tmp_path, change, needle, message):
    old, new = change
    assert old in LAMP
    text = LAMP.replace(old, new, 1)
    path = write_files(tmp_path, {"lamp.yaml": text}) / "lamp.yaml"
    with pytest.raises(SceneError) as err:
        parse_assignment(path)
    assert str(err.value).startswith(f"{path}:{_line_of(text, needle)}: {message}"), str(err.value)
