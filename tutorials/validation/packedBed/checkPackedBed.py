"""Checks packedBed runs.

1. Consistency (1 %): the pressure drop between the first and last cell
   layers (both in free flow at the inlet velocity, so no momentum-flux
   difference) times the cross-section equals the sum of the drag forces
   the solver gave the particles (postProcessing/coupling/momentum_0.dat).
2. Physics (10 %): the same drop against Ergun.
The ideal drop n f(eps, Us/eps) L of a bed with sharp edges is printed too:
the collocated solver smears the porosity jump over one cell at each bed
edge, which lowers the drag in the two edge layers (about 1 % for 60
layers, about 4 % for 20).
"""
import math
import os
import sys

from granularpost import foamio
from granularpost import references as ref


def check(run):
    p = foamio.read_params(os.path.join(run, "caseParameters"))
    d, a, rho = p["d"], p["a"], p["rhoF"]
    mu = rho * p["nuF"]
    nxy, nb, nz = int(p["nxy"]), int(p["nBed"]), int(p["nz"])
    us = p["Us"]
    eps = 1 - 2 * math.pi * d ** 3 / 6 / a ** 3
    t = foamio.latest_time(run)
    pk = foamio.read_internal(os.path.join(run, t, "p"))
    layer = nxy * nxy

    def mean_layer(k):
        return sum(pk[k * layer:(k + 1) * layer]) / layer

    dp_sim = rho * (mean_layer(0) - mean_layer(nz - 1))
    area = (nxy * a) ** 2
    rows = [l for l in open(os.path.join(run, "postProcessing", "coupling",
                                         "momentum_0.dat"))
            if not l.startswith("#")]
    drag_sum = -float(rows[-1].split()[3])  # Ffluid_z = -(drag on particles)
    dp_drag = drag_sum / area
    bed = nb * a
    n = (1 - eps) / (math.pi * d ** 3 / 6)
    dp_own = n * ref.di_felice_force(d / 2, eps, us / eps, rho, mu, "B") * bed
    dp_ergun = ref.ergun_dp_per_length(us, eps, d, rho, mu) * bed
    e_drag = abs(dp_sim - dp_drag) / dp_drag
    e_own = abs(dp_sim - dp_own) / dp_own
    e_erg = abs(dp_sim - dp_ergun) / dp_ergun
    print(f"{run}: Us={us} eps={eps:.4f} dp sim={dp_sim:.4f} Pa; sum of "
          f"solver drag/A={dp_drag:.4f} Pa ({100 * e_drag:.3f} %, target 1 %);"
          f" Ergun={dp_ergun:.4f} Pa ({100 * e_erg:.2f} %, target 10 %); "
          f"ideal sharp-edged bed={dp_own:.4f} Pa ({100 * e_own:.2f} %)")
    return e_drag < 0.01 and e_erg < 0.10


ok = all([check(r) for r in sys.argv[1:]])
sys.exit(0 if ok else 1)
