"""The OpenGL backends (grader/glcontext.py, grader/gl.py): which one opens the context, what the result document's
`renderer` says, the versions a platform cannot compile, and GLX's renders against EGL's.

macOS (CGL) and Windows (WGL) are not available on this project's machines: their answers are simulated
here (the backend a renderer reports, the OpenGL version and extensions its core context would have), and
docs/students.md says they are untested. GLX is real: under Xvfb (this machine's llvmpipe, as EGL's), every
scene of every course's reference solution is rendered by an EGL worker and a GLX worker and the float
images compared bit for bit.
"""

from __future__ import annotations

import inspect
import os
import re
import select
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import COURSE, ROOT
from grader import gl, glcontext, jobs, robustness
from grader.course import Course

LEGACY = Course(ROOT / "examples" / "legacy_course")
WEBGL1 = Course(ROOT / "examples" / "webgl1_course")
WEBGL2 = Course(ROOT / "examples" / "webgl_course")
EXAMPLES = [Course(p) for p in sorted((ROOT / "examples").iterdir()) if (p / "assignments").is_dir()]

# what each platform's core context answers (measured here for llvmpipe; macOS's and a Windows driver's as
# their vendors document them: macOS's newest is OpenGL 4.1 core, forward-compatible)
LLVMPIPE = (450, {"GL_ARB_ES2_compatibility", "GL_ARB_ES3_compatibility", "GL_ARB_ES3_1_compatibility",
                  "GL_ARB_ES3_2_compatibility"})
MACOS = (410, {"GL_ARB_ES2_compatibility"})  # 4.1 has ES2_compatibility's functions; Apple's compiler no GLSL ES
WINDOWS = (460, {"GL_ARB_ES2_compatibility", "GL_ARB_ES3_compatibility"})


# ----------------------------------------------------------------------------- choosing the backend

@pytest.mark.parametrize("system, asked, display, device, expected", [
    ("Linux", "", "", None, ["egl"]),  # headless: EGL needs no display, GLX could not open
    ("Linux", "", ":99", None, ["egl", "glx"]),  # a desktop without EGL falls back to GLX
    ("Linux", "", ":99", 1, ["egl"]),  # a chosen EGL device (GRADER_EGL_DEVICE) is EGL's
    ("Linux", "glx", "", None, ["glx"]),
    ("Linux", "EGL", ":99", None, ["egl"]),
    ("Linux", "native", ":99", None, ["glx"]),
    ("Darwin", "", "", None, ["cgl"]),
    ("Darwin", "native", "", None, ["cgl"]),
    ("Windows", "", "", None, ["wgl"]),
    ("Windows", "native", "", None, ["wgl"]),
    ("Windows", "glx", "", None, ["glx"]),  # asked for: tried, and its failure says why
])
def test_the_backend_order(system, asked, display, device, expected):
    assert glcontext.backend_order(asked, system, egl_device=device, display=display) == expected


def test_an_unknown_backend_is_one_clear_message():
    with pytest.raises(glcontext.GLUnavailable, match=r"GRADER_GL='opengl' names no OpenGL backend: use one of egl, glx, "
                                               r"native"):
        glcontext.backend_order("opengl", "Linux")


def test_no_gl_function_is_loaded_by_library_name():
    """glFlush and the active-uniform queries come from the context's loader; only the hand-made EGL
    compatibility context opens a library itself (libEGL, for EGL's own functions)."""
    for module in (gl, glcontext):
        source = inspect.getsource(module)
        outside = source.replace(inspect.getsource(glcontext.EGLCompatibilityContext), "")
        assert "CDLL" not in outside and ".so" not in outside.replace(".source", ""), module.__name__


def test_the_renderer_names_its_backend(worker):
    r = worker.call(jobs.renderer_info)
    assert r.status == "ok", r.detail
    expected = {"egl": "egl", "glx": "glx"}.get(os.environ.get("GRADER_GL", "").strip().lower(), r"egl|glx")
    assert re.fullmatch(rf".+ / OpenGL .+ \(({expected})\)", r.value), r.value


# ----------------------------------------------------------------------------- versions a platform lacks

@pytest.mark.parametrize("version", ["100", "110", "120", "300 es", "310 es", "320 es", "330 core", "450 core",
                                     "330 compatibility"])
def test_llvmpipe_compiles_every_version_on_egl_and_glx(version):
    for backend in ("egl", "glx"):
        assert glcontext.cannot_compile(version, backend, *LLVMPIPE) is None


