"""Re-run the emergence monitors on a saved run folder (paper Sec. V-B; issue 16).

A monitor sees only what the robot observed: the measured profile after each iteration and the
one before it, the desired profile and the pass's force log (the p_control path and the estimated
force, :class:`~skillgrade.world_model.events.ForceLog`). A run folder keeps all of it:
``profiles/iteration_NN.csv`` (the measured profile on the desired profile's samples, and the
desired heights) and ``telemetry/iteration_NN.csv`` (one row per control cycle; its ``pass`` rows
are the cycles the force log holds). Replaying them gives the detections the tree would have made,
so that a monitor can be judged against the run's ground truth without simulating again.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from skillgrade.behaviours.monitors.accumulation_shift import AccumulationShiftMonitor
from skillgrade.behaviours.monitors.base import Monitor
from skillgrade.behaviours.monitors.collapse import CollapseMonitor
from skillgrade.world_model.profile import Profile

#: The force log's columns (``ForceLog.arrays``) and the telemetry columns they are read from.
LOG_COLUMNS = {"t_s": "t_s", "x_m": "x_m", "z_m": "z_m", "theta_rad": "theta_rad", "force_n": "force_estimated_n"}


def _columns(path: Path) -> dict[str, list[str]]:
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {name: [row[name] for row in rows] for name in (rows[0] if rows else {})}


def read_profiles(path: Path) -> tuple[Profile, Profile]:
    """The measured and the desired profile (m) of one ``profiles/iteration_NN.csv``."""
    columns = _columns(path)
    x = np.asarray(columns["x_m"], dtype=float)
    return Profile(x, np.asarray(columns["z_m"], dtype=float)), Profile(x, np.asarray(columns["desired_m"], dtype=float))


def read_force_log(path: Path) -> dict[str, np.ndarray]:
    """The force log of one pass (``ForceLog.arrays`` columns) from its telemetry: the ``pass`` rows."""
    columns = _columns(path)
    in_pass = np.asarray([phase == "pass" for phase in columns.get("phase", [])], dtype=bool)
    return {
        name: np.asarray(columns[source], dtype=float)[in_pass] if in_pass.size else np.zeros(0)
        for name, source in LOG_COLUMNS.items()
    }


def monitors_of(task) -> list[Monitor]:
    """The enabled monitors of ``task`` with its monitor specs and tool, as the tree builds them."""
    spec, tool = task.monitors, task.tool_geometry()
    found: list[Monitor] = []
    if spec.collapse.enabled:
        found.append(CollapseMonitor(spec.collapse, tool))
    if spec.accumulation_shift.enabled:
        found.append(AccumulationShiftMonitor(spec.accumulation_shift, tool))
    return found


def replay_run(folder: Path, monitors: list[Monitor] | None = None) -> list[dict[str, Any]]:
    """The detections (``EmergenceEvent.to_dict``) of ``monitors`` (default: the task's own,
    :func:`monitors_of` on ``folder/task.yaml``) over every iteration saved in ``folder``."""
    from skillgrade.task import load_task

    folder = Path(folder)
    if monitors is None:
        monitors = monitors_of(load_task(folder / "task.yaml"))
    found: list[dict[str, Any]] = []
    previous = None
    for path in sorted((folder / "profiles").glob("iteration_*.csv")):
        iteration = int(path.stem.split("_")[1])
        measured, desired = read_profiles(path)
        telemetry = folder / "telemetry" / path.name
        if previous is not None and telemetry.exists():
            log = read_force_log(telemetry)
            for monitor in monitors:
                found += [e.to_dict() for e in monitor.find(iteration, desired, measured, previous, log)]
        previous = measured
    return found


def replayed_summary(folder: Path, monitors: list[Monitor] | None = None) -> dict[str, Any]:
    """``folder``'s summary with its ``detected_events`` replaced by :func:`replay_run`'s."""
    import json

    summary = json.loads((Path(folder) / "summary.json").read_text())
    return {**summary, "detected_events": replay_run(folder, monitors)}
