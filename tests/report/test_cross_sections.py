"""Cross-sections across the track from the observed height maps (issue 15: the windrow)."""

import numpy as np
import pytest

from skillgrade.report.cross_sections import cross_section, plot_cross_sections
from skillgrade.run.height_maps import SavedHeightMap
from skillgrade.world_model.heightmap import GridSpec, HeightMap

GRID = GridSpec(nx=80, ny=60, cell_m=0.01)


def windrow_map(height_m=0.02):
    """Level at 0.1 m with a ridge along x at y = 0.45 m whose height rises along x."""
    y = GRID.y_centres_m[:, None]
    x = GRID.x_centres_m[None, :]
    return HeightMap(GRID, 0.1 + height_m * (x / 0.8) * np.exp(-(((y - 0.45) / 0.03) ** 2)))


def test_the_section_is_the_mean_of_the_columns_around_x():
    height_map = windrow_map()
    y, z = cross_section(height_map, 0.40, window_m=0.03)
    assert y.tolist() == GRID.y_centres_m.tolist()
    columns = np.abs(GRID.x_centres_m - 0.40) <= 0.015
    assert z == pytest.approx(height_map.z_m[:, columns].mean(axis=1))
    assert GRID.y_centres_m[np.argmax(z)] == pytest.approx(0.445)  # the ridge


def test_a_window_narrower_than_a_cell_reads_the_column_at_x_and_unseen_cells_are_left_out():
    z = np.array(windrow_map().z_m)
    z[10, 40] = np.nan
    _, section = cross_section(HeightMap(GRID, z), 0.403, window_m=0.001)
    assert np.isnan(section[10]) and section[11] == z[11, 40]


def test_the_plot_has_a_panel_per_position(tmp_path):
    maps = [("initial", SavedHeightMap(windrow_map(0.0), 0.33, 0.15)),
            ("iteration 1", SavedHeightMap(windrow_map(), 0.33, 0.15))]
    path = plot_cross_sections(tmp_path / "plots" / "x.png", maps, [0.2, 0.4, 0.6], "windrow")
    assert path.exists() and path.stat().st_size > 10_000
