"""BoardAccess's direct path to py_trees' storage (issue 12) keeps the client's rules."""

import py_trees
import pytest

from skillgrade.behaviours import keys
from skillgrade.world_model import blackboard as wm
from skillgrade.world_model.blackboard import BoardAccess


@pytest.fixture(autouse=True)
def clean_board():
    wm.reset()
    yield
    py_trees.blackboard.Blackboard.disable_activity_stream()
    wm.reset()


def test_declared_keys_read_and_write_and_missing_ones_raise():
    writer = BoardAccess("writer", write=(keys.PROGRESS_SPEED,))
    reader = BoardAccess("reader", read=(keys.PROGRESS_SPEED,))
    with pytest.raises(KeyError):
        reader.get(keys.PROGRESS_SPEED)
    assert not reader.exists(keys.PROGRESS_SPEED) and reader.get_or(keys.PROGRESS_SPEED, None) is None
    writer.set(keys.PROGRESS_SPEED, 0.01)
    assert reader.get(keys.PROGRESS_SPEED) == writer.get(keys.PROGRESS_SPEED) == 0.01
    assert reader.exists(keys.PROGRESS_SPEED) and reader.get_or(keys.PROGRESS_SPEED, None) == 0.01


def test_undeclared_access_and_wrong_types_fail_loudly():
    reader = BoardAccess("reader", read=(keys.PROGRESS_SPEED,))
    with pytest.raises(AttributeError):
        reader.get(keys.ANGLE)
    with pytest.raises(AttributeError):
        reader.set(keys.PROGRESS_SPEED, 0.02)  # read only
    with pytest.raises(TypeError):
        BoardAccess("writer", write=(keys.PROGRESS_SPEED,)).set(keys.PROGRESS_SPEED, "fast")


def test_an_activity_stream_still_records_every_access():
    py_trees.blackboard.Blackboard.enable_activity_stream(100)
    writer = BoardAccess("writer", write=(keys.PROGRESS_SPEED,))
    writer.set(keys.PROGRESS_SPEED, 0.01)
    writer.get(keys.PROGRESS_SPEED)
    kinds = [item.activity_type for item in py_trees.blackboard.Blackboard.activity_stream.data]
    activity = py_trees.blackboard.ActivityType
    assert kinds == [activity.INITIALISED.value, activity.READ.value]
