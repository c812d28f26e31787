"""How the grader's OpenGL context is opened: which backend (EGL, GLX, CGL, WGL), the GLSL versions each
can compile, and the loaders moderngl is built over.

grader/gl.py (the renderer) calls :func:`backend_order` and the loaders here when it opens a context;
nothing else does. Choosing the backend and refusing a version are pure functions of the platform, the
environment (``GRADER_GL``, read when asked) and the driver's version and extensions, so they are tested
without a context. The loaders are the only code here that touches a driver: glcontext's backends, and an
EGL compatibility-profile context glcontext cannot create (:class:`EGLCompatibilityContext`).
"""

from __future__ import annotations

import os
import platform
from typing import Any

from .errors import ReportedError
from .interface import context_profile

MISSING_EGL_HELP = (
    "cannot open a headless OpenGL context through EGL. Install Mesa's EGL and OpenGL drivers "
    "(Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri libgl1, as root; Fedora: mesa-libEGL "
    "mesa-dri-drivers) or, on a machine with a GPU, its vendor's EGL driver."
)
MISSING_GLX_HELP = (
    "cannot open an OpenGL context through GLX: it needs an X display (DISPLAY; on a machine without one, "
    "run the grader under xvfb-run, from the xvfb package) and Mesa's GLX (libglx-mesa0 libgl1-mesa-dri libgl1)."
)
MISSING_NATIVE_HELP = {
    "cgl": "cannot open an OpenGL 3.3 core context through macOS's OpenGL (CGL), which macOS offers as OpenGL "
           "4.1 core (deprecated since macOS 10.14, not removed): docs/students.md says what to do instead.",
    "wgl": "cannot open an OpenGL 3.3 core context through Windows' OpenGL (WGL): install your graphics card's "
           "own driver (Windows' generic one is OpenGL 1.1; a virtual machine or a Remote Desktop session may "
           "offer none), or run the grader in WSL2 (docs/students.md).",
}
GL_ENV = "GRADER_GL"  # egl | glx | native; unset: EGL (then GLX, with a display) on Linux; the platform's own elsewhere
CHOICES = ("egl", "glx", "native")
BACKEND_WORDS = {"egl": "EGL", "glx": "GLX", "cgl": "macOS's OpenGL (CGL)", "wgl": "Windows' OpenGL (WGL)"}


class GLUnavailable(RuntimeError):
    """No OpenGL context could be created; the message says what to install."""


class UnsupportedVersion(ReportedError):
    """A GLSL version this backend cannot compile (``reason`` says why), refused before the driver sees it;
    grader.grading names the assignment and what to use instead (:func:`version_advice`)."""

    def __init__(self, version: str, backend: str, reason: str):
        super().__init__(f"{describe_version(version)} cannot be compiled through {BACKEND_WORDS.get(backend, backend)}: "
                         f"{reason}")
        self.version, self.backend, self.reason = version, backend, reason


def native_backend(system: str | None = None) -> str:
    """The platform's own OpenGL backend, the one moderngl's standalone context uses by default: cgl on
    macOS, wgl on Windows, glx (X11) on Linux and every other system."""
    name = (platform.system() if system is None else system).lower()
    if name.startswith("darwin"):
        return "cgl"
    if name.startswith(("windows", "cygwin", "msys")):
        return "wgl"
    return "glx"


def backend_order(asked: str | None = None, system: str | None = None, egl_device: int | None = None,
                  display: str | None = None) -> list[str]:
    """The backends to try, in order, for ``GRADER_GL`` (``asked``; default: the environment's).

    Unset: EGL, then GLX, where the platform's own is GLX (Linux: EGL needs no display; GLX is the
    fallback of a machine with an X display, ``display``, default $DISPLAY, and no EGL); a chosen EGL
    device (GRADER_EGL_DEVICE) means EGL alone. ``native`` is the platform's own (:func:`native_backend`);
    ``egl`` or ``glx`` that one alone."""
    asked = (os.environ.get(GL_ENV, "") if asked is None else asked).strip().lower()
    native = native_backend(system)
    if not asked:
        if native != "glx":
            return [native]
        shown = os.environ.get("DISPLAY") if display is None else display
        return ["egl", "glx"] if shown and egl_device is None else ["egl"]
    if asked == "native":
        return [native]
    if asked in ("egl", "glx"):
        return [asked]
    raise GLUnavailable(f"{GL_ENV}={asked!r} names no OpenGL backend: use one of {', '.join(CHOICES)}, or leave "
                        f"it unset (EGL, else GLX, on Linux; the platform's own on macOS and Windows)")


