"""Attrition at a sharp bend (SPEC 7 E): the case writer, the gas boundary
switch, the self-checks and the post-processing of the bend scene
(tutorials/pneumaticConveying/attritionBend).

The scene: the family's vertical pipe (granularpost.pipecase) runs bendTime
seconds of developed flow with periodic solids; then the top closes (a
wall for the gas and the DEM), the outlet moves to an opening in the side
wall y = pipeWidth near the top, the DEM's periodicity ends (walls at x = 0
and x = pipeLength), the particles that reach the opening are removed and
counted (fix breakage/ghadiri's outlet) and breakage is active.

* One mesh with both patches: ``outlet`` (the top, x = pipeLength) and
  ``sideOutlet`` (the opening: x in [xOutLo, xOutHi] on y = pipeWidth, with
  xOutHi = pipeLength - outletGap, xOutLo = xOutHi - outletLength). Before the
  bend the top is the fixed-pressure outlet and the opening a no-slip wall;
  ``switch`` turns the write at bendTime into the other state (the top a
  no-slip wall with zero-gradient pressure, the opening the fixed-pressure
  outlet) before the solver goes on from it: a stop-and-restart, so every
  later write carries the bend's boundary types and a resume needs nothing.
* ``prepare`` writes, beside pipecase's files: system/bendMesh, which the
  case's system/blockMeshDict includes (three blocks along x, two when the
  opening ends at the top), 0/U with both patches, DEM/in.bendGeometry (the
  opening for the DEM: the DEM wall y = pipeWidth stays whole, and a
  particle whose centre comes within 1.05 d0/2 of it in front of the
  opening is removed and counted before it touches it; the sampling
  interval).
* ``check`` prints PASS/FAIL on the scene's checks; ``post`` writes results/
  (W'(t), event counts, impact velocities, final sizes, the fit of D with
  its residuals, metrics.json).
* Fines: pieces below the cut dCut are not kept in the DEM but counted
  (breakage's fines tally, part of the mass balance and of W'). The
  scene's default cut, 2 mm, is above every chip and fragment the scene's
  speeds produce (SPEC's soft spring cannot hold them against the closed
  top, doc/physics.md 7 E): only the shrinking mothers stay in the DEM, and
  the final size distribution adds the fines by size from the event log
  (fines_pieces, size_distribution).

W'(t), the weight fraction attrited (the suite's choice, doc/physics.md 7 E):
the mass broken off the original particles (the atoms present at the bend)
over their mass M0 at the bend, wherever it went: fines, pieces in the pipe
and pieces that left through the opening, (M0 - m_orig - m_orig,out)/M0
(column W; the fit uses it); and the attrited mass still in the pipe, fines
plus the pieces' mass in the pipe, (fines + m - m_orig)/M0 (column
W_inPipe, lower once pieces leave). The time is counted from the bend.

    python3 -m granularpost.bend prepare CASE
    python3 -m granularpost.bend switch CASE TIME     (the write at bendTime)
    python3 -m granularpost.bend check CASE
    python3 -m granularpost.bend post CASE
"""

import bisect
import glob
import json
import math
import os
import re
import subprocess
import sys

from . import parameters, pipecase

SCHEMA = "caseParameters.schema"
MASS_TOL = 1e-12     # relative mass balance
MONO_TOL = 1e-12     # W' may not fall by more than this (round-off of the sums)
FINES_LOG_TOL = 1e-9  # the event log's fines (12 digits a row) against breakage's tally
# a particle in front of the opening leaves when its centre is within
# OUTLET_REACH d0/2 of the wall plane: before any particle (none is larger
# than d0) touches the DEM wall there
OUTLET_REACH = 1.05


def _f(v):
    return "%.17g" % float(v)


def _write(path, text):
    pipecase._write(path, text)


def _read(path):
    with open(path) as fh:
        return fh.read()


def params(case):
    """The resolved parameters of the case (validated)."""
    schema = os.path.join(case, SCHEMA)
    if not os.path.isfile(schema):
        schema = pipecase.schema_path()
    values, errors = parameters.validate(os.path.join(case, "caseParameters"), schema)
    if errors:
        raise ValueError("\n".join(errors))
    return values, schema


def geometry(p):
    """Cells and stations of the opening: dict with h (cell length), xLo, xHi,
    nBelow, nOpen, nAbove (cells along x below, in and above the opening).
    ValueError when the opening does not fit the cells."""
    L, nx = float(p["pipeLength"]), int(p["nCellsX"])
    h = L / nx
    lo_len, gap = float(p["outletLength"]), float(p["outletGap"])
    counts = {}
    for name, v in (("outletLength", lo_len), ("outletGap", gap)):
        n = v / h
        if abs(n - round(n)) > 1e-6:
            raise ValueError("keyword %s value %g: not a multiple of the cell length "
                             "pipeLength/nCellsX = %g m" % (name, v, h))
        counts[name] = int(round(n))
    n_open, n_above = counts["outletLength"], counts["outletGap"]
    n_below = nx - n_open - n_above
    if n_open < 1 or n_below < 1:
        raise ValueError("the opening (outletLength %g, outletGap %g m) does not fit the "
                         "pipe of %d cells of %g m with at least one cell below it"
                         % (lo_len, gap, nx, h))
    x_hi = (n_below + n_open) * h
    x_lo = n_below * h
    return {"h": h, "xLo": x_lo, "xHi": x_hi, "nBelow": n_below, "nOpen": n_open,
            "nAbove": n_above}


