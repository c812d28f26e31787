"""grader/coverage.py: which lighting configurations a scene shows, from its geometry alone."""

from __future__ import annotations

import pytest

from grader import coverage, lighting
from grader.course.parse import parse_assignment

HEAD = """assignment: probe
title: probe
interface:
  attributes: {p: position, n: normal}
  uniforms:
    m: {type: mat4, value: model_matrix}
    lp: {type: %s, value: light.position_eye}
    kd: {type: vec3, value: material.Kd}
defaults:
  resolution: [128, 128]
  camera: {eye: [0.0, 0.0, 3.6], fov_y: 40, near: 0.5, far: 20}
  material: {Kd: [0.5, 0.5, 0.5]}
scenes:
"""


def scenes(tmp_path, body: str, position_type: str = "vec4"):
    return parse_assignment(tmp_path / "probe.yaml", HEAD % position_type + body)


def shares(scene, model="blinn_phong") -> dict:
    """Its shares, measured as for an assignment of ``model`` (Blinn-Phong's own configurations included)."""
    return coverage.scene_shares(scene, scene.mesh.build(), model=lighting.model(model))["shares"]


SPHERE = "{kind: uv_sphere, stacks: 48, slices: 96}"


def test_a_light_behind_the_object_is_seen_and_a_front_light_is_not(tmp_path):
    a = scenes(tmp_path, f"""
  - {{name: back, mesh: {SPHERE}, light: {{position: [0.05, 0.05, -1.0, 0.0]}}}}
  - {{name: front, mesh: {SPHERE}, light: {{position: [0.3, 0.5, 1.0, 0.0]}}}}
""")
    back, front = (shares(s) for s in a.scenes)
    assert back["light_behind"] > 0.02 and back["unlit_side"] > 0.5
    assert front["light_behind"] == 0.0 and front["unlit_side"] < 0.1
    assert back["directional_light"] < 0.5 < front["directional_light"] and front["point_light"] == 0.0


def test_scale_mesh_density_and_grazing_view(tmp_path):
    light = "light: {position: [0.3, 0.5, 1.0, 0.0]}"
    a = scenes(tmp_path, f"""
  - {{name: squashed, mesh: {SPHERE}, model: {{scale: [1.6, 0.5, 1.0]}}, {light}}}
  - {{name: uniform, mesh: {SPHERE}, model: {{scale: [1.3, 1.3, 1.3]}}, {light}}}
  - {{name: coarse, mesh: {{kind: uv_sphere, stacks: 6, slices: 8}}, {light}}}
  - {{name: flat, mesh: {{kind: box, size: 1.4}}, model: {{rotate: [{{axis: [1, 1, 0], degrees: 30}}]}}, {light}}}
  - {{name: smooth_cube, mesh: {{kind: cube, size: 1.4}}, model: {{rotate: [{{axis: [0, 1, 0], degrees: 35}}]}}, {light}}}
""")
    s = {sc.name: shares(sc) for sc in a.scenes}
    assert s["squashed"]["non_uniform_scale"] > 0.5 and s["uniform"]["non_uniform_scale"] == 0.0
    assert s["coarse"]["coarse_mesh"] == 1.0 and s["coarse"]["fine_mesh"] == 0.0
    assert s["uniform"]["fine_mesh"] > 0.9 and s["uniform"]["coarse_mesh"] == 0.0
    assert s["flat"]["coarse_mesh"] == 0.0 and s["flat"]["fine_mesh"] == 0.0  # flat faces: neither
    # a fine sphere's outline alone is no grazing view; a smooth cube's tilted normals are
    assert s["uniform"]["grazing_view"] < 0.02 < s["smooth_cube"]["grazing_view"]


def test_a_close_point_light(tmp_path):
    a = scenes(tmp_path, f"""
  - {{name: close, mesh: {SPHERE}, camera: {{eye: [2.0, 1.0, 3.0]}}, light: {{position: [0.3, 0.2, 1.5, 1.0]}}}}
  - {{name: far, mesh: {SPHERE}, camera: {{eye: [2.0, 1.0, 3.0]}}, light: {{position: [1.0, 1.0, 6.0, 1.0]}}}}
""")
    close, far = (shares(s) for s in a.scenes)
    assert close["close_light"] > 0.02 and far["close_light"] == 0.0
    assert close["point_light"] > 0.02 and far["point_light"] > 0.5 and far["directional_light"] == 0.0


