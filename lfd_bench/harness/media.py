"""Things to look at: a video of a trial, and figures of what a trial did.

A suite may bring its own figures (its ``figures`` hook: the kinesthetic paper's Figs. 6-7);
:func:`write_trial_plots` draws, for any learner on any task, what the robot and the objects did
in trial 0 (joint trajectories, hand and object paths), so ``--plots`` works everywhere.

Rendering happens only here and in perception; success never depends on it.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import mujoco
import numpy as np

from lfd_bench.harness.results import TrialResult
from lfd_bench.harness.trial import TrialSpec, run_trial
from lfd_bench.sim.executor import TRACE_HZ
from lfd_bench.sim.render import scene_option
from lfd_bench.sim.scene import scene_for

VIDEO_SIZE = (640, 480)
VIDEO_CAMERA = "front"
CAPTION_S = 2.0
"""How long the verdict is shown at the end (over the last frame, or over the start scene of a
trial whose plan failed, so that such a video still shows what the robot faced and why)."""


def _caption(image: np.ndarray, result: TrialResult) -> np.ndarray:
    """The verdict written over a frame: success, or the failure reason wrapped to fit."""
    out = image.copy()
    text = "success" if result.success else f"failed: {result.failure}"
    words, lines, line = text.split(), [], ""
    for word in words:
        if len(line) + len(word) + 1 > 56:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    lines.append(line)
    colour = (40, 200, 40) if result.success else (230, 40, 40)
    for k, content in enumerate(lines[:6]):
        y = 30 + 26 * k
        cv2.putText(out, content, (12, y), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 4)
        cv2.putText(out, content, (12, y), cv2.FONT_HERSHEY_SIMPLEX, 0.6, colour, 1)
    return out


def write_video(spec: TrialSpec, path: Path) -> tuple[Path, TrialResult]:
    """Rerun a trial in this process and record it from the front camera at the trace rate,
    ending with the verdict; returns the file and the trial's result."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), TRACE_HZ, VIDEO_SIZE)
    renderer: mujoco.Renderer | None = None
    last: list[np.ndarray] = []

    def render(scene) -> np.ndarray:
        nonlocal renderer
        if renderer is None:
            renderer = mujoco.Renderer(scene.model, VIDEO_SIZE[1], VIDEO_SIZE[0])
        renderer.update_scene(scene.data, camera=VIDEO_CAMERA, scene_option=scene_option())
        return renderer.render()

    def frame(scene) -> None:
        image = render(scene)
        writer.write(cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
        last[:] = [image]

    try:
        result, _ = run_trial(spec, on_sample=frame)
        # No frame means nothing moved (no plan, or a plan refused): show the scene as placed.
        still = last[0] if last else render(scene_for(spec.task))
        captioned = cv2.cvtColor(_caption(still, result), cv2.COLOR_RGB2BGR)
        for _ in range(int(CAPTION_S * TRACE_HZ)):
            writer.write(captioned)
    finally:
        writer.release()
        if renderer is not None:
            renderer.close()
    return path, result


def write_trial_plots(spec: TrialSpec, out_dir: Path) -> list[Path]:
    """Rerun a trial and plot its joints over time and its hand and object paths (top and side
    views), titled with the verdict; a trial whose plan failed shows where things stood."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t: list[float] = []
    q: list[np.ndarray] = []
    hands: list[list[np.ndarray]] = []
    objects: dict[str, list[np.ndarray]] = {}

    def sample(scene) -> None:
        t.append(float(scene.data.time))
        q.append(scene.arm_q())
        hands.append([scene.tcp_pose(k).pos.copy() for k in range(len(scene.robot.arms))])
        for o in scene.task.rigid_objects:
            objects.setdefault(o.name, []).append(scene.object_pose(o.name).pos.copy())

    result, _ = run_trial(spec, on_sample=sample)
    if not t:  # nothing moved: the start, once
        sample(scene_for(spec.task))
    verdict = "success" if result.success else f"failed: {result.failure}"
    title = f"{spec.task} / {spec.learner}, trial {spec.trial}: {verdict}"
    paths = []

    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(t, np.array(q))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("joint position (rad; base m)")
    ax.set_title(title[:110], fontsize=9)
    fig.tight_layout()
    paths.append(out_dir / "joints.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, (top, side) = plt.subplots(1, 2, figsize=(11, 5))
    tracks = {f"hand {arm.name}": np.array([h[k] for h in hands])
              for k, arm in enumerate(scene_for(spec.task).robot.arms)}  # fmt: skip
    tracks.update({name: np.array(p) for name, p in objects.items()})
    for name, xyz in tracks.items():
        style = "-" if name.startswith("hand") else "--"
        for view, (i, j) in ((top, (0, 1)), (side, (0, 2))):
            (line,) = view.plot(xyz[:, i], xyz[:, j], style, label=name)
            view.plot(xyz[0, i], xyz[0, j], "o", color=line.get_color())
    top.set(xlabel="x (m)", ylabel="y (m)", title="from above (o: start)", aspect="equal")
    side.set(xlabel="x (m)", ylabel="z (m)", title="from the side", aspect="equal")
    top.legend(fontsize=7)
    fig.suptitle(title[:110], fontsize=9)
    fig.tight_layout()
    paths.append(out_dir / "paths.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths
