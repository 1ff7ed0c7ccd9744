"""The two-population model of avalanche sizes (docs/results.md, "Method").

A replica's avalanche is one of two kinds: with probability w a start-up clog, in which each
grain escapes with probability q1 before the first failure (geometric, mean m1 = q1/(1 - q1)),
else a sustained flow with q2 and mean m2 > m1. A clogged replica of size s has likelihood
    w (1 - q1) q1^s + (1 - w) (1 - q2) q2^s,
a censored one that let c grains out before the time limit (or emptied the funnel) says only
s >= c:
    w q1^c + (1 - w) q2^c.
The one-population model (independent escape, clogging_analysis.censored_mean) is w = 1.

fit_one / fit_two give maximum-likelihood fits with Wald intervals (observed information, on
log m and logit w); compare() gives the likelihood-ratio and BIC verdict; gof() a chi-square
goodness of fit over bins of the fitted model, the censored replicas in a bin of their own;
sample a draw from either model with censoring (the tests' synthetic studies).
"""
import math

import numpy as np
from scipy import optimize, stats

Z95 = 1.959964


def _log_geometric(s, m):
    """log P(S = s) and log P(S >= s) of the geometric law of mean m."""
    log_q, log_1mq = -math.log1p(1 / m), -math.log1p(m)  # q = m / (1 + m), stable for any m > 0
    return s * log_q + log_1mq, s * log_q


def loglik_one(m, clogged, censored):
    if m <= 0:
        return -math.inf if len(censored) and np.any(censored > 0) else 0.0
    lp, _ = _log_geometric(clogged, m)
    _, ls = _log_geometric(censored, m)
    return float(np.sum(lp) + np.sum(ls))


def _component_logs(params, clogged, censored):
    """Per replica, log of each population's term (weight included): arrays (n, 2)."""
    w, m1, m2 = params
    out = []
    for s, cens in ((clogged, False), (censored, True)):
        cols = []
        for weight, m in ((w, m1), (1 - w, m2)):
            lp, ls = _log_geometric(s.astype(float), m)
            cols.append(math.log(weight) + (ls if cens else lp))
        out.append(np.column_stack(cols) if len(s) else np.zeros((0, 2)))
    return out


def loglik_two(params, clogged, censored):
    w, m1, m2 = params
    if not (0 < w < 1 and m1 > 0 and m2 > 0):
        return -math.inf
    return float(sum(np.sum(np.logaddexp(a[:, 0], a[:, 1])) for a in _component_logs(params, clogged, censored)))


def _wald(value, se_transformed, transform):
    """An interval of `value` from the standard error of its transformed form."""
    if transform == "log":
        t = math.log(value)
        return math.exp(t - Z95 * se_transformed), math.exp(t + Z95 * se_transformed)
    t = math.log(value / (1 - value))
    lo, hi = (min(max(x, -700.0), 700.0) for x in (t - Z95 * se_transformed, t + Z95 * se_transformed))
    return 1 / (1 + math.exp(-lo)), 1 / (1 + math.exp(-hi))


def fit_one(clogged, censored):
    """Independent escape: {m, m_lo, m_hi, loglik}; m = every escape over the clogs."""
    clogged = np.asarray(clogged, dtype=np.int64)
    censored = np.asarray(censored, dtype=np.int64)
    n = len(clogged)
    escapes = float(clogged.sum() + censored.sum())
    if n == 0:
        return dict(m=math.inf, m_lo=math.nan, m_hi=math.inf, loglik=0.0, n=0)
    m = escapes / n
    if m == 0:
        return dict(m=0.0, m_lo=0.0, m_hi=0.0, loglik=0.0, n=n)
    # Fisher information of log m: n (1 + m)^-1 m ... from I(q) = E/q^2 + n/(1-q)^2
    q = m / (1 + m)
    info_q = escapes / q**2 + n / (1 - q) ** 2
    se_log_m = (1 / (1 - q) ** 2 / math.sqrt(info_q)) / m
    lo, hi = _wald(m, se_log_m, "log")
    return dict(m=m, m_lo=lo, m_hi=hi, loglik=loglik_one(m, clogged, censored), n=n)


