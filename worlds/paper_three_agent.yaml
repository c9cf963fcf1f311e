# The three-agent world of "Planning Not to Talk" (AAMAS 2022), appendix E:
# an open 3x3 grid, each robot bound for the opposite corner. The public
# reference run used coefficients (10, 0.1, 1.0), i.e. beta = 0.1 at unit reach.
name: paper_three_agent
description: Three robots swap corners of an open 3x3 grid.
grid:
  layout: |
    S2G1 .  S3
    .    .  .
    G3   .  S1G2
  slip: 0.05
  collision: same_cell
synthesis:
  reach_weight: 1.0
  length_weight: 0.01
  correlation_weight: 0.1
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
