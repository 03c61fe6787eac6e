# yaml-language-server: $schema=../task.schema.json
# Multi-skill: grading, then a smoothing pass (plate nearly flat, shallow, slow) once PE is met but
# Ra is not. The bed is raked across the grading line: 4 mm of sand over a level target, grooves
# 5.5 mm deep every 2.5 cm (their bottoms 1.5 mm below the target, within a hand-arranged
# surface's tolerance). Grading's angle rule (Algorithm 1) drops the plate to theta_min over each
# groove, where the measured excess falls below dz_threshold; the plate comes down onto the pile it
# carries, the force peaks (paper Fig. 6) and the insertion rule lifts it: each groove leaves a
# ridge of about 1 mm. Smoothing holds one flat angle and erases them. Compare with grade_only.yaml:
# same task, same seed, grading alone.
name: grade_then_smooth
seed: 31
material: {preset: S2}
desired: {kind: flat, x_range: [25 cm, 50 cm], height: 10 cm}
initial: {kind: raked, cover: 4 mm, groove_depth: 5.5 mm, groove_width: 1 cm, groove_spacing: 2.5 cm}
skills:
  - grading: {}
  - smoothing: {angle: 5 deg, speed: 5 mm/s, max_depth: 2 mm, pe_band: 15 mm}
termination: {pe_objective: 1 mm, min_progress: 0.2 mm, max_iterations: 8, ra_objective: 0.05 mm}
