"""Speed of the sand simulator and the depth camera, and the force figures of a non-adaptive pass.

Run: ``.venv/bin/python benchmarks/bench_sim.py [--rate-hz 50] [--frames 5] [--yaw 35]``

``--yaw`` (deg) yaws the plate (issue 15, side-casting: positive casts to +y) for the whole pass;
0, the default, is the paper's square plate.

The pass is the emergent-magnitude check of issue 3: sand S2, a desired profile that is a natural
cubic spline through 15 seeded random points over 60 cm centred in the 85 cm box (amplitude
+-2 cm), a flat initial surface 5.5 cm RMS above it, the plate following the desired height with its
trailing edge at a fixed 45 deg, 30 mm/s, no adaptation. Prints median microseconds per physics
step (one ``SandBox.step`` call) and per camera frame (capture + processing), the force statistics
of the pass, and as the LAST line a JSON object with ``pass_realtime_factor`` = simulated seconds
per wall-clock second of the pass (steps only; the end-of-pass relaxation is timed separately).

It also prints the median time of one loose-flow sweep of the tool window (the costliest part of a
sub-step, which runs inside the sub-step's compiled call and so is timed apart: on the window of
the pass's last step, repeated) against the step budget of a 100x pass: at ``--rate-hz`` 50 a
whole step must take at most 200 us. Before the timed pass, one short pass on a copy of the box
compiles (or loads from numba's cache) every kernel, and the time that took is printed too.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from skillgrade.perception.depth_to_heightmap import DepthToHeightMap
from skillgrade.sim.camera import DepthCamera
from skillgrade.sim.materials import PRESETS
from skillgrade.sim.footprint import band, column, plate_spans
from skillgrade.sim.loose_flow import sweep_window_traced, sweep_window_traced_held
from skillgrade.sim.sandbox import SandBox
from skillgrade.sim.substep import skewed_window
from skillgrade.world_model.generators import natural_cubic_spline
from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rate-hz", type=float, default=50.0, help="physics step (control) rate")
    ap.add_argument("--speed-mm-s", type=float, default=30.0)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--yaw", type=float, default=0.0, help="plate yaw (deg), held through the pass")
    ap.add_argument("--initial-rms-cm", type=float, default=5.5,
                    help="RMS of the flat initial surface above the desired profile (paper: 5.5)")
    args = ap.parse_args()

    grid = GridSpec.covering(0.85, 0.66, 0.0025)
    rng = np.random.default_rng(args.seed)
    xk = np.linspace(0.125, 0.725, 15)
    yk = 0.08 + rng.uniform(-0.02, 0.02, 15)
    x_in = grid.x_centres_m[(grid.x_centres_m >= xk[0]) & (grid.x_centres_m <= xk[-1])]
    d_in = natural_cubic_spline(xk, yk, x_in)
    # Flat initial surface whose RMS above the desired profile is 5.5 cm (paper Sec. V).
    target = args.initial_rms_cm / 100.0
    lo, hi = float(d_in.max()), 0.25
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.sqrt(np.mean((mid - d_in) ** 2)) < target else (lo, mid)
    level = lo

    tool = ToolGeometry()
    dt = 1.0 / args.rate_hz
    v = args.speed_mm_s / 1000.0
    theta = math.radians(45.0)
    psi = math.radians(args.yaw)
    t0 = time.perf_counter()
    warm_up(grid, level, tool, dt, theta, psi)
    warm_s = time.perf_counter() - t0
    box = SandBox(PRESETS["S2"], grid, seed=0)
    box.fill(np.full(grid.shape, level))
    m0 = box.total_mass_kg()
    box.begin_pass(0)
    step_us, forces, xs, piles = [], [], [], []
    x = float(xk[0])
    t_pass = time.perf_counter()
    while x <= xk[-1]:
        z = float(natural_cubic_spline(xk, yk, np.array([x]))[0])
        t0 = time.perf_counter()
        f = box.step(ToolPose(x, 0.33, z, theta, psi), tool, dt)
        step_us.append((time.perf_counter() - t0) * 1e6)
        forces.append(f.magnitude_n)
        xs.append(x)
        piles.append(box.last_breakdown.pile_mass_kg)
        x += v * dt
    wall = time.perf_counter() - t_pass
    sweep_us = window_sweep_us(box, ToolPose(x - v * dt, 0.33, z, theta, psi), tool)
    sim = len(step_us) * dt
    t0 = time.perf_counter()
    box.end_pass()
    end_pass_s = time.perf_counter() - t0
    # What the walls let out counts (issue 14: the walls have a height).
    mass_err = abs(box.total_mass_kg() + getattr(box, "spilled_mass_kg", 0.0) - m0) / m0

    cam = DepthCamera(seed=0)
    proc = DepthToHeightMap(cam.intrinsics, cam.pose, grid)
    hm = box.height_map()
    cap_us, proc_us = [], []
    for _ in range(args.frames):
        t0 = time.perf_counter()
        depth = cam.capture(hm)
        t1 = time.perf_counter()
        proc.process(depth)
        t2 = time.perf_counter()
        cap_us.append((t1 - t0) * 1e6)
        proc_us.append((t2 - t1) * 1e6)

    fm = np.array(forces)
    contact = fm[fm > 0]
    i_max = int(np.argmax(fm))
    print(f"pass: S2, 45 deg fixed, yaw {args.yaw:g} deg, {args.speed_mm_s:.0f} mm/s, {args.rate_hz:.0f} Hz steps, "
          f"initial level {level * 100:.2f} cm ({args.initial_rms_cm} cm RMS above desired)")
    print(f"median physics step: {np.median(step_us):.0f} us ({len(step_us)} steps)")
    budget_us = 1e6 / (100 * args.rate_hz)
    print(f"kernels compiled or loaded from the cache, with a short pass: {warm_s:.2f} s")
    print(f"median loose-flow sweep of the tool window: {np.median(sweep_us):.0f} us ({len(sweep_us)} sweeps); "
          f"a 100x pass allows {budget_us:.0f} us for the whole step")
    print(f"median camera frame: capture {np.median(cap_us):.0f} us + processing {np.median(proc_us):.0f} us")
    print(f"end_pass full relaxation: {end_pass_s:.2f} s; mass relative error {mass_err:.1e}")
    print(f"force |F| in contact (N): median {np.median(contact):.1f}, p10 {np.percentile(contact, 10):.1f}, "
          f"p90 {np.percentile(contact, 90):.1f}, max {fm.max():.1f} at x = {xs[i_max]:.3f} m")
    print(f"pile ahead of the tool at the end: {piles[-1]:.2f} kg (max {max(piles):.2f} kg); "
          f"cast off the trailing end: {box.cast_volume_m3 * PRESETS['S2'].bulk_density_kg_m3:.2f} kg")
    print(json.dumps({
        "yaw_deg": args.yaw,
        "pass_realtime_factor": round(sim / wall, 2),
        "step_rate_hz": args.rate_hz,
        "speed_mm_s": args.speed_mm_s,
        "median_step_us": round(float(np.median(step_us)), 1),
        "median_sweep_us": round(float(np.median(sweep_us)), 1),
        "kernel_warm_up_s": round(warm_s, 3),
        "step_budget_100x_us": round(budget_us, 1),
        "median_camera_capture_us": round(float(np.median(cap_us)), 1),
        "median_camera_processing_us": round(float(np.median(proc_us)), 1),
        "end_pass_s": round(end_pass_s, 3),
        "force_median_n": round(float(np.median(contact)), 1),
        "force_p90_n": round(float(np.percentile(contact, 90)), 1),
        "force_max_n": round(float(fm.max()), 1),
        "mass_relative_error": mass_err,
    }))


def warm_up(grid: GridSpec, level: float, tool: ToolGeometry, dt: float, theta: float, psi: float) -> None:
    """A few steps, a failure check and a relaxation on a throw-away box: every kernel of the pass
    compiled (cold numba cache) or loaded (warm) before anything is timed."""
    box = SandBox(PRESETS["S2"], grid, seed=1)
    box.fill(np.full(grid.shape, level))
    box.begin_pass(0)
    for k in range(12):
        box.step(ToolPose(0.2 + 0.0006 * k, 0.33, level - 0.01, theta, psi), tool, dt)
    box.end_pass()


def window_sweep_us(box: SandBox, pose: ToolPose, tool: ToolGeometry, repeats: int = 200) -> list[float]:
    """Wall time (us) of one loose-flow sweep of the tool window at ``pose``, footprint held, with
    the origin tags it carries (sim/tracer.py), on a copy of the box as the pass left it (the
    sandbox runs it inside its sub-step call). A yawed plate's footprint is held as a mask."""
    rows, cols = box._window(pose, tool)
    intact, loose = box.intact_m.copy(), box.loose_m.copy()
    tags = box.origin_tags.copy()
    scratch = np.empty_like(intact)
    # The footprint as the sub-step finds it (sim/footprint.py).
    held_rows = band(box.grid, pose.y_m, tool.width_m)
    c_lo = column(box.grid, pose.x_m) - cols.start
    c_hi = column(box.grid, pose.x_m + tool.length_m * math.cos(pose.theta_rad)) - cols.start
    order = np.random.default_rng(0).permutation(8)
    held = np.zeros(box.grid.shape, dtype=bool)
    r0, r1, first, last = plate_spans(box.grid, pose, tool.width_m, tool.length_m * math.cos(pose.theta_rad))
    for i in range(r1 - r0):
        held[r0 + i, first[i]:last[i] + 1] = True
    # the window skewed along a yawed plate, as the sub-step sweeps it (sim/substep.py)
    row_lo, row_hi, hold_lo, hold_hi = skewed_window(
        rows.start, rows.stop, cols.start, cols.stop, r0, r1, first, last, box._margin_cells, box._heap_slack_cells
    )
    times = []
    start, start_tags = loose.copy(), tags.copy()
    for _ in range(repeats):
        loose[...] = start  # the same sweep every time, not one of a converging series
        tags[...] = start_tags
        t0 = time.perf_counter()
        if pose.psi_rad == 0.0:
            sweep_window_traced(intact[rows, cols], loose[rows, cols], tags, box.grid.x_centres_m, rows.start,
                                cols.start, scratch, order, box.grid.cell_m, box._tan_repose, box.tol_m,
                                held_rows.start - rows.start, held_rows.stop - rows.start, c_lo, c_hi + 1)
        else:
            sweep_window_traced_held(intact[rows, cols], loose[rows, cols], tags, box.grid.x_centres_m,
                                     rows.start, cols.start, scratch, held[rows, cols], row_lo, row_hi, hold_lo, hold_hi, order,
                                     box.grid.cell_m, box._tan_repose, box.tol_m)
        times.append((time.perf_counter() - t0) * 1e6)
    return times


if __name__ == "__main__":
    main()
