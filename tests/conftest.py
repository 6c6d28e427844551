"""Shared fixtures: one recorded demonstration and fitted skills per kinesthetic task.

Recording a demonstration runs the physics for tens of simulated seconds, so each is made once
per test session and shared.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402

from lfd_bench.harness.pipeline import Prepared, prepare_task  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"
POUR = "kinesthetic/pour-water-v1"


@pytest.fixture(scope="session")
def pick_prepared(tmp_path_factory) -> Prepared:
    return prepare_task(
        get_task(PICK), ["dmp", "waypoint-replay"], 0, tmp_path_factory.mktemp("pick")
    )


@pytest.fixture(scope="session")
def pour_prepared(tmp_path_factory) -> Prepared:
    return prepare_task(get_task(POUR), ["dmp"], 0, tmp_path_factory.mktemp("pour"))
