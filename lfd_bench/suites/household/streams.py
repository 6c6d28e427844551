"""What the household demonstration holds: stream names, channel orders, rates, grasp names.

The one contract between the glove demonstrator (which writes these streams) and the learners
(which read them), after Ehrenmann, Zöllner, Rogalla and Dillmann (2002), "Programming service
tasks in household environments by human demonstration", §3: a data glove, a magnetic tracker on
the hand, force sensors on the five fingertips and an active camera head, each sampled at its own
rate and time-stamped into one record.

Streams (each with its own timestamps, world frame, metres, radians, newtons):

* ``glove/joints`` (T, 22) rad at :data:`GLOVE_HZ`: the glove's bend sensors in
  :data:`GLOVE_JOINTS` order, with the glove's noise, per-wearing offset and drift.
* ``glove/forces`` (T, 5) N at :data:`FORCE_HZ`: fingertip force-sensing resistors in
  :data:`FINGERS` order (normal force only, nonlinear, saturating, noisy).
* ``tracker/wrist`` (T, 7) at :data:`TRACKER_HZ`: the magnetic tracker's receiver on the back of
  the hand, position (3) and quaternion (w, x, y, z), with noise and the room's static field
  distortion.
* ``camera/hand`` (T, 3) at :data:`CAMERA_HZ`: the camera head's estimate of the same wrist
  point (frames where the hand is not seen are absent, so its timestamps are irregular).
* ``camera/object/<name>/pose`` (T, 7) at :data:`CAMERA_HZ`: view-based object recognition of
  each object the scene holds (absent frames where it is occluded by the hand).

Truth, for scoring only (no learner reads it): ``truth/wrist`` (T, 7), ``truth/glove`` (T, 22),
``truth/forces`` (T, 5), ``truth/fingertips`` (T, 15: five fingertip positions) on the
simulation clock, ``truth/object/<name>/pose`` (T, 7); and in the demonstration's ``meta``,
``truth/actions``: one dict per pick-and-place, ``{"object", "grasp_type", "t_grasp",
"t_release", "t_contact_table"}`` (seconds on the record's clock; ``grasp_type`` a name of
:data:`CUTKOSKY`).

Not truth, readable by learners: ``meta[TRANSMITTER_META]``, the magnetic tracker's transmitter
position (3,) in the world frame, as a real setup surveys it once: the tracker's field distortion
grows with the distance from it, which the learners' sensor fusion weighs (§3).
"""

from __future__ import annotations

FINGERS = ("thumb", "index", "middle", "ring", "little")
"""Finger order of every per-finger array (forces, fingertips)."""

GLOVE_JOINTS = (
    # thumb: carpometacarpal rotation (opposition) and flexion, metacarpophalangeal, interphalangeal
    "thumb_cmc_rot", "thumb_cmc_flex", "thumb_mcp", "thumb_ip",
    # four fingers: metacarpophalangeal flexion, proximal and distal interphalangeal flexion
    "index_mcp", "index_pip", "index_dip",
    "middle_mcp", "middle_pip", "middle_dip",
    "ring_mcp", "ring_pip", "ring_dip",
    "little_mcp", "little_pip", "little_dip",
    # abduction between neighbouring fingers (thumb-index, index-middle, middle-ring, ring-little)
    "thumb_index_abd", "index_middle_abd", "middle_ring_abd", "ring_little_abd",
    # palm arch and wrist flexion: 22 in all, as a CyberGlove-class 22-sensor glove has.
    "palm_arch", "wrist_flex",
)  # fmt: skip
"""The 22 glove sensors, in the order of ``glove/joints``' columns."""

assert len(GLOVE_JOINTS) == 22

GLOVE_HZ = 100.0
FORCE_HZ = 100.0
TRACKER_HZ = 60.0
CAMERA_HZ = 30.0

CUTKOSKY = (
    "large_diameter", "small_diameter", "medium_wrap", "adducted_thumb", "light_tool",
    "thumb_4_finger", "thumb_3_finger", "thumb_2_finger", "thumb_index",
    "power_disk", "power_sphere", "precision_disk", "precision_sphere", "tripod",
    "platform", "lateral_pinch",
)  # fmt: skip
"""Cutkosky's (1989) 16 grasp types in the numbering of his hierarchy figure (1-16): power
prismatic (1-5), precision prismatic (6-9), power circular (10-11), precision circular
(12-14), platform (15), lateral pinch (16)."""

POWER = frozenset(CUTKOSKY[:5] + ("power_disk", "power_sphere", "platform", "lateral_pinch"))
"""Power grasps: the robot's palm goes at a fixed transform from the demonstrated palm (§4)."""

CIRCULAR = frozenset(("power_disk", "power_sphere", "precision_disk", "precision_sphere", "tripod"))
"""Circular grasps: finger forces act toward the fingertips' centre G; the others (prismatic)
act against the thumb (§4, Figs. 5-6)."""

TRANSMITTER_META = "tracker/transmitter"
"""Meta key of the tracker transmitter's world position (3,) (see the module docstring)."""

ROBOT = "albert"
"""The robot every household task file names."""
DEMONSTRATOR = "glove-human"
"""The demonstrator every household task file names."""
