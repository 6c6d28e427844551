"""Smooth time profiles shared by the synthetic humans and the planners."""

from __future__ import annotations

import numpy as np


def minimum_jerk(s: np.ndarray | float) -> np.ndarray | float:
    """Minimum-jerk progress 10s^3 - 15s^4 + 6s^5 for normalised time s in [0, 1].

    Human point-to-point reaching follows this profile closely (Flash & Hogan 1985), so the
    synthetic demonstrators move their hands along it.
    """
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def slerp(q0: np.ndarray, q1: np.ndarray, u: float) -> np.ndarray:
    """Spherical interpolation between unit quaternions (shortest arc)."""
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    dot = float(np.dot(q0, q1))
    if dot < 0.0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        q = q0 + u * (q1 - q0)
        return q / np.linalg.norm(q)
    theta = np.arccos(dot)
    return (np.sin((1 - u) * theta) * q0 + np.sin(u * theta) * q1) / np.sin(theta)


def min_jerk_joint_path(q0: np.ndarray, q1: np.ndarray, duration: float, dt: float) -> np.ndarray:
    """Joint samples (N, D) from q0 to q1 along a minimum-jerk profile, last sample exactly q1."""
    n = max(2, int(np.ceil(duration / dt)) + 1)
    u = minimum_jerk(np.linspace(0.0, 1.0, n))
    return q0[None, :] + u[:, None] * (q1 - q0)[None, :]
