# yaml-language-server: $schema=../task.schema.json
# Experiment 1.2's adaptive task (tasks/paper/exp1_2_adaptive.yaml) with the three tracking options
# that are not in the paper: the insertion rule's velocity feedforward, the speed rule's climb cap
# and the angle rule's anticipation. The profile's flanks reach 55 deg; with the paper's rules alone
# the tool falls behind them and undercuts 7.4 mm, with these 3.4 mm (README, "Reproducing the
# paper").
name: steep_flanks
seed: 12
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
      insertion: {mode: adaptive, force_limit: 30 N, feedforward: true}
      angle: {mode: adaptive, cutting_angle: 45 deg, max_angle: 60 deg, anticipation: 0.5 s}
      speed: {mode: adaptive, max_climb_rate: 30 mm/s}
termination: {pe_objective: 2 mm, min_progress: 0.5 mm, max_iterations: 10}
output:
  dir: runs/steep_flanks
