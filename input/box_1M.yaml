# A million-particle box for the GPU benchmark (`hopper bench --backend cuda --large ...`):
# the study's material and time step (the study setting), a wide flat-bottomed cylinder filled with a
# loose lattice released in place; the pile has fallen for 0.04 s when it is timed (the top
# layer drops about 7 d, so the bed is dense below and still compacting above).
particles:
  count: 1000000
  diameter: 1.0e-3        # m
  density: 2500           # kg/m^3
  young_modulus: 70.0e9   # Pa
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
walls:
  young_modulus: 70.0e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
funnel:
  diameter: 150 d
  orifice_diameter: 3 d
  cone_angle: 0
gravity: 9.81
time_step: 5.0e-7
neighbor_skin: 0.1 d
stages: [pour, settle]
pour:
  mode: lattice           # about 70 layers of 14,500 sites, 1.1 d apart
  height: 100 d
  speed: 0
  speed_spread: 0.05
  seed: 1
settle:
  max_time: 0.04          # s: the fall above, not a settled pile
output:
  check_every: 200
