# docs/model.md §8: 40,000 particles near the critical cone angle, D = 3 d, 10,000 replicas each: the
# censored fraction and the decay of the clogging probability with theta.
scene: ../critical_theta80_N40k.yaml
replicas: 10000
seed: 1
sweep:
  funnel.cone_angle: [75, 77, 80, 85]
