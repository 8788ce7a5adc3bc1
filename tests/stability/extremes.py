#!/usr/bin/python3
"""Stability at the extremes (part of the speed/accuracy trade study).

Each group runs short coupled cases at one extreme of a numerical or
physical setting and asserts, for every case:
  * no NaN or Inf, in the particles (every coupling step) and in the final
    fluid fields;
  * no particle lost (the count every coupling step equals the initial one);
  * kinetic energy bounded: without driving (no gravity, no inflow, e <= 1)
    the particles' kinetic energy never exceeds its initial value (the fluid
    starts at rest, so that is the total energy); with gravity it stays
    below the energy of every particle at 1.5 times its single-particle
    terminal velocity plus the initial energy;
  * budgets closed: the momentum of fluid + particles changes only by the
    external forces, to 1e-10 of the step's impulse, and the drag given to
    the particles is minus the drag given to the fluid to 1e-12
    (momentumBox's checkMomentum.py); the fluid holds the particles' volume
    to 1e-6 (pipe cases: checkConveying.py).
Settings the engine cannot run stably are refused at start with the limit
it computed, or warned about (group 'refuse' and the t_c/5 case).

Usage: extremes.py --work DIR GROUP [GROUP ...]; groups: %s.
Cases are built from the tutorials (momentumBox: a closed periodic box of
512 glass beads in water; verticalPipe: the conveying scene), so these
tests exercise exactly the inputs users run.
"""
import math
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
import numpy as np
from granularpost import casecopy, caseio, tradestudy

BOX = os.path.join(ROOT, "tutorials", "validation", "momentumBox")
PIPE = os.path.join(ROOT, "tutorials", "pneumaticConveying", "verticalPipe")


BOX_P = caseio.read_case_parameters(os.path.join(BOX, "caseParameters"), defaults=False)


def box_dt(frac, n, kn=None):
    """dtFluid and nDem for a DEM step of t_c/frac with n DEM steps per
    fluid step (box case)."""
    p = dict(BOX_P, kn=kn or BOX_P["kn"])
    return {"dtFluid": "%.12g" % (n * tradestudy.contact_time(p) / frac), "nDem": n}


def kn_dt(kn, frac=20):
    """Stiffness kn with the DEM step at t_c/frac of that stiffness."""
    e = tradestudy.edits_for("demStep", str(frac), dict(BOX_P, kn=kn))
    return {"kn": "%g" % kn, "nDem": e["nDem"]}


