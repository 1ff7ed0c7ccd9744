# The corrected baffle (docs/model.md §5.1) at D = 3 d, at the reference setting. Its first 32
# replicas are those of flat_orifice_200.yaml's D = 3 d configuration under the earlier model
# (the same scene and seed, so replica r here is replica r there, pour for pour):
#   tools/invariance baffle_check_D3.h5 --reference-file flat_orifice_200.h5 --reference 0 --paired
# All 256 check the early clog rule against the full window, replica by replica, and are the
# reference rows of the softening study (softening_D3.yaml, the same seed).
scene: ../flat_D3.yaml
replicas: 256
seed: 1
sweep:
  discharge.stop_at_rest: [false]   # the full clog window, as those rows; the early rule recorded
