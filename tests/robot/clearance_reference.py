"""The numpy link-clearance test that the compiled one replaced (issue 12): the reference its
decisions must equal."""

from __future__ import annotations

import math

import numpy as np

from skillgrade.robot.models import ArmModel
from skillgrade.world_model.heightmap import HeightMap

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


class LinkClearanceReference:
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

    def touches(self, q: np.ndarray, behind_x_m: float) -> bool:
        """Whether a capsule at ``q`` touches material in cells centred at x < ``behind_x_m``."""
        for capsule, placement in zip(self.arm.capsules, self.arm.capsule_placements(q)):
            axis = placement.rotation[:, 2] * capsule.half_length_m
            a = placement.translation - axis
            b = placement.translation + axis
            if self._segment_touches(a, b, capsule.radius_m + self.margin_m, behind_x_m):
                return True
        return False

    def _segment_touches(self, a: np.ndarray, b: np.ndarray, r: float, behind_x_m: float) -> bool:
        lo = np.minimum(a, b) - r
        hi = np.maximum(a, b) + r
        if lo[2] > self.height_map.z_m.max():
            return False
        x_max = min(hi[0], behind_x_m)
        xc, half = self._xc, self._half
        cols = np.flatnonzero((xc + half >= lo[0]) & (xc - half <= x_max) & (xc < behind_x_m))
        rows = np.flatnonzero((self._yc + self._half >= lo[1]) & (self._yc - self._half <= hi[1]))
        if cols.size == 0 or rows.size == 0:
            return False
        heights = self.height_map.z_m[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1]
        iy, ix = np.nonzero(heights >= lo[2])
        if iy.size == 0:
            return False
        h = heights[iy, ix]
        centre = np.column_stack((self._xc[cols[0] + ix], self._yc[rows[0] + iy], 0.5 * h))
        half = np.column_stack((np.full(h.size, self._half), np.full(h.size, self._half), 0.5 * h))
        # samples at most r/2 apart bound the distance from both sides (it is 1-Lipschitz):
        # decide most cells at once, search exactly only the undecided ones
        n = max(2, math.ceil(2.0 * float(np.linalg.norm(b - a)) / r) + 1)
        t = np.linspace(0.0, 1.0, n)
        points = a[None, :] + t[:, None] * (b - a)[None, :]
        gap = np.maximum(np.abs(points[None, :, :] - centre[:, None, :]) - half[:, None, :], 0.0)
        sampled = np.sqrt(np.einsum("ksj,ksj->ks", gap, gap)).min(axis=1)
        if sampled.min() < r:
            return True
        undecided = sampled - 0.5 * float(np.linalg.norm(b - a)) / (n - 1) < r
        if not undecided.any():
            return False
        distance = _segment_box_distance_reference(a, b, centre[undecided], half[undecided])
        return bool(distance.min() < r)


def _segment_box_distance_reference(
    a: np.ndarray, b: np.ndarray, centre: np.ndarray, half: np.ndarray
) -> np.ndarray:
    """Distance (m) from segment ``a``-``b`` to each axis-aligned box (``centre``, ``half`` sizes).

    The point-to-box distance is convex along the segment: golden-section search on t in [0, 1].
    """
    d = b - a

    def dist(t: np.ndarray) -> np.ndarray:
        p = a[None, :] + t[:, None] * d[None, :]
        gap = np.maximum(np.abs(p - centre) - half, 0.0)
        return np.sqrt(np.einsum("ij,ij->i", gap, gap))

    lo = np.zeros(centre.shape[0])
    hi = np.ones(centre.shape[0])
    t1 = hi - _GOLDEN * (hi - lo)
    t2 = lo + _GOLDEN * (hi - lo)
    f1, f2 = dist(t1), dist(t2)
    for _ in range(30):  # interval shrinks to 0.618^30 ~ 5e-7 of the segment
        left = f1 < f2
        hi = np.where(left, t2, hi)
        lo = np.where(left, lo, t1)
        t1n = hi - _GOLDEN * (hi - lo)
        t2n = lo + _GOLDEN * (hi - lo)
        t1, t2 = t1n, t2n
        f1, f2 = dist(t1), dist(t2)
    return np.minimum.reduce([np.minimum(f1, f2), dist(np.zeros_like(lo)), dist(np.ones_like(lo))])
