"""``skillgrade experiments``: run a suite, write its tables, figures, findings and report.

Writes into OUT: ``table2.json``, ``angle.json``, ``table3.json``, ``table4.json`` (and each as
``.md`` beside the paper's numbers), ``findings.json`` (``[{"name", "status", "criterion",
"evidence"}]``, :mod:`~skillgrade.experiments.findings`), ``monitor_quality.json``
(:mod:`~skillgrade.experiments.monitor_quality`), ``figures/fig5-8.png``, ``summaries.json`` and
``report.md``, which renders all of them and states the suite's own wall time.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from skillgrade.experiments import findings, monitor_quality, tables
from skillgrade.experiments.execute import run_all
from skillgrade.experiments.figures import write_figures
from skillgrade.experiments.suite import DEFAULT_SEEDS, TABLES, Suite

TITLES = {
    "table2": "Table II: force-limit violations (%), Experiment 1.1",
    "angle": "Grading angle (Sec. V-A.2, Fig. 7b): undercut and roughness, Experiment 1.2",
    "table3": "Table III: PE and execution time after the third iteration, Experiment 1.3",
    "table4": "Table IV: Experiment 2",
}


def run_suite(name: str, out: Path, jobs: int = 2, seeds: int = DEFAULT_SEEDS, run_plots: bool = False) -> Path:
    """Run the suite ``name`` (:func:`skillgrade.experiments.registry.resolve_suite`: a registered
    suite, or a tables suite by name or path) and write its report into ``out``; the report's path.
    ``run_plots``: every run folder draws its own plots too."""
    from skillgrade.experiments.registry import resolve_suite

    kind = resolve_suite(name)
    started = time.perf_counter()
    summaries = run_all(kind.jobs(out, seeds, run_plots), jobs)
    return kind.report(out, summaries, time.perf_counter() - started, jobs, seeds)


def step_x_m(suite: Suite, task_dir: Path) -> float | None:
    """Where the step of Experiment 2's profile 4 is (m): the steepest point of its desired profile."""
    from skillgrade.task import load_task

    row = next((r for r in suite.rows("table4") if r.keys.get("profile") == 4), None)
    if row is None:
        return None
    desired = load_task(task_dir / f"{row.task}.yaml").desired_profile()
    slope = np.abs(np.diff(desired.z_m) / np.diff(desired.x_m))
    k = int(np.argmax(slope))
    return float(0.5 * (desired.x_m[k] + desired.x_m[k + 1]))


def write_report(out: Path, suite: Suite, summaries: list[dict[str, Any]], wall_s: float, jobs: int, seeds: int,
                 step_at_m: float | None = None) -> Path:
    """Write the suite's tables, findings, monitor scores, figures and report into ``out``; the
    report's path. ``step_at_m``: x (m) of profile 4's step, for the step-collapse finding."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "summaries.json").write_text(json.dumps(summaries, indent=1) + "\n")
    built = {table: tables.build_table(table, suite, summaries) for table in TABLES}
    sections = [f"# {suite.name}: the paper's experiments reproduced on the simulator\n",
                f"{len(summaries)} runs ({seeds} seed(s) per task) with {jobs} parallel jobs in "
                f"{wall_s:.0f} s wall time.\n"]
    for table, rows in built.items():
        (out / f"{table}.json").write_text(json.dumps(rows, indent=1) + "\n")
        text = tables.markdown(table, rows) if rows else "(no rows)\n"
        (out / f"{table}.md").write_text(f"# {TITLES[table]}\n\n{text}")
        sections.append(f"## {TITLES[table]}\n\n{text}")
    found = findings.all_findings(built, step_at_m)
    (out / "findings.json").write_text(json.dumps([f.to_dict() for f in found], indent=1) + "\n")
    counts = ", ".join(f"{sum(f.status == s for f in found)} {s}" for s in (findings.PASS, findings.FAIL,
                                                                          findings.NOT_RESOLVED))
    sections.append(f"## Findings ({counts})\n\n" + "\n".join(f.line() for f in found) + "\n")
    exp2 = [s for s in summaries if s["task_file"].startswith("exp2_")]
    quality = monitor_quality.monitor_quality(exp2)
    (out / "monitor_quality.json").write_text(json.dumps(quality, indent=1) + "\n")
    sections.append("## Monitor quality (Experiment 2, against the simulator's ground truth)\n\n"
                    + monitor_quality.markdown(quality))
    figures = write_figures(out / "figures", summaries)
    sections.append("## Figures\n\n" + "\n".join(f"![{p.stem}](figures/{p.name})" for p in figures) + "\n")
    report = out / "report.md"
    report.write_text("\n".join(sections))
    return report
