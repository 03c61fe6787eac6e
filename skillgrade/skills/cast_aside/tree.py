"""The cast_aside recovery's subtree: a grading pass of the task's rules with the plate yawed."""

from __future__ import annotations

import py_trees

from skillgrade.behaviours.grading_pass import desired_target
from skillgrade.skills.cast_aside.description import CastAsideParams
from skillgrade.skills.context import SkillContext
from skillgrade.skills.grading.tree import build_pass


def build_cast_aside(params: CastAsideParams, ctx: SkillContext) -> py_trees.behaviour.Behaviour:
    """One pass over the whole profile to the working target, the plate at ``params``' yaw, that
    ends at the profile's end: what it has not cast aside by then it leaves there for the square
    passes, instead of driving a yawed pile into the heap at the wall."""
    if ctx.pass_params is None:
        raise ValueError("cast_aside needs a task skill with insertion, angle and speed rules (grading)")
    rules = ctx.pass_params.model_copy(update={**params.side_cast_fields(), "run_out": 0.0})
    return build_pass(rules, ctx, desired_target, name="cast aside")
