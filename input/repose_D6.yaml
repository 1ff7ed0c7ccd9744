# The drained angle of repose (docs/validation.md V-16, the emptying method): 9,000 study spheres
# (the study material, dt = 5e-7 s) settled in a wide flat-bottomed funnel, D0 = 30 d, and
# drained through a 6 d orifice, too wide to clog. The flow stops when the grains left on the
# floor form a crater at the angle of repose from the orifice rim to the wall; the last
# snapshot holds it and `tools/repose` fits its slope. Variants: young_modulus_scale and
# particles.restitution (the angle must not depend on them), pour.seed for the scatter.
# The floor is rough (glued spheres): with no rolling resistance, grains on the smooth plane
# roll away and the residue spreads towards a monolayer (docs/validation.md).
particles:
  count: 9000
  diameter: 1.0e-3        # m
  density: 2500           # kg/m^3
  young_modulus: 70.0e9   # Pa
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
funnel:
  diameter: 30 d
  orifice_diameter: 6 d
  floor: rough
time_step: 5.0e-7
neighbor_skin: 0.1 d
stages: [pour, settle, discharge]
pour:
  mode: layers
  height: 25 d            # above the settled fill (about 11 d)
  speed: 0.5
  speed_spread: 0.05
  seed: 1
settle:
  kinetic_energy: 6.5e-13 # J per particle (mean speed ~1 mm/s)
  max_time: 1.0
discharge:
  exit_depth: 1 d
  removal_depth: 5 d
  clog_window: 0.2        # s without an exit and everything near the orifice still: stopped
  clog_speed: 5.0e-3
  clog_region: 3
  time_limit: 5.0
output:
  check_every: 200
  snapshot_every: 20000   # the last one (within the quiet clog_window) holds the crater
