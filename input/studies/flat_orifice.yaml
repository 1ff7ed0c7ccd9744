# docs/model.md §8: the flat funnel (theta = 0) with the five orifice sizes, 10,000 replicas each:
# P(s) per D, <s>(D) and the fitted critical orifice size Dc.
scene: ../flat_D3.yaml
replicas: 10000
seed: 1
sweep:
  funnel.orifice_diameter: [3 d, 3.25 d, 3.5 d, 3.75 d, 4 d]
