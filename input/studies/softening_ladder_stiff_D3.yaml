# The reference rungs of the softening ladder at D = 3 d: Young's modulus x 1 (the study
# material) and x 0.1, the time step scaled by scale^(-2/5); the full clog window with the early
# rule's verdict recorded, runs censored 1 s after opening, as in softening_ladder_D3.yaml and
# softening_E0.003_D3.yaml. At E x 1 a replica is millions of steps: a GPU replica pool's work
# (`hopper study ... --backend cuda`).
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [1.0, 0.1]
  neighbor_skin: [auto]
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
