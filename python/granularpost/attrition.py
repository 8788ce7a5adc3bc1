"""Bulk attrition as diffusion in size space (SPEC section 6, eqs. (15)-(17);
doc/physics.md "Bulk attrition as diffusion in size space"): the series to
a stated precision, a finite-difference solution of eq. (15), and the fit
of the attrition diffusivity D to a measured W'(t), compared with Gwyn's
W' = K t^m fitted to the same data.

Notation (SPEC): x = d/d0 the size over the initial size (dimensionless,
0 <= x <= 1), W(x, t) the weight fraction below size x, W'(t) the weight
fraction attrited, D the attrition diffusivity in 1/s (x is
dimensionless, so D is a rate), t in s. Everything depends on t and D
through tau = D t only; the functions take t [s] and D [1/s].

Series (number of terms chosen per point for an absolute precision eps,
default 1e-12; each form is summed until a bound of its tail is <= eps):

* eq. (17) is summed as W' = 1/2 - (4/pi^2) sum_{n odd} exp(-(n pi)^2 tau)/n^2
  (the constant part is (4/pi^2)(pi^2/8) = 1/2 exactly; summed term by
  term it converges like 1/N). Tail after the odd n < m: with
  n^2 >= m^2 + 2m(n - m) it is <= (4/pi^2) e^{-m^2 pi^2 tau} / (m^2 (1 - e^{-4 m pi^2 tau})).
* Its complementary (image) form, from Poisson summation of the same
  series: W' = 2 sqrt(tau) [1/sqrt(pi) + 2 sum_{j>=1} (-1)^j ierfc(j / (2 sqrt(tau)))],
  ierfc(z) = e^{-z^2}/sqrt(pi) - z erfc(z). Its first term is the
  short-time law 2 sqrt(D t / pi); the series alternates with decreasing
  terms, so the tail after j = J is <= 4 sqrt(tau/pi) e^{-(J+1)^2/(4 tau)}.
* eq. (16) is summed as W = x + (2/pi) sum_n ((-1)^n/n) e^{-(n pi)^2 tau} sin(n pi x):
  the "-1" part of (16) is the sine series of x, summed in closed form
  (term by term it converges like 1/N and gives W(1, t) = 0 instead of the
  boundary value 1, since every sin(n pi) = 0). Tail after n < m:
  <= (2/pi) e^{-m^2 pi^2 tau} / (m (1 - e^{-2 m pi^2 tau})).
  Image form: W = sum_{k>=0} [erfc((2k+1-x)/(2 sqrt tau)) - erfc((2k+1+x)/(2 sqrt tau))],
  tail after k < K <= erfc(K/sqrt(tau)) <= e^{-K^2/tau} (terms positive,
  disjoint intervals of erfc).

Per point the form with fewer terms is used: the Fourier form for large
tau (at eps = 1e-12: one term from tau = 0.28, none, W' = 1/2, from 2.7),
the image form below tau = 0.083 (the short-time law alone below 0.0095),
where the Fourier form would need sqrt(ln(1/eps)/tau)/pi terms; W' never
takes more than 3 terms at eps = 1e-12. Round-off adds about 1e-16 per
term, so eps below 1e-15 is refused. The Jacobian dW'/d ln D is summed
with the same terms (its tails are bounded by the same exponentials, to
about 1e2 eps).

Fits (unweighted least squares on W', every point the same weight):

* fit_diffusion: D by minimising S(ln D) = sum (W_i - W'(t_i; D))^2; ln D
  because D can be anything from 1e-9 to 1e4 1/s: a grid on ln D around
  the median of the pointwise inversions brackets the minimum, golden
  section narrows it, Gauss-Newton with the analytic dW'/d ln D finishes.
  95 % interval ("ci", the one printed first): linearised on ln D,
  ln D +- t_{0.975, n-1} s / sqrt(sum J_i^2), s^2 = S/(n-1), J_i = dW'/d ln D
  (so asymmetric in D). Also given: the profile interval ("ci_profile"),
  the ln D where S <= S_min (1 + t^2/(n-1)) (the F-test on one parameter).
* fit_gwyn: K and m by nonlinear least squares on W' (the same residuals
  as the diffusion fit, so the two are compared on equal terms), started
  from the log-log fit (ln W = ln K + m ln t over the points with t, W > 0,
  also returned); 95 % intervals linearised, t_{0.975, n-2}. K has the
  unit s^-m.
* Which fits better: the smaller residual standard error sqrt(S/(n - p))
  (p = 1 for the diffusion model, 2 for Gwyn's), which charges Gwyn's law
  for its second parameter.

Command line (CSV in the suite's layout, granularpost.csvio; the time
column's unit from the '# units:' line: s, ms, min or h, s if absent):

    python3 -m granularpost.attrition fit series.csv [--time-column time]
        [--w-column W] [-o fit.png] [--json fit.json] [--eps 1e-12]

Bad input (missing file or column, fewer than 3 points, negative or
non-increasing times, W' outside [0, 1), an unknown unit) exits with code 2
and a message naming the file and the column or option, and writes nothing.
"""

import json
import math
import os
import sys

import numpy as np

