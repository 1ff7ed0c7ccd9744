# The friction cap at the production stiffness (E x 0.1, docs/accuracy.md "Softening and
# P(s)"), D = 3 d: contact.friction_cap: spring (the cap on the spring alone, the original
# study's and LIGGGHTS's convention) against the total-force cap of configuration 1 of
# softening_ladder_stiff_D3.yaml. The full clog window with the early rule's verdict recorded,
# runs censored 1 s after opening. A GPU pool's work.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.1]
  contact.friction_cap: [spring]
  neighbor_skin: [auto]
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
