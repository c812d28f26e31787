"""A course in the shapes real courses use, written here from scratch (not one of examples/), driven only
through the command line as an instructor and a student would, with no Python of its own:

- ``webgl_sun``: WebGL 1 (no ``#version`` line), the course's own file names, a directional light handed
  over as ``light.travel_eye`` (the way its light travels, in eye space), Blinn-Phong per fragment;
- ``painted_gouraud``: GLSL 1.20, Gouraud shading (lit per vertex), the albedo from a ``color`` stream (an
  OBJ's ``v x y z r g b`` lines and ``vertex_colors:``), the light as ``light.direction_eye``.

Each builds its references from its solution, verifies, passes its solution and a correct variant written
another way, and fails the subtle mistakes; a submission under the default names is told the course's.
"""

from __future__ import annotations

import json
import textwrap

import pytest

from conftest import run_cli

WEBGL_SUN = textwrap.dedent("""\
    assignment: webgl_sun
    title: Blinn-Phong under the sun, in WebGL 1
    order: 1
    files: {vertex: sun.vs, fragment: sun.fs}
    interface:
      glsl: ["100"]
      attributes: {aVertex: position, aNormal: normal}
      uniforms:
        uModelView: {type: mat4, value: model_view_matrix}
        uProjection: {type: mat4, value: projection_matrix}
        uNormalMatrix: {type: mat3, value: normal_matrix}
        uSunTravel: {type: vec3, value: light.travel_eye}
        uSunColor: {type: vec3, value: light.Id}
        uSky: {type: vec3, value: light.Ia}
        uAlbedo: {type: vec3, value: material.Kd}
        uGloss: {type: vec3, value: material.Ks}
        uPower: {type: float, value: material.shininess}
    defaults:
      resolution: [128, 128]
      camera: {eye: [0.0, 0.0, 3.6], fov_y: 40}
    scenes:
      - name: sun_from_the_side
        tests: "A sphere under a low sun, seen off the z axis: shows whether l is the negated travel, in eye space."
        points: 2
        mesh: {kind: uv_sphere, stacks: 40, slices: 80}
        camera: {eye: [2.4, 1.4, 2.2]}
        light: {position: [1.4, 0.6, 0.9, 0.0], Ia: [0.1, 0.1, 0.12], Id: [1.0, 0.95, 0.85]}
        material: {Kd: [0.2, 0.45, 0.75], Ks: [0.6, 0.6, 0.6], shininess: 30}
      - name: squashed_torus
        tests: "A torus scaled unevenly: shows whether the normal goes through uNormalMatrix."
        points: 1
        mesh: {kind: torus, major_radius: 1.0, minor_radius: 0.4}
        model: {rotate: [{axis: [1, 0, 0], degrees: 60}], scale: [1.3, 0.5, 1.0]}
        camera: {eye: [0.6, 1.5, 4.6]}
        light: {position: [-0.8, 1.2, 1.4, 0.0], Ia: [0.08, 0.08, 0.08], Id: [0.9, 0.9, 0.9]}
        material: {Kd: [0.7, 0.5, 0.2], Ks: [0.5, 0.5, 0.5], shininess: 50}
    """)

SUN_VS = """precision mediump float;
attribute vec3 aVertex;
attribute vec3 aNormal;
uniform mat4 uModelView;
uniform mat4 uProjection;
uniform mat3 uNormalMatrix;
varying vec3 vNormal;
varying vec3 vEye;
void main() {
    vec4 p = uModelView * vec4(aVertex, 1.0);
    vNormal = uNormalMatrix * aNormal;
    vEye = p.xyz;
    gl_Position = uProjection * p;
}
"""

