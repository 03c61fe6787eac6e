# yaml-language-server: $schema=../task.schema.json
# Experiment 2 (Table IV, Fig. 8): profile 3, cubic spline through 15 random equidistant points, sand S1; all adaptations on.
name: exp2_p3_s1
seed: 23
material: {preset: S1}
desired:
  kind: spline
  x_range: [20 cm, 65 cm]
  base_height: 10 cm
  amplitude: 4 cm
  n_points: 15
  seed: 23
initial: {kind: level, pe: 5.5 cm}
skills:
  - grading:
      insertion: {mode: adaptive, force_limit: 30 N}
      angle: {mode: adaptive, cutting_angle: 45 deg, max_angle: 60 deg}
      speed: {mode: adaptive}  # Table I
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: false}  # the paper reproduced: its loop only repeats the skill (Sec. IV-B)
