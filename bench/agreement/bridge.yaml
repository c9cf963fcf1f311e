# Two robots cross a river in opposite directions over a bridge one cell
# wide: they cannot pass on it, so one must wait. 1 m cells (row 0 at the
# top, y 4..5):
#   S2 .  .  .  G1
#   .  .  .  .  .
#   W  W  .  W  W
#   .  .  .  .  .
#   S1 .  .  .  G2
name: bridge
description: Two robots cross a river in opposite directions over a narrow bridge.
bounds: {min: [0, 0], max: [5, 5]}
terrain:
  - {kind: water, box: {min: [0, 2], max: [2, 3]}}
  - {kind: water, box: {min: [3, 2], max: [5, 3]}}
robots:
  - {name: north, radius: 0.25, start: [0.5, 0.5], goal: {box: {min: [4, 4], max: [5, 5]}}}
  - {name: south, radius: 0.25, start: [0.5, 4.5], goal: {box: {min: [4, 0], max: [5, 1]}}}
abstraction:
  cell_size: 1.0
  slip: 0.05
evaluation:
  episodes: 2000
  max_steps: 200
