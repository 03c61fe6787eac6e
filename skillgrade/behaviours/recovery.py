"""Recovery bookkeeping around a recovery skill: when it is called for, and the working target
(issue 16; the paper's future work, Sec. VI-VII: detect an emergent effect, trigger a recovering
action, adapt the task's objectives to the material's limits).

- :class:`RecoveryGuard`: the guard of one recovery branch. SUCCESS when the skill's ordinary
  pre-conditions hold and its trigger (:class:`~skillgrade.skills.base.RecoveryRole`) finds a
  stretch it has not yet been started on as often as it may be; it then records the start in
  ``TASK_STATE.recoveries``, writes ``RECOVERY`` and ``SELECTION``, and gives the task's exhausted
  skills another try (the recovery changes what they find). FAILURE otherwise.
- :class:`AdoptWorkingTarget`: what ``retarget`` does: the working target becomes the material's
  stable profile on the stretches in ``RECOVERY`` (the feasibility plan's projection), and the last
  observation is rescored against it so that the next iteration's progress is judged against the
  target it worked to.
- :func:`world_snapshot`: the :class:`~skillgrade.skills.base.WorldSnapshot` every guard checks.
"""

from __future__ import annotations

import numpy as np
import py_trees
from pydantic import BaseModel

from skillgrade.clock import Clock
from skillgrade.skills.base import Objectives, SkillDescription, WorldSnapshot
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, RecoveryRecord, SkillSelection, TaskState
from skillgrade.world_model.metrics import profile_error
from skillgrade.world_model.profile import Profile

Status = py_trees.common.Status

#: What a guard reads to build its world snapshot.
SNAPSHOT_KEYS = (wm.TARGET_PROFILE, wm.DESIRED_PROFILE, wm.MEASURED_PROFILE, wm.TASK_STATE, wm.PLAN,
                 wm.EVENTS, wm.HISTORY)


def world_snapshot(board: BoardAccess, params: BaseModel, objectives: Objectives) -> WorldSnapshot:
    """The world model as a guard sees it (``board`` reads :data:`SNAPSHOT_KEYS`)."""
    state = board.get_or(wm.TASK_STATE, TaskState())
    desired = board.get(wm.DESIRED_PROFILE)
    return WorldSnapshot(
        desired=board.get_or(wm.TARGET_PROFILE, desired),
        measured=board.get(wm.MEASURED_PROFILE),
        params=params,
        objectives=objectives,
        task_desired=desired,
        plan=board.get_or(wm.PLAN, None),
        events=tuple(board.get_or(wm.EVENTS, [])),
        history=tuple(board.get_or(wm.HISTORY, [])),
        recoveries=tuple(state.recoveries),
        iteration=state.iteration,
    )


class RecoveryGuard(py_trees.behaviour.Behaviour):
    """SUCCESS when ``description`` (a recovery skill) is called for on a stretch it may still be
    started on; FAILURE, saying why not, otherwise.

    A recovery that moves the robot acts on the first such stretch (the trigger's most urgent);
    one that only changes the working target acts on every such stretch at once, so a profile
    with eight faces the material cannot hold is retargeted in one go.
    """

    def __init__(
        self,
        description: SkillDescription,
        params: BaseModel,
        clock: Clock,
        force_limit_n: float | None = None,
        objectives: Objectives = Objectives(),
        name: str | None = None,
    ) -> None:
        if description.recovery is None:
            raise ValueError(f"skill {description.name!r} is not a recovery")
        super().__init__(name or f"{description.name}?")
        self.description = description
        self.role = description.recovery
        self.params = params
        self.clock = clock
        self.force_limit_n = force_limit_n
        self.objectives = objectives
        self.board = BoardAccess(self.name, read=SNAPSHOT_KEYS, write=(wm.TASK_STATE, wm.RECOVERY, wm.SELECTION))

    def update(self) -> Status:
        name = self.description.name
        world = world_snapshot(self.board, self.params, self.objectives)
        unmet = self.description.unmet_preconditions(world)
        if unmet:
            self.feedback_message = f"{name}: " + "; ".join(unmet)
            return Status.FAILURE
        state = self.board.get(wm.TASK_STATE)
        open_ = [s for s in self.role.find(world) if state.tried(name, s.x_range_m) < self.role.attempts]
        if not open_:
            self.feedback_message = f"{name}: not called for on any stretch it may still act on"
            return Status.FAILURE
        chosen = open_ if not self.role.moves_robot else open_[:1]
        records = tuple(RecoveryRecord(name, state.iteration + 1, s.x_range_m, s.reason) for s in chosen)
        state.recoveries.extend(records)
        state.exhausted.clear()
        self.board.set(wm.TASK_STATE, state)
        self.board.set(wm.RECOVERY, records)
        reason = "; ".join(f"{r.x_range_m[0]:.3f}-{r.x_range_m[1]:.3f} m: {r.reason}" for r in records)
        self.feedback_message = reason
        if self.role.moves_robot:
            self.board.set(wm.SELECTION, SkillSelection(
                name, f"recovery: {reason}", self.clock.now_s(), force_limit_n=self.force_limit_n))
        return Status.SUCCESS


class AdoptWorkingTarget(py_trees.behaviour.Behaviour):
    """``retarget``'s action: on each stretch in ``RECOVERY`` the working target becomes the
    feasibility plan's stable projection there (:meth:`FeasibilityPlan.working_target`: from the
    top of the face to its toe, the profile the material holds nearest the desired one), other
    stretches keeping what they had; the last observation's PE in ``TASK_STATE`` is rescored
    against the new target. SUCCESS in one tick."""

    def __init__(self, name: str = "adopt working target") -> None:
        super().__init__(name)
        self.board = BoardAccess(
            name, read=(wm.RECOVERY, wm.PLAN, wm.MEASURED_PROFILE),
            write=(wm.TARGET_PROFILE, wm.TASK_STATE),
        )

    def update(self) -> Status:
        plan = self.board.get(wm.PLAN)
        target = self.board.get(wm.TARGET_PROFILE)
        for record in self.board.get(wm.RECOVERY):
            stretch = plan.working_target(record.x_range_m)
            moved = stretch.z_m != plan.desired.z_m
            target = Profile(target.x_m, np.where(moved, stretch.z_m, target.z_m))
        self.board.set(wm.TARGET_PROFILE, target)
        state = self.board.get(wm.TASK_STATE)
        if state.pe_history_m:
            state.pe_history_m[-1] = profile_error(self.board.get(wm.MEASURED_PROFILE), target)
        self.board.set(wm.TASK_STATE, state)
        count = len(self.board.get(wm.RECOVERY))
        self.feedback_message = f"working target: the material's stable profile on {count} stretch(es)"
        return Status.SUCCESS

