"""TA-written assignment YAML: loaded safely, validated, every mistake reported as file:line.

A minimal valid file is mutated one mistake at a time; each message must start with the
file's path and the line of the mistake, and name the key. No YAML tag may run code.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from grader.course import Course
from grader.course.parse import parse_assignment

from grader.course.yamlcheck import SceneError

VALID = textwrap.dedent("""\
    assignment: blinn_phong
    title: Blinn-Phong shading
    lighting_model: blinn_phong
    interface:
      glsl: ["330 core"]
      attributes: {position: position, normal: normal}
      uniforms:
        model_matrix: {type: mat4, value: model_matrix}
        view_matrix: {type: mat4, value: view_matrix}
        projection_matrix: {type: mat4, value: projection_matrix}
        light_position: {type: vec4, value: light.position}
        Ia: {type: vec4, value: light.Ia}
        Id: {type: vec4, value: light.Id}
        Is: {type: vec4, value: light.Is}
        Ka: {type: vec4, value: material.Ka}
        Kd: {type: vec4, value: material.Kd}
        Ks: {type: vec4, value: material.Ks}
        shininess: {type: float, value: material.shininess}
    defaults:
      resolution: [64, 64]
      camera: {eye: [0.0, 0.0, 3.6]}
      thresholds: {tolerance: 3, shift_radius: 1, max_failing_fraction: 0.01, min_ssim: 0.9}
    scenes:
      - name: first
        tests: "One sphere."
        mesh: {kind: uv_sphere, stacks: 8, slices: 16}
        light: {position: [1.0, 2.0, 3.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [1, 1, 1]}
        material: {Ka: [0.1, 0.1, 0.1], Kd: [0.5, 0.5, 0.5], Ks: [0.5, 0.5, 0.5], shininess: 32}
      - name: second
        tests: "Another sphere."
        mesh: {kind: uv_sphere}
        light: {position: [-1.0, 2.0, 3.0, 1.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [1, 1, 1]}
        material: {Ka: [0.1, 0.1, 0.1], Kd: [0.5, 0.5, 0.5], Ks: [0.5, 0.5, 0.5], shininess: 8}
    """)


def _write(tmp_path: Path, text: str, name: str = "blinn_phong") -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def _line_of(text: str, needle: str, nth: int = 1) -> int:
    hits = [i for i, line in enumerate(text.split("\n"), 1) if needle in line]
    return hits[nth - 1]


def _error(tmp_path, text) -> str:
    path = _write(tmp_path, text)
    with pytest.raises(SceneError) as exc:
        parse_assignment(path)
    message = str(exc.value)
    assert message.startswith(f"{path}:"), message
    assert "Traceback" not in message
    return message


def test_valid_file_parses(tmp_path):
    a = parse_assignment(_write(tmp_path, VALID))
    assert [s.name for s in a.scenes] == ["first", "second"]
    assert a.scenes[0].resolution == (64, 64) and a.scenes[1].lights[0].position[3] == 1.0


def test_unknown_key(tmp_path):
    text = VALID.replace("    tests: \"One sphere.\"", "    tests: \"One sphere.\"\n    colour: red")
    m = _error(tmp_path, text)
    assert m.startswith(f"{tmp_path / 'blinn_phong.yaml'}:{_line_of(text, 'colour')}:")
    assert "unknown key 'colour'" in m and "allowed:" in m


def test_unknown_key_in_a_nested_mapping(tmp_path):
    text = VALID.replace("shininess: 32}", "shininess: 32, roughness: 2}")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'roughness')}:" in m and "material" in m and "'roughness'" in m


def test_wrong_type(tmp_path):
    text = VALID.replace("shininess: 32", "shininess: shiny")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'shiny')}:" in m and "shininess" in m and "expected a number" in m


def test_wrong_length_vector(tmp_path):
    text = VALID.replace("Kd: [0.5, 0.5, 0.5], Ks: [0.5, 0.5, 0.5], shininess: 32",
                         "Kd: [0.5, 0.5], Ks: [0.5, 0.5, 0.5], shininess: 32")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'Kd: [0.5, 0.5]')}:" in m and "Kd" in m and "3 or 4" in m


def test_missing_key(tmp_path):
    text = VALID.replace("    mesh: {kind: uv_sphere}\n", "")
    m = _error(tmp_path, text)
    assert "scenes[second]: missing required key 'mesh'" in m
    assert f":{_line_of(text, 'name: second')}:" in m


def test_missing_top_level_key(tmp_path):
    start = VALID.index("interface:")
    text = VALID[:start] + VALID[VALID.index("defaults:"):]
    m = _error(tmp_path, text)
    assert "missing required key 'interface'" in m and "docs/assignments.md" in m


def test_lighting_model_is_optional(tmp_path):
    a = parse_assignment(_write(tmp_path, VALID.replace("lighting_model: blinn_phong\n", "")))
    assert a.lighting_model is None and a.scenes[0].lighting_model is None
    assert a.scenes[0].uniforms()["Kd"].tolist() == [0.5, 0.5, 0.5, 1.0]  # a colour's alpha is 1


@pytest.mark.parametrize("w", ["0.5", "2.0", "-1.0"])
def test_bad_light_w(tmp_path, w):
    text = VALID.replace("position: [1.0, 2.0, 3.0, 0.0]", f"position: [1.0, 2.0, 3.0, {w}]")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, f'3.0, {w}]')}:" in m and "w must be 0 (directional) or 1 (point)" in m


def test_directional_light_needs_a_direction(tmp_path):
    text = VALID.replace("position: [1.0, 2.0, 3.0, 0.0]", "position: [0.0, 0.0, 0.0, 0.0]")
    assert "non-zero direction" in _error(tmp_path, text)


def test_duplicate_scene(tmp_path):
    text = VALID.replace("name: second", "name: first")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'name: first', 2)}:" in m and "duplicate scene name 'first'" in m


def test_duplicate_key(tmp_path):
    text = VALID.replace("title: Blinn-Phong shading", "title: Blinn-Phong shading\ntitle: again")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'title: again')}:" in m and "given twice" in m


def test_out_of_range_number(tmp_path):
    text = VALID.replace("shininess: 8", "shininess: -8")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'shininess: -8')}:" in m and "outside" in m


def test_unknown_lighting_model_and_mesh_kind(tmp_path):
    assert "one of blinn_phong" in _error(tmp_path, VALID.replace("lighting_model: blinn_phong",
                                                                  "lighting_model: pbr"))
    assert "leave it out" in _error(tmp_path, VALID.replace("lighting_model: blinn_phong", "lighting_model: pbr"))
    text = VALID.replace("mesh: {kind: uv_sphere}", "mesh: {kind: teapot}")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'teapot')}:" in m and "unknown mesh kind 'teapot'" in m


def test_syntax_error_names_the_line(tmp_path):
    text = VALID.replace("    scenes:\n", "").replace("scenes:\n", "scenes:\n  - [unclosed\n", 1)
    m = _error(tmp_path, text)
    assert "YAML syntax error" in m


def _with_defaults(defaults: str, first: str) -> str:
    """VALID with ``defaults`` added under defaults: and scene "first"'s mesh/light lines replaced by ``first``."""
    text = VALID.replace("  thresholds: {tolerance: 3", defaults + "  thresholds: {tolerance: 3")
    old = ("    mesh: {kind: uv_sphere, stacks: 8, slices: 16}\n"
           "    light: {position: [1.0, 2.0, 3.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [1, 1, 1]}\n")
    assert old in text
    return text.replace(old, first)


def test_a_scene_mesh_of_another_kind_replaces_the_defaults_mesh(tmp_path):
    """The issue: defaults' mesh {kind: obj, file: ...} and a scene's torus gave "unknown key 'file'"."""
    (tmp_path / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n")
    text = _with_defaults("  mesh: {kind: obj, file: m.obj}\n",
                          "    mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.3}\n"
                          "    light: {position: [1.0, 2.0, 3.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], "
                          "Is: [1, 1, 1]}\n").replace("    mesh: {kind: uv_sphere}\n", "")
    first, second = parse_assignment(_write(tmp_path, text)).scenes
    assert first.mesh.kind == "torus" and dict(first.mesh.params) == {"major_radius": 1.0, "minor_radius": 0.3}
    assert second.mesh.kind == "obj"  # the scene that gives no mesh keeps the default's
    # the same kind still merges: a scene changes one parameter of the default mesh
    text = _with_defaults("  mesh: {kind: uv_sphere, stacks: 8, slices: 16}\n",
                          "    mesh: {kind: uv_sphere, stacks: 12}\n"
                          "    light: {position: [1.0, 2.0, 3.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], "
                          "Is: [1, 1, 1]}\n")
    first, second = parse_assignment(_write(tmp_path, text)).scenes
    assert dict(first.mesh.params) == {"stacks": 12, "slices": 16}
    assert dict(second.mesh.params) == {"stacks": 8, "slices": 16}


def test_a_scene_lights_list_replaces_the_defaults_light(tmp_path):
    light = "{position: [1.0, 2.0, 3.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], Is: [1, 1, 1]}"
    text = _with_defaults(f"  light: {light}\n",
                          "    mesh: {kind: uv_sphere, stacks: 8, slices: 16}\n"
                          "    lights: [{position: [0.0, 3.0, 0.0, 1.0], Ia: [0.1, 0.1, 0.1], Id: [0.5, 0.5, 0.5], "
                          "Is: [1, 1, 1]}]\n")
    first, second = parse_assignment(_write(tmp_path, text)).scenes
    assert [li.position for li in first.lights] == [(0.0, 3.0, 0.0, 1.0)]
    assert second.lights[0].position == (-1.0, 2.0, 3.0, 1.0)
    # a single light: still merged into the default light, key by key
    text = _with_defaults(f"  light: {light}\n",
                          "    mesh: {kind: uv_sphere, stacks: 8, slices: 16}\n"
                          "    light: {position: [0.0, 3.0, 0.0, 1.0]}\n")
    first, _ = parse_assignment(_write(tmp_path, text)).scenes
    assert first.lights[0].position == (0.0, 3.0, 0.0, 1.0) and first.lights[0].Id[:3] == (0.8, 0.8, 0.8)


def test_a_scene_texture_of_another_source_replaces_the_defaults_one(tmp_path):
    text = _with_defaults("  textures: {pattern: {procedural: checker, cells: 4, filter: nearest}}\n",
                          "    mesh: {kind: uv_sphere, stacks: 8, slices: 16}\n"
                          "    light: {position: [1.0, 2.0, 3.0, 0.0], Ia: [0.2, 0.2, 0.2], Id: [0.8, 0.8, 0.8], "
                          "Is: [1, 1, 1]}\n"
                          "    textures: {pattern: {procedural: ramp, colors: [[0, 0, 0], [1, 1, 1]]}}\n")
    text = text.replace("    mesh: {kind: uv_sphere}\n",
                        "    mesh: {kind: uv_sphere}\n    textures: {pattern: {cells: 8}}\n")
    first, second = parse_assignment(_write(tmp_path, text)).scenes
    t1, t2 = dict(first.textures)["pattern"], dict(second.textures)["pattern"]
    assert t1.source == "procedural ramp" and t1.filter == "linear"  # replaced: nothing of the checker's kept
    assert t2.source == "procedural checker" and t2.filter == "nearest" and '"cells": 8' in t2.declared  # merged


def test_a_frame_override_follows_the_same_rule(tmp_path):
    """An animation frame's override over its scene merges as a scene over the defaults: lights: replaces light:."""
    text = VALID.replace('    tests: "Another sphere."\n', '    tests: "Another sphere."\n'
                         "    frames: {count: 2, overrides: [{}, {lights: [{position: [0.0, 3.0, 0.0, 1.0], "
                         "Ia: [0.1, 0.1, 0.1], Id: [0.5, 0.5, 0.5], Is: [1, 1, 1]}]}]}\n")
    second = parse_assignment(_write(tmp_path, text)).scenes[1]
    assert [f.lights[0].position for f in second.frames] == [(-1.0, 2.0, 3.0, 1.0), (0.0, 3.0, 0.0, 1.0)]


def test_python_tags_never_run(tmp_path):
    marker = tmp_path / "pwned"
    for tag in (f"!!python/object/apply:os.system ['touch {marker}']",
                f"!!python/object/new:subprocess.check_call [['touch', '{marker}']]",
                "!!python/name:os.system", "!!python/object:collections.OrderedDict {}"):
        text = VALID.replace("title: Blinn-Phong shading", f"title: {tag}")
        m = _error(tmp_path, text)
        assert f":{_line_of(text, 'title:')}:" in m and "is not allowed" in m and "!!python/" in m
        assert not marker.exists()


def test_file_name_must_match_the_assignment(tmp_path):
    (tmp_path / "assignments").mkdir()
    _write(tmp_path / "assignments", VALID, name="phong")
    with pytest.raises(SceneError) as exc:
        Course(tmp_path).load("phong")
    assert str(exc.value).startswith(f"{tmp_path / 'assignments' / 'phong.yaml'}:1:")


def test_unreadable_file(tmp_path):
    path = tmp_path / "blinn_phong.yaml"
    path.write_bytes(b"assignment: \xff\xfe\n")
    with pytest.raises(SceneError) as exc:
        parse_assignment(path)
    assert str(exc.value).startswith(f"{path}:")


def test_lighting_model_options_are_checked_by_the_model(tmp_path):
    """lighting_model: {name: MODEL, OPTION: value}: the model reads its options (grader.lighting); a model without
    options takes none; a wrong option is an error on the key's line; the options change the scene hashes."""
    a = parse_assignment(_write(tmp_path, VALID.replace("lighting_model: blinn_phong",
                                                        "lighting_model: {name: blinn_phong}")))
    assert a.lighting_model == "blinn_phong" and a.lighting_options == () and a.scenes[0].lighting_options == ()
    plain = parse_assignment(_write(tmp_path, VALID))
    assert plain.scenes[0].render_hash == a.scenes[0].render_hash  # no options: the hashes of before
    line = _line_of(VALID, "lighting_model")
    message = _error(tmp_path, VALID.replace("lighting_model: blinn_phong",
                                             "lighting_model: {name: blinn_phong, tone_map: reinhard}"))
    assert f":{line}: lighting_model: the blinn_phong model takes no options" in message
    assert "one of blinn_phong" in _error(tmp_path, VALID.replace("lighting_model: blinn_phong",
                                                                  "lighting_model: {name: pbr}"))
    assert "missing required key 'name'" in _error(tmp_path, VALID.replace("lighting_model: blinn_phong",
                                                                           "lighting_model: {tone_map: none}"))
    from grader.lighting import MODELS

    ct = MODELS["cook_torrance"]
    assert ct.read_options({"tone_map": "reinhard", "gamma": 2.2}) == (
        ("exposure", 1.0), ("gamma", 2.2), ("tone_map", "reinhard"))
    for bad, words in (({"tone_map": "filmic"}, "tone_map is one of none, reinhard, aces"),
                       ({"gamma": 0.5}, "gamma is a number from 1"), ({"exposure": 0}, "exposure is a number above 0"),
                       ({"fog": 1}, "unknown option fog")):
        with pytest.raises(ValueError, match=words):
            ct.read_options(bad)


def test_files_name_the_two_shaders(tmp_path):
    assert parse_assignment(_write(tmp_path, VALID)).files == ("shader.vert", "shader.frag")  # the default
    text = VALID.replace("lighting_model: blinn_phong\n", "lighting_model: blinn_phong\n"
                         "files: {vertex: phong.vert, fragment: phong.frag}\n")
    a = parse_assignment(_write(tmp_path, text))
    assert a.files == ("phong.vert", "phong.frag") and (a.vertex_file, a.fragment_file) == a.files
    one = VALID.replace("lighting_model: blinn_phong\n", "lighting_model: blinn_phong\nfiles: {fragment: main.fs}\n")
    assert parse_assignment(_write(tmp_path, one)).files == ("shader.vert", "main.fs")


@pytest.mark.parametrize("files, words", [
    ("{vertex: src/phong.vert}", "'src/phong.vert' is not a file name a submission can hold"),
    ("{vertex: .phong.vert}", "not a file name"),
    ("{fragment: case.yaml}", "not a file name"),
    ("{vertex: a.glsl, fragment: a.glsl}", "two names, not 'a.glsl' twice"),
    ("{vertex: a.vert, geometry: a.geom}", "unknown key 'geometry'"),
    ("[a.vert, a.frag]", "expected a mapping"),
])
def test_bad_files_name_the_line(tmp_path, files, words):
    text = VALID.replace("lighting_model: blinn_phong\n", f"lighting_model: blinn_phong\nfiles: {files}\n")
    m = _error(tmp_path, text)
    assert f":{_line_of(text, 'files:')}:" in m and words in m, m
