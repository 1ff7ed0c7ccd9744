"""tools/ladder on synthetic settings with known answers. Settings "same1" and "same2" draw from
one law (start-up clogs lognormal about s = 8, a flow share of 0.1); "shifted" has its start-up
clogs about s = 12. Given as shifted, same1, same2 (softest first), 400 replicas each, the rule
must pick same1: shifted differs from both in P(s) (KS and AD), same1 and same2 agree. A weak
check that differs is listed but does not move the decision. Re-censoring at the limit: a row
that clogged 0.8 s after the opening with a 0.3 s window is a flow at a 1 s limit. The early
rule's count and the Clopper-Pearson bounds are checked against exact values.

    test_ladder.py LADDER WORKDIR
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
rng = np.random.default_rng(11)
d = 1e-3


def setting(mode, n, flow_share, seed_offset=0):
    """Rows of one configuration: lognormal start-up clogs about `mode`, flows censored at 1 s."""
    rows = []
    for r in range(n):
        if rng.random() < flow_share:
            rows.append((0, 1, r, int(rng.integers(200, 400)), -1.0, 1, 3, 1.0, -1))
        else:
            s = int(np.round(rng.lognormal(np.log(mode), 0.45)))
            rows.append((0, 1, r, s, 0.1, 0, 1, 0.4, s))  # the early rule gave the same s
    return rows


def write(name, rows):
    path = os.path.join(work, f"{name}.h5")
    synthetic_results.write(path, [(0, 3 * d, 0.0, 5000, 0.3, 1.0, d)], rows, lambda c: name)
    return path


paths = {name: write(name, setting(mode, 400, 0.1))
         for name, mode in (("shifted", 12), ("same1", 8), ("same2", 8), ("weak", 20))}
# a small setting with exact answers: 3 start-up clogs (the early rule right, wrong, silent) and
# one whose last exit came 0.8 s after the opening: with a 0.3 s window it is a flow at a 1 s limit
exact = write("exact", [(0, 1, 0, 5, 0.1, 0, 1, 0.4, 5), (0, 1, 1, 7, 0.2, 0, 1, 0.5, 6),
                        (0, 1, 2, 9, 0.1, 0, 1, 0.4, -1), (0, 1, 3, 40, 0.8, 0, 1, 1.1, 40)])

table, pairs = os.path.join(work, "ladder.csv"), os.path.join(work, "pairs.csv")
plot = os.path.join(work, "ladder.png")
cmd = [tool] + [f"{k}={paths[k]}:0" for k in ("shifted", "same1", "same2")] + [
    "--weak", f"weak={paths['weak']}:0", "--weak", f"exact={exact}:0",
    "--csv", table, "--pairs-csv", pairs, "--plot", plot]
out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
print(out)
assert "decision (each test at the 0.05 level): same1 agrees with every later setting" in out, out
with open(pairs) as f:
    verdict = {(r["a"], r["b"]): r for r in csv.DictReader(f)}
assert verdict[("shifted", "same1")]["verdict"] == "differ"
assert verdict[("shifted", "same2")]["verdict"] == "differ"
assert verdict[("same1", "same2")]["verdict"] == "agree", verdict[("same1", "same2")]
assert verdict[("same1", "weak")]["verdict"] == "differ"  # listed, yet not in the decision
with open(table) as f:
    rows = {r["setting"]: r for r in csv.DictReader(f)}
e = rows["exact"]
assert (int(e["replicas"]), int(e["clogged"]), int(e["flows"])) == (4, 3, 1), e
assert float(e["p_large"]) == 0, e  # the late clog is a flow here, not a large start-up clog
assert (int(e["rule_same"]), int(e["rule_fired"])) == (1, 2), e
assert float(e["median"]) == 7 and abs(float(e["mean"]) - 7) < 1e-12, e
# Clopper-Pearson for 1 flow of 4: the lower bound in closed form, the upper the beta quantile
from scipy import stats  # noqa: E402
assert abs(float(e["w_low"]) - (1 - 0.975 ** 0.25)) < 1e-9, e
assert abs(float(e["w_high"]) - stats.beta.ppf(0.975, 2, 3)) < 1e-9, e
assert os.path.getsize(plot) > 10000
print("same laws agree, a shifted start-up differs, the softest agreeing setting is chosen; "
      "re-censoring, the early rule's count and Clopper-Pearson exact")
