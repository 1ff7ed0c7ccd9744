# The device run of the flat-funnel study (docs/model.md §8, the study parameters, dt = 5e-7 s, double):
# the five orifice sizes with 200 replicas each, as far as the device time allows (resume
# the results file with the same command to add to it).
scene: ../flat_D3.yaml
replicas: 200
seed: 1
sweep:
  funnel.orifice_diameter: [3 d, 3.25 d, 3.5 d, 3.75 d, 4 d]
