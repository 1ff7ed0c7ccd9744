"""tools/invariance on synthetic results with known answers: configuration 1 draws its avalanche
sizes from the same geometric distribution as the reference (mean 20), configuration 2 from one
with a 25 % larger mean; with 2000 clogged replicas each, 1 must agree and 2 must differ, and
the censored rows must be listed, not counted. The same with the reference taken from another
results file (--reference-file: a study whose configuration gives the reference's rows).

    test_invariance.py INVARIANCE WORKDIR
"""
import csv
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthetic_results  # noqa: E402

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
synthetic_results.write(path, configs, rows, lambda c: f"variant {c[0]}")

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

# the reference from another file: configurations 1 and 2 alone here, 0 in the other file
ref_path = os.path.join(work, "synthetic_reference.h5")
synthetic_results.write(ref_path, configs[:1], [r for r in rows if r[0] == 0], lambda c: "reference study")
rest = os.path.join(work, "synthetic_rest.h5")
synthetic_results.write(rest, configs[1:], [r for r in rows if r[0] != 0], lambda c: f"variant {c[0]}")
subprocess.run([tool, rest, "--reference-file", ref_path, "--csv", table], check=True, capture_output=True)
with open(table) as f:
    got = list(csv.DictReader(f))
assert [r["verdict"] for r in got] == ["reference", "agrees", "differs"], got
assert got[0]["configuration"].startswith("synthetic_reference.h5") and got[0]["label"] == "reference study", got[0]
print("the reference from another file: the same verdicts")

# --paired: a variant that repeats the reference replica by replica, except that every fourth
# replica's avalanche is 5 grains longer (as a longer clog window would make it), and one
# replica that is censored there; the pairs skip the censored replicas of either side
paired_rows = []
for config, _, r, s, _, censored, _ in rows:
    if config == 0 and not censored:
        paired_rows.append((1, 1, r, s + 5 * (r % 4 == 0), 0.1, 0, 1))
paired_rows[1] = (1, 1, 1, 10 ** 6, -1.0, 1, 3)  # replica 1 censored here
variant = os.path.join(work, "synthetic_paired.h5")
synthetic_results.write(variant, [configs[1]], paired_rows, lambda c: "longer window")
out = subprocess.run([tool, variant, "--reference-file", ref_path, "--paired"], check=True,
                     capture_output=True, text=True).stdout
print(out)
paired = [line for line in out.splitlines() if line.startswith("| 1 | ")][-1].split("|")
pairs, same, larger, smaller = (int(x) for x in paired[2:6])
assert (pairs, larger, smaller) == (1999, 500, 0) and same == 1499, paired
assert abs(float(paired[6].split("+-")[0]) - 5 * 500 / 1999) < 1e-2, paired
print("--paired: 1999 pairs, the 500 longer avalanches found, mean difference 5 x 500 / 1999")
