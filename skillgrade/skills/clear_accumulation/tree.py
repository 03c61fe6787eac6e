"""The clear_accumulation recovery's subtree: a grading pass from just before the shifted pile."""

from __future__ import annotations

import py_trees

from skillgrade.behaviours.grading_pass import desired_target
from skillgrade.skills.clear_accumulation.description import ClearAccumulationParams
from skillgrade.skills.context import SkillContext
from skillgrade.skills.grading.tree import build_pass
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile


class FromTheStretch:
    """The clearing pass's span (m): from the start of the stretch in ``RECOVERY`` to the profile's end."""

    def __init__(self) -> None:
        self.board = BoardAccess("clearing span", read=(wm.RECOVERY,))

    def __call__(self, desired: Profile) -> tuple[float, float]:
        start = self.board.get(wm.RECOVERY)[0].x_range_m[0]
        return max(start, float(desired.x_m[0])), float(desired.x_m[-1])


def build_clear_accumulation(params: ClearAccumulationParams, ctx: SkillContext) -> py_trees.behaviour.Behaviour:
    """The task's pass rules with the cutting angle wherever material is left (no finishing band),
    a fixed ``params.speed``, square, starting ``params.lead`` before the shifted pile."""
    if ctx.pass_params is None:
        raise ValueError("clear_accumulation needs a task skill with insertion, angle and speed rules (grading)")
    base = ctx.pass_params
    rules = base.model_copy(update={
        "angle": base.angle.model_copy(update={"mode": "adaptive", "dz_threshold": 0.0}),
        "speed": base.speed.model_copy(update={"mode": "fixed", "fixed_speed": params.speed}),
        "run_in": params.lead,
        "yaw": 0.0,
    })
    return build_pass(rules, ctx, desired_target, name="clear accumulation", span=FromTheStretch())