SUN_FS = """precision mediump float;
uniform vec3 uSunTravel;
uniform vec3 uSunColor;
uniform vec3 uSky;
uniform vec3 uAlbedo;
uniform vec3 uGloss;
uniform float uPower;
varying vec3 vNormal;
varying vec3 vEye;
void main() {
    vec3 n = normalize(vNormal);
    vec3 l = -uSunTravel;
    vec3 h = normalize(l + normalize(-vEye));
    float d = max(dot(n, l), 0.0);
    float s = d > 0.0 ? pow(max(dot(n, h), 0.0), uPower) : 0.0;
    gl_FragColor = vec4(uSky * uAlbedo + d * uSunColor * uAlbedo + s * uSunColor * uGloss, 1.0);
}
"""

# the same shading written another way: an explicit #version 100, highp, the half vector from unnormalised
# parts, the terms in another order
SUN_FS_VARIANT = """#version 100
precision highp float;
uniform vec3 uSunTravel, uSunColor, uSky, uAlbedo, uGloss;
uniform float uPower;
varying vec3 vNormal;
varying vec3 vEye;
void main()
{
    vec3 toSun = normalize(-uSunTravel);
    vec3 n = normalize(vNormal);
    vec3 halfway = normalize(toSun * length(vEye) - vEye);
    float lambert = clamp(dot(toSun, n), 0.0, 1.0);
    vec3 colour = uAlbedo * (uSky + uSunColor * lambert);
    if (lambert > 0.0)
        colour += uGloss * uSunColor * pow(max(dot(halfway, n), 0.0), uPower);
    gl_FragColor = vec4(colour, 1.0);
}
"""

PAINTED_GOURAUD = textwrap.dedent("""\
    assignment: painted_gouraud
    title: Gouraud shading of painted models, in GLSL 1.20
    order: 2
    files: {vertex: paint_vertex.glsl, fragment: paint_fragment.glsl}
    interface:
      glsl: ["120"]
      attributes: {inPosition: position, inNormal: normal, inColour: color}
      uniforms:
        mv: {type: mat4, value: model_view_matrix}
        proj: {type: mat4, value: projection_matrix}
        nmat: {type: mat3, value: normal_matrix}
        towardsLight: {type: vec3, value: light.direction_eye}
        lightColour: {type: vec3, value: light.Id}
        ambientLight: {type: vec3, value: light.Ia}
    defaults:
      resolution: [128, 128]
      camera: {eye: [0.0, 0.0, 3.6], fov_y: 40}
    scenes:
      - name: painted_cube
        tests: "A cube coloured by position: shows whether the albedo is the vertex colour."
        points: 1
        mesh: {kind: cube, size: 1.6, vertex_colors: by_position}
        model: {rotate: [{axis: [0, 1, 0], degrees: 35}, {axis: [1, 0, 0], degrees: 25}]}
        camera: {eye: [-1.2, 1.6, 3.3]}
        light: {position: [0.7, 1.3, 1.1, 0.0], Ia: [0.15, 0.15, 0.15], Id: [0.9, 0.9, 0.9]}
      - name: painted_patch
        tests: "A patch painted in the model file, seen from above: shows whether l is light.direction_eye as given."
        points: 1
        mesh: {kind: obj, file: models/patch.obj}
        model: {rotate: [{axis: [1, 0, 0], degrees: -50}]}
        camera: {eye: [0.4, 1.0, 3.0]}
        light: {position: [-0.6, 0.9, 0.8, 0.0], Ia: [0.1, 0.1, 0.1], Id: [1.0, 1.0, 1.0]}
    """)

# a 4 x 4 patch of quads, bent, each vertex painted in the file (v x y z r g b)
def _patch_obj() -> str:
    lines, n = ["# a bent patch, painted per vertex"], 5
    for j in range(n):
        for i in range(n):
            x, y = -1.2 + 2.4 * i / (n - 1), -1.2 + 2.4 * j / (n - 1)
            z = 0.25 * (x * x - y * y)
            lines.append(f"v {x:.4f} {y:.4f} {z:.4f} {0.2 + 0.6 * i / (n - 1):.3f} {0.8 - 0.5 * j / (n - 1):.3f} 0.35")
    for j in range(n):
        for i in range(n):
            x, y = -1.2 + 2.4 * i / (n - 1), -1.2 + 2.4 * j / (n - 1)
            nx, ny, nz = -0.5 * x, 0.5 * y, 1.0
            length = (nx * nx + ny * ny + nz * nz) ** 0.5
            lines.append(f"vn {nx / length:.5f} {ny / length:.5f} {nz / length:.5f}")
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = j * n + i + 1, j * n + i + 2, (j + 1) * n + i + 2, (j + 1) * n + i + 1
            lines.append(f"f {a}//{a} {b}//{b} {c}//{c}")
            lines.append(f"f {a}//{a} {c}//{c} {d}//{d}")
    return "\n".join(lines) + "\n"


