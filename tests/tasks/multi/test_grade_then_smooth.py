"""``tasks/multi/grade_then_smooth.yaml`` against ``grade_only.yaml`` end to end: smoothing takes over
once grading has met its PE objective (issue 7, item 4)."""

import re

import numpy as np
import pytest

from skillgrade.run.run_folder import read_csv
from skillgrade.task import parse_task
from tests.tasks.multi.runs import TASKS, run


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


#: Seeds of the Ra claim besides the tasks' own (31). One seed's ratio is within the run-to-run
#: spread: 0.69, 0.58 and 0.46 at seeds 31-33 before issue 15, 0.71, 0.57 and 0.47 after it (the
#: arm's yaw read back), so the claim is the mean over three.
MORE_SEEDS = (32, 33)


def with_seed(name: str, seed: int) -> str:
    return re.sub(r"^seed: \d+", f"seed: {seed}", (TASKS / f"{name}.yaml").read_text(), flags=re.M)


def test_smoothing_lowers_ra_by_30_percent_over_three_seeds(smoothing_pair, tmp_path_factory):
    ratios = [smoothing_pair[0]["final"]["ra_mm"] / smoothing_pair[1]["final"]["ra_mm"]]
    for seed in MORE_SEEDS:
        smoothed, alone = (
            run(name, tmp_path_factory, with_seed(name, seed)).summary["final"]
            for name in ("grade_then_smooth", "grade_only")
        )
        ratios.append(smoothed["ra_mm"] / alone["ra_mm"])
    assert max(ratios) < 1.0  # every seed's smoothing lowers Ra
    assert np.mean(ratios) <= 0.70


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