def _em(clogged, censored, start, iterations=400, tol=1e-9):
    """EM for the mixture from `start` = (w, m1, m2)."""
    w, m1, m2 = start
    esc = np.concatenate([clogged, censored]).astype(float)
    fail = np.concatenate([np.ones(len(clogged)), np.zeros(len(censored))])
    last = -math.inf
    for _ in range(iterations):
        a, b = _component_logs((w, m1, m2), clogged, censored)
        logs = np.vstack([a, b])
        norm = np.logaddexp(logs[:, 0], logs[:, 1])
        r = np.exp(logs[:, 0] - norm)  # responsibility of the start-up population
        ll = float(norm.sum())
        w = min(max(r.mean(), 1e-9), 1 - 1e-9)
        f1, f2 = np.sum(r * fail), np.sum((1 - r) * fail)
        e1, e2 = np.sum(r * esc), np.sum((1 - r) * esc)
        m1 = max(e1 / max(f1, 1e-12), 1e-9)
        m2 = max(e2 / max(f2, 1e-12), 1e-9)
        if ll - last < tol * max(1.0, abs(ll)):
            break
        last = ll
    if m1 > m2:  # name the populations: start-up is the short one
        w, m1, m2 = 1 - w, m2, m1
    return (w, m1, m2), loglik_two((w, m1, m2), clogged, censored)


def fit_two(clogged, censored, intervals=True):
    """The two-population fit: {w, m1, m2, their _lo/_hi (with `intervals`), loglik,
    responsibilities of the clogged replicas (start-up)}; None with fewer than 4 clogs."""
    clogged = np.asarray(clogged, dtype=np.int64)
    censored = np.asarray(censored, dtype=np.int64)
    if len(clogged) < 4:
        return None
    allsizes = np.concatenate([clogged, censored]).astype(float)
    med = max(np.median(allsizes), 1.0)
    best = None
    for w0 in (0.2, 0.5, 0.8):
        for r0 in (5.0, 20.0, 100.0):
            start = (w0, max(med / r0, 0.5), max(allsizes.max(), med * r0))
            params, ll = _em(clogged, censored, start)
            if best is None or ll > best[1]:
                best = (params, ll)
    # EM is slow where the populations overlap: polish its answer on (logit w, log m1, log m2)
    def nll(t):
        t = np.clip(t, -700, 700)
        return -loglik_two((1 / (1 + math.exp(-t[0])), math.exp(t[1]), math.exp(t[2])), clogged, censored)
    (w, m1, m2), ll = best
    w = min(max(w, 1e-9), 1 - 1e-9)
    t0 = np.array([math.log(w / (1 - w)), math.log(m1), math.log(m2)])
    res = optimize.minimize(nll, t0, method="Nelder-Mead", options=dict(xatol=1e-8, fatol=1e-10, maxiter=4000))
    if res.fun < -ll:
        t0 = res.x
        w, m1, m2 = 1 / (1 + math.exp(-t0[0])), math.exp(t0[1]), math.exp(t0[2])
        ll = -res.fun
    if m1 > m2:
        w, m1, m2 = 1 - w, m2, m1
        t0 = np.array([-t0[0], t0[2], t0[1]])
    out = dict(w=w, m1=m1, m2=m2, loglik=ll)
    if not intervals:
        return out
    # Wald intervals from the observed information on (logit w, log m1, log m2)
    se = _hessian_se(nll, t0)
    for name, value, k, kind in (("w", w, 0, "logit"), ("m1", m1, 1, "log"), ("m2", m2, 2, "log")):
        if np.isfinite(se[k]):
            out[name + "_lo"], out[name + "_hi"] = _wald(value, se[k], kind)
        else:
            out[name + "_lo"], out[name + "_hi"] = math.nan, math.nan
    bound = float(np.max(allsizes)) if len(allsizes) else 1.0
    if m2 > 1e3 * bound:  # no sustained flow clogged: the mean is unbounded above
        out["m2"], out["m2_hi"] = math.inf, math.inf
        out["m2_lo"] = _profile_lower_m2(clogged, censored, ll, w, m1, bound)
    a, _ = _component_logs((w, min(m1, 1e300), min(m2, 1e300)), clogged, np.zeros(0, dtype=np.int64))
    out["startup_responsibility"] = np.exp(a[:, 0] - np.logaddexp(a[:, 0], a[:, 1])) if len(a) else np.zeros(0)
    return out


