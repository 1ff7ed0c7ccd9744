# Robustness of the clog criterion: <s> at D = 3 d (flat funnel) with clog windows of half and
# twice the default 0.3 s must agree within the statistical error. The same seed in every
# configuration: replica r starts from the same pile each time (paired).
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  discharge.clog_window: [0.15, 0.3, 0.6]
