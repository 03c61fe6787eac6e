import math

import numpy as np
import pytest

from skillgrade.robot.angle_bounds import (
    THETA_CAP_RAD,
    ThetaMaxTable,
    theta_max,
    theta_min,
)
from skillgrade.robot.link_clearance import LinkClearance
from skillgrade.world_model.heightmap import GridSpec, HeightMap
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry, ToolPose

TOOL = ToolGeometry()
X = np.linspace(0.0, 0.85, 341)


def _ramp(start_x: float, slope_deg: float) -> Profile:
    return Profile(X, 0.1 + np.clip(X - start_x, 0, None) * math.tan(math.radians(slope_deg)))


def test_theta_min_is_zero_on_a_flat_or_falling_profile():
    assert theta_min(Profile(X, np.full_like(X, 0.1)), 0.4, TOOL) == 0.0
    assert theta_min(Profile(X, 0.3 - 0.2 * X), 0.4, TOOL) == 0.0


@pytest.mark.parametrize("slope_deg", [5.0, 20.0, 45.0])
def test_theta_min_is_the_slope_of_a_ramp_starting_at_p_control(slope_deg):
    theta = theta_min(_ramp(0.4, slope_deg), 0.4, TOOL)
    assert math.degrees(theta) == pytest.approx(slope_deg, abs=0.02)


def test_theta_min_sees_a_ramp_only_within_the_plate_footprint():
    """A 20 deg ramp starting 5 cm ahead: the plate's leading edge just clears it (10.16 deg)."""
    th = theta_min(_ramp(0.45, 20.0), 0.4, TOOL)
    reach = TOOL.length_m * math.cos(th)
    ramp_height = (reach - 0.05) * math.tan(math.radians(20))
    assert TOOL.length_m * math.sin(th) == pytest.approx(ramp_height, abs=1e-5)
    assert theta_min(_ramp(0.52, 20.0), 0.4, TOOL) == 0.0  # beyond the 10 cm plate


def test_theta_min_grows_when_the_tool_is_lower_and_shrinks_when_higher():
    ramp = _ramp(0.4, 20.0)
    lower, on, higher = (theta_min(ramp, 0.4, TOOL, z_m=z) for z in (0.09, None, 0.11))
    assert lower > on > higher


def test_no_plate_point_cuts_the_profile_at_theta_min():
    rng = np.random.default_rng(5)
    knots = 0.1 + 0.04 * rng.standard_normal(15)
    desired = Profile(X, np.interp(X, np.linspace(0, 0.85, 15), knots))
    for x in np.linspace(0.125, 0.725, 25):
        th = theta_min(desired, x, TOOL)
        pose = ToolPose(x, 0.33, desired.height_at(x), th)
        s = np.linspace(1e-6, TOOL.length_m, 400)
        px, pz = pose.along_plate(s)
        assert np.all(pz >= desired.height_at(px) - 1e-4)


def _map(behind_m: float, x_control: float = 0.425, tool_z: float = 0.1) -> HeightMap:
    grid = GridSpec.covering(0.85, 0.66, 0.005)
    z = np.full(grid.shape, tool_z)
    z[:, grid.x_centres_m < x_control] = tool_z + behind_m
    return HeightMap(grid, z)


def test_theta_max_is_the_cap_over_flat_material(gen3, gen3_ik):
    result = theta_max(gen3, ToolPose(0.425, 0.33, 0.1, 0.0), _map(0.0), ik=gen3_ik)
    assert result.theta_max_rad == THETA_CAP_RAD and result.limited_by == "cap"


def test_theta_max_shrinks_when_material_behind_the_tool_is_raised(gen3, gen3_ik):
    pose = ToolPose(0.425, 0.33, 0.1, 0.0)
    cap = math.radians(89.0)
    values = [
        theta_max(gen3, pose, _map(h), cap_rad=cap, ik=gen3_ik).theta_max_rad
        for h in (0.0, 0.02, 0.04, 0.06)
    ]
    assert values[0] == cap
    assert all(a > b for a, b in zip(values, values[1:])), [math.degrees(v) for v in values]


