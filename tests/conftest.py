"""Shared fixtures: one recorded demonstration and fitted skills per kinesthetic task.

Recording a demonstration runs the physics for tens of simulated seconds, so each is made once
per test session and shared.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402

from lfd_bench.harness.pipeline import DEMO_CACHE_ENV, Prepared, prepare_task  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"


@pytest.fixture(scope="session", autouse=True)
def _session_demo_cache(tmp_path_factory) -> None:
    """One folder of recorded demonstrations for the whole session, shared by the xdist workers
    (their base temp folders' common parent) and the processes they start: the regression gate
    and the suite tests record each paper-split demonstration once, not once per process. A
    folder of this session only, so it never outlives the code that recorded it."""
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    os.environ[DEMO_CACHE_ENV] = str(shared / "demo-cache")


POUR = "kinesthetic/pour-water-v1"


@pytest.fixture(scope="session")
def pick_prepared(tmp_path_factory) -> Prepared:
    return prepare_task(
        get_task(PICK), ["dmp", "waypoint-replay"], 0, tmp_path_factory.mktemp("pick")
    )


@pytest.fixture(scope="session")
def pour_prepared(tmp_path_factory) -> Prepared:
    return prepare_task(get_task(POUR), ["dmp"], 0, tmp_path_factory.mktemp("pour"))
