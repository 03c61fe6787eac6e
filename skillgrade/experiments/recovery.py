"""The recovery experiment (issue 16, item 4): every task twice on the same seeds, recovery off and on.

``skillgrade experiments recovery --out DIR [--jobs N] [--seeds K]`` runs each Experiment-2 task
(the paper's Table IV rows, ``tasks/paper/suite.json``) and each task of ``tasks/recovery/`` (its
``tasks.json`` lists them, with what each stands for) with ``recovery.enabled`` false (the
*baseline*: the paper's loop, which repeats its skill) and true, on the same seeds. It writes:

- ``recovery.json``: a row per task: ``task``, ``material``, ``pe_floor_mm`` (the plan's lower
  bound, :mod:`skillgrade.planning`), and for each arm the mean over the seeds of the final PE
  against the desired profile, the iterations and the robot time, with the stop reasons; the
  recovery arm also has the PE against its working target and every recovery started, with its
  seed;
- ``targets.json``: the issue's targets, each figure beside its bound and whether it holds;
- ``report.md``: the table, the targets and ``profiles.png``, the final profiles of both arms of
  every task side by side (first seed).
"""

from __future__ import annotations

import json
import os
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from skillgrade.experiments.execute import Job
from skillgrade.experiments.registry import SuiteKind

#: The arms of the experiment: the paper's loop, and the loop that acts on its monitors.
ARMS = {"baseline": False, "recovery": True}

#: Targets of issue 16 (mm, share, ratio).
EXP2_MEDIAN_PE_MM = 5.0
NEAR_FLOOR_MM = 2.0
EXP2_NEAR_FLOOR_COUNT = 8
GAIN_SHARE = 0.6
TIME_RATIO = 1.5


class RecoveryTask(BaseModel):
    """One task of ``tasks/recovery/tasks.json``."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    task: str = Field(pattern=r"^[A-Za-z0-9_.\-]+$")
    role: str = ""
    expect_gain: bool = Field(True, description="the 60 % target applies (false: the held ramp)")


class RecoverySuite(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    comment: str = Field("", alias="$comment")
    name: str
    experiment2: str = Field(description="the tables suite whose Table IV rows are Experiment 2, relative")
    tasks: list[RecoveryTask]


def load_recovery_suite(path: Path = Path("tasks/recovery/tasks.json")) -> tuple[RecoverySuite, Path]:
    if not path.is_file():
        raise FileNotFoundError(f"no recovery suite at {path}")
    return RecoverySuite.model_validate(json.loads(path.read_text(encoding="utf-8"))), path.parent


def task_paths(suite: RecoverySuite, folder: Path) -> list[Path]:
    """Experiment 2's task files, then the recovery tasks', in the suites' order."""
    from skillgrade.experiments.suite import load_suite

    tables, table_dir = load_suite(Path(os.path.normpath(folder / suite.experiment2)))
    exp2 = [table_dir / f"{row.task}.yaml" for row in tables.rows("table4")]
    return exp2 + [folder / f"{t.task}.yaml" for t in suite.tasks]


def jobs(out: Path, seeds: int, run_plots: bool, path: Path = Path("tasks/recovery/tasks.json")) -> list[Job]:
    """Each task, each seed offset 0..seeds-1 (added to the task's seed), each arm."""
    from skillgrade.task import load_task

    suite, folder = load_recovery_suite(path)
    out_jobs = []
    for task_path in task_paths(suite, folder):
        base = load_task(task_path).seed
        for arm, enabled in ARMS.items():
            out_jobs += [Job(task_path, base + k, out / "runs" / task_path.stem / arm / f"seed_{base + k}", run_plots,
                             recovery=enabled) for k in range(seeds)]
    return out_jobs


def _mean(values: list[float | None]) -> float | None:
    kept = [v for v in values if v is not None]
    return statistics.fmean(kept) if kept else None


