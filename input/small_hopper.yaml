# A small, fast hopper for a first run (a few minutes on two cores): 600 particles in a
# funnel of 10 d with a 3 d orifice. The material is softened a hundredfold (E = 0.7 GPa),
# which allows a larger step (dt scales as E^(-2/5), docs/model.md §6).
particles:
  count: 600
  diameter: 1.0e-3
  density: 2500
  young_modulus: 0.7e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
funnel:
  diameter: 10 d
  orifice_diameter: 3 d
  cone_angle: 0
time_step: 1.8e-6      # 11 steps per collision at the expected impact speed (hopper info)
pour:
  height: 20 d
  seed: 7
settle:
  max_time: 0.5
discharge:
  clog_window: 0.2
  time_limit: 2.0