@pytest.mark.parametrize("position_type, directional", [("vec4", None), ("vec3", "cannot tell")])
def test_holes_and_what_cannot_apply(tmp_path, position_type, directional):
    a = scenes(tmp_path, f"""
  - {{name: one, mesh: {SPHERE}, light: {{position: [0.3, 0.5, 2.0, 1.0]}}}}
  - {{name: two, mesh: {{kind: uv_sphere, stacks: 6, slices: 8}}, model: {{scale: [1.5, 0.6, 1.0]}},
     light: {{position: [-1.0, 0.5, 2.5, 1.0]}}}}
""", position_type)
    blinn_phong = lighting.model("blinn_phong")  # its model-specific configurations are measured
    per_scene = {s.name: [coverage.scene_shares(s, s.mesh.build(), clipped=0.0, model=blinn_phong)] for s in a.scenes}
    report = coverage.assignment_coverage(a, per_scene, blinn_phong)
    by = {c["name"]: c for c in report["configurations"]}
    assert by["point_light"]["shown_by"] == ["one", "two"]
    assert by["non_uniform_scale"]["shown_by"] == ["two"] and by["coarse_mesh"]["shown_by"] == ["two"]
    assert "light_behind" in report["holes"] and "clipped_sum" in report["holes"]
    if directional is None:
        assert "directional_light" in report["holes"] and by["directional_light"]["not_applicable"] is None
    else:
        assert "directional_light" not in report["holes"] and directional in by["directional_light"]["not_applicable"]
    assert set(report["holes"]) == {c["name"] for c in report["configurations"] if c["hole"]}



def test_without_a_lighting_model_only_the_geometric_configurations_are_measured(tmp_path):
    """No lighting_model: the light behind the object (|n·h|^shininess) and the clipped sum are a model's own
    terms, so they are "not measured", never a hole; the geometric ones are measured as for every assignment."""
    a = scenes(tmp_path, f"""
  - {{name: one, mesh: {SPHERE}, light: {{position: [0.3, 0.5, 2.0, 1.0]}}}}
""")
    per_scene = {s.name: [coverage.scene_shares(s, s.mesh.build(), clipped=0.0)] for s in a.scenes}
    assert per_scene["one"][0]["shares"]["light_behind"] is None
    report = coverage.assignment_coverage(a, per_scene)
    by = {c["name"]: c for c in report["configurations"]}
    for name in coverage.MODEL_SPECIFIC:
        assert not by[name]["hole"] and not by[name]["measured"] and "lighting_model" in by[name]["not_measured"]
    assert set(report["holes"]) <= set(coverage.GEOMETRIC) and "grazing_view" in report["holes"]
    assert by["point_light"]["shown_by"] == ["one"] and by["point_light"]["not_measured"] is None


def test_printed_coverage_never_reads_a_scene_as_a_configuration(tmp_path):
    """A course named its scenes light_behind and close_light: the printout names configurations by their
    labels only and scenes after the word "scene", so neither reads as the other."""
    import io

    from grader.calibrate.coverage import print_coverage

    a = scenes(tmp_path, f"""
  - {{name: light_behind, mesh: {SPHERE}, light: {{position: [0.3, 0.5, 2.0, 1.0]}}}}
  - {{name: close_light, mesh: {{kind: uv_sphere, stacks: 6, slices: 8}}, light: {{position: [0.2, 0.3, 1.3, 1.0]}}}}
""")
    blinn_phong = lighting.model("blinn_phong")
    per_scene = {s.name: [coverage.scene_shares(s, s.mesh.build(), clipped=0.0, model=blinn_phong)] for s in a.scenes}
    report = coverage.assignment_coverage(a, per_scene, blinn_phong)
    assert report["holes"]
    buf = io.StringIO()
    print_coverage(report, buf)
    text = buf.getvalue()
    for name in ("light_behind", "close_light"):
        for at in [i for i in range(len(text)) if text.startswith(name, i)]:
            before = text[max(0, at - 8):at]
            assert before.endswith("scene ") or before.endswith(", ") or before.endswith(": "), text
    assert "coverage HOLES: " in text and "light behind the object" in text.split("coverage HOLES: ")[1]
