"""tools/time_limit on synthetic rows with known answers: 400 replicas of start-up clogs
(w = 0.4, <s> = 8) and sustained flows (<s> = 2,000) leaving at 300 grains/s, run to a 5 s
limit. Cut back to each shorter limit, the censored replicas must be exactly those still
flowing then, the flows' mean must stay within its interval of the truth, and the interval
must narrow as the limit grows.

    test_time_limit.py TIME_LIMIT WORKDIR
"""
import csv
import os
import subprocess
import sys

import numpy as np

tool, work = sys.argv[1:3]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthetic_results  # noqa: E402

os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(11)
n, w, m1, m2, rate, T0 = 400, 0.4, 8.0, 2000.0, 300.0, 5.0
means = np.where(rng.random(n) < w, m1, m2)
s = rng.geometric(1 / (1 + means)) - 1
t = s / rate
path = os.path.join(work, "rows.h5")
rows = []
for r in range(n):
    cens = t[r] > T0
    rows.append((0, 1, r, int(rate * T0) if cens else int(s[r]), -1.0 if cens else float(t[r]), int(cens),
                 3 if cens else 1))
synthetic_results.write(path, [(0, 4e-3, 0.0, 5000, 0.3, T0, 1e-3)], rows, lambda c: "D = 4 d")
# the steps: 1e6 before the opening, dt = 1e-6 s
import h5py  # noqa: E402
with h5py.File(path, "a") as f:
    old = f["results"][...]
    del f["results"]
    dtype = old.dtype.descr + [("pour_time", "f8"), ("settle_time", "f8"), ("discharge_time", "f8"), ("steps", "i8")]
    new = np.zeros(len(old), dtype=dtype)
    for name in old.dtype.names:
        new[name] = old[name]
    new["pour_time"], new["settle_time"] = 0.5, 0.5
    new["discharge_time"] = np.where(old["censored"] == 1, T0, np.minimum(old["clog_time"] + 0.3, T0))
    new["steps"] = ((1.0 + new["discharge_time"]) / 1e-6).astype(np.int64)
    f["results"] = new
out = os.path.join(work, "limits.csv")
subprocess.run([sys.executable, tool, path, "--limits", "1", "2", "3", "5", "--csv", out], check=True)
with open(out) as f:
    got = {float(r["time_limit"]): r for r in csv.DictReader(f)}
failures = []
for T, r in got.items():
    expected = int(np.sum(t > T))
    if int(r["censored"]) != expected:
        failures.append(f"T = {T}: {r['censored']} censored, {expected} were still flowing")
    if not float(r["flow_mean_lo"]) <= m2 <= float(r["flow_mean_hi"]):
        failures.append(f"T = {T}: flows' mean {m2} outside [{r['flow_mean_lo']}, {r['flow_mean_hi']}]")
widths = [float(got[T]["relative_half_width"]) for T in sorted(got)]
if not all(a >= b for a, b in zip(widths, widths[1:])):
    failures.append(f"the interval does not narrow with the limit: {widths}")
if failures:
    sys.exit("; ".join(failures))
print("time_limit: censoring, estimates and widths as expected")
