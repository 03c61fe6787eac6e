"""Setup: the world model is loaded and an unreachable task is refused before any motion, at every
plate angle and yaw the skills work at."""

import math

import numpy as np

from skillgrade.behaviours.setup import CheckReachable, LoadWorldModel
from skillgrade.robot.ik import DlsIk
from skillgrade.robot.models import load_arm
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile
from tests.behaviours.helpers import YawLimitedIk, flat, tick


def test_load_world_model_starts_empty():
    tick(LoadWorldModel(flat(0.1)))
    reader = BoardAccess("r", read=(wm.DESIRED_PROFILE, wm.TASK_STATE, wm.HISTORY, wm.EVENTS, wm.FORCE_LOG))
    assert reader.get(wm.DESIRED_PROFILE) == flat(0.1)
    assert reader.get(wm.TASK_STATE).iteration == 0 and reader.get(wm.HISTORY) == []


def test_reachable_path_passes():
    arm = load_arm("gen3")
    tick(LoadWorldModel(Profile(np.linspace(0.2, 0.65, 46), np.full(46, 0.1))))
    check = CheckReachable(arm, DlsIk(arm), 0.33, ((math.radians(45), 0.0), (math.radians(60), 0.0)))
    assert tick(check).name == "SUCCESS" and check.feedback_message == "path reachable"


def test_unreachable_stretch_is_refused_with_its_x_range():
    arm = load_arm("gen3", base_xyz_m=(-0.35, -0.10, 0.25))  # base far to the left of the box
    tick(LoadWorldModel(Profile(np.linspace(0.2, 0.8, 61), np.full(61, 0.1))))
    check = CheckReachable(arm, DlsIk(arm), 0.33, ((math.radians(45), 0.0),))
    assert tick(check).name == "FAILURE"
    assert "at 45 deg: path unreachable over x 0." in check.feedback_message


def test_the_path_is_checked_at_each_skills_yaw_and_an_unreachable_yaw_is_named():
    arm = load_arm("gen3")
    tick(LoadWorldModel(Profile(np.linspace(0.2, 0.65, 46), np.full(46, 0.1))))
    ik = YawLimitedIk(arm, math.radians(40))
    check = CheckReachable(arm, ik, 0.33, ((math.radians(45), 0.0), (math.radians(45), math.radians(-50))))
    assert tick(check).name == "FAILURE"
    assert sorted(set(np.round(np.degrees(ik.yaws)))) == [-50.0, 0.0]
    assert check.feedback_message.startswith(
        "at 45 deg, yaw 50 deg (casting right): path unreachable over x 0.200-0.650 m at yaw -50 deg"
    )


def test_a_reachable_yaw_passes():
    arm = load_arm("gen3")
    tick(LoadWorldModel(Profile(np.linspace(0.2, 0.65, 46), np.full(46, 0.1))))
    ik = YawLimitedIk(arm, math.radians(40))
    check = CheckReachable(arm, ik, 0.33, ((math.radians(45), math.radians(35)),))
    assert tick(check).name == "SUCCESS"
    assert set(ik.yaws) == {math.radians(35)}
