# The softening check with the production friction cap: the study material (E x 1) with
# contact.friction_cap: spring at D = 3 d, against friction_cap_spring_E0.1_D3.yaml (E x 0.1,
# the same cap). The ladder (softening_ladder_stiff_D3.yaml) showed E x 0.1 reproduces E x 1
# with the total-force cap; this shows whether it does with the spring cap too (docs/accuracy.md
# "Softening and P(s)"). The full clog window with the early rule's verdict recorded, runs
# censored 1 s after opening. A GPU pool's work.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [1.0]
  contact.friction_cap: [spring]
  neighbor_skin: [auto]
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
