"""Task setup, before any motion (DESIGN §3 "setup"; Standards: an impossible task is refused
before the robot moves).

:class:`LoadWorldModel` writes the desired profile and an empty history; :class:`CheckReachable`
refuses the task when the arm cannot hold the tool along the whole desired path, at every plate
angle and yaw the skills work at.
"""

from __future__ import annotations


import numpy as np
import py_trees

from skillgrade.planning.plan import FeasibilityPlan
from skillgrade.robot.ik import DlsIk
from skillgrade.robot.models import ArmModel
from skillgrade.robot.reachability import check_reachable, poses_along_x
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, TaskState
from skillgrade.world_model.events import ForceLog
from skillgrade.world_model.profile import Profile

Status = py_trees.common.Status

#: Spacing of the poses checked along the desired profile (m).
SPACING_M = 0.01


class LoadWorldModel(py_trees.behaviour.Behaviour):
    """Writes ``DESIRED_PROFILE``, the working target ``TARGET_PROFILE`` (the desired profile until
    a recovery retargets a stretch), the feasibility ``PLAN`` if given, and a fresh
    ``TASK_STATE``, ``HISTORY``, ``EVENTS`` and ``FORCE_LOG``. SUCCESS."""

    def __init__(self, desired: Profile, plan: FeasibilityPlan | None = None, name: str = "load world model") -> None:
        super().__init__(name)
        self.desired = desired
        self.plan = plan
        self.board = BoardAccess(
            name,
            write=(wm.DESIRED_PROFILE, wm.TARGET_PROFILE, wm.PLAN, wm.TASK_STATE, wm.HISTORY, wm.EVENTS, wm.FORCE_LOG),
        )

    def update(self) -> Status:
        self.board.set(wm.DESIRED_PROFILE, self.desired)
        self.board.set(wm.TARGET_PROFILE, self.desired)
        if self.plan is not None:
            self.board.set(wm.PLAN, self.plan)
        self.board.set(wm.TASK_STATE, TaskState())
        self.board.set(wm.HISTORY, [])
        self.board.set(wm.EVENTS, [])
        self.board.set(wm.FORCE_LOG, ForceLog())
        return Status.SUCCESS


class CheckReachable(py_trees.behaviour.Behaviour):
    """FAILURE, naming the unreachable x ranges and the angle and yaw, when the tool cannot follow
    the desired profile at one of the ``(theta, psi)`` plate attitudes (rad) the skills may use
    (:meth:`~skillgrade.skills.base.SkillDescription.tool_attitudes_rad`); SUCCESS otherwise."""

    def __init__(
        self,
        arm: ArmModel,
        ik: DlsIk,
        line_y_m: float,
        attitudes_rad: tuple[tuple[float, float], ...],
        name: str = "reachable?",
    ) -> None:
        super().__init__(name)
        self.arm = arm
        self.ik = ik
        self.line_y_m = line_y_m
        self.attitudes_rad = attitudes_rad
        self.board = BoardAccess(name, read=(wm.DESIRED_PROFILE,))

    def update(self) -> Status:
        desired = self.board.get(wm.DESIRED_PROFILE)
        x = np.arange(desired.x_m[0], desired.x_m[-1] + SPACING_M / 2, SPACING_M)
        problems = []
        for theta, psi in self.attitudes_rad:
            path = poses_along_x(x, desired.height_at(x), theta, self.line_y_m, psi_rad=psi)
            report = check_reachable(self.arm, path, ik=self.ik)
            if not report.reachable:
                problems.append(f"at {describe_attitude(theta, psi)}: {report.describe()}")
        self.feedback_message = "; ".join(problems) or "path reachable"
        return Status.FAILURE if problems else Status.SUCCESS


def describe_attitude(theta_rad: float, psi_rad: float) -> str:
    """``45 deg`` for a square plate, ``45 deg, yaw 35 deg (casting left)`` for a yawed one."""
    text = f"{np.degrees(theta_rad):.0f} deg"
    if psi_rad == 0:
        return text
    side = "left" if psi_rad > 0 else "right"
    return f"{text}, yaw {np.degrees(abs(psi_rad)):.0f} deg (casting {side})"
