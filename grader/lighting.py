"""The lighting models the grader knows by name: what an assignment's ``lighting_model`` buys.

An assignment is graded against its reference solution's images whatever it declares;
naming a model here adds what can only be said of a known formula: the handout prints
its formula, the float64 oracle (:mod:`grader.oracle`, instructor-only) can render the
scenes independently of GL, and ``grader stress`` knows the brightest value the model
can give and whether scaling a whole scene must leave the picture unchanged.

This is data about formulas; nothing in the grading core branches on a model's name.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LightingModel:
    name: str
    formula: tuple  # the handout's lines (with several lights the oracle sums the model over them)
    light_fields: tuple  # what every scene light must give (besides position)
    material_fields: tuple
    scene_uniforms: tuple = ()  # values each scene sets under ``uniforms:``
    scale_invariant: bool = True  # no attenuation: the scene scaled as a whole renders the same picture
    # per channel, every term is at most its colour product (n·l, n·h, r·v ≤ 1 and pow(x ≤ 1, s ≥ 0) ≤ 1,
    # a cel band or a step highlight ≤ 1): the sum over lights of Ka·Ia + Kd·Id + Ks·Is bounds a correct render
    bounded_by_terms: bool = True
    # the scene textures (by their name under ``textures:``) the oracle reads, e.g. ("diffuse",)
    scene_textures: tuple = ()
    # the light kinds the model's formula covers (grader/coverage.py: another kind is never a coverage hole)
    light_kinds: tuple = ("directional", "point")
    # world-space direction fields of a light that turn with it when grader design moves the light
    light_directions: tuple = ()
    # the model-specific coverage configurations the model defines (grader/coverage.py; the geometric ones
    # are measured for every assignment): Blinn-Phong's rim highlight from behind and its clipped sum of terms
    coverage: tuple = ("light_behind", "clipped_sum")
    # grader stress's sweeps of the model's own material fields beyond shininess: ((field, (values...)), ...)
    material_sweeps: tuple = ()

    def brightest(self, scene) -> np.ndarray | None:
        """Per channel, the most a correct shader can output in ``scene``; None where unknown."""
        if not self.bounded_by_terms:
            return None
        m = scene.material
        total = np.zeros(3)
        for li in scene.lights:
            total += (np.multiply(m.Ka, li.Ia) + np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is))[:3]
        return total

    def light_kind(self, light) -> str | None:
        """What the handout calls one scene light; None: by its w (directional or point)."""
        return None

    def read_options(self, raw: dict) -> tuple:
        """The options of ``lighting_model: {name: MODEL, OPTION: value}``, checked: ((option, value), ...)
        sorted, or ValueError saying what is wrong. A model without options takes none."""
        if raw:
            raise ValueError(f"the {self.name} model takes no options (got {', '.join(map(str, raw))}): "
                             f"write lighting_model: {self.name}")
        return ()

    def describe(self, options: tuple = ()) -> tuple:
        """The handout's lines for the model with ``options`` (Scene.lighting_options)."""
        return self.formula


_PHONG_TERMS = ("Ia", "Id", "Is")
_MATERIAL = ("Ka", "Kd", "Ks", "shininess")

MODELS = {m.name: m for m in (
    LightingModel("blinn_phong", (
        "I = Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^shininess",
        "h = normalize(l + v)",
    ), _PHONG_TERMS, _MATERIAL),
    LightingModel("phong", (
        "I = Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(r·v, 0)^shininess",
        "r = reflect(-l, n)   (the mirror direction of l about n)",
    ), _PHONG_TERMS, _MATERIAL),
    LightingModel("cel", (
        "I = Ka·Ia + Kd·Id·floor(max(l·n, 0)·cel_levels) / cel_levels + Ks·Is·step(0.5, max(n·h, 0)^shininess)",
        "h = normalize(l + v)",
    ), _PHONG_TERMS, _MATERIAL, scene_uniforms=("cel_levels",)),
    LightingModel("multi_light", (
        "I = Σ_{i < num_lights} ( Ka·Ia[i] + max(Kd·(l_i·n)·Id[i], 0) + Ks·Is[i]·max(n·h_i, 0)^shininess )",
        "h_i = normalize(l_i + v); each light contributes its own ambient term",
    ), _PHONG_TERMS, _MATERIAL),
)}


def model(name: str | None) -> LightingModel | None:
    return MODELS.get(name) if name else None


