# Softening tested on the study's observable: the study scene at E x 0.01 (dt x 0.01^(-2/5)
# = 6.3, docs/model.md §6) at D = 3 d and 3.5 d, replica for replica against the reference
# setting's rows of the same seed (docs/accuracy.md, "Softening and P(s)"). The rows also check
# the early clog rule against the full window, replica by replica.
scene: ../flat_D3.yaml
replicas: 300
seed: 1
sweep:
  young_modulus_scale: [0.01]
  funnel.orifice_diameter: [3 d, 3.5 d]
  discharge.stop_at_rest: [false]   # the full clog window; the early rule's verdict recorded
