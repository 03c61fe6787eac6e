"""What a skill is: its description, kept apart from its implementation (as in SkiROS2).

A skill is something the robot can do to the material in one iteration of the observe-assess-
iterate loop (paper Fig. 2): grading (Sec. IV-A), and later smoothing, plastering or a user's own.
Its :class:`SkillDescription` says, without importing any behaviour code:

- ``name``: the key under which a task file configures it (``skills: [{grading: {...}}]``);
- ``params``: the pydantic model of its parameter block, which validates that block in the task
  file (unknown keys refused, human units converted to SI);
- ``preconditions``: checks on the world model that must hold before the skill may run, e.g.
  grading's Assumption 1; they run before the robot moves;
- ``implementation``: the ``"module:function"`` that builds the skill's py_trees subtree from its
  parameters and a :class:`~skillgrade.skills.context.SkillContext`, imported only when a tree is
  built;
- ``force_limit_n``: which parameter is the force limit its violations are counted against (Table
  II), if it has one;
- ``tool_angles_rad``: the plate angles it works at (rad), whose reachability along the whole
  profile is checked before any motion;
- ``tool_yaw_rad``: the plate's yaw through its passes (rad, ``ToolPose.psi_rad``; 0 = square to
  the travel direction), at which those angles are checked;
- ``removes_only``: it can only remove material, so a task whose skills all remove only needs the
  paper's Assumption 1 (initial material at or above the desired profile everywhere);
- ``adds_only``: it can only add material (plastering), so a task whose skills all add only needs
  the mirror of Assumption 1 (no material above the desired profile);
- ``needs_dispenser``: it releases material from the tool, so the task's tool must declare a
  dispenser (:mod:`skillgrade.robot.dispenser`);
- ``progress_metric``: what an iteration of it must improve to count as progress, ``pe`` (by the
  task's dPE_min, paper Sec. IV-B) or ``ra`` (by its minimum Ra progress); a skill whose iteration
  made no progress is not selected again;
- ``recovery``: set for a *recovery* skill (issue 16; the paper's future work, Sec. VI-VII: detect
  an emergent effect, trigger a recovering action, adapt the objectives to the material's
  limits). Its :class:`RecoveryRole` finds the stretches where it is called for, from the
  monitors' events and the feasibility plan in the :class:`WorldSnapshot`; a task lists its
  recoveries under ``recovery``, not ``skills``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict

from skillgrade.world_model.profile import Profile

if TYPE_CHECKING:
    from skillgrade.planning.plan import FeasibilityPlan
    from skillgrade.world_model.blackboard import IterationRecord, RecoveryRecord
    from skillgrade.world_model.events import EmergenceEvent


class StrictModel(BaseModel):
    """Base of every task-file model: unknown keys are errors and values are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


@dataclass(frozen=True)
class Objectives:
    """The task's objectives, for pre-conditions that depend on them (paper Sec. IV-B).

    Attributes:
        pe_m: PE objective (m).
        ra_m: Ra objective (m), if the task sets one.
        ra_window_m: averaging window of Ra, eq. (2) (m).
    """

    pe_m: float = 0.002
    ra_m: float | None = None
    ra_window_m: float = 0.01


@dataclass(frozen=True)
class WorldSnapshot:
    """What a pre-condition may look at.

    Attributes:
        desired: the working target the skills grade to (m): the task's desired profile unless a
            recovery retargeted a stretch.
        measured: the profile at the last observation (m).
        params: the skill's parameters.
        objectives: the task's objectives.
        task_desired: the task's own desired profile (m); None means ``desired``.
        plan: the task's feasibility plan, if the tree has one.
        events: every emergence event the monitors reported, in order.
        history: the record of every completed iteration, in order.
        recoveries: every recovery started so far, in order.
        iteration: iterations completed so far.
    """

    desired: Profile
    measured: Profile
    params: BaseModel
    objectives: Objectives = Objectives()
    task_desired: Profile | None = None
    plan: FeasibilityPlan | None = None
    events: tuple[EmergenceEvent, ...] = ()
    history: tuple[IterationRecord, ...] = ()
    recoveries: tuple[RecoveryRecord, ...] = ()
    iteration: int = 0


