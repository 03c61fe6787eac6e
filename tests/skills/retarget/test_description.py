"""Retarget's trigger: the plan's faces the declared material cannot hold, and never another."""

from pathlib import Path

from skillgrade.planning import plan_task
from skillgrade.skills.base import WorldSnapshot
from skillgrade.skills.retarget.description import RETARGET, RetargetParams
from skillgrade.task import load_task
from skillgrade.world_model.events import EmergenceEvent

TASKS = Path(__file__).resolve().parents[3] / "tasks"


def world(task_file, params=RetargetParams(), events=()):
    plan = plan_task(load_task(TASKS / task_file))
    return WorldSnapshot(plan.desired, plan.desired.shifted(0.01), params, plan=plan, events=tuple(events))


def test_it_finds_every_face_of_the_plan_with_its_slope_and_limit():
    snapshot = world("examples/step_dry.yaml")
    stretches = RETARGET.recovery.find(snapshot)
    faces = snapshot.plan.material_stretches
    assert [s.x_range_m for s in stretches] == [(f.x_start_m, f.x_end_m) for f in faces] and faces
    assert "steeper than the 33 deg the declared material holds" in stretches[0].reason
    assert not RETARGET.recovery.moves_robot and RETARGET.unmet_preconditions(snapshot) == []


def test_it_never_fires_where_the_declared_material_holds_the_profile_whatever_the_monitors_say():
    collapse = EmergenceEvent("collapse", 2, (0.2, 0.6), 1e-4, "m^3")
    assert RETARGET.recovery.find(world("default.yaml", events=[collapse])) == []


def test_with_confirmation_it_waits_for_a_collapse_on_the_face():
    confirm = RetargetParams(confirm_by_collapse=True)
    assert RETARGET.recovery.find(world("examples/step_dry.yaml", confirm)) == []
    face = world("examples/step_dry.yaml").plan.material_stretches[0]
    on_face = EmergenceEvent("collapse", 2, (face.x_start_m - 0.01, face.x_end_m), 1e-4, "m^3")
    elsewhere = EmergenceEvent("collapse", 2, (0.6, 0.62), 1e-4, "m^3")
    (stretch,) = RETARGET.recovery.find(world("examples/step_dry.yaml", confirm, [elsewhere, on_face]))
    assert "collapse seen there in iteration 2" in stretch.reason
