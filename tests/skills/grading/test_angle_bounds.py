"""The grading pass's angle bounds: theta_min anticipated along the pass (angle.anticipation)."""

import numpy as np
import pytest

from skillgrade.robot.angle_bounds import theta_min
from skillgrade.skills.grading.angle_bounds import anticipated_theta_min
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry

X = np.linspace(0.1, 0.7, 241)
TOOL = ToolGeometry(width_m=0.15, length_m=0.10)
# level at 10 cm, then a 45 deg rise from x = 0.40 m to 15 cm
DESIRED = Profile(X, np.clip(0.10 + (X - 0.40), 0.10, 0.15))


def test_without_anticipation_it_is_theta_min_at_the_tool():
    assert anticipated_theta_min(DESIRED, TOOL, 0.25, 0.10, 0.0) == theta_min(DESIRED, 0.25, TOOL, z_m=0.10)
    assert anticipated_theta_min(DESIRED, TOOL, 0.25, 0.10, 0.0) == 0.0  # the rise is out of reach


def test_anticipation_takes_the_demand_of_the_rise_the_tool_is_heading_for():
    ahead = anticipated_theta_min(DESIRED, TOOL, 0.25, 0.10, 0.08)
    assert ahead == pytest.approx(theta_min(DESIRED, 0.33, TOOL, z_m=0.10)) and ahead > 0.0


def test_anticipation_never_lowers_the_bound():
    on_flank = theta_min(DESIRED, 0.40, TOOL, z_m=0.10)
    assert anticipated_theta_min(DESIRED, TOOL, 0.40, 0.10, 0.08) >= on_flank > 0.0


def test_a_tool_below_the_desired_height_reads_it_from_the_desired_height():
    assert anticipated_theta_min(DESIRED, TOOL, 0.30, 0.095, 0.0) == theta_min(DESIRED, 0.30, TOOL, z_m=0.10)
