"""Accumulation shift monitor (paper Sec. V-B, Fig. 8a-b).

Grading a valley deeper pushes the accumulated pile onto the next hill: where the plate's edge
does not cut the ground, the pile it carries flows into the space beneath its edge and stays
there. The hill is then built of carried material, its peak further forward, which looks like an
undercut behind it (the paper's symptom).

The monitor finds that mechanism in what the robot observed (the previous and the new measured
profile, the edge's path from the force log's p_control):

- the edge did not cut: it ran no more than ``min_rise`` (the camera's accuracy) below the
  previous observation of the surface;
- the ground was below the edge, so there was room for the pile: somewhere in the stretch the
  edge ran at least ``min_rise`` above the previous surface, or the pass had just cut a trench
  deeper than ``slump_depth`` within a tool length behind it (the face ahead of a deep trench
  slumps into it before the edge arrives, lowering the ground the edge then rides over);
- the plate carried a pile: what its edge cut from the previous surface since the pass began,
  less what it left on the ground since (the observed rise), is at least ``min_pile`` (m^2, a
  cross-section along the track);
- what stands there now is the pile, not inflow: the surface stands no more than ``max_inflow``
  above the edge's path (more is material flowing in from outside the track: a collapse).

Nothing in the last tool length of the pass is judged (where the tool lifts out of its pile).
Evidence: the volume left, a force rise (``force_rise`` above the pass median) while the plate
pushed its pile in, and how far the nearest desired hill's measured peak now lies ahead of the
desired one.
"""

from __future__ import annotations

import numpy as np

from skillgrade.behaviours.monitors.base import Monitor
from skillgrade.behaviours.monitors.tool_path import contiguous_runs, judged, tool_path_floor
from skillgrade.task.schema import AccumulationShiftMonitorSpec
from skillgrade.world_model.events import EmergenceEvent
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry

#: A desired hill must stand this much (m) above the lower of its two neighbouring valleys.
MIN_HILL_PROMINENCE_M = 0.003


def hill_peaks(profile: Profile, min_prominence_m: float = MIN_HILL_PROMINENCE_M) -> np.ndarray:
    """Indices of the interior local maxima standing at least ``min_prominence_m`` (m) above the
    lowest point on each side of them."""
    z = profile.z_m
    candidates = np.flatnonzero((z[1:-1] > z[:-2]) & (z[1:-1] >= z[2:])) + 1
    peaks = []
    for i in candidates:
        left = z[: i].min() if i else z[i]
        right = z[i + 1 :].min() if i + 1 < z.size else z[i]
        if z[i] - max(left, right) >= min_prominence_m:
            peaks.append(i)
    return np.asarray(peaks, dtype=int)


def peak_offset(measured: Profile, peak_x_m: float, window_m: float) -> float | None:
    """Position (m) of the measured maximum within ``window_m`` of ``peak_x_m`` relative to it;
    None when the maximum sits on the window's edge (no peak of its own there)."""
    inside = np.abs(measured.x_m - peak_x_m) <= window_m
    if inside.sum() < 3:
        return None
    index = np.flatnonzero(inside)
    best = index[np.argmax(measured.z_m[index])]
    if best in (index[0], index[-1]):
        return None
    return float(measured.x_m[best] - peak_x_m)


