"""Behaviour of the discrete DMP: reproduction, goal and time generalisation, the g ≈ x0 rule,
serialisation, and agreement with a direct integration of the paper's equations."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lfd_bench.learners.movement_primitive import DiscreteDMP, DMPConfig

DURATION = 4.0
N_SAMPLES = 500
# (start, via, time of via, goal) per joint; joints 2, 3 and 5 go out and come (nearly) back.
JOINTS = (
    (0.2, 1.0, 2.0, 0.8),
    (-0.5, -0.9, 1.5, 0.7),
    (1.0, 0.4, 2.5, 1.0),
    (0.0, 0.6, 2.0, 0.01),
    (0.3, -0.5, 2.2, -0.8),
    (-1.2, -0.2, 1.8, -1.17),
)
SCALING = np.array([True, True, False, False, True, False])


def _min_jerk(t: np.ndarray, t0: float, t1: float, a: float, b: float) -> np.ndarray:
    u = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    return a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5)


def _demo(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A 6-DoF, 500-sample, 4 s demonstration: two rest-to-rest minimum-jerk segments per joint
    (C2 through the via point), with recorder-like jittered timestamps that start at 12.3 s."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, DURATION, N_SAMPLES)
    t[1:-1] += rng.uniform(-0.1, 0.1, N_SAMPLES - 2) * (DURATION / (N_SAMPLES - 1))
    x = np.stack(
        [
            np.where(t < tv, _min_jerk(t, 0.0, tv, a, v), _min_jerk(t, tv, DURATION, v, b))
            for a, v, tv, b in JOINTS
        ],
        axis=1,
    )
    return t + 12.3, x


@pytest.fixture(scope="module")
def demo() -> tuple[np.ndarray, np.ndarray]:
    return _demo()


@pytest.fixture(scope="module")
def dmp(demo: tuple[np.ndarray, np.ndarray]) -> DiscreteDMP:
    return DiscreteDMP.fit(*demo, DMPConfig(n_kernels=100))


def _resample(t_roll: np.ndarray, x_roll: np.ndarray, t_query: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(t_query, t_roll, x_roll[:, j]) for j in range(x_roll.shape[1])], 1)


def _rmse(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean((a - b) ** 2, axis=0))


def test_reproduces_demonstration_below_a_milliradian(demo, dmp) -> None:
    t, x = demo
    t_roll, x_roll, _ = dmp.rollout()
    rmse = _rmse(_resample(t_roll, x_roll, t - t[0]), x)
    assert np.all(rmse < 1e-3), rmse
    assert np.abs(x_roll[-1] - x[-1]).max() < 1e-3
    np.testing.assert_array_equal(dmp.scales_with_goal, SCALING)
    assert dmp.duration == pytest.approx(DURATION)
    np.testing.assert_array_equal(dmp.x0, x[0])
    np.testing.assert_array_equal(dmp.goal, x[-1])


def test_fewer_kernels_reproduce_worse(demo) -> None:
    # Per-kernel LWR error falls with the kernel count: 25 kernels must not pass the 1e-3 bar, or
    # the reproduction test above would not be measuring the fit.
    t, x = demo
    t_roll, x_roll, _ = DiscreteDMP.fit(t, x, DMPConfig(n_kernels=25)).rollout()
    assert _rmse(_resample(t_roll, x_roll, t - t[0]), x).max() > 3e-3


def test_rollout_time_grid_ends_exactly_at_duration(dmp) -> None:
    t, x, xd = dmp.rollout(duration=1.2345, dt=0.01)
    assert t[0] == 0.0 and t[-1] == 1.2345
    steps = np.diff(t)
    assert steps.max() <= 0.01 + 1e-12 and np.ptp(steps) < 1e-12
    assert x.shape == xd.shape == (t.size, dmp.n_dims)
    np.testing.assert_array_equal(x[0], dmp.x0)
    np.testing.assert_array_equal(xd[0], np.zeros(dmp.n_dims))


def test_moved_goal_and_start_are_reached(dmp) -> None:
    goal = dmp.goal + np.array([0.3, -0.2, 0.05, 0.1, -0.25, 0.02])
    x0 = dmp.x0 + np.array([-0.1, 0.05, 0.0, 0.03, 0.1, -0.05])
    for start in (None, x0):
        _, x, xd = dmp.rollout(x0=start, goal=goal)
        assert np.abs(x[-1] - goal).max() < 1e-3
        assert np.abs(xd[-1]).max() < 1e-2


@pytest.mark.parametrize("k", [1.5, 0.5, -1.0])
def test_moved_goal_scales_the_shape(demo, dmp, k: float) -> None:
    t, x = demo
    x0 = dmp.x0 + 0.1
    goal = x0 + k * (dmp.goal - dmp.x0)
    t_roll, x_roll, _ = dmp.rollout(x0=x0, goal=goal)
    expected = x0 + k * (x - dmp.x0)
    got = _resample(t_roll, x_roll, t - t[0])
    amplitude = np.abs(goal - x0)
    normalised = _rmse(got, expected)[SCALING] / amplitude[SCALING]
    assert np.all(normalised < 1e-2), normalised


def test_round_trip_joint_keeps_its_excursion_when_the_goal_moves(demo) -> None:
    t, x = demo
    joint = 3  # 0.0 -> 0.6 -> 0.01: range / |g - x0| = 60, so Schaal's rule keeps the amplitude
    new_goal = x[-1].copy()
    new_goal[joint] = 0.05  # five times the demonstrated displacement
    dmp = DiscreteDMP.fit(t, x)
    t_roll, x_roll, _ = dmp.rollout(goal=new_goal)
    assert abs(x_roll[:, joint].max() - x[:, joint].max()) < 0.05
    deviation = _resample(t_roll, x_roll, t - t[0])[:, joint] - x[:, joint]
    assert np.abs(deviation).max() < (new_goal[joint] - x[-1, joint]) + 2e-3
    assert abs(x_roll[-1, joint] - 0.05) < 1e-3

    # The paper's pure (g - x0) scaling, i.e. no ratio limit, blows the excursion up about 5x.
    pure = DiscreteDMP.fit(t, x, DMPConfig(amplitude_ratio_limit=math.inf))
    assert pure.scales_with_goal[joint]
    _, x_pure, _ = pure.rollout(goal=new_goal)
    assert x_pure[:, joint].max() > 2.5


def test_exact_round_trip_keeps_forcing_term(demo, dmp) -> None:
    # Joint 2 ends exactly where it started: (g - x0) = 0 must not switch the forcing term off.
    t, x = demo
    t_roll, x_roll, _ = dmp.rollout()
    assert x[0, 2] == x[-1, 2]
    assert x_roll[:, 2].min() == pytest.approx(x[:, 2].min(), abs=2e-3)


def test_stationary_joint_stays_put() -> None:
    t = np.linspace(0.0, 2.0, 200)
    x = np.stack([_min_jerk(t, 0.0, 2.0, 0.0, 1.0), np.full_like(t, 0.7)], axis=1)
    dmp = DiscreteDMP.fit(t, x)
    assert not dmp.scales_with_goal[1]
    _, x_roll, _ = dmp.rollout()
    assert np.all(np.isfinite(x_roll))
    assert np.abs(x_roll[:, 1] - 0.7).max() < 1e-12


def test_json_round_trip_gives_identical_rollouts(dmp) -> None:
    restored = DiscreteDMP.from_dict(json.loads(json.dumps(dmp.to_dict())))
    assert restored.config == dmp.config
    goal = dmp.goal + 0.2
    for kwargs in ({}, {"goal": goal, "duration": 3.0}):
        for a, b in zip(dmp.rollout(**kwargs), restored.rollout(**kwargs), strict=True):
            np.testing.assert_array_equal(a, b)


def _corrupt(d: dict, edit: str) -> object:
    d = json.loads(json.dumps(d))
    if edit == "missing weights":
        del d["weights"]
    elif edit == "short weights":
        d["weights"] = d["weights"][:-1]
    elif edit == "ragged weights":
        d["weights"][3] = d["weights"][3][:-1]
    elif edit == "text in weights":
        d["weights"][0][0] = "x"
    elif edit == "nan goal":
        d["goal"][0] = float("nan")
    elif edit == "short x0":
        d["x0"] = d["x0"][:-1]
    elif edit == "negative duration":
        d["duration"] = -1.0
    elif edit == "bad n_kernels":
        d["config"]["n_kernels"] = 0
    elif edit == "unknown config field":
        d["config"]["beta"] = 6.25
    elif edit == "missing config field":
        del d["config"]["alpha_s"]
    elif edit == "int in scales_with_goal":
        d["scales_with_goal"][0] = 1
    elif edit == "short scales_with_goal":
        d["scales_with_goal"] = d["scales_with_goal"][:-1]
    elif edit == "other format":
        d["format"] = "promp"
    elif edit == "not a mapping":
        return [d]
    else:  # pragma: no cover - a typo in the parameter list
        raise AssertionError(edit)
    return d


@pytest.mark.parametrize(
    "edit",
    [
        "missing weights",
        "short weights",
        "ragged weights",
        "text in weights",
        "nan goal",
        "short x0",
        "negative duration",
        "bad n_kernels",
        "unknown config field",
        "missing config field",
        "int in scales_with_goal",
        "short scales_with_goal",
        "other format",
        "not a mapping",
    ],
)
def test_from_dict_rejects_corrupt_data(dmp, edit: str) -> None:
    with pytest.raises(ValueError):
        DiscreteDMP.from_dict(_corrupt(dmp.to_dict(), edit))


@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_other_duration_keeps_the_path(demo, dmp, factor: float) -> None:
    t, x = demo
    t_ref, x_ref, xd_ref = dmp.rollout()
    t_new, x_new, xd_new = dmp.rollout(duration=factor * dmp.duration)
    assert t_new[-1] == pytest.approx(factor * dmp.duration)
    # Same path at times scaled by the factor, velocities divided by it.
    got = _resample(t_new, x_new, factor * t_ref)
    assert np.abs(got - x_ref).max() < 1e-4
    got_xd = _resample(t_new, xd_new, factor * t_ref)
    assert np.abs(got_xd * factor - xd_ref).max() < 1e-3
    assert _rmse(_resample(t_new, x_new, factor * (t - t[0])), x).max() < 1e-3


def test_rollout_matches_direct_integration_of_the_paper_equations(dmp) -> None:
    # Integrate eq. (1) as written, canonical system included, with a tight-tolerance adaptive
    # solver, and compare with the exact-discretisation rollout.
    cfg = dmp.config
    k, d = cfg.alpha**2 / 4.0, cfg.alpha
    x0 = dmp.x0 + 0.05
    goal = dmp.goal + np.array([0.2, -0.1, 0.03, 0.02, 0.15, -0.01])
    tau = 3.0
    amplitude = np.where(dmp.scales_with_goal, goal - x0, 1.0)
    n = dmp.n_dims

    def rhs(_t: float, state: np.ndarray) -> np.ndarray:
        x, v, s = state[:n], state[n : 2 * n], state[2 * n]
        f = dmp.forcing(np.array([s]))[0]
        dv = (k * (goal - x) - d * v + amplitude * f) / tau
        return np.concatenate([v / tau, dv, [-cfg.alpha_s * s / tau]])

    t_roll, x_roll, xd_roll = dmp.rollout(x0=x0, goal=goal, duration=tau, dt=0.002)
    state0 = np.concatenate([x0, np.zeros(n), [1.0]])
    sol = solve_ivp(
        rhs, (0.0, tau), state0, method="DOP853", t_eval=t_roll[::25], rtol=1e-10, atol=1e-12
    )
    assert sol.success
    assert np.abs(sol.y[:n].T - x_roll[::25]).max() < 1e-5
    assert np.abs(sol.y[n : 2 * n].T / tau - xd_roll[::25]).max() < 1e-4


@pytest.mark.parametrize(
    ("t", "x", "message"),
    [
        (np.linspace(0, 1, 10), np.zeros((9, 2)), "samples"),
        (np.linspace(1, 0, 10), np.zeros((10, 2)), "increasing"),
        (np.linspace(0, 1, 10), np.zeros(10), "2-D"),
        (np.linspace(0, 1, 2), np.zeros((2, 2)), "at least 3"),
        (np.linspace(0, 1, 10), np.full((10, 2), np.nan), "non-finite"),
    ],
)
def test_fit_rejects_bad_demonstrations(t: np.ndarray, x: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        DiscreteDMP.fit(t, x)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"n_kernels": 1},
        {"n_kernels": 10.0},
        {"alpha": 0.0},
        {"alpha": math.nan},
        {"alpha_s": -1.0},
        {"amplitude_ratio_limit": 0.5},
    ],
)
def test_config_rejects_bad_values(kwargs: dict) -> None:
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        DMPConfig(**kwargs)


def test_rollout_rejects_bad_arguments(dmp) -> None:
    with pytest.raises(ValueError, match="goal"):
        dmp.rollout(goal=np.zeros(dmp.n_dims + 1))
    with pytest.raises(ValueError, match="duration"):
        dmp.rollout(duration=0.0)
    with pytest.raises(ValueError, match="dt"):
        dmp.rollout(dt=-0.1)
