# docs/model.md §8: the nine cone angles at D = 3 d, 5,000 particles, 10,000 replicas each: P(s) per
# theta and <s>(theta). The insertion plane is raised to 90 d for every angle (the 85 degree
# cone is 69 d tall) so all configurations pour alike.
scene: ../flat_D3.yaml
replicas: 10000
seed: 1
sweep:
  pour.height: [90 d]
  funnel.cone_angle: [0, 15, 30, 45, 60, 75, 77, 80, 85]
