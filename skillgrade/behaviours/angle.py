"""Grading angle adaptation (paper Sec. IV-A.2, Algorithm 1, Fig. 4).

Algorithm 1, for the tool at p_control:

1. (theta_min, theta_max) <- Compute_minmax_angle(p_control): theta_min is the smallest angle at
   which the plate does not cut the desired profile ahead of it (Fig. 4a), theta_max the largest
   at which no robot link touches the material behind p_control (Fig. 4b), capped at the paper's
   60 deg;
2-6. if z_mes - z_des > dz_threshold: theta <- beta (45 deg, cutting) else theta <- theta_min
   (smoothing, the plate as parallel to the surface as the profile allows);
7. theta <- Bound_angle(theta_min, theta_max).

z_mes is the world model's measured line at the tool (``MEASURED_LINE``: the desired span and, where
the camera's map reaches, the run-in and run-out). Where it holds no data (beyond the map) the rule
does not read a held end value as material: the last decision of the pass (cutting or smoothing)
holds, and at a pass start it is cutting, the angle the plate approaches at, so that the plate is
not flattened onto material nobody measured. ``mode: fixed`` holds ``fixed_angle``
unbounded, as in the paper's 10 deg / 45 deg comparison (which is how 10 deg undercuts, Fig. 7b).
Where theta_min > theta_max no angle is safe; undercutting is worse than touching the material
with a link (Sec. III), so theta_min wins.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import py_trees

from skillgrade.behaviours import keys
from skillgrade.behaviours.lookup import height_at, measured_height_at
from skillgrade.skills.grading.params import AngleParams
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess


class AngleBounds(Protocol):
    """Compute_minmax_angle of Algorithm 1 line 1."""

    def bounds(self, state: keys.ToolState) -> tuple[float, float]:
        """(theta_min, theta_max) in rad for the tool in ``state``."""
        ...


def grading_angle(
    excess_m: float | None,
    theta_min_rad: float,
    theta_max_rad: float,
    params: AngleParams,
    held_cutting: bool = True,
) -> keys.AngleCommand:
    """Algorithm 1 lines 2-7 for the local excess ``excess_m`` = z_mes - z_des (m).

    ``excess_m`` None means no measured material at the tool: the decision ``held_cutting`` (the
    last one of the pass; cutting at its start) holds instead of lines 2-6."""
    if params.mode == "fixed":
        return keys.AngleCommand(params.fixed_angle, theta_min_rad, theta_max_rad, cutting=False)
    upper = min(theta_max_rad, params.max_angle)
    cutting = held_cutting if excess_m is None else excess_m > params.dz_threshold
    theta = params.cutting_angle if cutting else theta_min_rad
    theta = max(theta_min_rad, min(upper, theta))  # line 7; theta_min last: never undercut
    return keys.AngleCommand(float(theta), theta_min_rad, upper, cutting)


class AngleRule(py_trees.behaviour.Behaviour):
    """Writes the target tool angle for this control cycle.

    Reads ``TOOL_STATE``, the measured line, the desired profile and ``PASS_PLAN`` (when there is
    one: a new plan starts a new pass, whose first held decision is cutting); writes ``ANGLE``.
    Always SUCCESS. The bounds come from ``bounds`` (robot geometry and the measured height map).
    """

    def __init__(self, params: AngleParams, bounds: AngleBounds, name: str = "angle rule") -> None:
        super().__init__(name)
        self.params = params
        self.angle_bounds = bounds
        self.board = BoardAccess(
            name,
            read=(keys.TOOL_STATE, wm.MEASURED_LINE, wm.TARGET_PROFILE, keys.PASS_PLAN),
            write=(keys.ANGLE,),
        )
        self._plan: keys.PassPlan | None = None
        self._cutting = True

    def update(self) -> py_trees.common.Status:
        state = self.board.get(keys.TOOL_STATE)
        plan = self.board.get_or(keys.PASS_PLAN, None)
        if plan is not self._plan:  # a new pass: nothing decided yet, the plate arrives cutting
            self._plan, self._cutting = plan, True
        x = state.pose.x_m
        z_mes = measured_height_at(self.board.get(wm.MEASURED_LINE), x)
        excess = None if z_mes is None else float(z_mes - height_at(self.board.get(wm.TARGET_PROFILE), x))
        if self.params.mode == "fixed":
            theta_min, theta_max = 0.0, np.pi / 2
        else:
            theta_min, theta_max = self.angle_bounds.bounds(state)
        command = grading_angle(excess, theta_min, theta_max, self.params, held_cutting=self._cutting)
        self._cutting = command.cutting
        self.board.set(keys.ANGLE, command)
        return py_trees.common.Status.SUCCESS
