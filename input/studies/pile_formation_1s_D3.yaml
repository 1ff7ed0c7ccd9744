# The pile-formation protocol tested on the study's observable at D = 3 d, Young's modulus x 0.001:
# the baffle opens a fixed 1 s after the pour began (settle.open_at, the original study's
# protocol) instead of when the pile's kinetic energy falls below settle.kinetic_energy (the first
# configuration of softening_ladder_D3.yaml). The full clog window with the early rule's verdict
# recorded, runs censored 1 s after opening; independent samples of the two protocols.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.001]
  settle.open_at: [1.0]
  neighbor_skin: [auto]           # the same trajectories as 0.1 d, fewer rebuilds at this step
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
