# The cone angles of the corrected model at the production stiffness, E x 0.1
# with the spring friction cap (docs/accuracy.md "Softening and P(s)"), at D = 3 d, 100 replicas each: 15 to 60 degrees
# (the steep cones near the critical angle, 75 to 85 degrees, follow in
# production_steep_cone_E0.1.yaml). The insertion plane is raised to 90 d for every angle so all
# configurations pour alike (the 85 degree cone is 69 d tall). A GPU pool's work.
scene: ../flat_D3.yaml
replicas: 100
seed: 1
sweep:
  young_modulus_scale: [0.1]
  contact.friction_cap: [spring]
  neighbor_skin: [auto]
  pour.height: [90 d]
  funnel.cone_angle: [15, 30, 45, 60]
