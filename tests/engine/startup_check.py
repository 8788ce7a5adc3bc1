#!/usr/bin/python3
"""Checks of the conveying start-up (tests/engine/startupPacking.sh, which
states the targets): startup_check.py SEED0_CASE SEED1_CASE.

SEED0_CASE ran the settling, 0.02 s of gas at Ugas 0.1 m/s and a resumed
segment to 0.04 s; SEED1_CASE the settling with seed 1. Everything is read
from the runs' outputs: the particle dumps DEM/post/dump.<step>.txt (id type
x y z vx vy vz radius mass) and the DEM logs."""
import glob
import os
import re
import sys

import numpy as np

from granularpost import foamio

TOL = 0.01      # contact tolerance, in d
ok = True


def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and bool(cond)


def params(case):
    return foamio.read_params(os.path.join(case, "system", "parameters"))


def dt_dem(p):
    return p["dtFluid"] / p["nDem"]


def dump(case, step):
    """(box [(lo, hi)] * 3, rows sorted by id) of the dump at DEM step."""
    f = os.path.join(case, "DEM", "post", "dump.%d.txt" % step)
    lines = open(f).read().split("\n")
    i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    box = [tuple(map(float, lines[k].split()[:2])) for k in range(i - 3, i)]
    a = np.array([[float(v) for v in l.split()] for l in lines[i + 1:] if l.strip()])
    return box, a[np.argsort(a[:, 0])]