def _profile_lower_m2(clogged, censored, ll_max, w, m1, bound):
    """The 95 % lower bound of m2 (profile likelihood, 2 delta log L = 3.84) when its
    estimate runs off to infinity (every sustained flow censored)."""
    def profile(log_m2):
        m2 = math.exp(log_m2)

        def nll(t):  # (logit w, logit m1 / m2): the start-up population stays the shorter
            t = np.clip(t, -700, 700)
            return -loglik_two((1 / (1 + math.exp(-t[0])), m2 / (1 + math.exp(-t[1])), m2), clogged, censored)
        ratio = min(max(m1 / m2, 1e-12), 1 - 1e-12)
        r = optimize.minimize(nll, [math.log(w / (1 - w)), math.log(ratio / (1 - ratio))], method="Nelder-Mead")
        return -r.fun - (ll_max - 1.92)
    lo, hi = math.log(max(m1, 1e-3)), math.log(1e3 * bound)
    if profile(lo) > 0:
        return math.exp(lo)
    return math.exp(optimize.brentq(profile, lo, hi, xtol=1e-4))


def _hessian_se(f, x, h=1e-4):
    """Standard errors from the inverse of a central-difference Hessian of f at x."""
    n = len(x)
    H = np.zeros((n, n))
    f0 = f(x)
    for i in range(n):
        for j in range(i, n):
            ei, ej = np.eye(n)[i] * h, np.eye(n)[j] * h
            if i == j:
                H[i, i] = (f(x + ei) - 2 * f0 + f(x - ei)) / h**2
            else:
                H[i, j] = H[j, i] = (f(x + ei + ej) - f(x + ei - ej) - f(x - ei + ej) + f(x - ei - ej)) / (4 * h**2)
    try:
        cov = np.linalg.inv(H)
    except np.linalg.LinAlgError:
        return np.full(n, math.nan)
    d = np.diag(cov)
    return np.where(d > 0, np.sqrt(np.abs(d)), math.nan)


def compare(one, two, n):
    """Likelihood ratio (its chi-square p with 2 degrees of freedom, approximate at the
    boundary w = 1), BIC difference and the verdict ("one" or "two", by BIC)."""
    if two is None:
        return dict(lr=math.nan, lr_p=math.nan, delta_bic=math.nan, model="one")
    lr = max(2 * (two["loglik"] - one["loglik"]), 0.0)
    delta_bic = lr - 2 * math.log(max(n, 2))  # > 0: the two populations win
    return dict(lr=lr, lr_p=float(stats.chi2.sf(lr, 2)), delta_bic=delta_bic,
                model="two" if delta_bic > 0 else "one")


def model_pmf(params, s):
    """P(S = s) of the model: params (w, m1, m2), or (m,) for one population."""
    s = np.asarray(s, dtype=float)
    if len(params) == 1:
        return np.exp(_log_geometric(s, params[0])[0])
    w, m1, m2 = params
    return w * np.exp(_log_geometric(s, m1)[0]) + (1 - w) * np.exp(_log_geometric(s, m2)[0])


def model_survival(params, s):
    """P(S >= s)."""
    s = np.asarray(s, dtype=float)
    if len(params) == 1:
        return np.exp(_log_geometric(s, params[0])[1])
    w, m1, m2 = params
    return w * np.exp(_log_geometric(s, m1)[1]) + (1 - w) * np.exp(_log_geometric(s, m2)[1])