def block_mesh(p, g):
    """system/blockMeshDict: the pipe in blocks along x split at the opening."""
    L, W, d = float(p["pipeLength"]), float(p["pipeWidth"]), float(p["d"])
    xs = [0.0, g["xLo"], g["xHi"]] + ([L] if g["nAbove"] else [])
    ns = [g["nBelow"], g["nOpen"]] + ([g["nAbove"]] if g["nAbove"] else [])
    xs[-1] = L
    verts, blocks, low, high, fb = [], [], [], [], []
    for x in xs:
        verts += ["(%s 0 0)" % _f(x), "(%s %s 0)" % (_f(x), _f(W)),
                  "(%s 0 %s)" % (_f(x), _f(d)), "(%s %s %s)" % (_f(x), _f(W), _f(d))]
    ny = int(p["nCellsY"])
    for k, n in enumerate(ns):
        a, b = 4 * k, 4 * k + 4
        blocks.append("hex (%d %d %d %d %d %d %d %d) (%d %d 1) simpleGrading (1 1 1)"
                      % (a, b, b + 1, a + 1, a + 2, b + 2, b + 3, a + 3, n, ny))
        low.append("(%d %d %d %d)" % (a, b, b + 2, a + 2))
        high.append("(%d %d %d %d)" % (a + 1, a + 3, b + 3, b + 1))
        fb.append("(%d %d %d %d)" % (a, a + 1, b + 1, b))
        fb.append("(%d %d %d %d)" % (a + 2, b + 2, b + 3, a + 3))
    m = 4 * (len(xs) - 1)
    walls = low + [f for k, f in enumerate(high) if k != 1]
    return ("// included by system/blockMeshDict; written by granularpost.bend from\n"
            "// caseParameters (do not edit)\n"
            "// The bend scene's pipe (granularpost.bend): x along the pipe (gas inlet at\n"
            "// x = 0, the top outlet at x = %s), y across, z one diameter thick; the\n"
            "// side opening sideOutlet on y = %s for x in [%s, %s] m\n"
            "convertToMeters 1;\nvertices\n(\n    %s\n);\nblocks\n(\n    %s\n);\n"
            "boundary\n(\n"
            "    walls { type wall; faces ( %s ); }\n"
            "    sideOutlet { type patch; faces ( %s ); }\n"
            "    inlet { type patch; faces ( (0 2 3 1) ); }\n"
            "    outlet { type patch; faces ( (%d %d %d %d) ); }\n"
            "    frontAndBack { type empty; faces ( %s ); }\n);\n"
            % (_f(L), _f(W), _f(g["xLo"]), _f(g["xHi"]), "\n    ".join(verts),
               "\n    ".join(blocks), " ".join(walls), high[1], m, m + 1, m + 3, m + 2,
               " ".join(fb)))


def u_field(p, bent):
    u = float(p["Ugas"])
    top, side = (("{ type noSlip; }",
                  "{ type pressureInletOutletVelocity; value uniform (0 0 0); }") if bent else
                 ("{ type pressureInletOutletVelocity; value uniform (0 0 0); }",
                  "{ type noSlip; }"))
    return ("FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
            "// written by granularpost.bend from caseParameters (Ugas); before bendTime\n"
            "// the top is the outlet and the side opening a wall, after it the reverse\n"
            "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (%.10g 0 0);\n"
            "boundaryField\n{\n    walls { type noSlip; }\n"
            "    inlet { type fixedValue; value uniform (%.10g 0 0); }\n"
            "    outlet %s\n    sideOutlet %s\n    frontAndBack { type empty; }\n}\n"
            % (u, u, top, side))


def steps(p):
    """(DEM step after the bend, DEM step number at the bend, steps between
    breakage samples). Before the bend the DEM step is dtFluid/nDem, after
    it dtFluid/nDemBend (DEM/in.afterBend)."""
    dt0 = float(p["dtFluid"]) / int(p["nDem"])
    dt = float(p["dtFluid"]) / int(p["nDemBend"])
    s_bend = int(round(float(p["settleTime"]) / dt0)) + int(round(float(p["bendTime"]) / dt0))
    return dt, s_bend, max(1, int(round(float(p["bendSample"]) / dt)))


POISSON = 0.3     # LIGGGHTS model hooke: Young's moduli with this Poisson ratio
CHAR_VEL = 1.0    # and this characteristic velocity (m/s) give kn exactly


