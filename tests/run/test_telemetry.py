"""Telemetry rows: the measured and the planned plate yaw beside the existing columns (issue 15)."""

import math

import numpy as np

from skillgrade.behaviours import keys
from skillgrade.run.telemetry import COLUMNS, TelemetryRecorder
from skillgrade.world_model.tool import ToolPose
from tests.behaviours.helpers import board_with, flat

PLAN = keys.PassPlan(1, 0.1, 0.7, 0.33, flat(0.1), yaw_rad=-0.61)


def state(t_s, psi_rad):
    return keys.ToolState(t_s, ToolPose(0.3, 0.33, 0.1, 0.5, psi_rad), np.zeros(7))


def test_rows_hold_the_measured_yaw_always_and_the_plans_during_the_pass():
    board_with(tool_state=state(1.0, -0.60), force=keys.ForceReading(0.0, 0.0, 5.0), pass_plan=PLAN)
    recorder = TelemetryRecorder()
    recorder.record("pass")
    board_with(tool_state=state(1.025, -0.58))
    recorder.record("retreat")
    columns = recorder.take()
    assert list(columns) == list(COLUMNS) and {"psi_rad", "psi_target_rad"} <= set(COLUMNS)
    assert columns["psi_rad"] == [-0.60, -0.58]
    assert columns["psi_target_rad"][0] == -0.61 and math.isnan(columns["psi_target_rad"][1])
    assert columns["phase"] == ["pass", "retreat"] and columns["force_estimated_n"] == [5.0, 5.0]


def test_one_row_per_control_cycle():
    board_with(tool_state=state(2.0, 0.0), force=keys.ForceReading(0.0, 0.0, 0.0))
    recorder = TelemetryRecorder()
    recorder.record("approach")
    recorder.record("approach")  # no new reading: no new row
    columns = recorder.take()
    assert columns["t_s"] == [2.0] and math.isnan(columns["psi_target_rad"][0])
