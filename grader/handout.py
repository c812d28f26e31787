"""Student handouts (assignments/<name>.md), generated from the same YAML the grader reads.

``grader reference build`` writes them; a test regenerates each one and asserts the file
in the repository is identical, so the handout's interface table (name, declaration,
what it holds) can never drift from what the grader binds and uploads.
"""

from __future__ import annotations

from pathlib import Path

from .atomic import write_text
from .interface import STREAMS, context_profile, describe_value, is_legacy
from .lighting import model
from .rule import Rule
from .course.model import Assignment

STREAM_DOCS = {
    "position": "the vertex position in object space",
    "normal": "the unit vertex normal in object space",
    "texcoord": "the texture coordinates (u, v)",
    "tangent": "the tangent in object space (xyz) and the bitangent's sign (w)",
    "color": "the vertex colour, RGBA (each 0 to 1; the scene's mesh says where it comes from)",
}


def _fmt(v) -> str:
    if isinstance(v, (int, float)):
        return f"{v:g}"
    return "(" + ", ".join(f"{x:g}" if not isinstance(x, tuple) else _fmt(x) for x in v) + ")"


def _declaration(u) -> str:
    """The GLSL a student writes for one declared uniform."""
    name = u.name
    array = f"[{u.count}]" if u.count and not u.expands else ""
    if "." in name:
        holder, member = name.rsplit(".", 1)
        holder = holder.replace("[i]", f"[{u.count}]")
        return f"`{u.type.name} {member}{array};` in a struct: `uniform <struct> {holder};`"
    if u.expands:
        return f"`uniform {u.type.name} {name.replace('[i]', f'[{u.count}]')};`"
    return f"`uniform {u.type.name} {name}{array};`"


def _interface_lines(a: Assignment) -> list[str]:
    i = a.interface
    versions = " or ".join(f"`#version {v}`" for v in i.glsl)
    legacy = [v for v in i.glsl if is_legacy(v)]
    only_legacy = len(legacy) == len(i.glsl)
    start = f"- Both shaders start with {versions}"
    if "100" in i.glsl:
        start += ", or have no `#version` line at all, as WebGL 1 shaders are written (that is GLSL ES 1.00)"
    out = ["## The interface (the grader binds and sets exactly these)", "",
           f"- Your files: `{a.vertex_file}` (the vertex shader) and `{a.fragment_file}` (the fragment shader), in "
           f"a folder named `{a.name}/`.",
           start + "."]
    if any(v.endswith(" es") or v == "100" for v in i.glsl):
        out.append("- GLSL ES: the fragment shader declares a default precision (e.g. `precision mediump float;`).")
    if only_legacy:
        out.append("- Output: write the colour to `gl_FragColor` (a `vec4`); vertex inputs are `attribute`s, "
                   "what the vertex shader hands on is `varying`.")
    elif legacy:
        out.append("- Output: one `vec4` at location 0 (e.g. `out vec4 fragColor;`), or `gl_FragColor` under "
                   + " or ".join(f"`#version {v}`" for v in legacy) + ".")
    else:
        out.append("- Output: one `vec4` at location 0 (e.g. `out vec4 fragColor;`).")
    if any(context_profile(v) == "compatibility" for v in i.glsl):
        out.append("- The fixed-function state (`gl_Vertex`, `gl_Normal`, `gl_ModelViewMatrix`, `gl_NormalMatrix`, "
                   "`ftransform()`, `gl_LightSource`, …) is not set: a shader that reads it does not compile here. "
                   "Use the inputs and uniforms below.")
    arrays = [d for d in i.declarations if d.value.index == "i"]
    if arrays:
        n = min(d.count for d in arrays)
        # the course's own name for the count (the interface's uniform whose value is num_lights), never the YAML's
        count = next((d.name for d in i.declarations if d.value.kind == "scene" and d.value.field == "num_lights"),
                     None)
        line = f"- The light arrays have {n} entries"
        if count:
            line += f"; loop over `i < {count}`"
        if i.unused_light:
            past = f"`{count}`" if count else "the scene's lights"
            line += f": the entries past {past} hold a decoy light that must not light the model"
        out.append(line + ".")
    if any(s.transform.scale[0] != s.transform.scale[1] or s.transform.scale[1] != s.transform.scale[2]
           for s in a.scenes):
        out.append("- Models may be scaled non-uniformly: transform normals by the inverse transpose of the "
                   "model-view matrix.")
    out += ["", "| vertex input | declaration | holds |", "|---|---|---|"]
    for name, stream in i.attributes:
        glsl_type = {2: "vec2", 3: "vec3", 4: "vec4"}[STREAMS[stream]]
        out.append(f"| `{name}` | `{'attribute' if only_legacy else 'in'} {glsl_type} {name};` | "
                   f"{STREAM_DOCS.get(stream, stream)} |")
    out += ["", "| uniform | declaration | holds |", "|---|---|---|"]
    slots = i.light_slots()
    for d in i.declarations:
        holds = d.doc or describe_value(d.value)
        if d.value.kind == "scene" and d.value.field == "num_lights" and not d.doc:
            holds += f" (1 … {slots})"
        out.append(f"| `{d.name}` | {_declaration(d)} | {holds} |")
    out += ["", "Uniforms and inputs your shaders do not use may be left out; the grader skips them.", ""]
    return out