def hooke_k(reff, meff, yeff, vc=CHAR_VEL):
    """kn of LIGGGHTS 3.8 model hooke (normal_model_hooke.h)."""
    return 16.0 / 15.0 * math.sqrt(reff) * yeff * (
        15.0 * meff * vc * vc / (16.0 * math.sqrt(reff) * yeff)) ** 0.2


def hooke_moduli(p):
    """Young's moduli (particles, walls) for which model hooke gives kn to
    both pairs of the original particles: particle-particle R* = d/4,
    m* = m/2, particle-wall R* = d/2, m* = m (the wall's Y* from both
    types' moduli); and the effective moduli of the two pairs."""
    d, k = float(p["d"]), float(p["kn"])
    m = float(p["rhoP"]) * math.pi * d ** 3 / 6

    def yeff(reff, meff):
        return (k / (16.0 / 15.0 * reff ** 0.4 * (15.0 * meff * CHAR_VEL ** 2 / 16.0) ** 0.2)) \
            ** 1.25
    ypp, ypw = yeff(d / 4, m / 2), yeff(d / 2, m)
    c = 1.0 - POISSON ** 2
    y1 = 2.0 * c * ypp
    y2 = c / (1.0 / ypw - c / y1)
    return y1, y2, ypp, ypw


def stability(p):
    """(contact time / DEM step, the smallest body's diameter, its mass)
    after the bend for the stiffest-to-lightest contact there, a pair of
    the smallest bodies, under model hooke: t_c = pi sqrt(m*/k). The
    smallest body is a piece of the fines cut dCut (1e-4 m when dCut is
    0); with a cut above half the initial diameter d (no piece is kept
    below it, only the shrinking mothers), a mother shrunk to d/2 (seven
    eighths of its mass broken off)."""
    d = min(float(p["dCut"]) or 1e-4, float(p["d"]) / 2)
    m = float(p["rhoP"]) * math.pi * d ** 3 / 6
    _, _, ypp, _ = hooke_moduli(p)
    k = hooke_k(d / 4, m / 2, ypp)
    dt = float(p["dtFluid"]) / int(p["nDemBend"])
    return math.pi * math.sqrt(m / 2 / k) / dt, d, m


STEPS_PER_CONTACT = 10


def prepare(case):
    values, schema = params(case)
    if "rampStart" in values:
        raise ValueError("keyword rampStart: the bend scene has a fixed inlet")
    bt, end = float(values["bendTime"]), float(values["endTime"])
    wi = float(values["writeInterval"])
    if not bt < end:
        raise ValueError("keyword bendTime value %g: must be before endTime %g s" % (bt, end))
    k = bt / wi
    if abs(k - round(k)) > 1e-9:
        raise ValueError("keyword bendTime value %g: not a multiple of writeInterval %g s "
                         "(the solver stops and restarts at a write)" % (bt, wi))
    if int(values.get("nProcs", 1)) != 1:
        raise ValueError("keyword nProcs: breakage/ghadiri runs serial only (nProcs 1)")
    g = geometry(values)
    if values.get("dampingMode", "perPair") != "perPair":
        raise ValueError("keyword dampingMode: the bend's contact model (LIGGGHTS model hooke) "
                         "takes the restitution per pair; dampingMode single is not available")
    ratio, dmin, _ = stability(values)
    if ratio < STEPS_PER_CONTACT:
        raise ValueError("keyword nDemBend value %d: the DEM step after the bend, dtFluid/nDemBend "
                         "= %g s, resolves the contact of two bodies of d = %g m (the fines cut, "
                         "or d/2) "
                         "with %.3g steps, fewer than %d: raise nDemBend to at least %d (or dCut)"
                         % (int(values["nDemBend"]), float(values["dtFluid"]) /
                            int(values["nDemBend"]), dmin, ratio, STEPS_PER_CONTACT,
                            int(math.ceil(int(values["nDemBend"]) * STEPS_PER_CONTACT / ratio))))
    p = pipecase.prepare(case, values, schema)
    _write(os.path.join(case, "system", "bendMesh"), block_mesh(p, g))
    _write(os.path.join(case, "0", "U"), u_field(p, False))
    _, _, nsample = steps(p)
    d, W = float(p["d"]), float(p["pipeWidth"])
    y1, y2, _, _ = hooke_moduli(p)
    _write(os.path.join(case, "DEM", "in.bendGeometry"),
           "# the side opening, the breakage sampling and the contact model after the bend\n"
           "# (granularpost.bend; do not edit): model hooke's moduli give kn %g N/m to both\n"
           "# pairs of the original particles\n"
           "variable youngP equal %s\nvariable youngW equal %s\nvariable poisson equal %s\n"
           "variable charVel equal %s\n"
           % (float(p["kn"]), _f(y1), _f(y2), _f(POISSON), _f(CHAR_VEL))
           + "# the opening\n"
           "variable xOutLo equal %s\nvariable xOutHi equal %s\n"
           "# a particle leaves once its centre is within 1.05 d/2 of the wall plane there\n"
           "variable yOutlet equal %s\nvariable zMid equal %s\nvariable nBendSample equal %d\n"
           % (_f(g["xLo"]), _f(g["xHi"]), _f(W - OUTLET_REACH * d / 2), _f(d / 2), nsample))
    return p