# --------------------------------------------------------------------------- textured models (issue 12)
# Texture values lie in [0, 1], so the colour-product bound above still holds for both models.
MODELS.update({m.name: m for m in (
    LightingModel("texture_mapping", (
        "I = Ka·Ia·D + max(Kd·D·(l·n)·Id, 0) + Ks·S·Is·max(n·h, 0)^shininess",
        "D = texture(diffuse_map, uv).rgb: the diffuse map colours the ambient and the diffuse term",
        "S = texture(specular_map, uv).rgb: the specular map scales the highlight",
        "h = normalize(l + v); uv = the vertex's texture coordinates, interpolated",
    ), _PHONG_TERMS, _MATERIAL, scene_textures=("diffuse", "specular")),
    LightingModel("toon_ramp", (
        "I = Ka·Ia + Kd·Id·R + Ks·Is·step(0.5, max(n·h, 0)^shininess)",
        "R = texture(diffuse_ramp, vec2(max(l·n, 0), 0.5)).rgb: the ramp's middle row, read at u = max(l·n, 0)",
        "h = normalize(l + v)",
    ), _PHONG_TERMS, _MATERIAL, scene_textures=("ramp",)),
)})


# --------------------------------------------------------------------------- attenuation and spotlights (issue 12)
# Point lights and spotlights, each light divided by kc + kl·d + kq·d² (the lecture's distance attenuation)
# and limited to a cone with an exponent fall-off (OpenGL's spot cutoff / spot exponent). The ambient term
# is left alone: the lecture's ambient light is "the same amount of light everywhere".

@dataclass(frozen=True)
class AttenuatedModel(LightingModel):
    """Blinn-Phong with attenuation and spotlights: ``brightest`` bounds each light's direct terms by the
    largest attenuation it can reach, 1/kc at d = 0 (for kl, kq ≥ 0), times the spot factor's largest value, 1.

    With kc ≥ 1 that is the plain sum of the terms (``bounded_by_terms`` holds); a light with kc < 1 may
    brighten up to 1/kc times its terms close to the light, and kc ≤ 0 (or a negative kl, kq) has no bound.
    """

    def brightest(self, scene) -> np.ndarray | None:
        m = scene.material
        total = np.zeros(3)
        for li in scene.lights:
            fields = li.fields()
            kc, kl, kq = (float(x) for x in np.asarray(fields["attenuation"], np.float64).reshape(-1)[:3])
            if kc <= 0.0 or kl < 0.0 or kq < 0.0:
                return None
            direct = np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is)
            total += (np.multiply(m.Ka, li.Ia) + direct / kc)[:3]
        return total

    def light_kind(self, light) -> str | None:
        return "point" if float(np.asarray(light.fields()["spot_cutoff"]).reshape(-1)[0]) == 180.0 else "spotlight"


ATTENUATION_LIGHT_FIELDS = _PHONG_TERMS + ("attenuation", "spot_direction", "spot_cutoff", "spot_exponent")

MODELS["attenuation"] = AttenuatedModel(
    "attenuation", (
        "I = Σ_{i < num_lights} ( Ka·Ia[i] + att_i·spot_i·( max(Kd·(l_i·n)·Id[i], 0) + Ks·Is[i]·max(n·h_i, 0)^shininess ) )",
        "att_i  = 1 / (kc + kl·d_i + kq·d_i²),  (kc, kl, kq) = attenuation[i],  d_i = the distance from the fragment "
        "to light i",
        "spot_i = 1                              if spot_cutoff[i] = 180 (a point light)",
        "spot_i = (−l_i·s_i)^spot_exponent[i]    if −l_i·s_i ≥ cos(radians(spot_cutoff[i]))  (inside the cone)",
        "spot_i = 0                              otherwise (outside the cone: a hard edge)",
        "s_i = normalize(spot_direction[i]) in the same space as l_i;  h_i = normalize(l_i + v)",
        "Ka·Ia[i] is neither attenuated nor cut off by the cone",
    ), ATTENUATION_LIGHT_FIELDS, _MATERIAL, scale_invariant=False, light_kinds=("point",),
    light_directions=("spot_direction",))


# --------------------------------------------------------------------------- issue 12: normal and environment maps

MODELS["bump_mapping"] = LightingModel("bump_mapping", (
    "I = Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^shininess,   h = normalize(l + v)",
    "n = normalize(mat3(T, B, N) · (2·texture(normal_map, uv).rgb - 1))   (the tangent-space normal, remapped)",
    "N = normalize(normal),  T = normalize(t - N·(N·t)),  B = w·cross(N, T)   (t, w: the tangent and its sign)",
), _PHONG_TERMS, _MATERIAL)


