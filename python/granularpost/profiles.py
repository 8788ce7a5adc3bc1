"""Per-case profiles and series: solid concentration across the pipe, solid
flow rate versus time, pressure along the pipe."""

import math
import os

import numpy as np

from . import caseio


# --------------------------------------------------------------------------
# solid concentration across the pipe
# --------------------------------------------------------------------------
def sphere_slice_volume(c, r, a, b):
    """Volume of spheres (centres c, radii r) between the planes a < b
    (perpendicular to the coordinate c).  Vectorised over c, r, a, b."""
    u = np.clip(a - c, -r, r)
    v = np.clip(b - c, -r, r)
    return math.pi * (r ** 2 * (v - u) - (v ** 3 - u ** 3) / 3.0)


def strip_volumes(frame, geom, n_strips=20, split=True):
    """Solid volume in each of n_strips long strips parallel to the axis.

    split=True: each sphere's volume is divided exactly among the strips it
    overlaps (planar slices of a sphere); split=False: centre counting."""
    xt = frame.pos[:, geom.trans] - geom.lo
    r = frame.radius
    edges = np.linspace(0.0, geom.W, n_strips + 1)
    if split:
        vol = sphere_slice_volume(xt[:, None], r[:, None], edges[None, :-1], edges[None, 1:])
        return vol.sum(axis=0)
    vp = 4.0 / 3.0 * math.pi * r ** 3
    idx = np.clip((xt / geom.W * n_strips).astype(int), 0, n_strips - 1)
    return np.bincount(idx, weights=vp, minlength=n_strips)


def strip_axial_velocity(frame, geom, n_strips=20, rho_p=None):
    """Mass-weighted mean axial particle velocity per strip (centre binning);
    NaN where a strip holds no particle."""
    xt = frame.pos[:, geom.trans] - geom.lo
    m = frame.mass(rho_p if rho_p is not None else geom.rho_p)
    va = frame.vel[:, geom.axis]
    idx = np.clip((xt / geom.W * n_strips).astype(int), 0, n_strips - 1)
    mm = np.bincount(idx, weights=m, minlength=n_strips)
    mv = np.bincount(idx, weights=m * va, minlength=n_strips)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mm > 0, mv / np.where(mm > 0, mm, 1), np.nan), mm


def concentration_profile(frames, geom, n_strips=20, split=True):
    """Time-averaged solid volume fraction profile across the pipe.

    Returns a dict of arrays: centre (m), xi (centre / W), phi (mean solid
    volume fraction, strip volume = L * W/n * d), phi_std (std over frames),
    phi_se (std / sqrt(frames)), phi_norm (phi / mean(phi)), alpha
    (phi / 0.64), vaxial (time- and mass-weighted axial velocity)."""
    if not frames:
        raise ValueError("no frames to average")
    dw = geom.W / n_strips
    strip_vol = geom.L * dw * geom.d
    phis = []
    mv = np.zeros(n_strips)
    mm = np.zeros(n_strips)
    for fr in frames:
        phis.append(strip_volumes(fr, geom, n_strips, split) / strip_vol)
        v, m = strip_axial_velocity(fr, geom, n_strips)
        mv += np.nan_to_num(v) * m
        mm += m
    phis = np.array(phis)
    phi = phis.mean(axis=0)
    centre = (np.arange(n_strips) + 0.5) * dw
    mean_phi = phi.mean()
    with np.errstate(invalid="ignore", divide="ignore"):
        vax = np.where(mm > 0, mv / np.where(mm > 0, mm, 1), np.nan)
    return {
        "centre": centre,
        "xi": centre / geom.W,
        "phi": phi,
        "phi_std": phis.std(axis=0, ddof=1) if len(phis) > 1 else np.zeros(n_strips),
        "phi_se": (phis.std(axis=0, ddof=1) / math.sqrt(len(phis))) if len(phis) > 1
        else np.zeros(n_strips),
        "phi_norm": phi / mean_phi if mean_phi > 0 else phi * np.nan,
        "alpha": phi / caseio.PHI_RANDOM_CLOSE,
        "vaxial": vax,
        "n_frames": len(frames),
        "t_first": frames[0].time,
        "t_last": frames[-1].time,
    }


