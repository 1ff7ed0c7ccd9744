# Softening tested on the study's observable: the study scene at D = 3 d with Young's modulus
# x 0.01 and x 0.001 (the time step scaled by the factor^(-2/5), 6.3 and 15.8, docs/model.md
# §6), against the reference setting's rows (baffle_check_D3.yaml; docs/accuracy.md,
# "Softening and P(s)"). A changed stiffness pours another pile from the same seed: the settings
# are independent samples, compared as distributions. The rows also check the early clog rule
# against the full window, replica by replica.
scene: ../flat_D3.yaml
replicas: 300
seed: 1
sweep:
  young_modulus_scale: [0.01, 0.001]
  discharge.stop_at_rest: [false]   # the full clog window; the early rule's verdict recorded
