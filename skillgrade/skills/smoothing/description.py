"""The smoothing skill's description: parameters and pre-conditions.

It removes only what lies above the desired profile (never below it, never more than
``max_depth`` below the measured surface), so a task of smoothing alone needs Assumption 1 like
grading; it is meant for the last iterations, once PE is within its band.
"""

from __future__ import annotations

from skillgrade.skills.base import Precondition, SkillDescription, WorldSnapshot
from skillgrade.skills.side_cast import pass_yaw_rad
from skillgrade.skills.smoothing.params import SmoothingParams
from skillgrade.world_model.metrics import profile_error, roughness


def _rough(world: WorldSnapshot) -> str | None:
    objective = world.objectives.ra_m
    if objective is None:
        return None
    ra = roughness(world.measured, world.objectives.ra_window_m)
    if ra > objective:
        return None
    return f"Ra {ra * 1e3:.3f} mm already meets the objective {objective * 1e3:.3f} mm"


def _within_pe_band(world: WorldSnapshot) -> str | None:
    pe = profile_error(world.measured, world.desired)
    if pe <= world.params.pe_band:
        return None
    return f"PE {pe * 1e3:.1f} mm is above the smoothing band of {world.params.pe_band * 1e3:.1f} mm"


SMOOTHING = SkillDescription(
    name="smoothing",
    summary="Finishing pass: plate nearly flat, shallow and slow, to lower Ra without raising PE",
    params=SmoothingParams,
    implementation="skillgrade.skills.smoothing.tree:build_smoothing",
    force_limit_n=lambda params: params.force_limit,
    tool_angles_rad=lambda params: (params.angle,),
    tool_yaw_rad=pass_yaw_rad,
    removes_only=True,
    progress_metric="ra",
    preconditions=(
        Precondition("within_pe_band", "the profile is already close to the desired one (PE band)", _within_pe_band),
        Precondition("ra_above_objective", "Ra is above the task's Ra objective, if it sets one", _rough),
    ),
)
