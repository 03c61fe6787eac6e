# yaml-language-server: $schema=../task.schema.json
# Recovery suite (issue 16): a 4 cm ramp at 22 deg in dry sand S1, below its 33 deg repose angle: the
# material holds it. retarget must not fire here.
name: ramp_held_dry
seed: 42
material: {preset: S1}
desired:
  kind: points
  points: [[20 cm, 8 cm], [37 cm, 8 cm], [47 cm, 12 cm], [65 cm, 12 cm]]
initial: {kind: level, pe: 4 cm}
skills:
  - grading: {}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: true}
