"""Collapse monitor: material above the tool's own path after it passed (Fig. 8c)."""

import numpy as np
import pytest

from skillgrade.behaviours.monitors.collapse import CollapseMonitor, split_at_saddles
from skillgrade.task.schema import CollapseMonitorSpec
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, TaskState
from skillgrade.world_model.events import ForceLog
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry
from tests.behaviours.helpers import X, board_with, flat, tick

TOOL = ToolGeometry(width_m=0.15, length_m=0.10)


def pass_log(z_m=0.100):
    log = ForceLog()
    for i, x in enumerate(X):
        log.append(float(i), float(x), z_m, 0.7, 10.0)
    return log


def detect(measured, log, iteration=1):
    board_with(measured_profile=measured, previous_profile=flat(0.12), desired_profile=flat(0.09),
               force_log=log, state=TaskState(iteration=iteration), events=[])
    monitor = CollapseMonitor(CollapseMonitorSpec(min_volume=2e-6, min_rise=0.003), TOOL)
    assert tick(monitor).name == "SUCCESS"
    return BoardAccess("r", read=(wm.EVENTS,)).get(wm.EVENTS)


def test_no_event_where_the_surface_is_the_tool_path():
    assert detect(flat(0.1005), pass_log()) == []


def test_inflow_behind_the_tool_is_a_collapse_with_its_range_and_volume():
    z = np.full_like(X, 0.100)
    inflow = (X > 0.30) & (X < 0.36)
    z[inflow] = 0.110  # 10 mm of material came back over 6 cm
    (event,) = detect(Profile(X, z), pass_log())
    assert event.kind == "collapse" and event.iteration == 1 and event.unit == "m^3"
    assert event.x_range_m[0] == pytest.approx(0.3025, abs=0.003)
    assert event.x_range_m[1] == pytest.approx(0.3575, abs=0.003)
    spacing = X[1] - X[0]
    assert event.magnitude == pytest.approx(0.010 * inflow.sum() * spacing * 0.15)


def test_small_or_shallow_inflow_is_not_reported():
    z = np.full_like(X, 0.100)
    z[(X > 0.30) & (X < 0.36)] = 0.102  # below min_rise
    z[(X > 0.50) & (X < 0.505)] = 0.104  # one sample: 1.5 cm^3 < min_volume
    assert detect(Profile(X, z), pass_log()) == []


def test_the_pile_left_at_the_pass_end_is_not_judged():
    z = np.full_like(X, 0.100)
    z[X > 0.62] = 0.13  # within one tool length of where the tool lifted out
    assert detect(Profile(X, z), pass_log()) == []


def test_reports_once_per_iteration_and_never_fails():
    z = np.full_like(X, 0.100)
    z[(X > 0.30) & (X < 0.36)] = 0.110
    board_with(measured_profile=Profile(X, z), previous_profile=flat(0.12), desired_profile=flat(0.09),
               force_log=pass_log(), state=TaskState(iteration=1), events=[])
    monitor = CollapseMonitor(CollapseMonitorSpec(), TOOL)
    tick(monitor)
    tick(monitor)
    assert len(BoardAccess("r", read=(wm.EVENTS,)).get(wm.EVENTS)) == 1


def test_the_failures_of_two_faces_in_one_stretch_of_inflow_are_two_collapses():
    z = np.full_like(X, 0.100)
    z += 0.012 * np.exp(-0.5 * ((X - 0.30) / 0.015) ** 2) + 0.012 * np.exp(-0.5 * ((X - 0.42) / 0.015) ** 2)
    z[(X > 0.25) & (X < 0.47)] = np.maximum(z[(X > 0.25) & (X < 0.47)], 0.1035)  # never below min_rise between
    first, second = detect(Profile(X, z), pass_log())
    assert first.x_range_m[0] < 0.30 < first.x_range_m[1] < 0.42  # each holds one face's foot
    assert 0.30 < second.x_range_m[0] < 0.42 < second.x_range_m[1]


def test_a_stretch_is_split_only_where_it_thins_below_the_ratio_of_both_peaks():
    rise = np.array([0.0, 0.01, 0.004, 0.01, 0.0])
    assert split_at_saddles(rise, 1, 4, 0.5) == [(1, 2), (2, 4)]
    assert split_at_saddles(rise, 1, 4, 0.3) == [(1, 4)]
