"""The plate's yaw and cast side of every plate skill (issue 15, side-casting): validation, human
units, the signed yaw and the yaw each skill declares for the reachability check."""

import math

import pytest
from pydantic import ValidationError

from skillgrade.skills.grading.description import GRADING
from skillgrade.skills.grading.params import GradingParams
from skillgrade.skills.plastering.description import PLASTERING
from skillgrade.skills.plastering.params import PlasteringParams
from skillgrade.skills.side_cast import MAX_YAW_RAD, SideCastParams
from skillgrade.skills.smoothing.description import SMOOTHING
from skillgrade.skills.smoothing.params import SmoothingParams

BLOCKS = (GradingParams, SmoothingParams, PlasteringParams)


@pytest.mark.parametrize("block", BLOCKS)
def test_every_plate_skill_is_square_unless_told(block):
    params = block()
    assert isinstance(params, SideCastParams)
    assert params.yaw == 0.0 and params.cast_side == "left" and params.signed_yaw_rad == 0.0


@pytest.mark.parametrize("block", BLOCKS)
def test_yaw_takes_human_units_and_the_side_signs_it(block):
    left = block(yaw="35 deg")
    right = block(yaw="35 deg", cast_side="right")
    assert left.yaw == pytest.approx(math.radians(35))
    assert left.signed_yaw_rad == pytest.approx(math.radians(35))  # +psi: material to +y, the left
    assert right.signed_yaw_rad == pytest.approx(-math.radians(35))


@pytest.mark.parametrize("yaw", ["61 deg", "-5 deg", 1.2])
def test_a_yaw_out_of_range_is_refused_naming_the_field(yaw):
    with pytest.raises(ValidationError) as info:
        GradingParams(yaw=yaw)
    (error,) = info.value.errors()
    assert error["loc"] == ("yaw",)
    assert "yaw" in str(info.value)


def test_the_bound_is_60_deg_inclusive():
    assert GradingParams(yaw="60 deg").yaw == pytest.approx(MAX_YAW_RAD)
    assert MAX_YAW_RAD == pytest.approx(math.radians(60))


def test_only_left_and_right_are_sides():
    with pytest.raises(ValidationError) as info:
        SmoothingParams(cast_side="up")
    (error,) = info.value.errors()
    assert error["loc"] == ("cast_side",) and "'left' or 'right'" in error["msg"]


def test_side_cast_fields_hand_the_yaw_on():
    params = SmoothingParams(yaw="20 deg", cast_side="right")
    rules = GradingParams(**params.side_cast_fields())
    assert rules.signed_yaw_rad == pytest.approx(-math.radians(20))


@pytest.mark.parametrize("description, block", [(GRADING, GradingParams), (SMOOTHING, SmoothingParams),
                                                (PLASTERING, PlasteringParams)])
def test_each_skill_declares_its_angles_at_its_yaw(description, block):
    params = block(yaw="30 deg", cast_side="right")
    attitudes = description.tool_attitudes_rad(params)
    assert [theta for theta, _ in attitudes] == list(description.tool_angles_rad(params))
    assert [psi for _, psi in attitudes] == pytest.approx([-math.radians(30)] * len(attitudes))
