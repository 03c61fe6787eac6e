# yaml-language-server: $schema=../task.schema.json
# The comparison for grade_then_smooth.yaml: the same task and seed, grading alone.
name: grade_only
seed: 31
material: {preset: S2}
desired: {kind: flat, x_range: [25 cm, 50 cm], height: 10 cm}
initial: {kind: raked, cover: 4 mm, groove_depth: 5.5 mm, groove_width: 1 cm, groove_spacing: 2.5 cm}
skills:
  - grading: {}
termination: {pe_objective: 1 mm, min_progress: 0.2 mm, max_iterations: 8, ra_objective: 0.05 mm}
