"""The extent of one grading pass (paper Sec. IV-B: under Assumption 1 every iteration covers the
whole profile).

:class:`StartPass` plans the pass over the desired profile's span, with the profile the tool's edge
tracks (a skill's choice: the desired profile itself for grading). "Desired" here is the working
target (``TARGET_PROFILE``): the task's desired profile unless a recovery retargeted a stretch;
:class:`PassComplete` ends the control-cycle loop once p_control has reached the end.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import py_trees

from skillgrade.behaviours import keys
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, TaskState
from skillgrade.world_model.profile import Profile

Status = py_trees.common.Status

#: ``(desired, measured) -> target``: the profile a pass makes the tool's edge track (m).
TargetRule = Callable[[Profile, Profile], Profile]

#: ``desired -> (x_start, x_end)``: the stretch (m) a pass covers before its run-in and run-out.
SpanRule = Callable[[Profile], tuple[float, float]]


def whole_profile(desired: Profile) -> tuple[float, float]:
    """Every iteration covers the whole profile (Sec. IV-B)."""
    return float(desired.x_m[0]), float(desired.x_m[-1])


def desired_target(desired: Profile, measured: Profile) -> Profile:
    """Grading's target: the desired profile itself."""
    return desired


def below_surface(depth_m: float, bridge_m: float = 0.0) -> TargetRule:
    """A finishing target: ``depth_m`` (m) below the measured surface, never below the desired
    profile (it shaves crests and leaves what is already on target). With ``bridge_m`` (m) the
    surface is first averaged over that length, as a plate of that length rides the mean surface
    and bridges the bumps shorter than itself instead of copying them into the next surface."""

    def target(desired: Profile, measured: Profile) -> Profile:
        surface = measured.height_at(desired.x_m)
        spacing = float(np.median(np.diff(desired.x_m)))
        half = int(round(bridge_m / spacing / 2))
        if half > 0:
            padded = np.pad(surface, half, mode="edge")
            surface = np.convolve(padded, np.ones(2 * half + 1) / (2 * half + 1), mode="valid")
        return Profile(desired.x_m, np.maximum(desired.z_m, surface - depth_m))

    return target


def fill_target(desired: Profile, measured: Profile) -> Profile:
    """An additive target: the desired profile where the surface lies below it, the measured
    surface elsewhere (it strikes new material off at the desired height and cuts nothing)."""
    return Profile(desired.x_m, np.maximum(desired.z_m, measured.height_at(desired.x_m)))


class StartPass(py_trees.behaviour.Behaviour):
    """Writes a new ``PASS_PLAN`` over the desired profile. SUCCESS.

    ``target(desired, measured)`` gives the profile the tool's edge tracks in this pass; the pass
    starts ``run_in_m`` (m) before the start of ``span(desired)`` (the whole profile by default)
    and ends ``run_out_m`` (m) past its end
    (the target held level there), within ``[x_min_m, x_max_m]`` (m, where the plate stays clear
    of the box walls); the plate holds the yaw ``yaw_rad`` (rad, ``ToolPose.psi_rad``) through it.
    """

    def __init__(
        self,
        line_y_m: float,
        target: TargetRule = desired_target,
        run_in_m: float = 0.0,
        run_out_m: float = 0.0,
        x_min_m: float = -float("inf"),
        x_max_m: float = float("inf"),
        yaw_rad: float = 0.0,
        span: SpanRule = whole_profile,
        name: str = "start pass",
    ) -> None:
        super().__init__(name)
        self.line_y_m = line_y_m
        self.target = target
        self.run_in_m = run_in_m
        self.run_out_m = run_out_m
        self.x_min_m = x_min_m
        self.x_max_m = x_max_m
        self.yaw_rad = yaw_rad
        self.span = span
        self.board = BoardAccess(
            name, read=(wm.TARGET_PROFILE, wm.MEASURED_PROFILE, wm.TASK_STATE), write=(keys.PASS_PLAN,)
        )

    def update(self) -> Status:
        desired = self.board.get(wm.TARGET_PROFILE)
        iteration = self.board.get_or(wm.TASK_STATE, TaskState()).iteration + 1
        target = self.target(desired, self.board.get(wm.MEASURED_PROFILE))
        first, last = self.span(desired)
        x_start = max(first - self.run_in_m, self.x_min_m)
        x_end = min(last + self.run_out_m, self.x_max_m)
        plan = keys.PassPlan(iteration, x_start, x_end, self.line_y_m, target, self.yaw_rad)
        self.board.set(keys.PASS_PLAN, plan)
        return Status.SUCCESS


#: A pass whose tool has not advanced this far along x (m) ...
STALL_ADVANCE_M = 0.001
#: ... in this long on the clock (s) has stalled: the arm is held (a joint at its torque limit in a
#: heap it cannot push, or a pose it cannot take) and would push there for ever; the pass ends.
STALL_TIME_S = 10.0


class PassComplete(py_trees.behaviour.Behaviour):
    """SUCCESS once the measured p_control is at or beyond the pass end, or once it has stalled
    (advanced less than :data:`STALL_ADVANCE_M` in :data:`STALL_TIME_S`, saying where in its
    feedback); else FAILURE."""

    def __init__(self, name: str = "pass complete?") -> None:
        super().__init__(name)
        self.board = BoardAccess(name, read=(keys.PASS_PLAN, keys.TOOL_STATE))
        self._plan: keys.PassPlan | None = None
        self._mark = (0.0, -float("inf"))  # (t_s, x_m) of the last advance

    def update(self) -> Status:
        state, plan = self.board.get(keys.TOOL_STATE), self.board.get(keys.PASS_PLAN)
        x = state.pose.x_m
        if x >= plan.x_end_m:
            return Status.SUCCESS
        if plan is not self._plan:
            self._plan, self._mark = plan, (state.t_s, x)
        if x - self._mark[1] >= STALL_ADVANCE_M:
            self._mark = (state.t_s, x)
        elif state.t_s - self._mark[0] >= STALL_TIME_S:
            self.feedback_message = f"stalled at x = {x:.3f} m: no advance in {STALL_TIME_S:.0f} s"
            return Status.SUCCESS
        return Status.FAILURE
