"""The numpy theta_min that the compiled one replaced (issue 12): the reference it must equal, bit
for bit (same operations in the same order; numpy's arctan2 and arccos kept where they were)."""

from __future__ import annotations

import math

import numpy as np

from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry


def theta_min_reference(
    desired: Profile,
    x_m: float,
    tool: ToolGeometry,
    z_m: float | None = None,
    clearance_m: float = 0.0,
) -> float:
    """Smallest grading angle (rad, in [0, pi/2]) at which the plate does not cut ``desired`` ahead.

    Args:
        desired: the desired profile (box frame, m), piecewise linear between its samples.
        x_m: x of ``p_control`` (m).
        tool: plate geometry; its ``length_m`` L sets the footprint ``L cos(theta)``.
        z_m: height of ``p_control`` (m); the desired height at ``x_m`` if None (tool on target).
        clearance_m: extra height the plate must keep above the desired profile (m).

    Closed form, exact for a straight plate: a profile point p seen from p_control at polar angle
    phi_p and horizontal distance u_p lies above the plate line and over its footprint exactly when
    theta < phi_p and L cos(theta) >= u_p, so it demands theta >= min(phi_p, acos(u_p / L)).
    Along a straight profile segment phi and acos(u / L) are monotonic, so the largest demand is at
    a vertex or where the segment crosses the circle of radius L (where both terms are equal).
    """
    z0 = desired.height_at(x_m) if z_m is None else z_m
    length = tool.length_m
    xs, zs = desired.x_m, desired.z_m
    # the vertices ahead within reach, and the first one beyond (for the last segment)
    first = int(np.searchsorted(xs, x_m + _ON_P_CONTROL_M, side="right"))
    stop = min(int(np.searchsorted(xs, x_m + length, side="right")) + 1, xs.size)
    u = xs[first:stop] - x_m
    h = zs[first:stop] + (clearance_m - z0)
    best = _angle_demand(u, h, length)
    # crossings of the segments with the circle |p| = L: there the demand is the polar angle
    u = np.concatenate(([0.0], u))
    h = np.concatenate(([desired.height_at(x_m) + clearance_m - z0], h))
    outside = u * u + h * h > length * length
    for i in np.flatnonzero(outside[1:] != outside[:-1]):
        point = _circle_crossing(u[i], h[i], u[i + 1], h[i + 1], length)
        if point is not None and point[1] > 0 and point[0] > _ON_P_CONTROL_M:
            best = max(best, math.atan2(point[1], point[0]))
    return float(min(max(best, 0.0), math.pi / 2))


def _circle_crossing(ua: float, ha: float, ub: float, hb: float, radius: float) -> tuple[float, float] | None:
    """The point where segment a-b crosses the circle of ``radius`` around the origin, if it does."""
    du, dh = ub - ua, hb - ha
    qa = du * du + dh * dh
    if qa == 0.0:
        return None
    qb = 2.0 * (ua * du + ha * dh)
    qc = ua * ua + ha * ha - radius * radius
    disc = qb * qb - 4.0 * qa * qc
    if disc < 0.0:
        return None
    for t in ((-qb - math.sqrt(disc)) / (2 * qa), (-qb + math.sqrt(disc)) / (2 * qa)):
        if 0.0 <= t <= 1.0:
            return ua + t * du, ha + t * dh
    return None


#: A profile vertex closer than this (m) ahead of p_control is p_control's own point: its polar
#: angle is round-off.
_ON_P_CONTROL_M = 1e-9


def _angle_demand(u: np.ndarray, h: np.ndarray, length: float) -> float:
    """max over points (u, h) (m, relative to p_control) of min(phi, acos(u / L)); 0 if none."""
    relevant = (u > _ON_P_CONTROL_M) & (u <= length) & (h > 0)
    if not relevant.any():
        return 0.0
    u, h = u[relevant], h[relevant]
    return float(np.max(np.minimum(np.arctan2(h, u), np.arccos(np.minimum(u / length, 1.0)))))
