"""Malformed and impossible task files fail with the field path and the line."""

import textwrap

import pytest

from skillgrade.task import TaskFileError, parse_task

VALID = """\
name: t
desired: {kind: spline, x_range: [12.5 cm, 72.5 cm], base_height: 10 cm, amplitude: 4 cm}
initial: {kind: level, pe: 5.5 cm}
skills:
  - grading:
      insertion: {force_limit: 30 N}
      speed:
        table:
          - {below: 2 mm, speed: 5 mm/s}
          - {below: 5 mm, speed: 10 mm/s}
          - {below: 10 mm, speed: 20 mm/s}
          - {speed: 30 mm/s}
"""


def issues(text):
    with pytest.raises(TaskFileError) as info:
        parse_task(textwrap.dedent(text), "t.yaml")
    return info.value.issues


def only(text):
    (issue,) = issues(text)
    return issue


def test_valid_file_converts_units_to_si():
    task = parse_task(VALID)
    grading = task.skills[0].params
    assert grading.insertion.force_limit == 30.0
    assert grading.speed.table[0].speed == pytest.approx(0.005)
    assert task.desired.x_range == pytest.approx((0.125, 0.725))
    assert task.skills[0].name == "grading"


def test_unknown_top_level_key_suggests_the_close_one():
    issue = only(VALID + "termnation: {max_iterations: 3}\n")
    assert (issue.file, issue.line, issue.path) == ("t.yaml", 13, "termnation")
    assert "did you mean 'termination'" in issue.message


def test_wrong_type_deep_in_a_skill_block():
    issue = only(VALID.replace("{below: 10 mm, speed: 20 mm/s}", "{below: 10 mm, speed: fast}"))
    assert issue.path == "skills[0].grading.speed.table[2].speed"
    assert issue.line == 11


def test_bad_unit_names_field_and_line():
    issue = only(VALID.replace("force_limit: 30 N", "force_limit: 30 mm"))
    assert issue.path == "skills[0].grading.insertion.force_limit"
    assert issue.line == 6 and "not a force unit" in issue.message


def test_unknown_key_inside_a_skill_block():
    issue = only(VALID.replace("force_limit: 30 N", "force_limt: 30 N"))
    assert issue.path == "skills[0].grading.insertion.force_limt"
    assert "did you mean 'force_limit'" in issue.message


def test_unknown_skill_and_unknown_kind_get_suggestions():
    found = issues(VALID.replace("  - grading:", "  - grding:").replace("kind: spline", "kind: splin"))
    assert [(i.path, i.line) for i in found] == [("desired", 2), ("skills[0]", 5)]
    assert "did you mean 'spline'" in found[0].message
    assert "did you mean 'grading'" in found[1].message


def test_missing_field_points_at_its_block():
    issue = only(VALID.replace(", amplitude: 4 cm", ""))
    assert (issue.path, issue.line) == ("desired.amplitude", 2)
    assert "required" in issue.message.lower()


def test_every_problem_is_reported_at_once():
    found = issues(VALID.replace("name: t", "name: t\nseed: -1").replace("pe: 5.5 cm", "pe: 5.5 N"))
    assert {i.path for i in found} == {"seed", "initial.pe"}


def test_broken_yaml_reports_line_and_column():
    issue = only("name: t\ndesired: {kind: spline\nskills: []\n")
    assert issue.line == 3 and issue.column is not None and "YAML syntax" in issue.message


def test_cross_field_rule_of_a_skill_is_reported_on_its_block():
    issue = only(VALID.replace("insertion: {force_limit: 30 N}", "angle: {mode: fixed}"))
    assert issue.path == "skills[0].grading.angle" and "fixed_angle" in issue.message


def test_desired_above_initial_is_refused_for_subtractive_skills():
    issue = only(VALID.replace("{kind: level, pe: 5.5 cm}", "{kind: points, points: [[0.1, 0.05], [0.8, 0.2]]}"))
    assert issue.path == "initial" and "Assumption 1" in issue.message and "only removes" in issue.message


def test_raked_grooves_may_dip_below_the_desired_profile_within_the_tolerance_only():
    raked = "{kind: raked, cover: 4 mm, groove_depth: %s, groove_width: 1 cm, groove_spacing: 2.5 cm}"
    parse_task(VALID.replace("{kind: level, pe: 5.5 cm}", raked % "5.5 mm"))  # 1.5 mm below: accepted
    issue = only(VALID.replace("{kind: level, pe: 5.5 cm}", raked % "7 mm"))
    assert issue.path == "initial" and "3.0 mm below" in issue.message and "Assumption 1" in issue.message


def test_raked_grooves_wider_than_their_pitch_are_refused_on_the_block():
    issue = only(VALID.replace("{kind: level, pe: 5.5 cm}", "{kind: raked, cover: 4 mm, groove_depth: 3 mm, groove_width: 3 cm}"))
    assert issue.path.startswith("initial") and "groove_width" in issue.message


def test_profile_outside_the_box_is_refused():
    issue = only(VALID.replace("[12.5 cm, 72.5 cm]", "[12.5 cm, 90 cm]"))
    assert issue.path == "desired" and "outside the box" in issue.message


def test_unreachable_initial_pe_is_refused_on_initial():
    issue = only(VALID.replace("pe: 5.5 cm", "pe: 1 mm"))
    assert issue.path == "initial" and "level initial surface" in issue.message


def test_plugin_that_cannot_be_imported():
    issue = only("plugins: [no_such_module_for_skillgrade]\n" + VALID)
    assert (issue.path, issue.line) == ("plugins[0]", 1)


def test_a_file_that_is_not_a_mapping():
    assert "mapping" in only("- 1\n- 2\n").message


FILL = """\
name: t
material: {preset: W1}
desired: {kind: flat, x_range: [25 cm, 60 cm], height: 10 cm}
initial: {kind: points, points: [[25 cm, 8 cm], [40 cm, 8 cm], [45 cm, 11 cm], [60 cm, 11 cm]]}
tool:
  dispenser: {capacity: 2 L, max_rate: 50 cm^3/s}
skills:
  - plastering: {load: 1 L}
  - grading: {}
"""


def test_a_fill_and_grade_task_with_a_dispenser_is_accepted():
    task = parse_task(FILL, "t.yaml")
    assert task.tool.dispenser.capacity == pytest.approx(0.002)
    assert task.tool.dispenser.max_rate == pytest.approx(5e-5)
    assert [entry.name for entry in task.skills] == ["plastering", "grading"]


def test_grading_alone_on_a_partial_deficit_is_refused_and_points_at_plastering():
    issue = only(FILL.replace("  - plastering: {load: 1 L}\n", ""))
    assert issue.path == "initial"
    assert "20.0 mm below" in issue.message and "only removes material (Assumption 1)" in issue.message
    assert "plastering" in issue.message


def test_plastering_alone_on_a_partial_excess_is_refused():
    issue = only(FILL.replace("  - grading: {}\n", ""))
    assert issue.path == "initial" and "10.0 mm above" in issue.message and "only adds material" in issue.message


def test_plastering_without_a_dispenser_names_the_skill_and_its_line():
    issue = only(FILL.replace("tool:\n  dispenser: {capacity: 2 L, max_rate: 50 cm^3/s}\n", ""))
    assert issue.path == "skills[0].plastering" and issue.line == 6 and "no dispenser" in issue.message