PAINT_VERTEX = """#version 120
attribute vec3 inPosition;
attribute vec3 inNormal;
attribute vec4 inColour;
uniform mat4 mv;
uniform mat4 proj;
uniform mat3 nmat;
uniform vec3 towardsLight;
uniform vec3 lightColour;
uniform vec3 ambientLight;
varying vec3 shade;
void main()
{
    vec3 n = normalize(nmat * inNormal);
    shade = inColour.rgb * (ambientLight + max(dot(n, towardsLight), 0.0) * lightColour);
    gl_Position = proj * (mv * vec4(inPosition, 1.0));
}
"""

PAINT_FRAGMENT = """#version 120
varying vec3 shade;
void main() { gl_FragColor = vec4(shade, 1.0); }
"""

# the same per-vertex lighting written another way: the colour multiplied last, gl_FragData[0], a helper
PAINT_VERTEX_VARIANT = """#version 120
attribute vec3 inPosition, inNormal;
attribute vec4 inColour;
uniform mat4 mv, proj;
uniform mat3 nmat;
uniform vec3 towardsLight, lightColour, ambientLight;
varying vec4 shade;
float lambert(vec3 normal) { return clamp(dot(normalize(normal), normalize(towardsLight)), 0.0, 1.0); }
void main()
{
    vec3 light = ambientLight + lightColour * lambert(nmat * inNormal);
    shade = vec4(light, 1.0) * inColour;
    gl_Position = proj * mv * vec4(inPosition, 1.0);
}
"""

PAINT_FRAGMENT_VARIANT = """#version 120
varying vec4 shade;
void main() { gl_FragData[0] = vec4(shade.rgb, 1.0); }
"""


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    """The course folder an instructor writes: YAML, one model, the solutions; references built by the CLI."""
    home = tmp_path_factory.mktemp("held_out_course")
    (home / "assignments" / "models").mkdir(parents=True)
    (home / "assignments" / "webgl_sun.yaml").write_text(WEBGL_SUN)
    (home / "assignments" / "painted_gouraud.yaml").write_text(PAINTED_GOURAUD)
    (home / "assignments" / "models" / "patch.obj").write_text(_patch_obj())
    for name, files in {"webgl_sun": {"sun.vs": SUN_VS, "sun.fs": SUN_FS},
                        "painted_gouraud": {"paint_vertex.glsl": PAINT_VERTEX,
                                            "paint_fragment.glsl": PAINT_FRAGMENT}}.items():
        folder = home / "reference" / "solutions" / name
        folder.mkdir(parents=True)
        for file, text in files.items():
            (folder / file).write_text(text)
    built = run_cli("--course", home, "reference", "build", timeout=600)
    assert built.returncode == 0, built.stdout + built.stderr
    return home


def _check(course, tmp_path, assignment: str, files: dict[str, str]) -> tuple[int, dict, str]:
    """`grader check` of one submission holding ``assignment``'s files: (exit status, its document, its output)."""
    folder = tmp_path / "submission" / assignment
    folder.mkdir(parents=True)
    for name, text in files.items():
        (folder / name).write_text(text)
    out = tmp_path / "result.json"
    r = run_cli("--course", course, "check", tmp_path / "submission", "--assignment", assignment, "--json", out)
    assert "Traceback" not in r.stdout + r.stderr, r.stderr
    (document,) = json.loads(out.read_text())["assignments"]
    return r.returncode, document, r.stdout + r.stderr


