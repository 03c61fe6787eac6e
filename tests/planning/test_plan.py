"""The feasibility plan of whole tasks: floors, working target, budget, CLI, validation and the run folder."""

import json
from pathlib import Path

import numpy as np
import pytest

from skillgrade.cli import main
from skillgrade.planning import plan_task
from skillgrade.run.runner import Runner
from skillgrade.simulation import Simulation
from skillgrade.task import load_task, parse_task
from skillgrade.world_model.metrics import profile_error
from tests.short_task import short_task

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def test_the_default_spline_in_s2_has_a_zero_floor():
    plan = plan_task(load_task(TASKS / "default.yaml"))
    assert plan.pe_floor_mm == 0.0 and plan.envelope_pe_mm == 0.0
    np.testing.assert_array_equal(plan.stable_target.z_m, plan.desired.z_m)
    assert plan.material_stretches == [] and plan.tool_stretches == []


def test_the_dry_step_has_a_floor_from_its_face_below_the_envelope_figure():
    plan = plan_task(load_task(TASKS / "examples" / "step_dry.yaml"))
    assert len(plan.material_stretches) == 1
    face = plan.material_stretches[0].to_dict()
    assert face["limit_deg"] == pytest.approx(33) and face["slope_deg"] > 80
    assert face["height_m"] == pytest.approx(0.05, abs=0.001)
    assert plan.envelope_pe_mm > 10 and plan.envelope_pe_mm == pytest.approx(plan.material_envelope_pe_mm)
    assert 4 < plan.pe_floor_mm < 0.6 * plan.envelope_pe_mm  # the face spreads to both sides
    gap = plan.stable_target.z_m - plan.desired.z_m
    assert gap.min() < -0.02 and gap.max() > 0.02


@pytest.mark.parametrize("task, measured_mm", [
    # measured run results: the run of step_short_dry.yaml ended at 5.12 mm (its own file says so),
    # a run of exp2_p4_s1.yaml (5 cm step in dry S1) at 9.65 mm; the old floors were 7.14 and 11.65 mm
    ("examples/step_short_dry.yaml", 5.12),
    ("paper/exp2_p4_s1.yaml", 9.65),
])
def test_the_floor_is_below_what_runs_of_the_task_reached(task, measured_mm):
    plan = plan_task(load_task(TASKS / task))
    assert 0 < plan.pe_floor_mm <= measured_mm < plan.envelope_pe_mm


@pytest.mark.parametrize("task", ["examples/staircase_moist.yaml", "paper/exp2_p5_s2.yaml"])
def test_the_plate_alone_leaves_the_floor_at_zero(task):
    plan = plan_task(load_task(TASKS / task))  # moist sand holds the faces; the plate misses corners
    assert plan.tool_stretches and plan.tool_floor_mm > 1
    assert plan.pe_floor_mm == 0.0 and plan.envelope_pe_mm == pytest.approx(plan.tool_floor_mm)


def test_the_working_target_replaces_one_stretch_with_the_projection():
    plan = plan_task(load_task(TASKS / "paper" / "exp2_p1_s1.yaml"))
    x, desired, stable = plan.desired.x_m, plan.desired.z_m, plan.stable_target.z_m
    face = plan.material_stretches[0]
    target = plan.working_target((face.x_start_m, face.x_end_m))
    changed = target.z_m != desired
    assert changed.any() and np.array_equal(target.z_m[changed], stable[changed])
    run = np.flatnonzero(changed)
    assert np.all(np.diff(run) == 1)  # one connected run, around the face
    assert x[run[0]] <= face.x_start_m and x[run[-1]] >= face.x_end_m
    assert np.abs(stable[run[0] - 1] - desired[run[0] - 1]) <= 1e-6  # it ends where the projection rejoins
    assert np.abs(stable[run[-1] + 1] - desired[run[-1] + 1]) <= 1e-6
    assert (np.abs(stable - desired) > 1e-6).sum() > changed.sum()  # the other faces stay desired
    assert profile_error(target, plan.desired) < profile_error(plan.stable_target, plan.desired)
    np.testing.assert_array_equal(plan.working_target().z_m, stable)