def set_phase(case, bent, switching):
    _write(os.path.join(case, "DEM", "in.phase"),
           "# the solver segment's phase (written by the Allrun): bent 0 periodic developed\n"
           "# flow, 1 after bendTime; switching 1 in the segment that starts at bendTime\n"
           "variable bent equal %d\nvariable switching equal %d\n" % (bent, switching))


def set_segment(case, end):
    _write(os.path.join(case, "system", "segment"),
           "// the end of this solver segment (the Allrun; system/controlDict)\n"
           "endTime %s;\n" % _f(end))


def _set_patch(text, patch, body):
    rx = re.compile(r"^    %s\n    \{\n.*?^    \}\n" % re.escape(patch), re.S | re.M)
    new, n = rx.subn(lambda m: "    %s\n    {\n%s    }\n" % (patch, body), text, count=1)
    if n == 1:
        return new
    # one-line entries (the files written by bend/pipecase)
    rx1 = re.compile(r"^    %s \{[^\n]*\}\n" % re.escape(patch), re.M)
    new, n = rx1.subn(lambda m: "    %s\n    {\n%s    }\n" % (patch, body), text, count=1)
    if n != 1:
        raise ValueError("patch %s not found" % patch)
    return new


def switch(case, time_name):
    """The gas boundary conditions of the bend in the write time_name: the
    top (outlet) a no-slip wall with zero-gradient pressure, the opening
    (sideOutlet) the fixed-pressure outlet. Idempotent."""
    d = os.path.join(case, time_name)
    body = {"U": {"outlet": "        type            noSlip;\n",
                  "sideOutlet": "        type            pressureInletOutletVelocity;\n"
                                "        value           uniform (0 0 0);\n"},
            "p": {"outlet": "        type            zeroGradient;\n",
                  "sideOutlet": "        type            fixedValue;\n"
                                "        value           uniform 0;\n"}}
    for field, patches in body.items():
        path = os.path.join(d, field)
        text = _read(path)
        for patch, b in patches.items():
            text = _set_patch(text, patch, b)
        _write(path, text)
    return d


# ---------------------------------------------------------------- results

def _rows(path):
    return [line.split() for line in _read(path).split("\n")
            if line.strip() and not line.startswith("#")]


TALLY = ["step", "chips", "frags", "pieces", "fines", "deletedAllFines", "dropped", "mass",
         "outletMass", "outletCount", "M0", "massError", "growing", "lost", "origMass",
         "origOutletMass", "atoms"]


def tallies(case):
    """The breakage tallies after the bend, one dict a sample, by step; a
    resumed segment's rows replace the earlier segment's from its first step."""
    files = []
    for f in glob.glob(os.path.join(case, "DEM", "post", "breakage.*.txt")):
        rows = [[float(v) for v in r] for r in _rows(f) if len(r) == len(TALLY)]
        if rows:
            files.append((int(re.findall(r"breakage\.(\d+)\.txt$", f)[0]), rows))
    out = {}
    for first, rows in sorted(files):
        for s in [s for s in out if s >= first]:
            del out[s]
        for r in rows:
            out[int(r[0])] = dict(zip(TALLY, r))
    return [out[s] for s in sorted(out)]


EVENT_COLS = ["step", "time", "onset", "x", "y", "z", "vs", "mechanism", "d0", "dAfter", "ds",
              "nPieces", "dRem", "fines", "partner", "overlap", "tag", "scale"]


def events(case):
    f = os.path.join(case, "DEM", "post", "breakage_events.txt")
    if not os.path.isfile(f):
        return []
    out = []
    for r in _rows(f):
        e = dict(zip(EVENT_COLS, r))
        for k in EVENT_COLS:
            if k != "mechanism":
                e[k] = float(e[k])
        out.append(e)
    return out


def _sphere_d(mass, rho):
    return (6.0 * mass / (math.pi * rho)) ** (1.0 / 3.0)


def fines_pieces(ev, rho):
    """The fines of the logged events as (diameter, mass) pieces, from the
    event log's sizes (fix breakage/ghadiri, gf_laws.h ghadiriBreak):
    chipping with its chip below the cut, one sphere of the fines' mass
    (the chip d_s); fragmentation with every fragment below the cut
    (n_pieces 0), floor((d0/d_s)^3) fragments of d_s and a remainder with
    the rest of the fines' mass; fragmentation whose remainder alone is
    below the cut, that remainder. The pieces' masses add up to the logged
    fines mass of each event (the remainder takes the difference)."""
    out = []
    for e in ev:
        f = e["fines"]
        if e["mechanism"] not in ("chipping", "fragmentation") or f <= 0.0:
            continue
        if e["mechanism"] == "fragmentation" and int(e["nPieces"]) == 0 and e["ds"] > 0:
            n = int(math.floor((e["d0"] / e["ds"]) ** 3 * (1 + 1e-12)))
            mf = rho * math.pi * e["ds"] ** 3 / 6.0
            n = max(0, min(n, int(math.floor(f / mf * (1 + 1e-12)))))
            out.extend([(e["ds"], mf)] * n)
            rest = f - n * mf
            if rest > 1e-12 * f:
                out.append((_sphere_d(rest, rho), rest))
        else:
            out.append((_sphere_d(f, rho), f))
    return out


