# yaml-language-server: $schema=../task.schema.json
# Recovery suite (issue 16): a level 4 cm cut over 55 cm in dry sand S1 with square passes; the excess
# (about 3.3 L) is more than the heap past the profile's end can take before the wall (the plan's
# budget), so the pile runs back onto the profile. Expected recovery: cast_aside.
name: level_cut_excess
seed: 43
material: {preset: S1}
desired:
  kind: flat
  x_range: [15 cm, 70 cm]
  height: 10 cm
initial: {kind: level, pe: 4 cm}
skills:
  - grading: {}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: true}
