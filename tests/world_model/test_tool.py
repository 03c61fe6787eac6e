import math

import numpy as np
import pytest

from skillgrade.world_model.tool import ToolGeometry, ToolPose


def test_plate_rises_forward_from_the_trailing_edge():
    tool = ToolGeometry(length_m=0.10)
    pose = ToolPose(x_m=0.2, y_m=0.33, z_m=0.05, theta_rad=math.radians(30))
    x_front, z_front = pose.leading_edge(tool)
    assert x_front == pytest.approx(0.2 + 0.1 * math.cos(math.radians(30)))
    assert z_front == pytest.approx(0.05 + 0.05)


def test_lower_surface_is_infinite_outside_the_footprint():
    tool = ToolGeometry(length_m=0.10)
    pose = ToolPose(0.2, 0.33, 0.05, math.radians(45))
    z = pose.lower_surface_height(np.array([0.19, 0.2, 0.25, 0.27, 0.3]), tool)
    assert z[0] == np.inf and z[-1] == np.inf
    assert z[1:4] == pytest.approx([0.05, 0.10, 0.12])


def test_geometry_refuses_non_physical_values():
    with pytest.raises(ValueError):
        ToolGeometry(width_m=0.0)
    with pytest.raises(ValueError):
        ToolGeometry(mass_kg=-1.0)


def test_toward_interpolates_every_coordinate():
    a, b = ToolPose(0.1, 0.3, 0.2, 0.5), ToolPose(0.3, 0.5, 0.1, 0.7)
    assert a.toward(b, 0.0) == a and a.toward(b, 1.0) == b
    mid = a.toward(b, 0.5)
    assert (mid.x_m, mid.y_m, mid.z_m, mid.theta_rad) == pytest.approx((0.2, 0.4, 0.15, 0.6))


def test_a_yawed_plate_reaches_further_along_x_on_both_sides():
    plate = ToolGeometry(width_m=0.15, length_m=0.10)
    assert plate.x_reach_m(0.0) == (0.0, 0.10)
    behind, ahead = plate.x_reach_m(math.radians(45))
    assert behind == pytest.approx(0.075 * math.sqrt(0.5))
    assert ahead == pytest.approx(0.10 * math.sqrt(0.5) + 0.075 * math.sqrt(0.5))
    assert plate.x_reach_m(math.radians(-45)) == pytest.approx((behind, ahead))
