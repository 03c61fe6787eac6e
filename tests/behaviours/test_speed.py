"""Speed rule: every band of Table I, its edges, the fixed mode, and the optional climb cap."""

import numpy as np
import pytest

from skillgrade.behaviours import keys
from skillgrade.behaviours.speed import SpeedRule, climb_limited_speed, scheduled_speed
from skillgrade.skills.grading.params import SpeedParams
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile
from tests.behaviours.helpers import X, board_with, flat, tick, tool_state

TABLE_I = SpeedParams()


@pytest.mark.parametrize(
    "error_mm, speed_mm_s",
    [(-3.0, 5), (0.0, 5), (1.99, 5), (2.0, 10), (4.9, 10), (5.0, 20), (9.9, 20), (10.0, 30), (55.0, 30)],
)
def test_every_band_of_table_1(error_mm, speed_mm_s):
    assert scheduled_speed(error_mm * 1e-3, TABLE_I) == pytest.approx(speed_mm_s * 1e-3)


def test_fixed_speed():
    assert scheduled_speed(0.05, SpeedParams(mode="fixed", fixed_speed=0.005)) == 0.005


def test_behaviour_uses_the_measured_profile_at_the_tool():
    board_with(tool_state=tool_state(x_m=0.4, z_m=0.1), measured_profile=flat(0.107), desired_profile=flat(0.100))
    assert tick(SpeedRule(TABLE_I)).name == "SUCCESS"
    assert BoardAccess("r", read=(keys.PROGRESS_SPEED,)).get(keys.PROGRESS_SPEED) == pytest.approx(0.020)


CLIMB = SpeedParams(max_climb_rate=0.005, climb_lookahead=0.02)


def test_climb_cap_bounds_the_speed_by_the_steepest_desired_slope_ahead():
    ramp = Profile(X, np.where(X < 0.40, 0.10, 0.10 + 0.5 * (X - 0.40)))  # level, then rising 1 in 2
    assert climb_limited_speed(0.030, ramp, 0.30, CLIMB) == 0.030  # level within the lookahead
    assert climb_limited_speed(0.030, ramp, 0.39, CLIMB) == pytest.approx(0.005 / 0.5)  # the rise is 1 cm ahead
    assert climb_limited_speed(0.005, ramp, 0.45, CLIMB) == 0.005  # already slow enough
    falling = Profile(X, 0.2 - 0.5 * X)
    assert climb_limited_speed(0.030, falling, 0.30, CLIMB) == pytest.approx(0.010)  # descents too


def test_behaviour_applies_the_climb_cap_only_when_it_is_set():
    ramp = Profile(X, 0.05 + 0.5 * (X - X[0]))
    board_with(tool_state=tool_state(x_m=0.4, z_m=0.2), measured_profile=ramp.shifted(0.02), desired_profile=ramp)
    speed = BoardAccess("r", read=(keys.PROGRESS_SPEED,))
    tick(SpeedRule(TABLE_I))
    assert speed.get(keys.PROGRESS_SPEED) == pytest.approx(0.030)
    tick(SpeedRule(CLIMB))
    assert speed.get(keys.PROGRESS_SPEED) == pytest.approx(0.010)
