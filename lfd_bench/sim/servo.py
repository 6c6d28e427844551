"""Integral action for position servos: the I of a PID joint controller.

MuJoCo's position actuator is a PD loop (force = kp (ctrl - q) - kv qd). A robot whose real joint
controllers are PID (the PR2's arm trajectory controllers have i gains beside their p and d
gains) works a sustained load off over a fraction of a second; a PD servo holds a steady-state
error of load / kp instead: millimetres at the gripper when it pushes a box or holds a pour. The
integral term is added here as a shift of the set-point, ``i_term / kp``, with the anti-windup of
the ROS controllers' ``control_toolbox::Pid``: the integrated error is clamped so that
``|ki * integral| <= i_clamp``.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np


class IntegralAction:
    """Integrated position error of a set of position servos and the set-point shift it gives.

    ``actuators`` are the servos' actuator ids; ``ki`` and ``clamp`` their i gains (N m per
    rad s) and integral-term limits (N m); a zero gain leaves a servo PD only."""

    def __init__(
        self,
        model: mujoco.MjModel,
        actuators: Sequence[int],
        ki: Sequence[float],
        clamp: Sequence[float],
    ) -> None:
        self.kp = np.asarray(model.actuator_gainprm[list(actuators), 0], dtype=float)
        self.ki = np.asarray(ki, dtype=float)
        self.limit = np.where(
            self.ki > 0, np.asarray(clamp, dtype=float) / np.maximum(self.ki, 1e-12), 0.0
        )
        """Largest |integrated error| (rad s): the clamp of the integral term over its gain."""
        self.dt = float(model.opt.timestep)
        self.error = np.zeros(len(self.ki))

    def reset(self) -> None:
        self.error[:] = 0.0

    def shift(self, target: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Integrate one physics step of ``target - q`` and return the set-point shift."""
        self.error = np.clip(self.error + self.dt * (target - q), -self.limit, self.limit)
        return self.ki * self.error / self.kp
