"""The grading skill's description: parameters and pre-conditions (paper Sec. III-IV).

Grading removes excess material along the whole profile in every iteration. It only removes, so a
task of grading alone needs Assumption 1 (the initial material at or above the desired profile),
which the task loader checks before anything moves; before each iteration, its guard asks that PE
is above its objective and that there is still material to remove.
"""

from __future__ import annotations

from skillgrade.skills.base import Precondition, SkillDescription, WorldSnapshot
from skillgrade.skills.conditions import PE_ABOVE_OBJECTIVE
from skillgrade.skills.grading.params import GradingParams
from skillgrade.skills.side_cast import pass_yaw_rad
from skillgrade.world_model.metrics import height_error

#: Excess below this (m) is within the camera's accuracy (DESIGN §4: ~1.5 mm): nothing to grade.
EXCESS_TOLERANCE_M = 0.002


def _excess_left(world: WorldSnapshot) -> str | None:
    excess = height_error(world.measured, world.desired)
    if excess.max() > EXCESS_TOLERANCE_M:
        return None
    return f"no material lies more than {EXCESS_TOLERANCE_M * 1e3:.0f} mm above the desired profile"


#: Some material lies above the working target: there is still something to grade.
EXCESS_LEFT = Precondition(
    name="excess_left",
    doc="some material lies above the desired profile (beyond the camera's accuracy)",
    check=_excess_left,
)


def _tool_angles(params: GradingParams) -> tuple[float, ...]:
    angle = params.angle
    if angle.mode == "fixed":
        return (angle.fixed_angle,)
    return (angle.cutting_angle, angle.max_angle)


GRADING = SkillDescription(
    name="grading",
    summary="Remove excess material along the profile with insertion, angle and speed adaptation",
    params=GradingParams,
    implementation="skillgrade.skills.grading.tree:build_grading",
    force_limit_n=lambda params: params.insertion.force_limit,
    tool_angles_rad=_tool_angles,
    tool_yaw_rad=pass_yaw_rad,
    removes_only=True,
    preconditions=(PE_ABOVE_OBJECTIVE, EXCESS_LEFT),
)
