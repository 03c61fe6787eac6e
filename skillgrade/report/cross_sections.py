"""Cross-sections across the track, from the observed height maps: where the material went.

A square plate pushes its spoil ahead along the line; a yawed one (side-casting, issue 15) casts
it aside into a windrow beside the track. The profile plot along the line cannot show the
difference; a cut across the track at a few x positions, one curve per observation, can.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: plots go to files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skillgrade.run.height_maps import SavedHeightMap  # noqa: E402
from skillgrade.world_model.heightmap import HeightMap  # noqa: E402

#: Length along x averaged into one cross-section (m): a few cells, against the camera's noise.
WINDOW_M = 0.01


def cross_section(height_map: HeightMap, x_m: float, window_m: float = WINDOW_M) -> tuple[np.ndarray, np.ndarray]:
    """Cell-centre y (m) and height (m) across the box at ``x_m`` (m), averaged over the columns
    within ``window_m`` (m) centred there (at least the column holding ``x_m``); unseen cells are
    left out of the average."""
    grid = height_map.grid
    columns = np.flatnonzero(np.abs(grid.x_centres_m - x_m) <= window_m / 2)
    if columns.size == 0:
        columns = np.atleast_1d(grid.column_of(x_m))
    with warnings.catch_warnings():  # a row with no seen cell: NaN, drawn as a gap
        warnings.simplefilter("ignore", RuntimeWarning)
        z = np.nanmean(height_map.z_m[:, columns], axis=1)
    return grid.y_centres_m, z


def plot_cross_sections(
    path: Path, maps: Sequence[tuple[str, SavedHeightMap]], x_positions_m: Sequence[float], title: str
) -> Path:
    """Write a PNG with one panel per x position (m): height across the track (mm) after each
    labelled observation, the plate's band around the grading line shaded."""
    figure, panels = plt.subplots(1, len(x_positions_m), figsize=(4 * len(x_positions_m), 3.6), dpi=120,
                                  sharey=True, squeeze=False)
    colours = plt.cm.viridis([0.85 * i / max(1, len(maps) - 1) for i in range(len(maps))])
    line = maps[0][1]
    for axes, x in zip(panels[0], x_positions_m):
        axes.axvspan((line.line_y_m - line.band_width_m / 2) * 1e3, (line.line_y_m + line.band_width_m / 2) * 1e3,
                     color="0.9", label="plate band")
        axes.axvline(line.line_y_m * 1e3, color="0.6", ls=":", lw=1.0)
        for (label, saved), colour in zip(maps, colours):
            y, z = cross_section(saved.height_map, x)
            axes.plot(y * 1e3, z * 1e3, color=colour, lw=1.2, label=label)
        axes.set_title(f"x = {x * 1e3:.0f} mm")
        axes.set_xlabel("y across the box [mm] (+y: left of travel)")
        axes.grid(alpha=0.3)
    panels[0][0].set_ylabel("height above box floor [mm]")
    panels[0][-1].legend(loc="best", fontsize=7)
    figure.suptitle(title)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path)
    plt.close(figure)
    return path

