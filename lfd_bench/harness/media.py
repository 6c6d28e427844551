"""Things to look at: a video of a trial; a suite's own figures come from its ``figures`` hook.

Rendering happens only here and in perception; success never depends on it.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import mujoco

from lfd_bench.harness.trial import TrialSpec, run_trial
from lfd_bench.sim.executor import TRACE_HZ
from lfd_bench.sim.render import scene_option

VIDEO_SIZE = (640, 480)
VIDEO_CAMERA = "front"


def write_video(spec: TrialSpec, path: Path) -> Path:
    """Rerun a trial in this process and record it from the front camera at 25 frames/s."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), TRACE_HZ, VIDEO_SIZE)
    renderer = None

    def frame(scene) -> None:
        nonlocal renderer
        if renderer is None:
            renderer = mujoco.Renderer(scene.model, VIDEO_SIZE[1], VIDEO_SIZE[0])
        renderer.update_scene(scene.data, camera=VIDEO_CAMERA, scene_option=scene_option())
        writer.write(cv2.cvtColor(renderer.render(), cv2.COLOR_RGB2BGR))

    try:
        run_trial(spec, on_sample=frame)
    finally:
        writer.release()
        if renderer is not None:
            renderer.close()
    return path
