"""What a ``macro-ops`` skill keeps per pick-and-place: the mapped grasp relative to the object
(§4), where the object was put relative to what it was put on, and the demonstrated transfer's
end (JSON, never pickle)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lfd_bench.geometry import Pose

# ------------------------------------------------------------------------------------------------
# What a skill keeps per pick-and-place.
# ------------------------------------------------------------------------------------------------


IDENTITY_POSE = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))


def _pose_list(p: Pose) -> list[float]:
    return [float(v) for v in p.to_array()]


@dataclass(frozen=True)
class PickPlace:
    """One pick-and-place of the program, relative to what it acts on."""

    object: str
    grasp_type: str
    """The demonstrated grasp's Cutkosky name."""
    posture: str
    """The robot hand's closing posture (its pre-shape is ``<posture>_pre`` when the hand has
    one, else ``open``)."""
    grasp_in_object: Pose
    """The robot TCP in the object's frame at the grasp (the mapped grasp, §4)."""
    approach_in_object: np.ndarray
    """Unit approach direction in the object's frame."""
    target: str
    """Support the object is put on."""
    place_in_support: Pose
    """The object's pose in the support's frame where it was put down."""
    transfer: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    """(N, 4) times and demonstrated wrist positions (support frame) of the transfer's end,
    relative to the wrist where the put-down began."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "grasp_type": self.grasp_type,
            "posture": self.posture,
            "grasp_in_object": _pose_list(self.grasp_in_object),
            "approach_in_object": [float(v) for v in self.approach_in_object],
            "target": self.target,
            "place_in_support": _pose_list(self.place_in_support),
            "transfer": np.asarray(self.transfer, dtype=float).tolist(),
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> PickPlace:
        transfer = np.asarray(d.get("transfer", []), dtype=float).reshape(-1, 4)
        approach = np.asarray(d["approach_in_object"], dtype=float)
        if approach.shape != (3,) or not np.isfinite(approach).all():
            raise ValueError(f"approach of {d['object']!r} must be 3 finite numbers")
        return PickPlace(
            object=str(d["object"]),
            grasp_type=str(d["grasp_type"]),
            posture=str(d["posture"]),
            grasp_in_object=Pose.from_array(np.asarray(d["grasp_in_object"], dtype=float)),
            approach_in_object=approach / np.linalg.norm(approach),
            target=str(d["target"]),
            place_in_support=Pose.from_array(np.asarray(d["place_in_support"], dtype=float)),
            transfer=transfer,
        )
