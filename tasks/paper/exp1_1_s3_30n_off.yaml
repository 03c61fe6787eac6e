# yaml-language-server: $schema=../task.schema.json
# Experiment 1.1 (Table II): insertion adaptation off, F_lim 30 N, sand S3.
# Angle and speed adaptation on; the Experiment-1 profile of tasks/default.yaml.
name: exp1_1_s3_30n_off
seed: 11
material: {preset: S3}
desired:
  kind: spline
  x_range: [20 cm, 65 cm]
  base_height: 10 cm
  amplitude: 4 cm
  n_points: 15
  seed: 7
initial: {kind: level, pe: 5.5 cm}
skills:
  - grading:
      insertion: {mode: fixed, force_limit: 30 N}
      angle: {mode: adaptive, cutting_angle: 45 deg, max_angle: 60 deg}
      speed: {mode: adaptive}  # Table I
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: false}  # the paper reproduced: its loop only repeats the skill (Sec. IV-B)
