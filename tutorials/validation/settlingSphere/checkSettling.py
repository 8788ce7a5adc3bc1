"""Checks one settlingSphere run against the independent references."""
import math
import os
import sys

from granularpost import foamio
from granularpost import references as ref


def main(run):
    p = foamio.read_params(os.path.join(run, "caseParameters"))
    d, rho_p, rho = p["d"], p["rhoP"], p["rhoF"]
    mu = rho * p["nuF"]
    # The particle sees the porosity of its own cell (centre method)
    vcell = p["width"] ** 2 * p["cellHeight"]
    eps = 1 - math.pi * d ** 3 / 6 / vcell
    data = []
    for line in open(os.path.join(run, "DEM", "post", "velocity.dat")):
        if line.startswith("#"):
            continue
        t, z, vz = map(float, line.split())
        data.append((t, -vz))
    t0 = data[0][0] - p["dtFluid"]
    g = foamio.gravity(run)  # the run's own |g|
    vt = ref.terminal_slip(d, rho_p, rho, mu, eps, g=g)
    hist = ref.settling_history(d, rho_p, rho, mu, data[-1][0] - t0 + p["dtFluid"],
                                p["dtFluid"] / 20, eps, g=g)
    dt_h = p["dtFluid"] / 20

    def v_ode(t):
        i = min(int((t - t0) / dt_h), len(hist) - 2)
        (ta, va), (tb, vb) = hist[i], hist[i + 1]
        return va + (vb - va) * ((t - t0) - ta) / (tb - ta)

    err_hist = max(abs(v - v_ode(t)) for t, v in data) / vt
    # terminal: mean over the last 10 % of the run, which must be steady to
    # 0.5 % (the centre method's porosity steps as the sphere crosses cells)
    tail = [v for t, v in data if t > t0 + 0.9 * (data[-1][0] - t0)]
    v_end = sum(tail) / len(tail)
    err_term = abs(v_end - vt) / vt
    steady = (max(tail) - min(tail)) / vt
    print(f"{run}: eps={eps:.6f} v_terminal ref={vt:.6g} m/s sim={v_end:.6g} "
          f"m/s err={100 * err_term:.3f} % (target 1 %); history max err "
          f"{100 * err_hist:.3f} % of v_t (target 2 %); tail spread "
          f"{100 * steady:.3f} %")
    ok = err_term < 0.01 and err_hist < 0.02 and steady < 0.005
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
