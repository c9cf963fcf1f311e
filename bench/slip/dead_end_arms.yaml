# Four robots trade places between dead-end arms off a two-lane corridor:
# 1 m cells (row 0 at the top, y 3..4), each arm one cell deep:
#   S1 M  S2 M  S3G2
#   .  .  .  .  .
#   .  .  .  .  .
#   G4 M  G1 M  S4G3
# A robot in an arm has one way out; the grid's slip sends it there or
# keeps it in place, never into the arm's walls.
name: dead_end_arms
description: Four robots trade places between dead-end arms off a two-lane corridor.
bounds: {min: [0, 0], max: [5, 4]}
terrain:
  - {kind: mountain, box: {min: [1, 3], max: [2, 4]}}
  - {kind: mountain, box: {min: [3, 3], max: [4, 4]}}
  - {kind: mountain, box: {min: [1, 0], max: [2, 1]}}
  - {kind: mountain, box: {min: [3, 0], max: [4, 1]}}
robots:
  - {name: robot1, start: [0.5, 3.5], goal: {box: {min: [2, 0], max: [3, 1]}}}
  - {name: robot2, start: [2.5, 3.5], goal: {box: {min: [4, 3], max: [5, 4]}}}
  - {name: robot3, start: [4.5, 3.5], goal: {box: {min: [4, 0], max: [5, 1]}}}
  - {name: robot4, start: [4.5, 0.5], goal: {box: {min: [0, 0], max: [1, 1]}}}
abstraction:
  cell_size: 1.0
  collision: centre_distance
  slip: 0.05
evaluation:
  max_steps: 200
