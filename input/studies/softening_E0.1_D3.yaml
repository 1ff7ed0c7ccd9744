# The E x 0.1 rung of the softening ladder at D = 3 d, alone (softening_ladder_stiff_D3.yaml has
# it beside E x 1 for a GPU pool): Young's modulus x 0.1, the time step scaled by
# scale^(-2/5); the full clog window with the early rule's verdict recorded, runs censored 1 s
# after opening. The same seeds as the other rungs, but a changed stiffness pours another pile:
# the rungs are independent samples. On the CPU, run it in shards (`--shard k/K`) and merge.
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  young_modulus_scale: [0.1]
  neighbor_skin: [auto]
  discharge.stop_at_rest: [false]
  discharge.time_limit: [1.0]
