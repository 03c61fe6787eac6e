"""Ground-truth log: collapse and accumulation events are recorded and serialisable."""

import json
import math

import numpy as np
import pytest

from skillgrade.sim.events import EventThresholds, runs_of
from skillgrade.sim.materials import PRESETS
from skillgrade.sim.sandbox import SandBox
from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose

THRESHOLDS = EventThresholds(collapse_volume_m3=1e-9, inflow_depth_m=1e-3, shift_height_m=2e-3)


def test_runs_of():
    assert runs_of([0, 1, 1, 0, 1]) == [(1, 3), (4, 5)]
    assert runs_of([]) == []


def test_unstable_moist_step_logs_an_intact_failure(strip_grid):
    box = SandBox(PRESETS["S2"], strip_grid)
    box.fill(np.broadcast_to(np.where(strip_grid.x_centres_m < 0.25, 0.18, 0.02), strip_grid.shape))
    box.begin_pass(4)
    box.end_pass()
    ev = [e for e in box.ground_truth.collapses if e.cause == "intact_failure"]
    assert ev and ev[0].iteration == 4 and ev[0].volume_m3 > 0
    assert ev[0].x_min_m < 0.25 < ev[0].x_max_m + 0.01


def test_dry_trench_walls_flow_into_the_graded_stretch():
    grid = GridSpec.covering(0.40, 0.30, 0.0025)
    box = SandBox(PRESETS["S1"], grid)
    box.fill(np.full(grid.shape, 0.08))
    box.begin_pass(1)
    tool = ToolGeometry()
    x = 0.05
    while x < 0.30:
        box.step(ToolPose(x, 0.15, 0.06, math.radians(45)), tool, 0.05)
        x += 0.001
    box.end_pass()
    causes = {e.cause for e in box.ground_truth.collapses}
    assert "graded_inflow" in causes
    acc = box.ground_truth.accumulation
    assert len(acc) > 100 and acc[-1].pile_mass_kg > 0 and acc[-1].iteration == 1
    json.dumps(box.ground_truth.to_dict())


def test_pass_events_tell_a_pile_left_by_the_edge_from_inflow_after_it():
    from skillgrade.sim.events import pass_events

    grid = GridSpec(nx=40, ny=6, cell_m=0.0025)
    pre = np.full(grid.shape, 0.100)
    graded = np.zeros(grid.shape, bool)
    graded[:, 5:30] = True
    left_by_edge = pre.copy()
    left_by_edge[:, 10:15] = 0.105  # the edge ran 5 mm above the ground and its pile filled it
    surface = left_by_edge.copy()
    surface[:, 20:25] = 0.108  # material that flowed in above the edge's height afterwards
    collapses, shifts = pass_events(2, grid, surface, pre, graded, left_by_edge, np.zeros(grid.shape),
                                    slice(0, 6), THRESHOLDS)
    (shift,) = shifts
    assert shift.iteration == 2 and math.isclose(shift.magnitude_m, 0.005, rel_tol=1e-9)
    assert (shift.x_min_m, shift.x_max_m) == pytest.approx((10 * grid.cell_m, 15 * grid.cell_m))
    (inflow,) = [c for c in collapses if c.cause == "graded_inflow"]
    assert (inflow.x_min_m, inflow.x_max_m) == pytest.approx((20 * grid.cell_m, 25 * grid.cell_m))
    assert pass_events(2, grid, surface, pre, graded, left_by_edge, np.zeros(grid.shape),
                       None, THRESHOLDS)[1] == []


def test_inflow_is_a_collapse_only_where_it_covers_most_of_the_track_deeper_than_the_threshold():
    from skillgrade.sim.events import pass_events

    grid = GridSpec(nx=40, ny=6, cell_m=0.0025)
    graded = np.zeros(grid.shape, bool)
    graded[:, 2:38] = True
    left = np.full(grid.shape, 0.100)
    surface = left + 0.0005  # half a millimetre of settling all along the track: not a collapse
    surface[0, :] += 0.02  # a windrow sliding 2 cm deep into one edge row of the track
    surface[:, 20:26] += 0.003  # a slump 3.5 mm deep across the whole track
    collapses, _ = pass_events(1, grid, surface, left, graded, left, np.zeros(grid.shape),
                               slice(0, 6), THRESHOLDS)
    (slump,) = collapses
    assert slump.cause == "graded_inflow"
    assert (slump.x_min_m, slump.x_max_m) == pytest.approx((20 * grid.cell_m, 26 * grid.cell_m))
    assert slump.volume_m3 == pytest.approx(6 * grid.cell_area_m2 * (6 * 0.0035 + 0.02))


def test_an_intact_failure_in_a_few_rows_of_the_box_is_logged():
    from skillgrade.sim.events import pass_events

    grid = GridSpec(nx=40, ny=60, cell_m=0.0025)
    flat = np.full(grid.shape, 0.100)
    failed = np.zeros(grid.shape)
    failed[5:8, 10:14] = 0.01  # a face failing beside the track, in 3 of the 60 rows
    collapses, _ = pass_events(1, grid, flat, flat, np.zeros(grid.shape, bool), flat, failed,
                               slice(20, 40), THRESHOLDS)
    (failure,) = collapses
    assert failure.cause == "intact_failure"
    assert failure.volume_m3 == pytest.approx(12 * grid.cell_area_m2 * 0.01)