def _scene_lines(a: Assignment) -> list[str]:
    out = ["## Scenes", "",
           f"{len(a.scenes)} scenes, {a.max_score:g} points. Each scene passes when at most the given fraction "
           "of the object's pixels lies outside the reference's 3×3 neighbourhood range (± tolerance) and SSIM "
           "reaches its floor.", ""]
    several = any(len(s.lights) > 1 for s in a.scenes) or any(d.value.index == "i"
                                                               for d in a.interface.declarations)
    known = model(a.lighting_model)
    for s in a.scenes:
        out += [f"### {s.name} ({s.points:g} point{'s' if s.points != 1 else ''})", ""]
        if s.tests:
            out += [s.tests, ""]
        if s.hidden:
            out += ["*Hidden scene: graded, but its picture and values are shown only after the deadline.*", ""]
            continue
        first = s.renders[0].label  # an animation's images are its frames' (name@k): show frame 0
        out += [f"![reference render of {s.name}{' (frame 0)' if s.frames else ''}]"
                f"(../reference/images/{a.name}/{first}.png)", "",
                f"- mesh: {_mesh_words(a, s)}; resolution {s.resolution[0]}×{s.resolution[1]}",
                f"- camera: eye {_fmt(s.camera.eye)}, target {_fmt(s.camera.target)}, fov_y {s.camera.fov_y:g}°"]
        t = s.transform
        parts = []
        if any(t.translate):
            parts.append(f"translate {_fmt(t.translate)}")
        parts += [f"rotate {deg:g}° about {_fmt(axis)}" for axis, deg in t.rotate]
        if t.scale != (1.0, 1.0, 1.0):
            parts.append(f"scale {_fmt(t.scale)}")
        out.append(f"- model: {', '.join(parts) if parts else 'identity'}")
        for k, li in enumerate(s.lights):
            kind = (known.light_kind(li) if known else None) or _light_kind(a, li)
            label = f"light[{k}]" if several else "light"
            fields = [f"position {_fmt(li.position)}"] + [
                f"{name} {_fmt(v[:3] if name in ('Ia', 'Id', 'Is') else v)}"
                for name, v in li.fields().items() if name != "position"]
            out.append(f"- {label} ({kind}): {', '.join(fields)}")
        out += _animation_lines(s)
        mat = s.material.fields()
        if mat:
            out.append("- material: " + ", ".join(
                f"{name} {_fmt(v[:3] if name in ('Ka', 'Kd', 'Ks') else v)}" for name, v in mat.items()))
        if s.values:
            out.append("- uniforms: " + ", ".join(f"{name} {_fmt(v)}" for name, v in s.values))
        out += [f"- `{uniform}`: {_texture_words(t)}" for uniform, _, t in s.texture_bindings()]
        out += [f"- pass rule: tolerance {s.thresholds.tolerance:g}/255, shift radius {s.thresholds.shift_radius}, "
                f"at most {100 * s.thresholds.max_failing_fraction:g} % failing pixels, SSIM ≥ "
                f"{s.thresholds.min_ssim:g}", ""]
    return out