@pytest.mark.parametrize("version, words", [
    ("120", "legacy OpenGL 2.1 context"), ("110", "forward-compatible"), ("330 compatibility", "2.1"),
    ("100", "compiles no GLSL ES"), ("300 es", "compiles no GLSL ES"), ("320 es", "compiles no GLSL ES"),
    ("450 core", "compiles GLSL up to 4.10 (macOS's newest)"),
])
def test_macos_refuses_what_it_cannot_create(version, words):
    reason = glcontext.cannot_compile(version, "cgl", *MACOS)
    assert reason is not None and words in reason


@pytest.mark.parametrize("version", ["330 core", "410 core"])
def test_macos_compiles_core_glsl_up_to_4_10(version):
    assert glcontext.cannot_compile(version, "cgl", *MACOS) is None


def test_windows_compiles_es_through_the_driver_extensions_only():
    assert glcontext.cannot_compile("300 es", "wgl", *WINDOWS) is None
    assert "lacks GL_ARB_ES3_1_compatibility" in glcontext.cannot_compile("310 es", "wgl", *WINDOWS)
    assert "EGL or GLX only" in glcontext.cannot_compile("120", "wgl", *WINDOWS)


def test_the_advice_names_the_assignment_and_what_to_use():
    error = glcontext.UnsupportedVersion("300 es", "cgl", glcontext.cannot_compile("300 es", "cgl", *MACOS))
    mac = lambda v: glcontext.cannot_compile(v, "cgl", *MACOS) is None  # noqa: E731
    text = glcontext.version_advice("blinn_phong_es", error, ["300 es", "330 core"], mac)
    assert text.startswith("blinn_phong_es: GLSL ES 3.00 cannot be compiled through macOS's OpenGL (CGL): ")
    assert text.endswith("This assignment also accepts '#version 330 core', which compiles here: write that instead.")
    alone = glcontext.version_advice("blinn_phong_es", error, ["300 es"], mac)
    assert "Check this assignment on Linux or in WSL2 on Windows (docs/students.md)" in alone


def grade_as(state, progress, backend: str, version_code: int, extensions, **kwargs):
    """Worker job: grader.jobs.grade with the renderer answering as ``backend`` would (its name, its core
    context's OpenGL version and extensions): macOS's and Windows' answers, on this machine. The worker's
    renderer is put back as it was."""
    from grader import jobs

    renderer = state.renderer
    real = renderer.backend
    renderer.backend = backend
    renderer.cannot_compile = lambda v: glcontext.cannot_compile(v, backend, version_code, set(extensions))
    try:
        return jobs.grade(state, progress, **kwargs)
    finally:
        renderer.backend = real
        del renderer.cannot_compile  # the method again


def _simulated(worker, course: Course, assignment: str, answer: tuple, backend: str):
    """The job's result and, where it did not return, the (status, message) the runner gives it."""
    from grader.runner import explain_failure
    from grader.submission import locate, read_sources

    [entry] = locate(course.solutions_dir, course.names(), assignment, [], course.shader_files)
    result = worker.call(grade_as, timeout=120, backend=backend, version_code=answer[0],
                         extensions=sorted(answer[1]), course=course, assignment=assignment,
                         sources=read_sources(entry))
    return result, (explain_failure(result, assignment) if result.status != "ok" else None)


@pytest.mark.parametrize("course, assignment, version", [
    (LEGACY, "gouraud", "GLSL 1.20"), (WEBGL1, "phong_webgl1", "GLSL ES 1.00 (WebGL 1)"),
    (WEBGL2, "blinn_phong_es", "GLSL ES 3.00"),
])
def test_a_version_macos_lacks_is_one_message_naming_the_assignment(worker, course, assignment, version):
    result, (status, message) = _simulated(worker, course, assignment, MACOS, "cgl")
    assert result.status == "error" and result.reported, result.detail
    assert status.value == "error"
    assert message.startswith(f"{assignment}: {version} cannot be compiled through macOS's OpenGL (CGL): "), message
    assert "Check this assignment on Linux or in WSL2 on Windows (docs/students.md)" in message
    assert "Traceback" not in message and "internal" not in message


def test_windows_refuses_glsl_1_20_with_the_same_advice(worker):
    result, (status, message) = _simulated(worker, LEGACY, "gouraud", WINDOWS, "wgl")
    assert result.status == "error" and result.reported, result.detail
    assert message.startswith("gouraud: GLSL 1.20 cannot be compiled through Windows' OpenGL (WGL): "), message
    assert "WSL2" in message


