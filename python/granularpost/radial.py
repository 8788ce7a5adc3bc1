"""Radial profiles of a round pipe (issue 18 item 1): the solids'
concentration and mean axial velocity in annular bins about the pipe's
axis.

Bins: ``equal="area"`` (the default) takes n annuli of equal area,
r_k = R sqrt(k/n), so that each holds the same share of a uniform
suspension and the statistics are the same in every bin; ``equal="width"``
takes r_k = R k/n (finer near the wall, coarser at the axis). A particle
is binned by its centre's distance from the axis.

* concentration: the solid volume fraction of an annulus, the volume of the
  spheres whose centres lie in it over the annulus' volume
  pi (r_k+1^2 - r_k^2) L; its area-weighted mean over the bins is the
  pipe's solid fraction, sum V_p / (pi R^2 L), exactly
* axial velocity: the mass-weighted mean axial velocity of the particles
  in the annulus (NaN where empty); over several frames the particles of
  all frames are pooled, the concentration is the frames' mean

The radius R is the pipe's (the DEM's cylinder). Binned by centre
(``split=False``), the spheres' centres never come closer to the wall than
their radius, so the annuli within a radius of the wall stay empty by
construction; ``split=True`` (the round pipe's check uses it) splits each
sphere's volume and mass over the annuli by SPLIT_POINTS lattice points of
the sphere, of equal weight (their sum is the sphere exactly; a point past
R, a wall overlap, counts in the last annulus), so the wall layer's
spheres fill the outer annulus as far as they reach.
"""

import math

import numpy as np


def edges(R, n, equal="area"):
    """The n + 1 bin edges from 0 to R."""
    k = np.arange(n + 1, dtype=float)
    if equal == "area":
        e = R * np.sqrt(k / n)
    elif equal == "width":
        e = R * k / n
    else:
        raise ValueError("equal must be 'area' or 'width', not %r" % (equal,))
    e[-1] = R
    return e


#: lattice points per axis of the split (6: 136 points inside the sphere)
SPLIT_PER_AXIS = 6


def sphere_points(n=SPLIT_PER_AXIS):
    """Unit-sphere offsets: the centres of an n^3 lattice of the bounding
    cube that lie inside the sphere (the divided void fraction's points)."""
    c = -1 + (2 * np.arange(n) + 1.0) / n
    g = np.stack(np.meshgrid(c, c, c, indexing="ij"), axis=-1).reshape(-1, 3)
    return g[np.sum(g * g, axis=1) <= 1]


def radial_distance(pos, axis=0, centre=(0.0, 0.0)):
    """Distance of each position (N x 3) from the pipe's axis (the
    coordinate axis ``axis`` through centre, the other two coordinates)."""
    pos = np.asarray(pos, dtype=float)
    other = [a for a in range(3) if a != axis]
    dy = pos[:, other[0]] - centre[0]
    dz = pos[:, other[1]] - centre[1]
    return np.hypot(dy, dz)


def profiles(frames, R, L, n=10, equal="area", axis=0, centre=(0.0, 0.0), split=False):
    """Radial profiles over frames, each a dict (or object) with pos (N x 3),
    vel (N x 3), radius (N) and optionally mass (N; else the volume weighs
    the mean velocity, the same for one density). Returns a dict:
    edges, r_mid (the radius halving each annulus' area), area (of each
    annulus), concentration, velocity (axial), count (particles over the
    frames), phi (the pipe's mean solid fraction), frames."""
    e = edges(R, n, equal)
    area = math.pi * (e[1:] ** 2 - e[:-1] ** 2)
    conc = np.zeros(n)
    mom = np.zeros(n)
    mass = np.zeros(n)
    count = np.zeros(n, dtype=int)
    phi = 0.0
    nf = 0
    for f in frames:
        get = (lambda k: f[k]) if isinstance(f, dict) else (lambda k: getattr(f, k))
        pos = np.asarray(get("pos"), float)
        vel = np.asarray(get("vel"), float)
        rad = np.asarray(get("radius"), float)
        try:
            m = np.asarray(get("mass"), float)
        except (KeyError, AttributeError):
            m = None
        vol = 4.0 / 3.0 * math.pi * rad ** 3
        w = vol if m is None else m
        r = radial_distance(pos, axis, centre)
        b = np.clip(np.searchsorted(e, r, side="right") - 1, 0, n - 1)
        count += np.bincount(b, minlength=n)
        if split:
            pts = sphere_points()
            q = (pos[:, None, :] + rad[:, None, None] * pts[None, :, :]).reshape(-1, 3)
            share = 1.0 / len(pts)
            b = np.clip(np.searchsorted(e, radial_distance(q, axis, centre), side="right") - 1,
                        0, n - 1)
            rep = lambda a: np.repeat(a * share, len(pts))  # noqa: E731
            conc += np.bincount(b, weights=rep(vol), minlength=n) / (area * L)
            mom += np.bincount(b, weights=rep(w * vel[:, axis]), minlength=n)
            mass += np.bincount(b, weights=rep(w), minlength=n)
        else:
            conc += np.bincount(b, weights=vol, minlength=n) / (area * L)
            mom += np.bincount(b, weights=w * vel[:, axis], minlength=n)
            mass += np.bincount(b, weights=w, minlength=n)
        phi += float(np.sum(vol)) / (math.pi * R * R * L)
        nf += 1
    if nf == 0:
        raise ValueError("no frames")
    with np.errstate(divide="ignore", invalid="ignore"):
        vel_ax = np.where(mass > 0, mom / np.where(mass > 0, mass, 1.0), np.nan)
    r_mid = np.sqrt(0.5 * (e[1:] ** 2 + e[:-1] ** 2))
    return {"edges": e, "r_mid": r_mid, "area": area, "concentration": conc / nf,
            "velocity": vel_ax, "count": count, "phi": phi / nf, "frames": nf,
            "equal": equal, "R": R, "L": L, "split": bool(split)}


def write_csv(path, prof):
    """The profiles as CSV: r_in, r_out, r_mid (m), concentration (-),
    axial velocity (m/s), particle count."""
    e = prof["edges"]
    with open(path, "w") as fh:
        fh.write("# radial profiles of the round pipe (granularpost.radial): annuli of equal %s, "
                 "R %.6g m, %d frames, pipe solid fraction %.6g, %s; count: particles by "
                 "centre\n" % (prof["equal"], prof["R"], prof["frames"], prof["phi"],
                               "each sphere split over the annuli" if prof.get("split")
                               else "binned by centre"))
        fh.write("r_in,r_out,r_mid,concentration,axial_velocity,count\n")
        for k in range(len(e) - 1):
            fh.write("%.6g,%.6g,%.6g,%.8g,%.8g,%d\n"
                     % (e[k], e[k + 1], prof["r_mid"][k], prof["concentration"][k],
                        prof["velocity"][k], prof["count"][k]))