def _arm(runs: list[dict[str, Any]], recovery: bool) -> dict[str, Any]:
    finals = [r["final"] for r in runs]
    arm = {
        "pe_mm": _mean([f.get("pe_mm") for f in finals]),
        "iterations": _mean([f.get("iterations") for f in finals]),
        "exec_time_s": _mean([f.get("exec_time_s") for f in finals]),
        "stop_reason": Counter(r["stop_reason"] for r in runs).most_common(1)[0][0],
        "stop_reasons": [r["stop_reason"] for r in runs],
        "seeds": [r["seed"] for r in runs],
    }
    if recovery:
        arm["pe_working_mm"] = _mean([f.get("pe_working_mm") for f in finals])
        arm["recoveries"] = [{"skill": x["skill"], "iteration": x["iteration"], "x_range_m": x["x_range_m"],
                              "seed": r["seed"]} for r in runs for x in r.get("recoveries", [])]
    return arm


def rows(summaries: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A row per task of ``recovery.json``, in the order the tasks first appear."""
    tasks = list(dict.fromkeys(s["task_file"] for s in summaries))
    out = []
    for task in tasks:
        runs = {arm: [s for s in summaries if s["task_file"] == task and s.get("recovery_arm") is enabled]
                for arm, enabled in ARMS.items()}
        any_run = next(s for s in summaries if s["task_file"] == task)
        plan = any_run.get("plan") or {}
        out.append({
            "task": task,
            "material": any_run.get("material"),
            "pe_floor_mm": plan.get("pe_floor_mm"),
            "material_stretches": len(plan.get("material_stretches", [])),
            **{arm: _arm(r, ARMS[arm]) for arm, r in runs.items() if r},
        })
    return out


def _above(row: dict[str, Any], arm: str) -> float | None:
    pe, floor = row.get(arm, {}).get("pe_mm"), row.get("pe_floor_mm")
    return None if pe is None or floor is None else pe - floor


def targets(table: list[dict[str, Any]], suite: RecoverySuite) -> list[dict[str, Any]]:
    """The issue's targets on ``table`` (:func:`rows`): each with its figure, bound and verdict."""
    exp2 = [r for r in table if r["task"].startswith("exp2_") and "recovery" in r]
    mine = {t.task: t for t in suite.tasks}
    result = []
    if exp2:
        median = statistics.median(r["recovery"]["pe_mm"] for r in exp2)
        near = sum(1 for r in exp2 if _above(r, "recovery") <= NEAR_FLOOR_MM)
        base = statistics.median(r["baseline"]["pe_mm"] for r in exp2 if "baseline" in r)
        result.append(_target("Experiment 2: median final PE with recovery (mm)", median, EXP2_MEDIAN_PE_MM,
                              median <= EXP2_MEDIAN_PE_MM, f"baseline median {base:.2f} mm"))
        result.append(_target(f"Experiment 2: tasks within {NEAR_FLOOR_MM:g} mm of their floor", near,
                              EXP2_NEAR_FLOOR_COUNT, near >= EXP2_NEAR_FLOOR_COUNT, f"of {len(exp2)}"))
    for row in table:
        spec = mine.get(row["task"])
        if spec is None or not spec.expect_gain or "recovery" not in row or "baseline" not in row:
            continue
        off, on = _above(row, "baseline"), _above(row, "recovery")
        share = on / off if off and off > 0 else None
        result.append(_target(f"{row['task']}: PE above the floor, recovery over baseline", share, GAIN_SHARE,
                              share is not None and share <= GAIN_SHARE,
                              f"{on:.2f} mm against {off:.2f} mm"))
    paired = [r for r in table if "recovery" in r and "baseline" in r and r["baseline"]["exec_time_s"]]
    if paired:
        ratio = statistics.median(r["recovery"]["exec_time_s"] / r["baseline"]["exec_time_s"] for r in paired)
        result.append(_target("median robot time, recovery over baseline (per task)", ratio, TIME_RATIO,
                              ratio <= TIME_RATIO, f"over {len(paired)} tasks"))
    held = [r for r in table if r.get("material_stretches") == 0 and "recovery" in r]
    fired = [r["task"] for r in held if any(x["skill"] == "retarget" for x in r["recovery"]["recoveries"])]
    result.append(_target("retarget fired on a task whose profile the declared material holds", len(fired), 0,
                          not fired, ", ".join(fired) or f"none of {len(held)}"))
    return result


def _target(name: str, value: Any, bound: Any, holds: bool, note: str) -> dict[str, Any]:
    return {"target": name, "value": value, "bound": bound, "holds": bool(holds), "note": note}


def markdown(table: list[dict[str, Any]], checks: list[dict[str, Any]]) -> str:
    def num(v: float | None, digits: int = 2) -> str:
        return "-" if v is None else f"{v:.{digits}f}"

    lines = ["| task | material | floor (mm) | PE off (mm) | PE on (mm) | PE on, working (mm) | iterations off / on "
             "| robot time off / on (s) | stop off / on | recoveries (first seed) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        off, on = r.get("baseline", {}), r.get("recovery", {})
        first = on.get("seeds", [None])[0]
        fired = ", ".join(f"{x['skill']}@{x['x_range_m'][0]:.2f}-{x['x_range_m'][1]:.2f} (it {x['iteration']})"
                          for x in on.get("recoveries", []) if x["seed"] == first) or "-"
        lines.append(
            f"| {r['task']} | {r['material']} | {num(r['pe_floor_mm'])} | {num(off.get('pe_mm'))} | "
            f"{num(on.get('pe_mm'))} | {num(on.get('pe_working_mm'))} | {num(off.get('iterations'), 1)} / "
            f"{num(on.get('iterations'), 1)} | {num(off.get('exec_time_s'), 0)} / {num(on.get('exec_time_s'), 0)} | "
            f"{off.get('stop_reason', '-')} / {on.get('stop_reason', '-')} | {fired} |")
    lines += ["", "| target | value | bound | holds | note |", "|---|---|---|---|---|"]
    for c in checks:
        value = c["value"] if not isinstance(c["value"], float) else f"{c['value']:.2f}"
        lines.append(f"| {c['target']} | {'-' if value is None else value} | {c['bound']} | "
                     f"{'yes' if c['holds'] else 'no'} | {c['note']} |")
    return "\n".join(lines) + "\n"


def report(out: Path, summaries: list[dict[str, Any]], wall_s: float, workers: int, seeds: int,
           path: Path = Path("tasks/recovery/tasks.json")) -> Path:
    """Write ``recovery.json``, ``targets.json``, ``profiles.png`` and ``report.md`` into ``out``."""
    from skillgrade.experiments.recovery_figure import plot_profiles

    suite, _ = load_recovery_suite(path)
    out.mkdir(parents=True, exist_ok=True)
    (out / "summaries.json").write_text(json.dumps(summaries, indent=1) + "\n")
    table = rows(summaries)
    checks = targets(table, suite)
    (out / "recovery.json").write_text(json.dumps(table, indent=1) + "\n")
    (out / "targets.json").write_text(json.dumps(checks, indent=1) + "\n")
    figure = plot_profiles(out / "profiles.png", summaries)
    text = (f"# Recovery: each task with recovery off and on, same seeds\n\n{len(summaries)} runs ({seeds} seed(s) "
            f"per task and arm) with {workers} parallel jobs in {wall_s:.0f} s wall time. PE is the final "
            f"profile's against the desired one (mean over the seeds); the floor is the plan's lower bound.\n\n"
            + markdown(table, checks) + (f"\n![profiles]({figure.name})\n" if figure else ""))
    target = out / "report.md"
    target.write_text(text)
    return target


#: The suite, registered under the entry-point group ``skillgrade.suites`` as ``recovery``.
RECOVERY_SUITE = SuiteKind(
    "recovery", "each Experiment-2 and tasks/recovery task with recovery off and on (issue 16)", jobs, report)
