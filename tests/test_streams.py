"""The color stream: per-vertex RGBA from an OBJ file's ``v x y z r g b`` records or a mesh's
``vertex_colors:``, checked when the YAML is read (no GL here: tests/test_courses.py grades a course whose
vertex shader reads it)."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from grader import meshes
from grader.course.model import MeshSpec
from grader.course.parse import parse_assignment
from grader.course.yamlcheck import SceneError
from grader.draw import mesh_for
from grader.interface import stream_types
from grader.planner import mesh_stream

QUAD = """\
# a quad, one colour per corner
v -1 -1 0 1 0 0
v 1 -1 0 0 1 0
v 1 1 0 0 0 1
v -1 1 0 1 1 1
vn 0 0 1
f 1//1 2//1 3//1 4//1
"""

YAML = textwrap.dedent("""\
    assignment: tint
    title: Vertex colours
    interface:
      attributes: {a_position: position, color: color}
      uniforms:
        u_mvp: {type: mat4, value: model_view_projection_matrix}
    scenes:
      - name: quad
        mesh: {kind: obj, file: models/quad.obj}
        camera: {eye: [0, 0, 3]}
      - name: sphere
        mesh: {kind: uv_sphere, stacks: 8, slices: 16, vertex_colors: by_normal}
        camera: {eye: [0, 0, 3]}
      - name: torus
        mesh: {kind: torus, vertex_colors: by_position}
        camera: {eye: [0, 1, 3]}
      - name: box
        mesh: {kind: box, vertex_colors: [0.25, 0.5, 0.75]}
        camera: {eye: [1, 1, 3]}
    """)


def _write(tmp_path, text=YAML, obj=QUAD, name="quad.obj"):
    (tmp_path / "assignments" / "models").mkdir(parents=True, exist_ok=True)
    (tmp_path / "assignments" / "models" / name).write_text(obj)
    path = tmp_path / "assignments" / "tint.yaml"
    path.write_text(text)
    return path


def _error(tmp_path, text=YAML, obj=QUAD) -> str:
    with pytest.raises(SceneError) as exc:
        parse_assignment(_write(tmp_path, text, obj))
    return str(exc.value)


def _line(text: str, needle: str) -> int:
    return next(i for i, ln in enumerate(text.split("\n"), 1) if needle in ln)


def test_an_obj_file_s_vertex_colours_are_the_stream(tmp_path):
    a = parse_assignment(_write(tmp_path))
    mesh = mesh_for(a.scene("quad"))
    by_position = {tuple(p[:2]): tuple(c) for p, c in zip(mesh.positions.tolist(), mesh.colors.tolist())}
    assert by_position == {(-1.0, -1.0): (1.0, 0.0, 0.0, 1.0), (1.0, -1.0): (0.0, 1.0, 0.0, 1.0),
                           (1.0, 1.0): (0.0, 0.0, 1.0, 1.0), (-1.0, 1.0): (1.0, 1.0, 1.0, 1.0)}
    assert mesh.colors.dtype == np.float32 and mesh_stream(mesh, "color") is mesh.colors
    assert stream_types("color") == ("vec3", "vec4")  # GL drops the alpha of a vec3 input


def test_vertex_colors_by_normal_by_position_or_one_colour(tmp_path):
    a = parse_assignment(_write(tmp_path))
    sphere = mesh_for(a.scene("sphere"))
    assert np.allclose(sphere.colors[:, :3], sphere.normals * 0.5 + 0.5, atol=1e-6) and (sphere.colors[:, 3] == 1).all()
    torus = mesh_for(a.scene("torus"))
    p = torus.positions.astype(np.float64)
    assert np.allclose(torus.colors[:, :3], (p - p.min(0)) / (p.max(0) - p.min(0)), atol=1e-6)
    assert torus.colors[:, :3].min() == 0.0 and torus.colors[:, :3].max() == 1.0
    box = mesh_for(a.scene("box"))
    assert (box.colors == np.float32([0.25, 0.5, 0.75, 1.0])).all()
    flat = meshes.with_vertex_colors(meshes._finish("flat", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 1]] * 3,
                                                    [[0, 1, 2]]), "by_position")
    assert flat.colors[:, 2].tolist() == [0.5] * 3  # an axis of no extent: 0.5


def test_vertex_colours_enter_the_mesh_s_identity_and_nothing_else_does(tmp_path):
    plain = MeshSpec("torus", ())
    assert plain.key() == '["torus", []]'  # the key every stored reference was built with
    coloured = {MeshSpec("torus", (), vertex_colors=v).key() for v in ("by_normal", "by_position", (1.0, 0.0, 0.0, 1.0))}
    assert len(coloured) == 3 and plain.key() not in coloured
    a = parse_assignment(_write(tmp_path))
    b = parse_assignment(_write(tmp_path / "b", YAML.replace("vertex_colors: by_normal", "vertex_colors: by_position")))
    assert a.scene("sphere").render_hash != b.scene("sphere").render_hash
    assert a.scene("torus").render_hash == b.scene("torus").render_hash


def test_a_mesh_without_colours_bound_to_the_stream_is_an_error_on_its_line(tmp_path):
    text = YAML.replace("{kind: torus, vertex_colors: by_position}", "{kind: torus}")
    m = _error(tmp_path, text)
    assert f"tint.yaml:{_line(text, '{kind: torus}')}: scenes[torus].mesh:" in m, m
    assert "attribute color takes the color stream, but the torus has no vertex colours" in m, m
    m = _error(tmp_path, obj=QUAD.replace(" 0 1 0\n", " 0\n", 1).replace("v 1 -1 0\n", "v 1 -1 0\n"))
    assert "quad.obj:3: this vertex has no colour but the first vertex (line 2) has one" in m, m
    assert f"tint.yaml:{_line(YAML, 'models/quad.obj')}: scenes[quad].mesh.file:" in m, m
    m = _error(tmp_path, obj=QUAD.replace("v 1 1 0 0 0 1", "v 1 1 0 0 0 255"))
    assert "quad.obj:4: a vertex colour is 0 to 1" in m, m
    plain = QUAD.replace(" 1 0 0\n", "\n").replace(" 0 1 0\n", "\n").replace(" 0 0 1\nv", "\nv").replace(" 1 1 1\n", "\n")
    m = _error(tmp_path, obj=plain)
    assert "the model quad.obj has no vertex colours" in m, m
    m = _error(tmp_path, YAML.replace("vertex_colors: by_normal", "vertex_colors: normal"))
    assert "expected by_normal or by_position, or a colour" in m, m


def test_a_course_that_binds_no_colour_reads_a_mixed_file_only_when_drawing(tmp_path):
    """Colours of an OBJ file matter only to a course that binds them: nothing is scanned at parse time, and the
    loader refuses the malformed file when it is drawn, naming its line."""
    text = YAML.replace("attributes: {a_position: position, color: color}", "attributes: {a_position: position}")
    mixed = QUAD.replace("v 1 1 0 0 0 1", "v 1 1 0")
    a = parse_assignment(_write(tmp_path, text, mixed))
    with pytest.raises(meshes.MeshError, match=r"quad\.obj:4: this vertex has no colour"):
        a.scene("quad").mesh.build()


# --------------------------------------------------------------------------- graded on GL

GOURAUD = textwrap.dedent("""\
    assignment: gouraud
    title: Gouraud shading of painted models
    files: {vertex: gouraud.vert, fragment: gouraud.frag}
    interface:
      attributes: {aPos: position, aNormal: normal, aColor: color}
      uniforms:
        mvp: {type: mat4, value: model_view_projection_matrix}
        nmat: {type: mat3, value: normal_matrix}
        toLight: {type: vec3, value: light.direction_eye}
        lightColor: {type: vec3, value: light.Id}
    defaults:
      resolution: [96, 96]
      camera: {eye: [1.5, 1.2, 3.0]}
    scenes:
      - name: painted_quad
        mesh: {kind: obj, file: models/quad.obj}
        light: {position: [0.3, 0.4, 1.0, 0.0], Id: [1.0, 1.0, 1.0]}
      - name: torus_by_normal
        mesh: {kind: torus, vertex_colors: by_normal}
        light: {position: [-0.5, 1.0, 0.6, 0.0], Id: [0.9, 0.9, 0.9]}
    """)

GOURAUD_VERT = textwrap.dedent("""\
    #version 330 core
    in vec3 aPos;
    in vec3 aNormal;
    in vec4 aColor;
    uniform mat4 mvp;
    uniform mat3 nmat;
    uniform vec3 toLight;
    uniform vec3 lightColor;
    out vec3 shade;
    void main() {
        vec3 n = normalize(nmat * aNormal);
        shade = aColor.rgb * (0.15 + max(dot(n, toLight), 0.0) * lightColor);
        gl_Position = mvp * vec4(aPos, 1.0);
    }
    """)

GOURAUD_FRAG = textwrap.dedent("""\
    #version 330 core
    in vec3 shade;
    out vec4 o;
    void main() { o = vec4(shade, 1.0); }
    """)


def test_a_gouraud_course_of_vertex_colours_and_light_direction_eye_is_graded_right(tmp_path, worker):
    """Lighting per vertex from light.direction_eye, the albedo the vertex colour, its own file names: the
    solution's references build, it passes, the light reversed and the colour ignored fail."""
    from grader import runner
    from grader.course import Course
    from grader.reference.command import build
    from grader.result import Status

    home = tmp_path / "gouraud_course"
    _write(home, GOURAUD).rename(home / "assignments" / "gouraud.yaml")
    solution = home / "reference" / "solutions" / "gouraud"
    solution.mkdir(parents=True)
    (solution / "gouraud.vert").write_text(GOURAUD_VERT)
    (solution / "gouraud.frag").write_text(GOURAUD_FRAG)
    course = Course(home)
    assert build(worker, course, [course.load("gouraud")], handouts=True) == 0
    assert "`gouraud.vert` (the vertex shader)" in (home / "assignments" / "gouraud.md").read_text()

    def grade(vert: str):
        folder = tmp_path / f"submission{len(list(tmp_path.iterdir()))}"
        folder.mkdir()
        (folder / "gouraud.vert").write_text(vert)
        (folder / "gouraud.frag").write_text(GOURAUD_FRAG)
        (a,) = runner.grade_folder(folder, "gouraud", runner.Options(course), worker=worker).result.assignments
        return a

    assert grade(GOURAUD_VERT).status is Status.PASSED
    reversed_light = grade(GOURAUD_VERT.replace("dot(n, toLight)", "dot(n, -toLight)"))
    assert reversed_light.status is Status.FAILED and reversed_light.score == 0
    uncoloured = grade(GOURAUD_VERT.replace("aColor.rgb * ", "vec3(0.8) * "))
    assert uncoloured.status is Status.FAILED and uncoloured.score == 0
