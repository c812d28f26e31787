"""A textured assignment written as another course would: its own PNG, its own GLSL names, graded right.

A course folder under tmp_path (GRADER_HOME) declares a decal: a diffuse map read from its own PNG
through `in vec2 a_st` and `uniform sampler2D u_decal`, modulating a Lambert term under a struct
light. Its references are built by the real CLI; its solution and a correct shader written another
way pass; the classic texture mistakes (v flipped, the coordinates never passed on, the map never
read) fail; and the PNG's bytes are part of what makes a reference: a changed picture is a stale
reference, never a silent pass.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import course_env, run_cli, write_files

DECAL = """assignment: decal
title: A decal on a sphere
interface:
  glsl: ["330 core"]
  attributes: {a_pos: position, a_nrm: normal, a_st: texcoord}
  uniforms:
    u_mv: {type: mat4, value: model_view_matrix}
    u_p: {type: mat4, value: projection_matrix}
    u_nmat: {type: mat3, value: normal_matrix}
    u_sun.dir: {type: vec3, value: light.position_eye}
    u_sun.colour: {type: vec3, value: light.Id}
    u_decal: {type: sampler2D, value: textures.decal}
textures:
  decal: {file: textures/decal.png, wrap: repeat, filter: linear, mipmaps: true}
defaults:
  resolution: [96, 96]
  mesh: {kind: uv_sphere, stacks: 32, slices: 64}
  camera: {eye: [0.0, 0.0, 3.2]}
scenes:
  - name: front
    light: {position: [0.3, 0.5, 1.0, 0.0], Id: [1.0, 1.0, 1.0]}
  - name: turned
    model: {rotate: [{axis: [0, 1, 0], degrees: 70}, {axis: [1, 0, 0], degrees: 25}]}
    light: {position: [-0.4, 0.8, 1.0, 0.0], Id: [0.9, 0.85, 0.8]}
"""

VERT = """#version 330 core
in vec3 a_pos;
in vec3 a_nrm;
in vec2 a_st;
uniform mat4 u_mv, u_p;
uniform mat3 u_nmat;
out vec3 v_n;
out vec2 v_st;
void main()
{
    v_n = u_nmat * a_nrm;
    v_st = a_st;
    gl_Position = u_p * u_mv * vec4(a_pos, 1.0);
}
"""

FRAG = """#version 330 core
struct Sun { vec3 dir; vec3 colour; };
uniform Sun u_sun;
uniform sampler2D u_decal;
in vec3 v_n;
in vec2 v_st;
out vec4 o_colour;
void main()
{
    vec3 albedo = texture(u_decal, v_st).rgb;
    float lambert = max(dot(normalize(v_n), normalize(u_sun.dir)), 0.0);
    o_colour = vec4(albedo * (0.15 + lambert * u_sun.colour), 1.0);
}
"""

# the same shading, written otherwise: the albedo read late, the light term factored
OTHER = FRAG.replace("""    vec3 albedo = texture(u_decal, v_st).rgb;
    float lambert = max(dot(normalize(v_n), normalize(u_sun.dir)), 0.0);
    o_colour = vec4(albedo * (0.15 + lambert * u_sun.colour), 1.0);""",
                     """    vec3 n = v_n * inversesqrt(dot(v_n, v_n));
    vec3 light = vec3(0.15) + u_sun.colour * clamp(dot(n, normalize(u_sun.dir)), 0.0, 1.0);
    o_colour = vec4(light, 1.0) * vec4(texture(u_decal, v_st).rgb, 1.0);""")

MISTAKES = {
    "v_flipped": (VERT, FRAG.replace("texture(u_decal, v_st)", "texture(u_decal, vec2(v_st.x, 1.0 - v_st.y))")),
    "coordinates_not_passed": (VERT.replace("v_st = a_st;", "v_st = vec2(0.0);"), FRAG),
    "map_never_read": (VERT, FRAG.replace("texture(u_decal, v_st).rgb", "vec3(0.6) + 0.0 * texture(u_decal, v_st).rgb")),
}


def _decal_png(path: Path, seed: int = 0) -> None:
    """A 64x64 picture with no symmetry a mistake could hide behind: bands of colour and a diagonal."""
    y, x = np.mgrid[0:64, 0:64]
    rgb = np.stack([(x * 4) % 256, (y * 4 + 40 * (x // 16)) % 256, ((x + y) * 2 + seed) % 256], axis=-1)
    rgb[(x - y) % 21 < 3] = (250, 250, 250)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(rgb.astype(np.uint8)).save(path)




@pytest.fixture(scope="module")
def course(tmp_path_factory):
    root = tmp_path_factory.mktemp("textured_course")
    write_files(root, {"assignments/decal.yaml": DECAL, "reference/solutions/decal/shader.vert": VERT,
                  "reference/solutions/decal/shader.frag": FRAG})
    _decal_png(root / "assignments" / "textures" / "decal.png")
    r = run_cli("reference", "build", env=course_env(root))
    assert r.returncode == 0, r.stdout + r.stderr
    return root


def _check(course: Path, vert: str, frag: str, folder: Path) -> tuple[int, dict]:
    write_files(folder, {"shader.vert": vert, "shader.frag": frag})
    r = run_cli("check", folder, "--assignment", "decal", "--json", folder / "r.json", env=course_env(course))
    assert "Traceback" not in r.stdout + r.stderr, r.stderr
    return r.returncode, json.loads((folder / "r.json").read_text())["assignments"][0]


def test_the_solution_and_a_shader_written_otherwise_pass(course, tmp_path):
    for name, frag in (("solution", FRAG), ("other", OTHER)):
        code, doc = _check(course, VERT, frag, tmp_path / name)
        assert code == 0 and doc["status"] == "passed", (name, doc)
        assert doc["errors"] == [] and doc["warnings"] == []
        assert all(s["failing_fraction"] <= 0.002 for s in doc["scenes"]), name


@pytest.mark.parametrize("mistake", sorted(MISTAKES))
def test_the_texture_mistakes_fail(course, tmp_path, mistake):
    vert, frag = MISTAKES[mistake]
    code, doc = _check(course, vert, frag, tmp_path / mistake)
    assert code == 1 and doc["status"] == "failed"
    assert doc["score"] == 0, [(s["name"], s["failing_fraction"]) for s in doc["scenes"]]
    assert all(s["failing_fraction"] > 0.05 for s in doc["scenes"]), [s["failing_fraction"] for s in doc["scenes"]]


def test_the_picture_is_part_of_the_reference(course, tmp_path):
    """Another PNG under the same name: the stored references no longer match their scenes."""
    import shutil

    changed = tmp_path / "changed"
    shutil.copytree(course, changed)
    r = run_cli("reference", "verify", env=course_env(changed))
    assert r.returncode == 0, r.stdout
    _decal_png(changed / "assignments" / "textures" / "decal.png", seed=90)
    r = run_cli("reference", "verify", env=course_env(changed))
    assert r.returncode == 1
    assert r.stdout.count("STALE") == 2  # both scenes read the decal
