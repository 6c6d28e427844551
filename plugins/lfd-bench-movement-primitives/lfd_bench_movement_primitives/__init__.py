"""lfd-bench learners built on the ``movement_primitives`` package (Fabisch, PyPI 0.9.1).

``mp-dmp`` and ``mp-promp`` learn exactly what lfd-bench's ``dmp`` learns from a kinesthetic
demonstration (one primitive per taught span, gripper steps in between, reaching spans
re-targeted on the perceived object with the robot's IK), but with ``movement_primitives``'
primitives: :class:`movement_primitives.dmp.DMP` (no ``(g - x0)`` scaling of the forcing term)
and :class:`movement_primitives.promp.ProMP` (conditioned on the start and goal joints).
"""

__version__ = "0.1.0"
