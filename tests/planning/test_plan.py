"""The feasibility plan of whole tasks: floors, budget, CLI, validation and the run folder."""

import json
from pathlib import Path

import pytest

from skillgrade.cli import main
from skillgrade.planning import plan_task
from skillgrade.run.runner import Runner
from skillgrade.simulation import Simulation
from skillgrade.task import load_task, parse_task
from tests.short_task import short_task

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def test_the_default_spline_in_s2_has_a_zero_floor():
    plan = plan_task(load_task(TASKS / "default.yaml"))
    assert plan.pe_floor_mm == 0.0
    assert plan.material_stretches == [] and plan.tool_stretches == []


def test_the_dry_step_has_a_floor_from_its_face():
    plan = plan_task(load_task(TASKS / "examples" / "step_dry.yaml"))
    assert len(plan.material_stretches) == 1
    face = plan.material_stretches[0].to_dict()
    assert face["limit_deg"] == pytest.approx(33) and face["slope_deg"] > 80
    assert face["height_m"] == pytest.approx(0.05, abs=0.001)
    assert plan.pe_floor_mm > 5
    assert plan.pe_floor_mm == pytest.approx(plan.material_floor_mm)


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


def test_cli_plan_prints_and_writes(tmp_path, capsys):
    assert main(["plan", str(TASKS / "examples" / "step_dry.yaml"), "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("step_dry: plan: PE floor ")
    assert "face 0.42" in out and "limit 33.0 deg" in out and "room ahead" in out
    data = json.loads((tmp_path / "plan.json").read_text())
    assert data["pe_floor_mm"] > 5 and len(data["material_stretches"]) == 1
    assert len(data["profiles"]["envelope_m"]) == len(data["profiles"]["x_m"])
    assert (tmp_path / "plan.png").stat().st_size > 0


SHORT = short_task(1)


def test_a_run_writes_its_plan_and_states_the_floor_first(tmp_path):
    task = parse_task(SHORT)
    simulation = Simulation(task)
    lines = []
    result = Runner(task, SHORT, simulation.backend(), tmp_path / "run", echo=lines.append, truth=simulation).run()
    assert lines[0] == "short: plan: PE floor 0.00 mm (material 0.00 mm, 0 stretch(es); tool 0.00 mm, 0 stretch(es))"
    plan = json.loads((result.folder / "plan.json").read_text())
    summary = json.loads((result.folder / "summary.json").read_text())
    assert summary["plan"]["pe_floor_mm"] == plan["pe_floor_mm"] == 0.0
    assert set(summary["plan"]) >= {"material_stretches", "tool_stretches", "budget"}
    final = summary["final"]
    assert final["pe_above_floor_mm"] == pytest.approx(final["pe_mm"] - plan["pe_floor_mm"])
    assert final["pe_above_floor_mm"] >= 0  # the floor is 0 here: the field's sign, not the bound
