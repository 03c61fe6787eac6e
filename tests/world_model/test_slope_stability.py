"""Culmann's critical height, shared by the simulator's intact failure and the feasibility plan."""

import math

import numpy as np
import pytest

from skillgrade.sim import intact_failure
from skillgrade.world_model.slope_stability import culmann_stable_height_m, steepest_stable_slope_rad

C, PHI, GAMMA = 250.0, math.radians(35), 1565.0 * 9.81


def test_the_simulator_uses_the_same_function():
    assert intact_failure.culmann_stable_height_m is culmann_stable_height_m


def test_vertical_face_is_rankine():
    h = culmann_stable_height_m(np.array([math.pi / 2]), C, PHI, GAMMA)[0]
    assert h == pytest.approx(4 * C / GAMMA * math.tan(math.pi / 4 + PHI / 2))


def test_steepest_stable_slope_inverts_the_height():
    i = math.radians(70)
    h = float(culmann_stable_height_m(np.array([i]), C, PHI, GAMMA)[0])
    assert steepest_stable_slope_rad(h, C, PHI, GAMMA, math.radians(40)) == pytest.approx(i, abs=1e-9)
    assert steepest_stable_slope_rad(0.01, C, PHI, GAMMA, math.radians(40)) == math.pi / 2
    assert steepest_stable_slope_rad(1.0, 0.0, PHI, GAMMA, math.radians(33)) == math.radians(33)
