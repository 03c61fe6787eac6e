"""The pass extent: planned over the whole desired profile (Sec. IV-B), done at its end."""

import pytest

from skillgrade.behaviours import keys
from skillgrade.behaviours.grading_pass import PassComplete, StartPass
from skillgrade.world_model.blackboard import BoardAccess, TaskState
from tests.behaviours.helpers import X, board_with, flat, tick, tool_state


def test_start_pass_covers_the_whole_profile_for_the_next_iteration():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.13), state=TaskState(iteration=2))
    tick(StartPass(line_y_m=0.33))
    plan = BoardAccess("r", read=(keys.PASS_PLAN,)).get(keys.PASS_PLAN)
    assert (plan.iteration, plan.x_start_m, plan.x_end_m, plan.y_m) == (3, X[0], X[-1], 0.33)
    assert plan.target == flat(0.1)  # grading tracks the desired profile
    assert plan.yaw_rad == 0.0  # square to the travel direction, the paper


def test_the_plan_holds_the_skills_yaw():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.13), state=TaskState())
    tick(StartPass(line_y_m=0.33, yaw_rad=-0.4))
    assert BoardAccess("r", read=(keys.PASS_PLAN,)).get(keys.PASS_PLAN).yaw_rad == -0.4


def test_a_skill_chooses_the_profile_the_pass_tracks():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.13), state=TaskState())
    tick(StartPass(line_y_m=0.33, target=lambda desired, measured: measured.shifted(-0.002)))
    assert BoardAccess("r", read=(keys.PASS_PLAN,)).get(keys.PASS_PLAN).target == flat(0.128)


def test_pass_complete_at_the_end_only():
    board = board_with(pass_plan=keys.PassPlan(1, 0.1, 0.7, 0.33, flat(0.1)), tool_state=tool_state(x_m=0.69))
    assert tick(PassComplete()).name == "FAILURE"
    board.set(keys.TOOL_STATE, tool_state(x_m=0.7))
    assert tick(PassComplete()).name == "SUCCESS"


def test_the_pass_runs_in_and_out_past_the_profile_within_the_box():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.13), state=TaskState())
    tick(StartPass(line_y_m=0.33, run_in_m=0.04, run_out_m=0.05, x_min_m=0.02, x_max_m=0.8))
    plan = BoardAccess("r", read=(keys.PASS_PLAN,)).get(keys.PASS_PLAN)
    assert (plan.x_start_m, plan.x_end_m) == pytest.approx((X[0] - 0.04, X[-1] + 0.05))
    tick(StartPass(line_y_m=0.33, run_in_m=0.5, run_out_m=0.5, x_min_m=0.02, x_max_m=0.8))
    plan = BoardAccess("r2", read=(keys.PASS_PLAN,)).get(keys.PASS_PLAN)
    assert (plan.x_start_m, plan.x_end_m) == (0.02, 0.8)


def test_a_pass_whose_tool_stops_advancing_ends_as_stalled():
    from skillgrade.behaviours.grading_pass import STALL_TIME_S

    plan = keys.PassPlan(1, 0.10, 0.60, 0.33, flat(0.1))
    complete = PassComplete()
    for t_s, x_m in ((0.0, 0.30), (5.0, 0.3005), (9.9, 0.3009)):
        board_with(pass_plan=plan, tool_state=tool_state(x_m=x_m, t_s=t_s))
        assert tick(complete).name == "FAILURE"
    board_with(pass_plan=plan, tool_state=tool_state(x_m=0.3009, t_s=STALL_TIME_S))
    assert tick(complete).name == "SUCCESS" and "stalled at x = 0.301 m" in complete.feedback_message
    # a tool that keeps advancing, however slowly, is not stalled
    moving = PassComplete()
    for step in range(40):
        board_with(pass_plan=plan, tool_state=tool_state(x_m=0.30 + 0.0011 * step, t_s=9.0 * step))
        assert tick(moving).name == "FAILURE"
