"""Compute_minmax_angle of Algorithm 1 for the grading pass (paper Fig. 4).

theta_min is exact at every control cycle: the plate rising forward from p_control (at the measured
height, or the desired height where the tool is below it) must clear the desired profile ahead
(robot.angle_bounds.theta_min). theta_max depends on the arm's
configuration against the measured material behind the tool, which only changes between
iterations (the camera refreshes the world model then), so it is tabulated along the line once
per pass (robot.angle_bounds.ThetaMaxTable) and read per cycle. By the time the tool is at x, the
material behind it in its track has been graded: the table is computed on the measured map with
the track lowered to the pass's target profile, while the material beside the track keeps its
measured height (the forearm passes over it).

Not in the paper, off by default: with an ``anticipation`` time the lower bound is also theta_min
where the tool will be that long ahead at the progress speed, because the plate turns in finite
time (Ruckig's angle limits take 0.41-0.62 s to turn it 5-15 deg from rest) and a plate still
turning up towards a rising flank cuts into it.
"""

from __future__ import annotations

import numpy as np

from skillgrade.behaviours import keys
from skillgrade.behaviours.lookup import height_at
from skillgrade.robot.angle_bounds import ThetaMaxTable, theta_min
from skillgrade.robot.ik import DlsIk
from skillgrade.robot.models import ArmModel
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.heightmap import HeightMap
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry

#: Spacing of the theta_max table along the line (m): a fraction of the tool length.
THETA_MAX_SPACING_M = 0.02


def graded_track(height_map: HeightMap, plan: keys.PassPlan, width_m: float) -> HeightMap:
    """``height_map`` with the tool's track (``width_m`` (m) wide on the pass line) over the pass's
    extent lowered to the pass target where it lies above it: what the tool leaves behind it."""
    grid = height_map.grid
    x = grid.x_centres_m
    span = (x >= plan.x_start_m) & (x <= plan.x_end_m)
    z = height_map.z_m.copy()
    rows = grid.rows_in_band(plan.y_m, width_m)
    z[rows, span] = np.minimum(z[rows, span], plan.target.height_at(x[span]))
    return HeightMap(grid, z)


class PassAngleBounds:
    """(theta_min, theta_max) for the tool's measured state, rebuilt for every pass plan."""

    def __init__(
        self, arm: ArmModel, ik: DlsIk, tool: ToolGeometry, cap_rad: float, anticipation_s: float | None = None
    ) -> None:
        self.arm = arm
        self.ik = ik
        self.tool = tool
        self.cap_rad = cap_rad
        self.anticipation_s = anticipation_s
        self.board = BoardAccess(
            "angle bounds", read=(wm.TARGET_PROFILE, wm.MEASURED_HEIGHT_MAP, keys.PASS_PLAN, keys.PROGRESS_SPEED)
        )
        self._plan: keys.PassPlan | None = None
        self._table: ThetaMaxTable | None = None

    def bounds(self, state: keys.ToolState) -> tuple[float, float]:
        plan = self.board.get(keys.PASS_PLAN)
        desired = self.board.get(wm.TARGET_PROFILE)
        if plan is not self._plan:
            self._plan = plan
            count = max(2, int(np.ceil((plan.x_end_m - plan.x_start_m) / THETA_MAX_SPACING_M)) + 1)
            path = plan.target.resampled(np.linspace(plan.x_start_m, plan.x_end_m, count))
            graded = graded_track(self.board.get(wm.MEASURED_HEIGHT_MAP), plan, self.tool.width_m)
            self._table = ThetaMaxTable.build(
                self.arm, graded, path, plan.y_m, self.cap_rad, ik=self.ik, psi_rad=plan.yaw_rad
            )
        pose = state.pose
        ahead_m = 0.0 if self.anticipation_s is None else self.board.get(keys.PROGRESS_SPEED) * self.anticipation_s
        low = anticipated_theta_min(desired, self.tool, pose.x_m, pose.z_m, ahead_m, plan.yaw_rad)
        return low, self._table.at(pose.x_m)


def anticipated_theta_min(
    desired: Profile, tool: ToolGeometry, x_m: float, z_m: float, ahead_m: float, psi_rad: float = 0.0
) -> float:
    """theta_min (rad) for p_control at (``x_m``, ``z_m``) (m) with the plate yawed by ``psi_rad``
    (rad), and where it will be ``ahead_m`` (m) further at the same height if that demands more (the
    larger of the two)."""
    low = _theta_min_at(desired, tool, x_m, z_m, psi_rad)
    return low if ahead_m <= 0 else max(low, _theta_min_at(desired, tool, x_m + ahead_m, z_m, psi_rad))


def _theta_min_at(desired: Profile, tool: ToolGeometry, x_m: float, z_m: float, psi_rad: float) -> float:
    # A tool a hair below the desired height must not read as a steep theta_min: the plate's
    # reference is the higher of the two.
    return theta_min(desired, x_m, tool, z_m=max(z_m, height_at(desired, x_m)), psi_rad=psi_rad)
