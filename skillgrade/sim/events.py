"""Ground-truth log of the simulated world's emergent effects, for scoring monitors (issue 3, item 4).

The paper names two emergent effects (Sec. V-B): **collapses** (material failing, e.g. a dry step
falling to the 33 deg repose slope, Fig. 8c) and **accumulation shift** (the pile pushed ahead of the
tool onto the next hill, shifting its peak, Fig. 8a-b). The simulator records what really happened
so that the tree's monitors, which only see camera and force data, can be scored. Nothing in the
tree may read this log.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from skillgrade.world_model.heightmap import GridSpec


@dataclass(frozen=True)
class EventThresholds:
    """What the ground-truth log counts as an event.

    Attributes:
        collapse_volume_m3: smallest volume (m^3) logged as a collapse.
        inflow_depth_m: least depth (m), over most of the track's width (the median across it), of
            the material flowing back onto graded cells that counts as a collapse; shallower is
            settling, not a failure (1 mm: above the 0.4 mm depth resolution of the paper's
            camera, so a collapse is a change a real camera could see).
        shift_height_m: smallest band-mean height (m) of material the passing plate left above the
            pre-pass surface that is logged as an accumulation shift.
    """

    collapse_volume_m3: float = 5e-6
    inflow_depth_m: float = 1e-3
    shift_height_m: float = 2e-3


class _Record:
    """Every ground-truth record serialises to a plain dict of its fields (SI) for JSON."""

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class CollapseEvent(_Record):
    """Material that failed or flowed into an already graded stretch during one pass.

    Attributes:
        iteration: the pass (``begin_pass`` argument) it happened in.
        cause: ``"intact_failure"`` (intact face above its stable height) or ``"graded_inflow"``
            (relaxation flow onto cells the plate's trailing edge had already graded, deeper than
            ``EventThresholds.inflow_depth_m`` over most of the track's width).
        x_min_m, x_max_m: box-frame x range of the affected cells (m).
        volume_m3: volume that failed or flowed in (m^3).
    """

    iteration: int
    cause: str
    x_min_m: float
    x_max_m: float
    volume_m3: float



@dataclass(frozen=True)
class AccumulationRecord(_Record):
    """Pile ahead of the tool at one physics step.

    Attributes:
        iteration: the pass.
        time_s: simulated time (s) since the box was created.
        tool_x_m: x of the plate's trailing edge (m).
        pile_mass_kg: mass of material above the pre-pass surface ahead of the trailing edge within
            the tool's band (kg).
    """

    iteration: int
    time_s: float
    tool_x_m: float
    pile_mass_kg: float



@dataclass(frozen=True)
class AccumulationShiftEvent(_Record):
    """Accumulated material the plate carried on and left on the ground it passed over.

    The plate cuts everything above its edge, so a stretch it passed can only end up higher than
    before the pass where the edge ran above the ground and the pile it pushed filled the space
    beneath: the pile pushed into the stretch ahead (onto the next hill, paper Sec. V-B) instead of
    being removed. Logged at ``end_pass`` for every run of cells behind the trailing edge (band =
    the tool's width on the track it worked) where the band-mean of what the edge left above the
    pre-pass surface, and what of it is still there once the box has settled, exceeds
    ``EventThresholds.shift_height_m``. Material that flowed in above the edge's height after it had passed is a
    collapse (``graded_inflow``), not counted here; nor is the pile dropped where the pass ended,
    which the edge never passed over.

    Attributes:
        iteration: the pass.
        x_min_m, x_max_m: box-frame x range of the run (m).
        magnitude_m: largest band-mean rise over the pre-pass surface (m).
        volume_m3: material left above the pre-pass surface over that range within the band (m^3).
    """

    iteration: int
    x_min_m: float
    x_max_m: float
    magnitude_m: float
    volume_m3: float



@dataclass
class GroundTruthLog:
    """Everything the simulator knows happened, in plain records."""

    collapses: list[CollapseEvent] = field(default_factory=list)
    accumulation: list[AccumulationRecord] = field(default_factory=list)
    accumulation_shifts: list[AccumulationShiftEvent] = field(default_factory=list)

    def to_dict(self) -> dict:
        """JSON-ready dict of lists."""
        return {
            "collapses": [e.to_dict() for e in self.collapses],
            "accumulation": [r.to_dict() for r in self.accumulation],
            "accumulation_shifts": [e.to_dict() for e in self.accumulation_shifts],
        }


def runs_of(mask) -> list[tuple[int, int]]:
    """``[(start, stop), ...]`` of the contiguous True runs of a 1-D bool sequence (stop exclusive)."""
    m = np.concatenate(([False], np.asarray(mask, dtype=bool), [False]))
    edges = np.flatnonzero(m[1:] != m[:-1])
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def collapse_events(
    iteration: int, grid: GridSpec, per_cause: dict[str, np.ndarray], threshold_m3: float,
    min_depth_m: float | None = None,
) -> list[CollapseEvent]:
    """The collapses of one pass: for each cause, every run of grid columns with material
    (``(rows, nx)`` thickness per cell, m), if given only where its median over the rows exceeds
    ``min_depth_m`` (m), whose volume reaches ``threshold_m3`` (m^3)."""
    x, half = grid.x_centres_m, grid.cell_m / 2
    events = []
    for cause, per_cell in per_cause.items():
        column = per_cell.sum(axis=0) * grid.cell_area_m2
        present = column > 1e-12
        if min_depth_m is not None:
            present &= np.median(per_cell, axis=0) > min_depth_m
        for a, b in runs_of(present):
            volume = float(column[a:b].sum())
            if volume >= threshold_m3:
                events.append(CollapseEvent(iteration, cause, float(x[a] - half), float(x[b - 1] + half), volume))
    return events


def accumulation_shift_events(
    iteration: int, grid: GridSpec, left_m: np.ndarray, threshold_m: float
) -> list[AccumulationShiftEvent]:
    """The runs of grid columns where the band's mean of ``left_m`` (rows of the tool's band:
    material left above the pre-pass surface by the passing edge, m, 0 elsewhere) exceeds
    ``threshold_m`` (m)."""
    x, half = grid.x_centres_m, grid.cell_m / 2
    rise = left_m.mean(axis=0)
    events = []
    for a, b in runs_of(rise > threshold_m):
        volume = float(left_m[:, a:b].sum() * grid.cell_area_m2)
        events.append(AccumulationShiftEvent(
            iteration, float(x[a] - half), float(x[b - 1] + half), float(rise[a:b].max()), volume
        ))
    return events


def pass_events(
    iteration: int, grid: GridSpec, surface_m: np.ndarray, pre_pass_m: np.ndarray, graded: np.ndarray,
    graded_m: np.ndarray, failed_m: np.ndarray, band_rows: slice | None, thresholds: EventThresholds,
) -> tuple[list[CollapseEvent], list[AccumulationShiftEvent]]:
    """The ground truth of one settled pass, from ``(ny, nx)`` maps (m): the surface now and before
    the pass, the cells the trailing edge left (``graded``) with their height then, and the intact
    thickness that failed. ``band_rows``: the worked track (None: the plate never touched, so
    nothing was graded). Inflow counts as a collapse where it is deeper than
    ``thresholds.inflow_depth_m`` over most of the track's width (its median across the track): a slope that fails into the
    track covers it, while the side spill that slides back along the track's edges does not."""
    volume_m3 = thresholds.collapse_volume_m3
    collapses = collapse_events(iteration, grid, {"intact_failure": failed_m}, volume_m3)
    if band_rows is None:
        return collapses, []
    inflow = np.where(graded, np.maximum(surface_m - graded_m, 0.0), 0.0)[band_rows]
    collapses += collapse_events(
        iteration, grid, {"graded_inflow": inflow}, volume_m3, min_depth_m=thresholds.inflow_depth_m
    )
    # Left by the edge above the pre-pass surface and still there after the relaxation; what came
    # above the edge's height afterwards is inflow (a collapse), not counted again.
    kept = np.minimum(surface_m, graded_m) - pre_pass_m
    left = np.where(graded, np.maximum(kept, 0.0), 0.0)
    return collapses, accumulation_shift_events(iteration, grid, left[band_rows], thresholds.shift_height_m)
