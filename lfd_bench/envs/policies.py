"""Reference policies for ``lfd-bench run --policy``: what a policy looks like, and a floor.

``hold_still`` keeps every joint where it is and every hand open. It is the "robot that does
nothing" of the success checks: no task may count it as a success, and running it over a suite
(``lfd-bench run TASK --policy lfd_bench.envs.policies:hold_still``) shows that none does.
"""

from __future__ import annotations

import numpy as np


def hold_still(observation: dict[str, np.ndarray]) -> np.ndarray:
    """Joint targets at the current joint angles, every hand commanded open (0)."""
    return np.concatenate([observation["qpos"], np.zeros(len(observation["gripper"]))])