class AccumulationShiftMonitor(Monitor):
    """Reports the stretches where the plate carried its pile on and left it on the ground."""

    def __init__(self, spec: AccumulationShiftMonitorSpec, tool: ToolGeometry, name: str = "accumulation shift monitor") -> None:
        super().__init__(name)
        self.spec = spec
        self.tool = tool

    def find(self, iteration, desired, measured, previous, log) -> list[EmergenceEvent]:
        x = measured.x_m
        before = previous.height_at(x)
        edge = tool_path_floor(log, x)
        spacing = float(np.median(np.diff(x)))
        edge_above = edge - before
        left = measured.z_m - before
        pile = carried_pile_m2(np.where(np.isfinite(edge), -edge_above, 0.0), np.where(np.isfinite(edge), left, 0.0), spacing)
        mask = (
            judged(log, x, self.tool)
            & (edge_above >= -self.spec.min_rise)
            & (measured.z_m - edge <= self.spec.max_inflow)
            & (pile >= self.spec.min_pile)
        )
        peaks = desired.x_m[hill_peaks(desired)]
        events = []
        for start, stop in contiguous_runs(mask):
            a, b = float(x[start]), float(x[stop - 1])
            if b - a < self.spec.min_length or not self._room_for_pile(x, edge_above, start, stop):
                continue
            rise = _force_rise(log, a - self.tool.length_m, b)
            events.append(
                EmergenceEvent(
                    kind="accumulation_shift",
                    iteration=iteration,
                    x_range_m=(a, b),
                    magnitude=float(max(left[start:stop].max(), 0.0)),
                    unit="m",
                    evidence={
                        "volume_m3": float(np.maximum(left[start:stop], 0.0).sum() * spacing * self.tool.width_m),
                        "edge_above_previous_m": float(edge_above[start:stop].max()),
                        "pile_m2": float(pile[start:stop].max()),
                        "force_rise_n": rise,
                        "corroborated_by_force": rise is not None and rise >= self.spec.force_rise,
                        "peak_shift_m": _nearest_peak_shift(measured, peaks, (a, b), self.tool.length_m),
                    },
                )
            )
        return events

    def _room_for_pile(self, x_m: np.ndarray, edge_above_m: np.ndarray, start: int, stop: int) -> bool:
        """Whether the ground lay below the edge in ``[start, stop)``: the edge rode at least
        ``min_rise`` above the previous surface there, or cut deeper than ``slump_depth`` within a
        tool length behind it (the face ahead slumped into that trench)."""
        if edge_above_m[start:stop].max() >= self.spec.min_rise:
            return True
        behind = (x_m >= x_m[start] - self.tool.length_m) & (x_m < x_m[start]) & np.isfinite(edge_above_m)
        return bool(behind.any() and (-edge_above_m[behind]).max() >= self.spec.slump_depth)


def carried_pile_m2(cut_m: np.ndarray, left_m: np.ndarray, spacing_m: float) -> np.ndarray:
    """The pile ahead of the plate at each sample (m^2 along the track, volume per tool width):
    what the edge cut from the previous surface (``cut_m``, positive where it cut, m) since the
    pass began, less what the pass left on the ground (``left_m``, positive where the surface
    rose, m), never below zero (an empty plate carries nothing)."""
    pile = np.empty(cut_m.size)
    volume = 0.0
    for i, (cut, left) in enumerate(zip(np.maximum(cut_m, 0.0), np.maximum(left_m, 0.0))):
        volume = max(volume + (cut - left) * spacing_m, 0.0)
        pile[i] = volume
    return pile


def _nearest_peak_shift(
    measured: Profile, peaks: np.ndarray, stretch_m: tuple[float, float], reach_m: float
) -> float | None:
    """How far (m) the measured peak of the desired hill nearest the stretch (within ``reach_m``
    of it) lies ahead of that hill; None without such a hill or a measured peak of its own."""
    if peaks.size == 0:
        return None
    a, b = stretch_m
    distance = np.maximum(np.maximum(a - peaks, peaks - b), 0.0)
    nearest = float(peaks[np.argmin(distance)])
    if distance.min() > reach_m:
        return None
    others = np.abs(peaks[peaks != nearest] - nearest)
    window = min(reach_m, 0.5 * others.min()) if others.size else reach_m
    return peak_offset(measured, nearest, window)


def _force_rise(log: dict[str, np.ndarray], x_from_m: float, x_to_m: float) -> float | None:
    """Peak force over ``[x_from_m, x_to_m]`` minus the pass's median in-contact force (N)."""
    force = log["force_n"]
    inside = (log["x_m"] >= x_from_m) & (log["x_m"] <= x_to_m)
    contact = force > 0
    if not inside.any() or not contact.any():
        return None
    return float(force[inside].max() - np.median(force[contact]))
