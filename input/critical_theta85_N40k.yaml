# Critical-angle run of the study (docs/model.md §8): 40,000 spheres, theta = 85 degrees from the horizontal, D = 3 d,
# D0 = 15 d, d = 1 mm, the study material, dt = 5e-7 s, double precision. For several ranks:
#   mpirun -np K hopper run input/critical_theta85_N40k.yaml   (one GPU or CPU runs it today; mpi/README.md says what the decomposition adds)
particles:
  count: 40000
  diameter: 1.0e-3        # m
  density: 2500           # kg/m^3
  young_modulus: 70.0e9   # Pa
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
walls:                    # the funnel is of the same material
  young_modulus: 70.0e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
funnel:
  diameter: 15 d
  orifice_diameter: 3 d
  cone_angle: 85          # degrees from the horizontal
gravity: 9.81
time_step: 5.0e-7
neighbor_skin: 0.1 d
stages: [pour, settle, discharge]
pour:
  mode: layers            # random non-overlapping layers on the insertion plane
  height: 300 d           # the insertion plane, above the ~230 d tall pile
  speed: 0.5              # mean downward initial speed, m/s
  speed_spread: 0.05      # random velocity components, m/s
  seed: 1
settle:
  kinetic_energy: 6.5e-13 # J per particle (mean speed ~1 mm/s)
  max_time: 1.5           # s after the last layer entered
discharge:
  exit_depth: 1 d         # counted out one diameter below the orifice plane
  removal_depth: 5 d
  clog_window: 0.3        # s without an exit ...
  clog_speed: 5.0e-3      # ... and everything within clog_region slower than this, m/s
  clog_region: 3          # orifice diameters around the orifice centre
  time_limit: 5.0         # s after opening; then the run is censored
output:
  check_every: 200        # steps between stage checks
  snapshot_every: 0       # steps between snapshots (0 = none)