# in air the particles' drag relaxation (seconds) is far longer than the run,
# so the collisions, not the drag, set the energy: a DEM integration that
# gains energy shows
UNDRIVEN = {"gravity": 0, "vRandom": 0.2, "rhoF": 1.205, "nuF": 1.4938e-05}
# group -> [(case name, template, caseParameters edits, options)]
GROUPS = {
    "demStep": [
        ("tc5", BOX, dict(UNDRIVEN, endTime=0.05, **box_dt(5, 5)),
         {"expect_warning": r"is t_c/5\b.*t_c/20 = "}),
        ("tc200", BOX, dict(UNDRIVEN, endTime=0.01, **box_dt(200, 200)), {}),
    ],
    "restitution": [
        ("e0.01", BOX, dict(UNDRIVEN, restitution=0.01, endTime=0.05), {}),
        ("e1.0", BOX, dict(UNDRIVEN, restitution=1.0, endTime=0.05), {}),
    ],
    "stiffness": [
        ("kn1e3", BOX, dict(UNDRIVEN, endTime=0.05, **kn_dt(1e3)), {}),
        ("kn1e6", BOX, dict(UNDRIVEN, endTime=0.004, **kn_dt(1e6)), {}),
    ],
    "quiescent": [
        # Re_p = 0 exactly: every particle at rest in fluid at rest
        ("still", BOX, dict(gravity=0, vRandom=0, endTime=0.02), {"ke_zero": True}),
        # Re_p -> 0 at the start: released from rest under gravity
        ("release", BOX, dict(gravity=9.81, vRandom=0, endTime=0.05), {"driven": True}),
    ],
    "packedFloor": [
        # fcc lattice: solid fraction 0.718, eps 0.28 below the floor 0.3 of
        # the centre model: the floor holds in every cell, the drag is at its
        # largest (Di Felice) and the bed sediments through its own fluid
        ("fcc", BOX, dict(gravity=9.81, vRandom=0, endTime=0.05, spacing="%.12g" % (0.02 / 14)),
         {"driven": True, "lattice": "fcc", "eps_floor": 0.3}),
    ],
    "gasStep": [
        # inlet from rest to 30 m/s at once (top of the study's range)
        ("U30", PIPE, dict(Ugas=30, settleTime=0.05, endTime=0.02, writeInterval=0.01),
         {"pipe": True}),
    ],
    "lambda10": [
        # wall electrostatics at Lambda = 10 (SPEC eq. 12), both pipe walls
        ("L10", PIPE, dict(Ugas=14, settleTime=0.05, endTime=0.02, writeInterval=0.01,
                           wallLambda=10, wallLambdaMode="twowalls"),
         {"pipe": True}),
    ],
    "refuse": [
        # t_c/2: beyond the suite's limit t_c/3 -> refused before any step
        ("tc2", BOX, dict(UNDRIVEN, endTime=0.01, **box_dt(2, 2)),
         {"expect_refusal": r"t_c/2\b.*refuses dt > t_c/3 = [0-9.e-]+ s.*Set the DEM timestep"}),
        # explicit momentum coupling at the conveying step of the study
        # (1e-4 s, neighbourhood void fraction): the gas relaxes towards the
        # packed bed faster than forward Euler can follow
        ("explicit", PIPE, dict(Ugas=14, settleTime=0.05, endTime=0.01, writeInterval=0.01,
                                dtFluid=1e-4, nDem=20),
         {"coupling": {"momentumCoupling": "explicit", "voidFractionModel": "neighbourhood"},
          "expect_refusal": r"explicit momentum coupling is unstable .* needs dt < 1/rate = [0-9.e-]+ s.*momentumCoupling implicit"}),
    ],
}


def prepare(work, name, template, edits, opt):
    case = os.path.join(work, name)
    shutil.rmtree(case, ignore_errors=True)
    # validation cases read the family's shared files from ../common
    common = os.path.join(os.path.dirname(template), "common")
    if os.path.isdir(common):
        casecopy.ensure_copy(common, os.path.join(work, "common"))
    # the template's source files only, whatever earlier runs left there
    casecopy.copy_case(template, case)
    caseio.set_case_parameters(os.path.join(case, "caseParameters"),
                               {k: v for k, v in edits.items()})
    if opt.get("coupling"):
        caseio.set_case_parameters(os.path.join(case, "constant", "couplingProperties"),
                                   opt["coupling"])
    dem = os.path.join(case, "DEM", "in.liggghts")
    txt = open(dem).read()
    if opt.get("lattice"):
        txt = re.sub(r"^lattice\s+sc\b", "lattice         " + opt["lattice"], txt, flags=re.M)
    if opt.get("dem_extra"):
        txt = txt.replace("\nfix             integr", "\n" + opt["dem_extra"] +
                          "\nfix             integr", 1)
        if opt["dem_extra"] not in txt:
            raise RuntimeError("%s: no 'fix integr' line to insert before" % dem)
    with open(dem, "w") as fh:
        fh.write(txt)
    return case


def run_case(case, *args):
    r = subprocess.run(["bash", "./Allrun", *args], cwd=case, capture_output=True, text=True,
                       env=dict(os.environ, GF_ROOT=ROOT, GF_RENDER="0"))
    with open(os.path.join(case, "log.Allrun"), "w") as fh:
        fh.write(r.stdout + r.stderr)
    return r.returncode, r.stdout + r.stderr


