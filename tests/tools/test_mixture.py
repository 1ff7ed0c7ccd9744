"""The two-population analysis (tools/mixture.py, tools/report) on synthetic replicas with known
answers.

1. Four parameter sets, 100 synthetic configurations each (300 replicas, censored at a bound
   as a time limit does): three mixtures of start-up clogs and sustained flows, and one where a
   single population is true. For every set the 95 % intervals must hold the true parameters
   in at least 90 of 100 repeats, the verdict must pick the true model in at least 90, and on
   mixture data the one-population model must be rejected (goodness of fit p < 0.05) in at
   least 90. The same checks on an estimator that counts the censored replicas as clogs must
   fail: the test tells a broken estimator from a right one.
2. tools/report on a synthetic sweep of four orifices whose flows' mean follows
   A (Dc - D)^-gamma: mixture_fit.csv gives the two-population verdict with intervals that hold
   the true start-up fraction and flows' mean, and sizes; what_diverges.csv recovers Dc.

    test_mixture.py REPORT WORKDIR
"""
import csv
import os
import subprocess
import sys

import numpy as np

report, work = sys.argv[1:3]
sys.path.insert(0, os.path.dirname(os.path.abspath(report)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mixture as mx  # noqa: E402
import synthetic_results  # noqa: E402

os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(2026)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def repeats(truth, bound, n=300, reps=100, broken=False):
    """Coverage per parameter, correct verdicts and one-population rejections over `reps`."""
    single = truth[0] == 1.0
    cover = dict(w=0, m1=0, m2=0)
    verdict = rejected = 0
    for _ in range(reps):
        clogged, censored = mx.sample(rng, n, (truth[1],) if single else truth, bound)
        if broken:  # the censored replicas counted as clogs at their exits
            clogged, censored = np.concatenate([clogged, censored]), censored[:0]
        one, two = mx.fit_one(clogged, censored), mx.fit_two(clogged, censored)
        v = mx.compare(one, two, n)
        if single:
            verdict += v["model"] == "one"
            cover["m1"] += one["m_lo"] <= truth[1] <= one["m_hi"]
        else:
            verdict += v["model"] == "two"
            for k, t in zip(("w", "m1", "m2"), truth):
                cover[k] += two[k + "_lo"] <= t <= two[k + "_hi"]
            rejected += mx.gof((one["m"],), clogged, censored, bound)[2] < 0.05
    return cover, verdict, rejected


# 1. parameter recovery, verdicts, rejection of the one-population model
sets = [((0.4, 7.0, 400.0), 3000), ((0.6, 5.0, 150.0), 800), ((0.25, 10.0, 1000.0), 1500), ((1.0, 30.0, None), 500)]
for truth, bound in sets:
    cover, verdict, rejected = repeats(truth, bound)
    single = truth[0] == 1.0
    name = f"one population, <s> = {truth[1]:g}" if single else f"w = {truth[0]}, m1 = {truth[1]:g}, m2 = {truth[2]:g}"
    for k in (("m1",) if single else ("w", "m1", "m2")):
        check(cover[k] >= 90, f"{name}: {k} inside its 95 % interval in {cover[k]} of 100")
    check(verdict >= 90, f"{name}: the verdict picks the true model in {verdict} of 100")
    if not single:
        check(rejected >= 90, f"{name}: one population rejected (GOF p < 0.05) in {rejected} of 100")
cover, verdict, _ = repeats((0.4, 7.0, 400.0), 300, broken=True)
check(min(cover.values()) < 90, f"an estimator that counts censored replicas as clogs misses: coverage {cover}")

# 2. the report on a synthetic sweep (its own draws: the intervals miss at the nominal 5 %,
# checked over 40 seeds)
rng = np.random.default_rng(7)
A, DC, GAMMA, M1, BOUND = 2000.0, 5.0, 2.0, 8.0, 6000
configs, rows = [], []
truths = {}
for k, D in enumerate([3.0, 3.5, 4.0, 4.25]):
    w = 0.6 - 0.1 * k
    m2 = A * (DC - D) ** -GAMMA
    truths[k] = (w, m2)
    configs.append((k, D * 1e-3, 0.0, 5000, 0.3, 5.0, 1e-3))
    clogged, censored = mx.sample(rng, 400, (w, M1, m2), BOUND)
    sizes = list(clogged) + list(censored)
    for r, s in enumerate(sizes):
        cens = r >= len(clogged)
        rows.append((k, 1, r, int(s), -1.0 if cens else 0.1, int(cens), 3 if cens else 1))
path = os.path.join(work, "mixture_study.h5")
synthetic_results.write(path, configs, rows, lambda c: f"funnel.orifice_diameter = {c[1] / 1e-3:g} d")
out = os.path.join(work, "report")
subprocess.run([sys.executable, report, path, "--out", out, "--bootstrap", "60", "--card", "synthetic"], check=True)
with open(os.path.join(out, "mixture_fit.csv")) as f:
    fits = {int(r["configuration"]): r for r in csv.DictReader(f)}
held = dict(startup_fraction=0, flow_mean=0)
for k, (w, m2) in truths.items():
    r = fits[k]
    D = configs[k][1] * 1e3
    check(r["model"] == "two", f"D = {D:g} d: verdict {r['model']}")
    for name, truth in (("startup_fraction", w), ("flow_mean", m2)):
        inside = float(r[name + "_lo"]) <= truth <= float(r[name + "_hi"])
        held[name] += inside
        print(f"     D = {D:g} d: {name} {truth:g} {'in' if inside else 'NOT in'} [{r[name + '_lo']}, {r[name + '_hi']}]")
    check(int(r["replicas_for_10pct_flow_mean"]) > 0, f"D = {D:g} d: a sample size for 10 %")
    expected_bound = BOUND if int(r["censored"]) else 5000  # none censored: the particles
    check(int(r["censoring_bound"]) == expected_bound, f"D = {D:g} d: censoring bound {r['censoring_bound']}")
# each 95 % interval misses with probability 0.05: at least 3 of 4 must hold (P(fail) ~ 1.4 %)
for name, n in held.items():
    check(n >= 3, f"{name}: the truth inside {n} of 4 intervals")
with open(os.path.join(out, "what_diverges.csv")) as f:
    law = next(csv.DictReader(f))
check(float(law["power_Dc_lo"]) <= DC <= float(law["power_Dc_hi"]),
      f"Dc = {law['power_Dc_over_d']} [{law['power_Dc_lo']}, {law['power_Dc_hi']}] holds the true {DC}")
for fig in ("fig7_populations_config0.png", "fig8_populations_vs_D_theta0_N5000.png",
            "fig9_flow_mean_vs_D_theta0_N5000.png", "fig10_collapse_theta0_N5000.png"):
    check(os.path.getsize(os.path.join(out, fig)) > 10000, f"{fig} drawn")
if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("all checks passed")
