"""The handout of a course written from scratch speaks the course's own names (grader/handout.py).

The course has no lighting model: its light count is the uniform ``uNumLights`` and its spotlights give a
``spot_direction`` field, which the ``design:`` key declares a direction (``light_directions``). Its handout must
tell students to loop to ``uNumLights`` (never the YAML's ``num_lights``) and call a spotlight a spotlight.
No GL: the assignment is parsed and its handout rendered.
"""

from __future__ import annotations

import re

import pytest

from grader.course.parse import parse_assignment
from grader.course.yamlcheck import SceneError
from grader.handout import render_handout

SPOTS = """\
assignment: spots
title: Spotlights
interface:
  glsl: ["330 core"]
  attributes: {aPos: position, aNormal: normal}
  uniforms:
    uModel: {type: mat4, value: model_matrix}
    uView: {type: mat4, value: view_matrix}
    uProj: {type: mat4, value: projection_matrix}
    uNumLights: {type: int, value: num_lights}
    "uLights[i].position": {type: vec4, count: 4, value: "lights[i].position"}
    "uLights[i].direction": {type: vec3, count: 4, value: "lights[i].spot_direction"}
    "uLights[i].cosCutoff": {type: float, count: 4, value: "lights[i].cos_cutoff"}
    "uLights[i].color": {type: vec3, count: 4, value: "lights[i].Id"}
    uKd: {type: vec3, value: material.Kd}
  unused_light: {position: [0.0, 3.0, 0.0, 1.0], Id: [1.0, 0.0, 1.0], spot_direction: [0.0, -1.0, 0.0], cos_cutoff: 0.9}
design:
  light_directions: [spot_direction]
scenes:
  - name: spot_and_sun
    tests: "A spotlight and a directional light."
    mesh: {kind: uv_sphere, stacks: 8, slices: 16}
    camera: {eye: [0.0, 0.0, 3.6]}
    lights:
      - {position: [1.0, 2.0, 2.0, 1.0], Id: [1.0, 1.0, 1.0], spot_direction: [-1.0, -2.0, -2.0], cos_cutoff: 0.9}
      - {position: [1.0, 1.0, 1.0, 0.0], Id: [0.3, 0.3, 0.3], spot_direction: [0.0, 0.0, -1.0], cos_cutoff: -1.0}
    material: {Kd: [0.8, 0.5, 0.3]}
"""


def _write(tmp_path, text):
    path = tmp_path / "spots.yaml"
    path.write_text(text)
    return path


def test_the_handout_loops_to_the_courses_own_count_uniform(tmp_path):
    text = render_handout(parse_assignment(_write(tmp_path, SPOTS)))
    assert "loop over `i < uNumLights`" in text and "the entries past `uNumLights` hold a decoy" in text
    assert not re.search(r"\bnum_lights\b", text), [line for line in text.splitlines() if "num_lights" in line]


def test_the_handout_calls_a_spotlight_a_spotlight(tmp_path):
    a = parse_assignment(_write(tmp_path, SPOTS))
    assert a.light_directions == ("spot_direction",)
    text = render_handout(a)
    assert "- light[0] (spotlight): position (1, 2, 2, 1)" in text
    assert "- light[1] (directional): " in text
    # without the declaration the grader cannot know: a positional light is a point light
    text = render_handout(parse_assignment(_write(tmp_path, SPOTS.replace("design:\n  light_directions: [spot_direction]\n",
                                                                          ""))))
    assert "- light[0] (point): " in text


def test_a_light_direction_must_be_a_light_field_of_three_numbers(tmp_path):
    with pytest.raises(SceneError, match=r"spots.yaml:\d+: design.light_directions: 'dirction' is not a field"):
        parse_assignment(_write(tmp_path, SPOTS.replace("light_directions: [spot_direction]",
                                                        "light_directions: [dirction]")))
    with pytest.raises(SceneError, match=r"light field 'cos_cutoff' is a direction .* give it 3 numbers"):
        parse_assignment(_write(tmp_path, SPOTS.replace("light_directions: [spot_direction]",
                                                        "light_directions: [spot_direction, cos_cutoff]")))


def test_a_light_field_named_like_a_derived_direction_is_refused(tmp_path):
    """light.direction, direction_eye, travel and travel_eye are derived from position: a light that gives a
    field of that name (a spotlight's axis called `direction`) would be silently ignored, so it is refused."""
    text = SPOTS.replace("spot_direction: [-1.0, -2.0, -2.0]", "direction: [-1.0, -2.0, -2.0]")
    with pytest.raises(SceneError, match=r"spots.yaml:\d+: .*direction: 'direction' is not a light field"):
        parse_assignment(_write(tmp_path, text))
