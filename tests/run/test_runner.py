"""The runner against the scripted fake world: run folder, summary, and stops of every kind."""

import json
import math
import os
import signal

import numpy as np
import pytest

from skillgrade.run.height_maps import read_height_map
from skillgrade.run.run_folder import read_csv
from skillgrade.run.runner import Runner
from skillgrade.skills.registry import builtin_registry
from skillgrade.task import parse_task
from tests.fakes import fake_backend, scripted_task


def run(tmp_path, keep_share=0.1, max_iterations=10, prepare=None):
    task, registry, text = scripted_task(keep_share, max_iterations)
    backend, world = fake_backend(task)
    if prepare:
        prepare(world)
    lines = []
    runner = Runner(task, text, backend, tmp_path / "run", registry=registry, echo=lines.append)
    return runner.run(), lines, world


def test_objective_run_writes_a_complete_folder(tmp_path):
    result, lines, _ = run(tmp_path)
    folder = result.folder
    summary = json.loads((folder / "summary.json").read_text())
    assert summary == result.summary
    assert summary["stop_reason"] == "objective" and summary["task"] == "scripted"
    assert summary["initial_pe_mm"] == pytest.approx(55.0)
    assert [r["iteration"] for r in summary["iterations"]] == [1, 2]
    final = summary["final"]
    assert final["pe_mm"] == pytest.approx(0.55) and final["iterations"] == 2
    assert final["exec_time_s"] == pytest.approx(20.0)
    assert summary["sim_time_s"] > 20.0 and summary["realtime_factor"] > 0
    assert (folder / "task.yaml").read_text().startswith("name: scripted")
    profiles = sorted(p.name for p in (folder / "profiles").iterdir())
    assert profiles == ["iteration_00.csv", "iteration_01.csv", "iteration_02.csv"]
    first = read_csv(folder / "profiles" / "iteration_01.csv")
    assert first["z_m"] - first["desired_m"] == pytest.approx(0.0055)
    assert (folder / "plots" / "profiles.png").exists()
    assert lines[0].startswith("scripted: plan: PE floor 0.00 mm")
    assert lines[1] == "recovery: off"  # its registry has no recovery skill
    assert lines[2].startswith("scripted: observed initial profile, PE 55.00 mm")
    assert lines[3].startswith("iter  1  scripted   PE   5.50 mm")
    assert lines[-1].startswith("stop: objective (PE 0.55 mm < 2.00 mm) after 2 iteration(s)")


def test_sensor_failure_keeps_the_completed_iterations(tmp_path):
    result, lines, _ = run(tmp_path, keep_share=0.7, prepare=lambda world: setattr(world, "fail_after", 3))
    summary = result.summary
    assert summary["stop_reason"] == "error"
    assert "camera unplugged" in summary["message"]
    assert len(summary["iterations"]) == 2
    assert len(list((result.folder / "profiles").iterdir())) == 3
    assert json.loads((result.folder / "summary.json").read_text())["stop_reason"] == "error"


def test_a_signal_interrupts_between_ticks_and_names_the_reason(tmp_path):
    def prepare(world):
        grade = world.grade

        def grade_then_signal(params):
            grade(params)
            if world.measurements == 3:
                os.kill(os.getpid(), signal.SIGTERM)

        world.grade = grade_then_signal

    result, _, _ = run(tmp_path, keep_share=0.7, prepare=prepare)
    assert result.stop_reason == "interrupted"
    assert [r["iteration"] for r in result.summary["iterations"]] == [1, 2]
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL  # handlers restored


def test_no_progress_and_max_iterations_end_normally(tmp_path):
    assert run(tmp_path / "a", keep_share=0.995)[0].stop_reason == "no_progress"
    assert run(tmp_path / "b", keep_share=0.7, max_iterations=2)[0].stop_reason == "max_iterations"


def test_an_exception_in_a_skill_keeps_the_completed_iterations(tmp_path):
    def prepare(world):
        grade = world.grade

        def grade_then_fail(params):
            if world.measurements == 3:
                raise RuntimeError("gripper lost")
            grade(params)

        world.grade = grade_then_fail

    result, lines, _ = run(tmp_path, keep_share=0.7, prepare=prepare)
    assert result.stop_reason == "error" and "RuntimeError: gripper lost" in result.summary["message"]
    assert [r["iteration"] for r in result.summary["iterations"]] == [1, 2]
    assert json.loads((result.folder / "summary.json").read_text())["stop_reason"] == "error"
    assert any("Traceback" in line for line in lines)


def test_a_normal_stop_says_why_in_words(tmp_path):
    result, _, _ = run(tmp_path, keep_share=0.995)
    assert result.stop_reason == "no_progress"
    assert "minimum progress" in result.summary["message"]


def test_an_interrupted_run_closes_the_tool_feeder(tmp_path):
    from skillgrade.sim.dispenser import SimulatedDispenser
    from skillgrade.tree import Backend

    task, registry, text = scripted_task(0.7)
    backend, world = fake_backend(task)
    dispenser = SimulatedDispenser(0.002, 5e-5)
    dispenser.reload(0.001)
    backend = Backend(backend.robot, backend.arm, backend.sensor, backend.clock, dispenser)
    grade = world.grade

    def open_feeder_then_signal(params):
        grade(params)
        dispenser.set_release_rate(1e-5)
        os.kill(os.getpid(), signal.SIGTERM)

    world.grade = open_feeder_then_signal
    result = Runner(task, text, backend, tmp_path / "run", registry=registry, echo=lambda line: None).run()
    assert result.stop_reason == "interrupted" and dispenser.release_rate_m3_s == 0.0


def test_a_side_casting_run_records_the_yaw_and_every_observed_height_map(tmp_path):
    text = """\
name: yawed
desired: {kind: flat, x_range: [0.2, 0.6], height: 0.1}
initial: {kind: offset, pe: 2 cm}
skills: [{grading: {yaw: 35 deg, cast_side: right}}]
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 1}
output: {plots: false}
"""
    registry = builtin_registry()
    task = parse_task(text, registry=registry)
    backend, world = fake_backend(task)
    result = Runner(task, text, backend, tmp_path / "run", registry=registry, echo=lambda line: None).run()
    data = read_csv(result.folder / "telemetry" / "iteration_01.csv")
    in_pass = data["phase"] == "pass"
    assert in_pass.sum() > 100 and np.isfinite(data["psi_rad"]).all()
    assert data["psi_target_rad"][in_pass] == pytest.approx(-math.radians(35))
    assert np.isnan(data["psi_target_rad"][~in_pass]).all()
    maps = sorted(p.name for p in (result.folder / "heightmaps").iterdir())
    assert maps == ["iteration_00.npz", "iteration_01.npz"]
    saved = read_height_map(result.folder / "heightmaps" / "iteration_01.npz")
    assert saved.height_map.grid == task.grid() and saved.line_y_m == task.sandbox.grading_line_y_m
    assert np.abs(saved.height_map.z_m - world.measure().z_m).max() <= 1e-5
