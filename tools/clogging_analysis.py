"""Statistics of clogging studies (docs/results.md).

Functions on avalanche sizes and the loader of results files; tools/report draws the figures
and writes the tables, tools/invariance compares configurations.
Censored replicas (no clog before the time limit, or the funnel emptied) are never counted as
clogs. The distribution P(s) is that of the clogged replicas; the mean avalanche size and the
escape probability also count the censored replicas' escapes (censored_mean): near the
critical orifice most replicas are censored, and the clogged ones alone are the short
avalanches, whose mean is far too small.
"""
import math
from collections import defaultdict

import h5py
import numpy as np
from scipy import optimize


def pmf(sizes):
    """Empirical P(s) on s = 0 .. max: (s values, probabilities)."""
    sizes = np.asarray(sizes, dtype=np.int64)
    counts = np.bincount(sizes)
    return np.arange(len(counts)), counts / max(len(sizes), 1)


def peak(sizes):
    """The most probable avalanche size (the smallest if tied)."""
    s, p = pmf(sizes)
    return int(s[np.argmax(p)])


def mean_and_error(sizes):
    """<s> and its standard error."""
    sizes = np.asarray(sizes, dtype=float)
    if len(sizes) < 2:
        return float(np.mean(sizes)) if len(sizes) else float("nan"), float("nan")
    return float(sizes.mean()), float(sizes.std(ddof=1) / np.sqrt(len(sizes)))


def escape_probability(sizes, censored=()):
    """Maximum-likelihood p of the independent-escape model P(s) = p^s (1 - p), s >= 0 (each
    particle escapes with probability p, the first failure clogs): p = <s> / (1 + <s>), with
    <s> counting the censored replicas' escapes (censored_mean)."""
    m = censored_mean(sizes, censored)[0]
    return 1.0 if math.isinf(m) else m / (1 + m)


def censored_mean(clogged, censored):
    """Maximum-likelihood <s> of the independent-escape model with right-censored replicas:
    a clogged replica of size s is s escapes and one failure, a censored one that let s_c
    particles out is s_c escapes and no failure, so p = E / (E + n) with E every escape and
    n the clogs, and <s> = p / (1 - p) = E / n. Without censored replicas this is the plain
    mean. Returns (<s>, standard error), the error from the Fisher information
    I(p) = E / p^2 + n / (1 - p)^2 (for no censoring it is sqrt(<s> (1 + <s>) / n), the
    geometric distribution's); (inf, nan) without a clog."""
    n = len(clogged)
    escapes = float(np.sum(clogged)) + float(np.sum(censored))
    if n == 0:
        return math.inf, math.nan
    m = escapes / n
    if escapes == 0:
        return 0.0, 0.0
    p = m / (1 + m)
    info = escapes / p**2 + n / (1 - p) ** 2
    return m, float(1 / (1 - p) ** 2 / math.sqrt(info))


def tail_decay_rate(sizes, start):
    """Exponential decay rate lambda of P(s) ~ exp(-lambda s) for s >= start (the part right
    of the peak): the shifted geometric's maximum-likelihood fit, lambda = ln(1 + 1/<s - start>)."""
    tail = np.asarray(sizes, dtype=float)
    tail = tail[tail >= start] - start
    if len(tail) == 0 or tail.mean() == 0:
        return float("nan")
    return float(np.log1p(1 / tail.mean()))


def power_law(D, A, Dc, gamma):
    """<s> = A (Dc - D)^(-gamma) (diverging at the critical orifice size Dc)."""
    return A * np.power(np.maximum(Dc - D, 1e-12), -gamma)


def fit_power_law(D, mean_s, error_s, start=None):
    """Weighted least-squares fit of <s>(D) = A (Dc - D)^(-gamma): (A, Dc, gamma). Several
    starting points (Dc beyond the largest D) unless `start` gives one."""
    D, mean_s, error_s = map(lambda v: np.asarray(v, dtype=float), (D, mean_s, error_s))
    sigma = np.where(np.isfinite(error_s) & (error_s > 0), error_s, np.maximum(mean_s, 1) * 0.1)
    best = None
    span = D.max() - D.min() if len(D) > 1 else 1.0
    starts = [start] if start is not None else [
        (mean_s[0] * (dc0 - D[0]) ** g0, dc0, g0)
        for dc0 in D.max() + span * np.array([0.05, 0.2, 0.5, 1.0, 2.0, 5.0])
        for g0 in (0.5, 1.0, 2.0, 4.0)]
    for a0, dc0, g0 in starts:
        try:
            popt, _ = optimize.curve_fit(power_law, D, mean_s, p0=(a0, dc0, g0), sigma=sigma,
                                         absolute_sigma=True, maxfev=20000,
                                         bounds=([0, D.max() + 1e-9, 0.01], [np.inf, np.inf, 20]))
        except (RuntimeError, ValueError):
            continue
        chi2 = float(np.sum(((power_law(D, *popt) - mean_s) / sigma) ** 2))
        if best is None or chi2 < best[1]:
            best = (popt, chi2)
    if best is None:
        return (float("nan"),) * 3
    return tuple(float(x) for x in best[0])


def replica_rows(clogged, censored):
    """One configuration's replicas as rows (size, censored flag), to resample together."""
    return np.concatenate([np.column_stack([clogged, np.zeros(len(clogged), np.int64)]),
                           np.column_stack([censored, np.ones(len(censored), np.int64)])])


def split_rows(rows):
    """replica_rows back into (clogged sizes, censored exits)."""
    rows = np.asarray(rows).reshape(-1, 2)
    return rows[rows[:, 1] == 0, 0], rows[rows[:, 1] == 1, 0]


