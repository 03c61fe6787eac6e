"""SandBox.checkpoint / restore (issue 14 item 5): a step taken back leaves the box bit for bit as
it was, and stepping again gives the same state and force as the first time."""

import copy
import math

import numpy as np
import pytest

from skillgrade.sim.materials import PRESETS
from skillgrade.sim.sandbox import SandBox
from skillgrade.world_model.tool import ToolGeometry, ToolPose

TOOL = ToolGeometry()


def _snapshot(box: SandBox) -> dict:
    """Every attribute of the box: arrays copied, the generator as its state, the log's lengths."""
    out = {}
    for k, v in vars(box).items():
        if k in ("_checkpoint", "_scratch"):
            continue  # the token itself; the sweeps' scratch surface (written before every read)
        if isinstance(v, np.ndarray):
            out[k] = v.copy()
        elif k == "_rng":
            out[k] = copy.deepcopy(v.bit_generator.state)
        elif k == "ground_truth":
            out[k] = {n: len(x) for n, x in vars(v).items()}
        else:
            out[k] = v
    return out


def _assert_same(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], np.ndarray):
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]), k  # bit for bit (no NaNs here)
        else:
            assert a[k] == b[k], k


def _pushing_box(small_box, settle=False, psi_deg=0.0) -> tuple[SandBox, list[ToolPose]]:
    box = SandBox(PRESETS["S2"], small_box, seed=2)
    box.settle_pile = settle
    x = small_box.x_centres_m[None, :]
    box.fill(0.08 + 0.01 * np.sin(x / 0.03) + 0.0 * small_box.y_centres_m[:, None], 0.002)
    poses = [ToolPose(0.05 + k * 0.00075, 0.15, 0.072, math.radians(45 - 10 * math.sin(k / 20)), math.radians(psi_deg))
             for k in range(140)]
    return box, poses


@pytest.mark.parametrize("psi_deg", [0.0, 35.0])  # a yawed plate's side-cast and skewed window are saved too
@pytest.mark.parametrize("settle", [False, True])  # with the pile's settling, its region is saved too
@pytest.mark.parametrize("at", [0, 60, 139])  # the first step begins the pass (whole arrays)
def test_restore_takes_a_step_back_bit_for_bit_and_the_repeat_is_the_same(small_box, at, settle, psi_deg):
    box, poses = _pushing_box(small_box, settle, psi_deg)
    for p in poses[:at]:
        box.step(p, TOOL, 0.025)
    before = _snapshot(box)
    token = box.checkpoint()
    f1 = box.step(poses[at], TOOL, 0.025)
    after = _snapshot(box)
    box.restore(token)
    _assert_same(_snapshot(box), before)
    box.step(ToolPose(poses[at].x_m + 0.002, poses[at].y_m, poses[at].z_m - 0.001, poses[at].theta_rad,
                      poses[at].psi_rad), TOOL, 0.025)
    box.restore(token)  # a trial further on, taken back too
    _assert_same(_snapshot(box), before)
    f2 = box.step(poses[at], TOOL, 0.025)
    assert (f1.fx_n, f1.fy_n, f1.fz_n) == (f2.fx_n, f2.fy_n, f2.fz_n)
    _assert_same(_snapshot(box), after)
    # and the pass goes on as one never checkpointed
    twin, _ = _pushing_box(small_box, settle, psi_deg)
    for p in poses[: at + 1]:
        twin.step(p, TOOL, 0.025)
    for p in poses[at + 1 : at + 20]:
        assert box.step(p, TOOL, 0.025) == twin.step(p, TOOL, 0.025)
    _assert_same(_snapshot(box), _snapshot(twin))


def test_a_lift_without_a_step_is_taken_back(small_box):
    box, poses = _pushing_box(small_box)
    for p in poses[:30]:
        box.step(p, TOOL, 0.025)
    before = _snapshot(box)
    token = box.checkpoint()
    box.lift_tool()
    box.restore(token)
    _assert_same(_snapshot(box), before)


def test_a_second_step_ends_the_checkpoint(small_box):
    box, poses = _pushing_box(small_box)
    token = box.checkpoint()
    box.step(poses[0], TOOL, 0.025)
    box.step(poses[1], TOOL, 0.025)
    with pytest.raises(ValueError):
        box.restore(token)