# --------------------------------------------------------------------------
# solid flow rate
# --------------------------------------------------------------------------
def flow_rate_series(frames, geom, ugas=None):
    """Solid mass flow rate through a cross-section of a periodic pipe.

    Q(t) = sum_i m_i v_axial,i / L  (kg/s)   (mean over all cross-sections)
    Q*(t) = Q / (sum_i m_i Ugas / L)         (dimensionless)
    ``ugas`` is a number or a function of time (a velocity schedule)."""
    t = np.array([fr.time for fr in frames], dtype=float)
    q = np.empty(len(frames))
    qref = np.empty(len(frames))
    vmean = np.empty(len(frames))
    uarr = np.empty(len(frames))
    for k, fr in enumerate(frames):
        m = fr.mass(geom.rho_p)
        va = fr.vel[:, geom.axis]
        q[k] = np.sum(m * va) / geom.L
        ug = ugas(fr.time) if callable(ugas) else (float(ugas) if ugas is not None else np.nan)
        qref[k] = np.sum(m) * ug / geom.L
        uarr[k] = ug
        vmean[k] = np.sum(m * va) / np.sum(m) if len(m) else np.nan
    with np.errstate(invalid="ignore", divide="ignore"):
        qstar = q / qref
    return {"time": t, "Q": q, "Qstar": qstar, "Qref": qref, "vmean": vmean, "Ugas": uarr}


def step_schedule(u0, u1, step, interval, t0, back=True):
    """Gas velocity schedule of the hysteresis runs: U = u0 until t0, then
    one step of ``step`` every ``interval`` towards u1 (up, or down when u1 <
    u0), then (back=True, the loop) back to u0 the same way.  Returns a
    function of time and the list of (t_begin, t_end, U, path) plateaus;
    path is the direction the velocity moved to reach the plateau ('up' or
    'down'; the first plateau, at u0, is named after the first move)."""
    sign = 1.0 if u1 >= u0 else -1.0
    nsteps = int(round(abs(u1 - u0) / step))
    first = "up" if sign > 0 else "down"
    other = "down" if sign > 0 else "up"
    plateaus = []
    t = t0
    for k in range(nsteps + 1):
        plateaus.append((t, t + interval, u0 + sign * k * step, first))
        t += interval
    if back:
        for k in range(nsteps - 1, -1, -1):
            plateaus.append((t, t + interval, u0 + sign * k * step, other))
            t += interval
    plateaus[-1] = (plateaus[-1][0], float("inf"), plateaus[-1][2], plateaus[-1][3])

    def u_of_t(tt):
        if tt < t0:
            return u0
        for a, b, u, _ in plateaus:
            if a <= tt < b:
                return u
        return plateaus[-1][2]

    return u_of_t, plateaus


def read_schedule_csv(path):
    """Schedule CSV with columns time,Ugas (piecewise constant from each
    time on; comment lines, a units line among them, skipped).  Returns a
    function of time."""
    from . import csvio
    rows = csvio.read_csv(path)
    ts = np.array([float(r["time"]) for r in rows])
    us = np.array([float(r["Ugas"]) for r in rows])

    def u_of_t(tt):
        k = np.searchsorted(ts, tt + 1e-12, side="right") - 1
        return float(us[max(k, 0)])

    return u_of_t


# --------------------------------------------------------------------------
# pressure along the pipe
# --------------------------------------------------------------------------
def read_cell_centres(case, time_dir=None):
    cands = []
    if time_dir:
        cands.append(os.path.join(time_dir, "C"))
    cands.append(os.path.join(case, "0", "C"))
    cands += [os.path.join(d, "C") for _, d in caseio.foam_time_dirs(case)]
    for c in cands:
        if os.path.exists(c):
            return caseio.read_foam_field(c)
    raise FileNotFoundError("no cell centres C in %s; run `postProcess -func "
                            "writeCellCentres` in the fluid case" % case)