@dataclass(frozen=True)
class EnvironmentModel(LightingModel):
    """Blinn-Phong mixed with a cube-map reflection: the brightest value is the mix of the Blinn-Phong
    bound and the brightest texel of the scene's cube map."""

    def brightest(self, scene) -> np.ndarray | None:
        phong = LightingModel.brightest(self, scene)
        cubes = [t for _, _, t in scene.texture_bindings() if t.kind == "cube"]
        rho = dict(scene.material.extra).get("reflectivity")
        if phong is None or len(cubes) != 1 or rho is None:
            return None
        sky = cubes[0].pixels[..., :3].reshape(-1, 3).max(axis=0) / 255.0
        rho = float(np.ravel(rho)[0])
        return (1.0 - rho) * phong + rho * sky


MODELS["environment_map"] = EnvironmentModel("environment_map", (
    "I = mix(Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^shininess,  texture(env_map, r).rgb,  reflectivity)",
    "  = (1 - reflectivity)·blinn_phong + reflectivity·reflection,   h = normalize(l + v)",
    "r = reflect(-v, n) = 2·(n·v)·n - v in WORLD space (the cube map's frame): the eye's ray mirrored about n",
), _PHONG_TERMS, _MATERIAL + ("reflectivity",))


# --------------------------------------------------------------------------- issue 12: the moving light
# The lecture's "move light sources" exercise: Blinn-Phong with a point light that the host moves
# between the frames of an animated scene (docs/assignments.md, "Animations"). The formula is
# blinn_phong's; the model has a name of its own so the handout says where the light comes from.
MODELS["moving_light"] = LightingModel("moving_light", (
    "I = Ka·Ia + max(Kd·(l·n)·Id, 0) + Ks·Is·max(n·h, 0)^shininess,   h = normalize(l + v)",
    "l = normalize(light_eye − p): from the fragment to this frame's light, which the host moves between frames",
    "the same shader draws every frame: nothing in it depends on time",
), _PHONG_TERMS, _MATERIAL, light_kinds=("point",))  # the host moves a point light (w = 1): no directional kind


# --------------------------------------------------------------------------- physically based shading (pbr)
# Cook-Torrance with the terms of Karis, "Real Shading in Unreal Engine 4" (SIGGRAPH 2013 course notes):
# GGX (Trowbridge-Reitz) D with α = roughness², Smith-Schlick G with k = (roughness + 1)²/8 for direct lights,
# Schlick's F with F0 = mix(0.04, base_color, metallic), a Lambert diffuse kd·base_color/π with
# kd = (1 − F)(1 − metallic); point lights fall off as 1/d². The output may be tone-mapped and gamma-encoded:
# the YAML says how (``lighting_model: {name: cook_torrance, tone_map: reinhard, exposure: 1, gamma: 2.2}``), and
# the oracle reads those options from the scene (Scene.lighting_options), so no tone map lives in Python alone.

TONE_MAPS = {
    "none": "out = c   (no tone map: the screen clamps c to [0, 1])",
    "reinhard": "out = c / (1 + c)   (Reinhard, per channel)",
    "aces": "out = clamp(c·(2.51·c + 0.03) / (c·(2.43·c + 0.59) + 0.14), 0, 1)   (Narkowicz's ACES fit, per channel)",
}
COOK_TORRANCE_OPTIONS = {"tone_map": "none", "exposure": 1.0, "gamma": 1.0}


