# The corrected baffle (docs/model.md §5.1) at D = 3 d, at the reference setting, against
# flat_orifice_200.yaml's D = 3 d configuration under the earlier model. The same scene and
# seed, but the changed baffle pours another pile: independent samples, compared as
# distributions (tools/ladder, docs/results.md "The baffle correction").
# All 256 check the early clog rule against the full window, replica by replica, and are the
# reference rows of the softening study (softening_D3.yaml, the same seed).
scene: ../flat_D3.yaml
replicas: 256
seed: 1
sweep:
  discharge.stop_at_rest: [false]   # the full clog window, as those rows; the early rule recorded
