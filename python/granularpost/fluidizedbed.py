"""Measures of the liquid-fluidized bed runs (the fluidized-bed validation
and the vibrated bed): bed porosity from particle counts, the solid volume
the fluid sees against the particles', the share of the weight the fluid
carries."""
import glob
import math
import os
import re

from . import foamio


def bed_porosity(run, p):
    d = p["d"]
    vp = math.pi * d ** 3 / 6
    area = p["width"] ** 2
    dt = p["dtFluid"] / p["nDem"]
    vals = []
    for f in glob.glob(os.path.join(run, "DEM", "post", "dump.*.txt")):
        step = int(re.findall(r"dump\.(\d+)\.txt", f)[0])
        if step * dt < p["averageFrom"]:
            continue
        lines = open(f).read().split("\n")
        i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
        z = [float(l.split()[4]) for l in lines[i + 1:] if l.strip()]
        h = 2 * sum(z) / len(z)
        n = sum(1 for zz in z if 0.25 * h <= zz < 0.75 * h)
        vals.append(1 - n * vp / (area * 0.5 * h))
    if not vals:
        raise RuntimeError(f"{run}: no dumps after averageFrom")
    m = sum(vals) / len(vals)
    sd = math.sqrt(sum((v - m) ** 2 for v in vals) / max(len(vals) - 1, 1))
    return m, sd, len(vals)


def solid_volume_error(run, p):
    """Largest relative gap between the fluid's solid volume and the
    particles' volume over the written times."""
    ncell = int(p["nxy"]) ** 2 * int(p["nz"])
    vcell = p["width"] ** 2 * p["height"] / ncell
    vp = math.pi * p["d"] ** 3 / 6
    n = int(p["nLayers"]) * 36
    worst = 0.0
    for name in os.listdir(run):
        try:
            t = float(name)
        except ValueError:
            continue
        gap = foamio.solid_volume_gap(os.path.join(run, name), ncell, vcell, n * vp) if t > 0 else None
        if gap is not None:
            worst = max(worst, gap)
    return worst


def weight_share(run, p):
    """Mean share of the particles' weight carried by the fluid after
    averageFrom: the z fluid force on all particles from the coupling's
    per-step totals (postProcessing/coupling/momentum_<t>.dat, one file per
    run segment; a segment's rows after the next one's start were redone
    by it) over N m g. None when the run wrote no totals."""
    segs = []
    for f in glob.glob(os.path.join(run, "postProcessing", "coupling", "momentum_*.dat")):
        rows = []
        with open(f) as fh:
            for line in fh:
                c = line.split()
                if len(c) >= 14 and not line.startswith("#"):
                    rows.append((float(c[0]), float(c[6]), float(c[13])))
        if rows:
            segs.append(rows)
    if not segs:
        return None
    segs.sort(key=lambda r: r[0][0])
    kept = []
    for k, rows in enumerate(segs):
        end = segs[k + 1][0][0] if k + 1 < len(segs) else math.inf
        kept += [r for r in rows if r[0] < end]
    kept = [r for r in kept if r[0] >= p["averageFrom"]]
    if not kept:
        return None
    g = foamio.gravity(run)
    mg = p["rhoP"] * math.pi * p["d"] ** 3 / 6 * g
    return sum(fz / (n * mg) for _, fz, n in kept) / len(kept)
