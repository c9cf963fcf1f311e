# Four robots cross a plus-shaped junction of 17 open cells on a 7 x 7 map:
# each drives from the end of one arm to the end of the opposite arm, so every
# route passes through the 3 x 3 centre where the others pass too. The world
# of bench/collision_rule_bench's figures for what each collision rule costs
# (bench/RESULTS.md); its min-dependency synthesis is beyond today's limits.
name: four_robot_crossing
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
evaluation:
  episodes: 10000
  seed: 1