def test_at_theta_max_no_link_touches_and_just_above_one_does(gen3, gen3_ik):
    pose = ToolPose(0.425, 0.33, 0.1, 0.0)
    hm = _map(0.03)
    result = theta_max(gen3, pose, hm, cap_rad=math.radians(89.0), ik=gen3_ik)
    assert result.limited_by == "links"
    clearance = LinkClearance(gen3, hm)
    assert not clearance.touches(result.q, pose.x_m)
    steeper = ToolPose(0.425, 0.33, 0.1, result.theta_max_rad + math.radians(1.0))
    above = gen3_ik.solve(steeper, q0=result.q)
    assert clearance.touches(above.q, pose.x_m)


def test_material_ahead_of_p_control_is_ignored(gen3, gen3_ik):
    grid = GridSpec.covering(0.85, 0.66, 0.005)
    z = np.full(grid.shape, 0.1)
    z[:, grid.x_centres_m > 0.43] = 0.16  # a bank ahead, under the plate's path
    result = theta_max(gen3, ToolPose(0.425, 0.33, 0.1, 0.0), HeightMap(grid, z), ik=gen3_ik)
    assert result.limited_by == "cap"


def test_table_reads_the_conservative_neighbour(gen3, gen3_ik):
    path = Profile(np.array([0.3, 0.425, 0.55]), np.array([0.1, 0.1, 0.1]))
    grid = GridSpec.covering(0.85, 0.66, 0.005)
    z = np.full(grid.shape, 0.1)
    x = grid.x_centres_m
    z[:, (x > 0.35) & (x < 0.425)] = 0.14  # a bank behind x = 0.425 only
    table = ThetaMaxTable.build(gen3, HeightMap(grid, z), path, 0.33, ik=gen3_ik)
    assert table.theta_max_rad[0] == THETA_CAP_RAD and table.theta_max_rad[1] < THETA_CAP_RAD
    assert table.at(0.35) == table.theta_max_rad[1] == table.at(0.5)
    assert table.at(0.0) == THETA_CAP_RAD


def test_segment_box_distance_matches_dense_sampling():
    from skillgrade.robot.link_clearance import _segment_box_distance

    rng = np.random.default_rng(11)
    centre = rng.uniform(-0.1, 0.1, (200, 3))
    half = rng.uniform(0.001, 0.05, (200, 3))
    for _ in range(10):
        a, b = rng.uniform(-0.2, 0.2, 3), rng.uniform(-0.2, 0.2, 3)
        t = np.linspace(0, 1, 4001)
        p = a[None, :] + t[:, None] * (b - a)[None, :]
        gap = np.maximum(np.abs(p[:, None, :] - centre[None]) - half[None], 0.0)
        dense = np.sqrt((gap**2).sum(axis=2)).min(axis=0)
        np.testing.assert_allclose(_segment_box_distance(a, b, centre, half), dense, atol=1e-4)


def test_theta_min_is_the_smallest_clear_angle():
    """Below the closed-form theta_min by a tenth of a degree, some plate point is buried."""
    rng = np.random.default_rng(11)
    knots = 0.1 + 0.03 * rng.standard_normal(25)
    desired = Profile(X, np.interp(X, np.linspace(0, 0.85, 25), knots))
    s = np.linspace(1e-6, TOOL.length_m, 2000)
    checked = 0
    for x in np.linspace(0.125, 0.725, 40):
        th = theta_min(desired, x, TOOL)
        if th < math.radians(0.2):
            continue
        px, pz = ToolPose(x, 0.33, desired.height_at(x), th - math.radians(0.1)).along_plate(s)
        assert np.any(pz < desired.height_at(px) - 1e-7)
        checked += 1
    assert checked > 10


def test_theta_min_equals_the_numpy_reference_to_the_bit():
    """The compiled theta_min against the numpy one it replaced, on random hilly profiles, at
    random tool positions and heights (on, under and over the profile) and clearances."""
    from tests.robot.theta_min_reference import theta_min_reference

    rng = np.random.default_rng(12)
    for trial in range(40):
        knots = 0.1 + 0.05 * rng.standard_normal(rng.integers(3, 20))
        desired = Profile(X, np.interp(X, np.linspace(0, 0.85, knots.size), knots))
        tool = ToolGeometry(length_m=float(rng.choice([0.05, 0.10, 0.2])))
        for x in np.concatenate((rng.uniform(-0.05, 0.9, 40), X[rng.integers(0, X.size, 10)])):
            z = None if rng.random() < 0.3 else float(desired.height_at(x) + rng.normal(0, 0.01))
            clearance = 0.0 if rng.random() < 0.5 else float(rng.uniform(0, 0.005))
            expected = theta_min_reference(desired, float(x), tool, z_m=z, clearance_m=clearance)
            assert theta_min(desired, float(x), tool, z_m=z, clearance_m=clearance) == expected


