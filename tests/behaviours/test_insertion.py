"""Insertion rule: eq. (3)-(4) and every zone of Fig. 3."""

import pytest

from skillgrade.behaviours import keys
from skillgrade.behaviours.insertion import InsertionRule, alpha_of_force, insertion_command
from skillgrade.skills.grading.params import InsertionParams
from skillgrade.world_model.blackboard import BoardAccess
from skillgrade.world_model.profile import Profile
from tests.behaviours.helpers import X, board_with, flat, tick, tool_state

PARAMS = InsertionParams(force_limit=30.0, ramp_start=0.5, dead_zone_start=0.8, gain=2.0,
                         retreat_speed=0.01, max_vertical_speed=0.03)


@pytest.mark.parametrize(
    "force, alpha, zone",
    [
        (0.0, 1.0, "free"),
        (14.9, 1.0, "free"),     # below F_lim / 2
        (15.0, 1.0, "ramp"),     # ramp starts at F_lim / 2
        (19.5, 0.5, "ramp"),     # half-way between 15 N and 24 N
        (24.0, 0.0, "dead"),     # dead zone from 0.8 F_lim
        (30.0, 0.0, "dead"),     # ... up to F_lim
        (30.1, 0.0, "limit"),
    ],
)
def test_alpha_in_every_zone_of_fig_3(force, alpha, zone):
    assert alpha_of_force(force, PARAMS) == (pytest.approx(alpha), zone)


def test_free_zone_tracks_the_desired_height_with_eq_3():
    command = insertion_command(z_tool_m=0.110, z_desired_m=0.100, force_n=5.0, params=PARAMS)
    assert command.z_setpoint_m == pytest.approx(0.100)
    assert command.v_z_m_s == pytest.approx(2.0 * (0.100 - 0.110))


def test_ramp_blends_the_setpoint_with_eq_4():
    command = insertion_command(0.110, 0.100, force_n=19.5, params=PARAMS)
    assert command.z_setpoint_m == pytest.approx(0.110 + 0.5 * (0.100 - 0.110))
    assert command.v_z_m_s == pytest.approx(2.0 * -0.005)


def test_dead_zone_holds_the_height():
    command = insertion_command(0.110, 0.100, force_n=27.0, params=PARAMS)
    assert command.z_setpoint_m == pytest.approx(0.110) and command.v_z_m_s == 0.0


def test_limit_zone_drives_the_tool_away_from_the_material():
    command = insertion_command(0.110, 0.100, force_n=45.0, params=PARAMS)
    assert command.zone == "limit" and command.v_z_m_s == pytest.approx(+0.01)


def test_below_the_desired_height_the_setpoint_is_the_desired_height_whatever_the_force():
    command = insertion_command(0.095, 0.100, force_n=27.0, params=PARAMS)
    assert command.z_setpoint_m == pytest.approx(0.100) and command.v_z_m_s > 0


def test_vertical_speed_is_bounded():
    command = insertion_command(0.200, 0.100, force_n=0.0, params=PARAMS)
    assert command.v_z_m_s == pytest.approx(-0.03)


def test_fixed_mode_ignores_the_force():
    fixed = InsertionParams(mode="fixed")
    command = insertion_command(0.110, 0.100, force_n=100.0, params=fixed)
    assert command.z_setpoint_m == pytest.approx(0.100) and command.zone == "fixed"


def test_behaviour_reads_the_blackboard_and_writes_its_command():
    board_with(tool_state=tool_state(z_m=0.110), force=keys.ForceReading(-12.0, 0.0, 16.0),
               pass_plan=keys.PassPlan(1, 0.1, 0.7, 0.33, target=flat(0.100)))
    rule = InsertionRule(PARAMS)
    assert tick(rule).name == "SUCCESS"
    command = BoardAccess("reader", read=(keys.INSERTION,)).get(keys.INSERTION)
    assert command.zone == "ramp"  # |F| = 20 N
    assert command.alpha == pytest.approx(1 - (20 - 15) / 9)


FEEDFORWARD = PARAMS.model_copy(update={"feedforward": True})


@pytest.mark.parametrize(
    "z_tool, force, weight",
    [
        (0.110, 5.0, 1.0),    # free zone: the setpoint follows z_des, and so does its rate
        (0.110, 19.5, 0.5),   # ramp: the setpoint follows z_des by alpha
        (0.110, 27.0, 0.0),   # dead zone: the tool holds its height
        (0.095, 27.0, 1.0),   # below the desired height: z_des whatever the force
    ],
)
def test_feedforward_adds_the_desired_rate_as_far_as_the_setpoint_follows_z_des(z_tool, force, weight):
    without = insertion_command(z_tool, 0.100, force, FEEDFORWARD)
    rising = insertion_command(z_tool, 0.100, force, FEEDFORWARD, desired_rate_m_s=0.004)
    assert rising.v_z_m_s - without.v_z_m_s == pytest.approx(weight * 0.004)
    assert insertion_command(z_tool, 0.100, force, PARAMS, desired_rate_m_s=0.004) == insertion_command(
        z_tool, 0.100, force, PARAMS)  # off (the paper's eq. 3) by default


def test_feedforward_neither_overrides_the_limit_zone_nor_the_speed_bound():
    assert insertion_command(0.110, 0.100, 45.0, FEEDFORWARD, desired_rate_m_s=-0.02).v_z_m_s == pytest.approx(0.01)
    assert insertion_command(0.095, 0.100, 0.0, FEEDFORWARD, desired_rate_m_s=0.05).v_z_m_s == pytest.approx(0.03)


def test_behaviour_feeds_forward_the_target_slope_under_the_progress_speed():
    ramp = Profile(X, 0.05 + 0.5 * (X - X[0]))  # rising 1 in 2
    board_with(tool_state=tool_state(x_m=0.3, z_m=0.150), force=keys.ForceReading(0.0, 0.0, 5.0),
               pass_plan=keys.PassPlan(1, 0.1, 0.7, 0.33, target=ramp), progress_speed=0.02)
    tick(InsertionRule(FEEDFORWARD))
    command = BoardAccess("reader", read=(keys.INSERTION,)).get(keys.INSERTION)
    assert command.v_z_m_s == pytest.approx(2.0 * (ramp.height_at(0.3) - 0.150) + 0.02 * 0.5)
