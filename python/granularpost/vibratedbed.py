"""Measures of the vibrated liquid-fluidized bed (SPEC 7 F, issue 22 items 3-4).

The scene: a channel 2 cm wide (x) and 1 mm thick (y), 1 mm glass beads in
water, z up, a base moving as z_b(t) = z_b0 + A sin(2 pi f t + phi). The
scene's DEM writes ``dump custom`` frames (id x y z vx vy vz radius) every
0.01 s and the base's position against time; this module turns them into:

* the drive's frequency, amplitude and phase from the base's record
  (``fit_harmonic``: the acceptance check of issue 22);
* the solid fraction and the vertical solids velocity in windows 2 mm high
  spanning the channel (exact sphere-slab volumes) at heights above the
  mean base, against time (``window_series``);
* their phase-matched ensemble average over 20 windows of 3 s
  (``phase_average``) and power spectrum with the drive's harmonics
  identified (``power_spectrum``, ``spectral_peaks``);
* the granular temperature on 2 mm x 1 mm cells, as a map and against
  height (``granular_temperature``);
* the space-time diagram of the solid fraction and the wavelength of its
  dense bands by 2-D FFT, with the dimensionless wavenumber
  k = 2 pi L / lambda (``space_time``, ``band_wavelength``, ``wavenumber``);
* trajectories of tagged particles and their radius of gyration
  (``radius_of_gyration``);
* the mean squared vertical displacement against lag and the dispersion
  coefficient D against starting height, bootstrap over particles
  (``msd_by_height``).

SI units throughout (m, s, m/s, m^2/s, m^2/s^2); times are the DEM's clock
(dump step x DEM time step), the clock of the base's record.

    python3 -m granularpost.vibratedbed CASE [-o OUTDIR] [options]

reads CASE/DEM/post/dump.<step>.txt and CASE/DEM/post/base.dat (paths are
options) and writes OUTDIR/metrics.json and the figures (OUTDIR defaults to
CASE/results). doc/physics.md section 7 F says what each measure is.
"""

import argparse
import glob
import math
import os
import re
import sys
import warnings

import numpy as np

from . import caseio, metrics, references

A_SCALING = 0.05  # Pa s: the study's 50 cP of the wavenumber scale (SPEC 7 F)


# --------------------------------------------------------------------------
# the drive: frequency, amplitude and phase of a sampled harmonic signal
# --------------------------------------------------------------------------
def _coarse_frequency(t, y):
    # SPEC 7 F drive: the first guess of fit_harmonic
    # Hann-windowed, 8x zero-padded FFT peak refined by a parabola through
    # log |X| of the three top bins: within a few % of a bin of the true
    # frequency, well inside the Gauss-Newton basin (about 1/(4T))
    dt = (t[-1] - t[0]) / (len(t) - 1)
    tu = t[0] + dt * np.arange(len(t))
    yu = np.interp(tu, t, y) if np.max(np.abs(tu - t)) > 1e-9 * dt else y
    n = len(yu)
    nfft = 1 << int(math.ceil(math.log2(8 * n)))
    w = np.hanning(n)
    mag = np.abs(np.fft.rfft((yu - yu.mean()) * w, nfft))
    k = int(np.argmax(mag[1:-1])) + 1
    la, lb, lc = np.log(mag[k - 1:k + 2] + 1e-300)
    den = la - 2 * lb + lc
    dk = 0.5 * (la - lc) / den if den < 0 else 0.0
    return (k + dk) / (nfft * dt)


def fit_harmonic(t, y, f0=None, max_iter=50):
    """Least-squares sinusoid y = c + A sin(2 pi f t + phi) fitted to a
    sampled record (SPEC 7 F: the base oscillates harmonically).

    f0: first guess (Hz); default the FFT peak. Gauss-Newton on
    (c, a, b, omega) with y = c + a cos(omega s) + b sin(omega s), s = t - mean(t)
    (centred time: a and omega then nearly uncorrelated).
    Returns dict: frequency (Hz), amplitude (m for a position), phase (rad,
    at t = 0, of the sine), mean, their standard errors from the fit's
    covariance (residual variance x (J^T J)^-1: white noise assumed), rms
    residual, n samples. On a clean record the error is rounding (below
    1e-9 relative); with white noise of rms sigma the SEs are the
    Cramer-Rao bounds, SE(A) = sigma sqrt(2/N), SE(f) = sqrt(6) sigma /
    (pi A T sqrt(N)) (tests/post/test_vibratedbed.py)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(t) < 8:
        raise ValueError("fit_harmonic: %d samples, need at least 8" % len(t))
    tm = t.mean()
    s = t - tm
    w = 2 * math.pi * (f0 if f0 else _coarse_frequency(t, y))

    def linear(w):
        X = np.column_stack([np.ones_like(s), np.cos(w * s), np.sin(w * s)])
        return np.linalg.lstsq(X, y, rcond=None)[0]

    c, a, b = linear(w)
    for _ in range(max_iter):
        cw, sw = np.cos(w * s), np.sin(w * s)
        r = y - (c + a * cw + b * sw)
        J = np.column_stack([np.ones_like(s), cw, sw, s * (-a * sw + b * cw)])
        step = np.linalg.lstsq(J, r, rcond=None)[0]
        c, a, b, w = c + step[0], a + step[1], b + step[2], w + step[3]
        if abs(step[3]) < 1e-15 * abs(w) and abs(step[1]) + abs(step[2]) < 1e-14 * math.hypot(a, b):
            break
    cw, sw = np.cos(w * s), np.sin(w * s)
    r = y - (c + a * cw + b * sw)
    n = len(y)
    J = np.column_stack([np.ones_like(s), cw, sw, s * (-a * sw + b * cw)])
    s2 = float(r @ r) / max(n - 4, 1)
    cov = s2 * np.linalg.pinv(J.T @ J)
    amp = math.hypot(a, b)
    # a cos + b sin = A sin(omega s + psi), a = A sin psi, b = A cos psi
    psi = math.atan2(a, b)
    ga = np.array([0, a / amp, b / amp, 0]) if amp > 0 else np.zeros(4)
    gp = np.array([0, b / amp ** 2, -a / amp ** 2, -tm]) if amp > 0 else np.zeros(4)
    return {
        "frequency": w / (2 * math.pi),
        "frequency_se": math.sqrt(max(cov[3, 3], 0)) / (2 * math.pi),
        "amplitude": amp, "amplitude_se": math.sqrt(max(ga @ cov @ ga, 0)),
        "phase": float((psi - w * tm) % (2 * math.pi)),
        "phase_se": math.sqrt(max(gp @ cov @ gp, 0)),
        "mean": c, "mean_se": math.sqrt(max(cov[0, 0], 0)),
        "rms_residual": math.sqrt(float(r @ r) / n), "n": n,
    }


def harmonic_amplitudes(t, y, f, n_harmonics=3):
    """Amplitudes (units of y) of the harmonics n f, n = 1..n_harmonics, of
    a record at the known drive frequency f (linear least squares), with
    their SEs (white residual assumed; SPEC 7 F)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(y)
    t, y = t[ok], y[ok]
    cols = [np.ones_like(t)]
    for n in range(1, n_harmonics + 1):
        cols += [np.cos(2 * math.pi * n * f * t), np.sin(2 * math.pi * n * f * t)]
    X = np.column_stack(cols)
    p, *_ = np.linalg.lstsq(X, y, rcond=None)
    r = y - X @ p
    cov = float(r @ r) / max(len(y) - X.shape[1], 1) * np.linalg.pinv(X.T @ X)
    out = []
    for n in range(1, n_harmonics + 1):
        a, b = p[2 * n - 1], p[2 * n]
        amp = math.hypot(a, b)
        g = np.zeros(X.shape[1])
        if amp > 0:
            g[2 * n - 1], g[2 * n] = a / amp, b / amp
        out.append((amp, math.sqrt(max(g @ cov @ g, 0))))
    return out