def test_link_clearance_decides_as_the_numpy_reference(gen3, gen3_ik):
    """The compiled clearance test against the numpy one it replaced (issue 12), on rough maps
    with the arm at angles and positions around contact: every decision is the same, and so is
    every distance of the exact search (to the bit but for the order of a 3-term sum)."""
    from skillgrade.robot.link_clearance import _segment_box_distance
    from tests.robot.clearance_reference import LinkClearanceReference, _segment_box_distance_reference

    rng = np.random.default_rng(21)
    grid = GridSpec.covering(0.85, 0.66, 0.0025)
    decisions = []
    for trial in range(4):
        hm = HeightMap(grid, 0.1 + 0.1 * rng.random() * rng.random(grid.shape))
        fast, reference = LinkClearance(gen3, hm), LinkClearanceReference(gen3, hm)
        for theta_deg in rng.uniform(10, 85, 8):
            x = float(rng.uniform(0.2, 0.65))
            q = gen3_ik.solve(ToolPose(x, 0.33, 0.14, math.radians(theta_deg))).q
            decided = fast.touches(q, x)
            assert decided == reference.touches(q, x)
            decisions.append(decided)
    assert any(decisions) and not all(decisions)
    centre, half = rng.uniform(-0.1, 0.1, (500, 3)), rng.uniform(0.001, 0.05, (500, 3))
    a, b = rng.uniform(-0.2, 0.2, 3), rng.uniform(-0.2, 0.2, 3)
    np.testing.assert_allclose(
        _segment_box_distance(a, b, centre, half), _segment_box_distance_reference(a, b, centre, half),
        rtol=1e-15, atol=0,
    )


# --- a yawed plate (issue 15): both bounds in the plate's own vertical plane ---

YAW = math.radians(35)


def test_at_zero_yaw_theta_min_is_the_paper_bound_to_the_bit():
    rng = np.random.default_rng(13)
    knots = 0.1 + 0.04 * rng.standard_normal(15)
    desired = Profile(X, np.interp(X, np.linspace(0, 0.85, 15), knots))
    for x in np.linspace(0.125, 0.725, 30):
        assert theta_min(desired, x, TOOL, psi_rad=0.0) == theta_min(desired, x, TOOL)


@pytest.mark.parametrize("slope_deg", [5.0, 20.0, 45.0])
def test_a_yawed_plate_sees_a_ramp_flattened_by_the_cosine_of_its_yaw(slope_deg):
    """Along (cos psi, sin psi) a ramp rising along x at alpha rises at atan(tan alpha cos psi)."""
    theta = theta_min(_ramp(0.4, slope_deg), 0.4, TOOL, psi_rad=YAW)
    expected = math.atan(math.tan(math.radians(slope_deg)) * math.cos(YAW))
    assert theta == pytest.approx(expected, abs=math.radians(0.02))
    with pytest.raises(ValueError):
        theta_min(_ramp(0.4, slope_deg), 0.4, TOOL, psi_rad=math.pi / 2)


def test_no_point_of_the_yawed_plate_cuts_the_profile_at_theta_min():
    """The plate's centre line, p_control + s x_T with x_T = (cos th cos psi, ., sin th), stays
    above the desired profile at theta_min, and cuts it a tenth of a degree below."""
    rng = np.random.default_rng(5)
    knots = 0.1 + 0.04 * rng.standard_normal(15)
    desired = Profile(X, np.interp(X, np.linspace(0, 0.85, 15), knots))
    s = np.linspace(1e-6, TOOL.length_m, 2000)
    below = 0
    for x in np.linspace(0.125, 0.725, 25):
        th = theta_min(desired, x, TOOL, psi_rad=-YAW)
        z0 = desired.height_at(x)
        for angle, cut in ((th, False), (th - math.radians(0.1), True)):
            px = x + s * math.cos(angle) * math.cos(YAW)
            pz = z0 + s * math.sin(angle)
            buried = np.any(pz < desired.height_at(px) - 1e-7)
            if cut and th > math.radians(0.2):
                assert buried
                below += 1
            elif not cut:
                assert np.all(pz >= desired.height_at(px) - 1e-4)
    assert below > 5


def _behind_yawed_edge(grid, x_c, y_c, psi):
    xs, ys = np.meshgrid(grid.x_centres_m, grid.y_centres_m)
    return (xs - x_c) * math.cos(psi) + (ys - y_c) * math.sin(psi) < 0


