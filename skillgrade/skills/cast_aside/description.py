"""The cast_aside recovery's description: parameters and trigger (issue 16).

A subtractive pass pushes what it cuts ahead of the plate and dumps it past the profile's end
(Sec. IV-B). Where the excess is larger than the room there, the dumped heap rises to its
repose slope and runs back onto the profile: the last stretch is never finished, whatever the
insertion and angle rules do. A worker would cast the excess aside. ``cast_aside`` is one pass of
the task's own rules (its first skill with insertion, angle and speed rules) with the plate yawed
(side-casting, :mod:`skillgrade.sim.side_cast` and :mod:`skillgrade.skills.side_cast`), so the pile
the plate carries slides off its trailing end into a windrow beside the track.

Trigger, on the whole profile (one stretch), most urgent first:

- *budget*: the excess now in the track, above the working target over the plate's width, is more
  than the feasibility plan's room ahead of the profile's end (the plan's budget, from the
  declared box and initial surface);
- *flow-back*: the collapse monitor saw material come back within the last plate length of the
  profile after the last pass: the heap at the pass end running back, which reaches no further
  than its own toe. A collapse that starts further back, or on a face the plan says the material
  cannot hold (which explains it), has another cause.

It runs once on the profile (:attr:`RecoveryRole.attempts`): a yawed plate sweeps only
``width cos(yaw)`` of the track and leaves a strip of its band uncut, which the next square pass
must take. Early, on the full excess, the cast outweighs that (Experiment 2, S2 profile 1: PE
26.2 mm after a cast first pass against 33.5 mm after a square one); late, on a profile nearly
graded, it does not (the same run with a second cast at iteration 3, on a flow-back: 10.9 mm before
it, 13.3 mm after).
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from skillgrade.skills.base import RecoveryRole, SkillDescription, Stretch, WorldSnapshot
from skillgrade.skills.conditions import PE_ABOVE_OBJECTIVE
from skillgrade.skills.grading.description import EXCESS_LEFT
from skillgrade.skills.side_cast import SideCastParams, pass_yaw_rad
from skillgrade.units import Angle

#: Default yaw of the casting pass (rad): a motor grader casts at 30-45 deg. Past the soil-tool
#: friction angle delta (20 deg for the presets) the carried pile slides along the plate, faster
#: the larger the yaw (:func:`skillgrade.sim.side_cast.side_flow_per_advance`), while the plate
#: sweeps only ``width cos(yaw)`` of the track; the law's share of a 55 cm level cut that leaves
#: the track at delta = 20 deg is 5 % at 35 deg, 13 % at 45 deg, 15 % at 50 deg and 12 % at 60 deg.
CAST_YAW_RAD = math.radians(45)


class CastAsideParams(SideCastParams):
    """The casting pass's yaw and side; its insertion, angle and speed rules are the task's own."""

    yaw: Angle = Field(CAST_YAW_RAD, gt=0, le=math.radians(60),
                       description="plate yaw of the casting pass (rad); default 45 deg")


def excess_in_track_m3(world: WorldSnapshot) -> float:
    """Volume (m^3) of the measured material above the working target over the plate's width."""
    x = world.desired.x_m
    above = np.clip(world.measured.height_at(x) - world.desired.z_m, 0.0, None)
    width = float(world.plan.tool.get("width_m", 0.0)) if world.plan is not None else 0.0
    return float(np.trapezoid(above, x)) * width


def casting_called_for(world: WorldSnapshot) -> list[Stretch]:
    """The whole profile, when the excess exceeds the room ahead or the end pile flowed back."""
    x = world.desired.x_m
    span = (float(x[0]), float(x[-1]))
    budget = None if world.plan is None else world.plan.budget
    excess = excess_in_track_m3(world)
    if budget is not None and excess > budget.room_ahead_m3:
        return [Stretch(span, f"the excess in the track, {excess * 1e6:.0f} cm^3, is more than the "
                              f"{budget.room_ahead_m3 * 1e6:.0f} cm^3 of room ahead of the profile's end (plan)")]
    length = float(world.plan.tool.get("length_m", 0.0)) if world.plan is not None else 0.0
    faces = [(f.x_start_m, f.x_end_m) for f in world.plan.material_stretches] if world.plan is not None else []
    back = [e for e in world.events if e.kind == "collapse" and e.iteration == world.iteration
            and e.x_range_m[0] >= span[1] - length
            and not any(a <= e.x_range_m[1] and e.x_range_m[0] <= b for a, b in faces)]
    if back:
        a, b = back[-1].x_range_m
        return [Stretch(span, f"material came back from the pile at the pass end: collapse at "
                              f"{a:.3f}-{b:.3f} m in iteration {back[-1].iteration}")]
    return []


CAST_ASIDE = SkillDescription(
    name="cast_aside",
    summary="One pass of the task's rules with the plate yawed, casting the excess beside the track",
    params=CastAsideParams,
    implementation="skillgrade.skills.cast_aside.tree:build_cast_aside",
    tool_yaw_rad=pass_yaw_rad,
    removes_only=True,
    preconditions=(PE_ABOVE_OBJECTIVE, EXCESS_LEFT),
    recovery=RecoveryRole(find=casting_called_for, moves_robot=True, attempts=1, priority=2),
)
