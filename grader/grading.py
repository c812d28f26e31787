"""The pure core: one assignment of one submission -> build -> render each scene -> compare -> verdict.

This module performs no file I/O of its own: the shader bytes arrive as arguments (read
at the edge by :mod:`grader.submission`), references come from a
:class:`grader.refstore.ReferenceStore`, and GL is reached only through a
:class:`grader.gl.Renderer`. The result is the ``assignments[]`` entry of the result
document (docs/architecture.md, "The result document").
"""

from __future__ import annotations

import re
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import compare as cmp
from . import glsl, portability
from .draw import render_scene, submit_scene
from .errors import ReportedError
from .gl import BuildError, PendingRender, Program, Renderer
from .glcontext import UnsupportedVersion, version_advice
from .interface import STREAMS, Interface, is_legacy, stream_types, type_name
from .refstore import UnusableReference
from .result import AssignmentResult, FrameResult, Limits, Message, Reason, ReasonKind, SceneResult, Status, Verdict
from .rule import Rule
from .course.model import Assignment, MODEL, Scene

@dataclass
class Sources:
    """A submission's two shader files for one assignment, as bytes (None when missing)."""

    vertex: bytes | None
    fragment: bytes | None
    vertex_name: str = "shader.vert"
    fragment_name: str = "shader.frag"
    problems: list[str] = field(default_factory=list)  # e.g. "shader.frag: missing"


@dataclass
class SceneImages:
    """What the report shows for one scene (all (h, w[, 3]) arrays, rows top to bottom)."""

    image: np.ndarray  # student's render, quantised to 8 bits
    reference: np.ndarray
    coverage: np.ndarray
    reference_coverage: np.ndarray
    failing: np.ndarray  # pixels the tolerance gate rejected
    nonfinite: np.ndarray  # NaN or Inf in the student's float output

    # Pickled (the worker's pipe, grader check/watch --report) as 8-bit codes where an image is exactly its
    # codes / 255 (a quantised render or reference: always, but checked), masks as bits: 0.43 against 1.8 MB
    # a 256x256 scene, and unpickled to the same float32 arrays and bool masks.
    def __getstate__(self) -> dict:
        return {name: _pack(value) for name, value in vars(self).items()}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update({name: _unpack(value) for name, value in state.items()})


def _pack(a):
    a = np.asarray(a)
    if a.dtype == np.bool_:
        return ("bits", a.shape, np.packbits(a, axis=None))
    if a.dtype == np.float32:
        q = np.fmax(a, np.float32(0.0))
        np.fmin(q, np.float32(1.0), out=q)
        q *= np.float32(255.0)
        np.rint(q, out=q)
        codes = q.astype(np.uint8)
        if np.array_equal(codes.astype(np.float32) / np.float32(255.0), a):  # NaN or an unquantised value: as is
            return ("codes", codes)
    return ("raw", a)


def _unpack(packed):
    kind = packed[0]
    if kind == "bits":
        shape = packed[1]
        return np.unpackbits(packed[2], count=int(np.prod(shape))).reshape(shape).astype(np.bool_)
    if kind == "codes":
        return packed[1].astype(np.float32) / np.float32(255.0)
    return packed[1]


@dataclass
class Outcome:
    result: AssignmentResult
    images: dict = field(default_factory=dict)  # render label (scene, or scene@frame) -> SceneImages
    frames: dict = field(default_factory=dict)  # render label -> raw float colour (stress, oracle)


def scene_limits(scene: Scene) -> Limits:
    """The scene's pass rule as data, so a reader can print numbers beside the limits they met."""
    t, p = scene.thresholds, scene.partial
    return Limits(t.max_failing_fraction, t.min_ssim, p.max_failing_fraction if p else None)


def scene_stub(scene: Scene, kind: ReasonKind, why: str) -> SceneResult:
    """A scene that was not compared (a :class:`grader.result.Reason` of ``kind`` says why)."""
    return SceneResult(name=scene.name, max_points=scene.points, resolution=tuple(scene.resolution),
                       tests=scene.tests, hidden=scene.hidden, reasons=[Reason(kind, why)], limits=scene_limits(scene))


