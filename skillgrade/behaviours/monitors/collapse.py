"""Collapse monitor (paper Sec. V-B, Fig. 8c: a dry step falls to its repose angle).

Grading only removes material: after the tool's edge has passed a point at height z_tool(x), the
surface there can be at most z_tool(x). Where the next observation shows the surface higher than
the tool's own path by more than ``min_rise``, material has flowed back into a stretch already
graded. The tool path comes from the robot's kinematics in the force log; the last tool length of
the pass, where the tool lifts out and leaves its pile, is not judged.

One stretch of inflow can hold several collapses: each face that fails fills the trench at its own
foot, so the inflow peaks there and thins between two faces. A stretch is split where its inflow
falls to less than ``split_ratio`` of the smaller of the peaks on either side (the failures of two
faces, reported apart, so that a recovery can tell which stretch recurs). Each piece whose inflow
volume (over the tool width) reaches ``min_volume`` is a collapse, reported with its own range.
"""

from __future__ import annotations

import numpy as np

from skillgrade.behaviours.monitors.base import Monitor
from skillgrade.behaviours.monitors.tool_path import contiguous_runs, judged, tool_path_floor
from skillgrade.task.schema import CollapseMonitorSpec
from skillgrade.world_model.events import EmergenceEvent
from skillgrade.world_model.tool import ToolGeometry


def split_at_saddles(rise_m: np.ndarray, start: int, stop: int, ratio: float) -> list[tuple[int, int]]:
    """Index ranges ``[a, b)`` of ``rise_m[start:stop]`` split at every local minimum lower than
    ``ratio`` times the smaller of the largest rises on either side of it (m)."""
    r = rise_m[start:stop]
    cuts = [0]
    for i in range(1, r.size - 1):
        if r[i] <= r[i - 1] and r[i] < r[i + 1] and r[i] < ratio * min(r[cuts[-1] : i].max(), r[i:].max()):
            cuts.append(i)
    cuts.append(r.size)
    return [(start + a, start + b) for a, b in zip(cuts[:-1], cuts[1:])]


class CollapseMonitor(Monitor):
    """Reports material that flowed back below the tool's path after it passed."""

    def __init__(self, spec: CollapseMonitorSpec, tool: ToolGeometry, name: str = "collapse monitor") -> None:
        super().__init__(name)
        self.spec = spec
        self.tool = tool

    def find(self, iteration, desired, measured, previous, log) -> list[EmergenceEvent]:
        x = measured.x_m
        floor = tool_path_floor(log, x)
        rise = np.where(judged(log, x, self.tool), measured.z_m - floor, 0.0)
        spacing = float(np.median(np.diff(x)))
        events = []
        for run in contiguous_runs(rise > self.spec.min_rise):
            for start, stop in split_at_saddles(rise, *run, self.spec.split_ratio):
                volume = float(rise[start:stop].sum() * spacing * self.tool.width_m)
                if volume >= self.spec.min_volume:
                    events.append(
                        EmergenceEvent(
                            kind="collapse",
                            iteration=iteration,
                            x_range_m=(float(x[start]), float(x[stop - 1])),
                            magnitude=volume,
                            unit="m^3",
                            evidence={"max_rise_m": float(rise[start:stop].max()), "samples": int(stop - start)},
                        )
                    )
        return events
