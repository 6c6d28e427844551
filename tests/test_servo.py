"""Integral action of PID joint servos (lfd_bench.sim.servo): a sustained load is worked off, up
to the clamp of the integral term, and the PR2's executor uses it."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from lfd_bench.sim.robots import get_robot
from lfd_bench.sim.servo import IntegralAction

KP, KV = 300.0, 10.0
XML = f"""
<mujoco><option timestep="0.002"/>
  <worldbody><body><joint name="j" type="hinge" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/></body></worldbody>
  <actuator><position joint="j" kp="{KP}" kv="{KV}"/></actuator>
</mujoco>"""


def _hold_against(load: float, integral: IntegralAction | None, seconds: float = 3.0) -> float:
    """Final position error of the servo holding 0 rad against a constant joint torque."""
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    target = np.zeros(1)
    for _ in range(int(seconds / model.opt.timestep)):
        data.qfrc_applied[0] = load
        shift = integral.shift(target, data.qpos[:1]) if integral is not None else 0.0
        data.ctrl[:] = target + shift
        mujoco.mj_step(model, data)
    return float(data.qpos[0] - target[0])


def _integral(ki: float, clamp: float) -> IntegralAction:
    return IntegralAction(mujoco.MjModel.from_xml_string(XML), [0], [ki], [clamp])


def test_a_pd_servo_keeps_a_steady_state_error_of_load_over_kp() -> None:
    assert _hold_against(1.5, None) == pytest.approx(1.5 / KP, rel=0.02)


def test_integral_action_works_a_load_off() -> None:
    assert abs(_hold_against(1.5, _integral(300.0, 2.0))) < 0.05 * 1.5 / KP


def test_the_integral_term_stops_at_its_clamp() -> None:
    """Beyond the clamp (2 N m) the rest of the load (1 N m) is held by the P term alone."""
    assert _hold_against(3.0, _integral(300.0, 2.0)) == pytest.approx(1.0 / KP, rel=0.05)


def test_the_pr2_arms_have_their_controllers_i_gains() -> None:
    robot = get_robot("pr2")
    gains = {joint: (ki, clamp) for joint, ki, clamp in robot.servo_integral}
    assert set(gains) == set(robot.arm_joints)
    assert gains["r_shoulder_pan"] == (800.0, 4) and gains["l_wrist_roll"] == (300.0, 2)
    assert not get_robot("ur5_2f85").servo_integral
