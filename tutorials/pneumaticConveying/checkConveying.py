"""Self-check of a conveying run: the recorded solver segments computed
every fluid step from 0 to endTime (a run that advanced zero steps, or
fewer than asked for, cannot pass); the last particle dump keeps every
particle, holds no NaN/Inf, and in a vertical pipe the solids move with the
gas (mean axial velocity positive); and the void fraction the fluid sees holds
the particles' volume: sum of (1 - eps) V over the cells of the latest
written time equals the summed volume of the last dump's spheres to 1e-6
(the fields are written with 10 digits). Where cells sit at the
void-fraction model's floor, which clips the solid by design, only "no
more than the particles" is asserted. With wall electrostatics or particle
charges (wallLambda > 0 or particleCharge > 0) also the checks of
granularpost.electrostatics.check_case: every particle kept in each
full-precision position dump, the electrostatic force on the group equal
to Lambda M g (constant mode) or to the twowalls law summed over the
dumped positions, to 1e-10; the particles' momentum budget closed with
that force counted, to 1e-10; Q* within the continuity bound. Prints the
figures."""
import glob
import math
import os
import re
import sys

from granularpost import electrostatics
from granularpost import foamio
from granularpost import pipecase
from granularpost import runrecord


def last_dump(case):
    files = glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt"))
    if not files:
        return None
    return max(files, key=lambda f: int(re.findall(r"dump\.(\d+)\.txt", f)[0]))


def porosity_floor(case):
    """minVoidFraction of the active void-fraction model (its Coeffs in
    constant/couplingProperties; the coupling's default 0.1 otherwise)."""
    txt = open(os.path.join(case, "constant", "couplingProperties")).read()
    model = re.search(r"^\s*voidFractionModel\s+(\w+)\s*;", txt, re.M).group(1)
    m = re.search(model + r"Coeffs\s*\{[^}]*minVoidFraction\s+([0-9.eE+-]+)", txt)
    return float(m.group(1)) if m else 0.1


def solid_volume_balance(case, par, v_particles):
    """(signed relative gap between the fluid's solid volume and the
    particles' volume v_particles, cells at the void-fraction floor, the
    floor) at the latest written time; None before the first write."""
    t = foamio.latest_time(case)
    if t == "0":
        return None
    nc = int(par["nCellsX"]) * int(par["nCellsY"])
    vcell = par["pipeWidth"] * par["pipeLength"] * par["d"] / nc
    floor = porosity_floor(case)
    b = foamio.solid_volume_balance(os.path.join(case, t), nc, vcell, v_particles, floor)
    return None if b is None else (b[0], b[1], floor)


def main(case):
    # every parameter of the run, defaults filled in (granularpost.pipecase)
    par = foamio.read_params(os.path.join(case, "system", "parameters"))
    covered, msg = runrecord.coverage(case, par["endTime"], par["dtFluid"])
    print("checkConveying: run record: %s" % msg)
    if not covered:
        return 1
    n_expect = int(par["nParticles"])
    axis = 0  # the pipe case's frame: x along the pipe
    f = last_dump(case)
    if f is None:
        print("checkConveying: no particle dump")
        return 1
    lines = open(f).read().split("\n")
    i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    rows = [list(map(float, l.split())) for l in lines[i + 1:] if l.strip()]
    bad = sum(1 for r in rows for v in r if not math.isfinite(v))
    va = sum(r[5 + axis] for r in rows) / max(len(rows), 1)
    flux = sum(r[9] * r[5 + axis] for r in rows) / par["pipeLength"]
    print(f"checkConveying: {os.path.basename(f)}: {len(rows)} particles "
          f"(expected {n_expect}), non-finite values {bad}, mean axial "
          f"velocity {va:.4f} m/s, solids flux {flux:.5f} kg/s")
    # the particles' own radii (column 9): sizes change when a scene breaks
    # particles
    bal = solid_volume_balance(case, par, sum(4 / 3 * math.pi * r[8] ** 3 for r in rows))
    ok_cons = True
    if bal is not None:
        gap, nfloor, floor = bal
        if nfloor:
            # the floor only removes solid: the fluid may see less, never more
            ok_cons = gap < 1e-6
            note = (f"; {nfloor} cells at the porosity floor {floor:g}, which clips the "
                    f"solid there by design: asserted only that the fluid sees no more "
                    f"than the particles")
        else:
            ok_cons = abs(gap) < 1e-6
            note = ""
        print(f"checkConveying: solid volume seen by the fluid vs particles {gap:+.1e} "
              f"(target |gap| < 1e-6){note}")
    # a vertical pipe must carry its solids up; inclined and horizontal ones
    # may hold them back or reverse them (wall electrostatics, SPEC 7 C)
    carried = va > 0 or float(par["inclination"]) <= 45
    if not carried:
        print("checkConveying: the solids are not carried up the vertical pipe")
    ok_elec = True
    if pipecase.electrostatics_on(par):
        ok_elec = electrostatics.check_case(case, log=print) == 0
    return 0 if (len(rows) == n_expect and bad == 0 and carried and ok_cons and ok_elec) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