SIZE_EDGES = [0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0 + 1e-9]


def size_distribution(d0, particles, fines, edges=SIZE_EDGES):
    """Rows (xLow, xHigh, count, massFraction, countDEM, countFines,
    massFractionFines) of x = d/d0 for the particles in the DEM and the
    fines, each a list of (diameter, mass); mass fractions of the total
    mass of both."""
    n = len(edges) - 1
    cnt, cf, mass, mfin = [0] * n, [0] * n, [0.0] * n, [0.0] * n
    for fine, body in [(False, b) for b in particles] + [(True, b) for b in fines]:
        x = body[0] / d0
        for k in range(n):
            if edges[k] <= x < edges[k + 1]:
                (cf if fine else cnt)[k] += 1
                mass[k] += body[1]
                if fine:
                    mfin[k] += body[1]
                break
    mt = sum(b[1] for b in particles) + sum(b[1] for b in fines) or 1.0
    return [[a, min(b, 1.0), c + q, m / mt, c, q, mf / mt]
            for a, b, c, q, m, mf in zip(edges, edges[1:], cnt, cf, mass, mfin)]


def series(p, rows):
    """Time since the bend and W' columns of the tallies."""
    dt, s_bend, _ = steps(p)
    out = []
    for r in rows:
        m0 = r["M0"]
        w = (m0 - r["origMass"] - r["origOutletMass"]) / m0
        w_in = (r["fines"] + r["mass"] - r["origMass"]) / m0
        # a difference of sums: before any event its round-off (1e-17) may
        # be negative; clipped to 0 within the monotonicity tolerance
        out.append({"time": (r["step"] - s_bend) * dt,
                    "W": 0.0 if -MONO_TOL < w < 0 else w,
                    "W_inPipe": 0.0 if -MONO_TOL < w_in < 0 else w_in,
                    "chips": int(r["chips"]), "frags": int(r["frags"]),
                    "outletCount": int(r["outletCount"]), "outletMass": r["outletMass"],
                    "fines": r["fines"], "massError": r["massError"], "lost": int(r["lost"])})
    return out


def initial_mass(p):
    d, rho = float(p["d"]), float(p["rhoP"])
    return int(p["nParticles"]) * rho * math.pi * d ** 3 / 6


def _dump_rows(f):
    lines = _read(f).split("\n")
    i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    return [list(map(float, l.split())) for l in lines[i + 1:] if l.strip()]


