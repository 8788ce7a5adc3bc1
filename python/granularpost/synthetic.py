"""Synthetic particle fields and cases (tests, demos, tool checks).

Positions are returned as (N, 3) arrays in a pipe of the given Geometry,
the slab mid-plane at z = d/2, axial coordinate in [axial_lo, axial_lo + L),
transverse in [lo, lo + W]."""

import math
import os

import numpy as np

from . import caseio

COLUMNS = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "radius", "mass"]


def _to_xyz(geom, xa, xt):
    p = np.zeros((len(xa), 3))
    p[:, geom.axis] = geom.axial_lo + np.mod(xa, geom.L)
    p[:, geom.trans] = geom.lo + xt
    p[:, 2] = 0.5 * geom.d
    return p


def random_uniform(n, geom, seed=0, xa_range=None, xt_range=None, existing=None):
    """Random sequential addition of non-overlapping spheres (uniform)."""
    rng = np.random.default_rng(seed)
    d, r = geom.d, 0.5 * geom.d
    a0, a1 = xa_range or (0.0, geom.L)
    t0, t1 = xt_range or (r, geom.W - r)
    pts = [] if existing is None else [tuple(p) for p in existing]
    placed = []
    # grid hashing for overlap checks
    cell = d
    grid = {}

    def key(a, t):
        return (int(math.floor(a / cell)), int(math.floor(t / cell)))

    for a, t in pts:
        grid.setdefault(key(a, t), []).append((a, t))
    tries = 0
    while len(placed) < n:
        tries += 1
        if tries > 200 * n + 10000:
            raise RuntimeError("random_uniform: too dense")
        a = rng.uniform(a0, a1)
        t = rng.uniform(t0, t1)
        ka, kt = key(a, t)
        ok = True
        for da in (-1, 0, 1):
            for dt in (-1, 0, 1):
                for (b, s) in grid.get((ka + da, kt + dt), ()):
                    db = a - b
                    if (db * db + (t - s) ** 2) < d * d:
                        ok = False
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            grid.setdefault((ka, kt), []).append((a, t))
            placed.append((a, t))
    arr = np.array(placed).reshape(-1, 2)
    return arr[:, 0], arr[:, 1]


def hex_lattice(geom, xa_range, xt_range, spacing=None):
    """Hexagonal close-packed 2-D lattice (touching spheres by default)."""
    s = spacing or geom.d
    r = 0.5 * geom.d
    a0, a1 = xa_range
    t0, t1 = xt_range
    rows = []
    t = t0 + r
    k = 0
    while t <= t1 - r + 1e-12:
        off = 0.5 * s if k % 2 else 0.0
        a = a0 + r + off
        while a <= a1 - r + 1e-12:
            rows.append((a, t))
            a += s
        t += s * math.sqrt(3.0) / 2.0
        k += 1
    arr = np.array(rows).reshape(-1, 2)
    return arr[:, 0], arr[:, 1]


def heap(geom, a_centre, base, height, spacing=None):
    """Triangular heap on the bottom wall (transverse coordinate 0)."""
    xa, xt = hex_lattice(geom, (a_centre - 0.5 * base, a_centre + 0.5 * base),
                         (0.0, height), spacing)
    keep = xt - 0.5 * geom.d <= height * (1.0 - np.abs(xa - a_centre) / (0.5 * base)) + 1e-12
    return xa[keep], xt[keep]


def make_frame(geom, xa, xt, vaxial=1.0, step=0, rho_p=None, rng_seed=None, vnoise=0.0):
    """Frame (caseio.Frame) from axial / transverse coordinates."""
    n = len(xa)
    pos = _to_xyz(geom, np.asarray(xa), np.asarray(xt))
    r = np.full(n, 0.5 * geom.d)
    m = (rho_p or geom.rho_p) * 4.0 / 3.0 * math.pi * r ** 3
    v = np.zeros((n, 3))
    va = np.broadcast_to(np.asarray(vaxial, dtype=float), (n,)).copy()
    if vnoise and n:
        va = va + np.random.default_rng(rng_seed).normal(0.0, vnoise, n)
    v[:, geom.axis] = va
    data = np.column_stack([np.arange(1, n + 1), np.ones(n), pos, v, r, m])
    box = np.zeros((3, 2))
    box[geom.axis] = (geom.axial_lo, geom.axial_lo + geom.L)
    box[geom.trans] = (geom.lo, geom.lo + geom.W)
    box[2] = (0.0, geom.d)
    return caseio.Frame(step, box, COLUMNS, data)


def write_case_parameters(path, params):
    with open(path, "w") as fh:
        # plain "key value;" lines as the tutorials use (etc/caseFunctions turns
        # every such line into a LIGGGHTS variable: no FoamFile header)
        fh.write("// caseParameters of a synthetic case (granularpost.synthetic)\n")
        for k, v in params.items():
            fh.write("%s %s;\n" % (k, v))


def write_case(case, params, frames, dt, vtk=False):
    """Write a minimal case: caseParameters, DEM/post/dt and one dump file
    per frame (frame.step must be set)."""
    post = os.path.join(case, "DEM", "post")
    os.makedirs(post, exist_ok=True)
    write_case_parameters(os.path.join(case, "caseParameters"), params)
    with open(os.path.join(post, "dt"), "w") as fh:
        fh.write("%.12g\n" % dt)
    for fr in frames:
        caseio.write_dump(os.path.join(post, "dump.%d.txt" % fr.step), fr.step, fr.box,
                          fr.columns, fr.data)
        if vtk:
            caseio.write_vtk_particles(os.path.join(post, "dump.%d.vtk" % fr.step), fr)


def write_fluid(case, geom, times, p_of_x, cell=0.004, kinematic=True, rho=1.205):
    """Uniform 2-D fluid mesh (cell x cell) cell centres in 0/C and a p
    field p_of_x(x_axial, t) (Pa) per time directory (kinematic: p/rho)."""
    na = int(round(geom.L / cell))
    nt = int(round(geom.W / cell))
    a = geom.axial_lo + (np.arange(na) + 0.5) * cell
    t = geom.lo + (np.arange(nt) + 0.5) * cell
    A, T = np.meshgrid(a, t, indexing="xy")
    C = np.zeros((A.size, 3))
    C[:, geom.axis] = A.ravel()
    C[:, geom.trans] = T.ravel()
    C[:, 2] = 0.5 * geom.d
    os.makedirs(os.path.join(case, "0"), exist_ok=True)
    caseio.write_foam_field(os.path.join(case, "0", "C"), "C", C, "vector")
    for tt in times:
        d = os.path.join(case, "%g" % tt)
        os.makedirs(d, exist_ok=True)
        p = np.array([p_of_x(x, tt) for x in C[:, geom.axis]])
        caseio.write_foam_field(os.path.join(d, "p"), "p", p / rho if kinematic else p)
    return C