def failed_before_rendering(assignment: Assignment, status: Status, errors: Iterable[Message | glsl.Diagnostic],
                            warnings: Iterable[Message | glsl.Diagnostic] = (),
                            diagnostics: Iterable[glsl.Diagnostic] = (),
                            why: str = "not rendered: the program did not build",
                            kind: ReasonKind = ReasonKind.NOT_RENDERED) -> AssignmentResult:
    """The result of an assignment none of whose scenes could be rendered."""
    return AssignmentResult(assignment.name, status, float(assignment.max_score),
                            [scene_stub(s, kind, why) for s in assignment.scenes], [Message.of(e) for e in errors],
                            [Message.of(w) for w in warnings], [d.to_json() for d in diagnostics])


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
        elif type_name(gl_type) not in stream_types(stream):
            errors.append(glsl.Diagnostic(file, line, "error",
                                          f"vertex input '{name}' is declared as {type_name(gl_type)}; the grader's "
                                          f"{stream} stream has {STREAMS[stream]} components (declare it "
                                          f"{' or '.join(stream_types(stream))})"))
    return errors, warnings


# The fixed-function state a GLSL 1.10/1.20 program can read, and what of an interface stands for it: a
# scene value (a uniform the interface sets from it) or a mesh stream (an attribute it binds to it).
FIXED_FUNCTION_EQUIVALENTS = {
    "gl_ModelViewMatrix": ("scene", "model_view_matrix"), "gl_ProjectionMatrix": ("scene", "projection_matrix"),
    "gl_ModelViewProjectionMatrix": ("scene", "model_view_projection_matrix"),
    "gl_NormalMatrix": ("scene", "normal_matrix"), "gl_Vertex": ("stream", "position"),
    "gl_Normal": ("stream", "normal"), "gl_MultiTexCoord0": ("stream", "texcoord"),
    "gl_Color": ("stream", "color"), "gl_LightSource": ("light", ""), "gl_FrontMaterial": ("material", ""),
    "gl_BackMaterial": ("material", ""),
}
_FTRANSFORM_READS = ("gl_Vertex", "gl_ModelViewProjectionMatrix")


def _equivalent(builtin: str, interface: Interface, legacy: bool) -> str:
    """What of ``interface`` stands for a fixed-function built-in, as the student would declare it, or ""."""
    kind, what = FIXED_FUNCTION_EQUIVALENTS.get(builtin, ("", ""))
    if kind == "scene":
        found = [d for d in interface.declarations if d.value.kind == "scene" and d.value.field == what]
        return f"`uniform {found[0].type.name} {found[0].name};` ({what})" if found else ""
    if kind == "stream":
        names = [n for n, stream in interface.attributes if stream == what or what == "color" and stream == "colour"]
        if names:
            components = STREAMS.get(dict(interface.attributes)[names[0]], 4)
            return f"`{'attribute' if legacy else 'in'} vec{components} {names[0]};` ({what})"
        return ""
    if kind in ("light", "material"):
        found = [d.name for d in interface.declarations if d.value.kind == kind]
        return f"{kind} uniforms ({', '.join(found[:6])}{', …' if len(found) > 6 else ''})" if found else ""
    return ""


def _position_in_clip_space(interface: Interface) -> str:
    """``gl_Position = ...`` from the interface's own matrices and position attribute, or ""."""
    position = next((n for n, stream in interface.attributes if stream == "position"), None)
    matrices = {d.value.field: d.name for d in interface.declarations
                if d.value.kind == "scene" and d.type.name == "mat4"}
    for chain in (("model_view_projection_matrix",), ("projection_matrix", "model_view_matrix"),
                  ("projection_matrix", "view_matrix", "model_matrix"), ("view_projection_matrix", "model_matrix")):
        if position and all(m in matrices for m in chain):
            return "gl_Position = " + " * ".join(matrices[m] for m in chain) + f" * vec4({position}, 1.0);"
    return ""


