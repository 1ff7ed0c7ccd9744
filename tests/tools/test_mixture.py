"""The avalanche-size models (tools/mixture.py, tools/count_laws.py, tools/report) on synthetic
configurations with known answers. Every rule below was fixed before the draws.

The truth: a lognormal start-up law with its mode at s = 8 (sigma 0.5), a flows' share
w = 0.15 with a flows' mean of 300, censored at 1,000 exits.
1. Coverage of the profile-likelihood intervals of w, the start-up median and the flows' mean
   (the true model fitted): n = 200 over 100 configurations, each held in at least 89 (a
   binomial at 0.95 falls below with probability 1.1 %); n = 2,000 over 30, at least 26
   (0.6 %). The old model's geometric start-up, fitted to the same draws, must miss the
   start-up median in more than 11 of 100: the test tells the wrong shape from the right one.
2. The model choice (select, 19 parametric-bootstrap draws, an exact 5 % test): on 10 of these
   configurations at n = 200 it picks a mixture in at least 9, with a start-up law whose mode
   is away from zero (lognormal or negative binomial) in at least 8. On 20 configurations of a
   single lognormal (n = 200) it picks a mixture at most 4 times (P(>= 5) = 1.6 % at the 5 %
   level).
3. The law's own numbers: the pmf sums to 1 and matches logsf and the mean, the interpolated
   median lies in [discrete median, +1), for every family.
4. tools/report on a synthetic sweep of four orifices whose flows' mean follows
   A (Dc - D)^-gamma: mixture_fit.csv gives a mixture per orifice with intervals that hold the
   true w and flows' mean at least 3 times in 4, and sizes; what_diverges.csv's Dc interval
   holds the true Dc (or is open on the side it lies); the figures are drawn.

    test_mixture.py REPORT WORKDIR
"""
import csv
import math
import os
import subprocess
import sys

import numpy as np

