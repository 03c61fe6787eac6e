"""Releasing material from the tool for additive work (issue 7: plastering).

A plasterer lays as much material as the stretch ahead lacks, and a little more for what is lost
at the sides, and strikes it off with the trowel. :class:`ReleaseRule` does that once per control
cycle: the deficit ``d = max(z_des - z_mes, 0)`` of the measured profile where the material lands,
just ahead of the plate's front edge, times the plate width and the progress speed gives the
volume rate that refills it, ``(1 + overfill) w d v`` (m^3/s). The plate, tracking the desired
profile there, spreads the heap and strikes it off; the heap it pushes on carries any surplus into
the next low stretch.

:class:`Reload` fills the tool before a pass and :class:`CloseFeeder` stops the release at its end.
"""

from __future__ import annotations

import math

import py_trees

from skillgrade.behaviours import keys
from skillgrade.robot.dispenser import MaterialDispenser
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry

Status = py_trees.common.Status


def deficit_at(desired: Profile, measured: Profile, x_m: float) -> float:
    """How far (m) the measured profile lies below the desired one at ``x_m`` (m); 0 above it and
    outside the desired profile's span (nothing is to be built there)."""
    if not desired.x_m[0] <= x_m <= desired.x_m[-1]:
        return 0.0
    return max(desired.height_at(x_m) - measured.height_at(x_m), 0.0)


class ReleaseRule(py_trees.behaviour.Behaviour):
    """Sets the dispenser's release rate for the deficit ahead of the plate. Always SUCCESS.

    Reads ``TOOL_STATE``, ``PROGRESS_SPEED`` and the desired and measured profiles; writes
    ``RELEASE_RATE`` (m^3/s) and commands the dispenser. Interrupted (the pass aborted), it closes
    the feeder: material must not keep falling from a tool that no longer spreads it.
    """

    def __init__(self, dispenser: MaterialDispenser, tool: ToolGeometry, overfill: float, name: str = "release rule") -> None:
        super().__init__(name)
        self.dispenser = dispenser
        self.tool = tool
        self.overfill = overfill
        self.board = BoardAccess(
            name,
            read=(keys.TOOL_STATE, keys.PROGRESS_SPEED, wm.TARGET_PROFILE, wm.MEASURED_PROFILE),
            write=(keys.RELEASE_RATE,),
        )

    def update(self) -> Status:
        pose = self.board.get(keys.TOOL_STATE).pose
        front_m = pose.x_m + self.tool.length_m * math.cos(pose.theta_rad)
        deficit = deficit_at(self.board.get(wm.TARGET_PROFILE), self.board.get(wm.MEASURED_PROFILE), front_m)
        rate = (1.0 + self.overfill) * self.tool.width_m * deficit * self.board.get(keys.PROGRESS_SPEED)
        self.dispenser.set_release_rate(rate)
        self.board.set(keys.RELEASE_RATE, rate)
        self.feedback_message = f"deficit {deficit * 1e3:.1f} mm -> {rate * 1e6:.1f} cm^3/s"
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID:
            self.dispenser.set_release_rate(0.0)


class Reload(py_trees.behaviour.Behaviour):
    """Tops the tool's load up to ``load_m3`` (m^3) from the supply, the feeder closed. SUCCESS."""

    def __init__(self, dispenser: MaterialDispenser, load_m3: float, name: str = "reload") -> None:
        super().__init__(name)
        self.dispenser = dispenser
        self.load_m3 = load_m3
        self.board = BoardAccess(name, write=(keys.RELEASE_RATE,))

    def update(self) -> Status:
        self.dispenser.set_release_rate(0.0)
        self.board.set(keys.RELEASE_RATE, 0.0)
        taken = self.dispenser.reload(max(self.load_m3 - self.dispenser.load_m3, 0.0))
        self.feedback_message = f"took {taken * 1e3:.2f} L, carrying {self.dispenser.load_m3 * 1e3:.2f} L"
        return Status.SUCCESS


class CloseFeeder(py_trees.behaviour.Behaviour):
    """Stops the release (rate 0). SUCCESS."""

    def __init__(self, dispenser: MaterialDispenser, name: str = "close feeder") -> None:
        super().__init__(name)
        self.dispenser = dispenser
        self.board = BoardAccess(name, write=(keys.RELEASE_RATE,))

    def update(self) -> Status:
        self.dispenser.set_release_rate(0.0)
        self.board.set(keys.RELEASE_RATE, 0.0)
        return Status.SUCCESS
