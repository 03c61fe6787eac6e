import math

import numpy as np
import pytest

from skillgrade.sim.materials import PRESETS
from skillgrade.skills.registry import builtin_registry
from skillgrade.task import TaskFileError, json_schema, parse_task

BASE = """\
name: t
desired: {kind: flat, x_range: [0.2, 0.6], height: 0.1}
initial: {kind: offset, pe: 0.05}
skills: [{grading: {}}]
"""


def test_defaults_follow_the_paper():
    task = parse_task(BASE)
    assert task.material.material() == PRESETS["S2"]
    assert task.sandbox.size == (0.85, 0.66, 0.25)
    assert task.termination.pe_objective == pytest.approx(0.002)
    assert task.termination.min_progress == pytest.approx(0.0005)
    grading = task.skills[0].params
    assert grading.angle.cutting_angle == pytest.approx(math.radians(45))
    assert [b.speed for b in grading.speed.table] == pytest.approx([0.005, 0.01, 0.02, 0.03])
    assert task.tool_geometry().width_m == pytest.approx(0.15)
    assert task.run_dir == "runs/t"


def test_preset_overrides_convert_units():
    task = parse_task(BASE + "material: {preset: S1, parameters: {cohesion: 0.1 kPa, repose_angle: 34 deg}}\n")
    material = task.material.material()
    assert material.cohesion_pa == pytest.approx(100.0)
    assert material.repose_angle_rad == pytest.approx(math.radians(34))
    assert material.bulk_density_kg_m3 == PRESETS["S1"].bulk_density_kg_m3
    assert material.name == "S1*"


def test_explicit_material_must_be_complete():
    with pytest.raises(TaskFileError) as info:
        parse_task(BASE + "material: {preset: null, parameters: {cohesion: 1 kPa}}\n")
    (issue,) = info.value.issues
    assert issue.path == "material" and "bulk_density" in issue.message


def test_profiles_sample_the_grid_cells_of_the_span():
    task = parse_task(BASE)
    x = task.profile_x_m()
    assert x[0] >= 0.2 and x[-1] <= 0.6 and x.size == 160
    assert task.desired_profile().x_m.tolist() == x.tolist()


def test_json_schema_lists_skills_and_forbids_unknown_keys():
    schema = json_schema(builtin_registry())
    assert schema["title"] == "skillgrade task"
    assert schema["additionalProperties"] is False
    assert "GradingParams" in schema["$defs"]
    assert set(schema["required"]) >= {"name", "desired", "initial", "skills"}


# ------------------------------------------------------------------ sandbox.fill (issue 14, item 4)


def with_fill(fill: str, extra: str = "") -> str:
    return BASE + f"sandbox: {{fill: {fill}}}\n" + extra


def fill_issues(text):
    with pytest.raises(TaskFileError) as info:
        parse_task(text, "t.yaml")
    return info.value.issues


def test_the_default_fill_is_a_bed_as_wide_as_the_tool_plus_margins_at_the_repose_angle():
    task = parse_task(BASE)
    fill = task.sandbox.fill
    assert fill.kind == "bed" and fill.width is None and fill.mass is None
    assert fill.margin == pytest.approx(0.05)
    x_range, width, slope = task.bed_geometry()
    assert width == pytest.approx(0.15 + 2 * 0.05)
    assert slope == pytest.approx(PRESETS["S2"].repose_angle_rad)
    x = task.profile_x_m()  # the profile's span plus one tool length of run-in either side
    assert x_range == pytest.approx((x[0] - 0.10, x[-1] + 0.10))


def test_the_bed_fields_take_units():
    task = parse_task(with_fill("{kind: bed, width: 30 cm, side_slope: 35 deg, length: [15 cm, 70 cm]}"))
    x_range, width, slope = task.bed_geometry()
    assert x_range == pytest.approx((0.15, 0.70))
    assert (width, slope) == pytest.approx((0.30, math.radians(35)))
    assert parse_task(with_fill("{kind: bed, margin: 2 cm}")).bed_geometry()[1] == pytest.approx(0.19)


def test_the_default_run_in_is_clipped_to_the_box():
    text = BASE.replace("x_range: [0.2, 0.6]", "x_range: [0.05, 0.80]")
    assert parse_task(text).bed_geometry()[0] == pytest.approx((0.0, 0.85))


def test_kind_full_reproduces_the_extruded_profile_exactly():
    from skillgrade.world_model.heightmap import HeightMap

    task = parse_task(with_fill("{kind: full}"))
    np.testing.assert_array_equal(
        task.initial_height_map().z_m, HeightMap.from_profile(task.grid(), task.initial_profile()).z_m
    )


def test_the_simulator_fills_the_box_with_the_tasks_initial_state():
    from skillgrade.simulation import Simulation
    from skillgrade.world_model.heightmap import HeightMap

    full = parse_task(with_fill("{kind: full}"))
    np.testing.assert_array_equal(
        Simulation(full).sandbox.heights_m, HeightMap.from_profile(full.grid(), full.initial_profile()).z_m
    )
    bed = parse_task(BASE)
    np.testing.assert_array_equal(Simulation(bed).sandbox.heights_m, bed.initial_height_map().z_m)


def test_a_bed_narrower_than_the_tool_is_refused_on_its_width():
    (issue,) = fill_issues(with_fill("{kind: bed, width: 12 cm}"))
    assert issue.path == "sandbox.fill.width"
    assert "narrower than the tool (15.0 cm)" in issue.message


