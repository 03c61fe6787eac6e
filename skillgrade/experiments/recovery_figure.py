"""``profiles.png`` of the recovery experiment: each task's final profiles, recovery off and on."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # headless: plots go to files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skillgrade.run.run_folder import read_csv  # noqa: E402


def _first(summaries: list[dict[str, Any]], task: str, enabled: bool) -> dict[str, Any] | None:
    return next((s for s in summaries if s["task_file"] == task and s.get("recovery_arm") is enabled
                 and any((Path(s["run_dir"]) / "profiles").glob("iteration_*.csv"))), None)


def _draw(ax, summary: dict[str, Any], title: str) -> None:
    run = Path(summary["run_dir"])
    last = read_csv(sorted((run / "profiles").glob("iteration_*.csv"))[-1])
    x = last["x_m"] * 100
    ax.plot(x, last["desired_m"] * 100, "k--", lw=1, label="desired")
    plan_file = run / "plan.json"
    if plan_file.is_file():
        profiles = json.loads(plan_file.read_text())["profiles"]
        if "stable_target_m" in profiles:
            ax.plot(np.asarray(profiles["x_m"]) * 100, np.asarray(profiles["stable_target_m"]) * 100, ":",
                    color="tab:green", lw=1, label="stable projection")
    if summary.get("working_target_m"):
        ax.plot(x, np.asarray(summary["working_target_m"]) * 100, color="tab:orange", lw=1, label="working target")
    ax.plot(x, last["z_m"] * 100, color="tab:blue", lw=1.5, label="final")
    final = summary["final"]
    ax.set_title(f"{title}: PE {final.get('pe_mm', float('nan')):.1f} mm, {final.get('iterations', 0)} it, "
                 f"{summary['stop_reason']}", fontsize=8)
    ax.tick_params(labelsize=7)


def plot_profiles(path: Path, summaries: list[dict[str, Any]]) -> Path | None:
    """Draw every task's first-seed final profile of both arms side by side into ``path``; None
    when no run measured a profile."""
    tasks = [t for t in dict.fromkeys(s["task_file"] for s in summaries)
             if _first(summaries, t, False) or _first(summaries, t, True)]
    if not tasks:
        return None
    fig, axes = plt.subplots(len(tasks), 2, figsize=(10, 2.2 * len(tasks)), squeeze=False, sharex="row")
    for row, task in enumerate(tasks):
        for col, (arm, enabled) in enumerate((("off", False), ("on", True))):
            summary = _first(summaries, task, enabled)
            ax = axes[row][col]
            if summary is None:
                ax.set_axis_off()
                continue
            _draw(ax, summary, f"{task}, recovery {arm}")
            ax.set_ylabel("z (cm)", fontsize=7)
    axes[0][1].legend(fontsize=6, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("x (cm)", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
