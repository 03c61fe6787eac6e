# yaml-language-server: $schema=../task.schema.json
# Recovery suite (issue 16): a 5 cm step in wet sand S3, whose cohesion holds a face that high: the
# plan finds no face it cannot hold, and retarget must not fire, whatever the monitors report.
name: step_s3
seed: 45
material: {preset: S3}
desired:
  kind: step
  x_range: [20 cm, 65 cm]
  step_at: 42.5 cm
  height_before: 12 cm
  height_after: 7 cm
initial: {kind: level, pe: 4 cm}
skills:
  - grading: {}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: true}