def test_the_simulated_platform_still_grades_what_it_can_compile(worker):
    result, failure = _simulated(worker, COURSE, "blinn_phong", MACOS, "cgl")
    assert failure is None and result.value.result.passed, result.value.result


def test_the_worker_renders_as_before_after_a_simulated_platform(worker):
    r = worker.call(jobs.renderer_info)
    assert r.status == "ok" and not r.value.endswith(("(cgl)", "(wgl)")), r.value


# ----------------------------------------------------------------------------- GLX against EGL, for real

@pytest.fixture(scope="module")
def x_display():
    """An X display for GLX: $DISPLAY where one is set (CI runs this file under xvfb-run), else an Xvfb
    started here and stopped after the module; skipped with its reason where there is neither."""
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.skip("no X display and no Xvfb (apt-get install xvfb): GLX cannot be compared with EGL here")
    read, write = os.pipe()
    server = subprocess.Popen([xvfb, "-displayfd", str(write), "-screen", "0", "64x64x24", "-nolisten", "tcp"],
                              pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    number = b""
    try:
        while not number.endswith(b"\n"):
            ready, _, _ = select.select([read], [], [], 20)
            chunk = os.read(read, 16) if ready else b""
            if not chunk:
                pytest.skip("Xvfb started but named no display within 20 s")
            number += chunk
        yield f":{number.decode().strip()}"
    finally:
        os.close(read)
        server.terminate()
        server.wait(10)


def _workers(display: str):
    env = {"DISPLAY": display, "__GLX_VENDOR_LIBRARY_NAME": os.environ.get("__GLX_VENDOR_LIBRARY_NAME", "mesa")}
    return robustness.start_worker({**env, "GRADER_GL": "egl"}), robustness.start_worker({**env, "GRADER_GL": "glx"})


def test_glx_renders_every_solution_as_egl_does(x_display):
    """Every scene of every course's model solution (this repository's and examples/'s, GLSL 1.10/1.20,
    ES 1.00, ES 3.00 and 3.30 among them), rendered in two workers, one per backend: the same driver behind
    both (llvmpipe), so the float images and coverage must be the same bits. Where a machine's GLX has
    another driver, each render must at least pass its scene's gate against EGL's (said in the failure)."""
    from grader.compare import compare, quantize
    from grader.rule import Rule

    egl, glx = _workers(x_display)
    try:
        rows, renderers = [], set()
        for course in [COURSE, *EXAMPLES]:
            for name in course.names():
                out = {}
                for backend, w in (("egl", egl), ("glx", glx)):
                    r = w.call(robustness.render_references, timeout=300, course=course, assignment=name,
                               raw=True)
                    assert r.status == "ok", f"{backend} {course.home.name}/{name}: {r.detail}"
                    out[backend] = r.value.references
                    renderers.add(r.value.renderer)
                a = course.load(name)
                for label, (color, coverage) in out["egl"].items():
                    other, other_coverage = out["glx"][label]
                    same = np.array_equal(color, other, equal_nan=True) and np.array_equal(coverage, other_coverage)
                    scene = next(r for s in a.scenes for r in s.renders if r.label == label)
                    passes = same or Rule.of(scene).passes(compare(quantize(other), other_coverage, quantize(color),
                                                                   coverage, scene.thresholds))
                    rows.append((f"{course.home.name}/{name}/{label}", same, passes))
    finally:
        egl.close()
        glx.close()
    assert {r[-5:] for r in renderers} == {"(egl)", "(glx)"}, renderers
    differing = [label for label, same, _ in rows if not same]
    failing = [label for label, _, passes in rows if not passes]
    assert not failing, f"{len(failing)} of {len(rows)} GLX renders fail their gate against EGL's: {failing}"
    assert len(rows) >= 150 and not differing, (f"{len(differing)} of {len(rows)} renders differ (within the gate): "
                                                 f"{differing}; renderers {sorted(renderers)}")


def test_without_egl_a_display_gives_glx(x_display, tmp_path):
    """The default on Linux: EGL, and GLX where EGL cannot open and an X display is there."""
    env = {"DISPLAY": x_display, "GRADER_GL": "", "__EGL_VENDOR_LIBRARY_FILENAMES": str(tmp_path / "none.json")}
    w = robustness.start_worker(env)
    try:
        r = w.call(jobs.renderer_info, timeout=60)
    finally:
        w.close()
    assert r.status == "ok" and r.value.endswith("(glx)"), (r.status, r.detail or r.value)
