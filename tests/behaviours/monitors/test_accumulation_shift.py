"""Accumulation shift monitor: the plate ran above the ground and left its pile there (Fig. 8a-b)."""

import numpy as np
import pytest

from skillgrade.behaviours.monitors.accumulation_shift import (
    AccumulationShiftMonitor,
    carried_pile_m2,
    hill_peaks,
    peak_offset,
)
from skillgrade.task.schema import AccumulationShiftMonitorSpec
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess, TaskState
from skillgrade.world_model.events import ForceLog
from skillgrade.world_model.profile import Profile
from skillgrade.world_model.tool import ToolGeometry
from tests.behaviours.helpers import X, board_with, flat, tick

TOOL = ToolGeometry(length_m=0.10)


def hill(peak_x, height=0.02, base=0.10, width=0.04):
    return Profile(X, base + height * np.exp(-0.5 * ((X - peak_x) / width) ** 2))


def pass_log(edge_z, force_from=None, force_to=None, rise=25.0):
    """A pass along X with the edge at ``edge_z(x)`` (m) and a force rise over [force_from, force_to]."""
    log = ForceLog()
    for x in X:
        pushing = force_from is not None and force_from <= x <= force_to
        log.append(0.0, float(x), float(edge_z(x)), 0.7, 15.0 + (rise if pushing else 0.0))
    return log


def detect(measured, previous, log, desired=None):
    board_with(desired_profile=desired or hill(0.40), measured_profile=measured, previous_profile=previous,
               force_log=log, state=TaskState(iteration=2), events=[])
    monitor = AccumulationShiftMonitor(AccumulationShiftMonitorSpec(min_rise=0.002, force_rise=10.0), TOOL)
    assert tick(monitor).name == "SUCCESS"
    return BoardAccess("r", read=(wm.EVENTS,)).get(wm.EVENTS)


# The previous surface dips 6 mm below 10 cm between 0.38 and 0.44 m (an overcut hill); the plate
# runs level at 10 cm: over the dip it rides above the ground.
DIP = (X > 0.38) & (X < 0.44)
PREVIOUS = Profile(X, np.where(DIP, 0.094, 0.104))
EDGE = lambda x: 0.100  # noqa: E731


def test_the_pile_left_where_the_edge_ran_above_the_ground_is_a_shift_with_its_evidence():
    measured = Profile(X, np.where(DIP, 0.0995, 0.100))  # the pile filled the dip under the edge
    (event,) = detect(measured, PREVIOUS, pass_log(EDGE, 0.30, 0.42))
    assert event.kind == "accumulation_shift" and event.iteration == 2 and event.unit == "m"
    assert event.x_range_m == pytest.approx((0.38, 0.44), abs=0.005)
    assert event.magnitude == pytest.approx(0.0055, abs=1e-4)
    assert event.evidence["edge_above_previous_m"] == pytest.approx(0.006, abs=1e-4)
    assert event.evidence["volume_m3"] == pytest.approx(0.0055 * 0.06 * TOOL.width_m, rel=0.1)
    assert event.evidence["corroborated_by_force"] is True


def test_a_plate_that_cut_nothing_carries_no_pile_and_leaves_no_shift():
    previous = Profile(X, np.where(DIP, 0.094, 0.0995))  # the edge at 10 cm never cuts
    measured = Profile(X, np.where(DIP, 0.0995, 0.0995))
    assert detect(measured, previous, pass_log(EDGE)) == []


def test_the_pile_left_where_the_hill_slumped_below_the_edge_is_still_a_shift():
    # Dry sand: the hill's own material slid away, so the surface ends lower than the edge and
    # no higher than before; the plate still did not cut there and carried its pile over it.
    measured = Profile(X, np.where(DIP, 0.093, 0.100))
    (event,) = detect(measured, PREVIOUS, pass_log(EDGE))
    assert event.x_range_m == pytest.approx((0.38, 0.44), abs=0.005)


def test_a_deep_trench_just_behind_lets_the_face_ahead_slump_so_a_grazing_edge_leaves_a_shift():
    # The edge cuts 10 mm into a valley at 0.30-0.36 m, then grazes the previous surface (1 mm
    # below it): the face ahead slumped into the trench, the ground lay below the edge.
    trench = (X > 0.30) & (X < 0.36)
    previous = flat(0.104)
    edge = lambda x: 0.094 if 0.30 < x < 0.36 else 0.103  # noqa: E731
    measured = Profile(X, np.where(trench, 0.094, 0.1035))
    events = detect(measured, previous, pass_log(edge))
    assert [e.x_range_m[0] for e in events] == [pytest.approx(0.36, abs=0.005)]
    shallow = lambda x: 0.101 if 0.30 < x < 0.36 else 0.103  # noqa: E731 (3 mm: no slump)
    assert detect(Profile(X, np.where(trench, 0.101, 0.1035)), previous, pass_log(shallow)) == []


def test_material_standing_well_above_the_edge_is_inflow_not_the_pile():
    measured = Profile(X, np.where(DIP, 0.1055, 0.100))  # 5.5 mm above the edge: a collapse's case
    assert detect(measured, PREVIOUS, pass_log(EDGE)) == []


def test_the_carried_pile_grows_with_the_cut_and_shrinks_with_what_is_left_never_below_zero():
    cut = np.array([0.004, 0.004, 0.0, 0.0, 0.0])
    left = np.array([0.0, 0.0, 0.003, 0.006, 0.0])
    assert carried_pile_m2(cut, left, 0.01) == pytest.approx([4e-5, 8e-5, 5e-5, 0.0, 0.0])


def test_material_that_came_back_above_a_cutting_edge_is_no_shift():
    # The edge cut (ran below the old surface everywhere); a rise is then inflow: a collapse's case.
    measured = Profile(X, np.where(DIP, 0.108, 0.100))
    assert detect(measured, flat(0.110), pass_log(EDGE)) == []


def test_the_pile_where_the_tool_lifts_out_at_the_pass_end_is_not_judged():
    end = X > X[-1] - 0.09
    previous = Profile(X, np.where(end, 0.094, 0.104))
    measured = Profile(X, np.where(end, 0.099, 0.100))
    assert detect(measured, previous, pass_log(EDGE)) == []


def test_the_peak_shift_of_the_nearest_desired_hill_is_reported_as_evidence():
    previous = Profile(X, np.where(X < 0.30, 0.104, hill(0.40, base=0.095).z_m))  # cut: a pile
    measured = Profile(X, np.maximum(hill(0.415, base=0.095).z_m, 0.100))  # pushed forward
    edge = lambda x: max(float(hill(0.40, base=0.095).height_at(x)) + 0.003, 0.100)  # noqa: E731
    events = detect(measured, previous, pass_log(edge), desired=hill(0.40, base=0.095))
    (on_hill,) = [e for e in events if e.x_range_m[0] < 0.45 and e.x_range_m[1] > 0.40]
    assert on_hill.evidence["peak_shift_m"] == pytest.approx(0.015, abs=0.003)


def test_no_measured_peak_of_its_own_is_no_evidence():
    ramp = Profile(X, 0.1 + 0.05 * X)  # rises through the window: the maximum sits on its edge
    assert peak_offset(ramp, 0.40, 0.10) is None


def test_hill_peaks_need_prominence():
    assert hill_peaks(hill(0.40)).tolist() == [int(np.argmin(np.abs(X - 0.40)))]
    assert hill_peaks(hill(0.40, height=0.001)).size == 0
