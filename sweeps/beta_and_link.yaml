# How much does minimizing dependency (larger beta) buy when the link fails,
# on two grid worlds? pi_MD at three correlation weights and the baseline,
# each without communication, with a link down half the time, and with a
# perfect link; two evaluation seeds.
name: beta_and_link
description: pi_MD against the baseline over beta and the link, two worlds, two seeds
worlds:
  - ../worlds/paper_two_agent.yaml
  - ../worlds/long_valley.yaml
vary:
  policy: [baseline, min_dependency]
  correlation_weight: [0.05, 0.2, 0.4]
  comm: [none, "bernoulli:0.5", full]
  seed: [1, 2]
episodes: 300
outputs: report