#: default absolute precision of the series (W' and W)
EPS = 1e-12
#: smallest precision accepted (round-off is about 1e-16 per term)
EPS_MIN = 1e-15
LEVEL = 0.95
#: seconds per unit of the time column
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0}
W_UNITS = {"-": 1.0, "1": 1.0, "%": 0.01}

_PI2 = math.pi ** 2
_SQRTPI = math.sqrt(math.pi)
_erfc = np.vectorize(math.erfc, otypes=[float])


def _check_eps(eps):
    if not (eps >= EPS_MIN):
        raise ValueError("eps = %r: the series are summed to an absolute precision "
                         ">= %g (round-off)" % (eps, EPS_MIN))


def ierfc(z):
    """Integral of erfc from z to infinity."""
    z = np.asarray(z, dtype=float)
    return np.exp(-z * z) / _SQRTPI - z * _erfc(z)


# --------------------------------------------------------------------------
# number of terms (tail bounds of the module docstring)
# --------------------------------------------------------------------------
def _bound_fourier_wp(nf, tau):
    """Tail of the Fourier form of eq. (17) after its nf odd terms (n < m = 2 nf + 1);
    nf and tau may be arrays."""
    m = 2.0 * np.asarray(nf, dtype=float) + 1.0
    a = _PI2 * np.asarray(tau, dtype=float)
    return 4.0 / _PI2 * np.exp(-m * m * a) / (m * m * -np.expm1(-4.0 * m * a))


def _bound_image_wp(nj, tau):
    """Tail of the image form of eq. (17) after j = 1..nj."""
    return 4.0 * math.sqrt(tau / math.pi) * math.exp(-(nj + 1) ** 2 / (4.0 * tau))


def _bound_fourier_w(nf, tau):
    """Tail of the Fourier form of eq. (16) after n = 1..nf (n < m = nf + 1)."""
    m, a = nf + 1, _PI2 * tau
    return 2.0 / math.pi * math.exp(-m * m * a) / (m * -math.expm1(-2.0 * m * a))


def _bound_image_w(nk, tau):
    """Tail of the image form of eq. (16) after k = 0..nk-1."""
    return math.exp(-nk * nk / tau)


def _fewest(bound, tau, eps, start=0):
    """Smallest n >= start with bound(n, tau) <= eps (the bounds decrease in n)."""
    lo = start
    if bound(lo, tau) <= eps:
        return lo
    hi = max(1, 2 * lo)
    while bound(hi, tau) > eps:
        lo, hi = hi, 2 * hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if bound(mid, tau) <= eps:
            hi = mid
        else:
            lo = mid
    return hi


def _choose(tau, eps, b_fourier, b_image, image_start):
    """('fourier' or 'image', terms): the form needing fewer terms for eps.
    The image count is found first: it is small wherever the Fourier form
    is long (tau -> 0), so the Fourier count is only searched up to it."""
    ni = _fewest(b_image, tau, eps, image_start)
    if b_fourier(ni, tau) > eps:
        return "image", ni
    return "fourier", _fewest(b_fourier, tau, eps)


# --------------------------------------------------------------------------
# the model
# --------------------------------------------------------------------------
def _wprime_terms(tau, eps):
    """Per point of tau (array, > 0): True where the Fourier form of eq. (17)
    is used, and the fewest terms of the chosen form meeting eps."""
    pref = 4.0 * np.sqrt(tau / math.pi)
    with np.errstate(divide="ignore", invalid="ignore"):
        ni = np.where(pref > eps, np.ceil(2.0 * np.sqrt(tau * np.log(np.maximum(pref, eps) / eps)))
                      - 1.0, 0.0)
    ni = np.maximum(ni, 0.0).astype(int)
    # the ceiling can land one short through round-off
    short = pref * np.exp(-(ni + 1.0) ** 2 / (4.0 * tau)) > eps
    ni[short] += 1
    fourier = _bound_fourier_wp(ni, tau) <= eps
    nf = np.full(len(tau), -1)
    k = 0
    while np.any(fourier & (nf < 0)):
        todo = np.flatnonzero(fourier & (nf < 0))
        nf[todo[_bound_fourier_wp(k, tau[todo]) <= eps]] = k
        k += 1
    return fourier, np.where(fourier, nf, ni)


