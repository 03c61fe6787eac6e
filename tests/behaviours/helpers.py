"""Tick-level test helpers: a prepared blackboard and one-tick execution of a behaviour."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import py_trees

from skillgrade.behaviours import keys
from skillgrade.robot.ik import DlsIk
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolPose

X = np.linspace(0.1, 0.7, 241)


def board_with(**values) -> BoardAccess:
    """A writer client that has set the given keys (names of ``keys``/``wm`` constants, lower case).
    A desired profile is also the working target unless one is given, as ``LoadWorldModel`` sets it."""
    if "desired_profile" in values:
        values.setdefault("target_profile", values["desired_profile"])
    table = {key.path.rsplit("/", 1)[1]: key for key in (*wm.ALL_KEYS, *keys.ALL_KEYS)}
    chosen = tuple(table[name] for name in values)
    board = BoardAccess("test fixture", write=chosen, read=chosen)
    for name, value in values.items():
        board.set(table[name], value)
    return board


def tool_state(x_m=0.3, z_m=0.1, theta_rad=0.5, t_s=0.0) -> keys.ToolState:
    return keys.ToolState(t_s, ToolPose(x_m, 0.33, z_m, theta_rad), np.zeros(7))


def flat(height_m: float) -> Profile:
    return Profile(X, np.full_like(X, height_m))


def tick(behaviour: py_trees.behaviour.Behaviour) -> py_trees.common.Status:
    behaviour.tick_once()
    return behaviour.status


class YawLimitedIk:
    """The real IK, except that poses yawed beyond ``limit_rad`` (rad) never converge, as for a
    wrist that cannot turn the plate that far; it records the yaw of every pose it is asked to
    solve (rad)."""

    def __init__(self, arm, limit_rad: float) -> None:
        self.ik = DlsIk(arm)
        self.home_q = self.ik.home_q
        self.limit_rad = limit_rad
        self.yaws: list[float] = []

    def solve(self, pose: ToolPose, **kwargs):
        self.yaws.append(pose.psi_rad)
        result = self.ik.solve(pose, **kwargs)
        return replace(result, converged=result.converged and abs(pose.psi_rad) <= self.limit_rad)

    def __getattr__(self, name):  # everything else (velocity_towards, ...) as the real IK
        return getattr(self.ik, name)
