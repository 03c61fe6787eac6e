"""Iteration bookkeeping around a skill: choose it, time it, count it (paper Fig. 2).

- :class:`BeginIteration`: a fresh force log for the iteration about to run;
- :class:`SkillGuard`: the guard of one skill branch in the selection: SUCCESS when the skill is
  not exhausted and its pre-conditions hold on the world model, and then it records the choice
  and why;
- :class:`NoSkillApplies`: the selection's last resort: no skill can act, so the loop stops;
- :class:`FinishIteration`: closes the iteration (robot-time end, iteration count).
"""

from __future__ import annotations

import py_trees
from pydantic import BaseModel

from skillgrade.behaviours.recovery import SNAPSHOT_KEYS, world_snapshot
from skillgrade.clock import Clock
from skillgrade.skills.base import Objectives, SkillDescription
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, SkillSelection, TaskState
from skillgrade.world_model.events import ForceLog

Status = py_trees.common.Status


class BeginIteration(py_trees.behaviour.Behaviour):
    """Writes an empty ``FORCE_LOG`` for the iteration that starts. SUCCESS."""

    def __init__(self, name: str = "begin iteration") -> None:
        super().__init__(name)
        self.board = BoardAccess(name, write=(wm.FORCE_LOG,))

    def update(self) -> Status:
        self.board.set(wm.FORCE_LOG, ForceLog())
        return Status.SUCCESS


class SkillGuard(py_trees.behaviour.Behaviour):
    """SUCCESS (and ``SELECTION`` written) when ``description``'s pre-conditions hold, else FAILURE.

    ``force_limit_n`` is the limit the iteration's force violations are counted against.
    """

    def __init__(
        self,
        description: SkillDescription,
        params: BaseModel,
        clock: Clock,
        force_limit_n: float | None,
        objectives: Objectives = Objectives(),
        name: str | None = None,
    ) -> None:
        super().__init__(name or f"{description.name}?")
        self.description = description
        self.params = params
        self.clock = clock
        self.force_limit_n = force_limit_n
        self.objectives = objectives
        self.board = BoardAccess(self.name, read=SNAPSHOT_KEYS, write=(wm.SELECTION,))

    def update(self) -> Status:
        name = self.description.name
        state = self.board.get_or(wm.TASK_STATE, TaskState())
        if name in state.exhausted:
            self.feedback_message = f"{name}: its last iteration made no progress"
            return Status.FAILURE
        world = world_snapshot(self.board, self.params, self.objectives)
        unmet = self.description.unmet_preconditions(world)
        if unmet:
            self.feedback_message = f"{name}: " + "; ".join(unmet)
            return Status.FAILURE
        held = ", ".join(c.name for c in self.description.preconditions) or "no pre-conditions"
        figures = f"PE {state.pe_history_m[-1] * 1e3:.2f} mm" if state.pe_history_m else ""
        reason = f"{held} hold ({figures})" if figures else f"{held} hold"
        self.feedback_message = reason
        self.board.set(
            wm.SELECTION,
            SkillSelection(self.description.name, reason, self.clock.now_s(), force_limit_n=self.force_limit_n),
        )
        return Status.SUCCESS


class NoSkillApplies(py_trees.behaviour.Behaviour):
    """Stops the loop (``no_progress``) with every guard's reason, the skills' and the recoveries':
    no skill can improve the profile any more. SUCCESS, so the loop ends normally."""

    def __init__(self, guards: list[py_trees.behaviour.Behaviour], name: str = "no skill applies") -> None:
        super().__init__(name)
        self.guards = guards
        self.board = BoardAccess(name, read=(wm.TASK_STATE,), write=(wm.TASK_STATE,))

    def update(self) -> Status:
        state = self.board.get_or(wm.TASK_STATE, TaskState())
        state.stop("no_progress", "no skill applies: " + " | ".join(g.feedback_message for g in self.guards))
        self.board.set(wm.TASK_STATE, state)
        self.feedback_message = state.message
        return Status.SUCCESS


class FinishIteration(py_trees.behaviour.Behaviour):
    """Stamps the selection's end time and counts the iteration. SUCCESS."""

    def __init__(self, clock: Clock, name: str = "finish iteration") -> None:
        super().__init__(name)
        self.clock = clock
        self.board = BoardAccess(name, read=(wm.SELECTION, wm.TASK_STATE), write=(wm.SELECTION, wm.TASK_STATE))

    def update(self) -> Status:
        selection = self.board.get(wm.SELECTION)
        selection.end_s = self.clock.now_s()
        state = self.board.get_or(wm.TASK_STATE, TaskState())
        state.iteration += 1
        self.board.set(wm.SELECTION, selection)
        self.board.set(wm.TASK_STATE, state)
        return Status.SUCCESS