def _wp(tau, eps):
    """W'(tau) and dW'/dtau for an array tau = D t >= 0 (SPEC eq. (17) and its
    derivative), with the forms and terms used. Points of one form are
    summed together with the largest count among them: more terms than a
    point needs only lower its error."""
    tau = np.asarray(tau, dtype=float).ravel()
    w = np.zeros_like(tau)
    dw = np.full_like(tau, math.inf)
    forms = np.full(len(tau), "zero", dtype=object)
    counts = np.zeros(len(tau), dtype=int)
    pos = tau > 0
    if not np.any(pos):
        return w, dw, forms, counts
    tp = tau[pos]
    fourier, nt = _wprime_terms(tp, eps)
    wp, dwp = np.empty_like(tp), np.empty_like(tp)
    if np.any(fourier):
        x = tp[fourier]
        n = 2.0 * np.arange(int(nt[fourier].max())) + 1.0
        e = np.exp(-np.outer(x, n * n) * _PI2)
        wp[fourier] = 0.5 - 4.0 / _PI2 * (e @ (1.0 / (n * n)))
        # the derivative's tail is <= (n pi)^2 times that of W': accurate to ~1e2 eps
        dwp[fourier] = 4.0 * e.sum(axis=1)
    img = ~fourier
    if np.any(img):
        x = tp[img]
        j = np.arange(1, int(nt[img].max()) + 1, dtype=float)
        sgn = np.where(j % 2 == 1, -1.0, 1.0)
        z = np.outer(1.0 / (2.0 * np.sqrt(x)), j)
        wp[img] = 2.0 * np.sqrt(x) * (1.0 / _SQRTPI + 2.0 * (ierfc(z) @ sgn))
        # d/dtau term by term: alternating too, its tail <= the W' bound / (2 tau)
        dwp[img] = (1.0 + 2.0 * (np.exp(-z * z) @ sgn)) / np.sqrt(math.pi * x)
    w[pos], dw[pos] = wp, dwp
    forms[pos] = np.where(fourier, "fourier", "image")
    counts[pos] = nt
    return w, dw, forms, counts


def _wprime_tau(tau, eps):
    """W'(tau) and dW'/dtau at one tau."""
    w, dw, _, _ = _wp(np.array([tau]), eps)
    return float(w[0]), float(dw[0])


def _tau(t, D):
    t = np.asarray(t, dtype=float)
    if D < 0 or not np.isfinite(D):
        raise ValueError("D = %r 1/s: must be finite and >= 0" % D)
    if np.any(t < 0):
        raise ValueError("times must be >= 0")
    return D * t


def wprime(t, D, eps=EPS, terms=False):
    """Weight fraction attrited W'(t), SPEC eq. (17), to absolute precision
    eps; t in s, D in 1/s. terms=True also returns, per point, the form
    used ('fourier', 'image' or 'zero') and the fewest terms that meet eps."""
    _check_eps(eps)
    tau = _tau(t, D)
    w, _, forms, counts = _wp(tau, eps)
    w = w.reshape(tau.shape)
    return (w, list(zip(forms.tolist(), counts.tolist()))) if terms else w


def dwprime_dlnD(t, D, eps=EPS):
    """dW'/d(ln D) = tau dW'/dtau (SPEC eq. (17) differentiated), the
    Jacobian of the fit."""
    _check_eps(eps)
    tau = _tau(t, D)
    _, dw, _, _ = _wp(tau, eps)
    tr = tau.ravel()
    out = np.where(tr > 0, tr * np.where(tr > 0, dw, 0.0), 0.0)
    return out.reshape(tau.shape)


def short_time(t, D):
    """Short-time law of SPEC eq. (17): W' ~ 2 sqrt(D t / pi) (Gwyn's form
    with m = 1/2, K = 2 sqrt(D/pi))."""
    return 2.0 * np.sqrt(_tau(t, D) / math.pi)


def profile(x, t, D, eps=EPS, terms=False):
    """W(x, t), SPEC eq. (16), to absolute precision eps, for an array x in
    [0, 1] at one time t [s]; W(1, t) = 1 (boundary of eq. (15))."""
    _check_eps(eps)
    x = np.asarray(x, dtype=float)
    if np.any((x < 0) | (x > 1)):
        raise ValueError("x = d/d0 must be in [0, 1]")
    tau = float(_tau(t, D))
    if tau <= 0:
        out = np.where(x >= 1.0, 1.0, 0.0)
        return (out, ("zero", 0)) if terms else out
    form, nt = _choose(tau, eps, _bound_fourier_w, _bound_image_w, 1)
    nf = ni = nt
    if form == "fourier":
        n = np.arange(1, nf + 1, dtype=float)
        c = np.where(n % 2 == 1, -1.0, 1.0) / n * np.exp(-n * n * _PI2 * tau)
        out = x + 2.0 / math.pi * np.sin(np.pi * np.outer(x, n)) @ c
        info = ("fourier", nf)
    else:
        s = 2.0 * math.sqrt(tau)
        out = np.zeros_like(x)
        for k in range(ni):
            out += _erfc((2 * k + 1 - x) / s) - _erfc((2 * k + 1 + x) / s)
        info = ("image", ni)
    return (out, info) if terms else out


# --------------------------------------------------------------------------
# finite differences on eq. (15)
# --------------------------------------------------------------------------
def _tridiag(n, diag, off):
    """Solver of the constant symmetric tridiagonal system (diag, off)."""
    try:
        from scipy.linalg import solveh_banded
        ab = np.empty((2, n))
        ab[0, 0], ab[0, 1:], ab[1] = 0.0, off, diag
        return lambda rhs: solveh_banded(ab, rhs)
    except ImportError:
        pass
    # Thomas algorithm (scipy is optional in the suite)
    cp = np.empty(n)
    dp = np.empty(n)
    dp[0] = diag
    for i in range(1, n):
        cp[i] = off / dp[i - 1]
        dp[i] = diag - cp[i] * off

    def solve(rhs):
        y = np.array(rhs, dtype=float)
        for i in range(1, n):
            y[i] -= cp[i] * y[i - 1]
        y[-1] /= dp[-1]
        for i in range(n - 2, -1, -1):
            y[i] = (y[i] - off * y[i + 1]) / dp[i]
        return y
    return solve


