"""The pure core: one assignment of one submission -> build -> render each scene -> compare -> verdict.

This module performs no file I/O of its own: the shader bytes arrive as arguments (read
at the edge by :mod:`grader.submission`), references come from a
:class:`grader.refstore.ReferenceStore`, and GL is reached only through a
:class:`grader.gl.Renderer`. The result is the ``assignments[]`` entry of the result
document (README, "The result document").
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, field

import numpy as np

from . import compare as cmp
from . import glsl, portability
from .draw import mesh_for, render_scene
from .gl import BuildError, Program, Renderer
from .interface import STREAM_TYPES, STREAMS, Interface, type_name
from .refstore import UnusableReference
from .scene import Assignment, Scene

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
            "nonfinite_pixels": None, "tests": scene.tests, "hidden": scene.hidden, "hint": None,
            "limits": scene_limits(scene)}


def scene_limits(scene: Scene) -> dict:
    """The scene's pass rule as data, so a reader can print numbers beside the limits they met."""
    t, p = scene.thresholds, scene.partial
    return {"max_failing_fraction": t.max_failing_fraction, "min_ssim": t.min_ssim,
            "partial_max_failing_fraction": p.max_failing_fraction if p else None}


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


class _Where:
    """Where a name is declared in the student's two files: file:line for the messages."""

    def __init__(self, texts: dict, names: dict):
        self.names = names
        self.decls = {stage: glsl.declarations(texts[stage]) for stage in texts}

    def find(self, storage: str, name: str, stages=("vertex", "fragment")):
        """(file, line) of ``storage name`` (a struct member: the member's line), or ("program", None)."""
        base = re.split(r"[.\[]", name, 1)[0]
        member = name.rsplit(".", 1)[1] if "." in name else None
        for stage in stages:
            decls, members = self.decls.get(stage, ([], []))
            for d in decls:
                if d.storage == storage and d.name == base:
                    if member:
                        for m in members:
                            if m.struct == d.type and m.name == member:
                                return self.names[stage], m.line
                    return self.names[stage], d.line
        return "program", None


def check_interface(program: Program, interface: Interface, texts: dict, names: dict) -> tuple[list, list]:
    """The linked program against the assignment's declared interface.

    Errors: a uniform of another type (or an array where the grader sets one value); a
    vertex input the grader provides no stream for, or one too small for its stream.
    Warnings: a uniform the grader never sets (it stays 0). ``texts``/``names``: the
    prepared sources and file names by stage, for the file:line of each declaration.
    """
    errors, warnings = [], []
    where = _Where(texts, names)
    declared = interface.uniform_map
    for name, (gl_type, length) in sorted(program.uniforms.items()):
        if name.startswith("gl_"):
            continue
        file, line = where.find("uniform", name)
        u = declared.get(name)
        if u is None:
            warnings.append(glsl.Diagnostic(file, line, "warning",
                                            f"uniform '{name}' is not part of the assignment's interface: the "
                                            f"grader never sets it, so it stays 0"))
        elif gl_type != u.type.gl_enum:
            errors.append(glsl.Diagnostic(file, line, "error",
                                          f"uniform '{name}' is declared as {type_name(gl_type)}; the grader sets "
                                          f"it as {u.type.name}"))
        elif length > 1 and u.length == 1:
            errors.append(glsl.Diagnostic(file, line, "error",
                                          f"uniform '{name}' is declared as an array; the grader sets one "
                                          f"{u.type.name}"))
    provided = interface.attribute_map
    for name, gl_type in sorted(program.attributes.items()):
        file, line = where.find("in", name, ("vertex",))
        if file == "program":
            file, line = where.find("attribute", name, ("vertex",))
        stream = provided.get(name)
        if stream is None:
            offer = ", ".join(f"{n} ({s})" for n, s in interface.attributes)
            errors.append(glsl.Diagnostic(file, line, "error",
                                          f"vertex input '{name}' is not an attribute the grader provides "
                                          f"(it provides: {offer})"))
        elif type_name(gl_type) not in STREAM_TYPES[STREAMS[stream]]:
            errors.append(glsl.Diagnostic(file, line, "error",
                                          f"vertex input '{name}' is declared as {type_name(gl_type)}; the grader's "
                                          f"{stream} stream has {STREAMS[stream]} components (declare it "
                                          f"{' or '.join(STREAM_TYPES[STREAMS[stream]])})"))
    return errors, warnings


