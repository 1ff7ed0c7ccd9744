"""The two-population part of tools/report (docs/results.md, "Method"): per
configuration the one- and two-population fits (tools/mixture.py), their verdict and the chosen
model's goodness of fit; per orifice series what diverges (the sustained flows' mean against a
diverging and a non-diverging law), the collapse of the flows' distributions, the sample
sizes that would reach a target precision, and the figures.
"""
import csv
import math
import os
import warnings

import matplotlib
import numpy as np
from scipy import stats

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import clogging_analysis as ca  # noqa: E402
import mixture as mx  # noqa: E402

FIELDS = ["configuration", "orifice_diameter", "D_over_d", "cone_angle", "particles", "replicas",
          "censored", "censoring_bound", "model", "startup_fraction", "startup_fraction_lo",
          "startup_fraction_hi", "startup_mean", "startup_mean_lo", "startup_mean_hi", "flow_mean",
          "flow_mean_lo", "flow_mean_hi", "all_rows_mean", "loglik_one", "loglik_two", "lr", "lr_p",
          "delta_bic", "gof_chi2", "gof_dof", "gof_p", "interval",
          "replicas_for_10pct_startup_fraction", "replicas_for_10pct_startup_mean",
          "replicas_for_10pct_flow_mean"]


def censoring_bound(censored, particles):
    """The exits below which every replica's fate is seen: the fewest a censored replica let
    out before the time limit (or before the funnel emptied); without censored replicas, the
    particles in the funnel."""
    return int(np.min(censored)) if len(censored) else int(particles)


def fit_configuration(c, clogged, censored, n_boot, rng):
    """The fits of one configuration as a mixture_fit.csv row (+ the fitted objects)."""
    n = len(clogged) + len(censored)
    one = mx.fit_one(clogged, censored)
    two = mx.fit_two(clogged, censored)
    verdict = mx.compare(one, two, n)
    bound = censoring_bound(censored, c["N"])
    row = dict(configuration=c["index"], orifice_diameter=c["D"] * c["d"], D_over_d=c["D"],
               cone_angle=c["theta"], particles=c["N"], replicas=n, censored=len(censored),
               censoring_bound=bound, model=verdict["model"], loglik_one=one["loglik"],
               loglik_two=two["loglik"] if two else math.nan, lr=verdict["lr"], lr_p=verdict["lr_p"],
               delta_bic=verdict["delta_bic"], all_rows_mean=ca.censored_mean(clogged, censored)[0])
    params = (two["w"], two["m1"], two["m2"]) if verdict["model"] == "two" else (one["m"],)
    row["gof_chi2"], row["gof_dof"], row["gof_p"] = mx.gof(params, clogged, censored, bound)
    if verdict["model"] == "two":
        est = dict(startup_fraction=(two["w"], two["w_lo"], two["w_hi"]),
                   startup_mean=(two["m1"], two["m1_lo"], two["m1_hi"]),
                   flow_mean=(two["m2"], two["m2_lo"], two["m2_hi"]))
    else:
        est = dict(flow_mean=(one["m"], one["m_lo"], one["m_hi"]))
    row["interval"] = "wald"
    if n_boot > 0 and verdict["model"] == "two":  # percentile intervals over replicas
        rows = ca.replica_rows(clogged, censored)
        boots = []
        for _ in range(n_boot):
            cl, ce = ca.split_rows(rows[rng.integers(0, len(rows), len(rows))])
            b = mx.fit_two(cl, ce, intervals=False)
            if b is not None:
                boots.append((b["w"], b["m1"], b["m2"]))
        if len(boots) >= 20:
            boots = np.array(boots)
            for k, name in enumerate(("startup_fraction", "startup_mean", "flow_mean")):
                if not np.isfinite(est[name][0]):
                    continue  # unbounded: keep the profile-likelihood lower bound
                lo, hi = np.quantile(boots[:, k], [0.025, 0.975])
                est[name] = (est[name][0], float(lo), float(hi))
            row["interval"] = f"bootstrap {len(boots)}"
            row["_boot_flow"] = boots[:, 2]
    if two is not None:
        row["_responsibility"] = two.get("startup_responsibility", np.zeros(len(clogged)))
    for name, (v, lo, hi) in est.items():
        row[name], row[name + "_lo"], row[name + "_hi"] = v, lo, hi
        row[f"replicas_for_10pct_{name}"] = mx.sizing(v, lo, hi, n, 0.10)
    return row, one, two


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else ("" if v is None else v))
                        for k, v in r.items() if k in FIELDS})


