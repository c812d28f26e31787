"""The lighting models the oracle evaluates per fragment, one module each, registered here once.

A module's name is the model's name in :mod:`grader.lighting` (what an assignment's YAML names under
``lighting_model:``); its ``shade(scene, fragments, pow_error)`` returns (colour (n, 3) float64,
unclamped; label (n,) int). The label numbers the pieces of a piecewise-constant factor (cel bands, a
highlight step, a ramp texel, a spotlight's cone; 0 for a smooth model) or marks fragments the
comparison must not judge strictly (a normal map's undecided texels), so the oracle's edge map finds
the jumps between them. Every model reads the scene's own lights and material, never the names the
interface gives them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ...course.model import Scene
from ..raster import Fragments
from . import (attenuation, blinn_phong, bump_mapping, cel, cook_torrance, environment_map, moving_light,
               multi_light, phong, texture_mapping, toon_ramp)

Shader = Callable[[Scene, Fragments, int], tuple[np.ndarray, np.ndarray]]

# lighting model name -> its shade(): the module's own name, each module once
SHADERS: dict[str, Shader] = {module.__name__.rsplit(".", 1)[-1]: module.shade for module in (
    blinn_phong, phong, cel, multi_light, texture_mapping, toon_ramp, attenuation, bump_mapping, environment_map,
    moving_light, cook_torrance)}
SHADED = tuple(SHADERS)  # the models the oracle can render (robustness's oracle references need one)