# --------------------------------------------------------------------------
# solid fraction and solids velocity in windows
# --------------------------------------------------------------------------
def volume_below(zc, r, h):
    """Volume (m^3) of a sphere of centre height zc and radius r below the
    plane z = h: pi [r^2 (b + r) - (b^3 + r^3) / 3], b = clip(h - zc, -r, r)
    (SPEC 7 F windows; exact, no centre counting)."""
    b = np.clip(np.asarray(h, dtype=float) - zc, -r, r)
    return math.pi * (r * r * (b + r) - (b ** 3 + r ** 3) / 3.0)


def cap_volume(zc, r, z0, z1):
    """Volume (m^3) of a sphere (centre height zc, radius r) between the
    planes z0 < z1: the sphere-slab cut (SPEC 7 F)."""
    return volume_below(zc, r, z1) - volume_below(zc, r, z0)


def window_series(z, vz, r, z0, z1, width, thickness):
    """Solid fraction and vertical solids velocity of the window z0 <= z <
    z1 (m) spanning the channel's width and thickness (SPEC 7 F: 2 mm x
    2 cm at 1, 5 and 10 cm above the mean base).

    z, vz: (n_frames, N) centre heights (m) and vertical velocities (m/s);
    r: (N,) radii (m). The window volume is (z1 - z0) x width x thickness
    (2 mm x 2 cm x 1 mm = 4e-8 m^3 for the scene); each sphere counts with
    its exact volume between the two planes (a one-bead-thick slab: the
    window's side walls are the channel's, no sphere crosses them).
    Returns (phi, v): phi the solid volume fraction (-), v the
    volume-weighted mean vertical velocity of the solid in the window (m/s;
    NaN in a frame where the window holds no solid)."""
    z = np.atleast_2d(z)
    vz = np.atleast_2d(vz)
    vol = cap_volume(z, np.asarray(r, dtype=float)[None, :], z0, z1)
    solid = vol.sum(axis=1)
    phi = solid / ((z1 - z0) * width * thickness)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.where(solid > 0, (vol * vz).sum(axis=1) / np.where(solid > 0, solid, 1), np.nan)
    return phi, v


def space_time(z, r, edges, width, thickness, chunk=400):
    """Space-time diagram of the solid fraction (SPEC 7 F dense bands):
    phi[frame, slice] of horizontal slices between the heights ``edges``
    (m), each spanning the channel, exact sphere-slab volumes (the parts of
    spheres outside edges[0]..edges[-1] not counted).
    z: (n_frames, N) centre heights; r: (N,) radii."""
    z = np.atleast_2d(z)
    nf, n = z.shape
    r = np.asarray(r, dtype=float)
    edges = np.asarray(edges, dtype=float)
    ns = len(edges) - 1
    # a sphere spans at most K slices: only the edges it reaches are
    # evaluated (all N x n_edges of them cost 30 s a 1500 frames)
    K = int(math.ceil(2 * r.max() / np.min(np.diff(edges)))) + 1
    out = np.zeros(nf * ns)
    for k0 in range(0, nf, chunk):
        zc = np.asarray(z[k0:k0 + chunk], dtype=float)
        rr = np.broadcast_to(r, zc.shape)
        ilo = np.clip(np.searchsorted(edges, zc - rr, side="right") - 1, 0, ns - 1)
        frame = (k0 + np.arange(zc.shape[0]))[:, None] * ns
        prev = volume_below(zc, rr, edges[ilo])
        for j in range(K):
            s = ilo + j
            top = volume_below(zc, rr, edges[np.minimum(s + 1, ns)])
            ok = s < ns
            out += np.bincount((frame + s)[ok], (top - prev)[ok], minlength=nf * ns)
            prev = top
    return out.reshape(nf, ns) / (np.diff(edges)[None, :] * width * thickness)


# --------------------------------------------------------------------------
# phase-matched ensemble
# --------------------------------------------------------------------------
def phase_windows(f, phase, t_discard, window=3.0, n_windows=20):
    """Start times (s) of n_windows consecutive windows, each starting at
    drive phase 0 (2 pi f t + phase = 0 mod 2 pi: the base at its mean,
    moving up), the first after the start-up t_discard (SPEC 7 F: 20 sets
    of 3 s phase-matched to the drive). The length is rounded to a whole
    number of drive periods (3 s exactly at 1, 2 and 3 Hz), so that every
    window starts at the same phase. Returns (starts, length)."""
    n_per = max(1, int(round(window * f)))
    length = n_per / f
    th = 2 * math.pi * f * t_discard + phase
    delta = (-th) % (2 * math.pi)
    if delta > 2 * math.pi * (1 - 1e-9):
        delta = 0.0  # t_discard at phase 0 to rounding: start there, not a period later
    t0 = t_discard + delta / (2 * math.pi * f)
    return t0 + length * np.arange(n_windows), length


