"""Models of one configuration's avalanche sizes, with censoring (docs/results.md, "Method").

A replica either clogs at start-up or becomes a sustained flow that leaves at the steady rate
until a much later clog. With probability w (the flows' share) it is a flow, geometric with
mean m2 (each grain escapes with the same probability); else a start-up clog, whose size
follows a start-up law f of tools/count_laws.py (the geometric, or a law with its mode away
from zero: the discretised lognormal or the negative binomial). A clogged replica of size s
has likelihood
    (1 - w) f(s) + w (1 - q2) q2^s,             q2 = m2 / (1 + m2),
a censored one that let c grains out before the time limit (or emptied the funnel) says only
s >= c:
    (1 - w) F(S >= c) + w q2^c.
The flows are the longer population: a start-up law whose mean exceeds m2 is not allowed. A
single population of any of the laws is the other kind of model.

select() fits every single law and every mixture by maximum likelihood, takes the best of each
kind by AIC, and tests the mixture against the single law by the likelihood ratio, its null
distribution from a parametric bootstrap under the fitted single law. profile() gives the
profile-likelihood interval of w, the start-up median and mean and the flows' mean, open-ended
where the likelihood does not bound it. gof() is a chi-square goodness of fit; sample() draws a
synthetic configuration; fit_laws() fits the flows' mean against D.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

import count_laws as cl

Z95 = 1.959964
CHI2_95 = 3.841459  # 2 delta log L of a 95 % profile interval (one parameter)


@dataclass
class Data:
    """A configuration's replicas, as distinct values with their counts."""
    clogged: np.ndarray
    clogged_count: np.ndarray
    censored: np.ndarray
    censored_count: np.ndarray
    n: int
    bound: int  # the fewest exits a censored replica had (the particles, without any)

    @property
    def sizes(self):
        return np.concatenate([np.repeat(self.clogged, self.clogged_count.astype(np.int64)),
                               np.repeat(self.censored, self.censored_count.astype(np.int64))])


def data(clogged, censored, bound=None):
    clogged = np.asarray(clogged, dtype=np.int64)
    censored = np.asarray(censored, dtype=np.int64)
    cu, cc = np.unique(clogged, return_counts=True)
    su, sc = np.unique(censored, return_counts=True)
    if bound is None:
        bound = int(censored.min()) if len(censored) else int(clogged.max(initial=0)) + 1
    return Data(cu.astype(float), cc.astype(float), su.astype(float), sc.astype(float),
                len(clogged) + len(censored), int(bound))


