"""What diverges: the sustained flows' mean against the orifice size D (docs/results.md).

Two laws are fitted to log <s>(D), each point weighted by its 95 % interval on the log scale
(sigma = (log high - log low) / 3.92; points whose interval is open are left out):
    power law      <s> = A (Dc - D)^-gamma   diverges at the critical size Dc;
    exp(a D^b)                               grows without bound but never diverges.
For fixed (Dc, gamma), resp. b, the remaining amplitude is linear on the log scale and solved
in closed form. Dc and gamma get profile intervals (chi-square rise 3.84 with the other
parameters refitted); an end the data do not reach is open (Dc up to Dmax + 1000 d, gamma in
[0.01, 50]). The AIC of both laws and the power law's Akaike weight say which the data prefer.
"""
import math

import numpy as np
from scipy import optimize

CHI2_95 = 3.841459
Z95 = 1.959964
GAMMA_RANGE = (0.01, 50.0)
DC_REACH = 1000.0  # [d] beyond the largest orifice: farther is "not bounded above"


def power_law(D, A, Dc, gamma):
    return A * np.power(np.maximum(Dc - D, 1e-12), -gamma)


def stretched_exponential(D, a, b):
    return np.exp(a * np.power(D, b))


def _points(D, value, lo, hi):
    D, value, lo, hi = (np.asarray(v, dtype=float) for v in (D, value, lo, hi))
    keep = np.isfinite(value) & np.isfinite(lo) & np.isfinite(hi) & (lo > 0) & (value > 0)
    y = np.log(value[keep])
    sigma = np.maximum((np.log(hi[keep]) - np.log(lo[keep])) / (2 * Z95), 1e-6)
    return D[keep], y, sigma


def _power_chi2(D, y, sigma, Dc, gamma):
    """chi2 and log A of the power law at fixed (Dc, gamma)."""
    x = -gamma * np.log(Dc - D)
    wgt = 1 / sigma**2
    log_a = float(np.sum(wgt * (y - x)) / np.sum(wgt))
    return float(np.sum(wgt * (y - x - log_a) ** 2)), log_a


def _best_gamma(D, y, sigma, Dc):
    r = optimize.minimize_scalar(lambda lg: _power_chi2(D, y, sigma, Dc, math.exp(lg))[0],
                                 bounds=tuple(math.log(g) for g in GAMMA_RANGE), method="bounded",
                                 options=dict(xatol=1e-6))
    return r.fun, math.exp(r.x)


def _best_dc(D, y, sigma, gamma):
    dmax = D.max()
    r = optimize.minimize_scalar(lambda lo: _power_chi2(D, y, sigma, dmax + math.exp(lo), gamma)[0],
                                 bounds=(math.log(1e-4), math.log(DC_REACH)), method="bounded",
                                 options=dict(xatol=1e-6))
    return r.fun, dmax + math.exp(r.x)


def _profile_ends(chi2_at, u_best, u_limits, chi2_min):
    """Where chi2_at(u) - chi2_min crosses 3.84 either side of u_best, or None (open)."""
    ends = []
    for limit in u_limits:
        grid = np.linspace(u_best, limit, 60)
        rise = np.array([chi2_at(u) - chi2_min for u in grid])
        above = np.nonzero(rise > CHI2_95)[0]
        if len(above) == 0:
            ends.append(None)
            continue
        j = above[0]
        ends.append(optimize.brentq(lambda u: chi2_at(u) - chi2_min - CHI2_95, grid[j - 1], grid[j], xtol=1e-6))
    return ends


def fit_laws(D, value, lo, hi):
    """Both laws fitted to value(D) with 95 % intervals [lo, hi]: {"points", "power": {A, Dc,
    Dc_lo, Dc_hi, gamma, gamma_lo, gamma_hi, chi2, aic}, "exp": {a, b, chi2, aic},
    "power_weight"}; an open end of an interval is nan."""
    D, y, sigma = _points(D, value, lo, hi)
    out = {"points": len(D)}
    if len(D) < 3:
        return out
    dmax = D.max()
    best = min((_best_gamma(D, y, sigma, dmax + off) + (dmax + off,)
                for off in np.geomspace(1e-3, DC_REACH, 60)), key=lambda r: r[0])
    chi2, gamma, Dc = best
    chi2, gamma = _best_gamma(D, y, sigma, Dc)
    chi2_d, Dc = _best_dc(D, y, sigma, gamma)
    if chi2_d < chi2:
        chi2 = chi2_d
    log_a = _power_chi2(D, y, sigma, Dc, gamma)[1]
    p = dict(A=math.exp(log_a), Dc=Dc, gamma=gamma, chi2=chi2, aic=chi2 + 6)
    u_dc = math.log(Dc - dmax)
    lo_u, hi_u = _profile_ends(lambda u: _best_gamma(D, y, sigma, dmax + math.exp(u))[0], u_dc,
                               (math.log(1e-4), math.log(DC_REACH)), chi2)
    p["Dc_lo"] = dmax + math.exp(lo_u) if lo_u is not None else math.nan
    p["Dc_hi"] = dmax + math.exp(hi_u) if hi_u is not None else math.nan
    lo_g, hi_g = _profile_ends(lambda u: _best_dc(D, y, sigma, math.exp(u))[0], math.log(gamma),
                               tuple(math.log(g) for g in GAMMA_RANGE), chi2)
    p["gamma_lo"] = math.exp(lo_g) if lo_g is not None else math.nan
    p["gamma_hi"] = math.exp(hi_g) if hi_g is not None else math.nan
    out["power"] = p

    def exp_chi2(b):
        x = np.power(D, b)
        wgt = 1 / sigma**2
        a = float(np.sum(wgt * x * y) / np.sum(wgt * x * x))
        return float(np.sum(wgt * (y - a * x) ** 2)), a
    r = optimize.minimize_scalar(lambda b: exp_chi2(b)[0], bounds=(0.01, 20.0), method="bounded")
    c2, a = exp_chi2(r.x)
    out["exp"] = dict(a=a, b=float(r.x), chi2=c2, aic=c2 + 4)
    d = out["power"]["aic"] - out["exp"]["aic"]
    out["power_weight"] = 1 / (1 + math.exp(min(d / 2, 700)))
    return out
