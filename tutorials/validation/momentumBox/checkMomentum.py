"""Momentum budget of validation 5.

Per coupling step n (postProcessing/coupling/momentum_0.dat): fluid
momentum Pf, particle momentum Pp, the coupling force of the step's last
DEM step Fp (drag + buoyancy), the fluid reaction Ff and the drag impulse
Jp the fluid still owes the particles (with dragUpdate demStep the DEM
re-evaluates the drag on every DEM step; the fluid gets the difference to
what it took at the next step). Velocity Verlet applies the last DEM
step's force for half a step in step n and the other half in step n+1, so
the particles' booked momentum is Pp + dt_dem Fp / 2. Then
    P*_n = Pf_n + Pp_n + dt_dem Fp_n / 2 + Jp_n
must grow by dt_f (M g + B) per step, B = -rho_f V_s g the buoyancy on
the particles (in pairing B it is Fp + Ff). Pairing A's -V_p grad p on the
particles is not external: read through the transpose of the volume
spreading it complements the fluid's -eps grad p, and the two sum to
-sum_c V_c grad p_c = 0 over the periodic box; a particle reading its own
cell only (with the divided spreading) leaves a residual. The first
coupling step is left out: LIGGGHTS's setup evaluates the first force
before the first half kick, so that step applies it N full steps.
"""
import math
import os
import re
import sys

from granularpost import foamio


def main(run):
    p = foamio.read_params(os.path.join(run, "caseParameters"))
    dtf = p["dtFluid"]
    dtd = dtf / p["nDem"]
    rows = [list(map(float, l.split())) for l in
            open(os.path.join(run, "postProcessing", "coupling", "momentum_0.dat"))
            if not l.startswith("#")]
    n_part = rows[0][13]
    vs = n_part * math.pi * p["d"] ** 3 / 6
    m = vs * p["rhoP"]
    gm = float(p.get("gravity", 9.81))
    g = (0.0, 0.0, -gm)
    # Without gravity (the stability variants) the net impulse of a step is
    # a sum of random drags that cancel, far below the round-off of the
    # momenta being summed; the scale is then the particles' momentum
    # content sqrt(2 M KE) (>= sum of m|v|, from DEM/post/energy.dat).
    content = 0.0
    epath = os.path.join(run, "DEM", "post", "energy.dat")
    if gm == 0 and os.path.exists(epath):
        ke = [float(l.split()[2]) for l in open(epath) if l.strip() and not l.startswith("#")]
        content = math.sqrt(2 * m * max(ke)) if ke else 0.0
    worst_budget = 0.0
    ext_total = 0.0
    for a, b in zip(rows[1:], rows[2:]):
        ff, fp, pf, pp = b[1:4], b[4:7], b[7:10], b[10:13]
        ffa, fpa, pfa, ppa = a[1:4], a[4:7], a[7:10], a[10:13]
        jb = b[15:18] if len(b) >= 18 else (0.0, 0.0, 0.0)
        ja = a[15:18] if len(a) >= 18 else (0.0, 0.0, 0.0)
        for k in range(3):
            star_b = pf[k] + pp[k] + 0.5 * dtd * fp[k] + jb[k]
            star_a = pfa[k] + ppa[k] + 0.5 * dtd * fpa[k] + ja[k]
            ext = dtf * (m - p["rhoF"] * vs) * g[k]
            # the step's external impulse (all zero at rest in still
            # fluid: then the change itself, which must be 0)
            scale = (dtf * m * gm if gm else content) or 1.0
            worst_budget = max(worst_budget, abs(star_b - star_a - ext) / scale)
        ext_total += dtf * m * gm
    # equal and opposite drag: the solver's own per-step figure
    mismatch = None
    logf = os.path.join(run, "log.voidFractionPimpleFoam")
    for line in open(logf):
        if "max relative mismatch" in line:
            mismatch = float(line.split()[-1])
    cp = open(os.path.join(run, "constant", "couplingProperties")).read()
    model = " ".join(re.search(r"^%s\s+(\w+);" % key, cp, re.M).group(1)
                     if re.search(r"^%s\s+(\w+);" % key, cp, re.M) else "-"
                     for key in ("modelType", "pressureGradientForce", "voidFractionModel"))
    print(f"momentumBox {run} ({model}): {len(rows)} coupling steps, {int(n_part)} particles; "
          f"worst per-step budget error {worst_budget:.3e} of the step's "
          f"external impulse{'' if gm else ' (no gravity: of the momentum content)'} "
          f"(target 1e-10); drag exchange mismatch "
          f"{mismatch:.3e} (target 1e-12)")
    ok = worst_budget < 1e-10 and mismatch is not None and mismatch < 1e-12
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
