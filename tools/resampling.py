"""Intervals over replicas (docs/results.md, "Method"): Clopper-Pearson for shares, and the
bootstrap that keeps the pairing of configurations that share packs.

In a study with shared packs (the default), replica r of every orifice opens the same settled
pile, so the rows of one replica index at different D are paired. Resampling each
configuration on its own treats them as independent and overstates the error of a difference
between two D. paired_bootstrap draws replica indices, once per group of configurations
sharing packs, and every member takes its rows of the drawn indices; configurations that do
not share packs are resampled on their own.
"""
import numpy as np
from scipy import stats


def clopper_pearson(k, n, level=0.95):
    """The exact binomial interval of a share k / n."""
    if n == 0:
        return float("nan"), float("nan")
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence_level=level, method="exact")
    return float(ci.low), float(ci.high)


def groups_of(packs):
    """{configuration: pack id} -> lists of configurations resampled together (a pack id of
    None or -1: a group of its own)."""
    groups = {}
    for k, pack in sorted(packs.items()):
        groups.setdefault(("own", k) if pack is None or pack < 0 else ("pack", pack), []).append(k)
    return list(groups.values())


def paired_bootstrap(tables, packs, statistic, n=1000, seed=0, level=0.95):
    """Percentile interval of statistic({configuration: rows}) over resamples.

    tables: {configuration: (replica indices, rows)}, rows one per replica (any array whose
    first axis is the replica); packs: {configuration: pack id} (groups_of). In a group the
    indices are drawn from every index any member holds, and each member keeps the rows of
    the drawn indices it has. Resamples whose statistic is not finite are kept out and counted.
    Returns (low, high, values, left out)."""
    rng = np.random.default_rng(seed)
    groups = groups_of(packs)
    position = {k: {int(r): j for j, r in enumerate(tables[k][0])} for k in tables}
    pool = [np.array(sorted(set().union(*(position[k] for k in g)))) for g in groups]
    values, left_out = [], 0
    for _ in range(n):
        resampled = {}
        for g, indices in zip(groups, pool):
            drawn = rng.choice(indices, size=len(indices), replace=True)
            for k in g:
                rows = [position[k][r] for r in drawn if r in position[k]]
                resampled[k] = tables[k][1][rows]
        v = np.asarray(statistic(resampled), dtype=float)
        if np.all(np.isfinite(v)):
            values.append(v)
        else:
            left_out += 1
    values = np.array(values)
    q = (1 - level) / 2
    return np.quantile(values, q, axis=0), np.quantile(values, 1 - q, axis=0), values, left_out
