# A tiny hopper for the end-to-end tests: 250 softened spheres (E = 0.7 GPa) in a funnel of
# 8 d with a narrow 2.4 d orifice, so it pours, settles, opens and clogs in seconds.
particles:
  count: 250
  diameter: 1.0e-3
  density: 2500
  young_modulus: 0.7e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
funnel:
  diameter: 8 d
  orifice_diameter: 2.4 d
time_step: 2.0e-6
pour:
  height: 16 d
  seed: 13
settle:
  max_time: 0.3
discharge:
  clog_window: 0.1
  time_limit: 1.0
output:
  check_every: 100
