"""The clear_accumulation recovery's description: parameters and trigger (issue 16; paper Sec. V-B,
Fig. 8a-b).

Grading a valley pushes the accumulated pile onto the next hill; the plate rides over it instead of
cutting it, and the pile stays there, moving the hill's crest forward. The next full pass meets the
same pile at the same place with the same rules, rides it again, and the loop stalls on it (the
paper's Experiment 2). ``clear_accumulation`` removes it the way a worker would: a short pass that
starts a little before the shifted pile, on the ground the plate can cut, and takes the pile at
the cutting angle wherever material lies above the working target (Algorithm 1 with no finishing
band, theta still bounded by theta_min and theta_max) and at a reduced, fixed progress speed, so the
insertion rule has time to hold the edge down; it carries the pile to the profile's end as a
grading pass does.

Trigger: an accumulation shift the monitor reported after the last iteration of a working skill
(not after a clearing pass of its own, which would chase its own piles), within a plate length of
a hill of the desired profile; the largest first. Once per stretch.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from skillgrade.behaviours.monitors.accumulation_shift import hill_peaks
from skillgrade.skills.base import RecoveryRole, SkillDescription, Stretch, StrictModel, WorldSnapshot
from skillgrade.skills.conditions import PE_ABOVE_OBJECTIVE
from skillgrade.skills.grading.description import EXCESS_LEFT
from skillgrade.units import Length, Speed


class ClearAccumulationParams(StrictModel):
    """Where the clearing pass starts and how fast it goes; its other rules are the task's own."""

    lead: Length = Field(0.05, ge=0, description="the pass starts this far before the shifted pile (m)")
    speed: Speed = Field(
        0.01, gt=0,
        description="fixed progress speed of the clearing pass (m/s); default Table I's second band, "
                    "a third of its full speed",
    )


def shifted_piles_on_hills(world: WorldSnapshot) -> list[Stretch]:
    """The accumulation shifts of the last iteration near a desired hill, largest first (m)."""
    if not world.history or world.history[-1].skill == "clear_accumulation":
        return []
    desired = world.task_desired if world.task_desired is not None else world.desired
    peaks = desired.x_m[hill_peaks(desired)]
    reach = float(world.plan.tool.get("length_m", 0.1)) if world.plan is not None else 0.1
    found = []
    for event in world.events:
        if event.kind != "accumulation_shift" or event.iteration != world.iteration:
            continue
        a, b = event.x_range_m
        gap = np.maximum(np.maximum(a - peaks, peaks - b), 0.0)
        if peaks.size and gap.min() <= reach:
            hill = float(peaks[np.argmin(gap)])
            found.append((event.magnitude, Stretch(
                (a, b), f"accumulation shift in iteration {event.iteration}, {event.magnitude * 1e3:.1f} mm "
                        f"left on the hill at {hill:.3f} m")))
    return [stretch for _, stretch in sorted(found, key=lambda item: -item[0])]


CLEAR_ACCUMULATION = SkillDescription(
    name="clear_accumulation",
    summary="A pass from just before a shifted pile, at the cutting angle and reduced speed, that removes it",
    params=ClearAccumulationParams,
    implementation="skillgrade.skills.clear_accumulation.tree:build_clear_accumulation",
    removes_only=True,
    preconditions=(PE_ABOVE_OBJECTIVE, EXCESS_LEFT),
    recovery=RecoveryRole(find=shifted_piles_on_hills, moves_robot=True, attempts=1, priority=1),
)