def check(case):
    """The scene's self-checks; prints PASS/FAIL lines, returns 0 when all pass."""
    sys.path.insert(0, os.path.join(os.environ.get("GF_ROOT", ""), "tutorials",
                                    "pneumaticConveying"))
    import checkConveying as cc
    from . import foamio, runrecord
    par = foamio.read_params(os.path.join(case, "system", "parameters"))
    results = []

    def verdict(ok, what):
        results.append(ok)
        print("checkBend: %s %s" % ("PASS" if ok else "FAIL", what))

    covered, msg = runrecord.coverage(case, par["endTime"], par["dtFluid"])
    verdict(covered, "run record: %s" % msg)
    rows = tallies(case)
    if not rows:
        verdict(False, "no breakage tallies after the bend (DEM/post/breakage.*.txt)")
        return 1
    ser = series(par, rows)
    last = rows[-1]
    dt, s_bend, _ = steps(par)
    t_end = ser[-1]["time"]
    want = float(par["endTime"]) - float(par["bendTime"])
    # the samples fall on multiples of their interval in DEM steps, counted
    # from step 0, not from the bend: the last is within one interval of
    # the end
    verdict(want - float(par["bendSample"]) - dt < t_end <= want + dt,
            "tallies reach %.6g s after the bend (endTime - bendTime = %g s, samples every "
            "%g s), %d samples" % (t_end, want, float(par["bendSample"]), len(rows)))
    m_init = initial_mass(par)
    err_fix = max(abs(r["massError"]) for r in rows)
    err_init = max(abs(r["mass"] + r["fines"] + r["outletMass"] - m_init) / m_init for r in rows)
    verdict(err_fix <= MASS_TOL and err_init <= MASS_TOL,
            "mass balance: particles + fines + outlet against M0 at the bend: largest "
            "|error| %.2e, against the initial mass N rho pi d^3/6 = %.10g kg: %.2e "
            "(tolerance %g); at the end %.6g kg in %d particles, fines %.4g kg, outlet "
            "%.6g kg in %d particles" % (err_fix, m_init, err_init, MASS_TOL, last["mass"],
                                          int(last["atoms"]), last["fines"],
                                          last["outletMass"], int(last["outletCount"])))
    # lost atoms: breakage's own count (f_brk[15]) and the exact count from
    # its tallies, N + pieces - deleted as fines - outlet = atoms present
    # (LIGGGHTS' thermo with lost ignore resets the atom count it compares
    # with, so an atom lost between two thermo outputs escapes f_brk[15]
    # but not this)
    lost = max(int(r["lost"]) for r in rows)
    n0 = int(par["nParticles"])
    miss = max(abs(n0 + int(r["pieces"]) - int(r["deletedAllFines"]) - int(r["outletCount"])
                   - int(r["atoms"])) for r in rows)
    verdict(lost == 0 and miss == 0,
            "no lost atoms: breakage's count largest %d; atoms present against N + pieces "
            "inserted - deleted as fines - removed at the outlet: largest difference %d"
            % (lost, miss))
    ev = events(case)
    mech = ("chipping", "fragmentation", "dropped")
    cols = {"chipping": "chips", "fragmentation": "frags", "dropped": "dropped"}
    # at every sample: the log's rows up to its step against its counts
    steps_ev = {m: sorted(e["step"] for e in ev if e["mechanism"] == m) for m in mech}
    bad_rows = 0
    for r in rows:
        if any(bisect.bisect_right(steps_ev[m], r["step"]) != int(r[cols[m]]) for m in mech):
            bad_rows += 1
    n_log = {m: bisect.bisect_right(steps_ev[m], last["step"]) for m in mech}
    want_ev = {m: int(last[cols[m]]) for m in mech}
    verdict(bad_rows == 0 and ev == sorted(ev, key=lambda e: e["step"]),
            "every event logged: at each of the %d samples the log's rows up to it equal the "
            "counts (%d samples differ); at the last: log %s, counts %s; %d rows in all"
            % (len(rows), bad_rows, " ".join("%s %d" % kv for kv in n_log.items()),
               " ".join("%s %d" % kv for kv in want_ev.items()), len(ev)))
    # the fines' sizes come from the log (size_distribution.csv): its fines
    # mass must be breakage's tally (the log prints 12 digits)
    f_log = sum(e["fines"] for e in ev if e["step"] <= last["step"])
    n_fp = len(fines_pieces([e for e in ev if e["step"] <= last["step"]], float(par["rhoP"])))
    verdict(abs(f_log - last["fines"]) <= FINES_LOG_TOL * max(last["fines"], 1e-300),
            "fines in the event log: %.10g kg in %d pieces against breakage's tally %.10g kg "
            "(tolerance %g relative)" % (f_log, n_fp, last["fines"], FINES_LOG_TOL))
    drops = [b["W"] - a["W"] for a, b in zip(ser, ser[1:])]
    worst = min(drops) if drops else 0.0
    verdict(worst >= -MONO_TOL, "W'(t) monotone non-decreasing: largest fall %.2e "
                                "(tolerance %g), W' at the end %.6g (in the pipe %.6g)"
            % (max(0.0, -worst), MONO_TOL, ser[-1]["W"], ser[-1]["W_inPipe"]))
    fit = os.path.join(case, "results", "attrition_fit.json")
    if os.path.isfile(fit):
        doc = json.loads(_read(fit))
        dd = doc["diffusion"]
        ok = all(isinstance(dd.get(k), (int, float)) and math.isfinite(dd[k])
                 for k in ("D", "rms", "s", "max_abs_residual")) and len(dd["residuals"]) > 0
        verdict(ok, "fit of D (SPEC eq. 17): D = %.4g 1/s [%.4g, %.4g], residuals RMS %.3g, "
                    "standard error %.3g, largest |r| %.3g over %d points (results/"
                    "attrition_fit.json)" % (dd["D"], dd["ci"][0], dd["ci"][1], dd["rms"],
                                             dd["s"], dd["max_abs_residual"], dd["n"]))
    else:
        why = _read(os.path.join(case, "results", "attrition_fit.log")).strip() \
            if os.path.isfile(os.path.join(case, "results", "attrition_fit.log")) else ""
        verdict(False, "fit of D: no results/attrition_fit.json (%s)" % (why or "post not run"))
    # the conveying checks that still apply
    f = cc.last_dump(case)
    if f is None:
        verdict(False, "no particle dump")
        return 1
    dr = _dump_rows(f)
    bad = sum(1 for r in dr for v in r if not math.isfinite(v))
    step_f = int(re.findall(r"dump\.(\d+)\.txt", f)[0])
    same = [r for r in rows if int(r["step"]) == step_f]
    n_ok = (not same) or len(dr) == int(same[0]["atoms"])
    verdict(bad == 0 and n_ok, "%s: %d particles (breakage's atom count there %s), "
                               "non-finite values %d" % (
                                   os.path.basename(f), len(dr),
                                   int(same[0]["atoms"]) if same else "not sampled", bad))
    fb = os.path.join(case, "DEM", "post", "dump.%d.txt" % s_bend)
    if os.path.isfile(fb):
        rb = _dump_rows(fb)
        va = sum(r[5] for r in rb) / max(len(rb), 1)
        verdict(len(rb) == int(par["nParticles"]) and va > 0,
                "at the bend (%s): %d particles (expected %d), mean axial velocity %.4f m/s "
                "(carried up)" % (os.path.basename(fb), len(rb), int(par["nParticles"]), va))
    else:
        verdict(False, "no dump at the bend (%s)" % os.path.basename(fb))
    # the radii where the coupling located the particles for the latest
    # write: one fluid step before it (DEM/post/located.<step>.txt)
    t_last = foamio.latest_time(case)
    s_loc = s_bend + int(round((float(t_last) - float(par["bendTime"])) / dt)) \
        - int(par["nDemBend"])
    floc = os.path.join(case, "DEM", "post", "located.%d.txt" % s_loc)
    if not os.path.isfile(floc):
        verdict(False, "no dump of the particles located for the write %s (%s)"
                % (t_last, os.path.basename(floc)))
        vol = sum(4 / 3 * math.pi * r[8] ** 3 for r in dr)
    else:
        vol = sum(4 / 3 * math.pi * r[1] ** 3 for r in _dump_rows(floc))
    bal = cc.solid_volume_balance(case, par, vol)
    if bal is not None:
        gap, nfloor, floor = bal
        ok = gap < 1e-6 if nfloor else abs(gap) < 1e-6
        verdict(ok, "solid volume seen by the fluid vs particles %+.1e (target |gap| < 1e-6%s)"
                % (gap, "; %d cells at the porosity floor %g: only 'no more than the particles'"
                   % (nfloor, floor) if nfloor else ""))
    n_pass = sum(results)
    print("checkBend: %d passed, %d failed" % (n_pass, len(results) - n_pass))
    return 0 if all(results) else 1


