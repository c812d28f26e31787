"""An independent float64 reference: the scenes rasterised and lit in NumPy, no GLSL, no GL.

The GL reference images are renders of the reference solutions by one driver. If that
solution or that driver is wrong, every student is graded against a wrong picture. This
package renders the same scenes from the same data (:meth:`grader.course.model.Scene.uniforms`
and the mesh) by a different route — the fixed-function pipeline written out in float64
(:mod:`.raster`) and the lecture's lighting models evaluated per pixel (:mod:`.models`, one
module per model of :mod:`grader.lighting`), textures sampled by :mod:`grader.sampling` — so
CI can check that the two agree (:mod:`.agreement`; tests/test_oracle.py; figures in
docs/accuracy.md, "Reference oracle"). dEQP builds the references of its shader-render tests
the same way (a software evaluation of the expected shader result at each fragment).

Instructor-only: the lighting models written out in NumPy are an answer key, so the student
bundle leaves this package out, and no module it ships imports it (grader/export/command.py,
INSTRUCTOR_ONLY; tests/test_export.py walks the bundle's imports).

Entry points: :func:`render` (a scene to an :class:`OracleFrame`), :func:`agreement` (a GL image
against a frame), :data:`SHADERS` (lighting model name -> its shade function).
"""

from __future__ import annotations

from .agreement import EDGE_TOLERANCE, INTERIOR_TOLERANCE, Agreement, agreement
from .models import SHADED, SHADERS, Shader
from .models.common import spec_pow
from .raster import SUBPIXEL_BITS, Fragments, clip_near, rasterize, vertex_stage
from .render import OracleFrame, discontinuities, render

__all__ = ["Agreement", "EDGE_TOLERANCE", "Fragments", "INTERIOR_TOLERANCE", "OracleFrame", "SHADED", "SHADERS",
           "SUBPIXEL_BITS", "Shader", "agreement", "clip_near", "discontinuities", "rasterize", "render", "spec_pow",
           "vertex_stage"]
