"""tools/packing on a known pack: spheres on a simple cubic lattice of spacing d fill
pi / 6 = 0.5236 of space, whatever the slab; half as dense a lattice in z gives half that.

    test_packing.py PACKING WORKDIR
"""
import math
import os
import re
import subprocess
import sys

import h5py
import numpy as np

packing, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)
d = 1e-3
failures = []
for name, dz, expected in (("cubic", 1.0, math.pi / 6), ("sparse", 2.0, math.pi / 12)):
    g = np.arange(-7, 8) * d
    X, Y, Z = np.meshgrid(g, g, np.arange(0.5, 20, dz) * d, indexing="ij")
    x = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    x = x[np.hypot(x[:, 0], x[:, 1]) < 7 * d]
    path = os.path.join(work, f"{name}.h5")
    with h5py.File(path, "w") as f:
        f.attrs.update(particle_diameter=d, particle_count=len(x), funnel_diameter=15 * d, orifice_diameter=3 * d)
        f["results"] = np.array([(0.1, 0.1)], dtype=[("pour_time", "f8"), ("settle_time", "f8")])
        s = f.create_group("snapshots/000000000100")
        s["position"] = x
        s.attrs.update(time=0.2, step=100)
    out = subprocess.run([sys.executable, packing, path], check=True, capture_output=True, text=True).stdout
    phi = float(re.search(r"phi = ([0-9.]+)", out).group(1))
    print(f"{name}: phi = {phi:.4f}, expected {expected:.4f}")
    # the slab and the cylinder cut the lattice: a few per cent of counting noise
    if abs(phi - expected) > 0.04 * expected:
        failures.append(f"{name}: {phi} against {expected}")
if failures:
    sys.exit("; ".join(failures))
print("packing: all checks passed")