def describe_version(version: str) -> str:
    """"120" -> "GLSL 1.20", "300 es" -> "GLSL ES 3.00", "100" -> "GLSL ES 1.00 (WebGL 1)", "330 core" -> "GLSL 3.30"."""
    number, _, profile = version.partition(" ")
    if not number.isdigit() or len(number) != 3:
        return f"GLSL {version}"
    dotted = f"{number[0]}.{number[1:]}"
    if number == "100":
        return "GLSL ES 1.00 (WebGL 1)"
    if profile == "es":
        return f"GLSL ES {dotted}"
    return f"GLSL {dotted}" + (" compatibility" if profile == "compatibility" else "")


# the extension through which a desktop core context compiles each GLSL ES version
ES_EXTENSIONS = {"100": "GL_ARB_ES2_compatibility", "300 es": "GL_ARB_ES3_compatibility",
                 "310 es": "GL_ARB_ES3_1_compatibility", "320 es": "GL_ARB_ES3_2_compatibility"}


def cannot_compile(version: str, backend: str, version_code: int, extensions) -> str | None:
    """Why ``version`` (normalised: "330 core", "300 es", "100", "120") cannot be compiled through ``backend``
    whose core context is OpenGL ``version_code`` (330, 410, 450) with ``extensions``; None where it can, or
    where only the driver can tell (a version line this does not read).

    macOS creates a compatibility profile only as OpenGL 2.1 and its 3.2+ contexts are core and
    forward-compatible (4.1 at most), and Apple's compiler reads no GLSL ES; glcontext's WGL backend creates
    core profiles only. Elsewhere GLSL ES compiles in the core context through ARB_ES*_compatibility,
    GLSL 1.10/1.20 in a compatibility-profile context opened beside it."""
    number, _, profile = version.partition(" ")
    if not number.isdigit():
        return None
    if context_profile(version) == "compatibility":
        if backend == "cgl":
            return ("macOS offers GLSL 1.10 and 1.20 only in a legacy OpenGL 2.1 context, in which the grader cannot "
                    "render (it needs OpenGL 3.3), and its OpenGL 3.2+ contexts are core and forward-compatible, "
                    "which refuse them")
        if backend == "wgl":
            return ("the grader opens the compatibility-profile context GLSL 1.10 and 1.20 need through EGL or GLX "
                    "only (glcontext's WGL backend creates core profiles)")
        return None
    if number == "100" or profile == "es":
        if backend == "cgl":
            return "macOS's OpenGL compiles no GLSL ES (its shading languages are desktop GLSL 1.10 to 4.10)"
        needed = ES_EXTENSIONS.get(version)
        if needed and needed not in extensions:
            return f"this driver's OpenGL {version_code // 100}.{version_code % 100 // 10} lacks {needed}"
        return None
    if int(number) > version_code:
        top = f"{version_code // 100}.{version_code % 100:02d}"
        return (f"this driver's OpenGL {version_code // 100}.{version_code % 100 // 10} compiles GLSL up to {top}"
                + (" (macOS's newest)" if backend == "cgl" else ""))
    return None


def version_advice(assignment: str, error: UnsupportedVersion, accepted, can_compile) -> str:
    """The one message for a student whose ``assignment`` is written in a version this machine cannot compile:
    which, why, and what to use instead (another of the ``accepted`` versions ``can_compile(v)`` allows, else
    another machine)."""
    others = [v for v in accepted if v != error.version and can_compile(v)]
    text = f"{assignment}: {error}."
    if others:
        lines = " or ".join(f"'#version {v}'" for v in others)
        return text + f" This assignment also accepts {lines}, which compiles here: write that instead."
    return text + (" Check this assignment on Linux or in WSL2 on Windows (docs/students.md), or submit it: the "
                   "course's grader renders it on Linux.")


