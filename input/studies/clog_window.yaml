# Robustness of the clog criterion: <s> at D = 3 d (flat funnel) with clog windows of half and
# twice the default 0.3 s must agree within the statistical error. The default window's rows
# are those of flat_orifice_200.yaml's D = 3 d configuration (the same scene and seed, so
# replica r there is replica r here, row for row), so only the two other windows run here,
# 30 replicas each, about as many as that configuration has done:
#   tools/invariance clog_window.h5 --reference-file flat_orifice_200.h5 --reference 0
scene: ../flat_D3.yaml
replicas: 30
seed: 1
sweep:
  discharge.clog_window: [0.15, 0.6]
