# yaml-language-server: $schema=../task.schema.json
# Experiment 1.3 (Table III): progress speed adaptive, sand S2;
# the paper compares after the third iteration.
name: exp1_3_adaptive
seed: 13
material: {preset: S2}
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
      insertion: {mode: adaptive, force_limit: 30 N}
      angle: {mode: adaptive, cutting_angle: 45 deg, max_angle: 60 deg}
      speed: {mode: adaptive}  # Table I
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 3}
recovery: {enabled: false}  # the paper reproduced: its loop only repeats the skill (Sec. IV-B)
