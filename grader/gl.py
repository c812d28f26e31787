"""Every OpenGL call the grader makes lives in this module (the context's opening in grader/glcontext.py).

A :class:`Renderer` owns one headless OpenGL context (Mesa llvmpipe on a CPU machine, the
GPU where the driver offers one) and the resources shared across submissions: mesh buffers
uploaded once, framebuffers pooled by size. It compiles a student's program once per
assignment and renders every scene of it into a float RGBA target, so NaN, Inf and
values above 1 survive until the grader looks at them.

The context is an OpenGL 3.3+ core profile, which compiles GLSL 3.30 and newer and, through
ARB_ES2/ES3_compatibility, GLSL ES 1.00 (WebGL 1) and 3.00 (WebGL 2). GLSL 1.10 and 1.20 belong
to the compatibility profile: the first program written in one makes the renderer open a second,
compatibility-profile context (about 12 ms on llvmpipe, once per worker) and every program of
those versions is built and drawn there, with its own buffers and framebuffers; a worker that
never builds one never opens it (:meth:`Renderer.build` picks the context from the sources'
``#version`` lines, grader.interface.context_profile).

The context comes from one of glcontext's backends (grader/glcontext.py: ``backend_order``, ``GRADER_GL``): EGL on
Linux (headless, surfaceless), else GLX (an X display: a desktop's, or Xvfb's), CGL on macOS, WGL on
Windows. Every GL function the grader calls that moderngl does not wrap (glFlush, the active-uniform
queries) comes from that context's own loader, never from a library opened by name. A version the
backend cannot compile (macOS has no GLSL ES and no 3.3+ compatibility profile) is refused before the
driver sees it, with what to use instead (grader.glcontext.UnsupportedVersion).

Create renderers only in worker processes started with ``spawn``: a fork() after a
context exists hangs the child at its own context creation (moderngl#414).
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .glcontext import (BACKEND_WORDS, MISSING_EGL_HELP, MISSING_GLX_HELP, MISSING_NATIVE_HELP, GLUnavailable,
                        UnsupportedVersion, backend_order, cannot_compile, context_over, gl_function, loader_for)
from .glsl import driver_source, source_version
from .interface import context_profile
from .meshes import Mesh
from .planner import Plan, mesh_stream

if TYPE_CHECKING:  # imported where a context is opened: importing the grader needs no GL
    import moderngl

GL_SRGB8_ALPHA8 = 0x8C43  # a texture declared srgb: true is decoded to linear when sampled

class BuildError(Exception):
    """The driver refused the program; ``stage`` is vertex, fragment or link, ``log`` the driver's text."""

    def __init__(self, stage: str, log: str):
        super().__init__(log)
        self.stage = stage
        self.log = log


@dataclass
class Frame:
    """One rendered scene, read back from the GPU (rows top to bottom)."""

    color: np.ndarray  # (h, w, 3) float32, unclamped
    coverage: np.ndarray  # (h, w) bool: a fragment of the mesh landed here
    timings: dict = field(default_factory=dict)  # seconds: draw, readback


@dataclass
class Program:
    """A linked student program plus what its compiler kept."""

    gl_program: moderngl.Program
    uniforms: dict  # name -> (gl_type, array_length)
    attributes: dict  # name -> gl_type (vertex inputs the linker kept)
    build_seconds: float
    drawn: bool = False  # llvmpipe JITs on the first draw; the bench separates that cost
    uploaded: dict = field(default_factory=dict)  # uniform name -> bytes last written (skip re-writes)
    owner: Renderer | None = None  # the renderer whose context holds it (a compatibility program: its own)
    # fixed-function state the program reads (a compatibility program's active gl_ uniforms and vertex
    # inputs, e.g. gl_ModelViewMatrix, gl_LightSource, gl_Vertex): nothing sets them here (grading refuses them)
    builtins: tuple = ()