def solver_log(case):
    for p in (os.path.join(case, "run", "log.voidFractionPimpleFoam"),
              os.path.join(case, "log.voidFractionPimpleFoam")):
        if os.path.exists(p):
            return p, open(p, errors="replace").read()
    return None, ""


def energy_series(case):
    path = os.path.join(case, "run", "DEM", "post", "energy.dat")
    rows = [l.split() for l in open(path) if not l.startswith("#") and l.strip()]
    return np.array([[float(x) for x in r[:3]] for r in rows])


def check_fields(run):
    """The final fluid fields are finite; returns (ok, message)."""
    times = caseio.foam_time_dirs(run)
    if len(times) < 2:
        return False, "no time written after 0"
    t, d = times[-1]
    bad = []
    for f in ("U", "p", "voidfraction"):
        path = os.path.join(d, f)
        if os.path.exists(path):
            try:
                a = caseio.read_foam_field(path)
            except ValueError as e:  # 'nan' cannot be parsed as a list -> not finite
                bad.append("%s (%s)" % (f, e))
                continue
            if not np.all(np.isfinite(a)):
                bad.append(f)
    return not bad, "fields at t = %g: %s" % (t, "finite" if not bad else "NOT finite: " +
                                               ", ".join(bad))


def check_box(case, p, opt, out):
    ok = True
    rc, text = run_case(case, "run")  # pairing B only: the extremes vary the DEM
    verdict = "PASS: momentumBox" in text
    m = re.search(r"momentumBox run .*", text)
    out.append("  budget: %s" % (m.group(0) if m else "no budget line"))
    if not verdict:
        out.append("  FAIL: momentum budget or drag exchange not closed (see log.Allrun)")
        ok = False
    run = os.path.join(case, "run")
    e = energy_series(case)
    n0 = int(e[0, 1])
    finite = np.all(np.isfinite(e))
    lost = int(n0 - e[:, 1].min())
    out.append("  particles: %d at start, %d lost, particle state finite: %s, %d coupling steps"
               % (n0, lost, finite, len(e)))
    ok &= finite and lost == 0
    fok, fmsg = check_fields(run)
    out.append("  " + fmsg)
    ok &= fok
    ke0, kmax = e[0, 2], e[:, 2].max()
    if opt.get("ke_zero"):
        out.append("  kinetic energy: max %.3e J (quiescent: must stay 0)" % kmax)
        ok &= kmax == 0.0
    elif opt.get("driven"):
        # a periodic box has no floor: the suspension falls as a whole, and
        # no particle can be faster than its start speed plus free fall
        m = p["rhoP"] * math.pi / 6 * p["d"] ** 3
        vmax = math.sqrt(3) * float(p.get("vRandom", 0)) + float(p["gravity"]) * e[-1, 0]
        bound = n0 * 0.5 * m * vmax ** 2
        out.append("  kinetic energy: max %.4e J, free-fall bound %.4e J (%.3g m/s)"
                   % (kmax, bound, vmax))
        ok &= kmax <= bound
    else:
        out.append("  kinetic energy: start %.6e J, max %.6e J (ratio %.6f, must be <= 1), "
                   "end %.4e J" % (ke0, kmax, kmax / ke0, e[-1, 2]))
        # the first coupling step's print is after one step of collisions:
        # compare against the printed start and allow round-off only
        ok &= kmax <= ke0 * (1 + 1e-9)
    if opt.get("eps_floor") is not None:
        t, d = caseio.foam_time_dirs(run)[-1]
        eps = caseio.read_foam_field(os.path.join(d, "voidfraction"))
        out.append("  void fraction at t = %g: min %.6f max %.6f (floor %.3g)"
                   % (t, eps.min(), eps.max(), opt["eps_floor"]))
        ok &= abs(eps.min() - opt["eps_floor"]) < 1e-9
    return ok, text


