"""tools/report on synthetic study results with known answers:
  - five orifice sizes whose avalanche sizes are geometric, P(s) = p^s (1 - p), with means on
    the power law <s> = A (Dc - D)^-gamma (A = 50, Dc = 5 d, gamma = 2): the report must
    recover each p and Dc, gamma within the stated tolerances, its bootstrap intervals must
    contain the true values. Replicas that would have let more than 2.5 <s> out are censored
    there (about 8 %, as a time limit does): they must not count as clogs, and their escapes
    must count (the clogged replicas alone have a mean about 20 % low);
  - six cone angles whose clogging probability falls as a logistic around theta_c = 78 deg
    (width 2 deg), the rest censored: the report must recover theta_c within 1.5 deg;
  - a partial study: rows past a configuration's first missing replica are set aside, unless
    --all-rows.

    test_report.py REPORT WORKDIR
"""
import csv
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthetic_results  # noqa: E402

report, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(42)
A, DC, GAMMA = 50.0, 5.0, 2.0
THETA_C, WIDTH = 78.0, 2.0
d = 1e-3

configs, rows = [], []


def add_config(D, theta, N, sizes, n_censored=0, cap=None):
    """Replicas of avalanche sizes `sizes`; those of cap or more are censored at cap (the
    escapes before the time limit), and n_censored more censored at 10,000."""
    k = len(configs)
    configs.append((k, D * d, theta, N, 0.3, 5.0, d))
    cap = np.inf if cap is None else cap
    for r, s in enumerate(sizes):
        rows.append((k, 1, r, int(min(s, cap)), 0.1 if s < cap else -1.0, int(s >= cap), 1 if s < cap else 3))
    for r in range(n_censored):
        rows.append((k, 1, len(sizes) + r, 10 ** 4, -1.0, 1, 3))


D_values = [3.0, 3.25, 3.5, 3.75, 4.0]
censored_by_D = []
for D in D_values:
    m = A * (DC - D) ** -GAMMA
    p = m / (1 + m)
    sizes = rng.geometric(1 - p, size=20000) - 1
    cap = int(2.5 * m)
    censored_by_D.append(int(np.sum(sizes >= cap)))
    add_config(D, 0.0, 5000, sizes, cap=cap)
thetas = [60, 70, 75, 80, 85, 88]
for th in thetas:
    total = 400
    clog = rng.binomial(total, 1 / (1 + np.exp((th - THETA_C) / WIDTH)))
    add_config(3.0, float(th), 40000, rng.geometric(1 / 21, size=clog) - 1, n_censored=total - clog)

path = os.path.join(work, "synthetic.h5")
synthetic_results.write(path, configs, rows, lambda c: f"D = {c[1] / d:g} d, theta = {c[2]:g}")

out = os.path.join(work, "figures")
subprocess.run([report, path, "--out", out, "--bootstrap", "200", "--lr-draws", "19"], check=True)
read = lambda name: list(csv.DictReader(open(os.path.join(out, name))))

summary = read("summary.csv")
for row, D, n_cens in zip(summary[:5], D_values, censored_by_D):
    m = A * (DC - D) ** -GAMMA
    p_true = m / (1 + m)
    assert int(row["censored"]) == n_cens and int(row["clogged"]) == 20000 - n_cens, row
    assert 0.05 < n_cens / 20000 < 0.12, n_cens
    p, lo, hi = float(row["p_escape"]), float(row["p_low"]), float(row["p_high"])
    se = (hi - lo) / 3.92  # the 95 % interval of a normal estimate spans 3.92 standard errors
    assert 0 < se < 0.01 and abs(p - p_true) < 3 * se, (D, p, p_true, lo, hi)
    mc, ec = float(row["mean_s_with_censored"]), float(row["se_s_with_censored"])
    assert abs(mc - m) < 3 * ec and ec < 0.02 * m, (D, mc, ec, m)
    assert float(row["mean_s"]) < 0.85 * m, row  # the clogged replicas alone: biased low
fit = read("power_law_fit.csv")
assert len(fit) == 1, fit
f0 = fit[0]
dc, gamma = float(f0["Dc_over_d"]), float(f0["gamma"])
assert abs(dc - DC) < 0.25, f"Dc = {dc}, expected {DC}"
assert abs(gamma - GAMMA) < 0.3, f"gamma = {gamma}, expected {GAMMA}"
assert float(f0["Dc_low"]) <= DC <= float(f0["Dc_high"]), f0
assert float(f0["gamma_low"]) <= GAMMA <= float(f0["gamma_high"]), f0
assert int(f0["censored_replicas"]) == sum(censored_by_D), f0
crit = read("critical_angle.csv")
assert len(crit) == 1, crit
tc = float(crit[0]["theta_c_deg"])
assert abs(tc - THETA_C) < 1.5, f"theta_c = {tc}, expected {THETA_C}"
assert float(crit[0]["theta_c_low"]) <= THETA_C <= float(crit[0]["theta_c_high"]), crit
pngs = [n for n in os.listdir(out) if n.endswith(".png")]
for prefix in ("fig1_", "fig2_", "fig3_", "fig4_", "fig5_", "fig6_"):
    assert any(n.startswith(prefix) and os.path.getsize(os.path.join(out, n)) > 1000 for n in pngs), prefix
print(f"recovered: p per D within its interval, Dc = {dc:.3f} (true {DC}), gamma = {gamma:.3f} "
      f"(true {GAMMA}), theta_c = {tc:.2f} deg (true {THETA_C}); {len(pngs)} figures")

# a partial study: replicas 0-99 done, 100 missing (still running), 101-149 done and all short
# (the survivors a partial run favours): only the first 100 count
partial_rows = [(0, 1, r, int(s), 0.1, 0, 1) for r, s in enumerate(rng.geometric(1 / 41, size=100) - 1)]
partial_rows += [(0, 1, r, 0, 0.1, 0, 1) for r in range(101, 150)]
partial = os.path.join(work, "partial.h5")
synthetic_results.write(partial, [(0, 3e-3, 0.0, 5000, 0.3, 5.0, d)], partial_rows, lambda c: "D = 3 d")
for extra, clogged, aside in (([], 100, 49), (["--all-rows"], 149, 0)):
    fig_dir = os.path.join(work, "partial" + "".join(extra))
    subprocess.run([report, partial, "--out", fig_dir, "--bootstrap", "0", "--lr-draws", "0"] + extra, check=True)
    row = list(csv.DictReader(open(os.path.join(fig_dir, "summary.csv"))))[0]
    assert (int(row["clogged"]), int(row["set_aside"])) == (clogged, aside), (extra, row)
print("a partial study: the 49 rows past the missing replica 100 set aside (all rows with --all-rows)")