#: TR-BDF2's stage fraction (Bank et al. 1985), the value that makes it L-stable
_GAMMA = 2.0 - math.sqrt(2.0)


def solve_fd(D, times, nx=200, nt=200, grading=2.0):
    """SPEC eq. (15) by finite differences: second-order central differences on a
    uniform grid of nx intervals in x, W(0) = 0, W(1) = 1, W(x, 0) = 0;
    TR-BDF2 in t (a Crank-Nicolson stage to t + gamma dt, then BDF2 to
    t + dt; second order and L-stable). Plain Crank-Nicolson keeps the
    grid-scale modes of the initial jump at x = 1 undamped wherever
    D dt/dx^2 >> 1 (they were 5e-4 of the profile at x = 1 - dx after
    tau = 1.5); the L-stable second stage removes them. The nt steps up
    to max(times) are graded, t_k = t_end (k/nt)^grading, with the output
    times added as nodes: the jump's width grows as sqrt(D t), so the first
    steps must be short and later ones can be long. Returns x (nx+1) and
    W (len(times), nx+1); fd_wprime integrates W over x (eq. (17) is the
    integral of eq. (16) over 0 <= x <= 1)."""
    times = np.asarray(times, dtype=float)
    if np.any(times < 0) or np.any(np.diff(times) < 0):
        raise ValueError("times must be >= 0 and increasing")
    x = np.linspace(0.0, 1.0, nx + 1)
    h = 1.0 / nx
    tend = float(times[-1]) if len(times) else 0.0
    nodes = tend * (np.arange(nt + 1) / nt) ** grading
    nodes = np.unique(np.concatenate([nodes, times]))
    # nodes closer than round-off to an output time would give a zero step
    keep = np.concatenate([[True], np.diff(nodes) > 1e-12 * max(tend, 1e-300)])
    nodes = nodes[keep]
    g = _GAMMA
    w2 = (1.0 - g) / (2.0 - g)
    a2 = 1.0 / (g * (2.0 - g))
    c2 = (1.0 - g) ** 2 / (g * (2.0 - g))

    def lap(u):
        out = -2.0 * u
        out[1:] += u[:-1]
        out[:-1] += u[1:]
        out[-1] += 1.0             # W(1) = 1
        return out

    u = np.zeros(nx - 1)          # interior nodes
    out = np.empty((len(times), nx + 1))
    out[:, 0], out[:, -1] = 0.0, 1.0
    k = 0
    while k < len(times) and times[k] <= nodes[0]:
        out[k, 1:-1] = u
        k += 1
    for i in range(1, len(nodes)):
        r = D * (nodes[i] - nodes[i - 1]) / (h * h)
        q = 0.5 * g * r
        rhs = u + q * lap(u)
        rhs[-1] += q               # W(1) = 1 at the stage's time
        ug = _tridiag(nx - 1, 1.0 + 2.0 * q, -q)(rhs)
        rhs = a2 * ug - c2 * u
        rhs[-1] += w2 * r
        u = _tridiag(nx - 1, 1.0 + 2.0 * w2 * r, -w2 * r)(rhs)
        while k < len(times) and abs(times[k] - nodes[i]) <= 1e-12 * max(tend, 1e-300):
            out[k, 1:-1] = u
            k += 1
    return x, out


def fd_wprime(x, W):
    """W'(t) of finite-difference profiles (SPEC eq. (17) as the integral of
    W over x), trapezoidal rule."""
    h = np.diff(x)
    return np.sum(0.5 * (W[:, 1:] + W[:, :-1]) * h, axis=1)


# --------------------------------------------------------------------------
# statistics (stdlib only: scipy is optional in the suite)
# --------------------------------------------------------------------------
def _t_cdf_two_sided(t, nu):
    """P(|T| <= t) for Student's t with integer nu (Abramowitz & Stegun
    26.7.3-4, finite sums)."""
    th = math.atan(t / math.sqrt(nu))
    s, c = math.sin(th), math.cos(th)
    if nu % 2 == 1:
        if nu == 1:
            return 2.0 * th / math.pi
        term, acc = c, c
        for k in range(1, (nu - 1) // 2):
            term *= (2.0 * k) / (2.0 * k + 1.0) * c * c
            acc += term
        return 2.0 / math.pi * (th + s * acc)
    term, acc = 1.0, 1.0
    for k in range(1, nu // 2):
        term *= (2.0 * k - 1.0) / (2.0 * k) * c * c
        acc += term
    return s * acc


def t_quantile(level, nu):
    """t with P(|T| <= t) = level, Student's t with nu degrees of freedom."""
    if nu < 1:
        raise ValueError("no degrees of freedom left for an interval")
    nu = int(nu)
    if nu == 1:
        return math.tan(level * math.pi / 2.0)
    lo, hi = 0.0, 1.0
    while _t_cdf_two_sided(hi, nu) < level:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _t_cdf_two_sided(mid, nu) < level:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * hi:
            break
    return 0.5 * (lo + hi)


# --------------------------------------------------------------------------
# fits
# --------------------------------------------------------------------------
def _arrays(t, W):
    t = np.asarray(t, dtype=float).ravel()
    W = np.asarray(W, dtype=float).ravel()
    if t.shape != W.shape:
        raise ValueError("t and W have different lengths (%d, %d)" % (len(t), len(W)))
    if len(t) < 3:
        raise ValueError("%d points: at least 3 are needed" % len(t))
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(W))):
        raise ValueError("t and W must be finite numbers")
    return t, W