@dataclass(frozen=True)
class Stretch:
    """Where along the grading line a recovery is called for, and why.

    Attributes:
        x_range_m: the stretch (m), low end first.
        reason: the evidence, in words (which events, which part of the plan).
    """

    x_range_m: tuple[float, float]
    reason: str


@dataclass(frozen=True)
class RecoveryRole:
    """What makes a skill a recovery (issue 16).

    Attributes:
        find: the stretches where it is called for in a world snapshot, most urgent first; a
            recovery's trigger, beside its ordinary pre-conditions.
        moves_robot: False for a recovery that only changes the working target (``retarget``):
            the tree applies it before selecting the iteration's skill, which then works to the
            new target, so it costs no iteration of its own. True for one that is a pass of its
            own, selected in place of the task's skills.
        attempts: how often it may be started on one stretch (a stretch overlapping one it was
            started on counts as the same).
        priority: where it stands in the default order of a task's recoveries (lowest first).
        needs_pass_rules: its action is a pass with the rules of the task's first skill that has
            insertion, angle and speed rules (``SkillContext.pass_params``); a task without such a
            skill is not offered it.
    """

    find: Callable[[WorldSnapshot], list[Stretch]]
    moves_robot: bool = True
    attempts: int = 1
    priority: int = 100
    needs_pass_rules: bool = True


@dataclass(frozen=True)
class Precondition:
    """A named check that must hold before a skill runs.

    Attributes:
        name: short identifier, e.g. ``material_above_desired``.
        doc: what it requires and why (cite the paper).
        check: returns None when the condition holds, else the reason it does not.
    """

    name: str
    doc: str
    check: Callable[[WorldSnapshot], str | None]


@dataclass(frozen=True)
class SkillDescription:
    """A skill's name, parameter model, pre-conditions and the path of its subtree builder."""

    name: str
    summary: str
    params: type[BaseModel]
    implementation: str
    preconditions: tuple[Precondition, ...] = field(default_factory=tuple)
    force_limit_n: Callable[[BaseModel], float] | None = None
    tool_angles_rad: Callable[[BaseModel], tuple[float, ...]] = lambda params: ()
    tool_yaw_rad: Callable[[BaseModel], float] = lambda params: 0.0
    removes_only: bool = False
    adds_only: bool = False
    needs_dispenser: bool = False
    progress_metric: Literal["pe", "ra"] = "pe"
    recovery: RecoveryRole | None = None

    def __post_init__(self) -> None:
        if not self.name.isidentifier():
            raise ValueError(f"skill name {self.name!r} must be an identifier")
        module, _, function = self.implementation.partition(":")
        if not module or not function:
            raise ValueError(f"implementation {self.implementation!r} must read 'module:function'")
        if self.removes_only and self.adds_only:
            raise ValueError(f"skill {self.name!r} cannot both remove only and add only")

    def unmet_preconditions(self, world: WorldSnapshot) -> list[str]:
        """The reasons of every pre-condition that does not hold in ``world``; empty if all hold."""
        reasons = []
        for condition in self.preconditions:
            reason = condition.check(world)
            if reason is not None:
                reasons.append(f"{condition.name}: {reason}")
        return reasons

    def tool_attitudes_rad(self, params: BaseModel) -> tuple[tuple[float, float], ...]:
        """The ``(theta, psi)`` (rad) pairs of plate angle and yaw it works at with ``params``."""
        yaw = self.tool_yaw_rad(params)
        return tuple((theta, yaw) for theta in self.tool_angles_rad(params))

    def builder(self) -> Callable[..., Any]:
        """Import and return the function that builds this skill's subtree."""
        module, _, function = self.implementation.partition(":")
        return getattr(importlib.import_module(module), function)
