"""lfd-bench: published Learning-from-Demonstration systems rebuilt in MuJoCo, made comparable.

The public surface is small; everything else lives in one sub-package per stage of the flow
(tasks -> sim -> demo -> perception -> learners -> planning -> evaluation -> harness).
"""

import os as _os

# Headless rendering by default (no display on CI machines); a user's own choice wins.
_os.environ.setdefault("MUJOCO_GL", "egl")
_os.environ.setdefault("PYOPENGL_PLATFORM", _os.environ["MUJOCO_GL"])

from lfd_bench.exceptions import (  # noqa: E402
    InvalidArgumentError,
    InvalidDemoFileError,
    InvalidSkillFileError,
    InvalidTaskFileError,
    LfdBenchError,
    PhysicsUnstableError,
    PlanningError,
    UnknownNameError,
)

__version__ = "0.1.0"

__all__ = [
    "InvalidArgumentError",
    "InvalidDemoFileError",
    "InvalidSkillFileError",
    "InvalidTaskFileError",
    "LfdBenchError",
    "PhysicsUnstableError",
    "PlanningError",
    "UnknownNameError",
    "__version__",
]