def loader_for(backend: str, profile: str, device_index: int | None):
    """A glcontext context (made current) of ``backend`` and ``profile``, in moderngl's loader protocol.

    EGL: glcontext's for the core profile (surfaceless, on ``device_index``), :class:`EGLCompatibilityContext` for the
    compatibility profile, which glcontext's EGL backend cannot create. GLX: glcontext's X11 backend (the
    platform default on Linux), with ``glversion=0`` for the compatibility profile: a context made by
    glXCreateContext, which Mesa and the vendors' drivers give as their newest compatibility profile. CGL
    and WGL: glcontext's, core profiles only (:func:`cannot_compile` refuses the rest first)."""
    import glcontext  # type: ignore[import-untyped]  # (no type information: glcontext 3.1 ships none)

    if backend == "egl":
        if native_backend() != "glx":
            raise RuntimeError("glcontext has an EGL backend on Linux only: leave GRADER_GL unset, or set it to native")
        if profile == "compatibility":
            return EGLCompatibilityContext(device_index)
        extra = {} if device_index is None else {"device_index": device_index}
        return glcontext.get_backend_by_name("egl")(mode="standalone", glversion=330, **extra)
    if backend != native_backend():
        raise RuntimeError(f"{BACKEND_WORDS.get(backend, backend)} is not this system's OpenGL backend "
                           f"({BACKEND_WORDS[native_backend()]} is)")
    if profile == "compatibility":
        if backend != "glx":
            raise RuntimeError(f"{BACKEND_WORDS[backend]} offers no compatibility profile here")
        return glcontext.default_backend()(mode="standalone", glversion=0)
    return glcontext.default_backend()(mode="standalone", glversion=330)


def context_over(loader, profile: str = "core"):
    """A moderngl Context over a glcontext context (moderngl.create_context's construction of a standalone
    context, with the loader kept by the caller: the context is surfaceless, or on its own hidden window)."""
    from collections import deque

    import moderngl
    from moderngl import mgl  # type: ignore[attr-defined]

    ctx: Any = moderngl.Context.__new__(moderngl.Context)  # its private fields are set here, as moderngl does
    ctx.mglo, ctx.version_code = mgl.create_context(context=loader)
    ctx._info, ctx._extensions, ctx.extra, ctx._gc_mode = None, None, None, None
    ctx._objects, ctx._screen, ctx.fbo = deque(), None, None
    if ctx.version_code < 330:
        which = "the compatibility profile" if profile == "compatibility" else "the driver"
        raise RuntimeError(f"{which} offers OpenGL {ctx.version_code // 100}.{ctx.version_code % 100 // 10}, "
                           f"not 3.3")
    return ctx


def gl_function(loader, name: str, restype=None, *argtypes, backend: str = ""):
    """The GL function ``name`` of a context, from its own loader (glcontext's ``load_opengl_function``, or
    ``load`` where a backend has only that); None where the loader has none."""
    import ctypes

    load = getattr(loader, "load_opengl_function", None) or getattr(loader, "load", None)
    address = load(name) if load is not None else 0
    if not address:
        return None
    # GL's calling convention is stdcall on 32-bit Windows (the same as cdecl on 64-bit)
    prototype = getattr(ctypes, "WINFUNCTYPE", ctypes.CFUNCTYPE) if backend == "wgl" else ctypes.CFUNCTYPE
    return prototype(restype, *argtypes)(address)



