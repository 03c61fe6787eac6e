"""The plastering skill's description: parameters, pre-conditions and what it needs of the tool.

It only adds: the plate's edge tracks the higher of the desired profile and the measured surface,
so it strikes the new material off at the desired height and never cuts below what is there.
A task of plastering alone therefore needs the mirror of Assumption 1 (no excess to remove), which
the task loader checks; it needs a tool with a dispenser (``tool.dispenser``).
"""

from __future__ import annotations

from skillgrade.skills.base import Precondition, SkillDescription, WorldSnapshot
from skillgrade.skills.conditions import PE_ABOVE_OBJECTIVE
from skillgrade.skills.plastering.params import PlasteringParams
from skillgrade.skills.side_cast import pass_yaw_rad
from skillgrade.world_model.metrics import height_error


def _deficit_left(world: WorldSnapshot) -> str | None:
    deficit = -height_error(world.measured, world.desired)
    tolerance = world.params.deficit_tolerance
    if deficit.max() > tolerance:
        return None
    return f"no stretch lies more than {tolerance * 1e3:.1f} mm below the desired profile"


PLASTERING = SkillDescription(
    name="plastering",
    summary="Add material: release it from the tool ahead of the plate and strike it off at the desired profile",
    params=PlasteringParams,
    implementation="skillgrade.skills.plastering.tree:build_plastering",
    force_limit_n=lambda params: params.force_limit,
    tool_angles_rad=lambda params: (params.angle,),
    tool_yaw_rad=pass_yaw_rad,
    adds_only=True,
    needs_dispenser=True,
    preconditions=(
        PE_ABOVE_OBJECTIVE,
        Precondition("deficit_left", "some of the profile lies below the desired one beyond the tolerance", _deficit_left),
    ),
)