def _open_context(device_index, profile: str = "core", backends=None):
    """(moderngl context, its glcontext loader, backend name) of the first of ``backends`` (default:
    :func:`backend_order`) that opens one; GLUnavailable saying what to install where none does."""
    global _current
    order = list(backends) if backends is not None else backend_order(egl_device=device_index)
    failures = []
    for backend in order:
        try:
            loader = loader_for(backend, profile, device_index)
            ctx = context_over(loader, profile)
        except Exception as exc:  # glcontext raises plain Exceptions with driver text
            failures.append((backend, str(exc).strip()[:200]))
            continue
        _current = ctx  # a new context is made current where it is created
        return ctx, loader, backend
    if profile == "compatibility":
        said = "; ".join(f"{BACKEND_WORDS.get(b, b)} said: {why}" for b, why in failures)
        raise GLUnavailable(f"cannot open an OpenGL compatibility-profile context, which GLSL 1.10 and 1.20 need "
                            f"({said})")
    helps = {"egl": MISSING_EGL_HELP, "glx": MISSING_GLX_HELP, **MISSING_NATIVE_HELP}
    raise GLUnavailable(" Or: ".join(f"{helps.get(b, f'cannot open an OpenGL context through {b}.')} (driver said: {why})"
                                     for b, why in failures))


_current = None  # the moderngl context current on this thread (grader.gl makes contexts current, nobody else)



