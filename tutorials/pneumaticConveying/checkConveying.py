"""Self-check of a conveying run: the last particle dump keeps every
particle, holds no NaN/Inf, and (with gas on) the solids move with the gas:
mean axial velocity positive. Prints the figures."""
import glob
import math
import os
import re
import sys


def last_dump(case):
    files = glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt"))
    if not files:
        return None
    return max(files, key=lambda f: int(re.findall(r"dump\.(\d+)\.txt", f)[0]))


def main(case):
    par = {}
    for line in open(os.path.join(case, "caseParameters")):
        m = re.match(r"\s*(\w+)\s+([^;]+);", line)
        if m:
            par[m.group(1)] = m.group(2).strip()
    n_expect = int(float(par["nParticles"]))
    axis = 1 if par.get("pipeAxis", "y") == "y" else 0
    f = last_dump(case)
    if f is None:
        print("checkConveying: no particle dump")
        return 1
    lines = open(f).read().split("\n")
    i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    rows = [list(map(float, l.split())) for l in lines[i + 1:] if l.strip()]
    bad = sum(1 for r in rows for v in r if not math.isfinite(v))
    va = sum(r[5 + axis] for r in rows) / max(len(rows), 1)
    flux = sum(r[9] * r[5 + axis] for r in rows) / float(par["pipeLength"])
    print(f"checkConveying: {os.path.basename(f)}: {len(rows)} particles "
          f"(expected {n_expect}), non-finite values {bad}, mean axial "
          f"velocity {va:.4f} m/s, solids flux {flux:.5f} kg/s")
    return 0 if (len(rows) == n_expect and bad == 0 and va > 0) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
