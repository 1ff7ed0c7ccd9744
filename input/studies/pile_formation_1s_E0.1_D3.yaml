# The pile-formation protocol at the production stiffness (E x 0.1, docs/accuracy.md "Softening
# and P(s)"), D = 3 d: the baffle opens a fixed 1 s after the pour began (settle.open_at, the
# original study's protocol) instead of when the pile's kinetic energy falls below
# settle.kinetic_energy (configuration 1 of softening_ladder_stiff_D3.yaml). The full clog window
# with the early rule's verdict recorded, runs censored 1 s after opening; independent samples
# of the two protocols. A GPU pool's work.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.1]
  settle.open_at: [1.0]
  neighbor_skin: [auto]
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
