"""The observed height maps of a run folder: one compressed ``.npz`` per observation.

The profile files hold the grading line only; a side-casting pass (issue 15) leaves a windrow
beside the line, which only the whole map shows. Each map is stored as 16-bit steps above its
lowest cell (``z = offset_m + step_m * q``, ``step_m`` 10 um unless the map spans more than
0.65 m), far finer than the camera (about 1.5 mm) and some 150 kB per map of the default box.
Cells the camera did not see (NaN) are kept as such. The file also names the grading line and the
band the plate levels, so that a plot needs nothing else.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from skillgrade.world_model.heightmap import GridSpec, HeightMap

#: Finest height step stored (m).
STEP_M = 1e-5

#: The stored value of a cell the camera did not see.
UNSEEN = np.iinfo(np.uint16).max


@dataclass(frozen=True)
class SavedHeightMap:
    """An observed height map with the grading line it was taken for.

    Attributes:
        height_map: the surface (m above the box floor).
        line_y_m: lateral position of the grading line (m).
        band_width_m: width of the band the plate levels, centred on the line (m).
    """

    height_map: HeightMap
    line_y_m: float
    band_width_m: float


def height_map_bytes(saved: SavedHeightMap) -> bytes:
    """``saved`` as the bytes of a compressed ``.npz`` file."""
    z = saved.height_map.z_m
    seen = np.isfinite(z)
    low = float(z[seen].min()) if seen.any() else 0.0
    span = float(z[seen].max()) - low if seen.any() else 0.0
    step = max(STEP_M, span / (UNSEEN - 1))
    q = np.full(z.shape, UNSEEN, dtype=np.uint16)
    q[seen] = np.round((z[seen] - low) / step).astype(np.uint16)
    grid = saved.height_map.grid
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer, q=q, offset_m=low, step_m=step, cell_m=grid.cell_m, origin_x_m=grid.origin_x_m,
        origin_y_m=grid.origin_y_m, line_y_m=saved.line_y_m, band_width_m=saved.band_width_m,
    )
    return buffer.getvalue()


def read_height_map(path: Path) -> SavedHeightMap:
    """A map written by :func:`height_map_bytes`."""
    with np.load(path) as data:
        q = data["q"]
        z = np.where(q == UNSEEN, np.nan, float(data["offset_m"]) + float(data["step_m"]) * q)
        ny, nx = q.shape
        grid = GridSpec(nx, ny, float(data["cell_m"]), float(data["origin_x_m"]), float(data["origin_y_m"]))
        return SavedHeightMap(HeightMap(grid, z), float(data["line_y_m"]), float(data["band_width_m"]))