class EGLCompatibilityContext:
    """A compatibility-profile OpenGL context through EGL, in moderngl's loader protocol
    (``load_opengl_function``, ``__enter__``, ``__exit__``, ``release``).

    glcontext's EGL backend creates core profiles only; this creates the context glcontext would
    (the same EGL device, surfaceless, pbuffer-capable config) with
    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT instead, and hands moderngl its functions."""

    EGL_PLATFORM_DEVICE_EXT = 0x313F
    EGL_OPENGL_API = 0x30A2
    EGL_DRAW, EGL_READ = 0x3059, 0x305A
    # EGL_SURFACE_TYPE pbuffer, RED/GREEN/BLUE 8, DEPTH 8, EGL_RENDERABLE_TYPE OpenGL: glcontext's config
    CONFIG = (0x3033, 0x0001, 0x3024, 8, 0x3023, 8, 0x3022, 8, 0x3025, 8, 0x3040, 0x0008, 0x3038)
    CONTEXT = (0x3098, 3, 0x30FB, 3, 0x30FD, 0x0002, 0x3038)  # 3.3 or newer, compatibility profile

    def __init__(self, device_index: int | None):
        import ctypes
        from ctypes import POINTER, byref, c_int, c_uint, c_void_p

        egl = ctypes.CDLL("libEGL.so.1")
        self._egl = egl
        egl.eglGetProcAddress.restype = c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        egl.eglGetError.restype = c_int
        egl.eglInitialize.argtypes = [c_void_p, POINTER(c_int), POINTER(c_int)]
        egl.eglChooseConfig.argtypes = [c_void_p, POINTER(c_int), POINTER(c_void_p), c_int, POINTER(c_int)]
        egl.eglBindAPI.argtypes = [c_uint]
        egl.eglCreateContext.restype = c_void_p
        egl.eglCreateContext.argtypes = [c_void_p, c_void_p, c_void_p, POINTER(c_int)]
        egl.eglMakeCurrent.argtypes = [c_void_p, c_void_p, c_void_p, c_void_p]
        egl.eglDestroyContext.argtypes = [c_void_p, c_void_p]
        for name in ("eglGetCurrentDisplay", "eglGetCurrentContext"):
            getattr(egl, name).restype = c_void_p
        egl.eglGetCurrentSurface.restype = c_void_p
        egl.eglGetCurrentSurface.argtypes = [c_int]

        def extension(name, restype, *argtypes):
            address = egl.eglGetProcAddress(name.encode())
            if not address:
                raise RuntimeError(f"{name} not found")
            return ctypes.CFUNCTYPE(restype, *argtypes)(address)

        query_devices = extension("eglQueryDevicesEXT", c_uint, c_int, POINTER(c_void_p), POINTER(c_int))
        platform_display = extension("eglGetPlatformDisplayEXT", c_void_p, c_uint, c_void_p, POINTER(c_int))
        devices, count = (c_void_p * 64)(), c_int()
        if not query_devices(64, devices, byref(count)):
            raise RuntimeError(f"eglQueryDevicesEXT failed (0x{egl.eglGetError():x})")
        index = device_index or 0
        if not 0 <= index < count.value:
            raise RuntimeError(f"no EGL device {index} (there are {count.value})")
        self.display = platform_display(self.EGL_PLATFORM_DEVICE_EXT, devices[index], None)
        if not self.display or not egl.eglInitialize(self.display, None, None):
            raise RuntimeError(f"eglInitialize failed (0x{egl.eglGetError():x})")
        config, found = c_void_p(), c_int()
        if not egl.eglChooseConfig(self.display, (c_int * len(self.CONFIG))(*self.CONFIG), byref(config), 1,
                                   byref(found)) or not found.value:
            raise RuntimeError(f"eglChooseConfig failed (0x{egl.eglGetError():x})")
        if not egl.eglBindAPI(self.EGL_OPENGL_API):
            raise RuntimeError(f"eglBindAPI failed (0x{egl.eglGetError():x})")
        self.context = egl.eglCreateContext(self.display, config, None, (c_int * len(self.CONTEXT))(*self.CONTEXT))
        if not self.context:
            raise RuntimeError(f"eglCreateContext of a compatibility profile failed (0x{egl.eglGetError():x})")
        self._previous: tuple | None = None  # what __enter__ found current, for __exit__ (one slot, as glcontext)
        self.make_current()

    def make_current(self) -> None:
        if not self._egl.eglMakeCurrent(self.display, None, None, self.context):
            raise RuntimeError(f"eglMakeCurrent failed (0x{self._egl.eglGetError():x})")

    def load_opengl_function(self, name: str) -> int:
        return self._egl.eglGetProcAddress(name.encode()) or 0

    def __enter__(self):
        egl = self._egl
        self._previous = (egl.eglGetCurrentDisplay(), egl.eglGetCurrentSurface(self.EGL_DRAW),
                          egl.eglGetCurrentSurface(self.EGL_READ), egl.eglGetCurrentContext())
        self.make_current()

    def __exit__(self, *args):
        if self._previous is not None and self._previous[0]:
            self._egl.eglMakeCurrent(*self._previous)
        self._previous = None

    def release(self):
        if self.context:
            self._egl.eglDestroyContext(self.display, self.context)
            self.context = None
