# Two robots cross diagonally past a round pond: each may go around it on
# either side, and their routes cross. 1 m cells; the pond closes the two
# centre cells (row 0 at the top, y 3..4):
#   G2 .  .  .  G1
#   .  .  W  .  .
#   .  .  W  .  .
#   S1 .  .  .  S2
name: pond_crossing
description: Two robots cross diagonally past a pond.
bounds: {min: [0, 0], max: [5, 4]}
terrain:
  - {kind: water, polygon: [[2.1, 1.0], [2.9, 1.0], [2.95, 2.0], [2.9, 3.0], [2.1, 3.0], [2.05, 2.0]]}
robots:
  - {name: west, radius: 0.25, start: [0.5, 0.5], goal: {box: {min: [4, 3], max: [5, 4]}}}
  - {name: east, radius: 0.25, start: [4.5, 0.5], goal: {box: {min: [0, 3], max: [1, 4]}}}
abstraction:
  cell_size: 1.0
  slip: 0.05
evaluation:
  episodes: 2000
  max_steps: 200
