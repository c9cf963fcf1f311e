# The two-agent valley world of "Planning Not to Talk" (AAMAS 2022), section 8,
# drawn as continuous geometry: irregular lakes and rocks on a 5 m x 5 m map.
# Cut into 1 m cells and classified by area coverage at threshold 0.5, it is
# the paper's map (worlds/paper_two_agent.yaml), row 0 at the top (y 4..5):
#   W  W  M  W  .
#   .  .  .  .  .
#   .  .  M  .  .
#   .  .  .  .  .
#   S1 G2 M  G1 S2
# Coordinates in metres, x to the right, y up.
name: paper_two_agent_continuous
description: Two robots cross a map with two valleys; lakes at the top; continuous geometry.
bounds: {min: [0, 0], max: [5, 5]}
terrain:
  # Top left: one concave lake over the two left cells of row 0.
  - kind: water
    polygon: [[0, 5], [2, 5], [2, 4.3], [1.6, 4.1], [1.2, 4.25], [0.8, 3.9], [0.3, 4.15], [0, 4.2]]
  # Top centre: the rock at the head of the ridge.
  - kind: mountain
    polygon: [[2.05, 5], [2.9, 5], [3, 4.6], [2.85, 4.2], [2.5, 4.0], [2.1, 4.25]]
  # Top right: a smaller lake.
  - kind: water
    polygon: [[3.05, 5], [4, 5], [3.95, 4.4], [3.6, 4.1], [3.2, 4.3], [3.1, 4.6]]
  # Middle: a notched rock between the two passes.
  - kind: mountain
    polygon: [[2.1, 2.2], [2.4, 2.0], [2.85, 2.1], [3.0, 2.5], [2.9, 2.9], [2.5, 3.05],
              [2.15, 2.8], [2.3, 2.5]]
  # Bottom: the rock that separates the two starts.
  - kind: mountain
    polygon: [[2.0, 0], [3.0, 0], [2.95, 0.6], [2.7, 1.05], [2.3, 0.95], [2.05, 0.5]]
robots:
  - {name: robot1, radius: 0.25, start: [0.5, 0.5], goal: {box: {min: [3, 0], max: [4, 1]}},
     max_speed: 1.0, max_acceleration: 2.0}
  - {name: robot2, radius: 0.25, start: [4.5, 0.5], goal: {box: {min: [1, 0], max: [2, 1]}},
     max_speed: 1.0, max_acceleration: 2.0}
physics:
  rate: 60              # Hz
  min_separation: 0.05  # m
  seed: 1
abstraction:
  cell_size: 1.0            # m: 5 x 5 cells
  coverage_threshold: 0.5
  collision: same_cell
  slip: 0.05
communication: {model: full}
synthesis:
  # The paper's coefficients on v - delta l - beta C-bar.
  reach_weight: 1.0
  length_weight: 0.01
  correlation_weight: 0.4
  iterations: 100
  initial_guess: {length_weight: 0.1, entropy_weight: 0.1, max_length: 20}
  baseline: greedy
  solver: fast
evaluation:
  episodes: 10000
  max_steps: 200
  seed: 1
  q: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  loss_probability: 0.1
  believed_end: resample
