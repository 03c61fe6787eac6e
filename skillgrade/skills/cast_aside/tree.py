"""The cast_aside recovery's subtree: a grading pass of the task's rules with the plate yawed."""

from __future__ import annotations

import py_trees

from skillgrade.behaviours.grading_pass import desired_target
from skillgrade.skills.cast_aside.description import CastAsideParams
from skillgrade.skills.context import SkillContext
from skillgrade.skills.grading.tree import build_pass


def build_cast_aside(params: CastAsideParams, ctx: SkillContext) -> py_trees.behaviour.Behaviour:
    """One pass over the whole profile to the working target, the plate at ``params``' yaw and held
    at the task's cutting angle, that ends at the profile's end: what it has not cast aside by then
    it leaves there for the square passes, instead of driving a yawed pile into the heap at the
    wall. The angle is held because setup checks the yawed plate's reach at the task's angles only:
    the adaptive rule's theta_min falls below them (19 deg on the default task near its end, where
    the arm could not hold the yawed plate and stopped)."""
    if ctx.pass_params is None:
        raise ValueError("cast_aside needs a task skill with insertion, angle and speed rules (grading)")
    base = ctx.pass_params
    angle = base.angle if base.angle.mode == "fixed" else base.angle.model_copy(
        update={"mode": "fixed", "fixed_angle": base.angle.cutting_angle})
    rules = base.model_copy(update={**params.side_cast_fields(), "run_out": 0.0, "angle": angle})
    return build_pass(rules, ctx, desired_target, name="cast aside")
