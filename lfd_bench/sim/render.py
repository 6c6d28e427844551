"""Offscreen rendering shared by every sensor that needs images (RGB markers, depth clouds)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import mujoco

T = TypeVar("T")


def scene_option() -> mujoco.MjvOption:
    """What every image of the benchmark draws: MuJoCo's defaults without the rangefinder beams
    (a laser scanner's beams are invisible to a camera; MuJoCo draws them as lines)."""
    option = mujoco.MjvOption()
    option.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False
    return option


def with_renderer(
    model: mujoco.MjModel,
    width: int,
    height: int,
    renderer: mujoco.Renderer | None,
    draw: Callable[[mujoco.Renderer], T],
) -> T:
    """Run ``draw`` with ``renderer``, or with a temporary one made (and closed) for this call.

    Sensors that render every trial pass their own renderer: creating one allocates a GL context
    and buffers, which costs more than a frame. A passed renderer must match ``width`` x ``height``.
    """
    if renderer is None:
        renderer = mujoco.Renderer(model, height=height, width=width)
        try:
            return draw(renderer)
        finally:
            renderer.close()
    if (renderer.width, renderer.height) != (width, height):
        raise ValueError(
            f"renderer is {renderer.width}x{renderer.height}, asked for {width}x{height}"
        )
    return draw(renderer)
