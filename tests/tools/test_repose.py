"""tools/repose on synthetic craters of known angle: grain centres scattered below the surface
h(r) = (r - r_o) tan(alpha) of a 30 d funnel with a 6 d orifice (plus grains fallen below the
orifice and a snapshot before the last, which must be ignored); the tool must give alpha to
0.5 degrees. The second crater lies on a rough floor (a layer of glued spheres at z = r, the
snapshot's fixed_particles): the same angle, and the floor not counted among the grains left.

    test_repose.py REPOSE WORKDIR
"""
import csv
import math
import os
import subprocess
import sys

import h5py
import numpy as np

tool, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(11)
d = 1e-3
r_o, r_c = 3 * d, 15 * d
files = []
for alpha in (18.0, 27.0):
    tan_a = math.tan(math.radians(alpha))
    n = 200000
    # uniform in area over the ring, then uniform in height below the surface less a radius
    rho = np.sqrt(rng.uniform(r_o ** 2, r_c ** 2, n))
    phi = rng.uniform(0, 2 * math.pi, n)
    z = rng.uniform(0, 1, n) * np.maximum((rho - r_o) * tan_a - d / 2, 0) + d / 2
    fallen = np.column_stack([rng.uniform(-r_o, r_o, 50) / 2, np.zeros(50), rng.uniform(-4 * d, -d, 50)])
    x = np.vstack([np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z]), fallen])
    grains = int(np.count_nonzero(x[:, 2] > 0))
    fixed = 0
    if alpha == 27.0:  # on a rough floor: the grains one diameter up, the floor's layer below
        fx, fy = np.meshgrid(np.arange(-r_c, r_c, d), np.arange(-r_c, r_c, d))
        ring = (np.hypot(fx, fy) > r_o + d / 2) & (np.hypot(fx, fy) < r_c - d / 2)
        floor = np.column_stack([fx[ring], fy[ring], np.full(ring.sum(), d / 2)])
        fixed = len(floor)
        x = np.vstack([floor, x + [0, 0, d]])
    path = os.path.join(work, f"crater_{alpha:g}.h5")
    with h5py.File(path, "w") as f:
        f.attrs.update(particle_diameter=d, particle_count=grains, funnel_diameter=2 * r_c, orifice_diameter=2 * r_o)
        for step, pos in ((1000, x + [0, 0, 5 * d]), (2000, x)):  # the earlier one is not the crater
            g = f.create_group(f"snapshots/{step}")
            g["position"] = pos
            g["radius"] = np.full(len(pos), d / 2)
            g.attrs["step"] = step
            g.attrs["time"] = step * 1e-6
            g.attrs["fixed_particles"] = fixed
    files.append((alpha, path, grains))

table = os.path.join(work, "repose.csv")
out = subprocess.run([tool, *[p for _, p, _ in files], "--csv", table], check=True,
                     capture_output=True, text=True).stdout
print(out)
with open(table) as f:
    got = list(csv.DictReader(f))
for (alpha, _, grains), row in zip(files, got):
    assert abs(float(row["angle_deg"]) - alpha) < 0.5, (alpha, row)
    assert float(row["fit_r2"]) > 0.99, row
    assert int(row["grains_left"]) == grains, (grains, row)
print("both crater angles recovered to 0.5 degrees from the last snapshot")