def steps(case):
    return sorted(int(re.findall(r"dump\.(\d+)\.txt", f)[0])
                  for f in glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt")))


def pairs(a, box, cutoff):
    """(i, j, dx, dy) of the particle pairs closer than cutoff(i, j), minimum
    image along x (periodic)."""
    L = box[0][1] - box[0][0]
    x, y, r = a[:, 2], a[:, 3], a[:, 8]
    dx = x[None, :] - x[:, None]
    dx -= L * np.round(dx / L)
    dy = y[None, :] - y[:, None]
    dist = np.hypot(dx, dy)
    i, j = np.nonzero(np.triu(dist < cutoff(r[:, None], r[None, :]), 1))
    return i, j, dx[i, j], dy[i, j]


def largest_network(a, box, d):
    """Fraction of the particles in the largest contact network (union-find
    over the pairs closer than r_i + r_j + TOL d; walls connect nothing)."""
    n = len(a)
    i, j, _, _ = pairs(a, box, lambda ri, rj: ri + rj + TOL * d)
    parent = np.arange(n)

    def find(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k
    for u, v in zip(i, j):
        ru, rv = find(u), find(v)
        if ru != rv:
            parent[ru] = rv
    roots = np.array([find(k) for k in range(n)])
    sizes = np.bincount(roots)
    return sizes.max() / n, len(i) * 2.0 / n


def bond_order(a, box, d):
    """|<exp(4 i theta)>|, |<exp(6 i theta)>| over the contact bonds."""
    _, _, dx, dy = pairs(a, box, lambda ri, rj: ri + rj + TOL * d)
    th = np.arctan2(dy, dx)
    return abs(np.exp(4j * th).mean()), abs(np.exp(6j * th).mean())


def nn_spread(a, box):
    """std of the nearest-neighbour distance over its mean."""
    L = box[0][1] - box[0][0]
    dx = a[:, 2][None, :] - a[:, 2][:, None]
    dx -= L * np.round(dx / L)
    dist = np.hypot(dx, a[:, 3][None, :] - a[:, 3][:, None])
    np.fill_diagonal(dist, np.inf)
    nn = dist.min(axis=1)
    return nn.std() / nn.mean()


def shared_sites(a, b, d):
    """Fraction of b's particles within 0.1 d of one of a's."""
    dist = np.hypot(b[:, 2][:, None] - a[:, 2][None, :], b[:, 3][:, None] - a[:, 3][None, :])
    return float((dist.min(axis=1) < 0.1 * d).mean())


def main(ca, cb):
    pa = params(ca)
    d, L = pa["d"], pa["pipeLength"]
    dt = dt_dem(pa)
    n0 = int(round(pa["settleTime"] / dt))
    print("settling %g s = %d DEM steps of %g s, %d particles, d %g m"
          % (pa["settleTime"], n0, dt, int(pa["nParticles"]), d))
    # ---- floor
    box, s = dump(ca, n0)
    vx = s[:, 5]
    top = (s[:, 2] + s[:, 8]).max()
    print("t = 0 (end of settling, seed 0): axial velocity mean %+.2e m/s, std %.2e m/s, "
          "x from %.5f to %.5f m (packing height %.4f m)"
          % (vx.mean(), vx.std(), s[:, 2].min(), s[:, 2].max(), top))
    check(s[:, 2].min() > 0 and s[:, 2].max() < L / 2,
          "floor: the settled bed rests above x = 0 (lowest centre %.5f m, 0.5 d = %.5f m)"
          % (s[:, 2].min(), d / 2))
    check(abs(vx.mean()) < 0.02 and vx.std() < 0.02,
          "floor: the bed is at rest at the end of the settling (mean |vx| %.2e, std %.2e m/s; "
          "target < 0.02; free fall would give %.2f m/s)"
          % (abs(vx.mean()), vx.std(), 9.81 * pa["settleTime"]))
    # the particle snapshot at t = 0 of the gas (ParaView's settling series,
    # last frame) is the settled packing of this dump
    import json
    ser = json.load(open(os.path.join(ca, "DEM", "post", "settling.vtk.series")))["files"]
    check(ser and ser[-1]["time"] == 0 and ser[-1]["name"] == "vtk/particles_%d.vtk" % n0
          and os.path.exists(os.path.join(ca, "DEM", "post", ser[-1]["name"])),
          "the t = 0 snapshot is the settled packing (%s)" % (ser[-1] if ser else "no frame"))
    seg1, seg2 = n0 + int(round(0.02 / dt)), n0 + int(round(0.04 / dt))
    have = set(steps(ca))
    check(seg1 in have and seg2 in have, "dumps at the ends of both gas segments (steps %d, %d)"
          % (seg1, seg2))
    if seg1 in have and seg2 in have:
        _, g1 = dump(ca, seg1)
        _, g2 = dump(ca, seg2)
        c1, c2 = int((g1[:, 2] > L / 2).sum()), int((g2[:, 2] > L / 2).sum())
        print("gas at Ugas %g m/s: mean vx %+.4f m/s at 0.02 s, %+.4f m/s at 0.04 s; particles "
              "re-entered at the outlet end (x > L/2) %d, then %d"
              % (pa["Ugas"], g1[:, 5].mean(), g2[:, 5].mean(), c1, c2))
        check(c1 > 0 and g1[:, 5].mean() < -0.05,
              "floor removed at the gas start: the bed falls (mean vx %+.3f m/s < -0.05) and %d "
              "particles crossed x = 0 through the periodic boundary in 0.02 s"
              % (g1[:, 5].mean(), c1))
        check(c2 > c1 and g2[:, 5].mean() < -0.05,
              "no floor after the restart: the resumed segment's bed keeps falling (mean vx "
              "%+.3f m/s) and more particles cross (%d > %d)" % (g2[:, 5].mean(), c2, c1))
    logs = [os.path.join(ca, "log.liggghts.1"), os.path.join(ca, "log.liggghts")]
    made = [sum(1 for l in open(f, errors="replace") if l.startswith("settling: temporary floor"))
            if os.path.exists(f) else -1 for f in logs]
    gone = sum(1 for l in open(logs[0], errors="replace")
               if l.startswith("settling done: temporary floor removed")) if made[0] >= 0 else 0
    check(made[0] == 1 and gone == 1 and made[1] == 0,
          "DEM logs: the fresh segment made the floor and removed it (%d, %d), the resumed "
          "segment made none (%d)" % (made[0], gone, made[1]))
    # ---- network and randomness, both seeds
    settled, inserted = {}, {}
    for name, c in (("seed 0", ca), ("seed 1", cb)):
        box, s = dump(c, n0)
        _, s0 = dump(c, 0)
        settled[name], inserted[name] = s, s0
        frac, z = largest_network(s, box, d)
        check(frac >= 0.95, "network (%s): the largest contact network holds %.1f %% of the "
              "particles (target >= 95 %%; mean contacts per particle %.2f)" % (name, 100 * frac, z))
        spread = nn_spread(s0, box)
        check(spread > 0.05, "random (%s): nearest-neighbour distance at insertion spreads "
              "std/mean %.3f (target > 0.05; a lattice 0)" % (name, spread))
        p4, p6 = bond_order(s, box, d)
        check(p4 < 0.7 and p6 < 0.7, "random (%s): bond order of the settled contacts "
              "|psi4| %.3f |psi6| %.3f (target < 0.7; a square or triangular lattice 1)"
              % (name, p4, p6))
    share = shared_sites(settled["seed 0"], settled["seed 1"], d)
    check(share < 0.3, "random: seed 1's settled particles within 0.1 d of one of seed 0's: "
          "%.1f %% (target < 30 %%; the same lattice 100 %%)" % (100 * share))
    print("PASS: startupPacking" if ok else "FAIL: startupPacking")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
