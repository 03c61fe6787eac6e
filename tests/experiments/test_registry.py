"""The suite registry: suites by name, each its runs and its report (issue 16, item 4)."""

import json
from pathlib import Path

import pytest

from skillgrade.experiments import registry
from skillgrade.experiments.execute import Job
from skillgrade.experiments.registry import SuiteKind, register_suite, resolve_suite, unregister_suite
from skillgrade.experiments.report import run_suite
from tests.short_task import short_task

ROOT = Path(__file__).resolve().parents[2]

SHORT = short_task(1, plots=False)


def test_the_paper_suite_resolves_by_name_and_by_path(monkeypatch):
    monkeypatch.chdir(ROOT)
    by_name = resolve_suite("paper")
    by_path = resolve_suite(ROOT / "tasks" / "paper" / "suite.json")
    assert by_name.name == by_path.name == "paper"
    jobs = by_name.jobs(Path("/tmp/out"), 2, False)
    assert len(jobs) == 2 * len({job.task_path for job in jobs}) and all(isinstance(j, Job) for j in jobs)


def test_an_unknown_suite_names_what_exists(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    kind = SuiteKind("toy", "a toy", lambda out, seeds, plots: [], lambda *a: Path("x"))
    register_suite(kind)
    try:
        with pytest.raises(FileNotFoundError, match="registered suites: .*toy"):
            resolve_suite("nosuch")
        with pytest.raises(ValueError, match="already registered"):
            register_suite(SuiteKind("toy", "another", kind.jobs, kind.report))
    finally:
        unregister_suite("toy")


def test_a_registered_suite_runs_its_jobs_and_builds_its_report(tmp_path):
    task = tmp_path / "tiny.yaml"
    task.write_text(SHORT)
    seen = {}

    def jobs(out, seeds, plots):
        return [Job(task, 5 + k, out / "runs" / f"seed_{5 + k}", plots) for k in range(seeds)]

    def report(out, summaries, wall_s, workers, seeds):
        seen.update(summaries=summaries, workers=workers, seeds=seeds)
        path = out / "report.md"
        path.write_text(json.dumps([s["final"]["pe_mm"] for s in summaries]))
        return path

    register_suite(SuiteKind("tiny", "one short task", jobs, report))
    try:
        path = run_suite("tiny", tmp_path / "out", jobs=1, seeds=2)
    finally:
        unregister_suite("tiny")
    assert path == tmp_path / "out" / "report.md"
    assert seen["workers"] == 1 and seen["seeds"] == 2
    assert [s["seed"] for s in seen["summaries"]] == [5, 6]
    assert all((tmp_path / "out" / "runs" / f"seed_{k}" / "summary.json").is_file() for k in (5, 6))


def test_entry_points_must_name_suite_kinds(monkeypatch):
    class Point:
        name, value = "bad", "somewhere:THING"

        def load(self):
            return object()

    monkeypatch.setattr(registry, "_LOADED", False)
    monkeypatch.setattr(registry, "entry_points", lambda group: [Point()])
    with pytest.raises(ValueError, match="does not name a SuiteKind"):
        registry.suite_names()
