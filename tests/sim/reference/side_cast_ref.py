"""The yawed plate's pieces in NumPy, the oracles of their numba kernels (issue 15): the footprint
rows and spans (:func:`skillgrade.sim.footprint.plate_spans`) by sampling each row's centre line
densely, and the side-cast along the plate (:func:`skillgrade.sim.side_cast.cast_along_plate`)
written row by row with array operations."""

from __future__ import annotations

import math

import numpy as np

from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolPose


def spans_ref(grid: GridSpec, pose: ToolPose, width_m: float, reach_m: float, samples: int = 20001):
    """``{row: (first, last)}`` of the rows whose centre line crosses the rotated rectangle, each
    with the columns holding the ends of the crossing, found on ``samples`` points of the line."""
    c, s = math.cos(pose.psi_rad), math.sin(pose.psi_rad)
    xs = np.linspace(grid.origin_x_m, grid.origin_x_m + grid.nx * grid.cell_m, samples)
    out = {}
    for r, yc in enumerate(grid.y_centres_m):
        u = -(xs - pose.x_m) * s + (yc - pose.y_m) * c
        t = (xs - pose.x_m) * c + (yc - pose.y_m) * s
        inside = (np.abs(u) <= width_m / 2) & (t >= 0) & (t <= reach_m)
        if inside.any():
            x_in = xs[inside]
            out[r] = tuple(int(np.clip(np.floor((v - grid.origin_x_m) / grid.cell_m), 0, grid.nx - 1))
                           for v in (x_in.min(), x_in.max()))
    return out


def cast_ref(loose, intact, tags, pre_pass, r0, r1, first, last, ahead_cells, share, step):
    """The side-cast in NumPy on copies: returns (loose, tags, moved beside the track)."""
    loose, tags = loose.copy(), tags.copy()
    ny, nx = loose.shape
    rows = range(r1 - 1, r0 - 1, -1) if step > 0 else range(r0, r1)
    beside = 0.0
    for r in rows:
        rt = r + step
        if not 0 <= rt < ny:
            continue
        i = r - r0
        cols = np.arange(last[i] + 1, min(last[i] + 1 + ahead_cells, nx))
        rise = intact[r, cols] + loose[r, cols] - pre_pass[r, cols]
        ok = (rise > 0) & (loose[r, cols] > 0)
        cols, rise = cols[ok], rise[ok]
        moved = share * np.minimum(rise, loose[r, cols])
        f = moved / loose[r, cols]
        part = tags[r, cols, :] * f[:, None]
        tags[r, cols, :] -= part
        tags[rt, cols, :] += part
        loose[r, cols] -= moved
        loose[rt, cols] += moved
        if r == (r1 - 1 if step > 0 else r0):
            beside += moved.sum()
    return loose, tags, beside
