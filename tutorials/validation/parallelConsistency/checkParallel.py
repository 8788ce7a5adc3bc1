"""Compares the serial and 2-rank runs of parallelConsistency/Allrun."""
import glob
import math
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
from granularpost import foamio
from granularpost.fluidizedbed import bed_porosity


def read_dump(f):
    lines = open(f).read().split("\n")
    i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    pos = {}
    for l in lines[i + 1:]:
        if l.strip():
            c = l.split()
            pos[int(c[0])] = tuple(map(float, c[2:5]))
    return pos


def positions_by_start(run):
    """Final positions keyed by each particle's initial position: LIGGGHTS
    numbers atoms per processor, so ids differ between decompositions."""
    files = glob.glob(os.path.join(run, "DEM", "post", "dump.*.txt"))
    key = lambda p: int(re.findall(r"dump\.(\d+)\.txt", p)[0])
    first, last = min(files, key=key), max(files, key=key)
    p0, p1 = read_dump(first), read_dump(last)
    return os.path.basename(last), {tuple(round(c, 9) for c in p0[i]): p1[i] for i in p0}


def main():
    ok = True
    fs, ps = positions_by_start("run-short-serial")
    fp, pp = positions_by_start("run-short-np2")
    h = foamio.read_params("run-short-serial/caseParameters")["height"]
    same_ids = set(ps) == set(pp)
    dev = max(math.dist(ps[i], pp[i]) for i in ps) / h if same_ids else float("inf")
    good = same_ids and fs == fp and dev < 1e-9
    ok &= good
    print(f"short: {len(ps)} particles, dumps {fs} / {fp}, max position "
          f"difference {dev:.3e} of the column height (target 1e-9) -> "
          f"{'ok' if good else 'MISS'}")
    p = foamio.read_params("run-long-serial/caseParameters")
    es, ss, ns = bed_porosity("run-long-serial", p)
    ep, sp, npar = bed_porosity("run-long-np2", p)
    # standard errors of the means from the dump-to-dump spread; successive
    # dumps are correlated, so count only every fifth as independent
    se = math.sqrt(ss ** 2 / max(ns / 5, 1) + sp ** 2 / max(npar / 5, 1))
    good = abs(es - ep) <= 3 * se
    ok &= good
    print(f"long: bed porosity serial {es:.4f} +- {ss:.4f}, 2 ranks {ep:.4f} "
          f"+- {sp:.4f}; difference {abs(es - ep):.4f}, 3 standard errors "
          f"{3 * se:.4f} -> {'ok' if good else 'MISS'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