def _tau_of(w, eps):
    """Inverse of eq. (17) for an array 0 < w < 1/2 (W' increases with tau),
    by bisection on ln tau from the short-time law, a lower bound of tau
    since W' <= 2 sqrt(tau/pi)."""
    w = np.asarray(w, dtype=float)
    lo = np.log(math.pi * w * w / 4.0)
    hi = lo + 1.0
    while True:
        low = _wp(np.exp(hi), eps)[0] < w
        if not np.any(low):
            break
        hi[low] += 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = _wp(np.exp(mid), eps)[0] < w
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return np.exp(0.5 * (lo + hi))


def fit_diffusion(t, W, level=LEVEL, eps=EPS):
    """Least-squares D [1/s] of eq. (17) to W'(t) (t in s). Returns a dict:
    D, ci (linearised on ln D), ci_profile (profile of the sum of squares),
    se_lnD, residuals (data - model), sse, rms, s (residual standard error,
    n-1 dof), dof, max_abs_residual, n, level, terms (largest number of
    series terms used), ci_method."""
    t, W = _arrays(t, W)
    inside = (W > 0) & (W < 0.5) & (t > 0)
    if not np.any(inside):
        raise ValueError("no point with 0 < W' < 1/2 at t > 0: eq. (17) rises from 0 to "
                         "1/2, so D is not determined by these data")
    p0 = math.log(float(np.median(_tau_of(W[inside], eps) / t[inside])))

    def sse(p):
        r = W - wprime(t, math.exp(p), eps)
        return float(r @ r)

    # a coarse grid first: the sum of squares of a sigmoid model can have flat
    # shoulders, where a local search started badly would stop
    grid = p0 + np.linspace(-12.0, 12.0, 97)
    vals = np.array([sse(p) for p in grid])
    k = int(np.argmin(vals))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = sse(c), sse(d)
    while b - a > 1e-6:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = sse(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = sse(d)
    p = 0.5 * (a + b)
    # Gauss-Newton on ln D: converges to J^T r = 0, the exact stationary point
    for _ in range(20):
        D = math.exp(p)
        r = W - wprime(t, D, eps)
        J = dwprime_dlnD(t, D, eps)
        jj = float(J @ J)
        if jj <= 0:
            break
        dp = float(J @ r) / jj
        s_old = float(r @ r)
        while sse(p + dp) > s_old and abs(dp) > 1e-15:
            dp *= 0.5
        p += dp
        if abs(dp) < 1e-12:
            break
    D = math.exp(p)
    r = W - wprime(t, D, eps)
    J = dwprime_dlnD(t, D, eps)
    n = len(t)
    dof = n - 1
    S = float(r @ r)
    s = math.sqrt(S / dof)
    tq = t_quantile(level, dof)
    jj = float(J @ J)
    se = s / math.sqrt(jj) if jj > 0 else math.inf
    ci = (D * math.exp(-tq * se), D * math.exp(tq * se))
    ci_prof = _profile_interval(sse, p, S, tq, dof)
    _, info = wprime(t, D, eps, terms=True)
    return {"D": D, "unit": "1/s", "ci": ci, "ci_profile": ci_prof, "se_lnD": se,
            "level": level, "residuals": r, "sse": S, "rms": math.sqrt(S / n), "s": s,
            "dof": dof, "max_abs_residual": float(np.max(np.abs(r))), "n": n,
            "t_quantile": tq, "eps": eps, "terms": max(nt for _, nt in info),
            "ci_method": "linearised on ln D: ln D +- t(%g, %d dof) s/sqrt(sum J^2), "
                         "J = dW'/dlnD, s^2 = SSE/(n-1)" % (level, dof)}


def _profile_interval(sse, p, S, tq, dof):
    """ln D where SSE(ln D) <= S (1 + t^2/dof), by bisection on each side."""
    target = S * (1.0 + tq * tq / dof)
    if target <= 0:
        return (math.exp(p), math.exp(p))
    out = []
    for sign in (-1.0, 1.0):
        step = 0.01
        inner, outer = p, p + sign * step
        while sse(outer) < target:
            inner, step = outer, step * 2.0
            outer = p + sign * step
            if step > 60:
                outer = None
                break
        if outer is None:
            out.append(0.0 if sign < 0 else math.inf)
            continue
        for _ in range(60):
            mid = 0.5 * (inner + outer)
            if sse(mid) < target:
                inner = mid
            else:
                outer = mid
        out.append(math.exp(0.5 * (inner + outer)))
    return tuple(out)


def fit_gwyn(t, W, level=LEVEL):
    """Gwyn's W' = K t^m fitted to W'(t) (t in s, K in s^-m): nonlinear
    least squares on W' from the log-log start. Returns K, m, their
    linearised 95 % intervals (ci_K, ci_m), residuals, sse, rms, s (n-2
    dof), and 'loglog': the log-log least-squares K, m with intervals
    (points with t > 0 and W > 0)."""
    t, W = _arrays(t, W)
    pos = (t > 0) & (W > 0)
    loglog = None
    if np.count_nonzero(pos) >= 2:
        X = np.column_stack([np.ones(np.count_nonzero(pos)), np.log(t[pos])])
        y = np.log(W[pos])
        beta, *_ = np.linalg.lstsq(X, y, rcond=None)
        ry = y - X @ beta
        nl = len(y)
        loglog = {"K": float(math.exp(beta[0])), "m": float(beta[1]), "n": nl,
                  "rms_log": float(math.sqrt(ry @ ry / nl))}
        if nl > 2:
            cov = float(ry @ ry) / (nl - 2) * np.linalg.inv(X.T @ X)
            tq = t_quantile(level, nl - 2)
            hk, hm = tq * math.sqrt(cov[0, 0]), tq * math.sqrt(cov[1, 1])
            loglog["ci_K"] = (loglog["K"] * math.exp(-hk), loglog["K"] * math.exp(hk))
            loglog["ci_m"] = (loglog["m"] - hm, loglog["m"] + hm)
        lnK, m = float(beta[0]), float(beta[1])
    else:
        m = 0.5
        tt = t[t > 0]
        lnK = math.log(max(float(W[t > 0] @ tt ** m) / float(tt ** m @ tt ** m), 1e-300))

    tpos = t > 0
    lt = np.zeros_like(t)
    lt[tpos] = np.log(t[tpos])

    def model(lnK, m):
        f = np.zeros_like(t)
        f[tpos] = np.exp(lnK + m * lt[tpos])
        return f

    def sse(lnK, m):
        r = W - model(lnK, m)
        return float(r @ r)

    # Levenberg-Marquardt on (ln K, m): the log-log start is close but its
    # residuals are weighted by 1/W, not the same as on W'
    lam = 1e-3
    S = sse(lnK, m)
    err = np.seterr(over="ignore", invalid="ignore")  # a trial step may overflow: rejected
    for _ in range(200):
        f = model(lnK, m)
        r = W - f
        J = np.column_stack([f, f * lt])
        A = J.T @ J
        g = J.T @ r
        improved = False
        while lam < 1e12:
            step = np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-300), g)
            S_new = sse(lnK + step[0], m + step[1])
            if S_new <= S:
                lnK, m, lam = lnK + step[0], m + step[1], lam / 10.0
                improved = S - S_new > 1e-15 * max(S, 1e-300) and np.max(np.abs(step)) > 1e-13
                S = S_new
                break
            lam *= 10.0
        if not improved:
            break
    np.seterr(**err)
    f = model(lnK, m)
    r = W - f
    n = len(t)
    dof = n - 2
    S = float(r @ r)
    s = math.sqrt(S / dof)
    J = np.column_stack([f, f * lt])
    tq = t_quantile(level, dof)
    try:
        cov = s * s * np.linalg.inv(J.T @ J)
        hk, hm = tq * math.sqrt(cov[0, 0]), tq * math.sqrt(cov[1, 1])
    except np.linalg.LinAlgError:
        hk = hm = math.inf
    K = math.exp(lnK)
    return {"K": K, "m": m, "unit_K": "s^-m", "ci_K": (K * math.exp(-hk), K * math.exp(hk)),
            "ci_m": (m - hm, m + hm), "level": level, "residuals": r, "sse": S,
            "rms": math.sqrt(S / n), "s": s, "dof": dof,
            "max_abs_residual": float(np.max(np.abs(r))), "n": n, "loglog": loglog,
            "ci_method": "linearised on (ln K, m), t(%g, %d dof), s^2 = SSE/(n-2)"
                         % (level, dof)}