def phase_average(t, y, f, phase, t_discard, window=3.0, n_windows=20, min_windows=2):
    """Phase-matched ensemble average of the series y(t) (SPEC 7 F).

    Windows from phase_windows; those not wholly inside the record are
    dropped (n_windows in the result says how many were used). When the
    window length is a whole number of samples the windows are cut from
    the samples themselves (method "samples"; the first sample of each
    window lies tau0 in [0, dt) after phase 0, the same for all windows);
    otherwise y is linearly interpolated to start + j dt ("interp").
    Returns dict: tau (s since phase 0), phase (rad, the drive's), mean,
    se (standard error over windows, sd / sqrt(n), NaN-aware), count per
    phase, rows (n_used, M), starts, length, method."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    dt = float(np.median(np.diff(t)))
    starts, length = phase_windows(f, phase, t_discard, window, n_windows)
    m_exact = length / dt
    m = int(round(m_exact))
    uniform = np.max(np.abs(np.diff(t) - dt)) < 1e-6 * dt
    commensurate = uniform and abs(m_exact - m) < 1e-6 * max(1.0, m_exact)
    if not commensurate:
        m = int(math.floor(m_exact))
    rows, used = [], []
    tau = None
    for s in starts:
        if commensurate:
            i0 = int(math.ceil((s - t[0]) / dt - 1e-9))
            if i0 < 0 or i0 + m > len(t):
                continue
            tau = t[i0:i0 + m] - s if tau is None else tau
            rows.append(y[i0:i0 + m])
        else:
            tt = s + dt * np.arange(m)
            if tt[0] < t[0] - 1e-9 or tt[-1] > t[-1] + 1e-9:
                continue
            tau = dt * np.arange(m)
            rows.append(np.interp(tt, t, y))
        used.append(s)
    if len(rows) < min_windows:
        raise ValueError("phase_average: %d phase-matched window%s of %.4g s after t = %.4g s "
                         "in a record %.4g-%.4g s (need %d)" % (
                             len(rows), "" if len(rows) == 1 else "s", length, t_discard,
                             t[0], t[-1], min_windows))
    rows = np.array(rows)
    cnt = np.sum(np.isfinite(rows), axis=0)
    fin = np.where(np.isfinite(rows), rows, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(cnt > 0, fin.sum(axis=0) / np.maximum(cnt, 1), np.nan)
        dev = np.where(np.isfinite(rows), rows - mean, 0.0)
        se = np.where(cnt > 1, np.sqrt((dev ** 2).sum(axis=0) / np.maximum(cnt - 1, 1)
                                       / np.maximum(cnt, 1)), np.nan)
    return {"tau": tau, "phase": 2 * math.pi * f * tau, "mean": mean, "se": se, "count": cnt,
            "rows": rows, "starts": np.array(used), "length": length, "n_windows": len(rows),
            "method": "samples" if commensurate else "interp", "dt": dt}


# --------------------------------------------------------------------------
# power spectrum and its peaks
# --------------------------------------------------------------------------
def power_spectrum(segments, dt):
    """One-sided power spectral density (units of y^2 per Hz) of one record
    or the average over equal segments (rows: the phase-matched windows),
    each mean-removed and multiplied by a periodic Hann window (SPEC 7 F
    power spectra). Normalised so that sum(psd) df = variance (window power
    corrected). A NaN sample (a window that held no solid, for its
    velocity) is set to its segment's mean: it adds no power; nan_fraction
    says how many there were. Segments with fewer than half their samples
    finite are left out.
    Returns dict: f (Hz), psd, df = 1 / (M dt) (bin spacing, the frequency
    resolution; Hann's equivalent noise bandwidth is 1.5 df), n_segments,
    nan_fraction."""
    seg = np.atleast_2d(np.asarray(segments, dtype=float))
    fin = np.isfinite(seg)
    seg, fin = seg[fin.mean(axis=1) >= 0.5], fin[fin.mean(axis=1) >= 0.5]
    if len(seg) == 0:
        raise ValueError("power_spectrum: no segment with half its samples finite")
    nan_fraction = float(1 - fin.mean())
    mean = np.where(fin, seg, 0).sum(axis=1, keepdims=True) / fin.sum(axis=1, keepdims=True)
    seg = np.where(fin, seg, mean)
    m = seg.shape[1]
    w = 0.5 - 0.5 * np.cos(2 * math.pi * np.arange(m) / m)
    X = np.fft.rfft((seg - mean) * w, axis=1)
    psd = (np.abs(X) ** 2).mean(axis=0) * dt / np.sum(w ** 2)
    psd[1:] *= 2
    if m % 2 == 0:
        psd[-1] /= 2
    return {"f": np.fft.rfftfreq(m, dt), "psd": psd, "df": 1.0 / (m * dt),
            "n_segments": len(seg), "nan_fraction": nan_fraction}


def spectral_peaks(spec, f_drive=None, threshold=10.0, n_max=8):
    """Peaks of a power_spectrum (SPEC 7 F): local maxima above threshold x
    the median PSD (the background), located by a parabola through log PSD
    of the three top bins; power = PSD above the background summed over
    the peak's bin and its two neighbours x df (units of y^2: a sinusoid of
    amplitude a gives a^2/2, exactly on a bin, as the drive's harmonics
    are in windows of whole periods, and 98 % of it half-way between
    bins; wider sums took in the neighbouring peaks).
    A peak within one resolution df of n f_drive (n >= 1) is the drive's
    harmonic n (1: the fundamental), else harmonic None.
    Returns a list of dicts (frequency, power, harmonic), strongest first."""
    f, p, df = spec["f"], spec["psd"], spec["df"]
    bg = float(np.median(p[1:]))
    out = []
    for i in range(1, len(p) - 1):
        if not (p[i] > p[i - 1] and p[i] >= p[i + 1] and p[i] > threshold * bg):
            continue
        la, lb, lc = np.log(p[i - 1:i + 2] + 1e-300)
        den = la - 2 * lb + lc
        fp = f[i] + (0.5 * (la - lc) / den if den < 0 else 0.0) * df
        lobe = p[i - 1:i + 2]
        power = float((np.sum(lobe) - len(lobe) * bg) * df)
        n = None
        if f_drive:
            k = int(round(fp / f_drive))
            if k >= 1 and abs(fp - k * f_drive) <= df:
                n = k
        out.append({"frequency": float(fp), "power": power, "harmonic": n})
    out.sort(key=lambda e: -e["power"])
    return out[:n_max]


# --------------------------------------------------------------------------
# granular temperature
# --------------------------------------------------------------------------
def granular_temperature(x, z, u, v, xedges, zedges, n_min=20, groups=None, chunk=200):
    """Granular temperature on cells (SPEC 7 F: 2 mm x 1 mm cells,
    T = (1/(2N)) sum_i [(u_i - u_mean)^2 + (v_i - v_mean)^2]).

    x, z: (n_frames, N) centre positions (m); u, v: in-plane horizontal and
    vertical velocities (m/s); a particle belongs to the cell holding its
    centre; N counts every particle-sample of the cell over all frames, and
    u_mean, v_mean are the cell's means over them. groups: optional
    (n_frames,) integer label (e.g. the drive's phase bin): the means are
    then taken per group and cell, and the squared fluctuations pooled per
    cell, so that the coherent motion with the drive is not counted as
    temperature. Cells with N < n_min are masked (NaN). The estimator with
    the sample mean is low by the factor (N - G)/N (G groups): below
    G/n_min.
    Returns dict: T (n_z, n_x) in m^2/s^2, N (n_z, n_x), xc, zc cell
    centres (m), T_height (n_z,) the row's pooled T over its unmasked
    cells, N_height, n_min."""
    x, z, u, v = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (x, z, u, v))
    nf = x.shape[0]
    xedges, zedges = np.asarray(xedges, float), np.asarray(zedges, float)
    nx, nz = len(xedges) - 1, len(zedges) - 1
    ncell = nx * nz
    g = np.zeros(nf, dtype=int) if groups is None else np.asarray(groups, dtype=int)
    ng = int(g.max()) + 1 if len(g) else 1

    def keys(k0, k1):
        ix = np.searchsorted(xedges, x[k0:k1], side="right") - 1
        iz = np.searchsorted(zedges, z[k0:k1], side="right") - 1
        ok = (ix >= 0) & (ix < nx) & (iz >= 0) & (iz < nz)
        key = g[k0:k1, None] * ncell + iz * nx + ix
        return key[ok], ok

    size = ng * ncell
    cnt = np.zeros(size)
    su = np.zeros(size)
    sv = np.zeros(size)
    # two passes: the means first, then the squares about them (no
    # cancellation when the mean flow is much faster than the fluctuations)
    for k0 in range(0, nf, chunk):
        key, ok = keys(k0, k0 + chunk)
        cnt += np.bincount(key, minlength=size)
        su += np.bincount(key, u[k0:k0 + chunk][ok], minlength=size)
        sv += np.bincount(key, v[k0:k0 + chunk][ok], minlength=size)
    mu = su / np.maximum(cnt, 1)
    mv = sv / np.maximum(cnt, 1)
    ss = np.zeros(size)
    for k0 in range(0, nf, chunk):
        key, ok = keys(k0, k0 + chunk)
        du = u[k0:k0 + chunk][ok] - mu[key]
        dv = v[k0:k0 + chunk][ok] - mv[key]
        ss += np.bincount(key, du * du + dv * dv, minlength=size)
    n_cell = cnt.reshape(ng, nz, nx).sum(axis=0)
    ss_cell = ss.reshape(ng, nz, nx).sum(axis=0)
    keep = n_cell >= n_min
    with np.errstate(invalid="ignore", divide="ignore"):
        T = np.where(keep, ss_cell / (2 * n_cell), np.nan)
        n_row = np.where(keep, n_cell, 0).sum(axis=1)
        T_row = np.where(n_row > 0, np.where(keep, ss_cell, 0).sum(axis=1) / (2 * n_row), np.nan)
    return {"T": T, "N": n_cell, "xc": 0.5 * (xedges[1:] + xedges[:-1]),
            "zc": 0.5 * (zedges[1:] + zedges[:-1]), "T_height": T_row, "N_height": n_row,
            "n_min": n_min}


# --------------------------------------------------------------------------
# dense bands: wavelength and wavenumber
# --------------------------------------------------------------------------
def band_wavelength(phi, dz, dt, min_bands=2.0, pad=8):
    """Wavelength (m) between dense bands from the 2-D FFT of the space-time
    diagram phi[frame, slice] (SPEC 7 F wavelength between dense bands).

    Each height's time mean is removed (the static density profile of the
    bed), a Hann window applied in time and in height, the transform
    zero-padded pad x in both and the strongest peak searched at f > 0
    among wavelengths up to (height range) / min_bands (a wavelength is
    measured only if at least min_bands bands fit the range); the peak is
    located by parabolas through log power in k and in f. Resolution of the
    record: dk = 2 pi / (n_z dz), df = 1 / (n_t dt); the padding
    interpolates, it does not resolve two waves closer than that.
    Returns dict: wavelength (m), k (rad/m), frequency (Hz) of the bands,
    direction "up" / "down" (travelling with z or against it), speed (m/s,
    signed, + up), up_fraction (power at the peak's upward image over both
    images: 1 up, 0 down, 0.5 standing), dk, df."""
    phi = np.asarray(phi, dtype=float)
    nt, nzs = phi.shape
    a = phi - phi.mean(axis=0, keepdims=True)
    w = np.outer(np.hanning(nt), np.hanning(nzs))
    mt, mz = pad * nt, pad * nzs
    P = np.abs(np.fft.fft2(a * w, s=(mt, mz))) ** 2
    f = np.fft.fftfreq(mt, dt)
    k = 2 * math.pi * np.fft.fftfreq(mz, dz)
    kmin = 2 * math.pi * min_bands / (nzs * dz)
    sel = (f > 0)[:, None] & (np.abs(k) >= kmin)[None, :]
    if not sel.any():
        raise ValueError("band_wavelength: no wavenumber above %.4g rad/m" % kmin)
    Pm = np.where(sel, P, -1.0)
    i, j = np.unravel_index(int(np.argmax(Pm)), P.shape)

    def refine(vals, idx, n):
        la, lb, lc = (math.log(max(vals[(idx + o) % n], 1e-300)) for o in (-1, 0, 1))
        den = la - 2 * lb + lc
        return 0.5 * (la - lc) / den if den < 0 else 0.0

    kp = k[j] + refine(P[i, :], j, mz) * (k[1] - k[0])
    fp = f[i] + refine(P[:, j], i, mt) * (f[1] - f[0])
    # numpy's forward transform takes exp(-i(w t + k z)): a wave
    # cos(k z - w t) travelling up sits at (f > 0, k < 0)
    up = kp < 0
    other = P[(-i) % mt, j]  # (f < 0, same k): the wave of the other direction's image
    p_up, p_down = (P[i, j], other) if up else (other, P[i, j])
    lam = 2 * math.pi / abs(kp)
    return {"wavelength": lam, "k": abs(kp), "frequency": abs(fp),
            "direction": "up" if up else "down", "speed": (1 if up else -1) * abs(fp) * lam,
            "up_fraction": float(p_up / (p_up + p_down)) if p_up + p_down > 0 else float("nan"),
            "dk": 2 * math.pi / (nzs * dz), "df": 1.0 / (nt * dt)}


def scaling_length(d, rho_p, rho_f, mu_f, g=references.G, A=A_SCALING):
    """L = sqrt(A v_t / (rho_p g)) (m), v_t the single bead's terminal
    velocity (m/s) in the fluid by the Di Felice drag, eps = 1
    (references.terminal_slip; SPEC 7 F, SPEC eqs. (6)-(10)).
    Returns (L, v_t)."""
    vt = references.terminal_slip(d, rho_p, rho_f, mu_f, g=g)
    return math.sqrt(A * vt / (rho_p * g)), vt


def wavenumber(wavelength, d, rho_p, rho_f, mu_f, g=references.G, A=A_SCALING):
    """Dimensionless wavenumber k = 2 pi L / lambda (SPEC 7 F)."""
    L, _ = scaling_length(d, rho_p, rho_f, mu_f, g, A)
    return 2 * math.pi * L / wavelength


# --------------------------------------------------------------------------
# trajectories: localisation and dispersion
# --------------------------------------------------------------------------
def radius_of_gyration(x, z):
    """Localisation of a trajectory (SPEC 7 F trajectories over 6 s and
    60 s): R_g = sqrt(mean_t |r(t) - <r>|^2) in the x-z plane (m). A bead
    caged at one place keeps R_g at the cage's size whatever the duration;
    a dispersing one grows as sqrt(D T) (E[R_g^2] = 2 D T / 3 for a random
    walk of diffusivity D in each of the two directions), so R_g(60 s) /
    R_g(6 s) is about 1 localised and sqrt(10) = 3.2 diffusive.
    x, z: (n_samples,) or (n_samples, n_particles); returns R_g per column."""
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    return np.sqrt(np.mean((x - x.mean(axis=0)) ** 2 + (z - z.mean(axis=0)) ** 2, axis=0))


def msd_by_height(z, dt, edges, max_lag, fit_lags, origin_every, n_boot=200, seed=0,
                  min_particles=5, intercept=True, period=None):
    """Mean squared vertical displacement against lag, and the dispersion
    coefficient D from <|z(t0 + tau) - z(t0)|^2> = 2 D tau (SPEC 7 F),
    binned by the starting height z(t0).

    z: (n_frames, N) heights (m) sampled every dt (s); edges: the starting
    height bins (m); lags 0..max_lag (s); time origins every origin_every
    (s). D (m^2/s) is half the least-squares slope of the MSD over the lag
    window fit_lags = (tau1, tau2) (s), with an intercept when intercept
    (so that the bounded part of the displacement, the oscillation with the
    drive and the short-time ballistic part, shifts the line but not its
    slope). period (s): the drive's; both ends of the fit window are then
    moved to whole periods (tau1 up, tau2 to tau1 plus the nearest whole
    number of periods; max_lag with it). The periodic share of the MSD,
    2 [C(0) - C(tau)] with C the (even, periodic) autocovariance of the
    displacement's periodic part, is a sum of c_n (1 - cos(2 pi n tau /
    period)), whose least-squares slope over such a window is zero; over
    0.2-1.0 s at 2 Hz it put D 80 % off in tests/post/test_vibratedbed.py.
    Uncertainty: bootstrap over particles (n_boot resamples of the
    particles with replacement, each carrying all its origins: the
    origins of one particle are correlated, particles nearly not), D_se the
    bootstrap standard deviation. Bins with fewer than min_particles
    particles give NaN.
    Returns dict: lag (s), msd (n_bins, n_lags) m^2, msd_se, D, D_se
    (n_bins,), centres, n_particles, n_origins per bin, msd_all (all bins
    pooled), D_all, D_all_se, fit_lags."""
    z = np.asarray(z, dtype=float)
    nf, npart = z.shape
    if period:
        t1 = max(1, math.ceil(fit_lags[0] / period - 1e-9)) * period
        n_per = max(1, int(round((fit_lags[1] - fit_lags[0]) / period)))
        fit_lags = (t1, t1 + n_per * period)
        max_lag = max(max_lag, fit_lags[1])
    nl = int(round(max_lag / dt)) + 1
    step = max(1, int(round(origin_every / dt)))
    edges = np.asarray(edges, dtype=float)
    nb = len(edges) - 1
    S = np.zeros((npart, nb, nl))
    C = np.zeros((npart, nb))
    pidx = np.arange(npart)
    for o in range(0, nf - nl + 1, step):
        b = np.searchsorted(edges, z[o], side="right") - 1
        ok = (b >= 0) & (b < nb)
        d2 = (z[o:o + nl, ok] - z[o, ok]) ** 2
        S[pidx[ok], b[ok], :] += d2.T
        C[pidx[ok], b[ok]] += 1
    lag = dt * np.arange(nl)
    fit = (lag >= fit_lags[0] - 1e-12) & (lag <= fit_lags[1] + 1e-12)
    if fit.sum() < 2:
        raise ValueError("msd_by_height: fewer than 2 lags in the fit window %s s" % (fit_lags,))
    X = np.column_stack([lag[fit], np.ones(fit.sum())]) if intercept else lag[fit][:, None]
    pinv = np.linalg.pinv(X)

    def estimate(wts):
        # wts (B, npart) particle weights: MSD per bin and lag, then D
        num = (wts @ S.reshape(npart, -1)).reshape(len(wts), nb, nl)
        den = wts @ C
        with np.errstate(invalid="ignore", divide="ignore"):
            m = num / den[:, :, None]
            m_all = num.sum(axis=1) / den.sum(axis=1)[:, None]
        slope = np.einsum("j,bkj->bk", pinv[0], m[:, :, fit])
        slope_all = m_all[:, fit] @ pinv[0]
        return m, slope / 2, m_all, slope_all / 2

    m, D, m_all, D_all = estimate(np.ones((1, npart)))
    rng = np.random.default_rng(seed)
    draws = rng.integers(0, npart, size=(n_boot, npart))
    W = np.zeros((n_boot, npart))
    for bb in range(n_boot):
        W[bb] = np.bincount(draws[bb], minlength=npart)
    mb, Db, mab, Dab = estimate(W)
    nparts = (C > 0).sum(axis=0)
    few = nparts < min_particles
    with warnings.catch_warnings():
        # empty bins: all their resamples are NaN, masked below anyway
        warnings.simplefilter("ignore", RuntimeWarning)
        D_se = np.where(few, np.nan, np.nanstd(Db, axis=0, ddof=1))
        msd_se = np.nanstd(mb, axis=0, ddof=1)
    D = np.where(few, np.nan, D[0])
    msd = np.where(few[:, None], np.nan, m[0])
    return {"lag": lag, "msd": msd, "msd_se": msd_se, "D": D,
            "D_se": D_se, "centres": 0.5 * (edges[1:] + edges[:-1]), "edges": edges,
            "n_particles": nparts, "n_origins": C.sum(axis=0), "msd_all": m_all[0],
            "D_all": float(D_all[0]), "D_all_se": float(np.std(Dab, ddof=1)),
            "fit_lags": tuple(fit_lags), "intercept": intercept}


# --------------------------------------------------------------------------
# reading a case
# --------------------------------------------------------------------------
def read_dump_fast(path, need=("id", "x", "y", "z", "vx", "vy", "vz", "radius")):
    """(step, box, {column: array}) of a one-frame LIGGGHTS dump custom text
    file (SPEC 7 F: the scene's dump every 0.01 s), parsed with numpy (4 ms
    for 2500 beads: the scene's 6500 frames in about half a minute);
    KeyError naming the file and the column when one is missing."""
    with open(path) as fh:
        head = [fh.readline() for _ in range(9)]
        if not head[0].startswith("ITEM: TIMESTEP") or not head[8].startswith("ITEM: ATOMS"):
            raise ValueError("%s: not a LIGGGHTS dump custom text frame" % path)
        step = int(float(head[1].split()[0]))
        n = int(head[3].split()[0])
        box = [[float(s) for s in head[5 + k].split()[:2]] for k in range(3)]
        cols = head[8].split()[2:]
        data = np.array(fh.read().split(), dtype=float)
    if data.size < n * len(cols):
        raise ValueError("%s: truncated (%d of %d values)" % (path, data.size, n * len(cols)))
    data = data[:n * len(cols)].reshape(n, len(cols))
    for c in need:
        if c not in cols:
            raise KeyError("%s: dump column %r missing (the scene's dump custom must write %s)"
                           % (path, c, " ".join(need)))
    return step, np.array(box), {c: data[:, cols.index(c)] for c in need}


def dem_time_step(case, dt=None):
    """DEM time step (s) that times the dumps (SPEC 7 F, SPEC section 1):
    given, else DEM/post/dt, else caseParameters dtFluid / nDem (the
    suite's cases)."""
    if dt is not None:
        return float(dt)
    f = os.path.join(case, "DEM", "post", "dt")
    if os.path.exists(f):
        with open(f) as fh:
            return float(fh.read().split()[0])
    p = _params(case)
    for k in ("dtFluid", "nDem"):
        if k not in p:
            raise KeyError("%s: keyword %s missing and no %s: the DEM time step is needed "
                           "to time the dumps (or pass --dt)" % (p["_source"], k, f))
    return float(p["dtFluid"]) / float(p["nDem"])


def _params(case):
    # SPEC 7 F's bead and fluid (d, rhoP, rhoF, nuF): from the case that ran
    path = os.path.join(case, "caseParameters")
    if not os.path.exists(path):
        raise FileNotFoundError("%s: no such file (the case's parameters: d, rhoP, rhoF, nuF)"
                                % path)
    p = caseio.read_case_parameters(path, defaults=False)
    p["_source"] = path
    return p


def need(p, key, what):
    # a SPEC 7 F parameter the run must declare: no default stands in for it
    if key not in p:
        raise KeyError("%s: keyword %s (%s) missing" % (p.get("_source", "caseParameters"),
                                                         key, what))
    return float(p[key])


def read_base(path, time_column="time", position_column="z"):
    """(t, z_base) of the base's record (SPEC 7 F: the base oscillates
    harmonically; its record is the acceptance check): whitespace columns, '#' comments;
    the title line '# time zBase ...' (as fix print writes it) names the
    columns, else time_column / position_column are 0-based indices."""
    if not os.path.exists(path):
        raise FileNotFoundError("%s: no such file (the base's position against time; "
                                "--base-file)" % path)
    names = None
    rows = []
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                if names is None and rows == []:
                    names = s.lstrip("#").split()
                continue
            rows.append([float(v) for v in s.split()])
    if len(rows) < 8:
        raise ValueError("%s: %d rows, need at least 8" % (path, len(rows)))
    a = np.array(rows)

    def col(c):
        if isinstance(c, int) or str(c).isdigit():
            return a[:, int(c)]
        if names and c in names:
            return a[:, names.index(c)]
        raise KeyError("%s: column %r not in the title line %r" % (path, c, names))

    return col(time_column), col(position_column)


def load_case(case, dump_dir="DEM/post", pattern="dump.*.txt", dt=None, tmin=None):
    """All frames of a case (SPEC 7 F dumps) as (n_frames, N) arrays,
    sorted by id and time:
    dict t, x, z, vx, vz (float32 arrays but t), radius (N,), ids, box."""
    d = os.path.join(case, dump_dir)
    files = glob.glob(os.path.join(d, pattern))
    if not files:
        raise FileNotFoundError("%s: no dump files %s (--dump-dir, --dump-pattern)"
                                % (d, pattern))

    def step_of(f):
        nums = re.findall(r"\d+", os.path.basename(f))
        return int(nums[-1]) if nums else -1

    files.sort(key=step_of)
    dt = dem_time_step(case, dt)
    if tmin is not None:
        files = [f for f in files if step_of(f) * dt >= tmin - 1e-9]
    t, xs, zs, vxs, vzs = [], [], [], [], []
    ids0 = radius = box = None
    for f in files:
        step, bx, c = read_dump_fast(f)
        order = np.argsort(c["id"])
        if ids0 is None:
            ids0, radius, box = c["id"][order], c["radius"][order], bx
        elif len(order) != len(ids0) or np.any(c["id"][order] != ids0):
            raise ValueError("%s: the particle ids differ from the first frame's (%s): the "
                             "analysis needs a fixed set of beads" % (f, files[0]))
        t.append(step * dt)
        xs.append(c["x"][order])
        zs.append(c["z"][order])
        vxs.append(c["vx"][order])
        vzs.append(c["vz"][order])
    f32 = np.float32
    return {"t": np.array(t), "x": np.array(xs, f32), "z": np.array(zs, f32),
            "vx": np.array(vxs, f32), "vz": np.array(vzs, f32), "radius": radius,
            "ids": ids0.astype(int), "box": box, "dt_dem": dt}


# --------------------------------------------------------------------------
# the chain
# --------------------------------------------------------------------------
def analyse(data, base_t, base_z, width, thickness, d, rho_p, rho_f, mu_f, g=references.G,
            t_discard=5.0, window=3.0, n_windows=20, heights=(0.01, 0.05, 0.10),
            window_height=2e-3, cell=(2e-3, 1e-3), n_min=20, phase_bins=8,
            slice_height=2e-3, msd_bin=0.01, max_lag=3.0, fit_lags=(0.5, 2.0),
            origin_every=0.1, tags=None, n_tags=6, traj_durations=(6.0, 60.0),
            n_boot=200, x_lo=None):
    """Runs every SPEC 7 F measure on loaded frames (load_case) and the
    base's record; returns (results dict, the metrics.json entries).
    Frames and base samples before t_discard (s) are the start-up, left
    out of everything."""
    res = {}
    m = {}
    # the drive after the start-up only: a base that ramps up or starts
    # from rest would bias the amplitude
    after = np.asarray(base_t) >= t_discard - 1e-9
    if after.sum() < 8:
        raise ValueError("the base's record holds %d samples after the start-up (%g s)"
                         % (int(after.sum()), t_discard))
    base_t, base_z = np.asarray(base_t)[after], np.asarray(base_z)[after]
    base = fit_harmonic(base_t, base_z)
    f, ph, zb = base["frequency"], base["phase"], base["mean"]
    res["base"] = base
    m["baseFrequency"] = metrics.entry(f, "Hz", "drive frequency fitted to the base's record",
                                       base["frequency_se"])
    m["baseAmplitude"] = metrics.entry(base["amplitude"], "m", "drive amplitude fitted to "
                                       "the base's record", base["amplitude_se"])
    m["basePhase"] = metrics.entry(base["phase"], "rad", "drive phase at t = 0 (z_b = "
                                   "z_b0 + A sin(2 pi f t + phase))", base["phase_se"])
    m["baseMean"] = metrics.entry(zb, "m", "mean base height (the heights' origin)",
                                  base["mean_se"])
    bspec_pa = phase_average(base_t, base_z, f, ph, t_discard, window, n_windows)
    bspec = power_spectrum(bspec_pa["rows"], bspec_pa["dt"])
    bpk = spectral_peaks(bspec, f)
    m["baseSpectrumFundamental"] = metrics.entry(
        bpk[0]["frequency"] if bpk else None, "Hz", "strongest peak of the base's power "
        "spectrum (the chain's own estimate: within df of the drive)")
    res["base_spectrum"] = bspec

    t = data["t"]
    sel = t >= t_discard - 1e-9
    r = data["radius"]
    dt = float(np.median(np.diff(t)))
    res["windows"] = {}
    for h in heights:
        z0, z1 = zb + h - 0.5 * window_height, zb + h + 0.5 * window_height
        phi, v = window_series(data["z"], data["vz"], r, z0, z1, width, thickness)
        ent = {"phi": phi, "v": v}
        for name, y in (("phi", phi), ("v", v)):
            pa = phase_average(t, y, f, ph, t_discard, window, n_windows)
            sp = power_spectrum(pa["rows"], pa["dt"])
            pk = spectral_peaks(sp, f)
            amps = harmonic_amplitudes(pa["tau"], pa["mean"], f)
            ent[name + "_pa"], ent[name + "_spec"], ent[name + "_peaks"] = pa, sp, pk
            tag = "%s%dmm" % ("phiWindow" if name == "phi" else "vzWindow", round(h * 1e3))
            unit = "-" if name == "phi" else "m/s"
            wm = np.nanmean(pa["rows"], axis=1)
            m[tag + "Mean"] = metrics.entry(float(np.nanmean(wm)), unit,
                                            "time mean over the phase-matched windows, window "
                                            "centred %.3g m above the mean base" % h,
                                            float(np.nanstd(wm, ddof=1) / math.sqrt(len(wm))))
            m[tag + "Amplitude1"] = metrics.entry(amps[0][0], unit, "amplitude at the drive "
                                                  "frequency of the phase average", amps[0][1])
            m[tag + "Peaks"] = metrics.entry(pk, "Hz; power in (%s)^2" % unit,
                                             "spectral peaks (harmonic: n of n f, None if "
                                             "none within df = %.4g Hz)" % sp["df"])
        res["windows"][h] = ent

    # space-time diagram and dense bands
    top = float(np.max(data["z"][sel])) + r.max()
    edges = zb + np.arange(0.0, top - zb + slice_height, slice_height)
    st = space_time(data["z"][sel], r, edges, width, thickness)
    res["space_time"] = {"t": t[sel], "edges": edges - zb, "phi": st}
    # bands inside the bed: the slices below 90 % of the mean bed height
    prof = st.mean(axis=0)
    hz = 0.5 * (edges[1:] + edges[:-1]) - zb
    bed = hz < 0.9 * 2 * np.sum(prof * hz) / max(np.sum(prof), 1e-300)
    try:
        bw = band_wavelength(st[:, bed], slice_height, dt)
        L, vt = scaling_length(d, rho_p, rho_f, mu_f, g)
        bw["k_star"] = 2 * math.pi * L / bw["wavelength"]
        bw["L"], bw["v_t"] = L, vt
        res["bands"] = bw
        m["bandWavelength"] = metrics.entry(bw["wavelength"], "m", "wavelength between dense "
                                            "bands, 2-D FFT of the space-time solid fraction "
                                            "(dk = %.3g rad/m)" % bw["dk"])
        m["bandWavenumber"] = metrics.entry(bw["k_star"], "-", "k = 2 pi L / lambda, L = "
                                            "sqrt(A v_t / (rho_p g)) = %.4g m, v_t = %.4g m/s"
                                            % (L, vt))
        m["bandFrequency"] = metrics.entry(bw["frequency"], "Hz", "frequency of the bands")
        m["bandSpeed"] = metrics.entry(bw["speed"], "m/s", "phase speed of the bands (+ up)")
    except ValueError as e:
        res["bands"] = None
        m["bandWavelength"] = metrics.entry(None, "m", "no band wavelength: %s" % e)

    # granular temperature
    xlo = data["box"][0, 0] if x_lo is None else x_lo
    dzc, dxc = cell
    xedges = xlo + dxc * np.arange(int(round(width / dxc)) + 1)
    zedges = zb + np.arange(0.0, top - zb + dzc, dzc)
    # SPEC's T about each cell's time mean (the figure's), and about the
    # cell's mean in each of phase_bins drive-phase bins: the bed's coherent
    # heave with the drive counts as temperature in the first, not in the
    # second
    th = (2 * math.pi * f * t[sel] + ph) % (2 * math.pi)
    for nb in (1, phase_bins) if phase_bins > 1 else (1,):
        groups = np.minimum((th / (2 * math.pi) * nb).astype(int), nb - 1) if nb > 1 else None
        gt = granular_temperature(data["x"][sel], data["z"][sel], data["vx"][sel],
                                  data["vz"][sel], xedges, zedges, n_min=n_min, groups=groups)
        gt["zc"] = gt["zc"] - zb
        key = "temperatureHeight" + ("" if nb == 1 else "Phase%d" % nb)
        res["temperature" + ("" if nb == 1 else "_phase")] = gt
        m[key] = metrics.entry(
            {"height": gt["zc"], "T": gt["T_height"], "N": gt["N_height"]}, "m; m^2/s^2; -",
            "granular temperature against height above the mean base (%g x %g m cells, cells "
            "with N < %d masked, fluctuations about the %s)" % (
                dzc, dxc, n_min, "cell's time mean" if nb == 1 else
                "cell's mean in each of %d drive-phase bins" % nb))

    # trajectories and dispersion
    zs = data["z"][sel].astype(float) - zb
    xs = data["x"][sel].astype(float)
    ts = t[sel]
    if tags is None:
        # one bead near each of n_tags evenly spaced quantiles of the
        # starting height, the one nearest the channel's middle among those
        # within a diameter of it (clear of the side walls)
        tags_idx = []
        for q in np.quantile(zs[0], np.linspace(0.05, 0.95, n_tags)):
            near = np.flatnonzero(np.abs(zs[0] - q) < 2 * r.max())
            if len(near) == 0:
                near = np.array([int(np.argmin(np.abs(zs[0] - q)))])
            tags_idx.append(int(near[np.argmin(np.abs(xs[0, near] - xs[0].mean()))]))
    else:
        idmap = {int(i): k for k, i in enumerate(data["ids"])}
        tags_idx = [idmap[int(i)] for i in tags]
    traj = {"ids": data["ids"][tags_idx], "t": ts, "x": xs[:, tags_idx], "z": zs[:, tags_idx],
            "Rg": {}}
    for T in traj_durations:
        n = min(len(ts), int(round(T / dt)) + 1)
        traj["Rg"][T] = {"duration": (n - 1) * dt, "Rg": radius_of_gyration(xs[:n, tags_idx],
                                                                           zs[:n, tags_idx])}
    res["trajectories"] = traj
    m["localisation"] = metrics.entry(
        {"ids": traj["ids"], "z0": zs[0, tags_idx],
         "Rg": {"%g" % T: traj["Rg"][T]["Rg"] for T in traj_durations},
         "duration": {"%g" % T: traj["Rg"][T]["duration"] for T in traj_durations}},
        "m", "radius of gyration of the tagged particles' trajectories (x-z plane)")
    edges_m = np.arange(0.0, float(zs[0].max()) + msd_bin, msd_bin)
    md = msd_by_height(zs, dt, edges_m, max_lag, fit_lags, origin_every, n_boot=n_boot,
                       period=1.0 / f)
    res["msd"] = md
    m["dispersionHeight"] = metrics.entry(
        {"height": md["centres"], "D": md["D"], "D_se": md["D_se"],
         "n_particles": md["n_particles"]}, "m; m^2/s; m^2/s; -",
        "vertical dispersion coefficient against starting height, MSD slope / 2 over lags "
        "%.4g-%.4g s (whole drive periods), bootstrap over particles" % md["fit_lags"])
    m["dispersion"] = metrics.entry(md["D_all"], "m^2/s", "vertical dispersion coefficient "
                                    "of the whole bed", md["D_all_se"])
    m["windowsUsed"] = metrics.entry(res["windows"][heights[0]]["phi_pa"]["n_windows"], "-",
                                     "phase-matched windows of %.4g s after %g s" % (
                                         res["windows"][heights[0]]["phi_pa"]["length"],
                                         t_discard))
    return res, m


def figures(res, data, outdir, n_snap=8):
    """Every SPEC 7 F figure into outdir (snapshots over one drive period
    coloured by vertical velocity, space-time diagram, phase averages and
    spectra, temperature map and profile, trajectories and MSD); returns
    the paths."""
    from . import plots  # noqa: F401  (Agg backend)
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    out = []
    f, ph, zb = res["base"]["frequency"], res["base"]["phase"], res["base"]["mean"]
    t = data["t"]
    h0 = sorted(res["windows"])[0]
    t0 = res["windows"][h0]["phi_pa"]["starts"][0]

    # contact sheet over one drive period
    idx = [int(np.argmin(np.abs(t - (t0 + k / (n_snap * f))))) for k in range(n_snap)]
    vmax = max(float(np.max(np.abs(data["vz"][idx]))), 1e-12)
    fig, axs = plt.subplots(1, n_snap, figsize=(1.6 * n_snap, 6), sharey=True)
    for ax, i in zip(np.atleast_1d(axs), idx):
        dmm = 2e3 * data["radius"]
        ec = EllipseCollection(dmm, dmm, 0, units="xy", offsets=np.column_stack(
            [1e3 * data["x"][i], 1e3 * (data["z"][i] - zb)]), offset_transform=ax.transData,
            cmap="coolwarm", clim=(-vmax, vmax))
        ec.set_array(np.asarray(data["vz"][i], dtype=float))
        ax.add_collection(ec)
        ax.set_xlim(1e3 * data["box"][0, 0], 1e3 * data["box"][0, 1])
        ax.set_ylim(-5, 1e3 * (float(np.max(data["z"])) - zb) + 2)
        ax.set_aspect("equal")
        ax.set_title("phase %.0f\u00b0" % (((2 * math.pi * f * t[i] + ph) % (2 * math.pi))
                                            * 180 / math.pi), fontsize=8)
        ax.set_xlabel("x (mm)", fontsize=7)
    np.atleast_1d(axs)[0].set_ylabel("height above the mean base (mm)")
    fig.colorbar(ec, ax=axs, label="vertical velocity (m/s)", shrink=0.6)
    out.append(os.path.join(outdir, "snapshots.png"))
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)

    # space-time diagram
    st = res["space_time"]
    fig, ax = plt.subplots(figsize=(8, 4))
    im = ax.pcolormesh(st["t"], 1e3 * 0.5 * (st["edges"][1:] + st["edges"][:-1]), st["phi"].T,
                       shading="nearest", cmap="viridis")
    fig.colorbar(im, ax=ax, label="solid fraction")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("height above the mean base (mm)")
    b = res.get("bands")
    ax.set_title("space-time solid fraction" + (
        ": bands lambda = %.3g mm, k = %.3g, %s" % (1e3 * b["wavelength"], b["k_star"],
                                                   b["direction"]) if b else ""), fontsize=9)
    out.append(os.path.join(outdir, "space_time.png"))
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)

    # phase averages and spectra
    hs = sorted(res["windows"])
    fig, axs = plt.subplots(2, 2, figsize=(10, 7))
    for h in hs:
        w = res["windows"][h]
        for col, name, lab in ((0, "phi", "solid fraction"), (1, "v", "vertical velocity (m/s)")):
            pa = w[name + "_pa"]
            ax = axs[0, col]
            ax.plot(pa["phase"] * 180 / math.pi, pa["mean"], label="%g cm" % (100 * h))
            ax.fill_between(pa["phase"] * 180 / math.pi, pa["mean"] - pa["se"],
                            pa["mean"] + pa["se"], alpha=0.3)
            ax.set_xlabel("drive phase (deg; 0: base at its mean, moving up)")
            ax.set_ylabel(lab)
            sp = w[name + "_spec"]
            ln, = axs[1, col].semilogy(sp["f"][1:], sp["psd"][1:], label="%g cm" % (100 * h))
            for pk in w[name + "_peaks"]:
                i = int(np.argmin(np.abs(sp["f"] - pk["frequency"])))
                axs[1, col].plot(pk["frequency"], sp["psd"][i], "o" if pk["harmonic"] else "x",
                                 color=ln.get_color(), ms=5, mfc="none")
            axs[1, col].set_xlabel("frequency (Hz; df = %.3g Hz)" % sp["df"])
            axs[1, col].set_ylabel("PSD of the %s (per Hz)" % lab.split(" (")[0])
    for ax in axs[1]:
        for n in range(1, 6):
            ax.axvline(n * f, color="k", lw=0.5, ls=":")
    for ax in axs.ravel():
        ax.legend(fontsize=7)
    pa0 = res["windows"][hs[0]]["phi_pa"]
    fig.suptitle("phase-matched averages (%d windows of %.3g s, +- SE) and Hann-windowed "
                 "spectra; dotted: n f; o: peak at a harmonic, x: other peak"
                 % (pa0["n_windows"], pa0["length"]), fontsize=9)
    fig.tight_layout()
    out.append(os.path.join(outdir, "windows.png"))
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)

    # granular temperature
    gt = res["temperature"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8, 6), gridspec_kw={"width_ratios": [2, 1]})
    im = ax.pcolormesh(1e3 * gt["xc"], 1e3 * gt["zc"], np.ma.masked_invalid(gt["T"]),
                       shading="nearest", cmap="magma")
    fig.colorbar(im, ax=ax, label="granular temperature (m$^2$/s$^2$)")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("height above the mean base (mm)")
    ax.set_title("cells with N < %d blank" % gt["n_min"], fontsize=8)
    bx.plot(gt["T_height"], 1e3 * gt["zc"], "o-", ms=2, label="about the time mean")
    if res.get("temperature_phase") is not None:
        gp = res["temperature_phase"]
        bx.plot(gp["T_height"], 1e3 * gp["zc"], "s-", ms=2, label="about phase-bin means")
    bx.set_xlabel("T (m$^2$/s$^2$)")
    bx.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    bx.legend(fontsize=7)
    out.append(os.path.join(outdir, "temperature.png"))
    fig.tight_layout()
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)

    # trajectories and MSD
    tr = res["trajectories"]
    durs = sorted(tr["Rg"])
    fig, axs = plt.subplots(1, len(durs) + 1, figsize=(4 * (len(durs) + 1), 5))
    for ax, T in zip(axs, durs):
        n = min(len(tr["t"]), int(round(T / (tr["t"][1] - tr["t"][0]))) + 1)
        for k in range(tr["x"].shape[1]):
            ax.plot(1e3 * tr["x"][:n, k], 1e3 * tr["z"][:n, k], lw=0.6,
                    label="id %d, R_g %.2g mm" % (tr["ids"][k], 1e3 * tr["Rg"][T]["Rg"][k]))
        ax.set_title("tagged particles over %.3g s" % tr["Rg"][T]["duration"], fontsize=9)
        ax.set_xlim(1e3 * data["box"][0, 0], 1e3 * data["box"][0, 1])
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("height above the mean base (mm)")
        ax.legend(fontsize=6)
    md = res["msd"]
    ax = axs[-1]
    for k in range(len(md["D"])):
        if np.isfinite(md["D"][k]):
            ax.plot(md["lag"], md["msd"][k], lw=0.8, label="z0 %.3g cm: D %.2g +- %.1g" % (
                100 * md["centres"][k], md["D"][k], md["D_se"][k]))
    ax.axvspan(*md["fit_lags"], color="0.9")
    ax.set_xlabel("lag (s)")
    ax.set_ylabel("mean squared vertical displacement (m$^2$)")
    ax.legend(fontsize=6)
    fig.tight_layout()
    out.append(os.path.join(outdir, "trajectories.png"))
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)
    return out


