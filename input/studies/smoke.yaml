# A small study that CI runs end to end: the tiny hopper (250 softened spheres) with two orifice
# sizes, 3 replicas each.
scene: ../test_tiny_hopper.yaml
replicas: 3
seed: 7
sweep:
  funnel.orifice_diameter: [2.4 d, 2.6 d]
