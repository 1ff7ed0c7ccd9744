"""The paired bootstrap and the Clopper-Pearson interval (tools/resampling.py), on synthetic data
with known answers. Rules fixed before the draws:

1. Two orifices that share packs: 200 synthetic studies of 100 replicas, each replica's size at
   both D lognormal with a common pack effect (correlation 0.8 of the logs), the true
   difference of the means known. The 95 % paired interval of the difference of means (400
   resamples) must hold the truth in at least 180 of 200 studies (a binomial at 0.95 falls
   below with probability 0.1 %), and its median width must be under 0.7 of the interval that
   resamples each D on its own (the expected ratio is sqrt(0.2) = 0.45).
2. The pairing survives a member that lacks some replica indices: it keeps the rows of the
   drawn indices it has.
3. Clopper-Pearson: 0 of 36 gives [0, 1 - 0.025^(1/36)]; 36 of 36 the mirror; 4 of 126 an
   interval whose ends have binomial tail probability 0.025.

    test_resampling.py TOOLS_DIR
"""
import math
import sys

import numpy as np
from scipy import stats

sys.path.insert(0, sys.argv[1])
import resampling as rs  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def mean_difference(resampled):
    return np.mean(resampled[1]) - np.mean(resampled[0])


# 1. coverage and width
rng = np.random.default_rng(40)
MU_A, MU_B, SIGMA, RHO, N = math.log(20.0), math.log(26.0), 0.5, 0.8, 100
truth = math.exp(MU_B + SIGMA**2 / 2) - math.exp(MU_A + SIGMA**2 / 2)
held, ratios = 0, []
for study in range(200):
    pack = rng.normal(size=N)
    own = rng.normal(size=(2, N))
    logs = [mu + SIGMA * (math.sqrt(RHO) * pack + math.sqrt(1 - RHO) * own[k]) for k, mu in enumerate((MU_A, MU_B))]
    tables = {k: (np.arange(N), np.exp(logs[k])) for k in (0, 1)}
    lo, hi, _, left = rs.paired_bootstrap(tables, {0: 0, 1: 0}, mean_difference, n=400, seed=study)
    ulo, uhi, _, _ = rs.paired_bootstrap(tables, {0: -1, 1: -1}, mean_difference, n=400, seed=study)
    held += lo <= truth <= hi
    ratios.append((hi - lo) / (uhi - ulo))
check(held >= 180, f"paired interval holds the true difference {truth:.3f} in {held} of 200")
check(np.median(ratios) < 0.7, f"paired width / unpaired width, median {np.median(ratios):.2f} (< 0.7)")

# 2. a member without some indices
tables = {0: (np.arange(10), np.arange(10) * 1.0), 1: (np.arange(0, 10, 2), np.arange(0, 10, 2) * 1.0)}
seen = []


def same_indices(resampled):
    a, b = resampled[0], resampled[1]
    seen.append(len(b))
    # b's rows are the drawn indices it holds (the even ones), each as often as drawn for a
    return float(np.array_equal(np.sort(b), np.sort(a[a % 2 == 0])))


lo, hi, values, left = rs.paired_bootstrap(tables, {0: 0, 1: 0}, same_indices, n=200)
check(np.all(values == 1.0) and left == 0, "the member lacking odd indices keeps the even ones drawn, as often as drawn")
check(3 < np.mean(seen) < 7, f"it holds {np.mean(seen):.1f} rows a resample on average (5 expected)")
check(rs.groups_of({0: 0, 1: 0, 2: -1, 3: 2, 4: None}) == [[0, 1], [2], [3], [4]], "groups of shared packs")

# 3. Clopper-Pearson
lo, hi = rs.clopper_pearson(0, 36)
check(lo == 0 and abs(hi - (1 - 0.025 ** (1 / 36))) < 1e-9, f"0 of 36: [{lo}, {hi:.6f}]")
lo, hi = rs.clopper_pearson(36, 36)
check(hi == 1 and abs(lo - 0.025 ** (1 / 36)) < 1e-9, f"36 of 36: [{lo:.6f}, {hi}]")
lo, hi = rs.clopper_pearson(4, 126)
check(abs(stats.binom.sf(3, 126, lo) - 0.025) < 1e-6 and abs(stats.binom.cdf(4, 126, hi) - 0.025) < 1e-6,
      f"4 of 126: [{lo:.4f}, {hi:.4f}], tails 0.025")
if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("all checks passed")
