"""Every task file shipped under tasks/ validates, and the published schema is current."""

import json
from pathlib import Path

import pytest

from skillgrade.skills.registry import builtin_registry
from skillgrade.task import json_schema, load_task

TASKS = Path(__file__).resolve().parents[2] / "tasks"


TASK_FILES = sorted(TASKS.rglob("*.yaml"))


@pytest.mark.parametrize("path", TASK_FILES, ids=lambda p: str(p.relative_to(TASKS)))
def test_shipped_task_validates(path):
    task = load_task(path)
    assert task.name


def test_published_schema_matches_the_code():
    published = json.loads((TASKS / "task.schema.json").read_text())
    assert published == json_schema(builtin_registry()), "run `make schema`"


def test_every_suite_row_names_a_shipped_task():
    from skillgrade.experiments.suite import TABLES, load_suite

    for suite_file in TASKS.rglob("suite.json"):
        suite, task_dir = load_suite(suite_file)
        assert all((task_dir / f"{name}.yaml").is_file() for name in suite.task_names())
        assert all(suite.rows(table) for table in TABLES)


def test_the_papers_tasks_reproduce_the_paper_without_recovery_and_the_others_recover():
    """The paper's loop only repeats its skill (Sec. IV-B): its tasks turn recovery off (issue 16)."""
    for path in TASK_FILES:
        recovers = bool(load_task(path).recovery.entries())
        assert recovers != (path.parent.name == "paper"), path