def fixed_function_state(program: Program, interface: Interface, texts: dict, names: dict) -> list:
    """The fixed-function state a GLSL 1.10/1.20 program reads (``gl_ModelViewMatrix``, ``gl_Vertex``,
    ``gl_LightSource``, ``ftransform()``, ...), each an error on the first line that names it.

    A compatibility context declares them, but the grader sets only the assignment's interface: no
    glLoadMatrix, glLight or glVertexPointer, so they would hold the context's defaults (identity
    matrices, a white light, no vertices) and the picture would be wrong for reasons the student cannot
    see. Each message names the interface's own uniform or attribute where it has one. Only what the
    linked program reads counts (``Program.builtins``, from the driver's active lists): dead code does not.
    """
    reads = set(program.builtins)
    if not reads:
        return []
    legacy = any(is_legacy(glsl.source_version(t)) for t in texts.values())
    out = []
    vertex = texts.get("vertex", "")
    ftransform_line = glsl.first_use(vertex, "ftransform") if vertex else None
    if ftransform_line is not None and reads & set(_FTRANSFORM_READS):
        written = _position_in_clip_space(interface)
        fix = f": write `{written}` with the interface's own names" if written else ""
        out.append(glsl.Diagnostic(names["vertex"], ftransform_line, "error",
                                   f"ftransform() transforms gl_Vertex by gl_ModelViewProjectionMatrix, fixed-function "
                                   f"state the grader never sets (it sets only the assignment's interface){fix}"))
    for builtin in sorted(reads):
        where = [(stage, glsl.first_use(texts[stage], builtin)) for stage in ("vertex", "fragment") if stage in texts]
        located = [(stage, line) for stage, line in where if line is not None]
        if not located and ftransform_line is not None and builtin in _FTRANSFORM_READS:
            continue  # ftransform()'s own: said above
        stage, line = located[0] if located else ("vertex", None)
        equivalent = _equivalent(builtin, interface, legacy)
        fix = f": use the interface's {equivalent} instead" if equivalent else \
            ": the assignment's interface has no equivalent, so the shader must not read it"
        out.append(glsl.Diagnostic(names[stage], line, "error",
                                   f"{builtin} is fixed-function state, which the grader never sets (it sets only "
                                   f"the assignment's interface){fix}"))
    order = {names.get("vertex"): 0, names.get("fragment"): 1}
    return sorted(out, key=lambda d: (order.get(d.file, 2), d.line or 0))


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
    program, warnings_or_result, pending = start_program(renderer, assignment, sources)
    if program is None:
        return None, warnings_or_result
    return program, warnings_or_result + pending.result().warnings


def start_program(renderer: Renderer, assignment: Assignment, sources: Sources):
    """:func:`build_program` with the portability check (grader/portability.py) left running:
    (program, warnings, pending) where ``pending.result().warnings`` follow ``warnings``, or
    (None, failure doc, None). The Khronos validator then runs on the other core while the scenes
    render (it costs about as much as rendering them). Under ``strict: true`` its findings are
    errors, so it is waited for here, before anything is drawn."""
    if sources.problems or sources.vertex is None or sources.fragment is None:
        problems = [Message.error(p) for p in sources.problems or ["shader files missing"]]
        return None, failed_before_rendering(assignment, Status.MISSING, problems,
                                             why="not rendered: a shader file is missing"), None
    diagnostics, warnings, texts = [], [], {}
    names = {"vertex": sources.vertex_name, "fragment": sources.fragment_name}
    for stage, data in (("vertex", sources.vertex), ("fragment", sources.fragment)):
        try:
            texts[stage], w = glsl.prepare_source(data, names[stage], assignment.interface.glsl)
            warnings += w
        except glsl.SourceError as exc:
            diagnostics += exc.diagnostics
    if diagnostics:
        return None, failed_before_rendering(assignment, Status.COMPILE_ERROR, diagnostics, warnings, diagnostics), None
    strict = getattr(assignment, "strict", False)
    pending = portability.start(texts, names, strict=strict)  # beside the driver's compile and the renders
    try:
        program = renderer.build(texts["vertex"], texts["fragment"])
    except BuildError as exc:
        pending.close()
        if exc.stage == "link":
            # the driver's link log names no line: say it on the student's lines where we can
            diagnostics = check_stages(texts, names) or _located_link_messages(exc.log, texts, names)
        else:
            name = names[exc.stage]
            lines = texts[exc.stage].count("\n") + 1
            diagnostics = glsl.driver_messages(exc.log, name, source_lines=lines, source=texts[exc.stage])
        errors = [d for d in diagnostics if d.severity == "error"] or diagnostics
        return None, failed_before_rendering(assignment, Status.COMPILE_ERROR, errors, warnings, diagnostics), None
    except UnsupportedVersion as exc:  # this machine's OpenGL, not the student's shader: say what to use instead
        pending.close()
        raise ReportedError(version_advice(assignment.name, exc, assignment.interface.glsl,
                                           lambda v: not renderer.cannot_compile(v))) from None
    except BaseException:
        pending.close()
        raise
    errors, more = check_interface(program, assignment.interface, texts, names)
    errors += fixed_function_state(program, assignment.interface, texts, names)
    errors += check_stages(texts, names)
    warnings += more
    if errors or strict:  # the verdict is decided before rendering: the check's findings belong to it
        port = pending.result()
        warnings += port.warnings
        errors += port.errors
        pending = portability.nothing()  # its findings are in
    if errors:
        renderer.release(program)
        return None, failed_before_rendering(assignment, Status.COMPILE_ERROR, errors, warnings, errors), None
    return program, warnings, pending


