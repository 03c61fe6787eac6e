"""Side-casting against the square plate on one task (issue 15): runs the task as written and again
with the grading plate square (yaw 0), same seed and iteration limit, through the project's runner
(``Simulation`` + ``Runner``, as ``skillgrade run``), and prints per run: the excess volume over
the desired profile in the plate's band at the start, what the plate cast off its trailing end
(``material_balance.cast_aside_kg``), what lies beside the track at the end (above the initial
surface outside the band the yawed plate sweeps), what was pushed past the profile's end (above
the initial surface there, inside that band), the final PE (each run's own measurement, over the
band its plate levels: the width, times cos(yaw) when yawed), the PE of the true surface over the
yawed plate's band for both (the same band: a fair comparison), the iterations and the stop
reason.
Asserts nothing.

``--iterations N`` runs both for exactly N iterations (objective 0.1 mm, no progress bound), the
issue's "same seed and iterations"; without it each run stops by the task's own rules.

Run: ``.venv/bin/python benchmarks/side_cast_task.py [tasks/examples/side_cast.yaml] [--out DIR]
[--iterations N]``

``--cut`` instead runs the issue's level cut on ``SandBox`` alone: S2 in the 85 x 66 x 25 cm box
(2.5 mm cells) filled level at 12 cm, the plate at 45 deg cutting 3 cm deep from x = 15 to 60 cm at
10 mm/s in 40 Hz steps, at each yaw of ``--yaws`` (deg), and prints the cut volume, what left the
trailing end, what lies beside the track on each side (outside the band the plate sweeps at the
largest yaw), the pile past the cut's end relative to the square plate's, the share the law
predicts (``side_cast.level_cut_cast_share``: parcels leaving once the plate has advanced ``u / k``),
the mean lateral force over the second half, and the step's median cost.
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from skillgrade.sim.footprint import swept_half_width_m

ROOT = Path(__file__).resolve().parents[1]


def run(text: str, out: Path) -> tuple[dict, object]:
    from skillgrade.run.runner import Runner
    from skillgrade.simulation import Simulation
    from skillgrade.task import parse_task

    task = parse_task(text)
    simulation = Simulation(task)
    start = simulation.sandbox.heights_m.copy()
    result = Runner(task, text, simulation.backend(), out, echo=lambda line: None, truth=simulation).run()
    return result.summary, (task, simulation, start)


def books(summary: dict, task, simulation, start: np.ndarray, yaw_rad: float) -> dict:
    box = simulation.sandbox
    grid = box.grid
    rho = box.material.bulk_density_kg_m3
    tool = task.tool_geometry()
    y0 = task.sandbox.grading_line_y_m
    theta = math.radians(45)
    half = swept_half_width_m(tool.width_m, tool.length_m * math.cos(theta), yaw_rad)
    y = grid.y_centres_m[:, None] + 0 * grid.x_centres_m[None, :]
    x = grid.x_centres_m[None, :] + 0 * y
    band = np.abs(y - y0) <= half
    desired = task.desired_profile()
    x0, x1 = float(desired.x_m[0]), float(desired.x_m[-1])
    on_profile = band & (x >= x0) & (x <= x1)
    excess = np.maximum(start - desired.height_at(x), 0.0)[on_profile].sum() * grid.cell_area_m2
    gain = np.maximum(box.heights_m - start, 0.0) * grid.cell_area_m2
    final = summary.get("final", {})
    # Both runs' true surface on the same band: the one the yawed plate sweeps (width cos psi).
    from skillgrade.world_model.metrics import profile_error

    swath = box.height_map().profile_along_x(y0, tool.width_m * math.cos(yaw_rad), (x0, x1))
    return {
        "true_pe_on_swath_mm": profile_error(swath, desired) * 1e3,
        "excess_kg": excess * rho,
        "cast_aside_kg": summary["material_balance"]["cast_aside_kg"],
        "beside_track_kg": gain[~band].sum() * rho,
        "beside_left_kg": gain[y > y0 + half].sum() * rho,
        "beside_right_kg": gain[y < y0 - half].sum() * rho,
        "past_end_kg": gain[band & (x > x1)].sum() * rho,
        "spilled_kg": summary["material_balance"]["spilled_kg"],
        "final_pe_mm": final.get("pe_mm"),
        "iterations": len(summary.get("iterations", [])),
        "pe_per_iteration_mm": [round(it["pe_mm"], 2) for it in summary.get("iterations", [])],
        "stop_reason": summary.get("stop_reason"),
    }


def level_cut(yaws_deg: list[float]) -> None:
    from skillgrade.sim.materials import PRESETS
    from skillgrade.sim.sandbox import SandBox
    from skillgrade.world_model.heightmap import GridSpec
    from skillgrade.world_model.tool import ToolGeometry, ToolPose
    from skillgrade.sim.side_cast import level_cut_cast_share

    grid, tool, theta = GridSpec.covering(0.85, 0.66, 0.0025), ToolGeometry(), math.radians(45)
    widest = math.radians(max(abs(y) for y in yaws_deg))
    half = swept_half_width_m(tool.width_m, tool.length_m * math.cos(theta), widest)
    y, x = grid.y_centres_m[:, None], grid.x_centres_m[None, :]
    track = np.broadcast_to(np.abs(y - 0.33) <= half, grid.shape)
    square_end = None
    for yaw_deg in sorted(yaws_deg, key=abs):
        psi = math.radians(yaw_deg)
        box = SandBox(PRESETS["S2"], grid, 0.25, seed=0)
        box.fill(0.12)
        before = box.heights_m.copy()
        box.begin_pass(0)
        fy, cost = [], []
        for k in range(1801):
            t0 = time.perf_counter()
            f = box.step(ToolPose(0.15 + k * 0.00025, 0.33, 0.09, theta, psi), tool, 0.025)
            cost.append(time.perf_counter() - t0)
            fy.append(f.fy_n)
        box.end_pass()
        d = (box.heights_m - before) * grid.cell_area_m2
        cut = -d[(d < 0) & track & (x <= 0.60)].sum()
        end = d[track & (x > 0.60 + tool.length_m)].sum()
        square_end = end if square_end is None else square_end
        left = d[np.broadcast_to(y > 0.33 + half, d.shape)].sum()
        right = d[np.broadcast_to(y < 0.33 - half, d.shape)].sum()
        law = level_cut_cast_share(psi, PRESETS["S2"].tool_friction_angle_rad, 0.45, tool.width_m,
                                   tool.length_m * math.cos(theta))
        print(f"yaw {yaw_deg:5.1f} deg: cut {cut * 1e6:6.0f} cm3, cast off the end {box.cast_volume_m3 / cut:6.1%} "
              f"(law {law:5.1%}), beside left {left / cut:6.1%} right {right / cut:6.1%}, "
              f"end pile {end / square_end:6.1%} of square, fy {np.mean(fy[900:]):6.1f} N, "
              f"step {np.median(cost) * 1e6:5.0f} us", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cut", action="store_true", help="the level cut on SandBox alone")
    ap.add_argument("--yaws", type=float, nargs="+", default=[0.0, 20.0, 25.0, 35.0, -35.0, 45.0])
    ap.add_argument("task", nargs="?", type=Path, default=ROOT / "tasks/examples/side_cast.yaml")
    ap.add_argument("--out", type=Path, help="keep the two run folders here")
    ap.add_argument("--iterations", type=int, help="run exactly this many iterations, both")
    args = ap.parse_args()
    if args.cut:
        level_cut(args.yaws)
        return
    text = args.task.read_text(encoding="utf-8")
    if args.iterations:
        data = yaml.safe_load(text)
        data["termination"] = {**data.get("termination", {}), "pe_objective": "0.1 mm", "min_progress": "0 mm",
                               "max_iterations": args.iterations}
        text = yaml.safe_dump(data, sort_keys=False)
    from skillgrade.task import parse_task

    yaw_rad = parse_task(text).skills[0].params.signed_yaw_rad  # the yawed plate's band, for both
    square = yaml.safe_load(text)
    square["skills"][0]["grading"]["yaw"] = "0 deg"
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        base = args.out or Path(tmp)
        for name, task_text in (("yawed", text), ("square", yaml.safe_dump(square, sort_keys=False))):
            t0 = time.perf_counter()
            summary, (task, simulation, start) = run(task_text, base / name)
            rows[name] = {**books(summary, task, simulation, start, yaw_rad), "wall_s": time.perf_counter() - t0}
            print(name, json.dumps({k: (round(v, 3) if isinstance(v, float) else v) for k, v in rows[name].items()}),
                  flush=True)
    a, b = rows["yawed"], rows["square"]
    print(f"final PE: yawed {a['final_pe_mm']:.2f} mm, square {b['final_pe_mm']:.2f} mm "
          f"(ratio {a['final_pe_mm'] / b['final_pe_mm']:.2f}); true surface on the swath: yawed "
          f"{a['true_pe_on_swath_mm']:.2f} mm, square {b['true_pe_on_swath_mm']:.2f} mm")


if __name__ == "__main__":
    main()
