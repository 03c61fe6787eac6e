# yaml-language-server: $schema=../task.schema.json
# Recovery suite (issue 16): a hilly spline in moist sand S2 (which holds its faces), graded from 5.5 cm
# above: the pile pushed out of each valley shifts onto the next hill (paper Fig. 8a-b). Expected
# recovery: clear_accumulation.
name: spline_shift
seed: 44
material: {preset: S2}
desired:
  kind: spline
  x_range: [20 cm, 65 cm]
  base_height: 10 cm
  amplitude: 4 cm
  n_points: 15
  seed: 44
initial: {kind: level, pe: 5.5 cm}
skills:
  - grading: {}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
recovery: {enabled: true}