def score_scene(scene: Scene, results: list) -> SceneResult:
    """Points and reasons of one scene from its renders' comparisons, as the scene's rule judges them
    (:class:`grader.rule.Rule`).

    ``results``: [(comparison, NaN/Inf pixel count)], one per render: a still scene has one, an
    animated scene one per frame. The numbers kept are the worst over the renders.
    """
    rule = Rule.of(scene)
    metrics, nonfinite = [r for r, _ in results], [n for _, n in results]
    out = scene_stub(scene, ReasonKind.MATCH, "")
    out.ssim = round(min(r.ssim for r in metrics), 6)
    out.failing_fraction = round(max(r.failing_fraction for r in metrics), 6)
    out.nonfinite_pixels = sum(nonfinite)
    if scene.frames:
        out.frames = [FrameResult(k, rule.passes(r, n), round(r.ssim, 6), round(r.failing_fraction, 6), n)
                      for k, (r, n) in enumerate(results)]
    verdict, out.reasons = rule.judge(metrics, nonfinite)
    out.passed, out.points = verdict is Verdict.PASS, rule.points(verdict, scene.points)
    return out


class Compared(NamedTuple):
    """One render (a scene, or one frame of an animation) compared with one reference."""

    render: Scene
    image: np.ndarray  # the student's, quantised to 8 bits
    frame: object  # grader.draw's frame: raw float colour, coverage, timings
    result: cmp.Comparison
    nonfinite: np.ndarray  # NaN or Inf pixels of the student's float output
    reference: np.ndarray
    reference_coverage: np.ndarray


def compare_renders(scene: Scene, drawn: list, refs: list, references, variant: str | None = None) -> list:
    """Each render of ``scene`` (``drawn``, one per frame) against its reference in ``refs`` (the
    model's, or the accepted ``variant``'s) with the scene's gate: [:class:`Compared`], measured, not
    judged (:func:`score_compared` judges)."""
    compared = []
    for render, frame, (ref_image, ref_coverage) in zip(scene.renders, drawn, refs):
        nonfinite_mask = cmp.nonfinite_pixels(frame.color) & frame.coverage
        image = cmp.quantize(frame.color)
        # the reference's filtered moments are computed once per worker, not per submission
        result = cmp.compare(image, frame.coverage, ref_image, ref_coverage, render.thresholds,
                             stats=lambda r=render: references.stats(r, variant))
        compared.append(Compared(render, image, frame, result, nonfinite_mask, ref_image, ref_coverage))
    return compared


def score_compared(scene: Scene, compared: list) -> SceneResult:
    """The scene's result from its renders' comparisons (:func:`compare_renders`), by :func:`score_scene`."""
    return score_scene(scene, [(c.result, int(c.nonfinite.sum())) for c in compared])


