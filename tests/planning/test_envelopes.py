"""Material and tool envelopes on constructed profiles (skillgrade.planning, issue 16)."""

import math

import numpy as np
import pytest

from skillgrade.planning.material_envelope import MaterialLimits, material_envelope
from skillgrade.planning.stable_projection import stable_projection
from skillgrade.planning.tool_envelope import ToolLimits, tool_envelope
from skillgrade.sim.materials import PRESETS

X = np.arange(0.0, 0.6, 0.0025) + 0.00125


def limits(name):
    m = PRESETS[name]
    return MaterialLimits(m.repose_angle_rad, m.cohesion_pa, m.friction_angle_rad, m.unit_weight_n_m3)


def ramp(slope_deg, height_m, x0=0.2, base=0.1):
    """Level at ``base``, rising at ``slope_deg`` by ``height_m`` from ``x0``, then level."""
    run = height_m / math.tan(math.radians(slope_deg))
    return base + np.clip((X - x0) / run, 0, 1) * height_m


def test_a_gentle_profile_is_held_and_fits_the_plate():
    z = 0.1 + 0.01 * np.sin(X / 0.05)  # slopes up to 11 deg
    env, stretches = material_envelope(X, z, limits("S1"))
    assert stretches == [] and np.array_equal(env, z)
    env, stretches = tool_envelope(X, z, ToolLimits(0.1))
    assert stretches == [] and np.allclose(env, z)


def test_a_ramp_steeper_than_repose_is_laid_back_in_dry_sand():
    z = ramp(50, 0.04)
    env, stretches = material_envelope(X, z, limits("S1"))
    assert len(stretches) == 1
    s = stretches[0]
    assert math.degrees(s.slope_rad) == pytest.approx(50, abs=0.5)
    assert math.degrees(s.limit_rad) == pytest.approx(33)
    assert s.height_m == pytest.approx(0.04, abs=0.003)  # the sampled ends of the ramp are gentler
    assert s.x_start_m < 0.2 + 0.0025 and s.x_end_m > 0.2 + 0.04 / math.tan(math.radians(50)) - 0.0025
    assert np.all(env >= z)
    assert np.max(np.abs(np.diff(env) / np.diff(X))) <= math.tan(math.radians(33)) + 1e-9
    # laid back: the dry holdable profile of DESIGN §6
    hold = np.max(z[None, :] - math.tan(math.radians(33)) * np.abs(X[:, None] - X[None, :]), axis=1)
    assert np.allclose(env, hold)


def test_the_same_ramp_stands_in_cohesive_sand_when_its_face_is_short():
    z = ramp(50, 0.04)
    env, stretches = material_envelope(X, z, limits("S2"))  # H_c(50 deg) is metres
    assert stretches == [] and np.array_equal(env, z)


def test_a_face_taller_than_culmann_is_laid_back_to_the_steepest_stable_slope():
    weak = MaterialLimits(math.radians(33), 5.0, math.radians(33), 15000.0)
    z = ramp(80, 0.1)
    env, stretches = material_envelope(X, z, weak)
    assert len(stretches) == 1
    limit = stretches[0].limit_rad
    assert math.radians(33) < limit < math.radians(80)
    assert np.max(np.diff(env) / np.diff(X)) <= math.tan(limit) + 1e-9


def test_a_v_valley_narrower_than_the_plate_is_not_reached():
    z = 0.1 - np.clip(0.03 - np.abs(X - 0.3) * math.tan(math.radians(75)), 0, None)  # 16 mm wide, 30 mm deep
    tool = ToolLimits(0.1, math.radians(60))
    env, stretches = tool_envelope(X, z, tool)
    assert len(stretches) == 1
    s = stretches[0]
    assert s.x_start_m < 0.3 < s.x_end_m and s.max_gap_m > 0.005
    assert math.degrees(s.slope_rad) == pytest.approx(75, abs=1) and math.degrees(s.limit_rad) == pytest.approx(60)
    assert np.all(env >= z - 1e-12)
    # the same valley as wide as two plates, with 30 deg flanks: the plate follows it
    wide = 0.1 - np.clip(0.03 - np.abs(X - 0.3) * math.tan(math.radians(30)), 0, None)
    env, stretches = tool_envelope(X, wide, tool)
    assert stretches == [] and np.allclose(env, wide)


def test_a_rising_step_leaves_a_fillet_at_theta_max_and_a_falling_one_nothing():
    length, theta = 0.1, math.radians(60)
    rising = np.where(X < 0.3, 0.07, 0.12)
    env, stretches = tool_envelope(X, rising, ToolLimits(length, theta))
    assert len(stretches) == 1
    reach = min(0.05 / math.tan(theta), length * math.cos(theta))  # 28.9 mm
    assert stretches[0].x_end_m < 0.3 and stretches[0].x_start_m == pytest.approx(0.3 - reach, abs=0.003)
    before = (X < 0.3) & (X > 0.3 - reach + 0.003)
    first_high = X[X >= 0.3][0]
    assert np.allclose(env[before], 0.12 - (first_high - X[before]) * math.tan(theta))
    falling = np.where(X < 0.3, 0.12, 0.07)
    env, stretches = tool_envelope(X, falling, ToolLimits(length, theta))
    assert stretches == [] and np.array_equal(env, falling)


def test_yaw_stretches_the_profile_along_the_plate():
    rising = np.where(X < 0.3, 0.07, 0.12)
    square, _ = tool_envelope(X, rising, ToolLimits(0.1, math.radians(60)))
    yawed, _ = tool_envelope(X, rising, ToolLimits(0.1, math.radians(60), math.radians(35)))
    assert np.all(yawed <= square + 1e-12) and np.any(yawed < square - 1e-4)


def test_the_envelope_is_no_bound_where_a_failed_face_spreads_below_the_desired_line():
    z = ramp(50, 0.04)
    env, _ = material_envelope(X, z, limits("S1"))
    projection = stable_projection(X, z, limits("S1"), 0.0025)
    assert np.all(env >= z)  # the envelope never goes below; the projection goes both ways
    assert np.any(projection < z - 0.005) and np.any(projection > z + 0.005)
    assert np.sqrt(np.mean((projection - z) ** 2)) < 0.75 * np.sqrt(np.mean((env - z) ** 2))