report, work = sys.argv[1:3]
sys.path.insert(0, os.path.dirname(os.path.abspath(report)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import count_laws as cl  # noqa: E402
import mixture as mx  # noqa: E402
import synthetic_results  # noqa: E402

os.makedirs(work, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


SIGMA, MODE, W, FLOWS, BOUND = 0.5, 8.5, 0.15, 300.0, 1000
TRUE_MODEL = mx.Model(cl.Lognormal, True)
T_TRUE = np.array([math.log(W / (1 - W)), math.log(MODE) + SIGMA**2, math.log(SIGMA), math.log(FLOWS)])
TRUTH = {q: TRUE_MODEL.quantity(T_TRUE, q) for q in ("flow_share", "startup_median", "flow_mean")}
print(f"truth: {TRUTH}")


def coverage(n, reps, rng, law=cl.Lognormal, quantities=tuple(TRUTH)):
    held = dict.fromkeys(quantities, 0)
    for _ in range(reps):
        clogged, censored = TRUE_MODEL.sample(rng, n, T_TRUE, BOUND)
        d = mx.data(clogged, censored, BOUND)
        f = mx.fit(mx.Model(law, True), d)
        for q in quantities:
            lo, hi = mx.profile(f, d, q)
            held[q] += lo <= TRUTH[q] <= hi
    return held


# 1. coverage
rng = np.random.default_rng(2026)
for n, reps, need in ((200, 100, 89), (2000, 30, 26)):
    held = coverage(n, reps, rng)
    for q, k in held.items():
        check(k >= need, f"n = {n}: {q} inside its 95 % profile interval in {k} of {reps} (need {need})")
held = coverage(200, 100, np.random.default_rng(2026), cl.Geometric, ("startup_median",))
check(held["startup_median"] < 89, f"a geometric start-up holds the true start-up median in only {held['startup_median']} of 100")

# 2. the model choice
rng = np.random.default_rng(11)
picked = peaked = 0
for _ in range(10):
    clogged, censored = TRUE_MODEL.sample(rng, 200, T_TRUE, BOUND)
    sel = mx.select(clogged, censored, BOUND, n_boot=19, rng=rng)
    picked += sel["chosen"].model.mixture
    peaked += sel["chosen"].model.mixture and sel["chosen"].model.law is not cl.Geometric
check(picked >= 9, f"mixture data: a mixture chosen in {picked} of 10")
check(peaked >= 8, f"mixture data: a start-up law with its mode away from zero in {peaked} of 10")
single = mx.Model(cl.Lognormal, False)
t_single = np.array([math.log(12.0), math.log(0.9)])
false_picks = 0
for _ in range(20):
    clogged, censored = single.sample(rng, 200, t_single, BOUND)
    false_picks += mx.select(clogged, censored, BOUND, n_boot=19, rng=rng)["chosen"].model.mixture
check(false_picks <= 4, f"a single lognormal: a mixture chosen in {false_picks} of 20 (at most 4)")

# 3. the laws
s = np.arange(0, 200000)
for law, t in ((cl.Geometric, [math.log(12.0)]), (cl.Lognormal, [math.log(9.0), math.log(0.6)]),
               (cl.NegativeBinomial, [math.log(10.0), math.log(4.0)])):
    p = np.exp(law.logpmf(s, t))
    tail = [p[c:].sum() for c in (0, 1, 7, 30)]
    sf = np.exp(law.logsf(np.array([0, 1, 7, 30]), t))
    median = law.median(t)
    discrete = int(np.searchsorted(np.cumsum(p), 0.5))
    check(abs(p.sum() - 1) < 1e-9 and np.allclose(sf, tail, rtol=1e-9, atol=1e-12)
          and abs(law.mean(t) - (s * p).sum()) < 1e-6 * law.mean(t) and discrete <= median < discrete + 1,
          f"{law.name}: pmf sums to {p.sum():.12f}, sf and mean agree, median {median:.3f} (discrete {discrete})")

# 4. the report on a synthetic sweep
rng = np.random.default_rng(7)
A, DC, GAMMA, SWEEP_BOUND = 2000.0, 5.0, 2.0, 6000
configs, rows, truths = [], [], {}
for k, D in enumerate([3.0, 3.5, 4.0, 4.25]):
    w = 0.3 + 0.1 * k
    m2 = A * (DC - D) ** -GAMMA
    truths[k] = (w, m2)
    configs.append((k, D * 1e-3, 0.0, 5000, 0.3, 5.0, 1e-3))
    t = np.array([math.log(w / (1 - w)), math.log(MODE) + SIGMA**2, math.log(SIGMA), math.log(m2)])
    clogged, censored = TRUE_MODEL.sample(rng, 300, t, SWEEP_BOUND)
    for r, size in enumerate(list(clogged) + list(censored)):
        cens = r >= len(clogged)
        rows.append((k, 1, r, int(size), -1.0 if cens else 0.1, int(cens), 3 if cens else 1))
path = os.path.join(work, "mixture_study.h5")
synthetic_results.write(path, configs, rows, lambda c: f"funnel.orifice_diameter = {c[1] / 1e-3:g} d")
out = os.path.join(work, "report")
subprocess.run([sys.executable, report, path, "--out", out, "--bootstrap", "40", "--lr-draws", "19",
                "--card", "synthetic"], check=True)
with open(os.path.join(out, "mixture_fit.csv")) as f:
    fits = {int(r["configuration"]): r for r in csv.DictReader(f)}
held = dict(flow_share=0, flow_mean=0)
for k, (w, m2) in truths.items():
    r = fits[k]
    D = configs[k][1] * 1e3
    check("geometric flows" in r["model"], f"D = {D:g} d: model {r['model']}")
    for name, truth in (("flow_share", w), ("flow_mean", m2)):
        inside = float(r[name + "_lo"]) <= truth <= float(r[name + "_hi"])
        held[name] += inside
        print(f"     D = {D:g} d: {name} {truth:g} {'in' if inside else 'NOT in'} [{r[name + '_lo']}, {r[name + '_hi']}]")
    check(int(float(r["replicas_for_10pct_flow_mean"])) > 0, f"D = {D:g} d: a sample size for 10 %")
for name, k in held.items():
    check(k >= 3, f"{name}: the truth inside {k} of 4 intervals")
# the page's table: a line per configuration, its numbers those of mixture_fit.csv
table = open(os.path.join(out, "result_table.md")).read().splitlines()[2:]
check(len(table) == len(truths), f"result_table.md: {len(table)} lines for {len(truths)} configurations")
for line, (k, r) in zip(table, sorted(fits.items())):
    cells = [c.strip() for c in line.strip("|").split("|")]
    w_cell = f"{float(r['flow_share']):.2g} [{float(r['flow_share_lo']):.2g}, {float(r['flow_share_hi']):.2g}]"
    check(cells[0] == f"{float(r['D_over_d']):g}" and cells[2] == f"{r['replicas']} ({r['censored']})"
          and cells[4] == w_cell and cells[3].startswith(r["startup_law"]), f"result_table.md line {k}: {line}")
with open(os.path.join(out, "what_diverges.csv")) as f:
    law = next(csv.DictReader(f))
lo, hi = float(law["power_Dc_lo"]), float(law["power_Dc_hi"])
check((math.isnan(lo) or lo <= DC) and (math.isnan(hi) or DC <= hi),
      f"Dc = {law['power_Dc_over_d']} [{law['power_Dc_lo']}, {law['power_Dc_hi']}] holds the true {DC}")
with open(os.path.join(out, "paired_differences.csv")) as f:
    check(len(list(csv.DictReader(f))) == 3, "paired_differences.csv: three neighbouring pairs")
for fig in ("fig7_populations_config0.png", "fig8_populations_vs_D_theta0_N5000.png",
            "fig9_flow_mean_vs_D_theta0_N5000.png", "fig10_collapse_theta0_N5000.png"):
    check(os.path.getsize(os.path.join(out, fig)) > 10000, f"{fig} drawn")
if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("all checks passed")
