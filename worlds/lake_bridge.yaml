# A long lake across a 6 m x 5 m map with one narrow bridge (0.8 m, room for
# one robot at a time): one robot crosses north, the other south. What the paper's
# worlds do not exercise: circle goals and a circular rock too small to make
# its cell a mountain (coverage below the threshold), so only the physics sees
# it; robots of different sizes and speeds; line-of-sight communication; slip
# calibration from the physics (abstraction.calibrate, here a comment;
# hush evaluate --calibrate K); disturbances. By coverage at threshold 0.5
# the 1 m cells read (row 0 at the top, y 4..5):
#   M  .  .  .  .  .
#   .  .  .  .  .  .
#   W  W  .  W  W  W
#   .  .  .  .  .  .
#   .  .  .  .  .  .
name: lake_bridge
description: Two robots cross a long lake by its one bridge, in opposite directions.
bounds: {min: [0, 0], max: [6, 5]}
terrain:
  - kind: water   # west shore to the bridge
    polygon: [[0, 2.05], [0.6, 1.9], [1.3, 2.1], [2.1, 1.95], [2.1, 3.05], [1.4, 2.9], [0.7, 3.1],
              [0, 2.95]]
  - kind: water   # bridge to the east shore
    polygon: [[2.9, 1.95], [3.6, 2.1], [4.4, 1.9], [6, 2.05], [6, 2.95], [5.2, 3.1], [4.3, 2.9],
              [2.9, 3.05]]
  - kind: mountain
    box: {min: [0, 4], max: [1, 5]}
  - kind: mountain  # a boulder in a corner: 0.09 of its cell, so the abstraction calls it free
    circle: {center: [4.82, 3.82], radius: 0.17}
robots:
  - name: north_west
    radius: 0.25
    start: [0.5, 0.5]
    goal: {box: {min: [4, 4], max: [5, 5]}}
    max_speed: 0.8
    max_acceleration: 1.5
  - name: south
    radius: 0.2
    start: [3.5, 4.5]
    goal: {circle: {center: [2.5, 0.5], radius: 0.4}}
    max_speed: 1.2
    max_acceleration: 3.0
physics:
  rate: 120
  min_separation: 0.05
  seed: 7
  # Slip is the grid's (abstraction.slip), drawn from the grid's kernel;
  # these act on top of it.
  disturbances:
    velocity_noise: 0.02     # m/s per axis, every step
    push_probability: 0.001  # per step
    push_speed: 0.1          # m/s
abstraction:
  cell_size: 1.0
  coverage_threshold: 0.5
  slip: 0.05   # `calibrate: {samples: 200, seed: 3}` measures it in the physics instead
communication:
  model: line_of_sight
  range: 4.0   # m
synthesis:
  iterations: 50
  correlation_weight: 0.1
evaluation:
  episodes: 1000
  max_steps: 200
  seed: 1
  q: [0.0, 0.5, 1.0]
