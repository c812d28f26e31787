"""The pure core: one assignment of one submission -> build -> render each scene -> compare -> verdict.

This module performs no file I/O of its own: the shader bytes arrive as arguments (read
at the edge by :mod:`grader.submission`), references come from a
:class:`grader.refstore.ReferenceStore`, and GL is reached only through a
:class:`grader.gl.Renderer`. The result is the ``assignments[]`` entry of the result
document (README, "The result document").
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import compare as cmp
from . import glsl
from .gl import EXPECTED_UNIFORM_TYPES, GL_TYPE_NAMES, BuildError, Program, Renderer
from .planner import plan_scene
from .scene import Assignment, Scene

# The uniforms each lighting model's scenes set (the handout lists the same table).
def expected_uniforms(lighting_model: str) -> list[str]:
    names = ["model_matrix", "view_matrix", "projection_matrix", "light_position", "Ia", "Id", "Is",
             "Ka", "Kd", "Ks", "shininess"]
    if lighting_model == "cel":
        names.append("cel_levels")
    if lighting_model == "multi_light":
        names.append("num_lights")
    return names


@dataclass
class Sources:
    """A submission's two shader files for one assignment, as bytes (None when missing)."""

    vertex: bytes | None
    fragment: bytes | None
    vertex_name: str = "shader.vert"
    fragment_name: str = "shader.frag"
    problems: list = field(default_factory=list)  # e.g. "shader.frag: missing"


@dataclass
class SceneImages:
    """What the report shows for one scene (all (h, w[, 3]) arrays, rows top to bottom)."""

    image: np.ndarray  # student's render, quantised to 8 bits
    reference: np.ndarray
    coverage: np.ndarray
    reference_coverage: np.ndarray
    failing: np.ndarray  # pixels the tolerance gate rejected
    nonfinite: np.ndarray  # NaN or Inf in the student's float output


@dataclass
class Outcome:
    doc: dict
    images: dict = field(default_factory=dict)  # scene name -> SceneImages
    frames: dict = field(default_factory=dict)  # scene name -> raw float colour (stress, oracle)


def _scene_stub(scene: Scene, message: str) -> dict:
    return {"name": scene.name, "passed": False, "ssim": None, "points": 0.0, "max_points": scene.points,
            "resolution": list(scene.resolution), "message": message, "failing_fraction": None,
            "nonfinite_pixels": None, "tests": scene.tests, "hidden": scene.hidden}


def _assignment_doc(assignment: Assignment, status: str, errors, warnings, scenes, diagnostics=()) -> dict:
    score = float(sum(s["points"] for s in scenes))
    return {
        "name": assignment.name,
        "passed": status == "passed",
        "status": status,
        "score": round(score, 6),
        "max_score": float(assignment.max_score),
        "errors": [str(e) for e in errors],
        "warnings": [str(w) for w in warnings],
        "diagnostics": [d.to_json() for d in diagnostics],
        "scenes": scenes,
    }


def failed_before_rendering(assignment: Assignment, status: str, errors, warnings=(), diagnostics=(),
                            why: str = "not rendered: the program did not build") -> dict:
    """The document of an assignment none of whose scenes could be rendered."""
    return _assignment_doc(assignment, status, errors, warnings, [_scene_stub(s, why) for s in assignment.scenes],
                           diagnostics)


def check_interface(program: Program, lighting_model: str) -> tuple[list, list]:
    """Uniforms of the wrong type are errors; uniforms the grader never sets are warnings."""
    errors, warnings = [], []
    expected = expected_uniforms(lighting_model)
    for name, (gl_type, length) in sorted(program.uniforms.items()):
        if name in expected:
            want = EXPECTED_UNIFORM_TYPES[name]
            if gl_type != want:
                errors.append(glsl.Diagnostic("program", None, "error",
                                              f"uniform '{name}' is declared as {GL_TYPE_NAMES.get(gl_type, hex(gl_type))}"
                                              f"; the grader sets it as {GL_TYPE_NAMES[want]}"))
        elif not name.startswith("gl_"):
            warnings.append(glsl.Diagnostic("program", None, "warning",
                                            f"uniform '{name}' is not part of the assignment's interface: the "
                                            f"grader never sets it, so it stays 0"))
    return errors, warnings


def build_program(renderer: Renderer, assignment: Assignment, sources: Sources):
    """Prepare and build the student's program; return (program, warnings) or (None, failure doc)."""
    if sources.problems or sources.vertex is None or sources.fragment is None:
        return None, failed_before_rendering(assignment, "missing", sources.problems or ["shader files missing"],
                                             why="not rendered: a shader file is missing")
    diagnostics, warnings, texts = [], [], {}
    for stage, data, name in (("vertex", sources.vertex, sources.vertex_name),
                              ("fragment", sources.fragment, sources.fragment_name)):
        try:
            texts[stage], w = glsl.prepare_source(data, name)
            warnings += w
        except glsl.SourceError as exc:
            diagnostics += exc.diagnostics
    if diagnostics:
        return None, failed_before_rendering(assignment, "compile_error", diagnostics, warnings, diagnostics)
    try:
        program = renderer.build(texts["vertex"], texts["fragment"])
    except BuildError as exc:
        if exc.stage == "link":
            diagnostics = glsl.link_messages(exc.log)
        else:
            name = sources.vertex_name if exc.stage == "vertex" else sources.fragment_name
            lines = texts[exc.stage].count("\n") + 1
            diagnostics = glsl.driver_messages(exc.log, name, source_lines=lines, source=texts[exc.stage])
        errors = [d for d in diagnostics if d.severity == "error"] or diagnostics
        return None, failed_before_rendering(assignment, "compile_error", errors, warnings, diagnostics)
    errors, more = check_interface(program, assignment.lighting_model)
    warnings += more
    if errors:
        renderer.release(program)
        return None, failed_before_rendering(assignment, "compile_error", errors, warnings, errors)
    return program, warnings


