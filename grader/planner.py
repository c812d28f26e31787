"""What one draw needs, derived from the scene's declaration and the compiled program.

The renderer allocates and uploads only what the :class:`Plan` lists: a multisample
target only for a scene that declares ``msaa``, the single-sample coverage pass only
then, a float colour target only where NaN/Inf must be seen, the vertex streams the
interface binds to attributes the linker kept (a texcoord stream is never uploaded for a
program that does not read one), a texture unit for each declared sampler the compiler
kept, and the declared uniforms the compiler kept with the declared type (moderngl raises KeyError for a removed one; a shrunken array gets its
first elements only; a uniform of another type is never written, the build reports it).

Pure: no GL here; :mod:`grader.gl` executes plans, the bench measures what each skip
saves (docs/performance.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from .interface import STREAMS
from .meshes import Mesh
from .course.model import Scene


@dataclass(frozen=True)
class Plan:
    """Resources one draw of one scene needs; every field is a decision with a reason."""

    resolution: tuple  # (width, height)
    samples: int  # 0: no multisample target is allocated
    float_target: bool  # RGBA32F colour (keeps NaN/Inf/>1) instead of RGBA8
    coverage_pass: bool  # a second, single-sample draw for coverage (the MSAA depth resolve is undefined)
    mesh_key: str  # the geometry's identity: its buffers are uploaded once per context
    attributes: tuple  # ((GLSL name, mesh stream, components), ...) to upload and bind
    uniforms: tuple  # ((GLSL name, interface.GLSLType), ...) to upload: declared, kept, of the declared type
    textures: tuple = ()  # ((sampler uniform, textures.Texture), ...): bound to units 0, 1, ... in this order


def mesh_stream(mesh: Mesh, stream: str):
    """A mesh's array for a stream, or None where the mesh has none (no texcoords, no tangents, no colours)."""
    return {"position": mesh.positions, "normal": mesh.normals, "texcoord": mesh.texcoords,
            "tangent": getattr(mesh, "tangents", None), "color": getattr(mesh, "colors", None)}[stream]


def plan_scene(scene: Scene, mesh: Mesh, program_uniforms: dict, program_attributes, *, max_samples: int = 4,
               detect_nonfinite: bool = True, msaa: int | None = None, mesh_key: str | None = None) -> Plan:
    """The plan for drawing ``scene`` with a program that kept ``program_uniforms`` / ``program_attributes``.

    Parameters
    ----------
    scene, mesh
        The scene's declaration and its built mesh.
    program_uniforms
        ``Program.uniforms``: name -> (gl_type, array_length) of the uniforms the compiler kept.
    program_attributes
        ``Program.attributes``: the vertex inputs the linker kept (names).
    max_samples
        The context's limit; a scene asking for more gets the limit.
    detect_nonfinite
        Grading must see NaN and Inf (a float target); a preview may settle for 8 bits,
        which equals round(clamp(f)·255) of the float target (measured on llvmpipe).
    msaa, mesh_key
        Override the scene's MSAA (robustness toggles it) and the mesh's identity (a
        replacement mesh: stress's degenerate normals).
    """
    wanted = scene.msaa if msaa is None else msaa
    samples = min(int(wanted), int(max_samples)) if wanted else 0
    attributes = tuple((name, stream, STREAMS[stream]) for name, stream in scene.interface.attributes
                       if name in program_attributes and mesh_stream(mesh, stream) is not None)
    uniforms, textures = [], []
    for name, _, texture in scene.texture_bindings():
        kept = program_uniforms.get(name)
        if kept is not None and kept[0] == scene.interface.uniform_map[name].type.gl_enum:
            textures.append((name, texture))  # a sampler the compiler removed needs no texture unit
    for u in scene.interface.uniforms:
        if u.type.base == "sampler":
            continue
        kept = program_uniforms.get(u.name)
        if kept is not None and kept[0] == u.type.gl_enum and (kept[1] == 1 or u.length > 1):
            uniforms.append((u.name, u.type))
    return Plan(
        resolution=tuple(scene.resolution),
        samples=samples,
        float_target=bool(detect_nonfinite),
        coverage_pass=samples > 0,
        mesh_key=mesh_key or scene.mesh.key(),
        attributes=attributes,
        uniforms=tuple(uniforms),
        textures=tuple(textures),
    )
