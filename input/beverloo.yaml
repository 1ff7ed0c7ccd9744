# Beverloo's discharge rate (docs/validation.md V-17), in a 30 d silo: 30,000 study
# spheres (the study material, softened to E = 0.7 GPa with dt scaled, which moved the D = 6 d rate
# by 1 % in docs/accuracy.md) in a flat-bottomed silo of D0 = 30 d, filled to about 37 d
# (1.2 D0) as a loose lattice that falls and settles, then drained through the orifice (each outlet
# of 6-10 d a run: bench/results/beverloo.md). A fill of 11 d measured 20 % less over 20-70 % than over
# 10-40 %: the rate needs the fill height. `hopper run` records the discharge curve (/discharge) and
# `tools/beverloo` fits W = C rho_b sqrt(g) (D - k d)^(5/2) over 20-70 % of the mass.
particles:
  count: 30000
  diameter: 1.0e-3        # m
  density: 2500           # kg/m^3
  young_modulus: 70.0e9   # Pa
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
young_modulus_scale: 0.01
funnel:
  diameter: 30 d
  orifice_diameter: 6 d
time_step: 5.0e-7         # for the material as written; x 0.01^(-2/5) = 3.2e-6 s softened
neighbor_skin: 0.1 d
stages: [pour, settle, discharge]
pour:
  mode: lattice
  height: 80 d            # the loose lattice's top; it settles to about 37 d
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