def figure_pmf(out, c, clogged, censored, one, two, row, card):
    """P(s) on log-linear axes with both fitted models, the censored replicas marked."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    bound = row["censoring_bound"]
    largest = int(np.max(clogged)) + 1 if len(clogged) else 1
    top = int(1.2 * max(largest, bound if len(censored) else largest))
    edges = np.unique(np.concatenate([np.arange(0, 30, 2), np.geomspace(30, top + 1, 25).astype(int)]))
    counts, _ = np.histogram(clogged, bins=edges)
    n = len(clogged) + len(censored)
    width = np.diff(edges)
    centres = edges[:-1] + width / 2
    ok = counts > 0
    ax.semilogy(centres[ok], counts[ok] / width[ok] / n, "o", ms=4, label=f"clogged replicas ({len(clogged)})")
    s = np.arange(0, top + 1)
    ax.semilogy(s, mx.model_pmf((one["m"],), s), "--", lw=1, label=f"one population, <s> = {one['m']:.3g}")
    if two is not None:
        ax.semilogy(s, mx.model_pmf((two["w"], two["m1"], two["m2"]), s), "-", lw=1,
                    label=f"two: start-up {two['w']:.2f} x <s>={two['m1']:.3g}, flows <s>={two['m2']:.3g}")
    if len(censored):
        ax.axvline(bound, color="tab:red", ls=":", lw=1)
        ax.text(bound, 0.5, f" {len(censored)} censored\n at s >= {bound}", color="tab:red",
                va="top", fontsize=7)
    dens = counts[ok] / width[ok] / n
    ax.set_xlim(0, top)
    ax.set_ylim(dens.min() / 20 if len(dens) else 1e-6, 1)
    ax.set_xlabel("avalanche size s [particles]")
    ax.set_ylabel("P(s) [per particle]")
    ax.set_title(f"{c['label']}: {n} replicas, verdict {row['model']}, GOF p = {row['gof_p']:.2g}{card}",
                 fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig7_populations_config{c['index']}.png"), dpi=120)
    plt.close(fig)


def series_figures(out, tag, members, configs, rows, clogged, card):
    """The populations against D, what diverges, and the collapse of the flows."""
    D = np.array([configs[m]["D"] for m in members])
    R = [rows[m] for m in members]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for name, ax, label in (("startup_fraction", a1, "start-up clog fraction w"),
                            ("startup_mean", a2, "start-up <s>"), ("flow_mean", a2, "sustained flows' <s>")):
        v = np.array([r.get(name, np.nan) for r in R], dtype=float)
        lo = np.array([r.get(name + "_lo", np.nan) for r in R], dtype=float)
        hi = np.array([r.get(name + "_hi", np.nan) for r in R], dtype=float)
        ok = np.isfinite(v)
        ax.errorbar(D[ok], v[ok], yerr=[v[ok] - lo[ok], hi[ok] - v[ok]], fmt="o-", capsize=3, label=label)
        if np.any(~ok & np.isfinite(lo)):
            ax.plot(D[~ok], lo[~ok], "^", label=label + ": lower bound (unbounded)")
    a1.set_ylim(0, 1)
    a1.set_ylabel("fraction of replicas")
    a2.set_yscale("log")
    a2.set_ylabel("mean avalanche size [particles]")
    for ax in (a1, a2):
        ax.set_xlabel("orifice diameter D [d]")
        ax.legend(fontsize=7)
    fig.suptitle(f"the two populations against D ({tag}{card}; replicas {[r['replicas'] for r in R]})", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig8_populations_vs_D_{tag}.png"), dpi=120)
    plt.close(fig)

    # what diverges: the sustained flows' mean, a diverging and a non-diverging law
    flow = np.array([r["flow_mean"] for r in R])
    flo = np.array([r["flow_mean_lo"] for r in R])
    fhi = np.array([r["flow_mean_hi"] for r in R])
    err = (fhi - flo) / (2 * 1.96)
    laws = mx.fit_laws(D, flow, err)  # unbounded means (no flow clogged) left out
    # intervals of Dc and gamma: the law refitted to each bootstrap draw of the flows' means
    boots = [r.get("_boot_flow") if np.isfinite(r["flow_mean"]) else "unbounded" for r in R]
    if "power" in laws and all(b is not None for b in boots):
        n = min((len(b) for b in boots if not isinstance(b, str)), default=0)
        boots = [np.full(n, np.inf) if isinstance(b, str) else b for b in boots]  # left out, as above
        draws = []
        for j in range(n):
            refit = mx.fit_laws(D, np.array([b[j] for b in boots]), err, start=laws).get("power")
            if refit:
                draws.append((refit["Dc"], refit["gamma"]))
        if len(draws) >= 20:
            draws = np.array(draws)
            for k, name in enumerate(("Dc", "gamma")):
                laws["power"][name + "_lo"], laws["power"][name + "_hi"] = np.quantile(draws[:, k], [0.025, 0.975])
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ok = np.isfinite(flow)
    ax.errorbar(D[ok], flow[ok], yerr=[flow[ok] - flo[ok], fhi[ok] - flow[ok]],
                fmt="o", capsize=3, label="sustained flows' <s> (the chosen model's)")
    if np.any(~ok):
        ax.plot(D[~ok], flo[~ok], "^", color="tab:blue", label="no flow clogged: 95 % lower bound")
    ax.plot(D, [r["all_rows_mean"] for r in R], "s", mfc="none", label="all rows: escapes / clogs")
    t = np.linspace(D.min(), D.max() + 0.3, 200)
    if "power" in laws:
        p = laws["power"]
        tt = t[t < p["Dc"]]
        ax.plot(tt, mx.power_law(tt, p["A"], p["Dc"], p["gamma"]), "-",
                label=f"A (Dc - D)^-gamma: Dc = {p['Dc']:.3g} [{p.get('Dc_lo', math.nan):.3g}, "
                      f"{p.get('Dc_hi', math.nan):.3g}] d, gamma = {p['gamma']:.3g} (AIC {p['aic']:.1f})")
    if "exp" in laws:
        e = laws["exp"]
        ax.plot(t, mx.stretched_exponential(t, e["a"], e["b"]), "--",
                label=f"exp(a D^b): a = {e['a']:.3g}, b = {e['b']:.3g} (AIC {e['aic']:.1f})")
    ax.set_yscale("log")
    ax.set_xlabel("orifice diameter D [d]")
    ax.set_ylabel("mean avalanche size [particles]")
    weight = laws.get("power_weight", math.nan)
    ax.set_title(f"what diverges ({tag}{card}): Akaike weight of the power law {weight:.2f}", fontsize=8)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig9_flow_mean_vs_D_{tag}.png"), dpi=120)
    plt.close(fig)

    # collapse: the flows' s / <s> and the start-up cluster's s, compared across D
    flows, startups = [], []
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for m, r in zip(members, R):
        s = clogged[m]
        if r["model"] == "two":
            resp = r["_responsibility"]
            f, st = s[resp < 0.5] / r["flow_mean"] if np.isfinite(r["flow_mean"]) else np.array([]), s[resp >= 0.5]
        else:
            f, st = s / r["flow_mean"], np.array([], dtype=float)
        for sample, ax, store in ((f, a1, flows), (st, a2, startups)):
            if len(sample) >= 3:
                x = np.sort(sample)
                ax.semilogy(x, 1 - np.arange(len(x)) / len(x), drawstyle="steps-post",
                            label=f"D = {configs[m]['D']:g} d ({len(x)})")
                store.append(sample)
    x = np.linspace(0, 5, 100)
    a1.semilogy(x, np.exp(-x), "k:", lw=1, label="exp(-x)")
    a1.set_xlabel("s / <s> of the sustained flows (clogged)")
    a2.set_xlabel("s of the start-up clogs [particles]")
    for ax in (a1, a2):
        ax.set_ylabel("fraction with a larger s")
        ax.legend(fontsize=7)
    res = {}
    for name, samples in (("flows", flows), ("startup", startups)):
        if len(samples) >= 2:
            with warnings.catch_warnings():  # the p is capped to [0.001, 0.25] and says so
                warnings.simplefilter("ignore")
                res[name] = float(stats.anderson_ksamp(samples).significance_level)
    fig.suptitle(f"collapse ({tag}{card}): k-sample Anderson-Darling p, flows "
                 f"{res.get('flows', math.nan):.3g}, start-up {res.get('startup', math.nan):.3g}", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig10_collapse_{tag}.png"), dpi=120)
    plt.close(fig)
    return laws, res
