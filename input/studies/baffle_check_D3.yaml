# The corrected baffle (docs/model.md §5.1) against the earlier model at D = 3 d: the first 32
# replicas of flat_orifice_200.yaml's D = 3 d configuration (the same scene and seed, so
# replica r here is replica r there, pour for pour):
#   tools/invariance baffle_check_D3.h5 --reference-file flat_orifice_200.h5 --reference 0 --paired
scene: ../flat_D3.yaml
replicas: 32
seed: 1
sweep:
  discharge.stop_at_rest: [false]   # the full clog window, as those rows; the early rule recorded
