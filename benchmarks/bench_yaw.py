"""The yaw psi on the Gen3 (issue 15, item 2): tracking error over a pass and the smoother's cost.

1. Yaw tracking: the Gen3 at its default placement (SimulatedArm, free motion) follows the default
   task's pass (tasks/default.yaml: x 0.20-0.65 m along its desired profile, y 0.33 m) at
   4 cm/s with the plate yawed 35 deg, the angle swinging 15-45 deg as the angle rule may. Each
   cycle: the smoother's target (ToolMotionSmoother, psi a fourth Ruckig axis), one IK step
   (DlsIk.velocity_towards), one arm period; the error is the commanded (smoothed) psi against the
   psi measured from the arm's FK after that period. Cases: at 40 Hz (the default task's rate)
   and 1 kHz; the yaw turned in from 0 at the pass's start; and 60 deg all along, where the
   shoulder (joint 2) stands at its limit from x = 0.51 m on, with and without
   ``DlsIk(resolve_at_limits=True)``. Prints p50/p99/max |psi error| (deg) and the p99 position
   error (mm).
2. Smoother cost: 10k updates at 1 kHz of the 4-DOF smoother, without and with a yaw target,
   against a replica of the 3-DOF smoother of before the yaw (the same Ruckig calls on three
   axes), interleaved; median and min per update (us). Timings are printed, never asserted.

The last line is a JSON object. Run: ``.venv/bin/python benchmarks/bench_yaw.py [--repeats N]``
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from pathlib import Path

import numpy as np
from ruckig import ControlInterface, InputParameter, OutputParameter, Result, Ruckig, Synchronization

from skillgrade.robot.ik import DlsIk
from skillgrade.robot.models import load_arm
from skillgrade.robot.simulated_arm import SimulatedArm
from skillgrade.robot.smoothing import ToolMotionLimits, ToolMotionSmoother, ToolMotionState
from skillgrade.task.loader import load_task
from skillgrade.world_model.tool import ToolPose

TASK = Path(__file__).resolve().parents[1] / "tasks" / "default.yaml"
SPEED_M_S = 0.04
YAW_RAD = math.radians(35)


def track_pass(arm_model, desired, y_m, dt_s, theta_of_x, start_psi_rad, ik) -> dict:
    """One pass at SPEED_M_S with the yaw target YAW_RAD; |psi error| (deg) and position error (mm)."""
    x0, x1 = float(desired.x_m[0]), float(desired.x_m[-1])
    start = ToolPose(x0, y_m, float(desired.height_at(x0)), theta_of_x(x0), start_psi_rad)
    sim = SimulatedArm(arm_model, q0=ik.solve(start).q, dt_s=dt_s)
    smoother = ToolMotionSmoother(sim.tool_pose(), dt_s, ToolMotionLimits())
    psi_err, pos_err = [], []
    while smoother.state.pose.x_m < x1:
        q = sim.read_joint_state().q
        now = smoother.state.pose
        x_ahead = now.x_m + SPEED_M_S * dt_s
        vz = (float(desired.height_at(x_ahead)) - now.z_m) / dt_s  # follow the profile (clipped)
        target = smoother.update(SPEED_M_S, vz, theta_of_x(now.x_m), YAW_RAD).pose
        sim.send_joint_velocity(ik.velocity_towards(q, target, dt_s))
        measured = sim.tool_pose()
        psi_err.append(abs(math.degrees(measured.psi_rad - target.psi_rad)))
        pos_err.append(1e3 * math.dist((measured.x_m, measured.y_m, measured.z_m), (target.x_m, target.y_m, target.z_m)))
    e, p = np.array(psi_err), np.array(pos_err)
    return {
        "cycles": int(e.size), "psi_p50_deg": float(np.percentile(e, 50)), "psi_p99_deg": float(np.percentile(e, 99)),
        "psi_max_deg": float(e.max()), "position_p99_mm": float(np.percentile(p, 99)),
    }


class SmootherBeforeYaw:
    """The 3-DOF ToolMotionSmoother.update of before issue 15, call for call (the baseline)."""

    def __init__(self, start: ToolPose, dt_s: float, limits: ToolMotionLimits) -> None:
        self._otg, self._inp, self._out = Ruckig(3, dt_s), InputParameter(3), OutputParameter(3)
        self._vmax_x, self._vmax_z = limits.velocity[0], limits.velocity[1]
        inp = self._inp
        inp.max_velocity, inp.max_acceleration = list(limits.velocity[:3]), list(limits.acceleration[:3])
        inp.max_jerk = list(limits.jerk[:3])
        inp.per_dof_control_interface = [ControlInterface.Velocity, ControlInterface.Velocity, ControlInterface.Position]
        inp.synchronization = Synchronization.No
        self._y_m = start.y_m
        inp.current_position = [start.x_m, start.z_m, start.theta_rad]
        inp.current_velocity, inp.current_acceleration = [0.0] * 3, [0.0] * 3
        self._target_position = [start.x_m, start.z_m, start.theta_rad]
        inp.target_position = self._target_position
        inp.target_velocity, inp.target_acceleration = [0.0] * 3, [0.0] * 3

    def update(self, x_velocity_mps: float, z_velocity_mps: float, theta_rad: float) -> ToolMotionState:
        vx, vz = self._vmax_x, self._vmax_z
        inp = self._inp
        inp.target_velocity = [min(max(x_velocity_mps, -vx), vx), min(max(z_velocity_mps, -vz), vz), 0.0]
        self._target_position[2] = theta_rad
        inp.target_position = self._target_position
        result = self._otg.update(inp, self._out)
        if result not in (Result.Working, Result.Finished):
            raise RuntimeError(f"Ruckig failed: {result}")
        out = self._out
        out.pass_to_input(inp)
        p = out.new_position
        rates = np.array((out.new_velocity, out.new_acceleration))
        return ToolMotionState(ToolPose(p[0], self._y_m, p[1], p[2]), rates[0], rates[1])


def time_updates(make, n: int, with_yaw: bool) -> float:
    """Mean time per update (us) over ``n`` updates of a fresh smoother at 1 kHz."""
    smoother = make()
    theta = [math.radians(30 + 15 * math.sin(k / 500)) for k in range(n)]
    update = smoother.update
    t0 = time.perf_counter_ns()
    if with_yaw:
        for k in range(n):
            update(0.03, 0.0, theta[k], YAW_RAD)
    else:
        for k in range(n):
            update(0.03, 0.0, theta[k])
    return (time.perf_counter_ns() - t0) / n / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="interleaved rounds of 10k updates")
    args = parser.parse_args()

    arm = load_arm("gen3")
    task = load_task(TASK)
    desired, y_m = task.desired_profile(), task.sandbox.grading_line_y_m
    swing = lambda x: math.radians(30 + 15 * math.sin(2 * math.pi * (x - 0.2) / 0.15))  # noqa: E731
    steep = lambda x: math.radians(60)  # noqa: E731
    cases = {
        "40Hz_swing_held": (0.025, swing, YAW_RAD, DlsIk(arm)),
        "1kHz_swing_held": (0.001, swing, YAW_RAD, DlsIk(arm)),
        "40Hz_swing_turn_in_from_0": (0.025, swing, 0.0, DlsIk(arm)),
        "40Hz_60deg_held": (0.025, steep, YAW_RAD, DlsIk(arm)),
        "40Hz_60deg_held_resolve_at_limits": (0.025, steep, YAW_RAD, DlsIk(arm, resolve_at_limits=True)),
    }
    tracking = {}
    for name, (dt, theta_of_x, psi0, ik) in cases.items():
        r = tracking[name] = track_pass(arm, desired, y_m, dt, theta_of_x, psi0, ik)
        print(f"{name:36s} {r['cycles']:6d} cycles  |psi err| p50 {r['psi_p50_deg']:.4f}  p99 {r['psi_p99_deg']:.4f}"
              f"  max {r['psi_max_deg']:.4f} deg   position p99 {r['position_p99_mm']:.3f} mm")

    start, limits = ToolPose(0.125, 0.33, 0.15, math.radians(10)), ToolMotionLimits()
    makers = {
        "before_3dof": (lambda: SmootherBeforeYaw(start, 0.001, limits), False),
        "4dof_no_yaw": (lambda: ToolMotionSmoother(start, 0.001, limits), False),
        "4dof_yaw_35deg": (lambda: ToolMotionSmoother(start, 0.001, limits), True),
    }
    times = {name: [] for name in makers}
    for _ in range(args.repeats):
        for name, (make, with_yaw) in makers.items():
            times[name].append(time_updates(make, 10_000, with_yaw))
    cost = {}
    for name, t in times.items():
        cost[name] = {"median_us": statistics.median(t), "min_us": min(t)}
        print(f"smoother {name:15s} median {cost[name]['median_us']:.2f} us  min {cost[name]['min_us']:.2f} us per update")
    print(json.dumps({"tracking": tracking, "smoother_update_us": cost}))


if __name__ == "__main__":
    main()
