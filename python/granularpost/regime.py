"""Flow-regime metrics and classifier (see tutorials/tools/README.md).

Metrics of one particle snapshot (all dimensionless):

* ``axial_cv``: coefficient of variation (std/mean) of the solid volume in
  ``n_axial`` equal bins along the pipe (default 20 bins, 5 cm for L = 1 m).
* ``axial_cv_poisson``: the CV a uniformly random field gives by counting
  noise alone, sqrt((n_axial - 1) / N).
* ``axial_cv_excess``: sqrt(max(axial_cv^2 - axial_cv_poisson^2, 0)), the
  non-uniformity beyond counting noise.
* ``asymmetry``: (pipe centre - solid centroid across the pipe) / W; for a
  horizontal pipe with gravity -y, positive means solids sit toward the
  bottom (0 symmetric, 0.5 - h/(2W) for a layer of height h on the bottom).
* clusters: particles i, j are connected when their centre distance is
  below ``contact_factor`` (default 1.05) times r_i + r_j (periodic along
  the axis).  ``largest_fraction`` is the share of all particles in the
  largest cluster, ``largest_length`` its axial extent (m, periodic,
  including one diameter) and ``largest_length_L``, ``largest_length_W`` that
  length over L and W, ``largest_coverage`` the fraction of the pipe width
  covered by the union of its particles' transverse extents [x - r, x + r].
* ``contact_fraction``: fraction of particles with at least one neighbour
  within the contact distance; ``coordination``: mean number of neighbours.
"""

import math
from collections import Counter

import numpy as np

try:  # optional acceleration
    from scipy.spatial import cKDTree as _KDTree
    from scipy.sparse import coo_matrix as _coo
    from scipy.sparse.csgraph import connected_components as _cc
except Exception:  # pragma: no cover - scipy absent
    _KDTree = None

THRESHOLDS = {
    # spanning cluster = plug (vertical) / slug (horizontal)
    "span_coverage": 0.8,       # largest cluster covers >= 80 % of the width
    "span_fraction": 0.2,       # ... and holds >= 20 % of the particles
    # dispersed (vertical)
    "dispersed_cv_excess": 0.3,  # axial non-uniformity below this
    "dispersed_fraction": 0.1,   # largest cluster below 10 % of particles
    # horizontal
    "asymmetry": 0.15,           # centroid offset toward the bottom (of W)
    "dune_cv_excess": 0.3,       # bottom layer non-uniform along the pipe
    # time aggregation: a label needs more than this share of the frames
    "majority": 0.5,
}

VERTICAL_LABELS = ("dispersed", "plug", "transition")
HORIZONTAL_LABELS = ("homogeneous", "stratified", "moving dunes", "slug")


def neighbour_pairs(pos, radius, L, axis, factor=1.05):
    """Pairs (i, j), i < j, with |x_i - x_j| < factor (r_i + r_j), the
    coordinate ``axis`` periodic with period L."""
    pos = np.asarray(pos, dtype=float)
    n = len(pos)
    if n < 2:
        return np.zeros((0, 2), dtype=int)
    rmax = float(np.max(radius))
    cutoff = factor * 2.0 * rmax
    if _KDTree is not None:
        p = pos.copy()
        lo = np.min(p, axis=0) - 1.0
        p -= lo
        box = np.max(p, axis=0) + 10.0 * cutoff + 1.0
        # periodic along the axis: shift into [0, L)
        p[:, axis] = np.mod(p[:, axis] - p[:, axis].min(), L)
        box[axis] = L
        try:
            tree = _KDTree(p, boxsize=box)
        except ValueError:
            tree = _KDTree(p, boxsize=box + 1e-9)
        pairs = tree.query_pairs(cutoff, output_type="ndarray")
        if len(pairs) == 0:
            return np.zeros((0, 2), dtype=int)
        d = p[pairs[:, 0]] - p[pairs[:, 1]]
        d[:, axis] -= L * np.round(d[:, axis] / L)
        dist = np.sqrt(np.sum(d * d, axis=1))
        keep = dist < factor * (radius[pairs[:, 0]] + radius[pairs[:, 1]])
        return pairs[keep]
    out = []
    chunk = 512
    for s in range(0, n, chunk):
        a = pos[s:s + chunk]
        d = a[:, None, :] - pos[None, :, :]
        d[:, :, axis] -= L * np.round(d[:, :, axis] / L)
        dist = np.sqrt(np.sum(d * d, axis=2))
        lim = factor * (radius[s:s + chunk, None] + radius[None, :])
        ii, jj = np.nonzero(dist < lim)
        ii = ii + s
        keep = ii < jj
        out.append(np.column_stack([ii[keep], jj[keep]]))
    return np.concatenate(out) if out else np.zeros((0, 2), dtype=int)


