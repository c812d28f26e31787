"""``moving_light``: Blinn-Phong per frame. Each frame of an animated scene is a Scene of its own with
that frame's light position, so the lecture's shading (:mod:`.blinn_phong`) applies unchanged."""

from __future__ import annotations

from .blinn_phong import shade

__all__ = ["shade"]
