"""The observe-assess-iterate loop ticked against the scripted fake world (paper Fig. 2); setup's
reachability check at the skills' angles and yaws."""

import math

import numpy as np
import py_trees
import pytest

from skillgrade import tree
from skillgrade.skills.registry import builtin_registry
from skillgrade.task import parse_task
from skillgrade.tree import build_tree, tool_attitudes
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess
from tests.behaviours.helpers import YawLimitedIk
from tests.fakes import fake_backend, scripted_task

Status = py_trees.common.Status


def run_to_end(keep_share, max_iterations=10, max_ticks=5000):
    task, registry, _ = scripted_task(keep_share, max_iterations)
    backend, world = fake_backend(task)
    root = build_tree(task, backend, registry)
    ticks = 0
    while root.status not in (Status.SUCCESS, Status.FAILURE) and ticks < max_ticks:
        root.tick_once()
        ticks += 1
    board = BoardAccess("reader", read=(wm.TASK_STATE, wm.HISTORY))
    return root, board.get(wm.TASK_STATE), board.get(wm.HISTORY), world


def test_stops_on_objective():
    root, state, history, _ = run_to_end(keep_share=0.1)
    assert root.status == Status.SUCCESS
    assert state.stop_reason == "objective"
    assert [round(pe * 1e3, 3) for pe in state.pe_history_m] == [55.0, 5.5, 0.55]
    assert [r.iteration for r in history] == [1, 2]
    assert history[-1].pe_m == pytest.approx(0.00055)
    assert all(r.duration_s == pytest.approx(10.0) and r.skill == "scripted" for r in history)


def test_stops_when_an_iteration_gains_less_than_dpe_min():
    _, state, history, _ = run_to_end(keep_share=0.995)
    assert state.stop_reason == "no_progress"
    assert len(history) == 1  # 55 -> 54.725 mm: 0.275 mm < 0.5 mm


def test_stops_at_the_iteration_bound():
    _, state, history, world = run_to_end(keep_share=0.7, max_iterations=3)
    assert state.stop_reason == "max_iterations"
    assert len(history) == 3 and world.measurements == 4  # initial + one per iteration


def test_one_tick_does_one_step_of_work():
    task, registry, _ = scripted_task(0.1)
    backend, world = fake_backend(task)
    root = build_tree(task, backend, registry)
    ticks = 0
    while True:  # setup parks the arm: at most one control period per tick
        before = backend.clock.now_s()
        root.tick_once()
        ticks += 1
        if world.measurements:
            break
        assert backend.clock.now_s() - before <= world.arm.dt_s + 1e-12
    assert ticks > 10 and root.status == Status.RUNNING
    root.tick_once()  # the next observation and assessment, then the next scripted iteration
    assert world.measurements == 2


def test_a_failing_sensor_fails_the_tree_with_its_reason():
    task, registry, _ = scripted_task(0.7)
    backend, world = fake_backend(task)
    world.fail_after = 2
    root = build_tree(task, backend, registry)
    while root.status not in (Status.SUCCESS, Status.FAILURE):
        root.tick_once()
    assert root.status == Status.FAILURE
    observe = next(n for n in root.iterate() if n.name == "observe")
    assert "camera unplugged" in observe.feedback_message


# ------------------------------------------------------------------ side-casting yaws (issue 15)

MIXED = """\
name: mixed
desired: {kind: flat, x_range: [0.2, 0.6], height: 0.1}
initial: {kind: offset, pe: 2 cm}
skills:
  - grading: {yaw: 50 deg, cast_side: right}
  - grading: {yaw: 50 deg, cast_side: right, run_in: 5 cm}
  - smoothing: {angle: 5 deg}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 2}
"""


def test_setup_checks_each_skills_angles_at_its_own_yaw_once():
    registry = builtin_registry()
    attitudes = tool_attitudes(parse_task(MIXED + "recovery: {enabled: false}\n", registry=registry), registry)
    expected = [[5, 0], [45, -50], [60, -50]]  # not smoothing's 5 deg at grading's yaw
    assert np.degrees(attitudes).round(6).tolist() == expected


def test_setup_also_checks_the_casting_recovery_at_its_yaw_with_the_pass_skills_angles():
    registry = builtin_registry()
    attitudes = tool_attitudes(parse_task(MIXED, registry=registry), registry)
    # cast_aside: grading's 45 and 60 deg at its own 45 deg casting left; never smoothing's 5 deg
    expected = [[5, 0], [45, -50], [45, 45], [60, -50], [60, 45]]
    assert np.degrees(attitudes).round(6).tolist() == expected


def test_a_yaw_the_arm_cannot_hold_is_refused_before_any_motion(monkeypatch):
    registry = builtin_registry()
    task = parse_task(MIXED, registry=registry)
    monkeypatch.setattr(tree, "DlsIk", lambda arm: YawLimitedIk(arm, math.radians(40)))
    backend, world = fake_backend(task)
    root = build_tree(task, backend, registry)
    root.tick_once()
    assert root.status == Status.FAILURE
    assert backend.clock.now_s() == 0.0 and world.measurements == 0
    check = next(n for n in root.iterate() if n.name == "reachable?")
    assert "at 45 deg, yaw 50 deg (casting right): path unreachable" in check.feedback_message
    assert "at 5 deg:" not in check.feedback_message


