"""Reachability of a grading path, checked before any motion (issue 4, item 2; issue 15, item 2).

The setup of the task tree refuses a task whose path the arm cannot follow. :func:`check_reachable`
solves the IK (:class:`~skillgrade.robot.ik.DlsIk`) for every tool pose of the path in order, each
warm-started from its predecessor so that the configurations form one continuous motion, falling
back to the home posture where the warm start fails. Poses that do not converge within the
position and rotation tolerances (out of reach, or only reachable past a joint limit) are grouped
into contiguous stretches reported by their x range (m).

Each pose carries its full orientation, the yaw ``psi_rad`` about the vertical included
(``world_model.tool``; side-casting, issue 15): a pass at yaw psi is checked with its poses at that
yaw (:func:`poses_along_x` with ``psi_rad``), so a yaw the arm cannot hold along the path is refused
here, before any motion. The refusal names, for each stretch, the pose the IK misses most, its yaw,
the residual (mm, deg) and the joints it left at their position limits: the usual reason a yaw
cannot be held (on the Gen3 at the default placement, the shoulder, joint 2, for a plate turned
far towards +y at a steep angle: ``tests/robot/test_reachability.py``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from skillgrade.robot.ik import DlsIk, IkResult
from skillgrade.robot.models import ArmModel
from skillgrade.world_model.tool import ToolPose

#: A bounded joint within this distance (rad) of the band the IK keeps clear of its limits
#: (``DlsIk.limit_margin_rad``) counts as at its limit.
AT_LIMIT_RAD = 0.01


@dataclass(frozen=True)
class PoseShortfall:
    """The pose of an unreachable stretch that the IK misses most, and why.

    Attributes:
        pose: the tool pose (box frame, m and rad; its yaw ``psi_rad`` included).
        position_error_m: remaining distance of ``p_control`` from the pose (m).
        rotation_error_rad: remaining orientation error (rad).
        joints_at_limit: ``(name, angle_rad, limit_rad)`` of each bounded joint the IK left at its
            position limit (signed: the limit it is at).
    """

    pose: ToolPose
    position_error_m: float
    rotation_error_rad: float
    joints_at_limit: tuple[tuple[str, float, float], ...]

    def describe(self) -> str:
        """Where, by how much and why, in one clause."""
        p = self.pose
        where = (
            f"at x {p.x_m:.3f} m (z {p.z_m:.3f} m, theta {math.degrees(p.theta_rad):.0f} deg,"
            f" yaw {math.degrees(p.psi_rad):.0f} deg)"
        )
        short = (
            f"the IK stops {self.position_error_m * 1e3:.1f} mm and"
            f" {math.degrees(self.rotation_error_rad):.1f} deg short"
        )
        if self.joints_at_limit:
            why = ", ".join(
                f"{name} at its limit ({angle:.3f} rad, limit {limit:.2f})"
                for name, angle, limit in self.joints_at_limit
            )
        else:
            why = "no joint at its limit (out of reach)"
        return f"{where} {short}, {why}"


@dataclass(frozen=True)
class ReachabilityReport:
    """Result of :func:`check_reachable`.

    Attributes:
        reachable: True iff every pose was reached.
        unreachable_x_ranges_m: ``(x_first, x_last)`` (m) of each contiguous unreachable stretch.
        max_position_error_m: largest remaining IK position error over the path (m).
        configurations: IK configuration per pose (the best found where unreachable).
        shortfalls: per unreachable stretch, the pose missed most and why.
    """

    reachable: bool
    unreachable_x_ranges_m: list[tuple[float, float]]
    max_position_error_m: float
    configurations: list[np.ndarray] = field(repr=False)
    shortfalls: list[PoseShortfall] = field(default_factory=list)

    def describe(self) -> str:
        """One line for logs and refusal messages: the stretches, their yaws and why."""
        if self.reachable:
            return "path reachable"
        spans = ", ".join(f"x {a:.3f}-{b:.3f} m" for a, b in self.unreachable_x_ranges_m)
        text = f"path unreachable over {spans}"
        if not self.shortfalls:
            return text
        yaws = sorted({round(math.degrees(s.pose.psi_rad)) for s in self.shortfalls})
        yaw = f"{yaws[0]} deg" if len(yaws) == 1 else f"{yaws[0]} to {yaws[-1]} deg"
        return f"{text} at yaw {yaw}: " + "; ".join(s.describe() for s in self.shortfalls)


def check_reachable(
    arm: ArmModel,
    path: Sequence[ToolPose],
    ik: DlsIk | None = None,
    q_start: np.ndarray | None = None,
    tolerance_m: float = 1e-3,
    tolerance_rad: float = 1e-2,
) -> ReachabilityReport:
    """Whether the arm reaches every pose of ``path`` (box frame), and where it does not.

    Args:
        arm: the arm model.
        path: tool poses in travel order (e.g. along x every 1 cm, at the planned z, theta and the
            pass's yaw ``psi_rad``: :func:`poses_along_x`). Every coordinate of a pose is checked,
            its yaw included: a yaw the arm cannot hold is refused with the stretch it fails on.
        ik: solver to use; a default :class:`DlsIk` if None.
        q_start: seed of the first pose; the arm's home posture if None.
        tolerance_m, tolerance_rad: admissible IK residual (m, rad).
    """
    if len(path) == 0:
        raise ValueError("path is empty")
    ik = ik or DlsIk(arm)
    seed = ik.home_q if q_start is None else q_start
    ok = np.zeros(len(path), dtype=bool)
    results: list[IkResult] = []
    for i, pose in enumerate(path):
        result = ik.solve(pose, q0=seed, tolerance_m=tolerance_m, tolerance_rad=tolerance_rad)
        if not result.converged and seed is not ik.home_q:
            retry = ik.solve(
                pose, q0=ik.home_q, tolerance_m=tolerance_m, tolerance_rad=tolerance_rad
            )
            if retry.converged or retry.position_error_m < result.position_error_m:
                result = retry
        ok[i] = result.converged
        results.append(result)
        if result.converged:
            seed = result.q
    spans, shortfalls, start = [], [], None
    for i, good in enumerate(ok):
        if not good and start is None:
            start = i
        if start is not None and (good or i == len(path) - 1):
            end = i if not good else i - 1
            spans.append((path[start].x_m, path[end].x_m))
            worst = max(range(start, end + 1), key=lambda k: results[k].position_error_m)
            shortfalls.append(_shortfall(arm, ik, path[worst], results[worst]))
            start = None
    worst_m = max(r.position_error_m for r in results)
    return ReachabilityReport(
        bool(ok.all()), spans, worst_m, [r.q for r in results], shortfalls
    )


def _shortfall(arm: ArmModel, ik: DlsIk, pose: ToolPose, result: IkResult) -> PoseShortfall:
    """Why the IK missed ``pose``: its residual and the bounded joints left at their limits."""
    angles = arm.angles(result.q)
    lim = arm.limits
    near = ik.limit_margin_rad + AT_LIMIT_RAD
    at_limit = []
    for j in lim.bounded:
        a, lo, hi = float(angles[j]), float(lim.lower_rad[j]), float(lim.upper_rad[j])
        if hi - a <= near or a - lo <= near:
            at_limit.append((arm.model.names[int(j) + 1], a, hi if hi - a <= near else lo))
    return PoseShortfall(pose, result.position_error_m, result.rotation_error_rad, tuple(at_limit))


def poses_along_x(
    x_m: np.ndarray,
    z_m: np.ndarray | float,
    theta_rad: np.ndarray | float,
    y_m: float,
    psi_rad: np.ndarray | float = 0.0,
) -> list[ToolPose]:
    """Tool poses at positions ``x_m`` (m), heights ``z_m`` (m), angles ``theta_rad`` (rad) and
    yaws ``psi_rad`` (rad; one per pass, or one per pose; 0: the paper's square plate) on the line
    ``y = y_m`` (m)."""
    x = np.asarray(x_m, dtype=float)
    z = np.broadcast_to(np.asarray(z_m, dtype=float), x.shape)
    th = np.broadcast_to(np.asarray(theta_rad, dtype=float), x.shape)
    psi = np.broadcast_to(np.asarray(psi_rad, dtype=float), x.shape)
    return [
        ToolPose(float(a), y_m, float(b), float(c), float(d)) for a, b, c, d in zip(x, z, th, psi)
    ]
