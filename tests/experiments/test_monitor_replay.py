"""Replaying the monitors on a saved run folder gives the detections the tree made (issue 16)."""

import numpy as np
import pytest

from skillgrade.behaviours.monitors.collapse import CollapseMonitor
from skillgrade.experiments.monitor_replay import read_force_log, replay_run
from skillgrade.run.run_folder import csv_text
from skillgrade.task.schema import CollapseMonitorSpec
from skillgrade.world_model.tool import ToolGeometry

X = np.linspace(0.20, 0.65, 181)
TOOL = ToolGeometry(width_m=0.15, length_m=0.10)


def write_run(folder, inflow_m):
    """A two-observation run: a flat 12 cm surface, then a pass whose edge ran at 10 cm, after which
    ``inflow_m`` (m) stands over 0.30-0.36 m; telemetry with approach rows that are not the pass's."""
    (folder / "profiles").mkdir(parents=True)
    (folder / "telemetry").mkdir()
    after = np.where((X > 0.30) & (X < 0.36), 0.100 + inflow_m, 0.100)
    for k, z in enumerate((np.full_like(X, 0.12), after)):
        (folder / "profiles" / f"iteration_{k:02d}.csv").write_text(
            csv_text({"x_m": X, "z_m": z, "desired_m": np.full_like(X, 0.09)}))
    xs = np.concatenate([[0.15, 0.18], X])
    n = xs.size
    (folder / "telemetry" / "iteration_01.csv").write_text(csv_text({
        "t_s": np.arange(n) * 0.025, "phase": ["approach", "approach"] + ["pass"] * (n - 2), "x_m": xs,
        "z_m": np.concatenate([[0.05, 0.05], np.full(n - 2, 0.100)]), "theta_rad": np.full(n, 0.7),
        "force_estimated_n": np.full(n, 10.0),
    }))


def test_the_force_log_is_the_pass_rows_of_the_telemetry(tmp_path):
    write_run(tmp_path, 0.01)
    log = read_force_log(tmp_path / "telemetry" / "iteration_01.csv")
    assert log["x_m"].size == X.size and log["z_m"].min() == pytest.approx(0.100)
    assert set(log) == {"t_s", "x_m", "z_m", "theta_rad", "force_n"}


def test_a_replay_finds_the_inflow_of_the_saved_pass_as_the_monitor_does(tmp_path):
    write_run(tmp_path, 0.01)
    (event,) = replay_run(tmp_path, [CollapseMonitor(CollapseMonitorSpec(), TOOL)])
    assert event["kind"] == "collapse" and event["iteration"] == 1
    assert event["x_range_m"] == pytest.approx([0.30, 0.36], abs=0.004)


def test_a_replay_of_a_clean_pass_finds_nothing(tmp_path):
    write_run(tmp_path, 0.0)
    assert replay_run(tmp_path, [CollapseMonitor(CollapseMonitorSpec(), TOOL)]) == []
