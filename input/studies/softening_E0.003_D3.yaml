# The middle rung of the softening ladder at D = 3 d (softening_ladder_D3.yaml has x 0.001 and
# x 0.01): Young's modulus x 0.003, the time step scaled by scale^(-2/5); the full clog window
# with the early rule's verdict recorded, runs censored 1 s after opening. The same seeds as the
# other rungs, but a changed stiffness pours another pile: the rungs are independent samples.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.003]
  neighbor_skin: [auto]           # the same trajectories as 0.1 d, fewer rebuilds at this step
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
