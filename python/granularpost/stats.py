"""Time-series statistics: steady-state detection and standard errors.

Steady-state detector (default): MSER-m (Marginal Standard Error Rule,
White 1997; MSER-5 with m = 5).  The series is reduced to means of
consecutive batches of m samples, Z_1..Z_k.  For each candidate truncation
point d (in batches) the rule evaluates

    MSER(d) = sum_{j>d} (Z_j - mean(Z_{d+1..k}))^2 / (k - d)^2

i.e. the squared standard error of the mean of what is kept (without
autocorrelation correction); the truncation d* minimising MSER(d) over
d <= k/2 is chosen.  A minimum on the boundary d = k/2 means the series
still drifts at mid-run: the result is flagged as not steady (ok False).  The time to steady state is the time
of the first kept sample.  MSER balances the bias that the initial
transient puts into the mean against the variance lost by discarding data.

Alternative detector (``method="band"``): the first time t* after which
a short running mean (window n/50, at least 5 samples) stays within
+/- ``band`` (relative, default 5 %; at least 4 standard deviations of the
running mean's noise) of the mean of the series from t* on, for the rest of
the series.

Standard error of the steady mean: non-overlapping batch means.  The kept
series (length n) is cut into b batches (default 20) of equal size
m = n // b; the batch means are nearly independent when m is much larger
than the integrated autocorrelation time tau_int, so

    SE = sqrt( var(batch means, ddof=1) / b ).

tau_int is estimated too (Sokal's adaptive window, c = 5) and reported; a
warning flag is set when m < 5 tau_int (the batches are then too short and
the SE is biased low).
"""

import math

import numpy as np


def batch_reduce(y, m):
    y = np.asarray(y, dtype=float)
    k = len(y) // m
    if k == 0:
        return np.array([])
    return y[:k * m].reshape(k, m).mean(axis=1)


def mser(y, m=5, max_fraction=0.5):
    """MSER-m truncation.  Returns (index of first kept sample, MSER curve,
    ok) where ok is False when the minimum lies beyond ``max_fraction``."""
    y = np.asarray(y, dtype=float)
    z = batch_reduce(y, m)
    k = len(z)
    if k < 4:
        return 0, np.array([]), False
    # suffix sums for O(k) evaluation
    rev = z[::-1]
    s1 = np.cumsum(rev)[::-1]
    s2 = np.cumsum(rev ** 2)[::-1]
    cnt = np.arange(k, 0, -1, dtype=float)
    ss = s2 - s1 ** 2 / cnt
    ss = np.maximum(ss, 0.0)
    curve = ss / cnt ** 2
    dmax = max(1, int(max_fraction * k))
    # search the first half only (the tail of the MSER curve is noisy: few
    # batches); a minimum on the boundary means the series is still
    # drifting at mid-run: not steady (ok False)
    d = int(np.argmin(curve[:dmax + 1]))
    ok = d < dmax
    return d * m, curve, ok