def connected_labels(n, pairs):
    """Connected-component labels of n nodes joined by pairs."""
    if len(pairs) == 0:
        return np.arange(n)
    if _KDTree is not None:
        g = _coo((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        return _cc(g, directed=False)[1]
    lab = np.arange(n)
    i, j = pairs[:, 0], pairs[:, 1]
    while True:
        m = np.minimum(lab[i], lab[j])
        new = lab.copy()
        np.minimum.at(new, i, m)
        np.minimum.at(new, j, m)
        new = new[new]  # pointer jumping
        if np.array_equal(new, lab):
            return lab
        lab = new


def periodic_extent(x, L):
    """Smallest arc of a circle of length L containing all points x."""
    if len(x) <= 1:
        return 0.0
    s = np.sort(np.mod(x, L))
    gaps = np.diff(np.concatenate([s, [s[0] + L]]))
    return float(L - gaps.max())


def interval_union_length(lo, hi, a, b):
    """Length of the union of intervals [lo_i, hi_i] clipped to [a, b]."""
    lo = np.clip(lo, a, b)
    hi = np.clip(hi, a, b)
    order = np.argsort(lo)
    total = 0.0
    cur_lo, cur_hi = None, None
    for k in order:
        if cur_hi is None or lo[k] > cur_hi:
            if cur_hi is not None:
                total += cur_hi - cur_lo
            cur_lo, cur_hi = lo[k], hi[k]
        else:
            cur_hi = max(cur_hi, hi[k])
    if cur_hi is not None:
        total += cur_hi - cur_lo
    return float(total)


def frame_metrics(frame, geom, n_axial=20, contact_factor=1.05):
    pos = frame.pos
    r = frame.radius
    n = len(pos)
    L, W = geom.L, geom.W
    vol = 4.0 / 3.0 * math.pi * r ** 3
    xa = np.mod(pos[:, geom.axis] - geom.axial_lo, L)
    xt = pos[:, geom.trans] - geom.lo
    idx = np.clip((xa / L * n_axial).astype(int), 0, n_axial - 1)
    bins = np.bincount(idx, weights=vol, minlength=n_axial)
    cv = float(bins.std() / bins.mean()) if bins.mean() > 0 else float("nan")
    cv_p = math.sqrt((n_axial - 1) / n) if n > 0 else float("nan")
    cv_ex = math.sqrt(max(cv ** 2 - cv_p ** 2, 0.0))
    centroid = float(np.sum(vol * xt) / np.sum(vol))
    asym = (0.5 * W - centroid) / W
    pairs = neighbour_pairs(pos, r, L, geom.axis, contact_factor)
    coord = np.bincount(pairs.ravel(), minlength=n) if len(pairs) else np.zeros(n, int)
    lab = connected_labels(n, pairs)
    counts = np.bincount(lab)
    big = int(np.argmax(counts))
    members = np.nonzero(lab == big)[0]
    dmean = 2.0 * float(np.mean(r))
    length = min(periodic_extent(xa[members], L) + 2.0 * float(np.mean(r[members])), L)
    coverage = interval_union_length(xt[members] - r[members], xt[members] + r[members],
                                     0.0, W) / W
    return {
        "n": n,
        "phi_mean": float(np.sum(vol) / geom.slab_volume),
        "axial_cv": cv,
        "axial_cv_poisson": cv_p,
        "axial_cv_excess": cv_ex,
        "asymmetry": float(asym),
        "largest_size": int(counts[big]),
        "largest_fraction": float(counts[big]) / n,
        "largest_length": length,
        "largest_length_L": length / L,
        "largest_length_W": length / W,
        "largest_coverage": float(coverage),
        "contact_fraction": float(np.mean(coord > 0)),
        "coordination": float(np.mean(coord)),
        "n_clusters_ge10": int(np.sum(counts >= 10)),
        "mean_diameter": dmean,
    }


def disc_coverage(yz, r, R, n_grid=40):
    """Fraction of the circle of radius R (centre 0, 0) covered by the
    union of the discs (y, z, r): the cross-section a cluster's particles
    shadow, the round pipe's counterpart of the slab's width coverage.
    Estimated on the points of an n_grid x n_grid lattice inside the circle
    (about 1260 for 40)."""
    g = (np.arange(n_grid) + 0.5) / n_grid * 2.0 * R - R
    gy, gz = np.meshgrid(g, g)
    inside = gy ** 2 + gz ** 2 <= R * R
    pts = np.column_stack([gy[inside], gz[inside]])
    yz = np.asarray(yz, dtype=float).reshape(-1, 2)
    r = np.asarray(r, dtype=float)
    if len(yz) == 0 or len(pts) == 0:
        return 0.0
    covered = np.zeros(len(pts), dtype=bool)
    for s in range(0, len(yz), 256):
        d2 = ((pts[:, None, :] - yz[None, s:s + 256, :]) ** 2).sum(axis=2)
        covered |= np.any(d2 <= r[None, s:s + 256] ** 2, axis=1)
    return float(np.mean(covered))


def round_frame_metrics(pos, radius, L, R, n_axial=20, contact_factor=1.05):
    """The vertical metrics of ``frame_metrics`` for a round pipe along x
    (axis at y = z = 0, solids periodic over L): axial non-uniformity,
    clusters in 3-D, and the largest cluster's coverage as the share of the
    cross-section its particles' discs shadow (``disc_coverage``); a plug
    spans the section as a slab's plug spans the width."""
    pos = np.asarray(pos, dtype=float)
    r = np.asarray(radius, dtype=float)
    n = len(pos)
    vol = 4.0 / 3.0 * math.pi * r ** 3
    xa = np.mod(pos[:, 0], L)
    idx = np.clip((xa / L * n_axial).astype(int), 0, n_axial - 1)
    bins = np.bincount(idx, weights=vol, minlength=n_axial)
    cv = float(bins.std() / bins.mean()) if bins.mean() > 0 else float("nan")
    cv_p = math.sqrt((n_axial - 1) / n) if n > 0 else float("nan")
    cv_ex = math.sqrt(max(cv ** 2 - cv_p ** 2, 0.0))
    pairs = neighbour_pairs(pos, r, L, 0, contact_factor)
    coord = np.bincount(pairs.ravel(), minlength=n) if len(pairs) else np.zeros(n, int)
    lab = connected_labels(n, pairs)
    counts = np.bincount(lab)
    big = int(np.argmax(counts))
    members = np.nonzero(lab == big)[0]
    length = min(periodic_extent(xa[members], L) + 2.0 * float(np.mean(r[members])), L)
    return {
        "n": n,
        "axial_cv": cv,
        "axial_cv_poisson": cv_p,
        "axial_cv_excess": cv_ex,
        "largest_size": int(counts[big]),
        "largest_fraction": float(counts[big]) / n,
        "largest_length_L": length / L,
        "largest_coverage": disc_coverage(pos[members][:, 1:3], r[members], R),
        "contact_fraction": float(np.mean(coord > 0)),
        "coordination": float(np.mean(coord)),
    }


def classify_round(frames, L, R, n_axial=20, contact_factor=1.05, th=None):
    """Vertical regime of a round-pipe run from frames [(time, pos, radius)]
    with the slab's thresholds and majority rule (``classify``): plug when
    the largest cluster shadows at least span_coverage of the section and
    holds span_fraction of the particles, dispersed below the slab's
    non-uniformity and cluster limits, else transition."""
    th = dict(THRESHOLDS, **(th or {}))
    if not frames:
        raise ValueError("no frames to classify")
    per = []
    for t, pos, radius in frames:
        m = round_frame_metrics(pos, radius, L, R, n_axial, contact_factor)
        m["time"] = t
        m["label"] = classify_metrics(m, False, th)
        per.append(m)
    cnt = Counter(p["label"] for p in per)
    top, topn = cnt.most_common(1)[0]
    share = topn / float(len(per))
    if share > th["majority"]:
        label, rule = top, "majority"
    else:
        label, rule = "transition", "no majority (alternating): transition"
    keys = [k for k in per[0] if k not in ("label", "time")]
    return {
        "regime": label,
        "rule": rule,
        "label_shares": {k: cnt.get(k, 0) / float(len(per)) for k in VERTICAL_LABELS},
        "averaged_metrics": {k: float(np.mean([p[k] for p in per])) for k in keys},
        "n_frames": len(per),
        "frames": [{"time": p["time"], "label": p["label"],
                    "largest_coverage": p["largest_coverage"],
                    "largest_fraction": p["largest_fraction"]} for p in per],
    }


def classify_metrics(m, horizontal, th=None):
    """Label from one set of metrics (a frame's or time-averaged)."""
    th = dict(THRESHOLDS, **(th or {}))
    spanning = (m["largest_coverage"] >= th["span_coverage"]
                and m["largest_fraction"] >= th["span_fraction"])
    if not horizontal:
        if spanning:
            return "plug"
        if (m["axial_cv_excess"] < th["dispersed_cv_excess"]
                and m["largest_fraction"] < th["dispersed_fraction"]):
            return "dispersed"
        return "transition"
    if spanning:
        return "slug"
    if m["asymmetry"] < th["asymmetry"]:
        return "homogeneous"
    if m["axial_cv_excess"] < th["dune_cv_excess"]:
        return "stratified"
    return "moving dunes"


def classify(frames, geom, n_axial=20, contact_factor=1.05, th=None):
    """Classify a run from its (developed-flow) frames.

    Each frame is labelled from its metrics; the run's label is the most
    frequent frame label if its share is > THRESHOLDS['majority'] (0.5);
    otherwise vertical runs are labelled 'transition' (the flow alternates:
    unstable transition) and horizontal runs take the label of the
    time-averaged metrics.  Returns a dict with the label, per-label
    shares, the time-averaged metrics and their label, and per-frame data."""
    th = dict(THRESHOLDS, **(th or {}))
    if not frames:
        raise ValueError("no frames to classify")
    per = []
    frames = [fr for fr in frames if len(fr) > 0]
    if not frames:
        raise ValueError("all frames are empty")
    for fr in frames:
        mt = frame_metrics(fr, geom, n_axial, contact_factor)
        mt["time"] = fr.time
        mt["label"] = classify_metrics(mt, geom.horizontal, th)
        per.append(mt)
    keys = [k for k in per[0] if k not in ("label", "time")]
    avg = {k: float(np.mean([p[k] for p in per])) for k in keys}
    std = {k: float(np.std([p[k] for p in per])) for k in keys}
    avg_label = classify_metrics(avg, geom.horizontal, th)
    cnt = Counter(p["label"] for p in per)
    top, topn = cnt.most_common(1)[0]
    share = topn / float(len(per))
    if share > th["majority"]:
        label, rule = top, "majority"
    elif not geom.horizontal:
        label, rule = "transition", "no majority (alternating): transition"
    else:
        label, rule = avg_label, "no majority: label of averaged metrics"
    labels = HORIZONTAL_LABELS if geom.horizontal else VERTICAL_LABELS
    return {
        "regime": label,
        "rule": rule,
        "orientation": "horizontal" if geom.horizontal else "vertical",
        "label_shares": {k: cnt.get(k, 0) / float(len(per)) for k in labels},
        "averaged_metrics": avg,
        "metrics_std": std,
        "averaged_metrics_label": avg_label,
        "n_frames": len(per),
        "thresholds": th,
        "contact_factor": contact_factor,
        "n_axial": n_axial,
        "frames": [{"time": p["time"], "label": p["label"],
                    "axial_cv_excess": p["axial_cv_excess"], "asymmetry": p["asymmetry"],
                    "largest_fraction": p["largest_fraction"],
                    "largest_coverage": p["largest_coverage"],
                    "largest_length": p["largest_length"],
                    "contact_fraction": p["contact_fraction"]} for p in per],
    }
