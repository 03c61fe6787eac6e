"""The retarget recovery's description: parameters and trigger (issue 16; paper Sec. VII: "adapt
the task's objectives to the material's limits").

A face of the desired profile steeper than the declared material holds cannot be graded: every
pass that cuts it to the desired line is followed by a collapse to the material's limit (Fig. 8c),
and the loop stalls. The feasibility plan (:mod:`skillgrade.planning`) finds those faces from the
task's declarations before any motion. ``retarget`` makes the working target, on each of them, the
stable profile the plan gives there (the profile the material holds closest to the desired one);
the skills then grade to it, and PE is reported against both the desired profile and the working
target. It is announced on the terminal and in the summary's ``recoveries``, never silent.

Trigger: a face of the plan's material stretches that has not been retargeted yet; with
``confirm_by_collapse`` only once the monitors have also seen a collapse there. It never fires on
a stretch the declared material holds: those are not in the plan's material stretches, whatever
the monitors report there (a collapse on a face the material holds has another cause, such as the
pile at the pass end flowing back, which ``cast_aside`` answers).
"""

from __future__ import annotations

import math

from pydantic import Field

from skillgrade.skills.base import Precondition, RecoveryRole, SkillDescription, Stretch, StrictModel, WorldSnapshot


class RetargetParams(StrictModel):
    """When the working target may change."""

    confirm_by_collapse: bool = Field(
        False,
        description="retarget a face only once the collapse monitor has seen a collapse on it; default: "
                    "the plan, made from the declared material before any motion, suffices",
    )


def _overlaps(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return a[0] <= b[1] and b[0] <= a[1]


def infeasible_faces(world: WorldSnapshot) -> list[Stretch]:
    """The plan's faces the declared material does not hold, each with why (m)."""
    plan, params = world.plan, world.params
    stretches = []
    for face in plan.material_stretches if plan is not None else ():
        span = (face.x_start_m, face.x_end_m)
        seen = [e for e in world.events if e.kind == "collapse" and _overlaps(e.x_range_m, span)]
        if params.confirm_by_collapse and not seen:
            continue
        reason = (f"plan: face {face.height_m * 1e3:.0f} mm high at {math.degrees(face.slope_rad):.0f} deg, "
                  f"steeper than the {math.degrees(face.limit_rad):.0f} deg the declared material holds"
                  + (f"; collapse seen there in iteration {seen[-1].iteration}" if seen else ""))
        stretches.append(Stretch(span, reason))
    return stretches


def _has_plan(world: WorldSnapshot) -> str | None:
    return None if world.plan is not None else "no feasibility plan in the world model"


RETARGET = SkillDescription(
    name="retarget",
    summary="Grade to the profile the declared material holds where the desired one is steeper",
    params=RetargetParams,
    implementation="skillgrade.skills.retarget.tree:build_retarget",
    preconditions=(Precondition("plan_known", "the feasibility plan is in the world model", _has_plan),),
    recovery=RecoveryRole(find=infeasible_faces, moves_robot=False, attempts=1, priority=0,
                          needs_pass_rules=False),
)