def band_detector(y, band=0.05, abs_band=None):
    """Band detector: smallest index i such that the running mean of y
    (window w = max(5, n/50) samples) stays, for every window starting at
    or after i, within tol of M(i) = mean(y[i:]); tol = max(band*|M(i)|,
    4 s_rm) (or abs_band), s_rm the standard deviation of the running mean
    over the second half of the series (its noise level, so that noise
    alone does not leave the band).  Candidates i are scanned on a grid of
    n/400 samples."""
    y = np.asarray(y, dtype=float)
    n = len(y)
    if n < 10:
        return 0
    w = max(5, n // 50)
    kern = np.ones(w) / w
    rm = np.convolve(y, kern, mode="valid")  # rm[j] = mean(y[j:j+w])
    suffix_mean = np.cumsum(y[::-1])[::-1] / np.arange(n, 0, -1)
    # for each i: max_{j>=i} |rm[j] - M(i)|; computed by scanning candidates
    # on a coarse grid to keep O(n * n/step)
    s_rm = float(np.std(rm[len(rm) // 2:]))
    step = max(1, n // 400)
    for i in range(0, n - w, step):
        mi = suffix_mean[i]
        tol = abs_band if abs_band is not None else max(band * abs(mi), 4.0 * s_rm)
        seg = rm[i:]
        if seg.size and np.max(np.abs(seg - mi)) <= tol:
            return i
    return n - w


def autocorr(y, max_lag=None):
    y = np.asarray(y, dtype=float)
    n = len(y)
    y = y - y.mean()
    nfft = 1 << (2 * n - 1).bit_length()
    f = np.fft.rfft(y, nfft)
    ac = np.fft.irfft(f * np.conj(f), nfft)[:n]
    if ac[0] <= 0:
        return np.zeros(n if max_lag is None else max_lag)
    ac = ac / ac[0]
    return ac if max_lag is None else ac[:max_lag]


def integrated_autocorr_time(y, c=5.0):
    """tau_int = 1 + 2 sum_{k=1}^{W} rho(k), Sokal's window W >= c tau."""
    rho = autocorr(y)
    tau = 1.0
    for w in range(1, len(rho)):
        tau = 1.0 + 2.0 * np.sum(rho[1:w + 1])
        if w >= c * tau:
            break
    return max(float(tau), 1.0)


def batch_means_se(y, n_batches=20):
    """Mean and its standard error by non-overlapping batch means."""
    y = np.asarray(y, dtype=float)
    n = len(y)
    if n < 2:
        return (float(y.mean()) if n else float("nan")), float("nan"), 0
    b = min(n_batches, n // 2) if n >= 4 else n
    b = max(b, 2)
    m = n // b
    z = batch_reduce(y[n - b * m:], m)  # drop the oldest remainder
    se = float(np.std(z, ddof=1) / math.sqrt(len(z)))
    return float(y.mean()), se, m


def naive_se(y):
    y = np.asarray(y, dtype=float)
    return float(np.std(y, ddof=1) / math.sqrt(len(y)))


def steady_state(t, y, t_start=None, method="mser", m=5, band=0.05, n_batches=20):
    """Detect the steady state of the series y(t) and return a dict with
    t_steady, index, mean, se, n, batch_size, tau_int (in samples), ok flag
    and a warning text (empty if fine).  Only samples with t >= t_start are
    searched (e.g. the gas start, settleTime)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    sel = np.ones_like(t, dtype=bool) if t_start is None else (t >= t_start - 1e-12)
    idx0 = int(np.argmax(sel)) if sel.any() else len(t)
    ts, ys = t[idx0:], y[idx0:]
    res = {"method": method, "t_start_search": float(ts[0]) if len(ts) else float("nan")}
    warn = []
    if len(ys) < 10:
        res.update(t_steady=float("nan"), index=None, mean=float("nan"), se=float("nan"),
                   n=len(ys), batch_size=0, tau_int=float("nan"), ok=False,
                   warning="fewer than 10 samples after t_start")
        return res
    if method == "mser":
        k, _, ok = mser(ys, m=m)
        if not ok:
            warn.append("MSER minimum at the search limit (mid-run): flow may not be steady")
    elif method == "band":
        k = band_detector(ys, band=band)
        ok = k <= len(ys) // 2
        if not ok:
            warn.append("band detector: steady part shorter than half the series")
    else:
        raise ValueError("unknown method %r" % method)
    kept = ys[k:]
    tau = integrated_autocorr_time(kept) if len(kept) > 10 else float("nan")
    nb = batches_for(len(kept), tau, n_batches)
    mean, se, bs = batch_means_se(kept, n_batches=nb)
    if bs < 5 * tau:
        warn.append("batch size %d < 5 tau_int (%.1f samples): SE may be low" % (bs, tau))
    res.update(t_steady=float(ts[k]), index=idx0 + k, mean=mean, se=se, n=len(kept),
               batch_size=bs, n_batches=nb, tau_int=float(tau), ok=bool(ok),
               warning="; ".join(warn))
    return res


def batches_for(n, tau, max_batches=20, min_batches=4):
    """Number of batch means for n samples of integrated autocorrelation
    time tau: batches of at least 5 tau where the series allows, so that
    the batch means are nearly independent (20 fixed batches of a 10 s
    flow-rate series with tau of 30-130 samples gave SEs low by a factor
    up to 2), but never fewer than min_batches (the SE of 2-3 batch means
    is itself too noisy to use)."""
    if not math.isfinite(tau) or tau <= 0:
        return max_batches
    return int(max(min_batches, min(max_batches, n // (5.0 * tau))))


def steady_verdict(t, y, t_start=None, method="mser", n_batches=20, z=3.0):
    """steady_state() with a yes/no answer for a short or drifting series:
    the dict of steady_state() plus "steady" (bool) and "reason" (why not,
    empty when steady). Not steady when the series has fewer than 10
    samples from t_start (fewer than 20, four batches of 5, for MSER-5),
    when the detector's minimum is at its search
    limit (the series still drifts at mid-run), when fewer than 10 samples
    are kept, or when the kept part's two halves differ by more than z
    standard errors of their difference (batch means of each half): a
    drift the detector did not see. A caller should print "no steady
    state" and no number then."""
    st = steady_state(t, y, t_start=t_start, method=method, n_batches=n_batches)
    tt = np.asarray(t, dtype=float)
    searched = int(np.sum(tt >= t_start - 1e-12)) if t_start is not None else len(tt)
    need = 20 if method == "mser" else 10
    reason = ""
    if searched < need:
        reason = ("too short: %d samples, %s needs at least %d"
                  % (searched, "MSER-5" if method == "mser" else "the band detector", need))
    elif st.get("index") is None:
        reason = st.get("warning") or "no samples"
    elif not st["ok"]:
        reason = "the detector's truncation is at its search limit (mid-run): still drifting"
    elif st["n"] < 10:
        reason = "only %d samples kept" % st["n"]
    else:
        kept = np.asarray(y, dtype=float)[st["index"]:]
        h = len(kept) // 2
        m1, s1, _ = batch_means_se(kept[:h], max(2, n_batches // 2))
        m2, s2, _ = batch_means_se(kept[h:], max(2, n_batches // 2))
        sd = math.hypot(s1, s2)
        st["half_means"] = [m1, m2]
        if not (sd > 0) or abs(m2 - m1) > z * sd:
            reason = ("the kept part drifts: its halves' means %.4g and %.4g differ by more "
                      "than %g standard errors (%.2g)" % (m1, m2, z, sd))
    st["steady"] = not reason
    st["reason"] = reason
    return st
