"""Cast-aside's trigger: more excess than room at the pass end, or the end pile flowing back."""

from pathlib import Path

import math

from skillgrade.planning import plan_task
from skillgrade.skills.base import WorldSnapshot
from skillgrade.skills.cast_aside.description import CAST_ASIDE, CastAsideParams, excess_in_track_m3
from skillgrade.task import load_task
from skillgrade.world_model.events import EmergenceEvent

TASKS = Path(__file__).resolve().parents[3] / "tasks"
PLAN = plan_task(load_task(TASKS / "examples" / "side_cast.yaml"))  # a level cut: more excess than room


def world(excess_m, events=(), iteration=1):
    return WorldSnapshot(PLAN.desired, PLAN.desired.shifted(excess_m), CastAsideParams(), plan=PLAN,
                         events=tuple(events), iteration=iteration)


def test_the_excess_in_the_track_is_measured_over_the_plates_width():
    x = PLAN.desired.x_m
    assert math.isclose(excess_in_track_m3(world(0.02)), 0.02 * (x[-1] - x[0]) * PLAN.tool["width_m"], rel_tol=1e-9)


def test_it_casts_while_the_excess_is_more_than_the_room_ahead():
    room = PLAN.budget.room_ahead_m3
    span = (float(PLAN.desired.x_m[0]), float(PLAN.desired.x_m[-1]))
    (stretch,) = CAST_ASIDE.recovery.find(world(0.04))
    assert stretch.x_range_m == span and "room ahead" in stretch.reason
    width = PLAN.tool["width_m"] * (span[1] - span[0])
    assert CAST_ASIDE.recovery.find(world(0.9 * room / width)) == []


def test_it_casts_when_the_end_pile_flows_back_into_the_last_plate_length():
    end = float(PLAN.desired.x_m[-1])
    back = EmergenceEvent("collapse", 3, (end - 0.05, end), 1e-5, "m^3")
    (stretch,) = CAST_ASIDE.recovery.find(world(0.001, [back], iteration=3))
    assert "came back from the pile at the pass end" in stretch.reason
    assert CAST_ASIDE.recovery.find(world(0.001, [back], iteration=4)) == []  # an old event
    inside = EmergenceEvent("collapse", 3, (end - 0.3, end), 1e-5, "m^3")
    assert CAST_ASIDE.recovery.find(world(0.001, [inside], iteration=3)) == []  # starts too far back


def test_it_yaws_the_plate_and_runs_once_on_the_profile():
    assert CAST_ASIDE.tool_yaw_rad(CastAsideParams()) == math.radians(45)
    assert CAST_ASIDE.tool_yaw_rad(CastAsideParams(cast_side="right")) == -math.radians(45)
    assert CAST_ASIDE.recovery.attempts == 1 and CAST_ASIDE.removes_only


def test_a_collapse_on_a_face_the_material_cannot_hold_is_not_read_as_flow_back():
    plan = plan_task(load_task(TASKS / "paper" / "exp2_p1_s1.yaml"))
    last_face = plan.material_stretches[-1]  # 0.629-0.649 m, within the last plate length
    on_face = EmergenceEvent("collapse", 3, (last_face.x_start_m, last_face.x_end_m), 1e-5, "m^3")
    snapshot = WorldSnapshot(plan.desired, plan.desired.shifted(0.001), CastAsideParams(), plan=plan,
                             events=(on_face,), iteration=3)
    assert CAST_ASIDE.recovery.find(snapshot) == []
