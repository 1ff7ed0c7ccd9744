"""The two-population part of tools/report (docs/results.md, "Method"): per
configuration every single law and every mixture (tools/mixture.py), the likelihood-ratio
verdict under a parametric bootstrap, the chosen model's goodness of fit, profile-likelihood
intervals and the replicas each estimate needs for +-10 %; per orifice series what diverges
(tools/divergence_laws.py), the collapse of the flows' distributions, and the figures.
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
import count_laws as cl  # noqa: E402
import divergence_laws as dl  # noqa: E402
import mixture as mx  # noqa: E402
import resampling as rs  # noqa: E402

QUANTITIES = ("flow_share", "startup_median", "startup_mean", "flow_mean")
MODEL_COLUMNS = [f"aic_{kind}_{law.name.replace(' ', '_')}" for kind in ("one", "mixture") for law in cl.FAMILIES]
FIELDS = (["configuration", "orifice_diameter", "D_over_d", "cone_angle", "particles", "replicas",
           "censored", "censored_share_lo", "censored_share_hi", "censoring_bound", "model",
           "startup_law", "lr", "lr_p", "lr_draws"] + MODEL_COLUMNS
          + ["gof_chi2", "gof_dof", "gof_p", "interval"]
          + [q + sfx for q in QUANTITIES for sfx in ("", "_lo", "_hi")] + ["all_rows_mean"]
          + [f"replicas_for_10pct_{q}" for q in QUANTITIES])


def censoring_bound(censored, particles):
    """The exits below which every replica's fate is seen: the fewest a censored replica let
    out before the time limit (or before the funnel emptied); without censored replicas, the
    particles in the funnel."""
    return int(np.min(censored)) if len(censored) else int(particles)


def fit_configuration(c, clogged, censored, n_boot, rng):
    """The fits of one configuration as a mixture_fit.csv row, and select()'s answer. The
    chosen model's quantities get profile-likelihood intervals (open ends: 0 or inf), the
    censored share a Clopper-Pearson one; the sizing is from the profile widths."""
    n = len(clogged) + len(censored)
    bound = censoring_bound(censored, c["N"])
    sel = mx.select(clogged, censored, bound, n_boot=n_boot, rng=rng)
    chosen, d = sel["chosen"], sel["data"]
    lo, hi = rs.clopper_pearson(len(censored), n)
    row = dict(configuration=c["index"], orifice_diameter=c["D"] * c["d"], D_over_d=c["D"],
               cone_angle=c["theta"], particles=c["N"], replicas=n, censored=len(censored),
               censored_share_lo=lo, censored_share_hi=hi, censoring_bound=bound,
               model=chosen.model.name, startup_law=chosen.model.law.name, lr=sel["lr"],
               lr_p=sel["lr_p"], lr_draws=n_boot, interval="profile likelihood",
               all_rows_mean=ca.censored_mean(clogged, censored)[0])
    for f in sel["singles"] + sel["mixtures"]:
        kind = "mixture" if f.model.mixture else "one"
        row[f"aic_{kind}_{f.model.law.name.replace(' ', '_')}"] = f.aic
    row["gof_chi2"], row["gof_dof"], row["gof_p"] = mx.gof(chosen, d)
    for q in chosen.model.quantities:
        v = chosen.value(q)
        qlo, qhi = mx.profile(chosen, d, q)
        row[q], row[q + "_lo"], row[q + "_hi"] = v, qlo, qhi
        row[f"replicas_for_10pct_{q}"] = mx.sizing(v, qlo, qhi, n, 0.10)
    row["_responsibility"] = mx.startup_responsibility(chosen, clogged)
    return row, sel


def interval_text(v, lo, hi, digits=3):
    """"v [lo, hi]", or "v (> lo at 95 %)" where the upper end is open."""
    if not np.isfinite(v):
        return "-"
    if not np.isfinite(hi):
        return f"{v:.{digits}g} (> {lo:.{digits}g} at 95 %)"
    return f"{v:.{digits}g} [{lo:.{digits}g}, {hi:.{digits}g}]"


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else ("" if v is None else v))
                        for k, v in r.items() if k in FIELDS})


def write_page_table(path, rows):
    """The result table of docs/results.md, one line per fitted configuration (rows of
    mixture_fit.csv as fit_configuration gives them): replicas with the censored ones, the
    chosen model (the start-up law of the mixture with its likelihood ratio and bootstrap p, or
    the single law), the flows' share, the start-up median and mean and the flows' mean with
    their 95 % profile intervals, and the all-rows mean (the independent-escape estimate)."""
    def num(v, digits):  # significant digits; large values whole, with thousands separators
        if not np.isfinite(v):
            return "open"
        if abs(v) < 10**digits:
            return f"{v:.{digits}g}"
        return f"{round(v, digits - 1 - int(math.floor(math.log10(abs(v))))):,.0f}"

    def cell(v, lo, hi, digits):
        if not np.isfinite(v):
            return "-"
        if not np.isfinite(hi):
            return f"> {num(lo, digits)} at 95 % (open above)"
        return f"{num(v, digits)} [{num(lo, digits)}, {num(hi, digits)}]"

    lines = ["| D / d | cone angle | replicas (censored) | model (start-up law; LR, bootstrap p) | flows' share w "
             "| start-up median | start-up mean | flows' mean | all rows: escapes / clogs |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fit = f"{r['lr']:.1f}, p = {r['lr_p']:.2g}"
        model = f"{r['startup_law']}; {fit}" if "flows" in r["model"] else f"{r['model']} alone; {fit}"
        cells = [cell(r.get(q, math.nan), r.get(q + "_lo", math.nan), r.get(q + "_hi", math.nan),
                      2 if q == "flow_share" else 3) for q in QUANTITIES]
        lines.append(f"| {r['D_over_d']:g} | {r['cone_angle']:g} | {r['replicas']} ({r['censored']}) | {model} | "
                     + " | ".join(cells) + f" | {num(r['all_rows_mean'], 3)} |")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def figure_pmf(out, c, clogged, censored, sel, row, card):
    """P(s) on log-linear axes with the best single law and the best mixture, the censored
    replicas marked."""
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
    s = np.arange(0, top + 1, dtype=float)
    for f, style in ((sel["single"], "--"), (sel["mixture"], "-")):
        if f is not None:
            ax.semilogy(s, np.exp(f.model.logs(f.t, s, False)), style, lw=1,
                        label=f"{f.model.name} (AIC {f.aic:.1f})" + (" : chosen" if f is sel["chosen"] else ""))
    if len(censored):
        ax.axvline(bound, color="tab:red", ls=":", lw=1)
        ax.text(bound, 0.5, f" {len(censored)} censored\n at s >= {bound}", color="tab:red",
                va="top", fontsize=7)
    dens = counts[ok] / width[ok] / n
    ax.set_xlim(0, top)
    ax.set_ylim(dens.min() / 20 if len(dens) else 1e-6, 1)
    ax.set_xlabel("avalanche size s [particles]")
    ax.set_ylabel("P(s) [per particle]")
    ax.set_title(f"{c['label']}: {n} replicas, LR p = {row['lr_p']:.2g}, GOF p = {row['gof_p']:.2g}{card}",
                 fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig7_populations_config{c['index']}.png"), dpi=120)
    plt.close(fig)


def _errorbars(ax, D, R, name, label, fmt="o-"):
    v = np.array([r.get(name, np.nan) for r in R], dtype=float)
    lo = np.array([r.get(name + "_lo", np.nan) for r in R], dtype=float)
    hi = np.array([r.get(name + "_hi", np.nan) for r in R], dtype=float)
    ok = np.isfinite(v) & np.isfinite(hi)
    ax.errorbar(D[ok], v[ok], yerr=[v[ok] - lo[ok], hi[ok] - v[ok]], fmt=fmt, capsize=3, label=label)
    open_end = np.isfinite(v) & ~np.isfinite(hi)
    if np.any(open_end):
        ax.plot(D[open_end], lo[open_end], "^", label=label + ": 95 % lower bound (open above)")


def series_figures(out, tag, members, configs, rows, clogged, card):
    """The populations against D, what diverges, and the collapse of the flows."""
    D = np.array([configs[m]["D"] for m in members])
    R = [rows[m] for m in members]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    _errorbars(a1, D, R, "flow_share", "sustained flows' share w (profile)")
    cens = np.array([r["censored"] / r["replicas"] for r in R])
    a1.errorbar(D, cens, yerr=[cens - np.array([r["censored_share_lo"] for r in R]),
                               np.array([r["censored_share_hi"] for r in R]) - cens],
                fmt="s", mfc="none", capsize=3, label="censored share (Clopper-Pearson)")
    _errorbars(a2, D, R, "startup_median", "start-up median")
    _errorbars(a2, D, R, "flow_mean", "sustained flows' <s>")
    a1.set_ylim(0, 1)
    a1.set_ylabel("fraction of replicas")
    a2.set_yscale("log")
    a2.set_ylabel("avalanche size [particles]")
    for ax in (a1, a2):
        ax.set_xlabel("orifice diameter D [d]")
        ax.legend(fontsize=7)
    fig.suptitle(f"the two populations against D ({tag}{card}; replicas {[r['replicas'] for r in R]}; "
                 "95 % intervals)", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig8_populations_vs_D_{tag}.png"), dpi=120)
    plt.close(fig)

    # what diverges: the sustained flows' mean, a diverging and a non-diverging law
    flow = np.array([r.get("flow_mean", np.nan) for r in R], dtype=float)
    flo = np.array([r.get("flow_mean_lo", np.nan) for r in R], dtype=float)
    fhi = np.array([r.get("flow_mean_hi", np.nan) for r in R], dtype=float)
    laws = dl.fit_laws(D, flow, flo, fhi)  # points with an open interval left out
    fig, ax = plt.subplots(figsize=(6.5, 4))
    _errorbars(ax, D, R, "flow_mean", "sustained flows' <s> (profile intervals)", fmt="o")
    ax.plot(D, [r["all_rows_mean"] for r in R], "s", mfc="none", label="all rows: escapes / clogs")
    t = np.linspace(D.min(), D.max() + 0.3, 200)
    if "power" in laws:
        p = laws["power"]
        tt = t[t < p["Dc"]]
        ax.plot(tt, dl.power_law(tt, p["A"], p["Dc"], p["gamma"]), "-",
                label=f"A (Dc - D)^-gamma: Dc = {dc_text(p)} d, gamma = {gamma_text(p)} (AIC {p['aic']:.1f})")
    if "exp" in laws:
        e = laws["exp"]
        ax.plot(t, dl.stretched_exponential(t, e["a"], e["b"]), "--",
                label=f"exp(a D^b): a = {e['a']:.3g}, b = {e['b']:.3g} (AIC {e['aic']:.1f})")
    ax.set_yscale("log")
    ax.set_xlabel("orifice diameter D [d]")
    ax.set_ylabel("mean avalanche size [particles]")
    weight = laws.get("power_weight", math.nan)
    ax.set_title(f"what diverges ({tag}{card}): {laws['points']} bounded points, Akaike weight of the "
                 f"power law {weight:.2f}", fontsize=8)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"fig9_flow_mean_vs_D_{tag}.png"), dpi=120)
    plt.close(fig)

    # collapse: the flows' s / <s> and the start-up cluster's s, compared across D
    flows, startups = [], []
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for m, r in zip(members, R):
        s = clogged[m]
        resp = r["_responsibility"]
        flow_mean = r.get("flow_mean", math.nan)
        f = s[resp < 0.5] / flow_mean if np.isfinite(flow_mean) else np.array([])
        st = s[resp >= 0.5]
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


def dc_text(p):
    """Dc with its profile interval, an open end said as such."""
    lo = f"{p['Dc_lo']:.3g}" if np.isfinite(p.get("Dc_lo", math.nan)) else "open"
    hi = f"{p['Dc_hi']:.3g}" if np.isfinite(p.get("Dc_hi", math.nan)) else "open"
    return f"{p['Dc']:.3g} [{lo}, {hi}]"


def gamma_text(p):
    lo = f"{p['gamma_lo']:.3g}" if np.isfinite(p.get("gamma_lo", math.nan)) else "open"
    hi = f"{p['gamma_hi']:.3g}" if np.isfinite(p.get("gamma_hi", math.nan)) else "open"
    return f"{p['gamma']:.3g} [{lo}, {hi}]"
