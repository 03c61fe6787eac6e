# yaml-language-server: $schema=../task.schema.json
# Recovery suite (issue 16): a 5 cm ramp at 45 deg in dry sand S1, whose loose repose angle is 33 deg:
# the face cannot stand as desired, and every pass that cuts it to the line sees it collapse.
# Expected recovery: retarget (the plan marks the face) to the stable projection.
name: ramp_steep_dry
seed: 41
material: {preset: S1}
desired:
  kind: points
  points: [[20 cm, 8 cm], [40 cm, 8 cm], [45 cm, 13 cm], [65 cm, 13 cm]]
initial: {kind: level, pe: 4 cm}
skills:
  - grading: {}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: true}
