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
  made no progress is not selected again.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict

from skillgrade.world_model.profile import Profile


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
    """What a pre-condition may look at: the world model's profiles (m), the skill's parameters
    and the task's objectives."""

    desired: Profile
    measured: Profile
    params: BaseModel
    objectives: Objectives = Objectives()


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
