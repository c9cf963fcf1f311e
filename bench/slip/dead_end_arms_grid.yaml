# The grid shorthand of dead_end_arms.yaml (same map, same starts and goals,
# the paper's same-cell rule): a robot in an arm has one way out.
name: dead_end_arms_grid
grid:
  layout: |
    S1 M  S2 M  S3G2
    .  .  .  .  .
    .  .  .  .  .
    G4 M  G1 M  S4G3
  slip: 0.05
  collision: same_cell