def gof(params, clogged, censored, bound, bins=8, n_params=None):
    """Chi-square goodness of fit: every replica counted as clogged at s (s < bound, in `bins`
    bins of equal model probability) or as reaching the censoring bound (its own bin).
    Returns (chi2, degrees of freedom, p); p = nan with too few degrees of freedom."""
    clogged = np.asarray(clogged, dtype=np.int64)
    censored = np.asarray(censored, dtype=np.int64)
    n = len(clogged) + len(censored)
    k = n_params if n_params is not None else len(params)
    reached = int(np.sum(clogged >= bound) + len(censored))
    below = clogged[clogged < bound]
    cdf_at_bound = 1 - model_survival(params, bound)
    # bin edges: model quantiles below the bound, each with about expected >= 5
    bins = int(max(2, min(bins, n * cdf_at_bound // 5)))
    s_grid = np.arange(0, int(bound))
    cdf = np.cumsum(model_pmf(params, s_grid))
    edges = [0]
    for j in range(1, bins):
        e = int(np.searchsorted(cdf, cdf_at_bound * j / bins)) + 1
        if e > edges[-1] and e < bound:
            edges.append(e)
    edges.append(int(bound))
    observed, expected = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        observed.append(int(np.sum((below >= lo) & (below < hi))))
        expected.append(n * (model_survival(params, lo) - model_survival(params, hi)))
    observed.append(reached)
    expected.append(n * model_survival(params, bound))
    observed, expected = np.array(observed, float), np.array(expected, float)
    keep = expected > 0
    chi2 = float(np.sum((observed[keep] - expected[keep]) ** 2 / expected[keep]))
    dof = int(keep.sum()) - 1 - k
    return chi2, dof, (float(stats.chi2.sf(chi2, dof)) if dof > 0 else math.nan)


def sample(rng, n, params, bound):
    """n replicas of the model, censored at `bound`: (clogged sizes, censored exits)."""
    if len(params) == 1:
        means = np.full(n, params[0])
    else:
        w, m1, m2 = params
        means = np.where(rng.random(n) < w, m1, m2)
    s = rng.geometric(1 / (1 + means)) - 1
    return s[s < bound], np.full(int(np.sum(s >= bound)), int(bound), dtype=np.int64)


def sizing(estimate, lo, hi, n, target):
    """Replicas needed for the interval's half width to be `target` of the estimate, from its
    present half width (which shrinks as 1/sqrt(n))."""
    if not (np.isfinite(lo) and np.isfinite(hi) and estimate > 0 and n > 0):
        return math.nan
    half = (hi - lo) / 2 / estimate
    return int(math.ceil(n * (half / target) ** 2))


def power_law(D, A, Dc, gamma):
    return A * np.power(np.maximum(Dc - D, 1e-12), -gamma)


def stretched_exponential(D, a, b):
    """<s> = exp(a D^b): grows without a critical size."""
    return np.exp(a * np.power(D, b))


def fit_laws(D, value, error, start=None):
    """Weighted least squares of the power law (diverging at Dc) and of exp(a D^b) (not
    diverging) to value(D): per law its parameters, chi2 and AIC, and the Akaike weight of
    the power law. `start` (an earlier result) starts each law there instead of on a grid."""
    D, value, error = (np.asarray(v, dtype=float) for v in (D, value, error))
    keep = np.isfinite(value)
    D, value, error = D[keep], value[keep], error[keep]
    out = {"points": int(keep.sum())}
    if len(D) < 3:
        return out
    sigma = np.where(np.isfinite(error) & (error > 0), error, np.maximum(value, 1) * 0.1)
    best = None
    span = max(D.max() - D.min(), 0.5)
    grid = [(value[0] * (dc0 - D[0]) ** g0, dc0, g0)
            for dc0 in D.max() + span * np.array([0.05, 0.2, 0.5, 1.0, 2.0, 5.0]) for g0 in (0.5, 1.0, 2.0, 4.0, 7.0)]
    if start and "power" in start:
        grid = [(start["power"]["A"], max(start["power"]["Dc"], D.max() + 1e-6), start["power"]["gamma"])]
    for a0, dc0, g0 in grid:
        try:
            p, _ = optimize.curve_fit(power_law, D, value, p0=(a0, dc0, g0), sigma=sigma, absolute_sigma=True,
                                      maxfev=20000, bounds=([0, D.max() + 1e-9, 0.01], [np.inf, np.inf, 30]))
        except (RuntimeError, ValueError):
            continue
        chi2 = float(np.sum(((power_law(D, *p) - value) / sigma) ** 2))
        if best is None or chi2 < best[1]:
            best = (p, chi2)
    if best is not None:
        out["power"] = dict(A=best[0][0], Dc=best[0][1], gamma=best[0][2], chi2=best[1], aic=best[1] + 6)
    best = None
    grid = [(math.log(max(value[0], 1.01)) / D[0] ** b0, b0) for b0 in (0.5, 1, 2, 3, 4)]
    if start and "exp" in start:
        grid = [(start["exp"]["a"], start["exp"]["b"])]
    for a0, b0 in grid:
        try:
            p, _ = optimize.curve_fit(stretched_exponential, D, value, p0=(a0, b0), sigma=sigma,
                                      absolute_sigma=True, maxfev=20000)
        except (RuntimeError, ValueError, OverflowError):
            continue
        chi2 = float(np.sum(((stretched_exponential(D, *p) - value) / sigma) ** 2))
        if best is None or chi2 < best[1]:
            best = (p, chi2)
    if best is not None:
        out["exp"] = dict(a=best[0][0], b=best[0][1], chi2=best[1], aic=best[1] + 4)
    if "power" in out and "exp" in out:
        d = out["power"]["aic"] - out["exp"]["aic"]
        out["power_weight"] = 1 / (1 + math.exp(min(d / 2, 700)))
    return out