def check_stages(texts: dict, names: dict) -> list:
    """Fragment inputs against vertex outputs: one no output writes, or of another type, is an error.

    Mesa links a fragment input with no matching vertex output and reads garbage (NaN
    pixels); the GLSL specification makes it a link error where the input is used, and
    strict drivers refuse it. Interface blocks are left to the driver.
    """
    if "vertex" not in texts or "fragment" not in texts:
        return []
    outs = {d.name: d for d in glsl.declarations(texts["vertex"])[0] if d.storage in ("out", "varying")}
    problems = []
    for d in glsl.declarations(texts["fragment"])[0]:
        if d.storage not in ("in", "varying") or d.type == "block":
            continue
        out = outs.get(d.name)
        if out is None:
            if glsl.uses(texts["fragment"], d.name):
                near = [n for n, o in outs.items() if o.type == d.type and o.type != "block"]
                problems.append(glsl.Diagnostic(
                    names["fragment"], d.line, "error",
                    f"input '{d.name}' is never written: {names['vertex']} declares no 'out {d.type} {d.name}'"
                    + (f" (it has {', '.join(sorted(near))})" if near else "")))
        elif out.type != d.type and out.type != "block" or (out.array is None) != (d.array is None):
            problems.append(glsl.Diagnostic(
                names["fragment"], d.line, "error",
                f"input '{d.name}' is {d.type}{'[]' if d.array is not None else ''} here but "
                f"{out.type}{'[]' if out.array is not None else ''} in {names['vertex']}:{out.line}"))
    return problems


def _located_link_messages(log: str, texts: dict, names: dict) -> list:
    """The linker's messages, each placed on the first declaration of a name it quotes (Mesa writes
    `name`): "declarations for uniform `u_view' have mismatching precision qualifiers" lands on u_view."""
    where = _Where(texts, names)
    out = []
    for d in glsl.link_messages(log):
        for quoted in re.findall(r"[`'\"]([A-Za-z_][\w.\[\]]*)[`'\"]", d.message):
            for storage in ("uniform", "out", "in"):
                file, line = where.find(storage, quoted)
                if line:
                    d = glsl.Diagnostic(file, line, d.severity, d.message, d.column)
                    break
            if d.line:
                break
        out.append(d)
    return out


def build_program(renderer: Renderer, assignment: Assignment, sources: Sources):
    """Prepare and build the student's program; return (program, warnings) or (None, failure doc)."""
    if sources.problems or sources.vertex is None or sources.fragment is None:
        return None, failed_before_rendering(assignment, "missing", sources.problems or ["shader files missing"],
                                             why="not rendered: a shader file is missing")
    diagnostics, warnings, texts = [], [], {}
    names = {"vertex": sources.vertex_name, "fragment": sources.fragment_name}
    for stage, data in (("vertex", sources.vertex), ("fragment", sources.fragment)):
        try:
            texts[stage], w = glsl.prepare_source(data, names[stage], assignment.interface.glsl)
            warnings += w
        except glsl.SourceError as exc:
            diagnostics += exc.diagnostics
    if diagnostics:
        return None, failed_before_rendering(assignment, "compile_error", diagnostics, warnings, diagnostics)
    try:
        program = renderer.build(texts["vertex"], texts["fragment"])
    except BuildError as exc:
        if exc.stage == "link":
            # the driver's link log names no line: say it on the student's lines where we can
            diagnostics = check_stages(texts, names) or _located_link_messages(exc.log, texts, names)
        else:
            name = names[exc.stage]
            lines = texts[exc.stage].count("\n") + 1
            diagnostics = glsl.driver_messages(exc.log, name, source_lines=lines, source=texts[exc.stage])
        errors = [d for d in diagnostics if d.severity == "error"] or diagnostics
        return None, failed_before_rendering(assignment, "compile_error", errors, warnings, diagnostics)
    errors, more = check_interface(program, assignment.interface, texts, names)
    errors += check_stages(texts, names)
    warnings += more
    port = portability.check(texts, names, strict=getattr(assignment, "strict", False))  # grader/portability.py
    warnings += port.warnings
    errors += port.errors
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

    ``diagnose(scene, image, coverage, failing_fraction)`` -> (sentence, fields) or None is asked
    about each failing scene (grader.diagnosis: which known mistake the render looks like).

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
    scenes, images, frames, unusable = [], {}, {}, []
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
                if isinstance(exc, UnusableReference):  # the instructor's to fix, never a student's score
                    unusable.append(stub["message"])
                continue
            note(f"rendering scene {scene.name}")
            if watch is not None:
                watch.rendering(scene)
            frame = render_scene(renderer, program, scene)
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
                found = diagnose(scene, image, frame.coverage, result.failing_fraction)
                if found:  # (sentence, fields): grader.diagnosis
                    scenes[-1]["message"] += " " + found[0]
                    scenes[-1]["hint"] = found[1]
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
    if unusable:
        status = "error"
    doc = _assignment_doc(assignment, status, unusable, warnings, scenes,
                          [w for w in warnings if isinstance(w, glsl.Diagnostic) and w.line])
    timings["total"] = time.perf_counter() - t0
    doc["timings"] = {k: round(v, 6) for k, v in timings.items()}
    return Outcome(doc, images, frames)


def unused_declarations(program: Program, interface: Interface) -> list[str]:
    """Declared uniforms and attributes a (reference) program does not use: a solution that leaves
    one unused was likely written for other names, and its images would grade nothing."""
    out = [f"uniform {u.name}" for u in interface.uniforms if u.name not in program.uniforms]
    out += [f"attribute {name}" for name, _ in interface.attributes if name not in program.attributes]
    return out