def _standing(scored: SceneResult) -> tuple:
    """How close a scene's result is to passing: passed, then points, then the fewest failing pixels."""
    return (bool(scored.passed), scored.points or 0.0, -(scored.failing_fraction or 0.0), scored.ssim or 0.0)


def best_variant(assignment: Assignment, scene: Scene, drawn: list, references, compared: list,
                 scored: SceneResult, warnings: list[glsl.Diagnostic | Message]) -> tuple:
    """(variant name, comparisons, scene result) of the accepted reference the renders match: the
    model's (``MODEL``) when it does exactly (no pixel outside the gate), else the closest of all,
    a variant that matches exactly ending the search. A render that passes the model's rule with some
    pixels outside its gate is compared with the variants too: the verdict cannot get worse, and the
    result then names the variant it was written like, with its numbers. A variant is one whole
    solution: every frame of an animation is compared with the same one."""
    best = (MODEL, compared, scored)
    if scored.passed and not scored.failing_fraction:
        return best
    for variant in assignment.variants:
        try:
            if all(references.same_as_model(r, variant.name) for r in scene.renders):
                continue  # its comparison would be the model's, bit for bit
            refs = [references.get(r, variant.name) for r in scene.renders]
        except LookupError as exc:  # graded against the others; said, never silent
            warnings.append(Message.warning(f"scene {scene.name}: the accepted variant {variant.name} was not "
                                            f"compared: {str(exc).strip(chr(39) + chr(34))}"))
            continue
        candidate = compare_renders(scene, drawn, refs, references, variant.name)
        result = score_compared(scene, candidate)
        if _standing(result) > _standing(best[2]):
            best = (variant.name, candidate, result)
        if result.passed and not result.failing_fraction:
            break
    return best