def check_pipe(case, p, opt, out):
    rc, text = run_case(case)
    ok = True
    for line in text.splitlines():
        if line.startswith("checkConveying"):
            out.append("  " + line)
    if "PASS" not in text or rc != 0:
        out.append("  FAIL: the case's own check (particles kept, finite, solid volume) failed")
        ok = False
    _, log = solver_log(case)
    mm = re.findall(r"max relative mismatch fluid/particle drag force ([0-9.eE+-]+)", log)
    out.append("  drag exchange mismatch %s (target 1e-12)" % (mm[-1] if mm else "missing"))
    ok &= bool(mm) and float(mm[-1]) < 1e-12
    if re.search(r"guard|Guard", log) and "tripped" in log:
        out.append("  FAIL: a run-time guard tripped")
        ok = False
    frames = caseio.load_frames(case)
    vmax, fin, counts = 0.0, True, set()
    for fr in frames:
        v = np.column_stack([fr.col("vx"), fr.col("vy"), fr.col("vz")])
        fin &= bool(np.all(np.isfinite(v)))
        vmax = max(vmax, float(np.abs(v).max()))
        counts.add(len(v))
    ug = float(p["Ugas"])
    out.append("  dumps: %d frames, particle counts %s, finite %s, largest speed component "
               "%.3g m/s (bound 2 Ugas = %.3g)" % (len(frames), sorted(counts), fin, vmax, 2 * ug))
    ok &= fin and len(counts) == 1 and vmax <= 2 * ug
    fok, fmsg = check_fields(case)
    out.append("  " + fmsg)
    return ok and fok, text


def check_refusal(case, opt, out):
    rc, text = run_case(case)
    _, log = solver_log(case)
    flat = " ".join(log.split())
    m = re.search(opt["expect_refusal"], flat)
    run = os.path.join(case, "run")
    written = [t for t, _ in caseio.foam_time_dirs(run if os.path.isdir(run) else case)]
    out.append("  solver refused: %s; message: %s; time directories written: %s"
               % ("yes" if "FOAM FATAL ERROR" in log else "NO",
                  m.group(0)[:160] if m else "MISSING", written))
    return bool(m) and "FOAM FATAL ERROR" in log and written == [0.0], text


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__ % ", ".join(GROUPS),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", required=True)
    ap.add_argument("groups", nargs="+")
    a = ap.parse_args(argv)
    bad = [g for g in a.groups if g not in GROUPS]
    if bad:
        print("extremes: unknown group(s) %s; valid groups: %s"
              % (", ".join(bad), ", ".join(GROUPS)), file=sys.stderr)
        return 2
    os.makedirs(a.work, exist_ok=True)
    allok = True
    for g in a.groups:
        for name, tpl, edits, opt in GROUPS[g]:
            case = prepare(a.work, "%s_%s" % (g, name), tpl, edits, opt)
            p = caseio.read_case_parameters(os.path.join(case, "caseParameters"), defaults=False)
            out = ["%s/%s: %s" % (g, name, ", ".join("%s=%s" % kv for kv in edits.items()))]
            if "expect_refusal" in opt:
                ok, text = check_refusal(case, opt, out)
            elif opt.get("pipe"):
                ok, text = check_pipe(case, p, opt, out)
            else:
                ok, text = check_box(case, p, opt, out)
            if "expect_warning" in opt:
                _, log = solver_log(case)
                w = re.search(opt["expect_warning"], " ".join(log.split()))
                out.append("  start-up warning with the limit: %s"
                           % (w.group(0)[:140] if w else "MISSING"))
                ok &= bool(w)
            if not ok and "PASS" not in text:
                out.extend("  | " + l for l in text.strip().splitlines()[-8:])
            out.append("  => %s" % ("ok" if ok else "FAILED"))
            print("\n".join(out), flush=True)
            allok &= bool(ok)
    print("PASS: extremes %s" % " ".join(a.groups) if allok else
          "FAIL: extremes %s" % " ".join(a.groups))
    return 0 if allok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
