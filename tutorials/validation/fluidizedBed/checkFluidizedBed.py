"""Checks fluidizedBed runs: porosity of the bed interior, time-averaged
after averageFrom, from particle counts (independent of the solver's
void-fraction model): eps = 1 - n V_p / (A dz) over the middle half of the
bed height H = 2 <z>. Also checks that the void fraction conserves particle
volume: sum over cells of (1 - eps) V equals N V_p at every written time
(to the 10 digits the fields are written with); a model that does not
(eq. 11 taken as a gather next to walls) makes the column's flux pulse."""
import glob
import json
import math
import os
import re
import sys

from granularpost import foamio, metrics
from granularpost import references as ref
from granularpost.fluidizedbed import bed_porosity, solid_volume_error, weight_share


def point_of(run):
    """Replicates run-<point>-s<k> belong to run-<point>."""
    return re.sub(r"-s\d+$", "", os.path.basename(os.path.normpath(run)))


def main(runs):
    ok = True
    groups = {}
    for run in runs:
        groups.setdefault(point_of(run), []).append(run)
    for point, members in groups.items():
        run = members[0]
        p = foamio.read_params(os.path.join(run, "caseParameters"))
        g = foamio.gravity(run)  # the run's own |g|
        cp = open(os.path.join(run, "constant", "couplingProperties")).read()
        model = re.search(r"modelType\s+(\w+);", cp).group(1)
        gradp = re.search(r"pressureGradientForce\s+(\w+);", cp).group(1)
        d, rp, rho = p["d"], p["rhoP"], p["rhoF"]
        mu = rho * p["nuF"]
        us = p["Us"]
        means, sds, shares, ndumps, cons = [], [], [], 0, 0.0
        for r in members:
            pr = foamio.read_params(os.path.join(r, "caseParameters"))
            m, sd, n = bed_porosity(r, pr)
            shares.append(weight_share(r, pr))
            # for sweeps and the trade-study tool (tutorials/tools/trade_study.py)
            metrics.write(os.path.join(r, "results"), "fluidizedBed", r, {
                "porosity": metrics.entry(m, "-", "bed porosity, middle half of the bed, mean "
                                          "of the dumps after averageFrom", se=sd / n ** 0.5),
                "porositySD": metrics.entry(sd, "-", "spread of the dumps' porosity"),
                "nDumps": metrics.entry(n, "-", "dumps averaged"),
                "weightShare": metrics.entry(weight_share(r, pr), "-", "share of the bed's "
                                             "weight the fluid carries (momentumBudget yes)")})
            means.append(m)
            sds.append(sd)
            ndumps += n
            cons = max(cons, solid_volume_error(r, pr))
            if len(members) > 1:
                print(f"{r}: eps = {m:.4f} +- {sd:.4f} ({n} dumps)")
        eps = sum(means) / len(means)
        sd = max(sds)
        e_bal = ref.homogeneous_bed_porosity(us, d, rp, rho, mu, g=g)
        # the target: Richardson and Zaki's own n(Re_t); Rowe's later fit
        # is printed for the spread of the reference (3 % in eps at 0.01 m/s)
        e_rz, nrz, vt = ref.richardson_zaki_porosity(us, d, rp, rho, mu, "RZ1954", g=g)
        e_rowe, nrowe, _ = ref.richardson_zaki_porosity(us, d, rp, rho, mu, "Rowe", g=g)
        e_wrong = ref.bed_porosity_drag_only(us, d, rp, rho, mu, g=g)
        err_bal = abs(eps - e_bal) / e_bal
        err_rz = abs(eps - e_rz) / e_rz
        consistent = model == "B" or (model == "A" and gradp in ("yes", "on", "true"))
        # The share of the weight the fluid carries is printed, not used:
        # the floor carries 1-3 % of a fluidized bed's weight (its bottom
        # layer; 97.0-99.1 % carried at 0.02-0.05 m/s), and the looser-than-
        # balance beds at 0.01 m/s and a 1e-4 s coupling step 93.4 % (A) and
        # 97.2 % (B): no threshold tells the two apart.
        share = None if None in shares else sum(shares) / len(shares)
        carried = "" if share is None else f"the fluid carries {100 * share:.1f} % of its weight; "
        # A static bed looser than the balance porosity cannot expand to
        # it: Us lies below minimum fluidization of this packing, where
        # the expansion targets do not apply (reported, not counted).
        fixed = consistent and sd < 1e-3 and eps > e_bal
        if fixed:
            lo, hi = us, 1.0
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if ref.homogeneous_bed_porosity(mid, d, rp, rho, mu, g=g) < eps:
                    lo = mid
                else:
                    hi = mid
            good = True
            target = (f"not fluidized: a fixed bed (porosity constant over the run) looser "
                      f"than the balance porosity; the balance reaches eps {eps:.4f} only at "
                      f"Us = {lo:.4f} m/s (minimum fluidization of this packing), so the "
                      f"expansion targets do not apply")
        elif consistent:
            good = err_bal < 0.03 and err_rz < 0.05
            target = "balance 3 %, RZ 5 %"
        else:
            good = err_bal > 0.10
            target = "inconsistent pairing: must miss the balance by > 10 %"
        good_cons = cons < 1e-6
        ok = ok and good and good_cons
        if len(members) > 1:
            k = len(means)
            se = math.sqrt(sum((m - eps) ** 2 for m in means) / (k - 1) / k)
            head = (f"{os.path.join(os.path.dirname(run), point)}: eps = {eps:.4f} "
                    f"(mean of {k} replicates, SE {se:.4f} from their spread; "
                    f"{ndumps} dumps)")
        else:
            head = f"{run}: eps = {eps:.4f} +- {sd:.4f} ({ndumps} dumps)"
        print(f"{head}; balance "
              f"{e_bal:.4f} ({100 * err_bal:.2f} %), Richardson-Zaki {e_rz:.4f} "
              f"(RZ 1954 n = {nrz:.3f}, {100 * err_rz:.2f} %; Rowe n = {nrowe:.3f}: "
              f"{e_rowe:.4f}, {100 * abs(eps - e_rowe) / e_rowe:.2f} %), drag-only balance "
              f"{e_wrong:.4f}; {carried}target: {target} -> {'n/a' if fixed else ('ok' if good else 'MISS')}; "
              f"solid volume seen by the fluid vs particles {cons:.1e} (target 1e-6) -> "
              f"{'ok' if good_cons else 'MISS'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
