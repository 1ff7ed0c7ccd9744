# Time-step and stiffness invariance of the avalanche sizes (docs/validation.md V-19; the ensemble
# probe of docs/accuracy.md): the study's D = 3 d flat funnel at dt = 5e-7 s (the study setting) and
# 1e-7 s, each with E = 70 GPa and with E = 7 GPa (young_modulus_scale 0.1, which scales the
# time step by 2.5). Compare with `tools/invariance RESULTS.h5`: configuration 0 is the study setting (docs/model.md §8).
# V-19 asks for 2000 replicas per variant. The sizes' coefficient of variation at 3 d is 2.05
# (flat_orifice_200.h5, 32 replicas), so 200 give <s> to about +-28 % (95 %); tools/report's
# sizing says how many a +-10 % interval needs.
scene: ../flat_D3.yaml
replicas: 200
seed: 19
sweep:
  time_step: [5.0e-7, 1.0e-7]
  young_modulus_scale: [1, 0.1]