@dataclass(frozen=True)
class CookTorranceModel(LightingModel):
    """Cook-Torrance microfacet shading (grader/oracle/models/cook_torrance.py evaluates it).

    Options (``lighting_model: {name: cook_torrance, ...}``): ``tone_map`` none | reinhard | aces, applied to
    c = exposure · I; ``exposure`` > 0 (default 1); ``gamma`` ≥ 1, the encoding out^(1/gamma) after the tone
    map (default 1: none). ``brightest``: a tone map that maps into [0, 1] bounds the output by 1; without one
    a directional light's terms are bounded (D ≤ 1/(π·α²), G1(v)/(n·v) ≤ 1/k, F, G1(l), kd ≤ 1), a point light's
    1/d² is not.
    """

    def read_options(self, raw: dict) -> tuple:
        unknown = set(raw) - set(COOK_TORRANCE_OPTIONS)
        if unknown:
            raise ValueError(f"unknown option {', '.join(sorted(map(str, unknown)))} of the {self.name} model "
                             f"(allowed: name, {', '.join(COOK_TORRANCE_OPTIONS)})")
        out = dict(COOK_TORRANCE_OPTIONS)
        if "tone_map" in raw:
            if not isinstance(raw["tone_map"], str) or raw["tone_map"] not in TONE_MAPS:
                raise ValueError(f"tone_map is one of {', '.join(TONE_MAPS)}, not {raw['tone_map']!r}")
            out["tone_map"] = raw["tone_map"]
        for key, low in (("exposure", 0.0), ("gamma", 1.0)):
            if key in raw:
                v = raw[key]
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not (v > low if key == "exposure"
                                                                                 else v >= low) or v > 100:
                    raise ValueError(f"{key} is a number {'above 0' if key == 'exposure' else 'from 1'} to 100, "
                                     f"not {v!r}")
                out[key] = float(v)
        return tuple(sorted(out.items()))

    @staticmethod
    def options_of(options: tuple) -> dict:
        return {**COOK_TORRANCE_OPTIONS, **dict(options)}

    def describe(self, options: tuple = ()) -> tuple:
        o = self.options_of(options)
        lines = list(self.formula)
        c = "c = I" if o["exposure"] == 1.0 else f"c = {o['exposure']:g}·I   (the exposure)"
        if o["tone_map"] != "none" or o["exposure"] != 1.0:
            lines += ["", "Tone map:", c, TONE_MAPS[o["tone_map"]]]
        if o["gamma"] != 1.0:
            lines += ["", f"Gamma: the tone-mapped value is encoded as out^(1/{o['gamma']:g}) per channel "
                          f"(the framebuffer is not sRGB: the shader encodes it)"]
        return tuple(lines)

    def brightest(self, scene) -> np.ndarray | None:
        o = self.options_of(getattr(scene, "lighting_options", ()))
        if o["tone_map"] in ("reinhard", "aces"):
            return np.ones(3)
        fields = scene.material.fields()
        base = np.asarray(fields["base_color"], np.float64).reshape(-1)[:3]
        rough = float(np.asarray(fields["roughness"], np.float64).reshape(-1)[0])
        alpha, k = rough * rough, (rough + 1.0) ** 2 / 8.0
        if alpha <= 0.0:
            return None
        ambient = np.asarray(dict(scene.values).get("ambient", (0.0, 0.0, 0.0)), np.float64).reshape(-1)[:3]
        total = ambient * base
        for li in scene.lights:
            if not li.is_directional:
                return None  # 1/d² has no bound near the light
            color = np.asarray(li.fields()["color"], np.float64).reshape(-1)[:3]
            # kd·base/π ≤ 1/π; D·F·G1(l)·G1(v)/(4·n·v) ≤ (1/(π·α²))·1·1·(1/k)/4, since G1(v)/(n·v) ≤ 1/k
            total = total + color * (1.0 / np.pi + 1.0 / (4.0 * k * np.pi * alpha * alpha))
        return (o["exposure"] * total) ** (1.0 / o["gamma"])


MODELS["cook_torrance"] = CookTorranceModel("cook_torrance", (
    "I = ambient·base_color + Σ_i ( kd·base_color/π + D·G·F / (4·(n·l_i)·(n·v)) ) · radiance_i · (n·l_i)",
    "    over the lights with n·l_i > 0; the specular term is 0 where n·v ≤ 0",
    "radiance_i = color_i for a directional light (w = 0), color_i / d_i² for a point light (d_i: its distance)",
    "D  = α² / (π·((n·h)²·(α² − 1) + 1)²),  α = roughness²            (GGX / Trowbridge-Reitz)",
    "G  = G1(n·l)·G1(n·v),  G1(x) = x / (x·(1 − k) + k),  k = (roughness + 1)² / 8   (Smith-Schlick, direct light)",
    "F  = F0 + (1 − F0)·(1 − h·v)^5,  F0 = mix(vec3(0.04), base_color, metallic)       (Schlick)",
    "kd = (1 − F)·(1 − metallic),  h = normalize(l + v)",
), ("color",), ("base_color", "metallic", "roughness"), scene_uniforms=("ambient",), scale_invariant=False,
    bounded_by_terms=False, coverage=("fresnel_rise",),
    # a needle-thin GGX lobe (α² = 1.6e-7: float32's cancellation in (n·h)²(α² − 1) + 1), the roughest surface
    # (D = 1/π), a pure dielectric and a pure metal
    material_sweeps=(("roughness", (0.02, 1.0)), ("metallic", (0.0, 1.0))))
