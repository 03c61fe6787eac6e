"""Clear-accumulation's trigger: a shift the last working pass left near a desired hill."""

import numpy as np

from skillgrade.skills.base import WorldSnapshot
from skillgrade.skills.clear_accumulation.description import CLEAR_ACCUMULATION, ClearAccumulationParams
from skillgrade.world_model.blackboard import IterationRecord
from skillgrade.world_model.events import EmergenceEvent
from skillgrade.world_model.profile import Profile

X = np.linspace(0.2, 0.65, 181)
HILLS = Profile(X, 0.1 + 0.02 * np.sin((X - 0.2) / 0.45 * 3 * np.pi))  # crests at 0.275 m and 0.575 m


def record(iteration, skill="grading"):
    return IterationRecord(iteration, skill, "", 0.01, 0.0, 10.0, 0.0, 0.0, 0.0)


def world(events, history, iteration):
    return WorldSnapshot(HILLS, HILLS.shifted(0.005), ClearAccumulationParams(), task_desired=HILLS,
                         events=tuple(events), history=tuple(history), iteration=iteration)


def shift(a, b, height_m, iteration=2):
    return EmergenceEvent("accumulation_shift", iteration, (a, b), height_m, "m")


def test_the_shifts_of_the_last_working_pass_near_a_hill_largest_first():
    events = [shift(0.29, 0.31, 0.004), shift(0.58, 0.60, 0.009), shift(0.27, 0.28, 0.02, iteration=1)]
    found = CLEAR_ACCUMULATION.recovery.find(world(events, [record(1), record(2)], 2))
    assert [s.x_range_m for s in found] == [(0.58, 0.60), (0.29, 0.31)]
    assert "on the hill at 0.57" in found[0].reason


def test_a_shift_in_a_valley_far_from_any_hill_is_left_to_grading():
    found = CLEAR_ACCUMULATION.recovery.find(world([shift(0.41, 0.44, 0.01)], [record(1), record(2)], 2))
    assert found == []


def test_it_does_not_chase_the_piles_of_its_own_clearing_pass():
    history = [record(1), record(2, "clear_accumulation")]
    assert CLEAR_ACCUMULATION.recovery.find(world([shift(0.58, 0.60, 0.009)], history, 2)) == []
