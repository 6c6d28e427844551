"""The data-glove demonstrator: a person who lays the table, wearing a glove, a magnetic tracker
and fingertip force sensors, watched by the robot's camera head.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), §3: the demonstration is recorded by a
22-sensor data glove, a magnetic tracker on the back of the hand, force-sensing resistors on the
five fingertips and an active camera head. (First version: the name is registered so that task
files can name it; recording follows.)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from lfd_bench.demo.demonstrators import Demonstrator, register_demonstrator
from lfd_bench.suites.household.streams import DEMONSTRATOR

if TYPE_CHECKING:
    from lfd_bench.demo.record import Demonstration
    from lfd_bench.sim.scene import Scene


class GlovePerson(Demonstrator):
    """A person demonstrating with one instrumented hand (§3)."""

    name = DEMONSTRATOR
    version = 1

    def record(self, scene: Scene, seed: int) -> Demonstration:
        raise NotImplementedError("glove-human recording is not implemented yet")


register_demonstrator(GlovePerson())