@pytest.mark.parametrize("psis, seed", [((0.0,), 2), ((YAW, -YAW, math.radians(60)), 3)], ids=["square", "yawed"])
def test_link_clearance_agrees_with_a_brute_force_check(gen3, gen3_ik, psis, seed):
    """'Behind' is behind the vertical plane of the (yawed) edge through p_control."""
    from skillgrade.robot.link_clearance import _segment_box_distance

    rng = np.random.default_rng(seed)
    grid = GridSpec.covering(0.85, 0.66, 0.01)
    hm = HeightMap(grid, 0.1 + 0.08 * rng.random(grid.shape))
    clearance = LinkClearance(gen3, hm)
    xs, ys = np.meshgrid(grid.x_centres_m, grid.y_centres_m)
    outcomes = []
    for psi in psis:
        for theta_deg in (20, 50, 80):
            for x in (0.3, 0.5):
                q = gen3_ik.solve(ToolPose(x, 0.33, 0.14, math.radians(theta_deg), psi)).q
                behind = _behind_yawed_edge(grid, x, 0.33, psi)
                centre = np.column_stack((xs[behind], ys[behind], hm.z_m[behind] / 2))
                half = np.column_stack((np.full(centre.shape[0], 0.005),) * 2 + (hm.z_m[behind] / 2,))
                brute = False
                for capsule, m in zip(gen3.capsules, gen3.capsule_placements(q)):
                    axis = m.rotation[:, 2] * capsule.half_length_m
                    d = _segment_box_distance(m.translation - axis, m.translation + axis, centre, half)
                    brute |= bool(d.min() < capsule.radius_m)
                assert clearance.touches(q, x, psi, 0.33) == brute
                outcomes.append(brute)
                if psi == 0.0:  # at zero yaw the half-plane is x < x_control, whatever y
                    assert clearance.touches(q, x) == brute
    assert any(outcomes) and not all(outcomes)


def _yawed_bank(height_m, psi, ahead=False):
    grid = GridSpec.covering(0.85, 0.66, 0.005)
    z = np.full(grid.shape, 0.1)
    behind = _behind_yawed_edge(grid, 0.425, 0.33, psi)
    z[~behind if ahead else behind] = 0.1 + height_m
    return HeightMap(grid, z)


def test_theta_max_of_a_yawed_plate_solves_the_yawed_pose_and_sees_behind_its_edge(gen3, gen3_ik):
    """Material raised behind the yawed edge limits the angle through the links, at the IK pose of
    that yaw; raised ahead of it (under the plate's path) it does not."""
    pose = ToolPose(0.425, 0.33, 0.1, 0.0, YAW)
    cap = math.radians(89.0)
    limited = theta_max(gen3, pose, _yawed_bank(0.03, YAW), cap_rad=cap, ik=gen3_ik)
    assert limited.limited_by == "links" and limited.theta_max_rad < cap
    assert gen3.tool_pose(limited.q).psi_rad == pytest.approx(YAW, abs=1e-3)
    clearance = LinkClearance(gen3, _yawed_bank(0.03, YAW))
    assert not clearance.touches(limited.q, pose.x_m, YAW, pose.y_m)
    steeper = ToolPose(0.425, 0.33, 0.1, limited.theta_max_rad + math.radians(1.0), YAW)
    assert clearance.touches(gen3_ik.solve(steeper, q0=limited.q).q, pose.x_m, YAW, pose.y_m)
    ahead = theta_max(gen3, pose, _yawed_bank(0.06, YAW, ahead=True), ik=gen3_ik)
    assert ahead.limited_by == "cap"


def test_a_yawed_table_samples_the_yawed_poses(gen3, gen3_ik):
    path = Profile(np.array([0.3, 0.425, 0.55]), np.array([0.1, 0.1, 0.1]))
    hm = _yawed_bank(0.04, YAW)
    yawed = ThetaMaxTable.build(gen3, hm, path, 0.33, ik=gen3_ik, psi_rad=YAW)
    single = theta_max(gen3, ToolPose(0.425, 0.33, 0.1, 0.0, YAW), hm, ik=gen3_ik)
    assert yawed.theta_max_rad[1] == pytest.approx(single.theta_max_rad, abs=math.radians(0.5))
    assert yawed.theta_max_rad[1] < THETA_CAP_RAD
