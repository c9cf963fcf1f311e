# Two robots swap sides of a long rocky ridge on a 6 m x 5 m map. The ridge
# blocks line of sight between the two lanes, so the robots can talk only
# when both are near the same end of it: most of the time they must act on
# what they imagine of each other. Each must cross the other's lane at one of
# the two ends, and they must not pick the same end at the same time.
# What the paper's worlds do not exercise: line-of-sight communication that
# mountains cut, collisions by the same_cell_or_swap rule (the default: two
# robots in one cell or exchanging cells, so the grid never plans two robots
# through each other), and
# slip as a physical disturbance (the target of an epoch moved to another of
# the cell's valid moves, as the grid's kernel says).
# By coverage at threshold 0.5 the 1 m cells read (row 0 at the top, y 4..5):
#   S2 .  .  .  .  G1
#   .  M  M  M  M  .
#   .  M  M  M  M  .
#   .  M  M  M  M  .
#   S1 .  .  .  .  G2
name: ridge_crossing
description: Two robots swap sides of a ridge that blocks their line of sight.
bounds: {min: [0, 0], max: [6, 5]}
terrain:
  - kind: mountain   # the ridge, ragged on every side
    polygon: [[1.05, 1.2], [2.0, 1.0], [3.1, 1.1], [4.0, 0.95], [4.95, 1.15], [4.85, 2.5],
              [5.0, 3.9], [3.9, 4.05], [3.0, 3.85], [2.0, 4.05], [1.0, 3.9], [1.1, 2.5]]
  - kind: water      # a pond in a corner of the bottom lane: too small to close its cell
    circle: {center: [3.5, 0.2], radius: 0.15}
robots:
  - {name: south, radius: 0.25, start: [0.5, 0.5], goal: {box: {min: [5, 4], max: [6, 5]}}}
  - {name: north, radius: 0.25, start: [0.5, 4.5], goal: {box: {min: [5, 0], max: [6, 1]}}}
physics:
  rate: 60
  min_separation: 0.05
  seed: 5
  disturbances: {velocity_noise: 0.01}  # slip: the grid's, drawn from its kernel
abstraction:
  cell_size: 1.0
  coverage_threshold: 0.5
  slip: 0.05
communication:
  model: line_of_sight
  range: 8.0
synthesis:
  correlation_weight: 0.4
evaluation:
  episodes: 2000
  max_steps: 200
  seed: 1
  q: [0.0, 0.5, 1.0]