def grade_assignment(renderer: Renderer, assignment: Assignment, sources: Sources, references,
                     keep_images: bool = False, keep_frames: bool = False, progress=None,
                     diagnose=None, watch=None, describe=None) -> Outcome:
    """Grade one assignment of one submission. ``references.get(render, variant=None)`` -> (image,
    coverage) and ``references.stats(render, variant=None)`` -> the reference's filtered moments
    (grader.refstore.ReferenceStore), for each render (a scene, or each frame of an animated one), of
    the model solution or of an accepted variant (:func:`best_variant`; ``references.same_as_model(render,
    variant)`` says where a variant's reference is the model's and need not be compared).

    ``diagnose(render, image, coverage, failing_fraction)`` -> a :class:`grader.result.Hint` or None is
    asked about each failing scene (grader.diagnosis: which known mistake the render looks like), with
    the animation's worst frame. Where it names nothing, ``describe(render, image, coverage, reference,
    reference_coverage)`` -> [:class:`grader.result.Shown`] says what that render shows (the scene's
    ``shows``: grader/appearance.py); without ``describe`` no such scene says that no mistake matched.

    ``watch`` (grader.jobs.SceneWatch) gives each scene's render its time limit and receives
    each scene's result as soon as it is scored; a scene it declines is left out.
    """
    t0 = time.perf_counter()
    note = progress or (lambda stage: None)
    note("compiling")
    program, warnings_or_result, portable = start_program(renderer, assignment, sources)
    if program is None:
        return Outcome(warnings_or_result)
    warnings: list[glsl.Diagnostic | Message] = warnings_or_result
    portable_at = len(warnings)  # its warnings go where a check made before rendering put them
    scenes: list[SceneResult | None] = []  # None: a slot its scene's render fills, below
    images: dict[str, SceneImages] = {}
    frames: dict[str, object] = {}
    unusable: list[str] = []
    timings = {"build": program.build_seconds, "render": 0.0, "compare": 0.0}
    try:
        todo = []  # (scene, its references, its place in ``scenes``): the scenes to render, in order
        for scene in assignment.scenes:
            if watch is not None and not watch.wanted(scene):
                continue
            try:
                refs = [references.get(r) for r in scene.renders]
            except LookupError as exc:  # a student bundle ships no hidden references and no solutions
                kind = ReasonKind.UNUSABLE_REFERENCE if isinstance(exc, UnusableReference) else ReasonKind.NO_REFERENCE
                stub = scene_stub(scene, kind, str(exc).strip("'\""))
                stub.graded = False
                scenes.append(stub)
                if watch is not None:
                    watch.scored(scene, stub)
                if isinstance(exc, UnusableReference):  # the instructor's to fix, never a student's score
                    unusable.append(stub.reason_text)
                continue
            todo.append((scene, refs, len(scenes)))
            scenes.append(None)

        def arm(scene):
            """The scene's time limit starts (again)."""
            note(f"rendering scene {scene.name}")
            if watch is not None:
                watch.rendering(scene)

        def start_rendering(scene: Scene) -> PendingRender:
            """The scene's first render handed to the driver, under the scene's time limit."""
            arm(scene)
            return submit_scene(renderer, program, scene.renders[0])

        # Each scene's first render is in flight while the scene before it is compared: llvmpipe
        # shades it on the other core (45-50 ms off a failing blinn_phong grade of 0.23-0.27 s,
        # docs/performance.md). Its time limit is armed while it is drawn and again while it is
        # read back, never while the grader compares: the overlap only ever gives a render more time.
        pending = start_rendering(todo[0][0]) if todo else None
        for i, (scene, refs, slot) in enumerate(todo):
            if i:  # its first render was started while the previous scene was compared
                arm(scene)
            assert pending is not None  # the first scene's above, each next one's while its previous was compared
            drawn = [renderer.collect(pending)] + [render_scene(renderer, program, r) for r in scene.renders[1:]]
            timings["render"] += sum(f.timings["draw"] + f.timings["readback"] for f in drawn)
            following = todo[i + 1][0] if i + 1 < len(todo) else None
            if following is not None:
                pending = start_rendering(following)
            if watch is not None:
                watch.rendered(scene, following)
            t1 = time.perf_counter()
            compared = compare_renders(scene, drawn, refs, references)
            scored = score_compared(scene, compared)
            if assignment.variants:  # the model's reference first; a variant's only where it does not match
                variant, compared, scored = best_variant(assignment, scene, drawn, references, compared, scored,
                                                         warnings)
                scored.variant = variant
            for c in compared:
                if keep_images:
                    images[c.render.label] = SceneImages(c.image, c.reference, c.frame.coverage,
                                                         c.reference_coverage, c.result.failing, c.nonfinite)
                if keep_frames:
                    frames[c.render.label] = c.frame
            if diagnose is not None and not scored.passed:
                worst = max(compared, key=lambda c: c.result.failing_fraction)
                scored.hint = diagnose(worst.render, worst.image, worst.frame.coverage, worst.result.failing_fraction)
                if scored.hint is None and describe is not None:
                    scored.shows = describe(worst.render, worst.image, worst.frame.coverage, worst.reference,
                                            worst.reference_coverage)
            scenes[slot] = scored
            if watch is not None:
                watch.scored(scene, scored)
            timings["compare"] += time.perf_counter() - t1
        warnings[portable_at:portable_at] = portable.result().warnings
    finally:
        portable.close()
        renderer.release(program)
    done = [s for s in scenes if s is not None]
    assert len(done) == len(scenes)  # every scene's slot was filled
    graded = [s for s in done if s.graded]
    status = Status.PASSED if graded and all(s.passed for s in graded) else Status.FAILED
    if unusable:
        status = Status.ERROR
    timings["total"] = time.perf_counter() - t0
    out = AssignmentResult(assignment.name, status, float(assignment.max_score), done,
                           [Message.error(u) for u in unusable], [Message.of(w) for w in warnings],
                           [w.to_json() for w in warnings if isinstance(w, glsl.Diagnostic) and w.line],
                           timings={k: round(v, 6) for k, v in timings.items()})
    return Outcome(out, images, frames)


def unused_declarations(program: Program, interface: Interface) -> list[str]:
    """Declared uniforms and attributes a (reference) program does not use: a solution that leaves
    one unused was likely written for other names, and its images would grade nothing."""
    out = [f"uniform {u.name}" for u in interface.uniforms if u.name not in program.uniforms]
    out += [f"attribute {name}" for name, _ in interface.attributes if name not in program.attributes]
    return out
