"""Whether the arm's links clear the material: the collision test behind theta_max (paper Fig. 4b).

The test is exact for the height map read as columns of material (each cell a box from the floor
to its height): a capsule touches a column iff the distance from its segment to the box is below
its radius; that distance is convex along the segment and is minimised by golden-section search
(a compiled kernel over the cells that a bounding test leaves). :func:`skillgrade.robot.
angle_bounds.theta_max` asks it at each candidate angle.

"Behind ``p_control``" is the material the plate has passed (paper Fig. 4b): behind the vertical
plane of its trailing edge, over which the mount and wrist lean back as the angle grows. For the
paper's plate that is ``x < x_control``; for a plate yawed by ``psi`` (``world_model.tool``: the edge
along ``(-sin psi, cos psi, 0)``, leaning back along ``-(cos psi, sin psi, 0)``) it is the half-plane
``(c - p_control) . (cos psi, sin psi) < 0`` of cell centres ``c``, which at ``psi = 0`` is the same
set of cells, tested in the same order.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from skillgrade.robot.models import ArmModel
from skillgrade.world_model.heightmap import HeightMap

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


class LinkClearance:
    """Collision test of an arm's capsules against the height map's material behind ``p_control``.

    Args:
        arm: the arm whose :attr:`~skillgrade.robot.models.ArmModel.capsules` are tested.
        height_map: measured surface (box frame, rows y ascending).
        margin_m: extra clearance required between capsules and material (m).
    """

    def __init__(self, arm: ArmModel, height_map: HeightMap, margin_m: float = 0.0) -> None:
        self.arm = arm
        self.height_map = height_map
        self.margin_m = margin_m
        grid = height_map.grid
        self._xc = grid.x_centres_m
        self._yc = grid.y_centres_m
        self._half = grid.cell_m / 2

    def touches(
        self, q: np.ndarray, behind_x_m: float, psi_rad: float = 0.0, through_y_m: float = 0.0
    ) -> bool:
        """Whether a capsule at ``q`` touches material in cells centred behind the plate's edge.

        Behind means x < ``behind_x_m`` (m) for the paper's plate (``psi_rad`` = 0); for a plate
        yawed by ``psi_rad`` (rad), behind the vertical plane through (``behind_x_m``,
        ``through_y_m``) (m, box frame: ``p_control``) along its edge (module docstring).
        """
        z = self.height_map.z_m
        yawed = psi_rad != 0.0
        hx, hy = (math.cos(psi_rad), math.sin(psi_rad)) if yawed else (1.0, 0.0)
        for capsule, placement in zip(self.arm.capsules, self.arm.capsule_placements(q)):
            axis = placement.rotation[:, 2] * capsule.half_length_m
            a = placement.translation - axis
            b = placement.translation + axis
            r = capsule.radius_m + self.margin_m
            if _segment_touches(
                a, b, r, behind_x_m, self._xc, self._yc, self._half, z,
                yawed, hx, hy, through_y_m,
            ):
                return True
        return False


@numba.njit(cache=True)
def _segment_touches(
    a: np.ndarray, b: np.ndarray, r: float, behind_x_m: float,
    xc: np.ndarray, yc: np.ndarray, half_cell: float, z: np.ndarray,
    yawed: bool, hx: float, hy: float, through_y_m: float,
) -> bool:
    """Whether the capsule of radius ``r`` (m) around segment ``a``-``b`` (box frame, m) touches a
    column of material (cell centres ``xc``, ``yc``, heights ``z``, m) centred at x < ``behind_x_m``,
    or, if ``yawed``, centred where ``(x - behind_x_m) hx + (y - through_y_m) hy < 0`` (m).

    Only the cells within the capsule's bounding box matter. Samples along the segment at most
    r/2 apart bound each cell's distance from both sides (it is 1-Lipschitz): most cells are
    decided by them, and only the undecided ones get the exact golden-section search. Compiled
    from the numpy version (issue 12), operation for operation."""
    lo0, lo1, lo2 = min(a[0], b[0]) - r, min(a[1], b[1]) - r, min(a[2], b[2]) - r
    hi0, hi1 = max(a[0], b[0]) + r, max(a[1], b[1]) + r
    below = math.inf if yawed else behind_x_m  # yawed: the half-plane test per cell below
    x_max = min(hi0, below)
    c0, c1 = _span(xc, half_cell, lo0, x_max, below)
    r0, r1 = _span(yc, half_cell, lo1, hi1, math.inf)
    if c0 > c1 or r0 > r1:
        return False
    d0, d1, d2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    n = max(2, math.ceil(2.0 * length / r) + 1)
    step = 1.0 / (n - 1)  # the samples t of np.linspace(0, 1, n): k * step, the last one 1
    margin = 0.5 * length / (n - 1)
    width = c1 - c0 + 1
    undecided = np.empty((r1 - r0 + 1) * width, np.int64)  # cells by their index in the block
    count = 0
    for iy in range(r0, r1 + 1):
        for ix in range(c0, c1 + 1):
            h = z[iy, ix]
            if h < lo2:
                continue
            if yawed and (xc[ix] - behind_x_m) * hx + (yc[iy] - through_y_m) * hy >= 0.0:
                continue  # ahead of the yawed edge
            centre = (xc[ix], yc[iy], 0.5 * h)
            half = (half_cell, half_cell, 0.5 * h)
            sampled = math.inf
            for k in range(n):
                t = 1.0 if k == n - 1 else k * step + 0.0
                sampled = min(sampled, _point_box_distance(a, d0, d1, d2, t, centre, half))
            if sampled < r:
                return True
            if sampled - margin < r:
                undecided[count] = (iy - r0) * width + (ix - c0)
                count += 1
    for i in range(count):
        iy, ix = r0 + undecided[i] // width, c0 + undecided[i] % width
        h = z[iy, ix]
        if _golden_distance(a, b, (xc[ix], yc[iy], 0.5 * h), (half_cell, half_cell, 0.5 * h)) < r:
            return True
    return False


@numba.njit(cache=True, inline="always")  # a helper: compiled into its callers
def _span(centres: np.ndarray, half_cell: float, lo: float, hi: float, below: float) -> tuple[int, int]:
    """First and last index of the cells (centres ascending, m) overlapping [lo, hi] with their
    centre below ``below`` (m); first > last if none."""
    first, last = 0, -1
    for i in range(centres.size):
        c = centres[i]
        if c + half_cell >= lo and c - half_cell <= hi and c < below:
            if last < first:
                first = i
            last = i
    return first, last


@numba.njit(cache=True)
def _point_box_distance(a, d0, d1, d2, t, centre, half) -> float:
    """Distance (m) from the point ``a + t d`` of a segment to an axis-aligned box."""
    g0 = max(abs(a[0] + t * d0 - centre[0]) - half[0], 0.0)
    g1 = max(abs(a[1] + t * d1 - centre[1]) - half[1], 0.0)
    g2 = max(abs(a[2] + t * d2 - centre[2]) - half[2], 0.0)
    return math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)


@numba.njit(cache=True)
def _golden_distance(a, b, centre, half) -> float:
    """Distance (m) from segment ``a``-``b`` to an axis-aligned box (``centre``, ``half`` sizes).

    The point-to-box distance is convex along the segment: golden-section search on t in [0, 1].
    """
    d0, d1, d2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    lo, hi = 0.0, 1.0
    t1 = hi - _GOLDEN * (hi - lo)
    t2 = lo + _GOLDEN * (hi - lo)
    f1 = _point_box_distance(a, d0, d1, d2, t1, centre, half)
    f2 = _point_box_distance(a, d0, d1, d2, t2, centre, half)
    for _ in range(30):  # interval shrinks to 0.618^30 ~ 5e-7 of the segment
        if f1 < f2:
            hi = t2
        else:
            lo = t1
        t1 = hi - _GOLDEN * (hi - lo)
        t2 = lo + _GOLDEN * (hi - lo)
        f1 = _point_box_distance(a, d0, d1, d2, t1, centre, half)
        f2 = _point_box_distance(a, d0, d1, d2, t2, centre, half)
    ends = min(_point_box_distance(a, d0, d1, d2, 0.0, centre, half),
               _point_box_distance(a, d0, d1, d2, 1.0, centre, half))
    return min(min(f1, f2), ends)


def _segment_box_distance(
    a: np.ndarray, b: np.ndarray, centre: np.ndarray, half: np.ndarray
) -> np.ndarray:
    """Distance (m) from segment ``a``-``b`` to each axis-aligned box (rows of ``centre`` and
    ``half`` sizes, m)."""
    return np.array([_golden_distance(a, b, tuple(c), tuple(h)) for c, h in zip(centre, half)])
