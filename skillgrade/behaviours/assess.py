"""Grading quality assessment between iterations (paper Sec. IV-B, Fig. 2 step 2).

After each observation the assessment computes the profile error PE (eq. 1) and the roughness Ra
(eq. 2) and decides whether to stop:

- ``objective``: PE is below its objective (and Ra below its own, when the task sets one);
- ``no_progress``: the last iteration improved PE by less than dPE_min (the paper's rule). With
  several skills the rule is per skill: a skill whose iteration did not improve its own metric
  (PE by dPE_min, or Ra for a finishing skill) is exhausted and not selected again, and the loop
  stops once every skill of the task is. With recovery on (issue 16) the assessment leaves that
  stop to the skill selection, which first offers the recovery skills whose trigger holds;
- ``max_iterations``: the safety bound on iterations is reached.

PE drives the objective and the progress rule against the working target (``TARGET_PROFILE``,
the desired profile unless a recovery retargeted a stretch); the iteration's record keeps PE
against both.

It also closes the record of the iteration that just ended: PE, Ra, robot time, force-limit
violations (Table II) and peak force from the pass's force log, and the events the monitors found.
"""

from __future__ import annotations

import py_trees

from skillgrade.clock import Clock
from skillgrade.task.schema import MetricsSpec, TerminationSpec
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, IterationRecord, TaskState
from skillgrade.world_model.metrics import (
    falling_angle_counts,
    force_violation_counts,
    profile_error,
    roughness,
    undercut,
)


def made_progress(state: TaskState, metric: str, rules: TerminationSpec) -> bool:
    """Whether the last iteration improved ``metric`` (``pe`` or ``ra``) enough (Sec. IV-B)."""
    if metric == "ra":
        return state.ra_history_m[-2] - state.ra_history_m[-1] >= rules.min_ra_progress
    return state.pe_history_m[-2] - state.pe_history_m[-1] >= rules.min_progress


def stop_reason(
    state: TaskState, skills: tuple[str, ...], rules: TerminationSpec, recovery: bool = False
) -> tuple[str, str] | None:
    """``(reason, message)`` to stop after the latest observation, or None to go on.

    ``state`` holds the PE and Ra of every observation (the initial one first) and the skills
    already exhausted; ``skills`` are the task's skills. With ``recovery`` the exhaustion of every
    skill is not a stop here: the selection decides it, after the recoveries.
    """
    pe, ra = state.pe_history_m[-1], state.ra_history_m[-1]
    if pe < rules.pe_objective and (rules.ra_objective is None or ra < rules.ra_objective):
        return "objective", f"PE {pe * 1e3:.2f} mm < {rules.pe_objective * 1e3:.2f} mm" + (
            f" and Ra {ra * 1e3:.3f} mm < {rules.ra_objective * 1e3:.3f} mm" if rules.ra_objective else "")
    if not recovery and skills and set(skills) <= set(state.exhausted):
        return "no_progress", "the last iteration of every skill gained less than its minimum progress"
    if state.iteration >= rules.max_iterations:
        return "max_iterations", f"{state.iteration} iterations done"
    return None


class Assess(py_trees.behaviour.Behaviour):
    """Scores the latest observation, records the finished iteration and decides whether to stop.

    Reads the measured and desired profiles, ``SELECTION``, ``FORCE_LOG`` and ``EVENTS``; writes
    ``TASK_STATE`` and appends to ``HISTORY``. Always SUCCESS: stopping is a decision, not a
    failure; :class:`IsDone` reads it.
    """

    def __init__(
        self,
        rules: TerminationSpec,
        metrics: MetricsSpec,
        clock: Clock,
        progress_metrics: dict[str, str],
        recovery: bool = False,
        name: str = "assess",
    ) -> None:
        super().__init__(name)
        self.rules = rules
        self.metrics = metrics
        self.clock = clock
        self.progress_metrics = progress_metrics  # skill name -> "pe" or "ra"
        self.recovery = recovery
        self.board = BoardAccess(
            name,
            read=(wm.MEASURED_PROFILE, wm.DESIRED_PROFILE, wm.TARGET_PROFILE, wm.FORCE_LOG, wm.EVENTS, wm.SELECTION),
            write=(wm.TASK_STATE, wm.HISTORY),
        )

    def update(self) -> py_trees.common.Status:
        measured = self.board.get(wm.MEASURED_PROFILE)
        desired = self.board.get(wm.DESIRED_PROFILE)
        target = self.board.get_or(wm.TARGET_PROFILE, desired)
        state = self.board.get_or(wm.TASK_STATE, TaskState())
        history = self.board.get_or(wm.HISTORY, [])
        pe = profile_error(measured, target)
        ra = roughness(measured, self.metrics.ra_window)
        state.pe_history_m.append(pe)
        state.ra_history_m.append(ra)
        if state.iteration > len(history):
            record = self._record(state.iteration, measured, desired, profile_error(measured, desired), ra)
            record.pe_working_m = pe
            history.append(record)
            if not made_progress(state, self.progress_metrics.get(record.skill, "pe"), self.rules):
                state.exhausted.append(record.skill)
        decision = stop_reason(state, tuple(self.progress_metrics), self.rules, self.recovery)
        reason = decision[0] if decision else None
        if decision is not None:
            state.stop(*decision)
        self.board.set(wm.TASK_STATE, state)
        self.board.set(wm.HISTORY, history)
        self.feedback_message = f"PE {pe * 1e3:.2f} mm, Ra {ra * 1e3:.2f} mm" + (f", stop: {reason}" if reason else "")
        return py_trees.common.Status.SUCCESS

    def _record(self, iteration: int, measured, desired, pe: float, ra: float) -> IterationRecord:
        selection = self.board.get(wm.SELECTION)
        log = self.board.get(wm.FORCE_LOG).arrays()
        force = log["force_n"]
        limit = selection.force_limit_n
        events = [e.to_dict() for e in self.board.get_or(wm.EVENTS, []) if e.iteration == iteration]
        violating, contact = (
            force_violation_counts(force, limit, self.metrics.contact_threshold) if limit else (0, 0)
        )
        contact_n = self.metrics.contact_threshold
        falling = falling_angle_counts(force, log["theta_rad"], limit, contact_n) if limit else (0, 0)
        return IterationRecord(
            iteration=iteration,
            skill=selection.skill,
            reason=selection.reason,
            pe_m=pe,
            ra_m=ra,
            duration_s=(selection.end_s or self.clock.now_s()) - selection.start_s,
            force_violation_pct=100.0 * violating / contact if contact else 0.0,
            max_force_n=float(force.max()) if force.size else 0.0,
            max_undercut_m=undercut(measured, desired, self.metrics.undercut_tolerance).max_depth_m,
            force_limit_n=limit,
            contact_samples=contact,
            violating_samples=violating,
            violating_angle_falling=falling[0],
            contact_angle_falling=falling[1],
            events=events,
        )


class IsDone(py_trees.behaviour.Behaviour):
    """SUCCESS when the assessment decided to stop, else FAILURE (a guard for the loop)."""

    def __init__(self, name: str = "done?") -> None:
        super().__init__(name)
        self.board = BoardAccess(name, read=(wm.TASK_STATE,))

    def update(self) -> py_trees.common.Status:
        done = self.board.get_or(wm.TASK_STATE, TaskState()).done
        return py_trees.common.Status.SUCCESS if done else py_trees.common.Status.FAILURE
