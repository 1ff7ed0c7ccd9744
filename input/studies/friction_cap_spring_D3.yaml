# The friction cap tested on the study's observable at D = 3 d with the corrected baffle, at the
# softened stiffness of softening_ladder_D3.yaml's first configuration (Young's modulus x 0.001):
# `contact.friction_cap: spring` (the cap on the tangential spring alone, as in LIGGGHTS and the
# original study) against that configuration's total-force cap. The same seeds, the full clog window
# with the early rule's verdict recorded, runs censored 1 s after opening. A changed contact law
# pours a different pile: the two are independent samples, compared by their distributions.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.001]
  contact.friction_cap: [spring]
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
