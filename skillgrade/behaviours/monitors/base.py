"""What every emergence monitor shares: run once per finished iteration, report, never fail.

A monitor looks at the observation that follows an iteration. It writes typed
:class:`~skillgrade.world_model.events.EmergenceEvent` records to ``EVENTS`` and always returns
SUCCESS: an emergent effect is information for the assessment and the report, not an error of the
tree (DESIGN §3: a failing child would fail the parallel it sits in).
"""

from __future__ import annotations

import numpy as np
import py_trees

from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, TaskState
from skillgrade.world_model.events import EmergenceEvent
from skillgrade.world_model.profile import Profile


class Monitor(py_trees.behaviour.Behaviour):
    """Base of the monitors: subclasses implement :meth:`detect` for one finished iteration."""

    def __init__(self, name: str, reads: tuple = ()) -> None:
        super().__init__(name)
        self.board = BoardAccess(
            name,
            read=(wm.TASK_STATE, wm.MEASURED_PROFILE, wm.PREVIOUS_PROFILE, wm.DESIRED_PROFILE, wm.FORCE_LOG, *reads),
            write=(wm.EVENTS,),
        )
        self._checked_iteration = 0

    def update(self) -> py_trees.common.Status:
        iteration = self.board.get_or(wm.TASK_STATE, TaskState()).iteration
        if iteration > self._checked_iteration and self.board.exists(wm.PREVIOUS_PROFILE):
            self._checked_iteration = iteration
            events = self.board.get_or(wm.EVENTS, [])
            found = self.detect(iteration)
            events.extend(found)
            self.board.set(wm.EVENTS, events)
            self.feedback_message = f"{len(found)} event(s) in iteration {iteration}"
        return py_trees.common.Status.SUCCESS

    def detect(self, iteration: int) -> list[EmergenceEvent]:
        """Events of ``iteration``, from the world model only."""
        return self.find(
            iteration,
            self.board.get(wm.DESIRED_PROFILE),
            self.board.get(wm.MEASURED_PROFILE),
            self.board.get(wm.PREVIOUS_PROFILE),
            self.board.get(wm.FORCE_LOG).arrays(),
        )

    def find(
        self, iteration: int, desired: Profile, measured: Profile, previous: Profile, log: dict[str, np.ndarray]
    ) -> list[EmergenceEvent]:
        """Events of ``iteration`` from what the robot observed: the desired profile, the measured
        profile after the pass and before it (m), and the pass's force log (``ForceLog.arrays``).
        Free of the blackboard, so a saved run can be replayed
        (:mod:`skillgrade.experiments.monitor_replay`)."""
        raise NotImplementedError
