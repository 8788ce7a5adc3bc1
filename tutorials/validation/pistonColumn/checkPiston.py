"""Check of the 1-D piston (see Allrun): the gas flux through each face of
the column against the closed form of SPEC eq. (3).

With a closed bottom, the total volume flux (gas + solids) through every
horizontal face is zero, so the gas flux through the face at height z is
minus the solids' flux: G(z) = d V_b(z)/dt, V_b the solid volume below z.
The beads move at the prescribed speed v, z_i(t) = z_i(0) + v t, so
V_b(z, t) = sum_i (the part of sphere i below z), a sum of sphere slices.

The coupling's time levels: the fluid step that ends at t^n sees the
porosity of the particles at t^(n-1) and, as its old time, at t^(n-2) (the
first step: none, its d(eps)/dt is zero), hence the closed form

    G(z, t^n) = [V_b(z, t^(n-1)) - V_b(z, t^(n-2))] / dt

and over the run, through a face the whole layer crosses, sum G dt =
-N V_p (each face's total is exact whatever the time levels). Targets:
correct equation, every face and step within 1e-6 of the layer's
displacement flux phi_l v A (phi_l the layer's solid fraction, A the
column's cross-section), within 5e-2 of it against the continuous rate
-v A_s(z, t^n - 1.5 dt) (A_s the beads' cross-section on the face), each
crossed face's total within 1e-6 of N V_p, the top's flux zero (1e-9);
diagnostic (dropDdtVoidFraction yes), |G| below 1e-9 of phi_l v A and the
solver's DIAGNOSTIC warning printed.

    python3 checkPiston.py RUN_DIR     (run: correct, runDiag: diagnostic)
"""
import glob
import math
import os
import re
import sys

import numpy as np

from granularpost import foamio
from granularpost.profiles import sphere_slice_volume

TOL_RATE = 1e-6      # per face and step, relative to the layer's flux phi_l v A
TOL_TOTAL = 1e-6     # each crossed face's total, relative to N V_p
TOL_DIAG = 1e-9      # |G| with the diagnostic, relative to phi_l v A
# the continuous rate -v A_s(z, t^n - 1.5 dt), relative to phi_l v A: the
# step's difference quotient of V_b, a piecewise cubic in t with kinks where
# a bead's pole crosses the face, differs from it by O(v dt / r) there
# (measured 2.3e-2 at v dt / r = 0.2)
TOL_CONT = 5e-2


def read_list(path, key="internalField"):
    txt = open(path).read()
    i = txt.index(key)
    rest = txt[i + len(key):]
    m = re.match(r"\s*uniform\s+([^;]+);", rest)
    if m:
        return None, float(m.group(1))
    m = re.match(r"\s*nonuniform\s+List<scalar>\s*(\d+)\s*\(([^)]*)\)", rest)
    if not m:
        raise ValueError("%s: cannot read %s" % (path, key))
    return int(m.group(1)), np.array(m.group(2).split(), float)


def top_flux(path):
    txt = open(path).read()
    b = txt[txt.index("boundaryField"):]
    t = b[b.index("top"):]
    m = re.search(r"value\s+(uniform\s+([-0-9.eE+]+)|nonuniform\s+List<scalar>\s*\d+\s*\(([^)]*)\))",
                  t)
    if m.group(2) is not None:
        return float(m.group(2))
    return float(np.sum(np.array(m.group(3).split(), float)))


def lattice(p):
    s = p["spacing"]
    ax = [(i + 0.5) * s for i in range(int(math.floor(p["width"] / s + 1e-9)))]
    az = [(k + 0.5) * s for k in range(int(math.ceil(p["zLo"] / s - 0.5 - 1e-9)), 10 ** 4)
          if p["zLo"] <= (k + 0.5) * s <= p["zHi"]]
    return len(ax) ** 2, np.array(az)