def _hist(values, edges):
    counts = [0] * (len(edges) - 1)
    for v in values:
        for k in range(len(edges) - 1):
            if edges[k] <= v < edges[k + 1] or (k == len(edges) - 2 and v == edges[-1]):
                counts[k] += 1
                break
    return counts


def post(case, python=sys.executable):
    """results/: bend_series.csv (W'(t), counts, outlet, mass balance),
    attrition_W.csv (the fit's input), impact_velocity.csv (events' v_s),
    size_distribution.csv (the last dump and the logged fines),
    attrition_fit.json and
    metrics.json."""
    from . import csvio, foamio, metrics
    par = foamio.read_params(os.path.join(case, "system", "parameters"))
    res = os.path.join(case, "results")
    os.makedirs(res, exist_ok=True)
    rows = tallies(case)
    ser = series(par, rows)
    units = {"time": "s", "W": "-", "W_inPipe": "-", "chips": "-", "frags": "-",
             "outletCount": "-", "outletMass": "kg", "fines": "kg", "massError": "-",
             "lost": "-"}
    cols = ["time", "W", "W_inPipe", "chips", "frags", "outletCount", "outletMass", "fines",
            "massError", "lost"]
    csvio.write_csv(os.path.join(res, "bend_series.csv"), cols,
                    [[r[c] for c in cols] for r in ser],
                    header_comment="attrition at the bend (granularpost.bend): time since the "
                                   "bend; W the mass broken off the particles present at the\n"
                                   "bend over their mass M0 (fines, pieces in the pipe and "
                                   "those that left); W_inPipe fines + pieces still in the pipe",
                    units=units, formatter=lambda v: csvio.fmt(v, 12))
    wcsv = os.path.join(res, "attrition_W.csv")
    csvio.write_csv(wcsv, ["time", "W", "W_inPipe"],
                    [[r["time"], r["W"], r["W_inPipe"]] for r in ser if r["time"] > 0],
                    header_comment="W'(t) after the bend for python3 -m granularpost.attrition "
                                   "fit --time-column time --w-column W",
                    units=units, formatter=lambda v: csvio.fmt(v, 12))
    fit_json = os.path.join(res, "attrition_fit.json")
    if os.path.exists(fit_json):
        os.remove(fit_json)
    r = subprocess.run([python, "-m", "granularpost.attrition", "fit", wcsv, "--time-column",
                        "time", "--w-column", "W", "--json", fit_json],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    with open(os.path.join(res, "attrition_fit.log"), "w") as fh:
        fh.write(r.stdout)
    print(r.stdout.rstrip())
    ev = [e for e in events(case) if e["mechanism"] in ("chipping", "fragmentation")]
    edges = [0, 2, 4, 6, 8, 10, 13, 16, 20, 25, 30, 40, 60]
    vs_wall = [e["vs"] for e in ev if e["partner"] < 0]
    vs_pp = [e["vs"] for e in ev if e["partner"] > 0]
    csvio.write_csv(os.path.join(res, "impact_velocity.csv"),
                    ["vLow", "vHigh", "wallEvents", "particleEvents"],
                    [[a, b, w, q] for a, b, w, q in zip(edges, edges[1:], _hist(vs_wall, edges),
                                                       _hist(vs_pp, edges))],
                    header_comment="impact speed v_s of the breakage events (chipping and "
                                   "fragmentation) after the bend, from the event log",
                    units={"vLow": "m/s", "vHigh": "m/s", "wallEvents": "-",
                           "particleEvents": "-"})
    sys.path.insert(0, os.path.join(os.environ.get("GF_ROOT", ""), "tutorials",
                                    "pneumaticConveying"))
    import checkConveying as cc
    f = cc.last_dump(case)
    d0 = float(par["d"])
    dem = [(2 * r[8], r[9]) for r in _dump_rows(f)] if f else []
    # the fines (pieces below dCut, not kept in the DEM) by size from the
    # event log, up to the last dump's step
    s_dump = int(re.findall(r"dump\.(\d+)\.txt", f)[0]) if f else None
    fines = fines_pieces([e for e in events(case) if s_dump is None or e["step"] <= s_dump],
                         float(par["rhoP"]))
    csvio.write_csv(os.path.join(res, "size_distribution.csv"),
                    ["xLow", "xHigh", "count", "massFraction", "countDEM", "countFines",
                     "massFractionFines"],
                    size_distribution(d0, dem, fines),
                    header_comment="sizes x = d/d0 at the end: the particles in the pipe (%s, "
                                   "countDEM) and the fines below dCut %g m from the event log "
                                   "(countFines, %d pieces, %.6g kg);\nmass fractions of both "
                                   "together" % (os.path.basename(f) if f else "no dump",
                                                 float(par["dCut"]), len(fines),
                                                 sum(b[1] for b in fines)),
                    units={"xLow": "-", "xHigh": "-", "count": "-", "massFraction": "-",
                           "countDEM": "-", "countFines": "-", "massFractionFines": "-"},
                    formatter=lambda v: csvio.fmt(v, 8))
    last = ser[-1] if ser else {}
    g = geometry(par)
    m = {"W_end": metrics.entry(last.get("W"), "-", "weight fraction attrited at the end "
                                "(mass broken off the particles present at the bend, wherever "
                                "it went, over their mass)"),
         "W_inPipe_end": metrics.entry(last.get("W_inPipe"), "-", "attrited mass still in the "
                                       "pipe (fines + pieces) over M0 at the end"),
         "chips": metrics.entry(last.get("chips"), "-", "chipping events after the bend"),
         "frags": metrics.entry(last.get("frags"), "-", "fragmentation events after the bend"),
         "outletCount": metrics.entry(last.get("outletCount"), "-",
                                      "particles removed at the side opening"),
         "outletMass": metrics.entry(last.get("outletMass"), "kg",
                                     "mass removed at the side opening"),
         "massErrorMax": metrics.entry(max((abs(r["massError"]) for r in ser), default=None),
                                       "-", "largest relative mass balance error "
                                       "(particles + fines + outlet - M0)/M0"),
         "vImpactMedian": metrics.entry(sorted(vs_wall + vs_pp)[len(ev) // 2] if ev else None,
                                        "m/s", "median impact speed of the breakage events"),
         "outletLo": metrics.entry(g["xLo"], "m", "side opening's lower edge"),
         "outletHi": metrics.entry(g["xHi"], "m", "side opening's upper edge")}
    if os.path.isfile(fit_json):
        dd = json.loads(_read(fit_json))["diffusion"]
        m["D"] = metrics.entry(dd["D"], "1/s", "attrition diffusivity fitted to W'(t), SPEC "
                                               "eq. (17)", se=None)
        m["D_ci"] = metrics.entry(dd["ci"], "1/s", "%g interval of D (%s)"
                                  % (dd["level"], dd["ci_method"]))
        m["D_ci_profile"] = metrics.entry(dd["ci_profile"], "1/s", "interval of D from the "
                                          "profile of the sum of squares")
        m["D_residualRMS"] = metrics.entry(dd["rms"], "-", "RMS of the fit's residuals")
        m["D_residualMax"] = metrics.entry(dd["max_abs_residual"], "-",
                                           "largest |residual| of the fit")
        m["D_points"] = metrics.entry(dd["n"], "-", "points of W'(t) fitted")
    metrics.write(res, "attritionBend", case, m)
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in ("prepare", "switch", "phase", "segment", "check", "post"):
        sys.stderr.write(__doc__)
        return 2
    cmd, case = argv[0], (argv[1] if len(argv) > 1 else ".")
    try:
        if cmd == "prepare":
            prepare(case)
        elif cmd == "switch":
            print("%s: the bend's gas boundaries in %s: top a wall, the side opening the "
                  "outlet" % (os.path.basename(os.path.abspath(case)), switch(case, argv[2])))
        elif cmd == "phase":
            set_phase(case, int(argv[2]), int(argv[3]))
        elif cmd == "segment":
            set_segment(case, argv[2])
        elif cmd == "check":
            return check(case)
        elif cmd == "post":
            return post(case)
    except (OSError, ValueError, KeyError, IndexError) as e:
        sys.stderr.write("bend %s: %s\n" % (cmd, e))
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
