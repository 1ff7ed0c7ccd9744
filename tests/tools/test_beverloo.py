"""tools/beverloo on synthetic discharges with known answers: a 30 d silo of 16,000 grains at
phi = 0.6 (centres scattered uniformly in the bed, the snapshot at the opening), emptied through
5, 6, 7, 8 and 10 d at W = C phi (6 / pi d^3) sqrt(g) (D - k d)^2.5 with C = 0.62, k = 1.4,
plus a slower start-up and a slower end outside the 20-70 % window and 1 % noise on the counts.
The tool must measure phi to 0.02 and give C to 0.02, k to 0.1 and, with the exponent free,
2.5 to 0.1, and find the late rate equal to the early one within 3 %; a discharge whose rate
falls by a third across the window must show a ratio under 0.9.

    test_beverloo.py BEVERLOO WORKDIR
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
rng = np.random.default_rng(5)
d, n, phi, C, k, g = 1e-3, 16000, 0.6, 0.62, 1.4, 9.81
r_c, height = 15 * d, 16000 * math.pi / 6 * d ** 3 / (0.6 * math.pi * (15 * d) ** 2)
t_open = 0.3
files = []
# the five steady outlets, then an 8 d discharge whose rate falls (the last file)
for D, falling in ((5, False), (6, False), (7, False), (8, False), (10, False), (8, True)):
    w = C * phi * 6 / (math.pi * d ** 3) * math.sqrt(g) * ((D - k) * d) ** 2.5
    t = np.arange(0, 1.5 * n / w, 1e-3)
    out = w * t - 0.05 * n * (1 - np.exp(-t / (0.02 * n / w)))  # start-up lag
    if falling:  # the rate drops as grains leave: dN/dt = w (1 - 0.6 N / n)
        out = n / 0.6 * (1 - np.exp(-0.6 * w * t / n))
    out = np.where(out > 0.8 * n, 0.8 * n + 0.3 * (out - 0.8 * n), out)  # the end slows
    out = np.clip(out * (1 + 0.01 * rng.standard_normal(len(t))), 0, n).astype(np.int64)
    rho = r_c * np.sqrt(rng.uniform(0, 1, n))
    a = rng.uniform(0, 2 * math.pi, n)
    x = np.column_stack([rho * np.cos(a), rho * np.sin(a), rng.uniform(0, height, n)])
    path = os.path.join(work, "beverloo_falling.h5" if falling else f"beverloo_D{D}.h5")
    with h5py.File(path, "w") as f:
        f.attrs.update(particle_diameter=1e-3, particle_count=n, funnel_diameter=30e-3,
                       orifice_diameter=D * 1e-3)
        f["discharge/time"] = t
        f["discharge/exits"] = out
        f["results"] = np.array([(0.2, 0.1)], dtype=[("pour_time", "f8"), ("settle_time", "f8")])
        for step, time, pos in ((1000, 0.1, x + [0, 0, 9 * d]), (3000, t_open, x)):
            s = f.create_group(f"snapshots/{step}")
            s["position"] = pos
            s.attrs["time"] = time
            s.attrs["step"] = step
    files.append(path)
falling_file = files.pop()

table = os.path.join(work, "beverloo.csv")
res = subprocess.run([tool, *files, "--csv", table], check=True, capture_output=True, text=True)
print(res.stdout)
fit = {}
with open(table) as f:
    for row in csv.reader(f):
        if len(row) == 2:
            fit[row[0]] = float(row[1])
assert abs(fit["phi"] - phi) < 0.02, fit
assert abs(fit["C"] - C) < 0.02, fit
assert abs(fit["k"] - k) < 0.1, fit
assert abs(fit["exponent"] - 2.5) < 0.1, fit
print("phi, C, k and the exponent recovered")
for row in csv.DictReader(l for l in open(table) if l.count(",") >= 5):
    assert abs(float(row["late_over_early"]) - 1) < 0.03, row
res = subprocess.run([tool, falling_file, "--csv", table], check=True, capture_output=True, text=True)
row = next(csv.DictReader(l for l in open(table) if l.count(",") >= 5))
assert float(row["late_over_early"]) < 0.9, row
print(f"late / early rate: steady runs within 3 % of 1, the falling one {float(row['late_over_early']):.3f}")