class Model:
    """A single law (t = the law's parameters) or a mixture with geometric flows
    (t = [logit w, the start-up law's parameters, log m2])."""

    def __init__(self, law, mixture):
        self.law, self.mixture = law, mixture
        self.n_params = law.n_params + (2 if mixture else 0)
        self.name = f"{law.name} start-up + geometric flows" if mixture else f"one {law.name}"
        self.location = 1 if mixture else 0  # the coordinate that moves the start-up law
        self.quantities = (("flow_share", "startup_median", "startup_mean", "flow_mean") if mixture
                           else ("startup_median", "startup_mean"))

    def split(self, t):
        """(w, the start-up law's t, m2); w = 0 and m2 = nan for a single law."""
        if not self.mixture:
            return 0.0, t, math.nan
        return 1 / (1 + math.exp(-t[0])), t[1:-1], math.exp(t[-1])

    def logs(self, t, s, censored):
        """log P(S = s) (or log P(S >= s) for censored replicas) per value s."""
        law_log = self.law.logsf if censored else self.law.logpmf
        if not self.mixture:
            return law_log(s, t)
        w, tl, _ = self.split(t)
        flow_log = cl.Geometric.logsf if censored else cl.Geometric.logpmf
        return np.logaddexp(math.log1p(-w) + law_log(s, tl), math.log(w) + flow_log(s, t[-1:]))

    def loglik(self, t, d):
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)) or np.any(np.abs(t) > 700):
            return -math.inf
        if self.mixture:
            w, tl, m2 = self.split(t)
            if not 0 < w < 1 or self.law.mean(tl) > m2:
                return -math.inf
        with np.errstate(all="ignore"):
            ll = (np.dot(d.clogged_count, self.logs(t, d.clogged, False))
                  + np.dot(d.censored_count, self.logs(t, d.censored, True)))
        return float(ll) if np.isfinite(ll) else -math.inf

    def quantity(self, t, name):
        w, tl, m2 = self.split(t)
        if name == "flow_share":
            return w
        if name == "flow_mean":
            return m2
        return self.law.median(tl) if name == "startup_median" else self.law.mean(tl)

    def sample(self, rng, n, t, bound):
        """n replicas, those with s >= bound censored there: (clogged sizes, censored exits)."""
        w, tl, m2 = self.split(t)
        s = self.law.sample(rng, n, tl)
        if self.mixture:
            flows = rng.random(n) < w
            s = np.where(flows, rng.geometric(1 / (1 + m2), n) - 1, s)
        return s[s < bound], np.full(int(np.sum(s >= bound)), int(bound), dtype=np.int64)

    def starts(self, d):
        sizes = d.sizes
        if not self.mixture:
            return self.law.starts(sizes)
        out = []
        for w0 in (0.1, 0.3, 0.6):
            cut = np.quantile(sizes, 1 - w0)
            low, high = sizes[sizes <= cut], sizes[sizes > cut]
            if len(low) < 2 or len(high) < 1:
                continue
            m2 = max(float(np.mean(high)) * 1.5, float(np.mean(low)) * 2 + 1)
            for tl in self.law.starts(low):
                out.append(np.concatenate([[math.log(w0 / (1 - w0))], tl, [math.log(m2)]]))
        return out


@dataclass
class Fit:
    model: Model
    t: np.ndarray
    loglik: float
    n: int

    @property
    def aic(self):
        return 2 * self.model.n_params - 2 * self.loglik

    @property
    def bic(self):
        return self.model.n_params * math.log(max(self.n, 2)) - 2 * self.loglik

    def value(self, name):
        return self.model.quantity(self.t, name)


def _minimize(f, t0, tight=True):
    opts = dict(xatol=1e-6, fatol=1e-8, maxiter=4000) if tight else dict(xatol=1e-4, fatol=1e-6, maxiter=1500)
    r = optimize.minimize(f, t0, method="Nelder-Mead", options=opts)
    return r.x, r.fun


def fit(model, d, starts=None):
    """The maximum-likelihood fit from each start (the model's own by default); the best."""
    def nll(t):
        return -model.loglik(t, d)
    best = None
    for t0 in (starts if starts is not None else model.starts(d)):
        if not np.isfinite(nll(t0)):
            continue
        t, f = _minimize(nll, np.asarray(t0, dtype=float), tight=False)
        if best is None or f < best[1]:
            best = (t, f)
    if best is None:
        return None
    t, f = _minimize(nll, best[0])
    t, f = _minimize(nll, t)  # a restart: Nelder-Mead stalls on the ridges of a mixture
    return Fit(model, t, -f, d.n)


def fit_all(d, families=cl.FAMILIES):
    """Every single law and every mixture, each fitted: (singles, mixtures), lists of Fit."""
    singles = [fit(Model(f, False), d) for f in families]
    mixtures = [fit(Model(f, True), d) for f in families] if len(d.clogged) >= 4 else []
    return [f for f in singles if f], [f for f in mixtures if f]


