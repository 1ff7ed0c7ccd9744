#!/usr/bin/env python3
"""Compare two ensembles of the same scene and seeds (e.g. CPU and CUDA results files).

    tools/compare_ensembles.py --a cpu_0.h5 cpu_1.h5 --b cuda.h5 [--names cpu cuda]

Rows are matched by (configuration, seed, replica). Prints how many replicas give identical rows (same end
reason, avalanche size and step count) and the two-sample Kolmogorov-Smirnov test of the
avalanche-size distributions (clogged replicas; censored ones are listed apart). Exits 1 when
the distributions differ (p <= 0.05), or, with fewer than two clogged replicas on a side, when
any row differs. With --require-identical it exits 1 unless both hold the same replicas and every
row is identical (the CPU-GPU agreement checks).
"""
import argparse
import sys

import h5py
import numpy as np
from scipy import stats


def load(paths):
    """Rows by (configuration, seed, replica); files without configurations (hopper run) are
    configuration 0."""
    rows = {}
    for path in paths:
        with h5py.File(path, "r") as f:
            res = f["results"][...]
            has_config = "configuration" in res.dtype.names
            for r in res:
                rows[(int(r["configuration"]) if has_config else 0, int(r["seed"]), int(r["replica"]))] = r
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--a", nargs="+", required=True, help="results files of the first ensemble")
    ap.add_argument("--b", nargs="+", required=True, help="results files of the second ensemble")
    ap.add_argument("--names", nargs=2, default=["a", "b"])
    ap.add_argument("--require-identical", action="store_true",
                    help="fail unless both hold the same replicas, every row identical")
    args = ap.parse_args()
    a, b = load(args.a), load(args.b)
    common = sorted(set(a) & set(b))
    if not common:
        sys.exit("no replica is in both ensembles")
    same = [k for k in common if a[k]["end_reason"] == b[k]["end_reason"]
            and a[k]["avalanche_size"] == b[k]["avalanche_size"] and a[k]["steps"] == b[k]["steps"]]
    na, nb = args.names
    print(f"replicas in both: {len(common)} ({na}: {len(a)}, {nb}: {len(b)})")
    print(f"identical rows (end reason, avalanche size, steps): {len(same)} of {len(common)}")
    for k in common:
        if k not in same:
            print(f"  differs: configuration {k[0]} seed {k[1]} replica {k[2]}: {na} s = {a[k]['avalanche_size']} "
                  f"({a[k]['steps']} steps), {nb} s = {b[k]['avalanche_size']} ({b[k]['steps']} steps)")
    if args.require_identical:
        if set(a) != set(b) or len(same) != len(common):
            print("not identical: the ensembles differ in their replicas or rows")
            return 1
        print("identical: every replica in both, every row the same")
        return 0
    clogged = lambda rows: np.array([rows[k]["avalanche_size"] for k in common if not rows[k]["censored"]])
    sa, sb = clogged(a), clogged(b)
    print(f"clogged: {na} {len(sa)}, {nb} {len(sb)}; censored: {na} {len(common) - len(sa)}, "
          f"{nb} {len(common) - len(sb)}")
    if len(sa) < 2 or len(sb) < 2:
        print("too few clogged replicas for a mean and a KS test")
        return 0 if len(same) == len(common) else 1
    print(f"mean avalanche size: {na} {sa.mean():.2f} +- {sa.std(ddof=1) / np.sqrt(len(sa)):.2f}, "
          f"{nb} {sb.mean():.2f} +- {sb.std(ddof=1) / np.sqrt(len(sb)):.2f}")
    ks = stats.ks_2samp(sa, sb)
    print(f"two-sample KS: D = {ks.statistic:.4f}, p = {ks.pvalue:.4f}")
    return 0 if ks.pvalue > 0.05 else 1


if __name__ == "__main__":
    sys.exit(main())
