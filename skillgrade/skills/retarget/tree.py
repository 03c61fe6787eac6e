"""The retarget recovery's subtree: one world-model change, no motion (issue 16)."""

from __future__ import annotations

import py_trees

from skillgrade.behaviours.recovery import AdoptWorkingTarget
from skillgrade.skills.context import SkillContext
from skillgrade.skills.retarget.description import RetargetParams


def build_retarget(params: RetargetParams, ctx: SkillContext) -> py_trees.behaviour.Behaviour:
    """The working target becomes the plan's stable profile on the stretches the guard chose."""
    return AdoptWorkingTarget("retarget: adopt the stable profile")