def lr_bootstrap(single, mixture, d, n_boot, rng):
    """The likelihood ratio of the mixture against the single law and its p under a parametric
    bootstrap: configurations drawn from the fitted single law (censored at d.bound), both
    models refitted to each. p = (1 + draws at or above the observed) / (1 + draws)."""
    lr = max(2 * (mixture.loglik - single.loglik), 0.0)
    if n_boot <= 0:
        return lr, math.nan
    above = 0
    for _ in range(n_boot):
        clogged, censored = single.model.sample(rng, d.n, single.t, d.bound)
        db = data(clogged, censored, d.bound)
        s = fit(single.model, db, [single.t])
        m = fit(mixture.model, db, [mixture.t] + mixture.model.starts(db)[:1])
        if s is None:
            continue
        lr_b = max(2 * ((m.loglik if m else -math.inf) - s.loglik), 0.0)
        above += lr_b >= lr - 1e-9
    return lr, (1 + above) / (1 + n_boot)


def select(clogged, censored, bound=None, n_boot=99, rng=None, level=0.05):
    """The model of a configuration: the best single law and the best mixture by AIC, and the
    mixture if the likelihood-ratio test rejects the single law at `level`, p <= level (an exact
    Monte Carlo test where level (n_boot + 1) is a whole number, e.g. 19 or 99 draws; n_boot = 0:
    by AIC alone). A dict: data, singles, mixtures, single, mixture, lr, lr_p, chosen."""
    d = data(clogged, censored, bound)
    singles, mixtures = fit_all(d)
    single = min(singles, key=lambda f: f.aic)
    mixture = min(mixtures, key=lambda f: f.aic) if mixtures else None
    out = dict(data=d, singles=singles, mixtures=mixtures, single=single, mixture=mixture,
               lr=math.nan, lr_p=math.nan, chosen=single)
    if mixture is None:
        return out
    rng = rng if rng is not None else np.random.default_rng(0)
    out["lr"], out["lr_p"] = lr_bootstrap(single, mixture, d, n_boot, rng)
    if (out["lr_p"] <= level) if n_boot > 0 else (mixture.aic < single.aic):
        out["chosen"] = mixture
    return out


def profile(f, d, name, chi2=CHI2_95):
    """The profile-likelihood interval of quantity `name` of the fit f: (low, high), where
    low = 0 / high = inf mean the likelihood does not bound that side (a share's interval may
    end at 0 or 1)."""
    model, t_hat = f.model, f.t
    value = f.value(name)
    share = name == "flow_share"
    if share:
        fixed, u_hat, limits = 0, math.log(value / (1 - value)), (-14.0, 14.0)
    else:  # a mean or a median; an estimate past 1e4 x the bound is the open end itself
        fixed = model.n_params - 1 if name == "flow_mean" else model.location
        limits = (math.log(1e-3), math.log(1e4 * max(d.bound, 1)))
        u_hat = min(math.log(max(value, 1e-3)), limits[1])
    free = [k for k in range(model.n_params) if k != fixed]
    derived = name in ("startup_median", "startup_mean")

    def build(x, u, loc_guess):
        t = np.empty(model.n_params)
        t[free] = x
        if not derived:
            t[fixed] = u
            return t
        target = math.exp(u)

        def gap(loc):
            t[fixed] = loc
            return model.quantity(t, name) - target
        lo, hi, step = loc_guess - 0.25, loc_guess + 0.25, 0.25
        while gap(lo) > 0 and step < 64:
            lo -= step
            step *= 2
        while gap(hi) < 0 and step < 64:
            hi += step
            step *= 2
        if gap(lo) > 0 or gap(hi) < 0:
            return None
        t[fixed] = optimize.brentq(gap, lo, hi, xtol=1e-7)
        return t

    state = dict(x=t_hat[free], loc=t_hat[fixed])
    if not share and not derived:
        t_hat = t_hat.copy()
        t_hat[fixed] = min(t_hat[fixed], u_hat)

    def profile_ll(u):
        def nll(x):
            t = build(x, u, state["loc"])
            return math.inf if t is None else -model.loglik(t, d)
        x, fval = _minimize(nll, state["x"], tight=False) if len(free) else (state["x"], nll(state["x"]))
        if np.isfinite(fval):
            state["x"] = x
            t = build(x, u, state["loc"])
            state["loc"] = t[fixed] if t is not None else state["loc"]
        return -fval

    ll_hat = f.loglik
    ends = []
    for direction in (-1, 1):
        state.update(x=t_hat[free].copy(), loc=t_hat[fixed])
        u_prev, step, end = u_hat, 0.1, None
        while True:
            u = min(max(u_prev + direction * step, limits[0]), limits[1])
            dev = 2 * (ll_hat - profile_ll(u))
            if dev > chi2:  # bisection: the inner fits' noise may break a bracketing root finder
                inside, outside = u_prev, u
                for _ in range(14):
                    mid = (inside + outside) / 2
                    if 2 * (ll_hat - profile_ll(mid)) > chi2:
                        outside = mid
                    else:
                        inside = mid
                end = (inside + outside) / 2
                break
            if u in limits:
                break
            u_prev, step = u, step * 1.6
        if end is None:
            ends.append((0.0 if direction < 0 else 1.0) if share else (0.0 if direction < 0 else math.inf))
        else:
            ends.append(1 / (1 + math.exp(-end)) if share else math.exp(end))
    return ends[0], ends[1]