def main(argv=None):
    # SPEC 7 F outputs of one case: metrics.json and the figures
    ap = argparse.ArgumentParser(prog="python3 -m granularpost.vibratedbed",
                                 description="SPEC 7 F measures of a vibrated-bed case")
    ap.add_argument("case")
    ap.add_argument("-o", "--outdir", default=None, help="default CASE/results")
    ap.add_argument("--dump-dir", default="DEM/post", help="relative to CASE")
    ap.add_argument("--dump-pattern", default="dump.*.txt")
    ap.add_argument("--base-file", default="DEM/post/base.dat",
                    help="the base's position against time, relative to CASE")
    ap.add_argument("--base-columns", default="time,zBase",
                    help="time and position columns: names of the '#' title line or 0-based "
                         "indices")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step (s)")
    ap.add_argument("--t-discard", type=float, default=5.0, help="start-up discarded (s)")
    ap.add_argument("--window", type=float, default=3.0, help="ensemble window (s)")
    ap.add_argument("--n-windows", type=int, default=20)
    ap.add_argument("--heights", default="0.01,0.05,0.10", help="window centres above the "
                    "mean base (m)")
    ap.add_argument("--width", type=float, default=None, help="channel width (m); default "
                    "caseParameters width, else the dump box's x extent")
    ap.add_argument("--thickness", type=float, default=None, help="channel thickness (m); "
                    "default caseParameters thickness, else the dump box's y extent")
    ap.add_argument("--n-min", type=int, default=20, help="temperature: fewest samples of a "
                    "cell")
    ap.add_argument("--phase-bins", type=int, default=8, help="temperature: also about the "
                    "means in this many drive-phase bins (1: not)")
    ap.add_argument("--fit-lags", default="0.5,2.0", help="MSD fit window (s)")
    ap.add_argument("--max-lag", type=float, default=3.0)
    ap.add_argument("--tags", default=None, help="ids of the tagged particles (comma list)")
    a = ap.parse_args(argv)
    try:
        p = _params(a.case)
        d = need(p, "d", "bead diameter")
        rho_p = need(p, "rhoP", "bead density")
        rho_f = need(p, "rhoF", "fluid density")
        mu_f = need(p, "nuF", "fluid kinematic viscosity") * rho_f
        tc, zc = a.base_columns.split(",")
        bt, bz = read_base(os.path.join(a.case, a.base_file), tc, zc)
        data = load_case(a.case, a.dump_dir, a.dump_pattern, a.dt)
        box = data["box"]
        width = a.width or (float(p["width"]) if "width" in p else box[0, 1] - box[0, 0])
        thick = a.thickness or (float(p["thickness"]) if "thickness" in p
                                else box[1, 1] - box[1, 0])
        g = 9.81
        gfile = os.path.join(a.case, "constant", "g")
        if os.path.exists(gfile):
            from . import foamio
            g = foamio.gravity(a.case)
        res, m = analyse(data, bt, bz, width, thick, d, rho_p, rho_f, mu_f, g=g,
                         t_discard=a.t_discard, window=a.window, n_windows=a.n_windows,
                         heights=[float(h) for h in a.heights.split(",")], n_min=a.n_min,
                         phase_bins=a.phase_bins,
                         fit_lags=tuple(float(v) for v in a.fit_lags.split(",")),
                         max_lag=a.max_lag,
                         tags=[int(v) for v in a.tags.split(",")] if a.tags else None)
    except (OSError, KeyError, ValueError) as e:
        sys.stderr.write("vibratedbed: %s\n" % (e.args[0] if isinstance(e, KeyError) else e))
        return 1
    for key, unit in (("baseFrequency", "Hz"), ("baseAmplitude", "m")):
        if key in p:
            m[key + "Nominal"] = metrics.entry(float(p[key]), unit, "the case's drive setting")
    m["channel"] = metrics.entry({"width": width, "thickness": thick}, "m",
                                 "window volume = window height x width x thickness")
    outdir = a.outdir or os.path.join(a.case, "results")
    os.makedirs(outdir, exist_ok=True)
    path = metrics.write(outdir, "vibratedbed", a.case, m)
    figs = figures(res, data, outdir)
    print("vibratedbed: base %.9g Hz, %.6g m; %s; %s" % (
        res["base"]["frequency"], res["base"]["amplitude"], path, ", ".join(figs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
