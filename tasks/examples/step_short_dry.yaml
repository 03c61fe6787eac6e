# yaml-language-server: $schema=../task.schema.json
# A 3 cm step in dry sand S1 over 25 cm: the face cannot stand, and where it fails it spreads to
# both sides of the desired line. The best a surface at or above the desired profile can do is
# 7.14 mm, and a run without recovery ends below it, at 5.12 mm, because part of its face lies under
# the target; the feasibility plan's floor (skillgrade plan), the PE of the stable profile nearest
# the desired one, is 3.71 mm, a bound no run goes below (README, "Command line").
name: step_short_dry
seed: 4
material: {preset: S1}
desired: {kind: step, x_range: [25 cm, 50 cm], step_at: 37.5 cm, height_before: 11 cm, height_after: 8 cm}
initial: {kind: offset, pe: 1.5 cm}
skills: [{grading: {}}]
termination: {max_iterations: 4}
output: {dir: runs/step_short_dry}