def score_scene(scene: Scene, result: cmp.Comparison, nonfinite: int) -> dict:
    """Points and message of one scene from its comparison (the scene's YAML rule)."""
    doc = _scene_stub(scene, "")
    doc.update(ssim=round(result.ssim, 6), failing_fraction=round(result.failing_fraction, 6),
               nonfinite_pixels=nonfinite)
    passed = result.passed and nonfinite == 0
    reasons = [result.reason] if result.reason else []
    if nonfinite:
        reasons.insert(0, f"{nonfinite} pixel{'s' if nonfinite != 1 else ''} of the render are NaN or Inf "
                          f"(undefined maths, e.g. pow() of a negative base or normalize() of a zero vector)")
    if passed:
        doc.update(passed=True, points=float(scene.points),
                   message=f"matches the reference (SSIM {result.ssim:.4f}, "
                           f"{100 * result.failing_fraction:.2f} % of pixels outside tolerance)")
        return doc
    points = 0.0
    p = scene.partial
    if (p and nonfinite == 0 and result.failing_fraction <= p.max_failing_fraction
            and result.ssim >= scene.thresholds.min_ssim):
        points = round(scene.points * p.fraction, 6)
        reasons.append(f"close: {p.fraction:.0%} of the points")
    doc.update(points=points, message="; ".join(reasons) + f". This scene tests: {scene.tests}")
    return doc


def grade_assignment(renderer: Renderer, assignment: Assignment, sources: Sources, references,
                     keep_images: bool = False, keep_frames: bool = False, progress=None,
                     diagnose=None, watch=None) -> Outcome:
    """Grade one assignment of one submission. ``references.get(scene)`` -> (image, coverage) and
    ``references.stats(scene)`` -> the reference's filtered moments (grader.refstore.ReferenceStore).

    ``diagnose(scene, image, coverage, failing_fraction)`` -> sentence or None is asked about
    each failing scene (grader.diagnosis: which known mistake the render looks like).

    ``watch`` (grader.pacing.SceneWatch) gives each scene's render its time limit and receives
    each scene's document as soon as it is scored; a scene it declines is left out.
    """
    t0 = time.perf_counter()
    note = progress or (lambda stage: None)
    note("compiling")
    program, warnings_or_doc = build_program(renderer, assignment, sources)
    if program is None:
        return Outcome(warnings_or_doc)
    warnings = warnings_or_doc
    scenes, images, frames = [], {}, {}
    timings = {"build": program.build_seconds, "render": 0.0, "compare": 0.0}
    try:
        for scene in assignment.scenes:
            if watch is not None and not watch.wanted(scene):
                continue
            try:
                ref_image, ref_coverage = references.get(scene)
            except LookupError as exc:  # a student bundle ships no hidden references and no solutions
                stub = _scene_stub(scene, str(exc).strip("'\""))
                stub["graded"] = False
                scenes.append(stub)
                if watch is not None:
                    watch.scored(scene, stub)
                continue
            note(f"rendering scene {scene.name}")
            if watch is not None:
                watch.rendering(scene)
            mesh, uniforms = mesh_for(scene), scene.uniforms()
            plan = plan_scene(scene, mesh, program.uniforms, program.attributes, max_samples=renderer.max_samples,
                              uniforms=uniforms)
            frame = renderer.render(program, scene.mesh.key(), mesh, uniforms, scene.resolution, scene.msaa,
                                    scene.background, plan=plan)
            timings["render"] += frame.timings["draw"] + frame.timings["readback"]
            if watch is not None:
                watch.rendered(scene)
            t1 = time.perf_counter()
            nonfinite_mask = cmp.nonfinite_pixels(frame.color) & frame.coverage
            image = cmp.quantize(frame.color)
            # the reference's filtered moments are computed once per worker, not per submission
            result = cmp.compare(image, frame.coverage, ref_image, ref_coverage, scene.thresholds,
                                 stats=lambda: references.stats(scene))
            scenes.append(score_scene(scene, result, int(nonfinite_mask.sum())))
            if diagnose is not None and not scenes[-1]["passed"]:
                hint = diagnose(scene, image, frame.coverage, result.failing_fraction)
                if hint:
                    scenes[-1]["message"] += " " + hint
            if watch is not None:
                watch.scored(scene, scenes[-1])
            timings["compare"] += time.perf_counter() - t1
            if keep_images:
                images[scene.name] = SceneImages(image, ref_image, frame.coverage, ref_coverage, result.failing,
                                                 nonfinite_mask)
            if keep_frames:
                frames[scene.name] = frame
    finally:
        renderer.release(program)
    graded = [s for s in scenes if s.get("graded", True)]
    status = "passed" if graded and all(s["passed"] for s in graded) else "failed"
    doc = _assignment_doc(assignment, status, [], warnings, scenes)
    timings["total"] = time.perf_counter() - t0
    doc["timings"] = {k: round(v, 6) for k, v in timings.items()}
    return Outcome(doc, images, frames)


_MESHES: dict = {}


def mesh_for(scene: Scene):
    """Meshes are built once per process and shared by every submission and scene."""
    key = scene.mesh.key()
    if key not in _MESHES:
        _MESHES[key] = scene.mesh.build()
    return _MESHES[key]
