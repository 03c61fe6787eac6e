"""Progress speed adaptation: discrete gain scheduling (paper Sec. IV-A.3, Table I).

Fast while the material is far above the objective, slow for the finishing passes, as a worker
does: the local error e = z_mes - z_des, with z_mes the world model's measured profile at the tool,
selects the progress speed from Table I (< 2 mm: 5 mm/s; 2-5 mm: 10; 5-10 mm: 20; > 10 mm: 30).
A negative error (material below the desired profile) takes the slowest band. z_mes is the measured
line (``MEASURED_LINE``, run-in and run-out included where the camera's map reaches); where it
holds no data the speed of the pass's last decision holds, and at a pass start the slowest band
(nothing known of the material yet), never a speed for a held end value. ``mode: fixed``
holds one speed (the paper's 5 mm/s and 3 cm/s comparisons, Table III).

Not in the paper, off by default: ``max_climb_rate`` caps the speed where the desired profile
just ahead is steep, so that the height the tool must follow moves no faster than its vertical
motion can (at 30 mm/s a 55 deg flank rises at 43 mm/s; the insertion rule's bound is 30 mm/s).
"""

from __future__ import annotations

import math

import numpy as np
import py_trees

from skillgrade.behaviours import keys
from skillgrade.behaviours.lookup import height_at, measured_height_at
from skillgrade.skills.grading.params import SpeedParams
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile


def scheduled_speed(error_m: float, params: SpeedParams) -> float:
    """Progress speed (m/s) for the local error ``error_m`` = z_mes - z_des (m)."""
    if params.mode == "fixed":
        return params.fixed_speed
    for band in params.table:
        if band.below is None or error_m < band.below:
            return band.speed
    raise AssertionError("the last band is open-ended")  # guaranteed by SpeedParams


def climb_limited_speed(speed_m_s: float, desired: Profile, x_m: float, params: SpeedParams) -> float:
    """``speed_m_s`` (m/s) capped so that, over ``params.climb_lookahead`` (m) ahead of ``x_m`` (m),
    the desired height moves under the advancing tool no faster than ``params.max_climb_rate``
    (m/s): the steepest desired segment there, |dz/dx| s, bounds the speed to rate / s."""
    xs = desired.x_m
    first = max(int(np.searchsorted(xs, x_m)) - 1, 0)
    stop = min(int(np.searchsorted(xs, x_m + params.climb_lookahead)) + 1, xs.size)
    rises = np.abs(np.diff(desired.z_m[first:stop]) / np.diff(xs[first:stop]))
    steepest = float(rises.max()) if rises.size else 0.0
    return speed_m_s if steepest == 0.0 else min(speed_m_s, params.max_climb_rate / steepest)


class SpeedRule(py_trees.behaviour.Behaviour):
    """Writes the progress speed for the tool's current position.

    Reads ``TOOL_STATE``, the measured line, the desired profile and ``PASS_PLAN`` (when there is
    one: a new plan starts a new pass with nothing decided); writes ``PROGRESS_SPEED``.
    Always SUCCESS: it only computes.
    """

    def __init__(self, params: SpeedParams, name: str = "speed rule") -> None:
        super().__init__(name)
        self.params = params
        self.board = BoardAccess(
            name,
            read=(keys.TOOL_STATE, wm.MEASURED_LINE, wm.TARGET_PROFILE, keys.PASS_PLAN),
            write=(keys.PROGRESS_SPEED,),
        )
        self._plan: keys.PassPlan | None = None
        self._speed: float | None = None

    def update(self) -> py_trees.common.Status:
        plan = self.board.get_or(keys.PASS_PLAN, None)
        if plan is not self._plan:
            self._plan, self._speed = plan, None
        x = self.board.get(keys.TOOL_STATE).pose.x_m
        z_mes = measured_height_at(self.board.get(wm.MEASURED_LINE), x)
        if z_mes is not None:
            speed = scheduled_speed(z_mes - height_at(self.board.get(wm.TARGET_PROFILE), x), self.params)
        elif self._speed is not None:
            speed = self._speed  # no data here: the last decision holds
        else:
            speed = scheduled_speed(-math.inf, self.params)  # nothing known yet: the slowest band
        self._speed = speed
        if self.params.max_climb_rate is not None:
            speed = climb_limited_speed(speed, self.board.get(wm.TARGET_PROFILE), x, self.params)
        self.board.set(keys.PROGRESS_SPEED, float(speed))
        return py_trees.common.Status.SUCCESS