def compare(diff, gwyn):
    """(name of the better fit, why): the smaller residual standard error."""
    if diff["s"] < gwyn["s"]:
        return "diffusion", "residual standard error %.4g (%d dof) < %.4g (%d dof)" % (
            diff["s"], diff["dof"], gwyn["s"], gwyn["dof"])
    if gwyn["s"] < diff["s"]:
        return "gwyn", "residual standard error %.4g (%d dof) < %.4g (%d dof)" % (
            gwyn["s"], gwyn["dof"], diff["s"], diff["dof"])
    return "equal", "same residual standard error %.4g" % diff["s"]


# --------------------------------------------------------------------------
# plot
# --------------------------------------------------------------------------
def plot_fits(t, W, diff, gwyn, path, title="", eps=EPS):
    """Data, the diffusion fit (eq. (17)), Gwyn's fit, the short-time law
    2 sqrt(D t / pi) at the fitted D and the limit 1/2; residuals below."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = np.asarray(t, float)
    W = np.asarray(W, float)
    tt = np.linspace(0.0, 1.05 * float(t.max()), 400)
    D = diff["D"]
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    ax.plot(t, W, "ko", ms=4, label="data (%d points)" % len(t))
    ax.plot(tt, wprime(tt, D, eps), "-", color="tab:blue",
            label="diffusion, eq. (17): D = %.4g 1/s [%.4g, %.4g]" % (D, *diff["ci"]))
    ax.plot(tt, gwyn["K"] * tt ** gwyn["m"], "-", color="tab:red",
            label="Gwyn K t^m: K = %.4g s^-m, m = %.4g" % (gwyn["K"], gwyn["m"]))
    ax.plot(tt, short_time(tt, D), "--", color="tab:blue", lw=1,
            label="short-time law 2 sqrt(D t / pi)")
    ax.axhline(0.5, color="gray", ls=":", lw=1, label="limit of eq. (17): 1/2")
    top = max(float(W.max()), float(wprime(tt[-1], D, eps))) * 1.25
    ax.set_ylim(0, min(max(top, 0.05), 1.0))
    ax.set_ylabel("weight fraction attrited W'")
    ax.legend(fontsize=7, loc="best")
    ax.set_title(title or "attrition: diffusion model and Gwyn's law", fontsize=9)
    axr.axhline(0.0, color="gray", lw=0.8)
    axr.plot(t, diff["residuals"], "o", color="tab:blue", ms=3,
             label="diffusion (s = %.3g)" % diff["s"])
    axr.plot(t, gwyn["residuals"], "s", color="tab:red", ms=3, mfc="none",
             label="Gwyn (s = %.3g)" % gwyn["s"])
    axr.set_xlabel("time t (s)")
    axr.set_ylabel("data - fit")
    axr.legend(fontsize=7)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)
    return path


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------
class InputError(Exception):
    """Bad input: the message names the file, the column or option and what is allowed."""


def read_series(path, time_column="time", w_column="W"):
    """(t in s, W' as a fraction, notes) from a CSV in the suite's layout
    (granularpost.csvio), checked: >= 3 rows, t >= 0 strictly increasing,
    0 <= W' < 1. Raises InputError."""
    from . import csvio
    if not os.path.isfile(path):
        raise InputError("%s: no such file" % path)
    try:
        cols = csvio.read_columns(path, canonical=False)
        rows = csvio.read_rows(path, canonical=False)
        units = csvio.read_units(path, canonical=False)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError("%s: cannot be read (%s)" % (path, e))
    for c, opt in ((time_column, "--time-column"), (w_column, "--w-column")):
        if c not in cols:
            raise InputError("%s: no column %r (%s); the columns are: %s"
                             % (path, c, opt, ", ".join(cols) or "none"))
    notes = []
    tu = units.get(time_column)
    if tu is None:
        tu = "s"
        notes.append("time column %r has no unit on a '# units:' line: taken as s" % time_column)
    if tu not in TIME_UNITS:
        raise InputError("%s: unit %r of column %r: allowed are %s"
                         % (path, tu, time_column, ", ".join(TIME_UNITS)))
    if tu != "s":
        notes.append("time column %r in %s, converted to s" % (time_column, tu))
    wu = units.get(w_column, "-")
    if wu not in W_UNITS:
        raise InputError("%s: unit %r of column %r: W' is a fraction, allowed are %s"
                         % (path, wu, w_column, ", ".join(W_UNITS)))
    t, W = [], []
    for k, r in enumerate(rows):
        vals = []
        for c in (time_column, w_column):
            v = (r.get(c) or "").strip()
            try:
                x = float(v)
            except ValueError:
                x = math.nan
            if not math.isfinite(x):
                raise InputError("%s: data row %d, column %r: %r is not a finite number"
                                 % (path, k + 1, c, v))
            vals.append(x)
        t.append(vals[0] * TIME_UNITS[tu])
        W.append(vals[1] * W_UNITS[wu])
    t, W = np.array(t), np.array(W)
    if len(t) < 3:
        raise InputError("%s: %d data rows: at least 3 are needed (columns %r, %r)"
                         % (path, len(t), time_column, w_column))
    if np.any(t < 0):
        k = int(np.argmax(t < 0))
        raise InputError("%s: column %r, data row %d: time %g < 0; times must be >= 0"
                         % (path, time_column, k + 1, t[k] / TIME_UNITS[tu]))
    if np.any(np.diff(t) <= 0):
        k = int(np.argmax(np.diff(t) <= 0)) + 1
        raise InputError("%s: column %r, data row %d: time %g after %g; times must increase "
                         "strictly" % (path, time_column, k + 1, t[k] / TIME_UNITS[tu],
                                       t[k - 1] / TIME_UNITS[tu]))
    bad = (W < 0) | (W >= 1)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise InputError("%s: column %r, data row %d: W' = %g; the weight fraction attrited "
                         "must be in [0, 1)" % (path, w_column, k + 1, W[k] / W_UNITS[wu]))
    if W.max() >= 0.5:
        notes.append("W' reaches %.4g >= 1/2, which eq. (17) never exceeds" % W.max())
    return t, W, notes


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return [_jsonable(x) for x in v.tolist()]
    if isinstance(v, (np.floating, float)):
        v = float(v)
        return v if math.isfinite(v) else str(v)
    if isinstance(v, np.integer):
        return int(v)
    return v


def report_lines(path, tcol, wcol, t, diff, gwyn, notes):
    better, why = compare(diff, gwyn)
    pct = int(round(100 * diff["level"]))
    out = ["attrition fit of %s: %d points, time column %r (s), W' column %r" % (
        path, diff["n"], tcol, wcol)]
    out += ["  note: " + n for n in notes]
    out.append("diffusion model, SPEC eq. (17): D = %.6g 1/s, %d %% interval [%.6g, %.6g] 1/s"
               % (diff["D"], pct, diff["ci"][0], diff["ci"][1]))
    out.append("  (linearised on ln D, t with %d dof); profile of the sum of squares "
               "[%.6g, %.6g] 1/s" % (diff["dof"], diff["ci_profile"][0], diff["ci_profile"][1]))
    out.append("  residuals: RMS %.4g, standard error %.4g (%d dof), largest |r| %.4g"
               % (diff["rms"], diff["s"], diff["dof"], diff["max_abs_residual"]))
    out.append("  series to %g absolute, at most %d terms a point" % (diff["eps"], diff["terms"]))
    out.append("Gwyn W' = K t^m: K = %.6g s^-m [%.6g, %.6g], m = %.6g [%.6g, %.6g] (%d %%)"
               % (gwyn["K"], gwyn["ci_K"][0], gwyn["ci_K"][1], gwyn["m"], gwyn["ci_m"][0],
                  gwyn["ci_m"][1], pct))
    out.append("  residuals: RMS %.4g, standard error %.4g (%d dof), largest |r| %.4g"
               % (gwyn["rms"], gwyn["s"], gwyn["dof"], gwyn["max_abs_residual"]))
    ll = gwyn["loglog"]
    if ll:
        out.append("  log-log fit (%d points with t, W' > 0): K = %.6g s^-m, m = %.6g"
                   % (ll["n"], ll["K"], ll["m"]))
    out.append("better fit: %s (%s)" % ({"diffusion": "diffusion model", "gwyn": "Gwyn's law",
                                         "equal": "neither"}[better], why))
    return out, better


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(
        prog="python3 -m granularpost.attrition",
        description="fit the attrition diffusivity D (SPEC eq. (17)) and Gwyn's W' = K t^m "
                    "to a W'(t) series")
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("fit", help="fit D and Gwyn's K, m to a CSV series")
    f.add_argument("csv", help="table in the suite's CSV layout (# comments, # units: line)")
    f.add_argument("--time-column", default="time", help="time column (default time; "
                   "unit from the units line: s, ms, min, h; s if absent)")
    f.add_argument("--w-column", default="W", help="W' column, fraction attrited in [0, 1) "
                   "(default W; unit - or %%)")
    f.add_argument("-o", "--plot", help="figure to write (PNG)")
    f.add_argument("--json", help="results to write (JSON)")
    f.add_argument("--eps", type=float, default=EPS,
                   help="absolute precision of the series (default %%(default)g, >= %g)" % EPS_MIN)
    f.add_argument("--level", type=float, default=LEVEL, help="confidence level (default 0.95)")
    a = ap.parse_args(argv)

    def fail(msg):
        sys.stderr.write("attrition: error: %s\n" % msg)
        return 2

    if not a.eps >= EPS_MIN:
        return fail("--eps %g: must be >= %g" % (a.eps, EPS_MIN))
    if not 0 < a.level < 1:
        return fail("--level %g: must be in (0, 1)" % a.level)
    for opt, p in (("-o", a.plot), ("--json", a.json)):
        if p and os.path.isdir(p):
            return fail("%s %s: is a directory, give a file name" % (opt, p))
    try:
        t, W, notes = read_series(a.csv, a.time_column, a.w_column)
        diff = fit_diffusion(t, W, a.level, a.eps)
        gwyn = fit_gwyn(t, W, a.level)
    except InputError as e:
        return fail(str(e))
    except ValueError as e:
        return fail("%s (columns %r, %r): %s" % (a.csv, a.time_column, a.w_column, e))
    lines, better = report_lines(a.csv, a.time_column, a.w_column, t, diff, gwyn, notes)
    print("\n".join(lines))
    if a.json:
        doc = {"source": a.csv, "time_column": a.time_column, "w_column": a.w_column,
               "t": t, "W": W, "notes": notes, "diffusion": diff, "gwyn": gwyn,
               "better": better, "criterion": "smaller residual standard error sqrt(SSE/(n-p))",
               "units": {"t": "s", "W": "-", "D": "1/s", "K": "s^-m", "m": "-"}}
        d = os.path.dirname(os.path.abspath(a.json))
        os.makedirs(d, exist_ok=True)
        tmp = a.json + ".tmp"
        with open(tmp, "w") as fh:
            json.dump(_jsonable(doc), fh, indent=1)
            fh.write("\n")
        os.replace(tmp, a.json)
    if a.plot:
        d = os.path.dirname(os.path.abspath(a.plot))
        os.makedirs(d, exist_ok=True)
        plot_fits(t, W, diff, gwyn, a.plot, title="%s: D = %.4g 1/s" % (
            os.path.basename(a.csv), diff["D"]), eps=a.eps)
    return 0


if __name__ == "__main__":
    sys.exit(main())
