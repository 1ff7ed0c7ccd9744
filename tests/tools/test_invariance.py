"""tools/invariance on synthetic results with known answers: configuration 1 draws its avalanche
sizes from the same geometric distribution as the reference (mean 20), configuration 2 from one
with a 25 % larger mean; with 2000 clogged replicas each, 1 must agree and 2 must differ, and
the censored rows must be listed, not counted.

    test_invariance.py INVARIANCE WORKDIR
"""
import csv
import os
import subprocess
import sys

import h5py
import numpy as np

tool, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(7)
d = 1e-3
configs, rows = [], []
for k, mean in enumerate([20.0, 20.0, 25.0]):
    configs.append((k, 3 * d, 0.0, 5000, 0.3, 5.0, d))
    for r, s in enumerate(rng.geometric(1 / (mean + 1), size=2000) - 1):
        rows.append((k, 1, r, int(s), 0.1, 0, 1))
    for r in range(30):
        rows.append((k, 1, 2000 + r, 10 ** 6, -1.0, 1, 3))

path = os.path.join(work, "synthetic_invariance.h5")
with h5py.File(path, "w") as f:
    ctype = np.dtype([("index", "i4"), ("orifice_diameter", "f8"), ("cone_angle", "f8"),
                      ("particles", "i8"), ("clog_window", "f8"), ("time_limit", "f8"), ("diameter", "f8")])
    f["configurations"] = np.array(configs, dtype=ctype)
    for c in configs:
        f.create_group(f"scenes/{c[0]}").attrs["label"] = f"variant {c[0]}"
    rtype = np.dtype([("configuration", "i4"), ("seed", "u8"), ("replica", "i8"),
                      ("avalanche_size", "i8"), ("clog_time", "f8"), ("censored", "u1"),
                      ("end_reason", "i4")])
    f["results"] = np.array(rows, dtype=rtype)

table = os.path.join(work, "invariance.csv")
out = subprocess.run([tool, path, "--csv", table], check=True, capture_output=True, text=True).stdout
print(out)
with open(table) as f:
    got = {int(r["configuration"]): r for r in csv.DictReader(f)}
assert got[0]["verdict"] == "reference", got[0]
assert got[1]["verdict"] == "agrees", got[1]
assert got[2]["verdict"] == "differs", got[2]
for k in range(3):
    assert int(got[k]["clogged"]) == 2000 and int(got[k]["censored"]) == 30, got[k]
print("same distribution agrees, a 25 % larger mean differs; censored rows listed, not counted")