def test_the_working_target_of_a_stretch_the_material_holds_is_the_desired_profile():
    plan = plan_task(load_task(TASKS / "examples" / "step_short_dry.yaml"))
    np.testing.assert_array_equal(plan.working_target((0.26, 0.30)).z_m, plan.desired.z_m)
    narrow = plan.working_target((0.3751, 0.3751))  # between samples: the nearest one, and its run
    np.testing.assert_array_equal(narrow.z_m, plan.stable_target.z_m)


def test_a_level_cut_with_more_excess_than_room_ahead():
    task = load_task(TASKS / "examples" / "side_cast.yaml")
    budget = plan_task(task).budget
    # 4 cm over 55 cm of a 15 cm plate's track
    assert budget.excess_m3 == pytest.approx(0.04 * 0.55 * 0.15, rel=0.03)
    assert budget.deficit_m3 == 0.0
    assert budget.to_dict()["excess_kg"] == pytest.approx(budget.excess_m3 * 1550.0)
    assert budget.room_ahead_m3 < budget.net_excess_m3 and not budget.fits_ahead
    assert budget.fits  # windrows beside the track take it


def test_validate_warns_but_passes_when_the_objective_lies_below_the_floor(tmp_path, capsys):
    text = (TASKS / "examples" / "step_dry.yaml").read_text()
    low = tmp_path / "low.yaml"
    low.write_text(text.replace("initial: {kind: level, pe: 5.5 cm}",
                                "initial: {kind: level, pe: 5.5 cm}\ntermination: {pe_objective: 2 mm}"))
    assert main(["validate", str(low)]) == 0
    captured = capsys.readouterr()
    assert "valid" in captured.out
    assert "warning: termination.pe_objective 2.00 mm lies below the plan's PE floor" in captured.err
    assert main(["validate", str(TASKS / "default.yaml")]) == 0
    assert "warning" not in capsys.readouterr().err


def test_validate_warns_when_only_an_undercutting_run_reaches_the_objective(tmp_path, capsys):
    text = (TASKS / "examples" / "step_dry.yaml").read_text()
    mid = tmp_path / "mid.yaml"  # 7 mm: above the floor (5.15 mm), below the envelope figure (10.09 mm)
    mid.write_text(text.replace("initial: {kind: level, pe: 5.5 cm}",
                                "initial: {kind: level, pe: 5.5 cm}\ntermination: {pe_objective: 7 mm}"))
    assert main(["validate", str(mid)]) == 0
    err = capsys.readouterr().err
    assert "warning: termination.pe_objective 7.00 mm lies below 10.09 mm" in err
    assert "below the desired line" in err and "PE floor" not in err


def test_cli_plan_prints_and_writes(tmp_path, capsys):
    assert main(["plan", str(TASKS / "examples" / "step_dry.yaml"), "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("step_dry: plan: PE floor ")
    assert "face 0.42" in out and "limit 33.0 deg" in out and "room ahead" in out
    data = json.loads((tmp_path / "plan.json").read_text())
    assert data["pe_floor_mm"] > 5 and len(data["material_stretches"]) == 1
    assert data["pe_floor_mm"] < data["envelope_pe_mm"]
    profiles = data["profiles"]
    assert len(profiles["envelope_m"]) == len(profiles["stable_target_m"]) == len(profiles["x_m"])
    assert "stable projection: slopes up to 33.2 deg between cells stand" in out
    assert (tmp_path / "plan.png").stat().st_size > 0


SHORT = short_task(1)


def test_a_run_writes_its_plan_and_states_the_floor_first(tmp_path):
    task = parse_task(SHORT)
    simulation = Simulation(task)
    lines = []
    result = Runner(task, SHORT, simulation.backend(), tmp_path / "run", echo=lines.append, truth=simulation).run()
    assert lines[0] == ("short: plan: PE floor 0.00 mm (stable projection); at or above the desired 0.00 mm "
                        "(material 0.00 mm, 0 stretch(es); tool 0.00 mm, 0 stretch(es))")
    plan = json.loads((result.folder / "plan.json").read_text())
    summary = json.loads((result.folder / "summary.json").read_text())
    assert summary["plan"]["pe_floor_mm"] == plan["pe_floor_mm"] == 0.0
    assert set(summary["plan"]) >= {"material_stretches", "tool_stretches", "budget"}
    final = summary["final"]
    assert final["pe_above_floor_mm"] == pytest.approx(final["pe_mm"] - plan["pe_floor_mm"])
    assert final["pe_above_floor_mm"] >= 0  # the floor is 0 here: the field's sign, not the bound
