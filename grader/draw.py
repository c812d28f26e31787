"""The one render path: mesh → plan → bind the interface → draw → read back.

Grading, reference builds, ``grader stress``, the robustness simulation and the bench
all draw a scene through :func:`render_scene`, so what a student is graded on is exactly
what every other tool measures. Meshes are built once per process and shared by every
submission and scene (:func:`mesh_for`).
"""

from __future__ import annotations

from .gl import Frame, PendingRender, Program, Renderer
from .meshes import Mesh
from .planner import plan_scene
from .course.model import Scene

_MESHES: dict = {}


def mesh_for(scene: Scene) -> Mesh:
    """The scene's mesh, built on first use in this process and kept."""
    key = scene.mesh.key()
    if key not in _MESHES:
        _MESHES[key] = scene.mesh.build()
    return _MESHES[key]


def forget_mesh(key: str) -> None:
    """Drop a built mesh (the bench's million-triangle sphere is not kept for later jobs)."""
    _MESHES.pop(key, None)


def render_scene(renderer: Renderer, program: Program, scene: Scene, *, mesh: Mesh | None = None,
                 mesh_key: str | None = None, projection_matrix=None, msaa: int | None = None,
                 color_dtype: str = "f4", detect_nonfinite: bool = True) -> Frame:
    """Draw ``scene`` with ``program``: its declared uniforms and attributes bound, read back as a Frame.

    Parameters
    ----------
    mesh, mesh_key
        A replacement mesh and its identity (stress's degenerate normals); the scene's own by default.
    projection_matrix
        Replaces the camera's projection wherever the interface uses it (robustness's sub-pixel jitter).
    msaa
        Overrides the scene's multisampling (robustness toggles it).
    color_dtype
        "f4" (float32) or "f2" (a half-float target, as some drivers give).
    detect_nonfinite
        False renders into RGBA8 (no NaN/Inf survives): the bench's preview configuration.
    """
    return renderer.collect(submit_scene(renderer, program, scene, mesh=mesh, mesh_key=mesh_key,
                                         projection_matrix=projection_matrix, msaa=msaa, color_dtype=color_dtype,
                                         detect_nonfinite=detect_nonfinite))


def submit_scene(renderer: Renderer, program: Program, scene: Scene, *, mesh: Mesh | None = None,
                 mesh_key: str | None = None, projection_matrix=None, msaa: int | None = None,
                 color_dtype: str = "f4", detect_nonfinite: bool = True) -> PendingRender:
    """:func:`render_scene` without waiting: the draw is handed to the driver, and
    ``renderer.collect(pending)`` gives its Frame (grading compares the previous scene meanwhile)."""
    if mesh is None:
        mesh = mesh_for(scene)
    values = scene.uniforms(projection_matrix=projection_matrix)
    plan = plan_scene(scene, mesh, program.uniforms, program.attributes, max_samples=renderer.max_samples,
                      detect_nonfinite=detect_nonfinite, msaa=msaa, mesh_key=mesh_key)
    return renderer.submit(program, mesh, plan, values, scene.background, color_dtype)
