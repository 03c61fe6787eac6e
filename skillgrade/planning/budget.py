"""Material budget: the material above the envelope in the track against the room it can go to.

From the task's declared initial surface (``task.initial_height_map()``, no simulator state):

- *excess*: the volume above the envelope within the track (the tool's width, centred on the
  grading line) over the desired span; *deficit*: the volume below it, which cut material can fill.
- *room ahead*: passes run along +x, so what is left over is pushed past the profile's end. A heap
  at the repose angle with its toe at the envelope's end height, rising towards the wall and cut
  off at the rim, takes ``room_ahead`` above the present surface, over the track's width.
- *room beside*: side-casting (DESIGN §6, NIOSH 1981: spoil cast "to the repose slope") leaves a
  windrow beside the track; each side, one at repose with its toe at the track's edge at the
  envelope's height, rising away from the track to the rim and held by the box wall.

Volumes in m^3, masses in kg at the declared bulk density.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from skillgrade.world_model.heightmap import HeightMap


@dataclass(frozen=True)
class Budget:
    """The material budget of a task (m^3; kg at ``bulk_density_kg_m3``)."""

    excess_m3: float
    deficit_m3: float
    room_ahead_m3: float
    room_beside_m3: float
    bulk_density_kg_m3: float

    @property
    def net_excess_m3(self) -> float:
        """Excess left once the deficit is filled (m^3, >= 0)."""
        return max(self.excess_m3 - self.deficit_m3, 0.0)

    @property
    def fits_ahead(self) -> bool:
        return self.net_excess_m3 <= self.room_ahead_m3

    @property
    def fits(self) -> bool:
        return self.net_excess_m3 <= self.room_ahead_m3 + self.room_beside_m3

    def to_dict(self) -> dict[str, float | bool]:
        data: dict[str, float | bool] = asdict(self)
        data["net_excess_m3"] = self.net_excess_m3
        for key in ("excess", "deficit", "room_ahead", "room_beside", "net_excess"):
            data[f"{key}_kg"] = data[f"{key}_m3"] * self.bulk_density_kg_m3
        data["fits_ahead"], data["fits"] = self.fits_ahead, self.fits
        return data


def material_budget(
    initial: HeightMap,
    x_m: np.ndarray,
    envelope_m: np.ndarray,
    line_y_m: float,
    track_width_m: float,
    rim_height_m: float,
    repose_angle_rad: float,
    bulk_density_kg_m3: float,
) -> Budget:
    """The budget of moving ``initial`` down to ``envelope_m`` (m, on the profile samples ``x_m``)."""
    grid, h = initial.grid, initial.z_m
    area, tan_r = grid.cell_area_m2, math.tan(repose_angle_rad)
    rows = grid.rows_in_band(line_y_m, track_width_m)
    xc, yc = grid.x_centres_m, grid.y_centres_m
    span = (xc >= x_m[0] - 1e-9) & (xc <= x_m[-1] + 1e-9)
    env = np.interp(xc[span], x_m, envelope_m)
    track = h[rows][:, span]
    excess = float(np.sum(np.clip(track - env, 0, None)) * area)
    deficit = float(np.sum(np.clip(env - track, 0, None)) * area)
    beyond = xc > x_m[-1] + 1e-9
    heap = np.minimum(rim_height_m, envelope_m[-1] + tan_r * (xc[beyond] - x_m[-1]))
    room_ahead = float(np.sum(np.clip(heap - h[rows][:, beyond], 0, None)) * area)
    outside = np.ones(grid.ny, dtype=bool)
    outside[rows] = False
    dist = np.clip(np.abs(yc[outside] - line_y_m) - track_width_m / 2, 0, None)
    windrow = np.minimum(rim_height_m, env[None, :] + tan_r * dist[:, None])
    room_beside = float(np.sum(np.clip(windrow - h[outside][:, span], 0, None)) * area)
    return Budget(excess, deficit, room_ahead, room_beside, bulk_density_kg_m3)
