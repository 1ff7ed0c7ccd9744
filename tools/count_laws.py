"""Laws of an avalanche size s = 0, 1, 2, ... (tools/mixture.py builds its models from them).

Each law is written over an unconstrained parameter vector t, whose first entry is the law's
location (the median and the mean rise with it when the rest is held):
    geometric          t = [log m]            P(s) = (1 - q) q^s, q = m / (1 + m), mean m,
                                              the mode at s = 0 (independent escape);
    lognormal          t = [mu, log sigma]    s = floor(X), log X normal (mu, sigma): the
                                              discretised lognormal, a mode away from zero;
    negative binomial  t = [log m, log r]     P(s) = C(s + r - 1, s) p^r (1 - p)^s,
                                              p = r / (r + m), mean m; a mode away from zero
                                              for r > 1, the geometric at r = 1.
Per law: logpmf(s, t), logsf(s, t) = log P(S >= s) (what a censored replica that let s grains
out says), mean(t), median(t) (interpolated: the x where the line through the points
(k, P(S < k)) of the integers k crosses 1/2; the discrete median is its integer part), sample,
and starting points for a fit.
"""
import math

import numpy as np
from scipy import special


def _log1mexp(x):
    """log(1 - exp(x)) for x <= 0."""
    x = np.minimum(x, 0.0)
    with np.errstate(divide="ignore"):
        return np.where(x > -0.693, np.log(-np.expm1(x)), np.log1p(-np.exp(x)))


def _interpolated_median(cdf_below, hint):
    """The median of a law given P(S < k) for integer arrays k (see the module text): the
    integers bracketing 1/2 found by doubling then bisection, then the line between them."""
    def below(k):
        return float(cdf_below(np.array([float(k)]))[0])
    hi = max(int(hint), 1)
    while below(hi) <= 0.5 and hi < 2**62:
        hi *= 2
    lo = 0  # below(lo) <= 0.5 < below(hi)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if below(mid) <= 0.5:
            lo = mid
        else:
            hi = mid
    f0, f1 = below(lo), below(hi)
    return float(lo + ((0.5 - f0) / (f1 - f0) if f1 > f0 else 0.0))


class Geometric:
    name = "geometric"
    n_params = 1

    @staticmethod
    def logpmf(s, t):
        log_q, log_1mq = -np.log1p(math.exp(-t[0])), -np.log1p(math.exp(t[0]))
        return s * log_q + log_1mq

    @staticmethod
    def logsf(s, t):
        return np.maximum(s, 0) * -np.log1p(math.exp(-t[0]))

    @staticmethod
    def mean(t):
        return math.exp(t[0])

    @staticmethod
    def median(t):
        m = math.exp(t[0])
        return _interpolated_median(lambda k: 1 - np.exp(Geometric.logsf(k, t)), m)

    @staticmethod
    def sample(rng, n, t):
        return rng.geometric(1 / (1 + math.exp(t[0])), n) - 1

    @staticmethod
    def starts(sizes):
        return [np.array([math.log(max(np.mean(sizes), 0.05))])]


