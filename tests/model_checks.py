"""Checks every model test runs (Menagerie's model_test idea), shared by all robots' tests."""

from __future__ import annotations

import mujoco
import numpy as np

RANDOM_CONTROL_S = 1.0


def warnings_raised(data: mujoco.MjData) -> dict[str, int]:
    """MuJoCo warnings counted so far, by name (empty when the simulation is clean)."""
    return {
        mujoco.mjtWarning(i).name: data.warning[i].number
        for i in range(len(data.warning))
        if data.warning[i].number
    }


def assert_random_control_is_clean(m: mujoco.MjModel, d: mujoco.MjData, seed: int = 1234) -> None:
    """1 s of uniform random set-points inside every ctrlrange, redrawn each step: no warnings,
    nothing non-finite."""
    assert m.actuator_ctrllimited.all(), "every actuator should have a ctrlrange"
    low, high = m.actuator_ctrlrange.T
    rng = np.random.default_rng(seed)
    for _ in range(int(round(RANDOM_CONTROL_S / m.opt.timestep))):
        d.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(m, d)
    assert warnings_raised(d) == {}
    for field in ("qpos", "qvel", "qacc", "act", "ctrl"):
        assert np.isfinite(getattr(d, field)).all(), f"{field} is not finite"