def test_the_profile_is_read_over_the_band_every_skills_plate_levels():
    """A plate yawed by psi sweeps width cos psi across the track: the most yawed skill sets the
    band the profile is averaged over; a square task keeps the plate's width exactly."""
    registry = builtin_registry()
    mixed = parse_task(MIXED, registry=registry)
    width = mixed.tool_geometry().width_m
    assert tree.levelled_band_m(mixed, registry) == pytest.approx(width * math.cos(math.radians(50)))
    square = parse_task(MIXED.replace("yaw: 50 deg", "yaw: 0 deg"), registry=registry)
    assert tree.levelled_band_m(square, registry) == width
    backend, _ = fake_backend(mixed)
    observe = next(n for n in build_tree(mixed, backend, registry).iterate() if n.name == "observe")
    assert observe.band_width_m == tree.levelled_band_m(mixed, registry)


def _recovery_registry(moves_robot=True):
    """The scripted skill and ``unstick``: a recovery, called for once the scripted skill's last
    iteration gained less than 0.5 mm, whose pass (a scripted step) leaves a tenth of the excess."""
    from skillgrade.skills.base import RecoveryRole, SkillDescription, Stretch
    from skillgrade.skills.registry import SkillRegistry
    from tests.fakes import SCRIPTED, ScriptedParams

    def stuck(world):
        last = world.history[-1] if world.history else None
        gained = len(world.history) > 1 and world.history[-2].pe_m - last.pe_m >= 0.0005
        if last is None or last.skill != "scripted" or gained:
            return []
        return [Stretch((0.2, 0.6), "the scripted skill is stuck")]

    registry = SkillRegistry()
    registry.register(SCRIPTED)
    registry.register(SkillDescription(
        "unstick", "test recovery", ScriptedParams, "tests.fakes:build_scripted",
        recovery=RecoveryRole(find=stuck, moves_robot=moves_robot, needs_pass_rules=False)))
    return registry


def _run(task, registry, max_ticks=5000):
    backend, world = fake_backend(task)
    root = build_tree(task, backend, registry)
    for _ in range(max_ticks):
        if root.status in (Status.SUCCESS, Status.FAILURE):
            break
        root.tick_once()
    board = BoardAccess("reader", read=(wm.TASK_STATE, wm.HISTORY))
    return board.get(wm.TASK_STATE), board.get(wm.HISTORY)


RECOVERY_TASK = """\
name: scripted
desired: {kind: flat, x_range: [0.2, 0.6], height: 0.1}
initial: {kind: offset, pe: 5.5 cm}
skills: [{scripted: {keep_share: 0.995}}]
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: ENABLED, skills: [{unstick: {keep_share: 0.1}}]}
"""


def test_the_tree_offers_a_recovery_before_it_stops_for_lack_of_progress():
    registry = _recovery_registry()
    state, history = _run(parse_task(RECOVERY_TASK.replace("ENABLED", "true"), registry=registry), registry)
    # stuck -> unstick (its stretch now tried) -> the scripted skill again, exhausted again -> stop
    assert [r.skill for r in history] == ["scripted", "unstick", "scripted"]
    assert [(r.skill, r.iteration, r.x_range_m) for r in state.recoveries] == [("unstick", 2, (0.2, 0.6))]
    assert history[1].reason.startswith("recovery: 0.200-0.600 m: the scripted skill is stuck")
    assert state.stop_reason == "no_progress" and "unstick: not called for" in state.message
    assert history[1].pe_m == pytest.approx(0.1 * history[0].pe_m, rel=1e-6)


def test_with_recovery_off_the_tree_is_the_papers_loop():
    registry = _recovery_registry()
    task = parse_task(RECOVERY_TASK.replace("ENABLED", "false"), registry=registry)
    state, history = _run(task, registry)
    assert [r.skill for r in history] == ["scripted"] and state.recoveries == []
    assert state.message == "the last iteration of every skill gained less than its minimum progress"
    backend, _ = fake_backend(task)
    names = [n.name for n in build_tree(task, backend, registry).iterate()]
    assert not any(name.startswith("unstick") for name in names) and "adapt objectives" not in names


def test_a_recovery_that_moves_nothing_costs_no_iteration():
    registry = _recovery_registry(moves_robot=False)
    state, history = _run(parse_task(RECOVERY_TASK.replace("ENABLED", "true"), registry=registry), registry)
    # unstick's scripted step runs before the selection, in the same iteration as the scripted skill
    assert [r.skill for r in history] == ["scripted", "scripted", "scripted"]
    assert history[1].pe_m == pytest.approx(0.1 * 0.995 * history[0].pe_m, rel=1e-6)
    assert [(r.skill, r.iteration) for r in state.recoveries] == [("unstick", 2)]