def logistic(theta, theta_c, width):
    """Clogging probability falling from 1 to 0 around the critical angle theta_c."""
    return 1 / (1 + np.exp((np.asarray(theta, dtype=float) - theta_c) / width))


def fit_critical_angle(theta, clogged, total):
    """Maximum-likelihood logistic fit of the clogged fraction (binomial per angle):
    (theta_c, width)."""
    theta, clogged, total = map(lambda v: np.asarray(v, dtype=float), (theta, clogged, total))

    def nll(x):
        p = np.clip(logistic(theta, x[0], np.exp(x[1])), 1e-12, 1 - 1e-12)
        return -np.sum(clogged * np.log(p) + (total - clogged) * np.log(1 - p))

    frac = clogged / np.maximum(total, 1)
    start = theta[np.argmin(np.abs(frac - 0.5))]
    best = min((optimize.minimize(nll, [start + d, np.log(w)], method="Nelder-Mead")
                for d in (-5, 0, 5) for w in (0.5, 2, 5)), key=lambda r: r.fun)
    return float(best.x[0]), float(np.exp(best.x[1]))


def complete_prefix(replicas):
    """The number of replicas 0, 1, ... present without a gap. A partial study's rows past its
    first missing replica are biased to short replicas (the long ones are still running, or were
    lost with a machine and start again), so only this prefix is an unbiased sample."""
    present = set(int(r) for r in replicas)
    k = 0
    while k in present:
        k += 1
    return k


def _pack_by_label(configs, study_text):
    """Which configurations share packs, for results files written before the scenes' "pack"
    attribute: the study's rule (src/study/study.cpp, set_pack) read off the labels. With
    shared packs on (the default), configurations without a cone whose swept keys differ
    only in the orifice and the discharge stage open the same packs."""
    if "shared_pack: false" in study_text:
        return {k: -1 for k in configs}
    key_of = {}
    for k, c in configs.items():
        items = [part.strip() for part in c["label"].split(",")]
        kept = tuple(sorted(i for i in items if not (i.startswith("funnel.orifice_diameter")
                                                     or i.startswith("discharge."))))
        key_of[k] = None if c["theta"] > 0 else kept
    first = {}
    return {k: (-1 if key is None else first.setdefault(key, k)) for k, key in sorted(key_of.items())}


def load(paths, prefix_only=True):
    """Configurations (dicts) and, per configuration, the clogged replicas' sizes and the
    censored replicas' exits (each an int64 array).
    Several files of the same study (e.g. split runs) are merged by configuration index. With
    `prefix_only`, only each configuration's complete prefix of replica indices is counted
    (complete_prefix); configs[k]["set_aside"] says how many rows were left out. configs[k]
    also holds "pack" (the configuration whose packs it opens, -1 for packs of its own) and
    "table" (the kept replica indices and their rows (size, censored), for resampling)."""
    configs, rows = {}, defaultdict(list)
    for path in paths:
        with h5py.File(path, "r") as f:
            study_text = f.attrs.get("study_text", b"")
            study_text = study_text.decode() if isinstance(study_text, bytes) else str(study_text)
            packs = {}
            for c in f["configurations"][...]:
                k = int(c["index"])
                attrs = f["scenes"][str(k)].attrs
                label = attrs["label"]
                configs[k] = dict(index=k, D=c["orifice_diameter"] / c["diameter"], d=float(c["diameter"]),
                                  theta=float(c["cone_angle"]), N=int(c["particles"]),
                                  label=label.decode() if isinstance(label, bytes) else str(label),
                                  set_aside=0)
                packs[k] = int(attrs["pack"]) if "pack" in attrs else None
            if any(p is None for p in packs.values()):
                packs = _pack_by_label({k: configs[k] for k in packs}, study_text)
            for k, p in packs.items():
                configs[k]["pack"] = p
            for r in f["results"][...]:
                rows[int(r["configuration"])].append(
                    (int(r["replica"]), bool(r["censored"]), int(r["avalanche_size"])))
    sizes, censored = {}, defaultdict(lambda: np.array([], dtype=np.int64))
    for k, rs in rows.items():
        limit = complete_prefix(r for r, _, _ in rs) if prefix_only else float("inf")
        kept = sorted((r, c, s) for r, c, s in rs if r < limit)
        if k in configs:
            configs[k]["set_aside"] = len(rs) - len(kept)
            configs[k]["table"] = (np.array([r for r, _, _ in kept], dtype=np.int64),
                                   np.array([(s, int(c)) for _, c, s in kept], dtype=np.int64).reshape(-1, 2))
        censored[k] = np.array([s for _, c, s in kept if c], dtype=np.int64)
        sizes[k] = np.array([s for _, c, s in kept if not c], dtype=np.int64)
    return configs, sizes, censored


def load_by_replica(paths):
    """Per configuration, each replica's row: {configuration: {(seed, replica): (censored,
    size)}}, for comparing two studies replica by replica (the same seed and replica index
    give the same pour and opening)."""
    by_replica = defaultdict(dict)
    for path in paths:
        with h5py.File(path, "r") as f:
            for r in f["results"][...]:
                by_replica[int(r["configuration"])][(int(r["seed"]), int(r["replica"]))] = (
                    bool(r["censored"]), int(r["avalanche_size"]))
    return by_replica


def paired_difference(reference, other):
    """Replica by replica (dicts of load_by_replica), over the replicas both hold and both
    clogged: (pairs, how many have the same size, larger here, smaller here, the mean
    difference other - reference, its standard error)."""
    common = [key for key in reference if key in other
              and not reference[key][0] and not other[key][0]]
    diff = np.array([other[key][1] - reference[key][1] for key in common], dtype=float)
    mean, error = mean_and_error(diff)
    return (len(diff), int(np.sum(diff == 0)), int(np.sum(diff > 0)), int(np.sum(diff < 0)),
            mean, error)
