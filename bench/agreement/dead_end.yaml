# Two robots trade places between a dead-end arm and the end of a corridor
# one cell wide: the robot in the arm must back out and wait in the corridor
# beside it while the other drives in. 1 m cells (row 0 at the top, y 1..2):
#   M  M  S1G2 M  M
#   .  .  .    .  S2G1
name: dead_end
description: Two robots trade places between a dead-end arm and a corridor's end.
bounds: {min: [0, 0], max: [5, 2]}
terrain:
  - {kind: mountain, box: {min: [0, 1], max: [2, 2]}}
  - {kind: mountain, box: {min: [3, 1], max: [5, 2]}}
robots:
  - {name: arm, radius: 0.25, start: [2.5, 1.5], goal: {box: {min: [4, 0], max: [5, 1]}}}
  - {name: end, radius: 0.25, start: [4.5, 0.5], goal: {box: {min: [2, 1], max: [3, 2]}}}
abstraction:
  cell_size: 1.0
  slip: 0.05
evaluation:
  episodes: 2000
  max_steps: 200
