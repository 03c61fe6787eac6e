"""``skillgrade experiments``: run a suite, write its tables, figures, findings and report.

Writes into OUT: ``table2.json``, ``angle.json``, ``table3.json``, ``table4.json`` (and each as
``.md`` beside the paper's numbers), ``figures/fig5-8.png``, ``summaries.json`` and ``report.md``,
which embeds the figures, checks the paper's findings one line each, scores the monitors against
the simulator's ground truth, and states its own wall time.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

from skillgrade.experiments import findings, monitor_quality, tables
from skillgrade.experiments.execute import jobs_for, run_all
from skillgrade.experiments.figures import write_figures
from skillgrade.experiments.suite import TABLES, load_suite

TITLES = {
    "table2": "Table II: force-limit violations (%), Experiment 1.1",
    "angle": "Grading angle (Sec. V-A.2, Fig. 7b): undercut and roughness, Experiment 1.2",
    "table3": "Table III: PE and execution time after the third iteration, Experiment 1.3",
    "table4": "Table IV: Experiment 2",
}


def run_suite(name: str, out: Path, jobs: int = 2, seeds: int = 1, run_plots: bool = False) -> Path:
    """Run suite ``name`` and write its report into ``out``; the report's path. ``run_plots``: every
    run folder draws its own plots too."""
    started = time.perf_counter()
    suite, task_dir = load_suite(name)
    summaries = run_all(jobs_for(suite, task_dir, out, seeds, run_plots), jobs)
    wall_s = time.perf_counter() - started
    return write_report(out, suite, summaries, wall_s, jobs, seeds)


def write_report(out: Path, suite, summaries: list[dict[str, Any]], wall_s: float, jobs: int, seeds: int) -> Path:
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
    sections.append("## Findings\n\n" + "\n".join(f.line() for f in findings.all_findings(built)) + "\n")
    exp2 = [s for s in summaries if s["task_file"].startswith("exp2_")]
    sections.append("## Monitor quality (Experiment 2, against the simulator's ground truth)\n\n"
                    + monitor_quality.markdown(monitor_quality.monitor_quality(exp2)))
    figures = write_figures(out / "figures", summaries)
    sections.append("## Figures\n\n" + "\n".join(f"![{p.stem}](figures/{p.name})" for p in figures) + "\n")
    report = out / "report.md"
    report.write_text("\n".join(sections))
    return report
