"""Speed of the sand simulator and the depth camera, and the force figures of a non-adaptive pass.

Run: ``.venv/bin/python benchmarks/bench_sim.py [--rate-hz 50] [--frames 5]``

The pass is the emergent-magnitude check of issue 3: sand S2, a desired profile that is a natural
cubic spline through 15 seeded random points over 60 cm centred in the 85 cm box (amplitude
+-2 cm), a flat initial surface 5.5 cm RMS above it, the plate following the desired height with its
trailing edge at a fixed 45 deg, 30 mm/s, no adaptation. Prints median microseconds per physics
step (one ``SandBox.step`` call) and per camera frame (capture + processing), the force statistics
of the pass, and as the LAST line a JSON object with ``pass_realtime_factor`` = simulated seconds
per wall-clock second of the pass (steps only; the end-of-pass relaxation is timed separately).

It also prints the median time of the loose-flow sweep inside a step (one per sub-step, timed by
wrapping ``relax_loose_sweep`` where the sandbox calls it) against the step budget of a 100x
pass: at ``--rate-hz`` 50 a whole step must take at most 200 us.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from skillgrade.perception.depth_to_heightmap import DepthToHeightMap
from skillgrade.sim.camera import DepthCamera
from skillgrade.sim import sandbox as sandbox_module
from skillgrade.sim.materials import PRESETS
from skillgrade.sim.sandbox import SandBox
from skillgrade.world_model.generators import natural_cubic_spline
from skillgrade.world_model.heightmap import GridSpec
from skillgrade.world_model.tool import ToolGeometry, ToolPose


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rate-hz", type=float, default=50.0, help="physics step (control) rate")
    ap.add_argument("--speed-mm-s", type=float, default=30.0)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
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

    box = SandBox(PRESETS["S2"], grid, seed=0)
    box.fill(np.full(grid.shape, level))
    m0 = box.total_mass_kg()
    tool = ToolGeometry()
    dt = 1.0 / args.rate_hz
    v = args.speed_mm_s / 1000.0
    theta = math.radians(45.0)
    sweep_us = []
    sweep = sandbox_module.relax_loose_sweep

    def timed_sweep(*a, **k):
        t0 = time.perf_counter()
        sweep(*a, **k)
        sweep_us.append((time.perf_counter() - t0) * 1e6)

    sandbox_module.relax_loose_sweep = timed_sweep
    box.begin_pass(0)
    step_us, forces, xs, piles = [], [], [], []
    x = float(xk[0])
    t_pass = time.perf_counter()
    while x <= xk[-1]:
        z = float(natural_cubic_spline(xk, yk, np.array([x]))[0])
        t0 = time.perf_counter()
        f = box.step(ToolPose(x, 0.33, z, theta), tool, dt)
        step_us.append((time.perf_counter() - t0) * 1e6)
        forces.append(f.magnitude_n)
        xs.append(x)
        piles.append(box.last_breakdown.pile_mass_kg)
        x += v * dt
    wall = time.perf_counter() - t_pass
    sandbox_module.relax_loose_sweep = sweep
    sim = len(step_us) * dt
    t0 = time.perf_counter()
    box.end_pass()
    end_pass_s = time.perf_counter() - t0
    mass_err = abs(box.total_mass_kg() - m0) / m0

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
    print(f"pass: S2, 45 deg fixed, {args.speed_mm_s:.0f} mm/s, {args.rate_hz:.0f} Hz steps, "
          f"initial level {level * 100:.2f} cm ({args.initial_rms_cm} cm RMS above desired)")
    print(f"median physics step: {np.median(step_us):.0f} us ({len(step_us)} steps)")
    budget_us = 1e6 / (100 * args.rate_hz)
    print(f"median loose-flow sweep in a step: {np.median(sweep_us):.0f} us ({len(sweep_us)} sweeps); "
          f"a 100x pass allows {budget_us:.0f} us for the whole step")
    print(f"median camera frame: capture {np.median(cap_us):.0f} us + processing {np.median(proc_us):.0f} us")
    print(f"end_pass full relaxation: {end_pass_s:.2f} s; mass relative error {mass_err:.1e}")
    print(f"force |F| in contact (N): median {np.median(contact):.1f}, p10 {np.percentile(contact, 10):.1f}, "
          f"p90 {np.percentile(contact, 90):.1f}, max {fm.max():.1f} at x = {xs[i_max]:.3f} m")
    print(f"pile ahead of the tool at the end: {piles[-1]:.2f} kg (max {max(piles):.2f} kg)")
    print(json.dumps({
        "pass_realtime_factor": round(sim / wall, 2),
        "step_rate_hz": args.rate_hz,
        "speed_mm_s": args.speed_mm_s,
        "median_step_us": round(float(np.median(step_us)), 1),
        "median_sweep_us": round(float(np.median(sweep_us)), 1),
        "step_budget_100x_us": round(budget_us, 1),
        "median_camera_capture_us": round(float(np.median(cap_us)), 1),
        "median_camera_processing_us": round(float(np.median(proc_us)), 1),
        "end_pass_s": round(end_pass_s, 3),
        "force_median_n": round(float(np.median(contact)), 1),
        "force_p90_n": round(float(np.percentile(contact, 90)), 1),
        "force_max_n": round(float(fm.max()), 1),
        "mass_relative_error": mass_err,
    }))


if __name__ == "__main__":
    main()
