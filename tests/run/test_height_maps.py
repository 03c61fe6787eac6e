"""The run folder's height maps: compact, exact to 10 um, unseen cells kept (issue 15 item 4)."""

import io

import numpy as np
import pytest

from skillgrade.run.height_maps import STEP_M, SavedHeightMap, height_map_bytes, read_height_map
from skillgrade.run.run_folder import RunFolder
from skillgrade.world_model.heightmap import GridSpec, HeightMap

GRID = GridSpec(nx=340, ny=264, cell_m=0.0025, origin_x_m=0.01, origin_y_m=-0.02)


def noisy_map(seed=0, span_m=0.05):
    rng = np.random.default_rng(seed)
    z = 0.1 + span_m * rng.random(GRID.shape)
    return HeightMap(GRID, z)


def round_trip(tmp_path, saved):
    path = tmp_path / "map.npz"
    path.write_bytes(height_map_bytes(saved))
    return read_height_map(path), path.stat().st_size


def test_round_trip_within_half_a_step_with_grid_and_line(tmp_path):
    saved = SavedHeightMap(noisy_map(), line_y_m=0.33, band_width_m=0.15)
    back, size = round_trip(tmp_path, saved)
    assert back.height_map.grid == GRID
    assert np.abs(back.height_map.z_m - saved.height_map.z_m).max() <= STEP_M / 2 + 1e-12
    assert (back.line_y_m, back.band_width_m) == (0.33, 0.15)
    assert size < 0.6 * GRID.nx * GRID.ny * 4  # well below float32 even for white noise


def test_unseen_cells_stay_unseen_and_a_tall_map_gets_coarser_steps(tmp_path):
    z = np.array(noisy_map(span_m=1.0).z_m)
    z[:3, :5] = np.nan
    back, _ = round_trip(tmp_path, SavedHeightMap(HeightMap(GRID, z), 0.33, 0.15))
    assert np.isnan(back.height_map.z_m[:3, :5]).all()
    seen = np.isfinite(z)
    assert np.abs(back.height_map.z_m[seen] - z[seen]).max() <= 1.0 / 65534 / 2 + 1e-12


def test_a_map_seen_nowhere_is_stored_too(tmp_path):
    back, _ = round_trip(tmp_path, SavedHeightMap(HeightMap(GRID, np.full(GRID.shape, np.nan)), 0.33, 0.15))
    assert np.isnan(back.height_map.z_m).all()


def test_the_run_folder_keeps_one_map_per_iteration_and_a_new_run_clears_them(tmp_path):
    folder = RunFolder(tmp_path / "run")
    path = folder.write_height_map(3, SavedHeightMap(noisy_map(), 0.33, 0.15))
    assert path == tmp_path / "run" / "heightmaps" / "iteration_03.npz"
    assert np.load(io.BytesIO(path.read_bytes()))["q"].dtype == np.uint16
    RunFolder(tmp_path / "run")
    assert list((tmp_path / "run" / "heightmaps").iterdir()) == []


@pytest.mark.parametrize("content", ["text", b"\x00bytes"])
def test_atomic_writes_take_text_and_bytes(tmp_path, content):
    from skillgrade.run.run_folder import write_atomic

    path = write_atomic(tmp_path / "f", content)
    assert (path.read_bytes() if isinstance(content, bytes) else path.read_text()) == content
