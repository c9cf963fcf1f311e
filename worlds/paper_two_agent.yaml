# The two-agent valley world of "Planning Not to Talk" (AAMAS 2022), section 8.
# Row 0 is the top row. Cells: `.` free, `M` mountain (impassable), `W` water
# (fatal); S<k> marks the start and G<k> the goal of agent k.
name: paper_two_agent
description: Two robots cross a map with two valleys; water at the top.
grid:
  layout: |
    W  W  M  W  .
    .  .  .  .  .
    .  .  M  .  .
    .  .  .  .  .
    S1 G2 M  G1 S2
  slip: 0.05
  collision: same_cell
synthesis:
  # The paper's coefficients on v - delta l - beta C-bar.
  reach_weight: 1.0
  length_weight: 0.01
  correlation_weight: 0.4
  iterations: 100
  initial_guess: {length_weight: 0.1, entropy_weight: 0.1, max_length: 20}
  baseline: greedy
  solver: fast
evaluation:
  episodes: 10000
  max_steps: 200
  seed: 1
  q: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  loss_probability: 0.1
  believed_end: resample