class Renderer:
    """A headless GL context and the resources shared across every program it renders.

    ``profile`` "core" (what a worker creates) or "compatibility"; a core renderer opens its
    compatibility sibling on the first GLSL 1.10/1.20 program it is asked to build, and every call
    given a program (or a render in flight) of the sibling's is the sibling's to serve."""

    def __init__(self, device_index: int | None = None, profile: str = "core", family: dict | None = None,
                 backends=None):
        if device_index is None and os.environ.get("GRADER_EGL_DEVICE"):
            device_index = int(os.environ["GRADER_EGL_DEVICE"])
        self.device_index = device_index
        self.profile = profile
        t0 = time.perf_counter()
        # the backend: egl, glx, cgl or wgl (a sibling opens through its family's)
        self.ctx, self._loader, self.backend = _open_context(device_index, profile, backends)
        self.open_seconds = time.perf_counter() - t0
        self._family = family if family is not None else {}  # profile -> Renderer, shared by the siblings
        self._family[profile] = self
        info = self.ctx.info
        # what the result document's `renderer` says: the driver, its OpenGL, and the backend in brackets
        self.renderer = f"{info['GL_RENDERER']} / OpenGL {info['GL_VERSION']} ({self.backend})"
        # glFlush, which moderngl does not expose: it hands the queued draw to llvmpipe's rasteriser threads
        # now instead of at the read-back (None where the loader has none: a render is then shaded when read)
        self._flush = gl_function(self._loader, "glFlush", backend=self.backend)
        self.max_samples = int(self.ctx.max_samples)
        self._meshes: dict[str, tuple] = {}  # mesh key -> (buffers, index buffer, count)
        self._framebuffers: dict[tuple, tuple] = {}  # (w, h, samples, colour dtype) -> fbo(s)
        self._vaos: dict[tuple, moderngl.VertexArray] = {}
        # Texture.digest -> GL texture, uploaded once per context
        self._textures: dict[str, moderngl.Texture | moderngl.TextureCube] = {}
        self._pending: PendingRender | None = None  # the one in flight (submit), at most one
        # what was allocated or uploaded, and what a plan or cache let us skip (the bench reads it)
        self.stats = {"mesh_uploads": 0, "stream_uploads": 0, "vertex_arrays": 0, "framebuffers": 0,
                      "uniform_writes": 0, "uniform_writes_skipped": 0, "texture_uploads": 0}

    # -- contexts ---------------------------------------------------------------------
    def _use(self) -> None:
        """Make this renderer's context current (a no-op while it is: always, where there is one)."""
        global _current
        if _current is not self.ctx:
            self.ctx.__enter__()  # glcontext's, or EGLCompatibilityContext's: eglMakeCurrent
            _current = self.ctx

    def sibling(self, profile: str) -> Renderer:
        """The renderer of this one's family for ``profile``, opened on first use."""
        if profile not in self._family:
            Renderer(self.device_index, profile, self._family, backends=[self.backend])
        return self._family[profile]

    def cannot_compile(self, version: str) -> str | None:
        """Why this machine's backend cannot compile GLSL ``version`` (grader.glcontext.cannot_compile, asked of
        the family's core context), None where it can."""
        core = self._family.get("core", self)
        return cannot_compile(version, self.backend, core.ctx.version_code, core.ctx.extensions)

    @property
    def opened(self) -> dict:
        """{profile: seconds its context took to open} of the contexts this family opened so far."""
        return {p: r.open_seconds for p, r in self._family.items()}

    # -- programs ---------------------------------------------------------------------
    def build(self, vertex_source: str, fragment_source: str) -> Program:
        """Compile and link a program in the context its ``#version`` lines need (the compatibility
        sibling for GLSL 1.10/1.20); a WebGL 1 source without a ``#version`` line is given one
        (grader.glsl.driver_source), with the student's line numbers kept."""
        import moderngl

        versions = sorted({source_version(t) for t in (vertex_source, fragment_source)})
        for version in versions:  # before a sibling this backend cannot open, and before the driver
            reason = self.cannot_compile(version)
            if reason:
                raise UnsupportedVersion(version, self.backend, reason)
        profiles = {context_profile(v) for v in versions}
        profile = "compatibility" if "compatibility" in profiles else "core"
        if profile != self.profile:
            return self.sibling(profile).build(vertex_source, fragment_source)
        self.settle()
        self._use()
        t0 = time.perf_counter()
        try:
            prog = self.ctx.program(vertex_shader=driver_source(vertex_source),
                                    fragment_shader=driver_source(fragment_source))
        except moderngl.Error as exc:
            raise BuildError(*_split_build_log(str(exc))) from None
        uniforms, attributes = {}, {}
        for name in prog:
            member = prog[name]
            kind = type(member).__name__
            if kind == "Uniform":
                uniforms[name] = (member.gl_type, member.array_length)
            elif kind == "Attribute" and not name.startswith("gl_"):
                attributes[name] = member.gl_type
        builtins = _fixed_function_inputs(prog.glo, self._loader, self.backend) if self.profile == "compatibility" \
            else ()
        return Program(prog, uniforms, attributes, time.perf_counter() - t0, owner=self, builtins=builtins)

    def release(self, program: Program) -> None:
        if program.owner is not None and program.owner is not self:
            return program.owner.release(program)
        self.settle()
        self._use()
        for key in [k for k in self._vaos if k[0] == id(program.gl_program)]:
            self._vaos.pop(key).release()
        program.gl_program.release()

    # -- resources --------------------------------------------------------------------
    def _mesh_buffers(self, key: str, mesh: Mesh, streams):
        """Index buffer plus the vertex streams asked for, each uploaded once per context."""
        ctx = self.ctx
        if key not in self._meshes:
            self._meshes[key] = ({}, ctx.buffer(mesh.indices.tobytes()), mesh.indices.size)
            self.stats["mesh_uploads"] += 1
        buffers = self._meshes[key][0]
        for name in streams:
            data = mesh_stream(mesh, name)
            if name not in buffers and data is not None:
                buffers[name] = ctx.buffer(data.tobytes())
                self.stats["stream_uploads"] += 1
        return self._meshes[key]

    def _texture(self, texture):
        """A grader.textures.Texture as a GL texture, uploaded on first use and kept for the worker's life.

        2D images go bottom row first, so v = 1 is the top of the PNG (what course frameworks that
        flip on load give); cube faces go as they are (GL's cube-map faces run top to bottom).
        """
        import moderngl

        key = texture.digest
        if key not in self._textures:
            ctx = self.ctx
            srgb = GL_SRGB8_ALPHA8 if texture.srgb else None
            if texture.kind == "cube":
                size = texture.pixels.shape[1]
                tex = ctx.texture_cube((size, size), 4, np.ascontiguousarray(texture.pixels).tobytes(),
                                       internal_format=srgb)
            else:
                h, w = texture.pixels.shape[:2]
                tex = ctx.texture((w, h), 4, np.ascontiguousarray(texture.pixels[::-1]).tobytes(),
                                  internal_format=srgb)
                tex.repeat_x = tex.repeat_y = texture.wrap == "repeat"
            linear = texture.filter == "linear"
            mag = moderngl.LINEAR if linear else moderngl.NEAREST
            if texture.mipmaps:
                tex.build_mipmaps()
                tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR if linear else moderngl.NEAREST_MIPMAP_NEAREST, mag)
            else:
                tex.filter = (mag, mag)
            self._textures[key] = tex
            self.stats["texture_uploads"] += 1
        return self._textures[key]

    def drop_mesh(self, key: str) -> None:
        """Free a mesh's buffers and the vertex arrays bound to them (the bench's naive loop), in every
        context of the family."""
        for other in self._family.values():
            if other is not self:
                other._drop_mesh(key)
        self._drop_mesh(key)

    def _drop_mesh(self, key: str) -> None:
        self.settle()
        self._use()
        for vkey in [k for k in self._vaos if k[1] == key]:
            self._vaos.pop(vkey).release()
        if key in self._meshes:
            buffers, index_buffer, _ = self._meshes.pop(key)
            for buf in buffers.values():
                buf.release()
            index_buffer.release()

    def _framebuffer(self, width: int, height: int, samples: int, color_dtype: str = "f4"):
        key = (width, height, samples, color_dtype)
        if key not in self._framebuffers:
            ctx = self.ctx
            size = (width, height)
            single = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4, dtype=color_dtype)],
                                     depth_attachment=ctx.depth_renderbuffer(size))
            multi = None
            if samples:
                s = min(samples, self.max_samples)
                multi = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4, samples=s, dtype=color_dtype)],
                                        depth_attachment=ctx.depth_renderbuffer(size, samples=s))
            self._framebuffers[key] = (single, multi)
            self.stats["framebuffers"] += 1
        return self._framebuffers[key]

    # -- drawing ----------------------------------------------------------------------
    def set_uniforms(self, program: Program, plan: Plan, values: dict) -> None:
        """Upload the plan's uniforms (declared, kept by the compiler, of the declared type).

        Matrices go column-major; ints and bools as 32-bit integers. Arrays the compiler
        shrank (``vec4 c[8]`` using c[0..2] has length 3) get their first elements only:
        writing all eight would raise ``invalid uniform size``.
        """
        if program.owner is not None and program.owner is not self:
            return program.owner.set_uniforms(program, plan, values)
        self._use()
        prog = program.gl_program
        for name, gtype in plan.uniforms:
            length = program.uniforms[name][1]
            a = np.asarray(values[name])
            if len(gtype.shape) == 2:
                data = np.ascontiguousarray(np.swapaxes(a, -1, -2), dtype="f4")  # GL is column-major
            elif gtype.base == "uint":
                data = np.asarray(a, dtype="u4")
            elif gtype.base in ("int", "bool"):
                data = np.asarray(a, dtype="i4")
            else:
                data = np.asarray(a, dtype="f4")
            if data.ndim > len(gtype.shape):  # an array uniform
                data = data[:length]
            raw = data.tobytes()
            if program.uploaded.get(name) == raw:
                self.stats["uniform_writes_skipped"] += 1
                continue  # the program keeps its uniform values between draws
            # a name in program.uniforms is a Uniform (build() kept only those): a member has write()
            cast("moderngl.Uniform", prog[name]).write(raw)
            program.uploaded[name] = raw
            self.stats["uniform_writes"] += 1

    def render(self, program: Program, mesh: Mesh, plan: Plan, values: dict, background=(0.0, 0.0, 0.0),
               color_dtype: str = "f4") -> Frame:
        """Draw one scene as ``plan`` says and read it back (grader.draw.render_scene makes the plan
        and the values): :meth:`submit`, then :meth:`collect`.

        ``color_dtype`` "f2" renders into a half-float target (what some drivers give), read
        back as float32 either way (grader/robustness.py); a plan without a float target
        renders into RGBA8.
        """
        return self.collect(self.submit(program, mesh, plan, values, background, color_dtype))

    def submit(self, program: Program, mesh: Mesh, plan: Plan, values: dict, background=(0.0, 0.0, 0.0),
               color_dtype: str = "f4") -> PendingRender:
        """Draw one scene and flush it to the driver without waiting: llvmpipe's rasteriser threads
        shade it while the caller does other work (grading compares the previous scene), and
        :meth:`collect` reads it back. One render is in flight at a time: any other call here
        first reads back the one in flight (:meth:`settle`), since the next draw may reuse its
        framebuffer."""
        if program.owner is not None and program.owner is not self:
            return program.owner.submit(program, mesh, plan, values, background, color_dtype)
        self.settle()
        self._use()
        ctx = self.ctx
        width, height = plan.resolution
        if not plan.float_target:
            color_dtype = "f1"
        streams = tuple(stream for _, stream, _ in plan.attributes)
        single, multi = self._framebuffer(width, height, plan.samples, color_dtype)
        target = multi or single
        buffers, index_buffer, count = self._mesh_buffers(plan.mesh_key, mesh, streams)
        vao_key = (id(program.gl_program), plan.mesh_key)
        if vao_key not in self._vaos:
            content = [(buffers[stream], f"{components}f", name) for name, stream, components in plan.attributes]
            self._vaos[vao_key] = ctx.vertex_array(program.gl_program, content, index_buffer,
                                                   index_element_size=4, skip_errors=True)
            self.stats["vertex_arrays"] += 1
        vao = self._vaos[vao_key]
        self.set_uniforms(program, plan, values)
        for unit, (name, texture) in enumerate(plan.textures):
            self._texture(texture).use(location=unit)
            raw = np.int32(unit).tobytes()
            if program.uploaded.get(name) != raw:
                cast("moderngl.Uniform", program.gl_program[name]).write(raw)  # a sampler uniform
                program.uploaded[name] = raw

        t0 = time.perf_counter()
        target.use()
        ctx.viewport = (0, 0, width, height)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE)
        ctx.disable(ctx.BLEND)
        target.clear(*background, 0.0, depth=1.0)
        vao.render(vertices=count)
        if multi is not None:
            ctx.copy_framebuffer(single, multi)
        if self._flush is not None:
            self._flush()
        first = not program.drawn
        program.drawn = True
        pending = PendingRender(single, multi is not None, vao, count, tuple(background), color_dtype,
                                (width, height), time.perf_counter() - t0, first, owner=self)
        self._pending = pending
        return pending

    def settle(self) -> None:
        """Read back the render in flight, if any (it stays with its PendingRender for collect)."""
        pending, self._pending = self._pending, None
        if pending is not None:
            self._use()
            pending.frame = self._read_back(pending)

    def collect(self, pending: PendingRender) -> Frame:
        """The Frame of a :meth:`submit`, waiting for the driver to finish it."""
        if pending.owner is not None and pending.owner is not self:
            return pending.owner.collect(pending)
        if pending.frame is None:
            if pending is not self._pending:
                raise RuntimeError("collect() of a render that was never submitted here")
            self.settle()
        assert pending.frame is not None  # settle() read it back
        return pending.frame

    def _read_back(self, p: PendingRender) -> Frame:
        ctx = self.ctx
        width, height = p.size
        t0 = time.perf_counter()
        ctx.finish()
        t1 = time.perf_counter()
        single = p.single
        color: np.ndarray
        if p.color_dtype == "f1":  # read the bytes: Mesa's byte-to-float conversion on read is slower (bench)
            color = np.frombuffer(single.read(components=4, dtype="f1"), dtype=np.uint8)
            color = color.reshape(height, width, 4)[::-1, :, :3].astype(np.float32) / np.float32(255.0)
        else:
            color = np.frombuffer(single.read(components=4, dtype="f4"), dtype=np.float32)
            color = color.reshape(height, width, 4)[::-1, :, :3].copy()
        if p.multisampled:
            # the depth resolve is implementation-defined; cover from a single-sample pass
            single.use()
            single.clear(*p.background, 0.0, depth=1.0)
            p.vao.render(vertices=p.count)
        depth = np.frombuffer(single.read(components=1, attachment=-1, dtype="f4"), dtype=np.float32)
        coverage = depth.reshape(height, width)[::-1] < 1.0
        t2 = time.perf_counter()
        # draw: the main thread's part of drawing (submitting, then waiting for the rest)
        return Frame(color, coverage, {"draw": p.submit_seconds + (t1 - t0), "readback": t2 - t1,
                                       "first_draw": p.first_draw})


