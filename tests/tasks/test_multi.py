"""The multi-skill tasks of ``tasks/multi/`` end to end on the simulator (issue 7, item 4)."""

from pathlib import Path

import numpy as np
import pytest

from skillgrade.run.run_folder import read_csv
from skillgrade.run.runner import Runner
from skillgrade.simulation import Simulation
from skillgrade.task import TaskFileError, parse_task

TASKS = Path(__file__).resolve().parents[2] / "tasks" / "multi"


def run(name, tmp_path_factory, text=None):
    text = text or (TASKS / f"{name}.yaml").read_text()
    task = parse_task(text, f"{name}.yaml")
    simulation = Simulation(task)
    out = tmp_path_factory.mktemp(name)
    return Runner(task, text, simulation.backend(), out, echo=lambda line: None, truth=simulation).run()


@pytest.fixture(scope="module")
def fill_and_grade_run(tmp_path_factory):
    return run("fill_and_grade", tmp_path_factory)


@pytest.fixture(scope="module")
def fill_and_grade(fill_and_grade_run):
    return fill_and_grade_run.summary


def test_fill_and_grade_reaches_a_pe_of_5_mm(fill_and_grade):
    assert fill_and_grade["initial_pe_mm"] > 10
    assert fill_and_grade["final"]["pe_mm"] <= 5.0


def test_fill_and_grade_plasters_the_trench_then_grades_the_mound(fill_and_grade):
    skills = [record["skill"] for record in fill_and_grade["iterations"]]
    assert skills[0] == "plastering" and "grading" in skills
    assert skills.index("grading") > skills.index("plastering")
    first = fill_and_grade["iterations"][0]
    assert "deficit_left" in first["reason"]


def test_fill_and_grade_accounts_for_every_kilogram(fill_and_grade):
    books = fill_and_grade["material_balance"]
    assert books["released_kg"] > 0.5  # the trench holds about 0.6 kg of wet fill
    assert books["box_kg"] == pytest.approx(books["box_start_kg"] + books["released_kg"], rel=1e-9)
    assert books["supplied_kg"] == pytest.approx(books["released_kg"] + books["on_tool_kg"], rel=1e-9)


def test_grading_alone_on_the_fill_task_is_refused_before_the_robot_moves():
    text = (TASKS / "fill_and_grade.yaml").read_text()
    alone = "\n".join(line for line in text.splitlines() if "plastering:" not in line)
    with pytest.raises(TaskFileError) as info:
        parse_task(alone, "fill_grade_only.yaml")
    (issue,) = info.value.issues
    assert issue.path == "initial" and "below the desired profile" in issue.message
    assert "Assumption 1" in issue.message and "plastering" in issue.message


@pytest.fixture(scope="module")
def grade_only_run(tmp_path_factory):
    return run("grade_only", tmp_path_factory)


@pytest.fixture(scope="module")
def smoothing_pair(tmp_path_factory, grade_only_run):
    return run("grade_then_smooth", tmp_path_factory).summary, grade_only_run.summary


def test_smoothing_runs_once_grading_has_met_the_pe_objective(smoothing_pair):
    smoothed, _ = smoothing_pair
    skills = [record["skill"] for record in smoothed["iterations"]]
    assert skills[0] == "grading" and "smoothing" in skills
    first = skills.index("smoothing")
    assert all(skill == "grading" for skill in skills[:first])
    assert "within_pe_band" in smoothed["iterations"][first]["reason"]


def test_smoothing_leaves_pe_no_more_than_10_percent_worse(smoothing_pair):
    smoothed, alone = smoothing_pair
    assert smoothed["final"]["pe_mm"] <= 1.10 * alone["final"]["pe_mm"]


def test_smoothing_lowers_ra_by_30_percent(smoothing_pair):
    smoothed, alone = smoothing_pair
    assert smoothed["final"]["ra_mm"] <= 0.70 * alone["final"]["ra_mm"]


def test_grading_alone_stops_with_the_ridges_it_left(smoothing_pair):
    _, alone = smoothing_pair
    assert alone["stop_reason"] == "no_progress" and "excess_left" in alone["message"]
    assert alone["final"]["pe_mm"] < 1.0 < alone["initial_pe_mm"]  # the PE objective is met
    assert alone["final"]["ra_mm"] > 0.05  # the Ra objective is not


def test_grading_drops_its_angle_and_hits_the_force_limit_at_every_groove(grade_only_run):
    """The ridges' mechanism (README): over a groove Algorithm 1 turns the plate down to theta_min,
    it comes down onto its pile, and the force reaches the limit zone just past the groove."""
    data = read_csv(grade_only_run.folder / "telemetry" / "iteration_01.csv")
    in_pass = np.asarray(data["phase"]) == "pass"
    x = np.asarray(data["x_m"], float)
    task = parse_task((TASKS / "grade_only.yaml").read_text(), "grade_only.yaml")
    rake, start = task.initial, task.desired_profile().x_m[0]
    grooves = start + rake.groove_spacing * (0.5 + np.arange(10))  # the 10 groove centres of the bed

    def episode_starts(mask):
        xs = x[in_pass & mask]
        return xs[np.r_[True, np.diff(xs) > 0.005]]

    flat = episode_starts(np.asarray(data["theta_target_rad"], float) < np.radians(15))
    limit = episode_starts(np.asarray(data["zone"]) == "limit")
    assert flat.size == limit.size == grooves.size
    assert np.all((flat > grooves - 0.01) & (flat < grooves))  # the angle drops as the groove comes
    assert np.all((limit > grooves) & (limit < grooves + 0.01))  # the force peaks just past it


def test_fill_and_grade_telemetry_shows_the_release_in_plastering_passes_only(fill_and_grade_run):
    summary, folder = fill_and_grade_run.summary, fill_and_grade_run.folder
    for record in summary["iterations"]:
        data = read_csv(folder / "telemetry" / f"iteration_{record['iteration']:02d}.csv")
        released = np.nan_to_num(data["release_rate_m3_s"]).max()
        assert (released > 0) == (record["skill"] == "plastering")
