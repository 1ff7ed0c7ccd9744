# The flat-funnel sweep of the corrected model at the production stiffness, E x 0.1 (Young's
# modulus x 0.1, the time step scaled by scale^(-2/5); docs/accuracy.md "Softening and P(s)"):
# the spring friction cap (the original study's convention, decided there), the five orifice sizes on shared packs (one settled pack per replica, opened at each D), 200
# replicas each. The scene's 5 s limit stays: tools/time_limit's merit per CPU-second gains
# nothing measurable from a shorter one at 3.75 d and loses the flows near 4 d
# (docs/accuracy.md "The time limit"). A GPU pool's work, or a CPU cluster's in
# shards (`--shard k/K`, `hopper merge`).
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.1]
  contact.friction_cap: [spring]
  neighbor_skin: [auto]
  funnel.orifice_diameter: [3 d, 3.25 d, 3.5 d, 3.75 d, 4 d]
