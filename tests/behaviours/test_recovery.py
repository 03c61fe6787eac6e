"""Recovery guard and the working target (issue 16): when a recovery is called for, how often,
and what retargeting changes."""

from pathlib import Path

import numpy as np
import pytest
from pydantic import BaseModel

from skillgrade.behaviours.recovery import AdoptWorkingTarget, RecoveryGuard
from skillgrade.clock import SimClock
from skillgrade.planning import plan_task
from skillgrade.skills.base import Precondition, RecoveryRole, SkillDescription, Stretch
from skillgrade.task import load_task
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, RecoveryRecord, TaskState
from skillgrade.world_model.metrics import profile_error
from skillgrade.world_model.profile import Profile
from tests.behaviours.helpers import X, board_with, flat, tick

TASKS = Path(__file__).resolve().parents[2] / "tasks"


class Params(BaseModel):
    pass


def recovery(stretches, moves_robot=True, attempts=1, holds=True) -> SkillDescription:
    check = (lambda world: None) if holds else (lambda world: "not today")
    return SkillDescription(
        "fix", "fix", Params, "m:f", (Precondition("weather", "sunny", check),),
        recovery=RecoveryRole(find=lambda world: list(stretches), moves_robot=moves_robot, attempts=attempts),
    )


def reader() -> BoardAccess:
    return BoardAccess("r", read=(wm.TASK_STATE, wm.RECOVERY, wm.SELECTION, wm.TARGET_PROFILE))


def test_a_recovery_called_for_records_its_start_and_gives_exhausted_skills_another_try():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.12),
               state=TaskState(iteration=3, exhausted=["grading"]))
    guard = RecoveryGuard(recovery([Stretch((0.3, 0.4), "a pile"), Stretch((0.5, 0.6), "another")]),
                          Params(), SimClock(7.0), force_limit_n=30.0)
    assert tick(guard).name == "SUCCESS"
    state, chosen = reader().get(wm.TASK_STATE), reader().get(wm.RECOVERY)
    assert chosen == (RecoveryRecord("fix", 4, (0.3, 0.4), "a pile"),)  # a pass acts on the first only
    assert state.recoveries == list(chosen) and state.exhausted == []
    selection = reader().get(wm.SELECTION)
    assert (selection.skill, selection.start_s, selection.force_limit_n) == ("fix", 7.0, 30.0)
    assert "a pile" in selection.reason


def test_a_stretch_is_not_tried_more_often_than_the_recovery_allows():
    tried = [RecoveryRecord("fix", 1, (0.35, 0.45), "before")]
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.12), state=TaskState(iteration=3, recoveries=tried))
    overlapping = recovery([Stretch((0.3, 0.4), "again")])
    assert tick(RecoveryGuard(overlapping, Params(), SimClock())).name == "FAILURE"
    twice = recovery([Stretch((0.3, 0.4), "again")], attempts=2)
    assert tick(RecoveryGuard(twice, Params(), SimClock())).name == "SUCCESS"
    elsewhere = recovery([Stretch((0.3, 0.4), "again"), Stretch((0.5, 0.6), "new")])
    assert tick(RecoveryGuard(elsewhere, Params(), SimClock())).name == "SUCCESS"
    assert reader().get(wm.RECOVERY)[0].x_range_m == (0.5, 0.6)


def test_another_recoverys_record_does_not_count_as_a_try():
    tried = [RecoveryRecord("other", 1, (0.3, 0.4), "before")]
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.12), state=TaskState(recoveries=tried))
    assert tick(RecoveryGuard(recovery([Stretch((0.3, 0.4), "now")]), Params(), SimClock())).name == "SUCCESS"


def test_a_recovery_fails_with_its_unmet_precondition_or_without_a_stretch():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.12), state=TaskState())
    unmet = RecoveryGuard(recovery([Stretch((0.3, 0.4), "x")], holds=False), Params(), SimClock())
    assert tick(unmet).name == "FAILURE" and unmet.feedback_message == "fix: weather: not today"
    quiet = RecoveryGuard(recovery([]), Params(), SimClock())
    assert tick(quiet).name == "FAILURE" and "not called for" in quiet.feedback_message
    assert reader().get(wm.TASK_STATE).recoveries == []


def test_a_recovery_that_only_changes_the_target_acts_on_every_open_stretch_and_selects_nothing():
    board_with(desired_profile=flat(0.1), measured_profile=flat(0.12), state=TaskState(iteration=0))
    stretches = [Stretch((0.3, 0.4), "face 1"), Stretch((0.5, 0.6), "face 2")]
    assert tick(RecoveryGuard(recovery(stretches, moves_robot=False), Params(), SimClock())).name == "SUCCESS"
    assert [r.x_range_m for r in reader().get(wm.RECOVERY)] == [(0.3, 0.4), (0.5, 0.6)]
    assert not BoardAccess("r", read=(wm.SELECTION,)).exists(wm.SELECTION)


def test_the_guard_refuses_a_skill_that_is_not_a_recovery():
    with pytest.raises(ValueError, match="not a recovery"):
        RecoveryGuard(SkillDescription("plain", "plain", Params, "m:f"), Params(), SimClock())


def test_adopting_the_working_target_takes_the_stable_projection_on_each_face_and_rescores():
    plan = plan_task(load_task(TASKS / "paper" / "exp2_p1_s1.yaml"))  # eight faces dry S1 cannot hold
    desired = plan.desired
    measured = Profile(desired.x_m, desired.z_m + 0.004)
    first, second = plan.material_stretches[:2]
    board_with(desired_profile=desired, measured_profile=measured, plan=plan,
               state=TaskState(pe_history_m=[0.05, profile_error(measured, desired)]),
               recovery=(RecoveryRecord("retarget", 1, (first.x_start_m, first.x_end_m), "plan"),))
    assert tick(AdoptWorkingTarget()).name == "SUCCESS"
    once = reader().get(wm.TARGET_PROFILE)
    assert np.array_equal(once.z_m, plan.working_target((first.x_start_m, first.x_end_m)).z_m)
    assert reader().get(wm.TASK_STATE).pe_history_m == [0.05, profile_error(measured, once)]
    # a second retarget keeps the first face's target and adds the second's
    board_with(recovery=(RecoveryRecord("retarget", 2, (second.x_start_m, second.x_end_m), "plan"),))
    tick(AdoptWorkingTarget())
    twice = reader().get(wm.TARGET_PROFILE).z_m
    alone = plan.working_target((second.x_start_m, second.x_end_m)).z_m
    moved_first, moved_second = once.z_m != desired.z_m, alone != desired.z_m
    assert moved_first.any() and moved_second.any()
    assert np.array_equal(twice[moved_first], once.z_m[moved_first])
    assert np.array_equal(twice[moved_second], alone[moved_second])
    untouched = ~(moved_first | moved_second)
    assert np.array_equal(twice[untouched], desired.z_m[untouched])
