# The steep cones of the corrected model at the production stiffness, E x 0.1
# with the spring friction cap (docs/accuracy.md "Softening and P(s)"), at D = 3 d, 100 replicas each: 75, 77, 80 and 85
# degrees, near the critical angle, after production_cone_E0.1.yaml. The insertion plane at
# 90 d as there. A GPU pool's work.
scene: ../flat_D3.yaml
replicas: 100
seed: 1
sweep:
  young_modulus_scale: [0.1]
  contact.friction_cap: [spring]
  neighbor_skin: [auto]
  pour.height: [90 d]
  funnel.cone_angle: [75, 77, 80, 85]
