# yaml-language-server: $schema=../task.schema.json
# Side-casting (issue 15): a level 4 cm cut over 15-70 cm of dry sand S1. The excess (about 4 cm
# x 55 cm x the plate's width) is more than the 15 cm between the profile's end and the wall can
# take, so a square plate dumps a heap there that slumps back over the graded end. Yawed by 35 deg
# (a grader's blade angle), the plate casts part of what it cuts off its trailing end into a
# windrow on the left of the travel direction (+y). Compare with yaw 0:
#   .venv/bin/python benchmarks/side_cast_task.py tasks/examples/side_cast.yaml
name: side_cast
description: level 4 cm cut in S1, plate yawed 35 deg, casting left
seed: 3
material: {preset: S1}
desired:
  kind: flat
  x_range: [15 cm, 70 cm]
  height: 10 cm
initial: {kind: level, pe: 4 cm}
skills:
  - grading:
      yaw: 35 deg
      cast_side: left
termination:
  pe_objective: 2 mm
  min_progress: 0.5 mm
  max_iterations: 6
output:
  dir: runs/side_cast
