"""Colours: one distinct colour per agent, one colour per other role."""

from __future__ import annotations

import colorsys

RGB = tuple[int, int, int]

BACKGROUND: RGB = (255, 255, 255)

# Dark or neutral colours, so that none is close to a bright, saturated agent colour.
ROLE_COLOURS: dict[str, RGB] = {
    "landmark": (64, 64, 64),
    "prey": (128, 0, 0),
    "obstacle": (0, 0, 0),
    "ball": (0, 110, 0),
    "target": (150, 150, 150),
}


def agent_colours(n: int) -> list[RGB]:
    """Return ``n`` distinct bright colours with evenly spaced hues (blue first)."""
    colours = []
    for i in range(n):
        hue = (0.6 + i / n) % 1.0
        r, g, b = colorsys.hsv_to_rgb(hue, 0.75, 0.95)
        colours.append((round(r * 255), round(g * 255), round(b * 255)))
    return colours


def make_palette(agent_names: list[str], roles: tuple[str, ...]) -> dict[str, RGB]:
    """Palette of one task: each agent's name, then each other role, mapped to its RGB."""
    palette = dict(zip(agent_names, agent_colours(len(agent_names)), strict=True))
    palette.update({role: ROLE_COLOURS[role] for role in roles})
    return palette
