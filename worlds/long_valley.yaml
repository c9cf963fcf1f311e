# A two-agent 6x6 world with longer routes than the paper's map: the robots
# swap sides either along the bottom valley (short, needs turn taking) or
# around the block by the lake (long). Two robots that exchange cells collide
# (same_cell_or_swap), as they do in the physics, so no plan may pass them
# through each other in the valley. From the paper's single entropy initial
# guess the CCP lands in the "fail fast" local optimum (v_full near 0);
# multi-start finds the far better optimum (v_full about 0.92). The reach
# weight is twice the paper's: at 1.0 failing fast is the better objective
# once the valley cannot be shared by a swap.
name: long_valley
description: Two robots swap sides of a block; a lake on the top edge.
grid:
  layout: |
    W  W  W  W  W  W
    .  .  .  .  .  .
    .  M  M  M  M  .
    .  M  M  M  M  .
    .  .  .  .  .  .
    S1 G2 M  M  G1 S2
  slip: 0.04
  collision: same_cell_or_swap
synthesis:
  reach_weight: 2.0
  length_weight: 0.01
  correlation_weight: 0.4
  iterations: 100
evaluation:
  episodes: 10000
  seed: 1
