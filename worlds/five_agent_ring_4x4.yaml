# Scale world: five robots on a ring of 12 open cells around a 2 x 2 rock,
# each bound for the cell three steps on, clockwise. 1,048,576 joint states
# (95,040 transient), 3,125 joint actions; in the ring's corridors the two
# moves into the rock or the edge are one action class. At beta = 0.4 the
# CCP ends in the fail-fast optimum (hush warns); it is here for scale.
name: five_agent_ring_4x4
description: Five robots circle a ring of 12 cells, each three cells on.
grid:
  layout: |
    S1 .  S2 G1
    G5 M  M  S3
    .  M  M  G2
    G4 S5 G3 S4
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