def axial_average(values, axial_coord, tol=None):
    """Average values over cells that share an axial coordinate (uniform
    meshes: a cross-section).  Returns (positions, means, counts)."""
    a = np.asarray(axial_coord, dtype=float)
    if tol is None:
        span = np.ptp(a) if a.size else 1.0
        tol = 1e-6 * max(span, 1e-12)
    key = np.round(a / tol).astype(np.int64)
    uniq, inv = np.unique(key, return_inverse=True)
    cnt = np.bincount(inv)
    s = np.bincount(inv, weights=values)
    pos = np.bincount(inv, weights=a) / cnt
    return pos, s / cnt, cnt


def pressure_along_pipe(case, geom, field="p", rho=1.205, kinematic=True,
                        tmin=None, tmax=None, n_bins=None):
    """Cross-section averaged pressure versus axial position.

    Returns dict: x (axial positions), times, p (times x positions, Pa), and
    p_mean (time-average over times >= tmin); p_step_mean and p_step_rms
    (mean and rms fluctuation over every fluid step, from the fieldAverage
    fields <field>Mean/<field>Prime2Mean of the latest time; None without
    them).  kinematic=True multiplies the
    field by rho (p/rho -> Pa).  n_bins: average in n_bins axial bins instead
    of by unique cell-centre coordinates (for non-uniform meshes)."""
    times = [(t, d) for t, d in caseio.foam_time_dirs(case)
             if os.path.exists(os.path.join(d, field))]
    if not times:
        raise FileNotFoundError("no time directory with field %r in %s" % (field, case))
    C = None
    rows = []
    tlist = []
    xs = None

    def section_means(values):
        ax = C[:, geom.axis]
        if n_bins:
            lo, hi = ax.min(), ax.max()
            edges = np.linspace(lo, hi + 1e-12 * max(1, abs(hi)), n_bins + 1)
            idx = np.clip(np.searchsorted(edges, ax, side="right") - 1, 0, n_bins - 1)
            cnt = np.bincount(idx, minlength=n_bins)
            with np.errstate(invalid="ignore", divide="ignore"):
                # position of a bin: mean axial coordinate of its cells
                x = np.bincount(idx, weights=ax, minlength=n_bins) / cnt
                pm = np.bincount(idx, weights=values, minlength=n_bins) / cnt
            return x, pm
        x, pm, _ = axial_average(values, ax)
        return x, pm

    scale = rho if kinematic else 1.0
    for t, d in times:
        if C is None or os.path.exists(os.path.join(d, "C")):
            C = read_cell_centres(case, d)
        p = caseio.read_foam_field(os.path.join(d, field), ncells=len(C))
        if p.ndim > 1:
            raise ValueError("%s is not a scalar field" % field)
        x, pm = section_means(p * scale)
        if xs is not None and len(x) != len(xs):
            raise ValueError("mesh changed between time directories")
        xs = x
        rows.append(pm)
        tlist.append(t)
    # the average over every fluid step (fieldAverage function object of the
    # conveying cases: <field>Mean, <field>Prime2Mean at the latest time)
    step_mean = step_rms = None
    last = times[-1][1]
    if os.path.exists(os.path.join(last, field + "Mean")):
        pmn = caseio.read_foam_field(os.path.join(last, field + "Mean"), ncells=len(C))
        _, step_mean = section_means(pmn * scale)
        p2 = os.path.join(last, field + "Prime2Mean")
        if os.path.exists(p2):
            var = caseio.read_foam_field(p2, ncells=len(C)) * scale ** 2
            _, step_rms = section_means(np.sqrt(np.maximum(var, 0.0)))
    P = np.array(rows)
    tarr = np.array(tlist)
    sel = np.ones(len(tarr), dtype=bool)
    if tmin is not None:
        sel &= tarr >= tmin - 1e-12
    if tmax is not None:
        sel &= tarr <= tmax + 1e-12
    if not sel.any():
        sel[:] = True
    return {"x": xs, "times": tarr, "p": P, "p_mean": P[sel].mean(axis=0),
            "averaged_times": tarr[sel], "p_step_mean": step_mean, "p_step_rms": step_rms}
