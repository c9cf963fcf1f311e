# Scale world: four robots cross a plus-shaped junction of 17 open cells on a
# 7 x 7 map, each from the end of one arm to the end of the opposite arm, so
# every route passes through the 3 x 3 centre where the others pass too.
# Swaps collide (same_cell_or_swap): robots that pass through each other would
# meet in the physics. 5,764,801 joint states (57,119 transient), 625 joint
# actions; most robots are in corridors, where 2 of 5 moves run into a wall
# and are one action class (planning/action_classes.h).
name: four_agent_crossing_7x7
description: Four robots cross a plus-shaped junction, each to the opposite arm.
grid:
  layout: |
    M    M  M  S1G2 M  M  M
    M    M  M  .    M  M  M
    M    M  .  .    .  M  M
    S3G4 .  .  .    .  .  S4G3
    M    M  .  .    .  M  M
    M    M  M  .    M  M  M
    M    M  M  S2G1 M  M  M
  slip: 0.05
  collision: same_cell_or_swap
synthesis:
  reach_weight: 1.0
  length_weight: 0.01
  correlation_weight: 0.4
  iterations: 100
evaluation:
  episodes: 10000
  seed: 1