def main(run):
    p = foamio.read_params(os.path.join(run, "caseParameters"))
    dt, v, r = p["dtFluid"], p["vPiston"], 0.5 * p["d"]
    nz = int(p["nz"])
    dz = p["height"] / nz
    area = p["width"] ** 2
    per_layer, zc0 = lattice(p)
    n = per_layer * len(zc0)
    vp = math.pi / 6 * p["d"] ** 3
    phil = vp / p["spacing"] ** 3
    flux_scale = phil * v * area
    zf = dz * np.arange(1, nz)           # the internal faces, bottom to top

    def vbelow(t):
        z = zc0 + v * t
        return per_layer * sphere_slice_volume(z[None, :], r, -1.0, zf[:, None]).sum(axis=1)

    times = sorted((d for d in os.listdir(run) if re.match(r"^[0-9.eE+-]+$", d)
                    and os.path.isdir(os.path.join(run, d)) and float(d) > 0), key=float)
    if not times:
        print("checkPiston: %s: no time directories" % run)
        return 1
    diag = os.path.basename(os.path.normpath(run)) == "runDiag"
    def rate(t):
        # the continuous closed form: -v times the solid area on each face
        z = zc0 + v * t
        a = np.clip(r ** 2 - (zf[:, None] - z[None, :]) ** 2, 0.0, None)
        return -v * per_layer * math.pi * a.sum(axis=1)

    worst, worst_at, total, tops = 0.0, None, np.zeros(nz - 1), []
    worst_cont = 0.0
    steps = 0
    for d in times:
        t = float(d)
        k = int(round(t / dt))
        cnt, g = read_list(os.path.join(run, d, "phi"))
        if cnt != nz - 1:
            print("checkPiston: %s/phi: %s internal faces, expected %d" % (d, cnt, nz - 1))
            return 1
        expect = np.zeros(nz - 1) if (diag or k < 2) else \
            (vbelow((k - 1) * dt) - vbelow((k - 2) * dt)) / dt
        err = np.max(np.abs(g - expect)) / flux_scale
        if err > worst:
            worst, worst_at = err, (t, zf[int(np.argmax(np.abs(g - expect)))])
        if not diag and k >= 2:
            worst_cont = max(worst_cont,
                             np.max(np.abs(g - rate((k - 1.5) * dt))) / flux_scale)
        total += g * dt
        tops.append(top_flux(os.path.join(run, d, "phi")))
        steps += 1
    tend = float(times[-1])
    print("checkPiston: %s: %d beads (%d layers, solid fraction %.4f), v = %g m/s, %d fluid "
          "steps to t = %g s, %d faces" % (run, n, len(zc0), phil, v, steps, tend, nz - 1))
    ok = steps == int(round(p["endTime"] / dt))
    if not ok:
        print("checkPiston: %d steps written, expected %d" % (steps, int(round(p["endTime"] / dt))))
    top = max(abs(x) for x in tops) / flux_scale
    print("checkPiston: gas flux through the open top: max |G| = %.2e of phi_l v A (target 0: "
          "no bead reaches it, target < %g)" % (top, TOL_DIAG))
    ok &= top < TOL_DIAG
    if diag:
        print("checkPiston: diagnostic dropDdtVoidFraction yes: max |G| over faces and steps "
              "%.2e of the layer's displacement flux phi_l v A = %.4e m3/s (target < %g: "
              "the gas is not displaced)" % (worst, flux_scale, TOL_DIAG))
        ok &= worst < TOL_DIAG
        log = open(os.path.join(run, "log.voidFractionPimpleFoam")).read()
        warned = "DIAGNOSTIC RUN, NOT THE CORRECT EQUATION" in log
        print("checkPiston: solver warned that the run is a diagnostic: %s" % warned)
        ok &= warned
    else:
        print("checkPiston: G(z, t^n) against [V_b(z, t^(n-1)) - V_b(z, t^(n-2))]/dt: max "
              "error %.2e of phi_l v A = %.4e m3/s (at t = %g s, z = %g m; target < %g)"
              % (worst, flux_scale, worst_at[0] if worst_at else 0,
                 worst_at[1] if worst_at else 0, TOL_RATE))
        ok &= worst < TOL_RATE
        print("checkPiston: G(z, t^n) against the continuous rate -v A_s(z, t^n - 1.5 dt), "
              "A_s the beads' cross-section on the face: max error %.2e of phi_l v A (target "
              "< %g)" % (worst_cont, TOL_CONT))
        ok &= worst_cont < TOL_CONT
        # faces the whole layer crossed before the last step's porosity
        zlo0, zhi0 = zc0[0] - r, zc0[-1] + r
        zlast = v * (tend - dt)
        crossed = (zf > zhi0) & (zf < zlo0 + zlast)
        if not crossed.any():
            print("checkPiston: no face fully crossed: run longer")
            return 1
        rel = np.abs(total[crossed] + n * vp) / (n * vp)
        print("checkPiston: faces the layer crossed (z = %s m): gas volume through each "
              "%s m3 against -N V_p = %.6e m3, max relative error %.2e (target < %g)"
              % (", ".join("%g" % z for z in zf[crossed]),
                 ", ".join("%.6e" % x for x in total[crossed]), -n * vp, rel.max(), TOL_TOTAL))
        ok &= rel.max() < TOL_TOTAL
        # the same, as the mean rate over the crossing time of the layer's
        # own thickness: -phi_l v A
        print("checkPiston: mean gas flux over a crossing, -N V_p v / (N/%d s) = %.4e m3/s "
              "= -phi_l v A" % (per_layer, -n * vp * v / (len(zc0) * p["spacing"])))
    print("checkPiston: %s" % ("ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "run"))
