# Scale world: the paper's two-agent valley map with a third robot that starts
# at the top right and must reach the left side of the middle row.
# 15,625 joint states, 125 joint actions.
name: paper_three_agent_5x5
description: The valley map of the paper with a third robot.
grid:
  layout: |
    W  W  M  W  S3
    .  .  .  .  .
    G3 .  M  .  .
    .  .  .  .  .
    S1 G2 M  G1 S2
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