def test_the_course_builds_and_verifies_from_data_alone(course):
    verify = run_cli("--course", course, "reference", "verify")
    assert verify.returncode == 0, verify.stdout + verify.stderr
    handout = (course / "assignments" / "webgl_sun.md").read_text()
    assert "`sun.vs`" in handout and "`sun.fs`" in handout and "uSunTravel" in handout
    assert "`paint_vertex.glsl`" in (course / "assignments" / "painted_gouraud.md").read_text()


@pytest.mark.parametrize("assignment, files", [
    ("webgl_sun", {"sun.vs": SUN_VS, "sun.fs": SUN_FS_VARIANT}),
    ("painted_gouraud", {"paint_vertex.glsl": PAINT_VERTEX_VARIANT, "paint_fragment.glsl": PAINT_FRAGMENT_VARIANT}),
], ids=["webgl_sun", "painted_gouraud"])
def test_a_correct_submission_written_another_way_passes(course, tmp_path, assignment, files):
    status, document, output = _check(course, tmp_path, assignment, files)
    assert status == 0 and document["status"] == "passed", output
    assert document["score"] == document["max_score"]


@pytest.mark.parametrize("assignment, files, failing", [
    # the travel used as the vector towards the light: lit from the wrong side
    ("webgl_sun", {"sun.vs": SUN_VS, "sun.fs": SUN_FS.replace("vec3 l = -uSunTravel;", "vec3 l = uSunTravel;")},
     {"sun_from_the_side", "squashed_torus"}),
    # the normal by the model-view matrix: only the unevenly scaled torus shows it
    ("webgl_sun", {"sun.vs": SUN_VS.replace("uNormalMatrix * aNormal", "mat3(uModelView) * aNormal"), "sun.fs": SUN_FS},
     {"squashed_torus"}),
    # the vertex colour ignored
    ("painted_gouraud", {"paint_vertex.glsl": PAINT_VERTEX.replace("inColour.rgb * ", "vec3(0.7) * "),
                         "paint_fragment.glsl": PAINT_FRAGMENT}, {"painted_cube", "painted_patch"}),
    # light.direction_eye negated, as if it were the travel
    ("painted_gouraud", {"paint_vertex.glsl": PAINT_VERTEX.replace("dot(n, towardsLight)", "dot(n, -towardsLight)"),
                         "paint_fragment.glsl": PAINT_FRAGMENT}, {"painted_cube", "painted_patch"}),
], ids=["travel_not_negated", "normal_by_model_view", "colour_ignored", "direction_negated"])
def test_a_subtle_mistake_fails_the_scenes_that_show_it(course, tmp_path, assignment, files, failing):
    status, document, output = _check(course, tmp_path, assignment, files)
    assert status == 1 and document["status"] == "failed", output
    assert {s["name"] for s in document["scenes"] if not s["passed"]} == failing


def test_fixed_function_state_is_refused_on_the_student_s_line(course, tmp_path):
    vertex = PAINT_VERTEX.replace("gl_Position = proj * (mv * vec4(inPosition, 1.0));", "gl_Position = ftransform();")
    status, document, output = _check(course, tmp_path, "painted_gouraud",
                                      {"paint_vertex.glsl": vertex, "paint_fragment.glsl": PAINT_FRAGMENT})
    assert status == 1 and document["status"] == "compile_error", output
    line = next(i for i, text in enumerate(vertex.splitlines(), 1) if "ftransform" in text)
    assert "ftransform" in output and f"paint_vertex.glsl:{line}" in output, output


def test_a_submission_under_the_default_names_is_told_the_course_s(course, tmp_path):
    status, document, output = _check(course, tmp_path, "webgl_sun", {"shader.vert": SUN_VS, "shader.frag": SUN_FS})
    assert status == 1 and document["score"] == 0
    assert "sun.vs" in output and "sun.fs" in output, output
