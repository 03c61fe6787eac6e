"""Suite jobs: one per task and seed, each in its own folder; per-run plots only when asked."""

from pathlib import Path

from skillgrade.experiments.execute import Job, jobs_for, run_job, task_of
from skillgrade.experiments.suite import load_suite

TASK = """
name: tiny
seed: 3
desired: {kind: flat, x_range: [30 cm, 36 cm], height: 10 cm}
initial: {kind: offset, pe: 3 mm}
skills:
  - grading: {}
termination: {max_iterations: 1}
"""


def test_a_job_per_task_and_seed_with_the_seed_added():
    suite, task_dir = load_suite("paper")
    jobs = jobs_for(suite, task_dir, Path("/out"), seeds=2)
    assert len(jobs) == 2 * len(suite.task_names())
    first, second = jobs[0], jobs[1]
    assert second.seed == first.seed + 1 and first.out != second.out
    assert not first.plots and jobs_for(suite, task_dir, Path("/out"), 1, plots=True)[0].plots


def test_a_run_draws_its_plots_only_when_asked(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(TASK)
    assert task_of(Job(path, 5, tmp_path / "a", plots=True)).output.plots
    quiet = Job(path, 5, tmp_path / "quiet")
    assert task_of(quiet).seed == 5 and not task_of(quiet).output.plots
    summary = run_job(quiet)
    assert summary["seed"] == 5 and summary["task_file"] == "tiny"
    assert (tmp_path / "quiet" / "summary.json").exists() and not (tmp_path / "quiet" / "plots").exists()
