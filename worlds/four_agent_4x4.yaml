# Scale world: four robots on an open 4x4 grid, each bound for the cell
# diagonally across its quarter of the map. 65,536 joint states, 625 joint
# actions.
name: four_agent_4x4
description: Four robots cross an open 4x4 grid.
grid:
  layout: |
    S1 .  .  S2
    .  G1 G2 .
    .  G4 G3 .
    S4 .  .  S3
  slip: 0.05
  collision: same_cell
synthesis:
  reach_weight: 1.0
  length_weight: 0.01
  correlation_weight: 0.4
  iterations: 100
evaluation:
  episodes: 10000
  seed: 1