class Lognormal:
    name = "lognormal"
    n_params = 2

    @staticmethod
    def _z(s, t):
        with np.errstate(divide="ignore"):
            return (np.log(np.asarray(s, dtype=float)) - t[0]) / math.exp(t[1])

    @staticmethod
    def logpmf(s, t):
        s = np.asarray(s, dtype=float)
        za, zb = Lognormal._z(s, t), Lognormal._z(s + 1, t)
        upper = za > 0  # both in the upper tail: difference of survivals, else of CDFs
        a = np.where(upper, special.log_ndtr(-za), special.log_ndtr(zb))
        b = np.where(upper, special.log_ndtr(-zb), special.log_ndtr(za))
        return a + _log1mexp(b - a)

    @staticmethod
    def logsf(s, t):
        s = np.asarray(s, dtype=float)
        return np.where(s <= 0, 0.0, special.log_ndtr(-Lognormal._z(np.maximum(s, 1), t)))

    @staticmethod
    def mean(t, terms=400):
        """E[floor X] = sum over k >= 1 of P(X >= k): the first `terms` summed, the rest by
        the midpoint integral E[(X - a)+] of the lognormal, a = terms + 1/2."""
        mu, sigma = t[0], math.exp(t[1])
        if mu + sigma**2 / 2 > 700:
            return math.inf
        k = np.arange(1, terms + 1)
        head = float(np.sum(special.ndtr(-(np.log(k) - mu) / sigma)))
        a = terms + 0.5
        tail = (math.exp(mu + sigma**2 / 2) * special.ndtr((mu + sigma**2 - math.log(a)) / sigma)
                - a * special.ndtr((mu - math.log(a)) / sigma))
        return head + max(tail, 0.0)

    @staticmethod
    def median(t):
        # P(S < k) = P(X < k) = Phi(z(k)): the crossing lies between floor(e^mu) and the next
        mu, sigma = t[0], math.exp(t[1])
        k0 = math.floor(math.exp(min(mu, 700)))
        f = [special.ndtr((math.log(k) - mu) / sigma) if k > 0 else 0.0 for k in (k0, k0 + 1)]
        return float(k0 + ((0.5 - f[0]) / (f[1] - f[0]) if f[1] > f[0] else 0.0))

    @staticmethod
    def sample(rng, n, t):
        return np.floor(np.exp(rng.normal(t[0], math.exp(t[1]), n))).astype(np.int64)

    @staticmethod
    def starts(sizes):
        logs = np.log(np.asarray(sizes, dtype=float) + 0.5)
        return [np.array([np.median(logs), math.log(max(np.std(logs), 0.1) * f)]) for f in (1.0, 0.5)]


class NegativeBinomial:
    name = "negative binomial"
    n_params = 2

    @staticmethod
    def _p(t):
        return 1 / (1 + math.exp(t[0] - t[1]))  # r / (r + m)

    LOG_R_MAX = 20.0  # beyond, gammaln(s + r) - gammaln(r) loses its digits; the law is Poisson there

    @staticmethod
    def logpmf(s, t):
        s = np.asarray(s, dtype=float)
        if t[1] > NegativeBinomial.LOG_R_MAX:
            return np.full(s.shape, -np.inf)
        r = math.exp(t[1])
        log_p, log_1mp = -np.logaddexp(0, t[0] - t[1]), -np.logaddexp(0, t[1] - t[0])
        return (special.gammaln(s + r) - special.gammaln(r) - special.gammaln(s + 1)
                + r * log_p + s * log_1mp)

    @staticmethod
    def logsf(s, t):
        s = np.asarray(s, dtype=float)
        if t[1] > NegativeBinomial.LOG_R_MAX:
            return np.full(s.shape, -np.inf)
        r, p = math.exp(t[1]), NegativeBinomial._p(t)
        with np.errstate(divide="ignore"):  # P(S >= c) = I_{1-p}(c, r)
            return np.where(s <= 0, 0.0, np.log(special.betainc(np.maximum(s, 1), r, 1 - p)))

    @staticmethod
    def mean(t):
        return math.exp(t[0])

    @staticmethod
    def median(t):
        return _interpolated_median(lambda k: 1 - np.exp(NegativeBinomial.logsf(k, t)), math.exp(t[0]))

    @staticmethod
    def sample(rng, n, t):
        return rng.negative_binomial(math.exp(t[1]), NegativeBinomial._p(t), n)

    @staticmethod
    def starts(sizes):
        m = max(float(np.mean(sizes)), 0.05)
        v = float(np.var(sizes))
        r = m**2 / (v - m) if v > m else 50.0
        return [np.array([math.log(m), math.log(min(max(r, 0.05), 1e4))]), np.array([math.log(m), math.log(3.0)])]


FAMILIES = (Geometric, Lognormal, NegativeBinomial)
BY_NAME = {f.name: f for f in FAMILIES}