@dataclass
class PendingRender:
    """A draw :meth:`Renderer.submit` flushed to the driver and :meth:`Renderer.collect` reads back."""

    single: moderngl.Framebuffer  # the single-sample framebuffer read back (the MSAA target is resolved into it)
    multisampled: bool
    vao: moderngl.VertexArray
    count: int
    background: tuple[float, float, float]
    color_dtype: str
    size: tuple
    submit_seconds: float
    first_draw: bool
    owner: Renderer | None = None  # the renderer that drew it (collect() is its to answer)
    frame: Frame | None = None  # once read back


# built-ins a program may read that are no fixed-function state: the depth range (core GLSL has it too, and
# glDepthRange is left at 0..1) and the vertex shader's system values
_NOT_FIXED_FUNCTION = ("gl_DepthRange", "gl_VertexID", "gl_InstanceID", "gl_DrawID", "gl_BaseVertex",
                       "gl_BaseInstance")


def _fixed_function_inputs(glo: int, loader, backend: str = "") -> tuple:
    """The fixed-function state a linked program reads, by built-in name (``gl_LightSource[0].position``
    is ``gl_LightSource``), from GL's own list of its active uniforms and vertex inputs (moderngl leaves
    out the built-in ones, which have no location), through the context's ``loader``. Dead code is not in
    that list, so neither is a built-in only dead code reads."""
    import ctypes
    from ctypes import POINTER, byref, c_char_p, c_int, c_uint

    def gl(name, *argtypes):
        function = gl_function(loader, name, None, *argtypes, backend=backend)
        if function is None:
            raise RuntimeError(f"the OpenGL context has no {name}")
        return function

    get_program = gl("glGetProgramiv", c_uint, c_uint, POINTER(c_int))
    active = (c_uint, c_uint, c_int, POINTER(c_int), POINTER(c_int), POINTER(c_uint), c_char_p)
    found = []
    for count_enum, query in ((0x8B86, gl("glGetActiveUniform", *active)),  # GL_ACTIVE_UNIFORMS
                              (0x8B89, gl("glGetActiveAttrib", *active))):  # GL_ACTIVE_ATTRIBUTES
        count = c_int()
        get_program(glo, count_enum, byref(count))
        for i in range(count.value):
            name, length, size, kind = ctypes.create_string_buffer(256), c_int(), c_int(), c_uint()
            query(glo, i, 256, byref(length), byref(size), byref(kind), name)
            base = name.value.decode(errors="replace").split("[")[0].split(".")[0]
            if base.startswith("gl_") and base not in _NOT_FIXED_FUNCTION:
                found.append(base)
    return tuple(sorted(set(found)))


def _split_build_log(text: str) -> tuple[str, str]:
    """moderngl prefixes the driver's log with a stage banner; keep the stage and the log."""
    stage = "link"
    for banner, name in (("vertex_shader\n", "vertex"), ("fragment_shader\n", "fragment")):
        if banner in text:
            stage = name
            text = text.split(banner, 1)[1]
            break
    else:
        if "Program\n" in text:
            text = text.split("Program\n", 1)[1]
    lines = [ln for ln in text.splitlines() if not set(ln.strip()) <= {"="}]
    return stage, "\n".join(lines).strip()
