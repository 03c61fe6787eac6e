"""The run folder's plots, drawn from its files: with the yaw where the plate was turned, the
cross-sections where height maps were stored, and from folders that have neither (issue 15)."""

import numpy as np

from skillgrade.report import run_plots
from skillgrade.report.run_plots import plot_run
from skillgrade.run.height_maps import SavedHeightMap
from skillgrade.run.run_folder import RunFolder
from skillgrade.world_model.heightmap import GridSpec, HeightMap

X = np.linspace(0.2, 0.6, 41)
GRID = GridSpec(nx=85, ny=66, cell_m=0.01)
SUMMARY = {"task": "t", "stop_reason": "max_iterations", "desired_span_m": [0.2, 0.6],
           "iterations": [{"iteration": 1, "force_limit_n": 30.0}]}


def telemetry(n=50, yaw_rad=None):
    x = np.linspace(0.1, 0.7, n)
    columns = {"t_s": np.arange(n) * 0.025, "phase": ["pass"] * n, "x_m": x, "z_m": np.full(n, 0.1),
               "theta_rad": np.full(n, 0.7), "z_setpoint_m": np.full(n, 0.1), "theta_target_rad": np.full(n, 0.7),
               "force_estimated_n": np.linspace(0, 20, n), "force_true_n": np.linspace(0, 21, n)}
    if yaw_rad is not None:
        columns["psi_rad"] = np.full(n, yaw_rad * 0.98)
        columns["psi_target_rad"] = np.full(n, yaw_rad)
    return columns


def folder_with(tmp_path, yaw_rad=None, maps=True):
    folder = RunFolder(tmp_path / "run")
    for iteration in (0, 1):
        folder.write_profile(iteration, X, np.full_like(X, 0.12 - 0.01 * iteration), np.full_like(X, 0.1))
        if maps:
            z = np.full(GRID.shape, 0.12 - 0.01 * iteration)
            z[40:45] += 0.01 * iteration  # the windrow beside the track
            folder.write_height_map(iteration, SavedHeightMap(HeightMap(GRID, z), 0.33, 0.15))
    folder.write_telemetry(1, telemetry(yaw_rad=yaw_rad))
    return folder.root


def test_a_side_casting_run_gets_its_cross_sections_and_yaw(tmp_path):
    root = folder_with(tmp_path, yaw_rad=-0.6)
    names = sorted(path.name for path in plot_run(root, SUMMARY))
    assert names == ["cross_sections.png", "force.png", "iteration_01.png", "profiles.png"]
    assert all((root / "plots" / name).stat().st_size > 10_000 for name in names)


def test_a_folder_from_before_the_yaw_and_maps_still_plots(tmp_path):
    root = folder_with(tmp_path, yaw_rad=None, maps=False)
    names = sorted(path.name for path in plot_run(root, {k: v for k, v in SUMMARY.items() if k != "desired_span_m"}))
    assert names == ["force.png", "iteration_01.png", "profiles.png"]


def test_cross_sections_without_a_desired_span_cut_within_the_map(tmp_path):
    root = folder_with(tmp_path)
    assert (root / "plots" / "cross_sections.png") in plot_run(root, {"task": "t"})


def test_the_yaw_is_drawn_only_where_the_plate_was_turned():
    in_pass = np.ones(50, dtype=bool)
    assert run_plots._yawed(telemetry(yaw_rad=-0.6), in_pass)
    assert not run_plots._yawed(telemetry(yaw_rad=0.0), in_pass)
    assert not run_plots._yawed(telemetry(yaw_rad=None), in_pass)
    assert not run_plots._yawed(telemetry(yaw_rad=np.nan), in_pass)
