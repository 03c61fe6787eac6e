import math

import numpy as np
import pytest

from skillgrade.robot.reachability import check_reachable, poses_along_x


def test_reachable_line(gen3, gen3_ik):
    path = poses_along_x(np.linspace(0.125, 0.725, 31), 0.1, math.radians(30), 0.33)
    report = check_reachable(gen3, path, gen3_ik)
    assert report.reachable and report.unreachable_x_ranges_m == []
    assert report.max_position_error_m < 1e-3
    assert report.describe() == "path reachable"


def test_unreachable_stretch_is_reported_with_its_x_range(gen3, gen3_ik):
    """A line running 1.2 m past the arm's far side leaves its reach (902 mm) at one end."""
    x = np.linspace(0.125, 1.925, 37)  # 5 cm steps
    report = check_reachable(gen3, poses_along_x(x, 0.1, math.radians(30), 0.33), gen3_ik)
    assert not report.reachable
    assert len(report.unreachable_x_ranges_m) == 1
    first, last = report.unreachable_x_ranges_m[0]
    assert last == pytest.approx(1.925)
    assert 0.725 < first < 1.4  # the default line is reachable, the far end is not
    assert "unreachable over x" in report.describe()


def test_unreachable_middle_stretch_is_found(gen3, gen3_ik):
    """Poses 0.5 m above the box in the middle of the line: two reachable ends, one gap."""
    x = np.linspace(0.125, 0.725, 25)
    z = np.where((x > 0.35) & (x < 0.5), 0.95, 0.1)
    report = check_reachable(gen3, poses_along_x(x, z, math.radians(30), 0.33), gen3_ik)
    gap = x[(x > 0.35) & (x < 0.5)]
    assert report.unreachable_x_ranges_m == [(pytest.approx(gap[0]), pytest.approx(gap[-1]))]


# --- yawed paths (issue 15): a yaw the arm cannot hold is refused before any motion ---

DEFAULT_PASS_X = np.arange(0.20, 0.6501, 0.01)  # tasks/default.yaml: the desired x range


def test_a_yaw_the_arm_cannot_hold_is_refused_naming_the_yaw_and_why(gen3, gen3_ik):
    """The plate turned 135 deg (facing back towards -x, away from the arm) at 60 deg, 20 cm up:
    the far part of the default pass needs the shoulder past its limit. The same path square to
    the travel direction is reachable: it is the yaw that is refused."""
    path = poses_along_x(DEFAULT_PASS_X, 0.20, math.radians(60), 0.33, math.radians(135))
    report = check_reachable(gen3, path, gen3_ik)
    assert not report.reachable
    (first, last), = report.unreachable_x_ranges_m
    assert 0.25 < first < 0.45 and last == pytest.approx(0.65)
    (shortfall,) = report.shortfalls
    assert shortfall.pose.psi_rad == pytest.approx(math.radians(135))
    assert shortfall.position_error_m > 0.05  # centimetres short: no borderline case
    assert [name for name, _, _ in shortfall.joints_at_limit][0] == "joint_2"
    text = report.describe()
    assert text.startswith("path unreachable over x 0.") and "at yaw 135 deg" in text
    assert "joint_2 at its limit" in text and "mm and" in text, text
    square = poses_along_x(DEFAULT_PASS_X, 0.20, math.radians(60), 0.33)
    assert check_reachable(gen3, square, gen3_ik).reachable


def test_yaws_the_gen3_holds_along_the_default_pass_are_reachable(gen3, gen3_ik):
    for psi_deg in (-45.0, -35.0, 35.0, 45.0):
        for theta_deg in (10.0, 60.0):
            path = poses_along_x(DEFAULT_PASS_X, 0.10, math.radians(theta_deg), 0.33, math.radians(psi_deg))
            report = check_reachable(gen3, path, gen3_ik)
            assert report.reachable, report.describe()
            assert report.shortfalls == []


def test_out_of_reach_names_no_joint_limit(gen3, gen3_ik):
    x = np.linspace(0.125, 1.925, 37)
    report = check_reachable(gen3, poses_along_x(x, 0.1, math.radians(30), 0.33), gen3_ik)
    (shortfall,) = report.shortfalls
    assert shortfall.pose.x_m == pytest.approx(1.925) and shortfall.position_error_m > 0.5
    assert "at yaw 0 deg" in report.describe() and "no joint at its limit (out of reach)" in report.describe()


def test_a_zero_yaw_path_is_the_path_of_before(gen3, gen3_ik):
    """poses_along_x without a yaw gives the square plate's poses; with an explicit 0 the same IK."""
    default = poses_along_x(DEFAULT_PASS_X, 0.1, math.radians(30), 0.33)
    explicit = poses_along_x(DEFAULT_PASS_X, 0.1, math.radians(30), 0.33, 0.0)
    assert default == explicit and all(p.psi_rad == 0.0 for p in default)
    a, b = check_reachable(gen3, default, gen3_ik), check_reachable(gen3, explicit, gen3_ik)
    assert all(np.array_equal(qa, qb) for qa, qb in zip(a.configurations, b.configurations))


def test_the_yaw_may_vary_per_pose():
    psi = np.radians([0.0, 10.0, 20.0])
    poses = poses_along_x(np.array([0.2, 0.3, 0.4]), 0.1, 0.5, 0.33, psi)
    assert [p.psi_rad for p in poses] == pytest.approx(list(psi))
