"""Insertion setpoint adaptation (paper Sec. IV-A.1, eq. 3-4, Fig. 3).

The tool height is regulated by a proportional law, eq. (3): v_z = k (z_setpoint - z_mes), with
z_mes the measured height of p_control. While the tool is above the desired height
(z_des < z_mes), eq. (4) blends the setpoint between holding (z_mes) and the desired height
(z_des) by the measured force: z_setpoint = z_mes + alpha (z_des - z_mes), with alpha from Fig. 3:

- F < ramp_start * F_lim (paper: F_lim / 2): alpha = 1, the tool tracks z_des;
- up to dead_zone_start * F_lim: alpha falls linearly to 0;
- in the dead zone, up to F_lim: alpha = 0, the tool holds its height;
- above F_lim (limit zone): eq. (4) is overridden and the tool moves up, away from the material.

Below the desired height (z_des >= z_mes) the setpoint is z_des, for rapid tracking upwards and no
undercut. ``mode: fixed`` is the paper's non-adaptive comparison: z_setpoint = z_des always. The
force is the robot's estimate, never the simulator's true force. z_des is the pass plan's target:
the desired profile when grading, a shallower one in finishing skills.
"""

from __future__ import annotations

import py_trees

from skillgrade.behaviours import keys
from skillgrade.behaviours.lookup import height_at
from skillgrade.skills.grading.params import InsertionParams
from skillgrade.world_model.blackboard import BoardAccess


#: Half the base (m) of the desired slope's central difference: under the grid's cell.
SLOPE_STEP_M = 1e-3


def alpha_of_force(force_n: float, params: InsertionParams) -> tuple[float, str]:
    """Fig. 3: the blend factor alpha and the zone name for the force magnitude ``force_n`` (N)."""
    limit = params.force_limit
    ramp_start, dead_start = params.ramp_start * limit, params.dead_zone_start * limit
    if force_n > limit:
        return 0.0, "limit"
    if force_n >= dead_start:
        return 0.0, "dead"
    if force_n >= ramp_start:
        return 1.0 - (force_n - ramp_start) / (dead_start - ramp_start), "ramp"
    return 1.0, "free"


def insertion_command(
    z_tool_m: float, z_desired_m: float, force_n: float, params: InsertionParams, desired_rate_m_s: float = 0.0
) -> keys.InsertionCommand:
    """Eq. (3)-(4) for the tool at ``z_tool_m`` (m) over desired height ``z_desired_m`` (m).

    ``desired_rate_m_s`` (m/s) is how fast the desired height moves under the advancing tool
    (progress speed times the desired slope); with ``params.feedforward`` it is added to eq. (3),
    weighted as the setpoint follows z_des (alpha; fully below the desired height)."""
    if params.mode == "fixed":
        alpha, zone = 1.0, "fixed"
    else:
        alpha, zone = alpha_of_force(force_n, params)
    if zone == "limit":
        return keys.InsertionCommand(z_tool_m, params.retreat_speed, 0.0, zone)
    setpoint = z_desired_m if z_desired_m >= z_tool_m else z_tool_m + alpha * (z_desired_m - z_tool_m)
    v_z = params.gain * (setpoint - z_tool_m)
    if params.feedforward:
        v_z += (1.0 if z_desired_m >= z_tool_m else alpha) * desired_rate_m_s
    v_z = max(-params.max_vertical_speed, min(params.max_vertical_speed, v_z))
    return keys.InsertionCommand(setpoint, v_z, alpha, zone)


class InsertionRule(py_trees.behaviour.Behaviour):
    """Writes the insertion command for this control cycle.

    Reads ``TOOL_STATE``, ``FORCE`` and the target of ``PASS_PLAN``; writes ``INSERTION``.
    Always SUCCESS.
    """

    def __init__(self, params: InsertionParams, name: str = "insertion rule") -> None:
        super().__init__(name)
        self.params = params
        self.board = BoardAccess(
            name, read=(keys.TOOL_STATE, keys.FORCE, keys.PASS_PLAN, keys.PROGRESS_SPEED), write=(keys.INSERTION,)
        )

    def update(self) -> py_trees.common.Status:
        pose = self.board.get(keys.TOOL_STATE).pose
        target = self.board.get(keys.PASS_PLAN).target
        x = pose.x_m
        z_des = height_at(target, x)
        force = self.board.get(keys.FORCE).magnitude_n
        rate = 0.0
        if self.params.feedforward:
            slope = (height_at(target, x + SLOPE_STEP_M) - height_at(target, x - SLOPE_STEP_M)) / (2 * SLOPE_STEP_M)
            rate = self.board.get(keys.PROGRESS_SPEED) * slope
        self.board.set(keys.INSERTION, insertion_command(pose.z_m, z_des, force, self.params, rate))
        return py_trees.common.Status.SUCCESS
