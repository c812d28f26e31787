"""What one scene needs from the renderer, derived from its declaration and the compiled program.

The renderer allocates and uploads only what the :class:`Plan` lists: a multisample
target only for a scene that declares ``msaa``, the single-sample coverage pass only
then, a float colour target only where NaN/Inf must be seen, vertex attributes only
where the linked program kept them (a texcoord stream is never uploaded for a program
that does not read one), texture units only for samplers the scene provides (the fixed
interface has none), and uniforms only where the compiler kept them (moderngl raises
KeyError for a removed one; a shrunken array gets its first elements only).

Pure: no GL here; :mod:`grader.gl` executes plans, the bench measures what each skip
saves (docs/performance.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from .meshes import Mesh
from .scene import Scene

# Vertex streams a mesh can provide, by the attribute name of the fixed GLSL interface.
MESH_STREAMS = ("position", "normal", "texcoord")


@dataclass(frozen=True)
class Plan:
    """Resources one draw of one scene needs; every field is a decision with a reason."""

    resolution: tuple  # (width, height)
    samples: int  # 0: no multisample target is allocated
    depth: bool  # depth attachment: hidden-surface removal and the coverage mask
    float_target: bool  # RGBA32F colour (keeps NaN/Inf/>1) instead of RGBA8
    coverage_pass: bool  # a second, single-sample draw for coverage (the MSAA depth resolve is undefined)
    attributes: tuple  # vertex streams to upload and bind, in MESH_STREAMS order
    textures: tuple  # sampler uniforms to bind a texture to
    uniforms: tuple  # uniform names to upload
    skipped_uniforms: tuple  # set by the scene but removed by the compiler: not uploaded

    @property
    def framebuffer_key(self) -> tuple:
        """Framebuffers are pooled by what they hold, not per scene."""
        return (*self.resolution, self.samples, self.float_target, self.depth)

    def describe(self) -> str:
        parts = [f"{self.resolution[0]}x{self.resolution[1]}", f"MSAA {self.samples}x" if self.samples else "no MSAA",
                 "float RGBA" if self.float_target else "RGBA8", "depth" if self.depth else "no depth",
                 f"streams {'+'.join(self.attributes) or 'none'}", f"{len(self.uniforms)} uniforms"]
        if self.skipped_uniforms:
            parts.append(f"{len(self.skipped_uniforms)} removed by the compiler")
        return ", ".join(parts)


def available_streams(mesh: Mesh) -> tuple:
    return tuple(n for n in MESH_STREAMS if n != "texcoord" or mesh.texcoords is not None)


def plan_scene(scene: Scene, mesh: Mesh, program_uniforms: dict, program_attributes, *, max_samples: int = 4,
               detect_nonfinite: bool = True, uniforms: dict | None = None) -> Plan:
    """The plan for drawing ``scene`` with a program that kept ``program_uniforms`` / ``program_attributes``.

    Parameters
    ----------
    scene, mesh
        The scene's declaration and its built mesh.
    program_uniforms
        ``Program.uniforms``: name -> (gl_type, array_length) of the uniforms the compiler kept.
    program_attributes
        ``Program.attributes``: the vertex inputs the linker kept.
    max_samples
        The context's limit; a scene asking for more gets the limit.
    detect_nonfinite
        Grading must see NaN and Inf (a float target); a preview may settle for 8 bits,
        which equals round(clamp(f)·255) of the float target (../shared/NOTES.md).
    uniforms
        The values the scene sets (``scene.uniforms()`` when None).
    """
    values = scene.uniforms() if uniforms is None else uniforms
    samples = min(int(scene.msaa), int(max_samples)) if scene.msaa else 0
    kept = set(program_uniforms)
    streams = available_streams(mesh)
    return Plan(
        resolution=tuple(scene.resolution),
        samples=samples,
        # every scene needs it twice over: closed meshes with culling off overdraw their back
        # faces without it, and the coverage mask (the compared region) is read from it
        depth=True,
        float_target=bool(detect_nonfinite),
        coverage_pass=samples > 0,
        attributes=tuple(n for n in streams if n in program_attributes),
        textures=(),  # the assignments' interface declares no samplers, so none is bound
        uniforms=tuple(n for n in values if n in kept),
        skipped_uniforms=tuple(n for n in values if n not in kept),
    )

