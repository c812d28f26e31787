"""The planner: what a scene needs, derived from its declaration and the compiled program; and
that the renderer allocates and uploads only that (real renders, in the shared worker)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import ASSIGNMENTS, COURSE, ROOT
from grader.planner import plan_scene
from grader.course import Course

SPHERE_PROGRAM = {"model_matrix": (0x8B5C, 1), "view_matrix": (0x8B5C, 1), "projection_matrix": (0x8B5C, 1),
                  "light_position": (0x8B52, 1), "Kd": (0x8B52, 1)}


def _scene(assignment="blinn_phong", index=0):
    return COURSE.load(assignment).scenes[index]


def test_plan_follows_the_declaration_and_the_program():
    scene = _scene()
    mesh = scene.mesh.build()
    plan = plan_scene(scene, mesh, SPHERE_PROGRAM, {"position", "normal"})
    assert plan.resolution == tuple(scene.resolution)
    assert plan.samples == 0 and not plan.coverage_pass  # no MSAA declared: no multisample target
    assert plan.float_target
    # the interface binds position and normal; the program reads both
    assert [(n, s) for n, s, _ in plan.attributes] == [("position", "position"), ("normal", "normal")]
    assert {n for n, _ in plan.uniforms} == set(SPHERE_PROGRAM)
    # everything else the scene sets was removed by the compiler: not uploaded
    assert "Ks" in scene.uniforms() and "Ks" not in {n for n, _ in plan.uniforms}


def test_a_uniform_of_another_type_is_never_uploaded():
    scene = _scene()
    program = dict(SPHERE_PROGRAM, Kd=(0x8B51, 1))  # declared vec3 by the student; the interface says vec4
    plan = plan_scene(scene, scene.mesh.build(), program, {"position", "normal"})
    assert "Kd" not in {n for n, _ in plan.uniforms} and "Kd" in scene.uniforms()


def test_plan_msaa_is_capped_and_needs_a_coverage_pass():
    scene = dataclasses.replace(_scene(), msaa=4)
    mesh = scene.mesh.build()
    plan = plan_scene(scene, mesh, SPHERE_PROGRAM, {"position", "normal", "texcoord"}, max_samples=2)
    assert plan.samples == 2 and plan.coverage_pass
    # texcoord is read by the program but not declared by the interface: never bound
    assert [s for _, s, _ in plan.attributes] == ["position", "normal"]
    preview = plan_scene(scene, mesh, SPHERE_PROGRAM, set(), detect_nonfinite=False)
    assert not preview.float_target and preview.attributes == ()
    assert plan_scene(scene, mesh, SPHERE_PROGRAM, set(), msaa=0).samples == 0


def test_scene_uniforms_and_arrays_follow_the_interface():
    cel = _scene("cel")
    plan = plan_scene(cel, cel.mesh.build(), {"cel_levels": (0x1404, 1)}, {"position"})
    assert [n for n, _ in plan.uniforms] == ["cel_levels"]
    multi = _scene("multi_light")
    assert plan_scene(multi, multi.mesh.build(), {}, set()).uniforms == ()  # a program that kept none
    # a shrunk array (the compiler kept 3 of 8) is still uploaded: its first elements
    plan = plan_scene(multi, multi.mesh.build(), {"light_position": (0x8B52, 3)}, set())
    assert [n for n, _ in plan.uniforms] == ["light_position"]
    # a scalar where the interface has an array is fine; an array where it has one value is not
    blinn = _scene()
    plan = plan_scene(blinn, blinn.mesh.build(), {"Kd": (0x8B52, 4)}, set())
    assert plan.uniforms == ()


def plan_probe(state, progress, assignment: str, vertex: str, fragment: str) -> dict:
    """Worker job: grade-like draws of every scene, reporting what the renderer allocated and uploaded."""
    from grader.draw import render_scene
    from grader.jobs import assignment_for

    r = state.renderer
    a = assignment_for(state, COURSE, assignment)
    program = r.build(vertex, fragment)
    buffers, rewrites = {}, []
    try:
        for scene in a.scenes[:3]:
            # the worker keeps a mesh's streams for every later job: another assignment on the same mesh
            # (a textured one) may have uploaded its texcoords already; start this mesh afresh
            r.drop_mesh(scene.mesh.key())
            render_scene(r, program, scene)
            before = dict(r.stats)
            render_scene(r, program, scene)  # the same scene again: nothing to upload
            rewrites.append(r.stats["uniform_writes"] - before["uniform_writes"])
            buffers[scene.name] = sorted(r._meshes[scene.mesh.key()][0])
        # an 8-bit preview equals the quantised float render
        scene = a.scenes[0]
        f8 = render_scene(r, program, scene, detect_nonfinite=False)
        f32 = render_scene(r, program, scene)
        from grader.compare import quantize

        same8 = bool(np.array_equal(f8.color, quantize(f32.color)))
    finally:
        r.release(program)
    return {"rewrites": rewrites, "buffers": buffers, "same8": same8, "attributes": sorted(program.attributes),
            "stats": dict(r.stats)}


@pytest.fixture(scope="module")
def probe(worker):
    vert = (ROOT / "reference" / "solutions" / "blinn_phong" / "shader.vert").read_text()
    frag = (ROOT / "reference" / "solutions" / "blinn_phong" / "shader.frag").read_text()
    res = worker.call(plan_probe, timeout=120, assignment="blinn_phong", vertex=vert, fragment=frag)
    if res.status != "ok" and "No module named 'test_planner'" in res.detail:
        pytest.skip("the worker cannot import test modules")
    assert res.status == "ok", res.detail
    return res.value


def test_an_rgba8_preview_equals_the_quantised_float_render(probe):
    assert probe["same8"]


def test_only_needed_streams_uploaded(probe):
    assert "texcoord" not in probe["attributes"]
    for streams in probe["buffers"].values():
        assert "texcoord" not in streams  # the UV sphere has texcoords; the interface binds none
        assert {"position", "normal"} <= set(streams)


def test_unchanged_uniforms_not_rewritten(probe):
    assert probe["rewrites"] == [0, 0, 0]  # the second draw of each scene changed nothing
    assert probe["stats"]["uniform_writes_skipped"] > 0 and probe["stats"]["uniform_writes"] > 0


def test_grading_a_submission_passes_with_plans(grade_folder):
    doc = grade_folder(ROOT / "reference" / "solutions", "blinn_phong")
    assert doc["assignments"][0]["status"] == "passed"
    assert all(s["passed"] for s in doc["assignments"][0]["scenes"])


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_every_render_plans_its_declared_streams_and_size(assignment):
    for render in (r for s in COURSE.load(assignment).scenes for r in s.renders):
        mesh = render.mesh.build()
        everything = {name for name, _ in render.interface.attributes}
        plan = plan_scene(render, mesh, {}, everything)
        assert plan.resolution == render.resolution and plan.mesh_key == render.mesh.key()
        # every declared stream the mesh has is bound (a program that reads them all)
        assert {n for n, _, _ in plan.attributes} == {n for n, s in render.interface.attributes
                                                        if s != "tangent" or mesh.tangents is not None}


# --- the graded-document cache (grader/cache.py): a rerun of unchanged work is answered from disk

def _sources(frag_extra: bytes = b""):
    from grader.grading import Sources

    return Sources((ROOT / "reference/solutions/blinn_phong/shader.vert").read_bytes(),
                   (ROOT / "reference/solutions/blinn_phong/shader.frag").read_bytes() + frag_extra)


def test_cache_key_changes_with_what_decides_the_result(tmp_path):
    import shutil

    from grader import cache
    from grader.refstore import ReferenceStore

    a = COURSE.load("blinn_phong")
    store = ReferenceStore(COURSE.images_dir, COURSE.solutions_dir)
    key = cache.grading_key(a, _sources(), store, "llvmpipe")
    assert key == cache.grading_key(a, _sources(), store, "llvmpipe")
    assert key != cache.grading_key(a, _sources(b"\n// changed\n"), store, "llvmpipe")
    assert key != cache.grading_key(a, _sources(), store, "another renderer")
    # a threshold edit in the YAML (no render hash changes) is a different key too
    d = tmp_path / "assignments"
    shutil.copytree(ROOT / "assignments", d)
    y = d / "blinn_phong.yaml"
    y.write_text(y.read_text().replace("max_failing_fraction: 0.01", "max_failing_fraction: 0.02", 1))
    edited = Course(tmp_path).load("blinn_phong")
    assert cache.grading_key(edited, _sources(), store, "llvmpipe") != key


def test_cache_roundtrip_and_corrupt_entries(tmp_path, monkeypatch):
    from grader import cache

    c = cache.DocCache(tmp_path)
    assert c.get("ab" * 32) is None
    c.put("ab" * 32, {"name": "x", "scenes": []})
    assert c.get("ab" * 32) == {"name": "x", "scenes": []}
    path = next(tmp_path.rglob("*.json"))
    path.write_text("{not json")
    assert c.get("ab" * 32) is None  # a corrupt entry is a miss, never an error
    monkeypatch.setenv("GRADER_NO_CACHE", "1")
    assert not cache.enabled()
    monkeypatch.setenv("GRADER_NO_CACHE", "0")
    assert cache.enabled()
    monkeypatch.setenv("GRADER_CACHE_DIR", str(tmp_path / "elsewhere"))
    assert cache.cache_dir() == tmp_path / "elsewhere"


def test_rerun_of_unchanged_work_comes_from_the_cache(tmp_path, write_submission):
    import json
    import os

    from conftest import run_cli, solution

    vert, frag = solution("blinn_phong")
    sub = write_submission({"blinn_phong": (vert, frag)})
    env = dict(os.environ, GRADER_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("GRADER_NO_CACHE", None)
    docs = []
    for i in range(2):
        proc = run_cli("check", sub, "--assignment", "blinn_phong", "--json", tmp_path / f"r{i}.json", env=env)
        assert proc.returncode == 0, proc.stderr
        docs.append(json.loads((tmp_path / f"r{i}.json").read_text())["assignments"][0])
    entries = list((tmp_path / "cache").rglob("*.json"))
    assert len(entries) == 1
    # the cached document is the graded one, its own timings included (nothing was re-measured)
    assert docs[1]["timings"] == docs[0]["timings"]
    docs[0].pop("seconds"), docs[1].pop("seconds")
    assert docs[0] == docs[1]
    # a changed shader is graded afresh
    (sub / "blinn_phong" / "shader.frag").write_text(frag + "\n// edited\n")
    proc = run_cli("check", sub, "--assignment", "blinn_phong", "--json", tmp_path / "r2.json", env=env)
    assert proc.returncode == 0, proc.stderr
    assert len(list((tmp_path / "cache").rglob("*.json"))) == 2
    # and with GRADER_NO_CACHE=1 nothing is read or written
    proc = run_cli("check", sub, "--json", tmp_path / "r3.json", env=dict(env, GRADER_NO_CACHE="1"))
    assert len(list((tmp_path / "cache").rglob("*.json"))) == 2