def gof(f, d, bins=8):
    """Chi-square goodness of fit of the fit f: every replica counted as clogged at s (s below
    the censoring bound, in `bins` bins of about equal model probability) or as reaching the
    bound (its own bin). (chi2, degrees of freedom, p); p = nan with too few degrees of freedom."""
    model, t, bound, n = f.model, f.t, d.bound, d.n
    sizes_clogged = np.repeat(d.clogged, d.clogged_count.astype(np.int64))
    reached = int(np.sum(sizes_clogged >= bound) + d.censored_count.sum())
    below = sizes_clogged[sizes_clogged < bound]

    def sf(s):
        return float(np.exp(model.logs(t, np.array([float(s)]), True))[0])
    cdf_at_bound = 1 - sf(bound)
    bins = int(max(2, min(bins, n * cdf_at_bound // 5)))
    grid = np.arange(0, int(bound))
    cdf = np.cumsum(np.exp(model.logs(t, grid.astype(float), False)))
    edges = [0]
    for j in range(1, bins):
        e = int(np.searchsorted(cdf, cdf_at_bound * j / bins)) + 1
        if edges[-1] < e < bound:
            edges.append(e)
    edges.append(int(bound))
    observed = [int(np.sum((below >= lo) & (below < hi))) for lo, hi in zip(edges[:-1], edges[1:])] + [reached]
    expected = [n * (sf(lo) - sf(hi)) for lo, hi in zip(edges[:-1], edges[1:])] + [n * sf(bound)]
    observed, expected = np.array(observed, float), np.array(expected, float)
    keep = expected > 0
    chi2 = float(np.sum((observed[keep] - expected[keep]) ** 2 / expected[keep]))
    dof = int(keep.sum()) - 1 - model.n_params
    return chi2, dof, (float(stats.chi2.sf(chi2, dof)) if dof > 0 else math.nan)


def sizing(estimate, lo, hi, n, target):
    """Replicas needed for the interval's half width to be `target` of the estimate, from its
    present half width (which shrinks as 1/sqrt(n)); nan where the interval is open."""
    if not (np.isfinite(lo) and np.isfinite(hi) and lo > 0 and estimate > 0 and n > 0):
        return math.nan
    half = (hi - lo) / 2 / estimate
    return int(math.ceil(n * (half / target) ** 2))


def startup_responsibility(f, s):
    """P(start-up clog | clogged at s) under the fit f (1 for a single law)."""
    s = np.asarray(s, dtype=float)
    if not f.model.mixture:
        return np.ones(len(s))
    w, tl, _ = f.model.split(f.t)
    startup = math.log1p(-w) + f.model.law.logpmf(s, tl)
    return np.exp(startup - f.model.logs(f.t, s, False))
