# Beverloo's discharge rate (docs/validation.md V-17) in docs/validation.md's own silo: D0 = 40 d, so
# D0 >= D + 30 d for every outlet up to 10 d, filled to about 1.2 D0. 70,000 study spheres
# (the study material, softened to E = 0.7 GPa with dt scaled, as input/beverloo.yaml) fall from
# a loose lattice and settle to about 49 d (phi ~ 0.6), then drain through the orifice, one run
# per outlet of 5-10 d (bench/results/beverloo.md). The 30 d silo of
# input/beverloo.yaml gave the exponent 2.77 +- 0.07 with k free over 6-10 d; this one adds the
# 5 d outlet, which carries most of the curve's bend, and the wall distance docs/validation.md asks.
particles:
  count: 70000
  diameter: 1.0e-3        # m
  density: 2500           # kg/m^3
  young_modulus: 70.0e9   # Pa
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
young_modulus_scale: 0.01
funnel:
  diameter: 40 d
  orifice_diameter: 6 d
time_step: 5.0e-7         # for the material as written; x 0.01^(-2/5) = 3.2e-6 s softened
neighbor_skin: 0.1 d
stages: [pour, settle, discharge]
pour:
  mode: lattice
  height: 105 d           # the loose lattice's top; it settles to about 49 d
  seed: 1
settle:
  kinetic_energy: 6.5e-13 # J per particle (mean speed ~1 mm/s)
  max_time: 1.0
discharge:
  exit_depth: 1 d
  removal_depth: 5 d
  clog_window: 0.2
  clog_speed: 5.0e-3
  clog_region: 3
  time_limit: 4.0         # s; set per outlet, past 70 % of the mass (bench/results/beverloo.md)
output:
  check_every: 200
  snapshot_every: 100000  # one snapshot of the settled bed before the opening gives phi
