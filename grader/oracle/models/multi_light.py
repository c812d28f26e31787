"""``multi_light``: the Blinn-Phong sum over the lights i < num_lights, each with its own ambient term
``Ka·Ia[i]``: :mod:`.blinn_phong` already sums every term over the scene's lights."""

from __future__ import annotations

from .blinn_phong import shade

__all__ = ["shade"]