def _mesh_words(a: Assignment, s) -> str:
    """The scene's mesh, and where its vertex colours come from when the interface reads them."""
    words = s.mesh.describe()
    if "color" in a.interface.streams and s.mesh.vertex_colors is None:
        words += ", the vertex colours of the file"
    return words


def _light_kind(a: Assignment, light) -> str:
    """What the handout calls a light the lighting model does not name: by its w, and a positional light
    that gives a direction field (the assignment's light_directions, e.g. the design: key's) is a spotlight."""
    if light.is_directional:
        return "directional"
    return "spotlight" if any(f in light.fields() for f in a.light_directions) else "point"


def _animation_lines(s) -> list[str]:
    """An animated scene (docs/assignments.md, "Animations"): its frames, its pass rule, where its lights go."""
    if not s.frames:
        return []
    n = len(s.frames)
    need = Rule.of(s).frames_needed(n)
    rule = "every frame must pass" if need >= n else f"at least {need} of them must pass"
    out = [f"- animation: {n} frames drawn by the same shader, each graded against its own reference; {rule}"]
    for k in range(len(s.lights)):
        path = [f.lights[k].position for f in s.frames if k < len(f.lights)]
        if len(set(path)) > 1:
            label = f"light[{k}]" if len(s.lights) > 1 else "light"
            out.append(f"- {label} position, frame by frame: " + ", ".join(_fmt(tuple(round(x, 2) + 0.0 for x in p)) for p in path))
    return out


def _texture_words(t) -> str:
    """A bound texture for the student: what it is, whether GL decodes it from sRGB, its sampler state."""
    shape = t.pixels.shape
    size = f"{shape[2]}×{shape[1]}, six faces" if t.kind == "cube" else f"{shape[1]}×{shape[0]}"
    space = "**sRGB**: GL decodes it to linear when you sample it" if t.srgb else "linear data, no decode"
    state = ["bilinear filtering" if t.filter == "linear" else "nearest filtering",
             "seamless across faces" if t.kind == "cube" else "repeat" if t.wrap == "repeat" else "clamp to edge"]
    state += ["mipmaps"] if t.mipmaps else []
    return f"{t.source} ({size}; {space}; {', '.join(state)})"


def _variant_lines(a: Assignment) -> list[str]:
    if not a.variants:
        return []
    out = ["## Accepted variants", "",
           "Besides the model above, these ways of writing it are accepted: each has reference images of its "
           "own, and a scene passes when your render matches the model's or any variant's (the report says "
           "which one it matched).", ""]
    out += [f"- **{v.name}**: {v.description}" for v in a.variants]
    return out + [""]


def render_handout(a: Assignment) -> str:
    out = [f"# {a.title}", "",
           "<!-- Generated by `grader reference build` from "
           f"assignments/{a.path.name}; edit the YAML, not this file. -->", ""]
    if a.summary:
        out += [a.summary, ""]
    known = model(a.lighting_model)
    if known is not None:
        out += ["## The model", "", "```", *known.describe(a.lighting_options), "```", "",
                "l points from the fragment **to** the light, v from the fragment to the eye, n is the unit surface "
                "normal; all three in the same space. The output colour's RGB is clamped to [0, 1] (what a screen "
                "shows); alpha is ignored.", ""]
    out += _variant_lines(a)
    out += _interface_lines(a)
    out += _scene_lines(a)
    out += ["## Checking your work", "", "```", f"grader check . --assignment {a.name}", "```", "",
            "The table shows per scene the SSIM (1 = identical), the fraction of pixels outside tolerance "
            "(the gate) and the points. Add `--report report/` for images of your render, the reference and "
            "their difference.", ""]
    return "\n".join(out)


def write_handout(a: Assignment) -> Path:
    path = a.path.with_suffix(".md")
    write_text(path, render_handout(a))
    return path