def test_a_bed_leaving_the_box_is_refused_on_the_field_that_places_it():
    (issue,) = fill_issues(with_fill("{kind: bed, width: 70 cm}"))
    assert issue.path == "sandbox.fill.width" and "leaves the box" in issue.message
    (issue,) = fill_issues(with_fill("{kind: bed, margin: 30 cm}"))
    assert issue.path == "sandbox.fill.margin" and "tool width plus 2 x margin" in issue.message
    (issue,) = fill_issues(with_fill("{kind: bed, length: [10 cm, 90 cm]}"))
    assert issue.path == "sandbox.fill.length" and "leaves the box" in issue.message
    (issue,) = fill_issues(BASE + "sandbox: {line_y: 10 cm}\n")  # the default 25 cm top off the line
    assert issue.path == "sandbox.fill.margin" and "leaves the box" in issue.message


def test_bad_bed_fields_are_refused_by_name():
    assert [i.path for i in fill_issues(with_fill("{kind: bed, side_slope: 95 deg}"))] == ["sandbox.fill.side_slope"]
    assert [i.path for i in fill_issues(with_fill("{kind: bed, width: 0}"))] == ["sandbox.fill.width"]
    (issue,) = fill_issues(with_fill("{kind: bed, width: 30 cm, mass: 80 kg}"))
    assert issue.path.startswith("sandbox.fill") and "width or mass" in issue.message
    (issue,) = fill_issues(with_fill("{kind: bed, length: [60 cm, 20 cm]}"))
    assert issue.path.startswith("sandbox.fill") and "length must increase" in issue.message
    (issue,) = fill_issues(with_fill("{kind: heap}"))
    assert issue.path == "sandbox.fill" and "unknown kind 'heap'" in issue.message


def test_a_bed_of_a_given_mass_has_the_top_width_that_holds_it():
    from skillgrade.world_model.bed import bed_volume_m3

    task = parse_task(with_fill("{kind: bed, mass: 70 kg}"))
    rho = task.material.material().bulk_density_kg_m3
    assert bed_volume_m3(task.initial_height_map()) * rho == pytest.approx(70.0, rel=1e-3)
    assert task.bed_geometry()[1] > 0.15


def test_a_mass_too_small_for_a_bed_as_wide_as_the_tool_is_refused_with_the_least_mass():
    (issue,) = fill_issues(with_fill("{kind: bed, mass: 20 kg}"))
    assert issue.path == "sandbox.fill.mass"
    assert "narrower than the tool" in issue.message and "a bed as wide as the tool holds" in issue.message
    (issue,) = fill_issues(with_fill("{kind: bed, mass: 500 kg}"))
    assert issue.path == "sandbox.fill.mass" and "wider than the box" in issue.message


# ------------------------------------------------------------------ side-casting (issue 15, item 3)


def test_a_grading_yaw_in_human_units_and_its_side():
    task = parse_task(BASE.replace("{grading: {}}", "{grading: {yaw: 35 deg, cast_side: right}}"))
    assert task.skills[0].params.signed_yaw_rad == pytest.approx(-math.radians(35))
    assert parse_task(BASE).skills[0].params.signed_yaw_rad == 0.0


@pytest.mark.parametrize("block, field", [("{yaw: 70 deg}", "yaw"), ("{cast_side: behind}", "cast_side")])
def test_a_yaw_out_of_range_or_an_unknown_side_is_refused_naming_the_field(block, field):
    with pytest.raises(TaskFileError) as info:
        parse_task(BASE.replace("{grading: {}}", f"{{smoothing: {block}}}"), "t.yaml")
    (issue,) = info.value.issues
    assert issue.path == f"skills[0].smoothing.{field}"


def test_json_schema_documents_the_yaw_of_every_plate_skill():
    defs = json_schema(builtin_registry())["$defs"]
    for model in ("GradingParams", "SmoothingParams", "PlasteringParams"):
        properties = defs[model]["properties"]
        assert "deg" in properties["yaw"]["anyOf"][1]["pattern"] and "60 deg" in properties["yaw"]["description"]
        assert properties["cast_side"]["enum"] == ["left", "right"]


def test_a_new_task_recovers_with_every_builtin_recovery_in_order():
    task = parse_task(BASE)
    assert [e.name for e in task.recovery.entries()] == ["retarget", "clear_accumulation", "cast_aside"]
    off = parse_task(BASE + "recovery: {enabled: false}\n")
    assert off.recovery.entries() == [] and not off.recovery.enabled
    chosen = parse_task(BASE + "recovery: {skills: [{cast_aside: {yaw: 30 deg, cast_side: right}}]}\n")
    (entry,) = chosen.recovery.entries()
    assert entry.params.signed_yaw_rad == pytest.approx(-math.radians(30))


def test_an_unknown_recovery_or_a_recovery_among_the_skills_is_refused_with_its_line():
    with pytest.raises(TaskFileError) as info:
        parse_task(BASE + "recovery:\n  skills: [{retarged: {}}]\n")
    (issue,) = info.value.issues
    assert str(issue) == "<task>:6: recovery.skills[0]: unknown skill 'retarged'; did you mean 'retarget'?"
    with pytest.raises(TaskFileError) as info:
        parse_task(BASE.replace("{grading: {}}", "{cast_aside: {}}"))
    assert "skills[0]: unknown skill 'cast_aside'; allowed: grading, plastering, smoothing" in str(info.value.issues[0])
