"""The conveying family's one parametrised pipe case.

A conveying tutorial is a thin parameter set (its ``caseParameters``) on the
shared pipe template ``tutorials/pneumaticConveying/pipe`` (mesh, dictionaries,
DEM input). The pipe lies along x in its own frame (gas inlet at x = 0), the
bottom wall at y = 0, z one diameter thick; ``inclination`` (degrees above
the horizontal: 0 horizontal, 45 inclined, 90 vertical) sets gravity in that
frame, g (-sin a, -cos a, 0), and so the scene's orientation.

``prepare`` writes, from the validated parameters, every file the run reads
that depends on them (nothing else writes gravity or damping):

* ``system/parameters``: every key with its default filled in (the OpenFOAM
  dictionaries include it), plus pAverageStart
* ``constant/g`` and ``DEM/in.scene`` (gravity, the insertion mode, wall
  electrostatics): the one place gravity is written for both solvers
* ``DEM/in.params`` (the parameters as LIGGGHTS variables) and
  ``DEM/in.damping`` (dampingMode perPair: restitution -> damping per contact
  pair, SPEC section 1: m_eff = m/2 particle-particle, m particle-wall;
  dampingMode single: the study's literal ``damping`` for every pair)
* ``DEM/in.positions``: the seeded random insertion (random sequential
  addition without overlap, ``packing``), and in ``DEM/in.scene`` whether
  the settling has a temporary floor at the inlet end (insertion inletBlock)
* ``0/U`` with plain values (the inlet: fixed, or the rampStart schedule), so
  ParaView's reader needs no expansion
* ``system/decomposeParDict`` when nProcs > 1: the fluid cut into nProcs
  slabs of whole cell columns along the pipe axis (``manual``, each cell's
  rank in ``constant/cellDecomposition``, written by ``decompose`` once the
  mesh's cell centres exist), nearly the DEM's ``processors ${nProcs} 1 1``
  (DEM/in.liggghts), see ``decompose_par_dict``; with nProcs 1 none (a
  stale one written here for an earlier nProcs is removed)

``check`` refuses, before anything runs, a decomposed run (nProcs > 1) of a
DEM input using a fix that runs in serial only (``SERIAL_ONLY_FIXES``).

    python3 -m granularpost.pipecase CASE
    python3 -m granularpost.pipecase check CASE
    python3 -m granularpost.pipecase decompose CASE   # constant/cellDecomposition
"""

import math
import os
import re
import sys

from . import parameters, restitution
from .profiles import step_schedule

G = 9.81
FAMILY = os.path.join("tutorials", "pneumaticConveying")


def schema_path(root=None):
    root = root or os.environ.get("GF_ROOT") or os.path.abspath(
        os.path.join(os.path.dirname(__file__), "..", ".."))
    return os.path.join(root, FAMILY, "caseParameters.schema")


def gravity(p):
    """Gravity in the pipe frame for inclination p['inclination'] (deg)."""
    a = math.radians(float(p["inclination"]))
    g = float(p.get("gravity", G))
    gx, gy = -g * math.sin(a), -g * math.cos(a)
    # exact zeros where the angle is 0 or 90 degrees
    return tuple(0.0 if abs(c) < 1e-12 * g else c for c in (gx, gy, 0.0))


def orientation(p):
    """'vertical' above 45 degrees, else 'horizontal' (the regime
    classifier's rule sets)."""
    return "vertical" if float(p["inclination"]) > 45.0 else "horizontal"


def ramp_schedule(p):
    """The inlet's step schedule on the DEM's clock (settling included):
    rampEnd a one-way path from Ugas (SPEC 7 A's two hysteresis runs),
    otherwise the loop up to rampTop and back."""
    one_way = "rampEnd" in p
    u1 = float(p["rampEnd"] if one_way else p.get("rampTop", 18.0))
    return step_schedule(float(p["Ugas"]), u1, float(p.get("rampStep", 0.5)),
                         float(p.get("rampInterval", 1.0)), float(p["rampStart"]),
                         back=not one_way)


def inlet_schedule(p):
    """(time, U) corners of the inlet table on the fluid's clock, or None
    for a fixed inlet. rampStart counts from the DEM's start (settling
    included); steps take 1e-6 s."""
    if "rampStart" not in p:
        return None
    u0, shift = float(p["Ugas"]), float(p["settleTime"])
    _, plateaus = ramp_schedule(p)
    pts = [(0.0, u0)]
    for (a, _, u, _), (_, _, uprev, _) in zip(plateaus[1:], plateaus[:-1]):
        pts.append((a - shift - 1e-6, uprev))
        pts.append((a - shift, u))
    return pts


# the seeded random insertion (SPEC 7: the settling makes a random packing,
# not a lattice): centres placed one by one at uniform random positions in a
# region, a position refused when it comes closer than (1 + PACK_GAP) d to
# an earlier one (random sequential addition). The region is sized for the
# area fraction PACK_FRACTION of the centres' region; parameters.PACK_MAX is
# what the addition reaches quickly (its jamming limit is 0.547 in 2D), so
# at most PACK_MAX (L - d) (W - d) / (pi d^2 / 4) particles fit the pipe
# (parameters.conveying_capacity, checked before anything runs).
PACK_FRACTION = 0.40
PACK_MAX = parameters.PACK_MAX
PACK_GAP = 0.01
PACK_TRIES = 2000  # attempts per particle before giving up


def packing_region(p):
    """(x0, x1, y0, y1, fraction) of the insertion region of the particle
    centres: insertion inletBlock a block across the pipe from the inlet end
    (x = d/2 upwards, for the vertical pipe's temporary floor at x = 0),
    bottomBed a layer along the whole pipe on the bottom wall (y = d/2
    upwards); fraction is the region's area fraction of the particles."""
    d, L, W, n = float(p["d"]), float(p["pipeLength"]), float(p["pipeWidth"]), int(p["nParticles"])
    area = n * math.pi * d * d / 4
    if p.get("insertion", "bottomBed") == "inletBlock":
        span = min(L - d, area / (PACK_FRACTION * (W - d)))
        return d / 2, d / 2 + span, d / 2, W - d / 2, area / (span * (W - d))
    span = min(W - d, area / (PACK_FRACTION * (L - d)))
    return d / 2, L - d / 2, d / 2, d / 2 + span, area / (span * (L - d))


def packing_capacity(p):
    """How many particles the random insertion places in the pipe."""
    return parameters.conveying_capacity(p)


def packing(p):
    """Centres (x, y) of nParticles non-overlapping particles at random in
    packing_region(p), from caseParameters seed (the same on any processor
    count; another seed, another packing). ValueError when they do not fit."""
    import random
    x0, x1, y0, y1, _ = packing_region(p)
    n, d = int(p["nParticles"]), float(p["d"])
    dmin2 = ((1 + PACK_GAP) * d) ** 2
    rng = random.Random("pipecase packing %d" % int(p.get("seed", 0)))
    cell = (1 + PACK_GAP) * d
    grid, out = {}, []
    tries = 0
    while len(out) < n:
        tries += 1
        if tries > PACK_TRIES * n:
            raise ValueError("the random insertion placed only %d of nParticles %d in the "
                             "region x %g..%g, y %g..%g m (lower nParticles)"
                             % (len(out), n, x0, x1, y0, y1))
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        i, j = int(x // cell), int(y // cell)
        if any((x - a) ** 2 + (y - b) ** 2 < dmin2
               for di in (-1, 0, 1) for dj in (-1, 0, 1)
               for a, b in grid.get((i + di, j + dj), ())):
            continue
        grid.setdefault((i, j), []).append((x, y))
        out.append((x, y))
    return out


def damping(p):
    """(etaPP, etaPW, text): the normal and tangential damping of the
    particle-particle and particle-wall pairs and a line saying where they
    come from. dampingMode perPair: restitution converted per pair by the
    drop-test formula (m_eff = m/2 and m); single: the study's literal
    eta, caseParameters damping, for every pair (SPEC 7: 0.35 N s/m for
    e = 0.1), with the e it gives each pair."""
    d, rho, k = float(p["d"]), float(p["rhoP"]), float(p["kn"])
    m = restitution.sphere_mass(d, rho)
    meff = {pair: restitution.effective_mass(m, pair) for pair in ("particle", "wall")}
    if p.get("dampingMode", "perPair") == "single":
        eta = float(p["damping"])
        epp, epw = (restitution.e_from_eta(eta, meff[q], k) for q in ("particle", "wall"))
        return eta, eta, ("dampingMode single: one damping %g N s/m for every pair (the "
                          "study literal; restitution unused): e %.3g particle-particle, %.3g "
                          "particle-wall" % (eta, epp, epw))
    e = float(p["restitution"])
    epp, epw = (restitution.eta_from_e(e, meff[q], k) for q in ("particle", "wall"))
    return epp, epw, ("dampingMode perPair: restitution %g converted per pair (drop test): eta "
                      "%.4g N s/m particle-particle, %.4g N s/m particle-wall" % (e, epp, epw))


def _fmt(v):
    return ("%.17g" % v) if isinstance(v, float) else str(v)


def _write(path, text):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def u_field(p):
    vec = lambda u: "(%.10g 0 0)" % u  # noqa: E731 (along the pipe, x)
    sched = inlet_schedule(p)
    if sched is None:
        inlet = "inlet { type fixedValue; value uniform %s; }" % vec(float(p["Ugas"]))
    else:
        rows = "\n".join("            (%.10g %s)" % (t, vec(u)) for t, u in sched)
        inlet = ("inlet\n    {\n        type uniformFixedValue;\n        uniformValue table\n"
                 "        (\n%s\n        );\n        value uniform %s;\n    }"
                 % (rows, vec(float(p["Ugas"]))))
    return ("FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
            "// written by granularpost.pipecase from caseParameters (Ugas%s)\n"
            "dimensions [0 1 -1 0 0 0 0];\n"
            "internalField uniform %s;\n"
            "boundaryField\n{\n"
            "    walls { type noSlip; }\n"
            "    %s\n"
            "    outlet { type pressureInletOutletVelocity; value uniform (0 0 0); }\n"
            "    frontAndBack { type empty; }\n}\n"
            % (", rampStart schedule" if sched else "", vec(float(p["Ugas"])), inlet))


def electrostatics_on(p):
    """True when the run has a wall electrostatic force (wallLambda > 0) or
    particle-particle Coulomb forces (particleCharge > 0)."""
    return float(p.get("wallLambda", 0.0)) > 0 or float(p.get("particleCharge", 0.0)) > 0


def charge_cutoff(p):
    """The Coulomb cut-off (m): chargeCutoff, by default 4 d."""
    return float(p.get("chargeCutoff", 4.0 * float(p["d"])))


def dem_windows(p):
    """(dtDem, nSettle, window, nWrite) in DEM steps, as in.liggghts computes
    them: the budget window is the particle dump's interval (writeInterval /
    10), the full-precision position dump every writeInterval."""
    dt = float(p["dtFluid"]) / int(p["nDem"])
    return (dt, int(round(float(p["settleTime"]) / dt)),
            int(round(float(p["writeInterval"]) / dt / 10)),
            int(round(float(p["writeInterval"]) / dt)))


# The walls of DEM/in.liggghts, redefined with store_force (the per-particle
# wall force, for the momentum budget); the same contact law and position.
_WALL = ("fix             %s all wall/gran model hooke/stiffness tangential history primitive "
         "type 2 yplane %s store_force yes absolute_damping on tangential_damping on\n")

#: columns of DEM/post/budget_<step>.dat (a line every budget window of
#: window DEM steps; 'avg' the mean over the window's steps s+1..s+N, 'now'
#: the value at the window's last step): SI units
BUDGET_COLUMNS = ("step", "mass",
                  "Px", "Py",                      # now: sum m v
                  "Ftot_x", "Ftot_y",              # now: sum of every force on the particles
                  "Fwall_x", "Fwall_y",            # now: wall contact forces (store_force)
                  "Fel_x", "Fel_y",                # now: wall electrostatic force (fix elec 1, 2)
                  "Fcoul_x", "Fcoul_y",            # now: particle-particle Coulomb (fix elec 4, 5)
                  "Fc_x", "Fc_y",                  # now: fluid coupling force (fix cfdCouple)
                  "aFtot_x", "aFtot_y", "aFwall_x", "aFwall_y", "aFel_x", "aFel_y",
                  "aFcoul_x", "aFcoul_y", "aFc_x", "aFc_y")


def electrostatics(p):
    """The DEM lines of wall electrostatics (SPEC eq. 12) and particle
    Coulomb forces, or '' when both are off: 'constant' pulls every particle
    toward the bottom wall (inclined and horizontal pipes), 'twowalls'
    toward the nearer wall (vertical); particleCharge > 0 adds the
    particles' Coulomb repulsion with the neighbour skin raised to the
    cut-off. With either on, the run also writes what its check needs: a
    momentum budget of the particles every budget window
    (DEM/post/budget_<first step>.dat, BUDGET_COLUMNS) and their positions
    and masses at full precision every writeInterval
    (DEM/post/elec.<step>.txt)."""
    if not electrostatics_on(p):
        return ""
    lam = float(p.get("wallLambda", 0.0))
    mode = p.get("wallLambdaMode", "constant")
    W = float(p["pipeWidth"])
    if mode == "constant":
        geo = "direction 0 -1 0"
    else:
        dref = float(p.get("wallDref", W / 4))
        geo = "axis y lo 0 hi %s dref %s" % (_fmt(W), _fmt(dref))
    q = float(p.get("particleCharge", 0.0))
    out = ["# the walls again, with their force per particle stored (momentum budget)",
           "unfix           wallL", "unfix           wallR"]
    out += [(_WALL % ("wallL", "0.0")).rstrip(), (_WALL % ("wallR", _fmt(W))).rstrip()]
    coul = ""
    if q > 0:
        rc = charge_cutoff(p)
        # the Coulomb pairs come from the neighbour list: its skin covers the
        # cut-off (granular cut-off d, list cut-off d + skin)
        out.append("neighbor        %s bin" % _fmt(max(rc, float(p["d"]))))
        coul = " coulomb yes charge %s cutoff %s" % (_fmt(q), _fmt(rc))
    out.append("fix             elec all wall/electrostatic lambda %s mode %s %s g %s%s"
               % (_fmt(lam), mode, geo, _fmt(float(p.get("gravity", G))), coul))
    _, _, win, nwrite = dem_windows(p)
    out += [
        "# the coupling's fixes, as granularCoupling would create them after this",
        "# input (it finds and uses these): their force enters the budget",
        "fix             cfdForce all property/atom cfdForce vector yes no no 0 0 0",
        "fix             cfdCell all property/atom cfdCell scalar yes no no -1",
        "fix             cfdDrag all property/atom cfdDrag vector yes no no 0 0 0 0 0 0 0 0 0 0",
        "fix             cfdHeld all property/atom cfdHeld vector yes no no 0 0 0 0 0 0 0",
        "fix             cfdCouple all couple/granular property cfdForce drag cfdDrag held cfdHeld",
        "# momentum budget of the particles (granularpost.pipecase.BUDGET_COLUMNS)",
        "variable        bMx atom mass*vx",
        "variable        bMy atom mass*vy",
        "compute         bMom all reduce sum v_bMx v_bMy",
        "compute         bTot all reduce sum fx fy",
        "compute         bWall all reduce sum f_force_wallL[1] f_force_wallL[2] "
        "f_force_wallR[1] f_force_wallR[2]",
        "variable        bWx equal c_bWall[1]+c_bWall[3]",
        "variable        bWy equal c_bWall[2]+c_bWall[4]",
        "variable        bCx equal f_cfdCouple[1]",
        "variable        bCy equal f_cfdCouple[2]",
        "fix             bAvg all ave/time 1 %d %d c_bTot[1] c_bTot[2] v_bWx v_bWy f_elec[1] "
        "f_elec[2] f_elec[4] f_elec[5] v_bCx v_bCy" % (win, win),
    ]
    names = ["bM equal mass(all)", "bPx equal c_bMom[1]", "bPy equal c_bMom[2]",
             "bFx equal c_bTot[1]", "bFy equal c_bTot[2]", "bEx equal f_elec[1]",
             "bEy equal f_elec[2]", "bQx equal f_elec[4]", "bQy equal f_elec[5]"]
    out += ["variable        %s" % n for n in names]
    out += ["variable        bA%d equal f_bAvg[%d]" % (k, k) for k in range(1, 11)]
    now = "${bM} ${bPx} ${bPy} ${bFx} ${bFy} ${bWx} ${bWy} ${bEx} ${bEy} ${bQx} ${bQy} ${bCx} ${bCy}"
    avg = " ".join("${bA%d}" % k for k in range(1, 11))
    out += [
        "variable        bStart equal step",
        "variable        bStep equal step",
        "fix             bPrint all print %d \"${bStep} %s %s\" file DEM/post/budget_${bStart}.dat "
        "screen no" % (win, now, avg),
        "dump            elec all custom %d DEM/post/elec.*.txt id x y vx vy radius mass" % nwrite,
        "dump_modify     elec sort id format \"%d %.17g %.17g %.17g %.17g %.17g %.17g\"",
    ]
    return "\n".join(out) + "\n"


# DEM fix styles that do not run decomposed in this version, with the
# reason: a case using one and nProcs > 1 stops before anything runs.
# (Issue 18 item 4: when breakage/ghadiri runs in parallel, remove it here.)
SERIAL_ONLY_FIXES = {
    "breakage/ghadiri": "it supports serial runs only in this version (its contact-onset "
                        "memory is not migrated between processors: LIGGGHTS would stop at "
                        "its first run; issue 18 item 4)",
}
DECOMPOSE_MARK = "written by granularpost.pipecase from caseParameters nProcs"


def _dem_inputs(case):
    """The DEM input files of a case: DEM/in.liggghts and the DEM/in.*
    files it may include."""
    d = os.path.join(case, "DEM")
    if not os.path.isdir(d):
        return []
    return sorted(os.path.join("DEM", f) for f in os.listdir(d)
                  if f.startswith("in.") and os.path.isfile(os.path.join(d, f)))


def serial_only_uses(case):
    """[(file, line number, fix style)] of the serial-only fixes the DEM
    input uses (comments skipped; a fix inside an if's quoted command
    counts)."""
    out = []
    for rel in _dem_inputs(case):
        with open(os.path.join(case, rel), errors="replace") as fh:
            for n, line in enumerate(fh, 1):
                code = line.split("#", 1)[0]
                for style in SERIAL_ONLY_FIXES:
                    if re.search(r"\bfix\s+\S+\s+\S+\s+" + re.escape(style) + r"(\s|\"|'|$)", code):
                        out.append((rel, n, style))
    return out


def check_parallel(case, p):
    """Error lines (naming caseParameters and nProcs) when the run cannot be
    decomposed as asked; [] when it can (or runs on one rank)."""
    n = int(p.get("nProcs", 1))
    if n <= 1:
        return []
    err = []
    for rel, line, style in serial_only_uses(case):
        err.append("caseParameters: keyword nProcs value %d: the DEM input %s line %d uses fix %s, "
                   "which cannot run decomposed: %s; allowed: nProcs 1 with %s (or remove the "
                   "fix)" % (n, rel, line, style, SERIAL_ONLY_FIXES[style], style))
    return err


def decompose_par_dict(p):
    """system/decomposeParDict for nProcs > 1: nProcs slabs of whole cell
    columns (slab) or sections (round pipe) along the pipe axis, each
    cell's rank read from constant/cellDecomposition (``manual``, written
    by ``cell_decomposition``).

    The coupling works with any pair of decompositions (each DEM rank sends
    a particle to every fluid rank whose cell box, widened by the halo,
    holds it; a particle's volume shares are completed over its copies),
    but costs least when they coincide: the DEM's processors nProcs 1 1
    cuts its box into equal slabs along x. simple cuts the cells sorted by
    x into equal counts, so when nProcs does not divide the cells along the
    pipe (250 on 4 ranks) a cut runs through a column or section, half of
    its cells on each side; then the owner and the neighbour's copy of a
    particle there split its volume by different rules (exact box shares
    against sampled points), measured 0.03 in a cell's porosity against the
    serial run on the round pipe at 4 ranks. Whole columns keep every cut a
    plane of faces (at most half a cell from the DEM's cut), and the
    parallel runs equal the serial one to round-off (tests/engine/
    parallelPipe.sh). scotch balances cells as well but cuts a 250 x 10
    strip along ragged lines whose boxes overlap the neighbours' and the
    DEM slabs, so more particles travel and are located twice."""
    n = int(p["nProcs"])
    return ("FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
            "// %s: %d slabs of whole cell columns along the pipe axis (x), each cell's rank in\n"
            "// constant/cellDecomposition (granularpost.pipecase decompose), as the DEM's\n"
            "// processors %d 1 1 within half a cell\n"
            "numberOfSubdomains %d;\n"
            "method          manual;\n"
            "manualCoeffs    { dataFile \"cellDecomposition\"; }\n" % (DECOMPOSE_MARK, n, n, n))


def cell_ranks(xs, length, n_axial, n_procs):
    """The rank of each cell from its centre's x: column (section)
    s = floor(x n_axial / length) goes to rank floor(s n_procs / n_axial),
    so every rank holds whole columns and rank k starts within half a
    column of the DEM's cut k length / n_procs."""
    out = []
    for x in xs:
        s = min(n_axial - 1, max(0, int(math.floor(x / length * n_axial))))
        out.append(s * n_procs // n_axial)
    return out


def cell_decomposition(case, p=None):
    """Write constant/cellDecomposition for nProcs > 1 from the case's cell
    centres (0/C) and system/parameters (pipeLength, nCellsX or
    nCellsAxial, nProcs); returns the cells per rank."""
    from . import foamio
    if p is None:
        p = foamio.read_params(os.path.join(case, "system", "parameters"))
    n_procs = int(p["nProcs"])
    n_axial = int(p["nCellsAxial"] if "nCellsAxial" in p else p["nCellsX"])
    if n_procs > n_axial:
        raise ValueError("keyword nProcs value %d: more ranks than cells along the pipe (%d)"
                         % (n_procs, n_axial))
    cpath = os.path.join(case, "0", "C")
    if not os.path.isfile(cpath):
        raise ValueError("%s: no cell centres (postProcess -func writeCellCentres -time 0 "
                         "first)" % cpath)
    xs = [c[0] for c in foamio.read_internal(cpath)]
    ranks = cell_ranks(xs, float(p["pipeLength"]), n_axial, n_procs)
    counts = [0] * n_procs
    for r in ranks:
        counts[r] += 1
    if min(counts) == 0:
        raise ValueError("%s: a rank of %d would hold no cell" % (cpath, n_procs))
    body = "\n".join(str(r) for r in ranks)
    _write(os.path.join(case, "constant", "cellDecomposition"),
           "FoamFile { version 2.0; format ascii; class labelList; object cellDecomposition; }\n"
           "// %s: each cell's rank, whole columns along x\n%d\n(\n%s\n)\n"
           % (DECOMPOSE_MARK, len(ranks), body))
    return counts


def write_dem_params(case, values, writer):
    """DEM/in.params: every value as a LIGGGHTS variable (numbers equal,
    words string); writer names the module in the header."""
    lines = ["# generated from caseParameters by granularpost.%s; do not edit" % writer]
    for k, v in sorted(values.items()):
        if isinstance(v, (int, float)):
            lines.append("variable %s equal %s" % (k, _fmt(v)))
        else:
            lines.append("variable %s string %s" % (k, v))
    _write(os.path.join(case, "DEM", "in.params"), "\n".join(lines) + "\n")


def write_damping(case, p, writer):
    """DEM/in.damping: eta of both contact pairs (damping(p)) and the line
    the DEM log prints; returns damping(p)."""
    eta_pp, eta_pw, how = damping(p)
    _write(os.path.join(case, "DEM", "in.damping"),
           "# damping of the contact pairs (granularpost.%s, granularpost.restitution)\n"
           "# %s\nvariable etaPP equal %.17g\nvariable etaPW equal %.17g\n"
           "print \"damping: %s\"\n" % (writer, how, eta_pp, eta_pw, how))
    return eta_pp, eta_pw, how


def prepare(case, values=None, schema=None):
    """Write the parameter-dependent files of a pipe case; returns values."""
    schema = schema or schema_path()
    if values is None:
        values, errors = parameters.validate(os.path.join(case, "caseParameters"), schema)
        if errors:
            raise ValueError("\n".join(errors))
    p = dict(values)
    errors = check_parallel(case, p)
    if errors:
        raise ValueError("\n".join(errors))
    pav = p.get("pAverageFrom", 0.4 * float(p["endTime"]))
    res = ["FoamFile { version 2.0; format ascii; class dictionary; object parameters; }",
           "// every parameter of this run, defaults filled in (written from caseParameters",
           "// and the family's caseParameters.schema by granularpost.pipecase)"]
    res += ["%-16s %s;" % (k, _fmt(v)) for k, v in sorted(p.items())]
    res.append("%-16s %s;" % ("pAverageStart", _fmt(float(pav))))
    _write(os.path.join(case, "system", "parameters"), "\n".join(res) + "\n")
    gx, gy, gz = gravity(p)
    _write(os.path.join(case, "constant", "g"),
           "FoamFile { version 2.0; format ascii; class uniformDimensionedVectorField; "
           "object g; }\n// inclination %s deg (granularpost.pipecase)\n"
           "dimensions [0 1 -2 0 0 0 0];\nvalue (%.17g %.17g %.17g);\n"
           % (_fmt(p["inclination"]), gx, gy, gz))
    # SPEC 7: one friction for both pairs unless a split run says otherwise
    write_dem_params(case, dict(p, frictionWall=p.get("frictionWall", p["friction"])),
                     "pipecase")
    write_damping(case, p, "pipecase")
    pos = packing(p)
    x0, x1, y0, y1, frac = packing_region(p)
    # one read_data, not a create_atoms a particle: LIGGGHTS prints a line
    # for each create_atoms (1000 lines in the solver log)
    d = float(p["d"])
    _write(os.path.join(case, "DEM", "data.positions"),
           "LIGGGHTS data: %d particles at random without overlap, seed %d, in x %.6g..%.6g "
           "y %.6g..%.6g m (area fraction %.3f; granularpost.pipecase.packing)\n\n"
           "%d atoms\n\nAtoms\n\n"
           % (len(pos), int(p.get("seed", 0)), x0, x1, y0, y1, frac, len(pos))
           + "".join("%d 1 %.10g %.10g %.10g %.10g %.10g\n"
                     % (i + 1, d, float(p["rhoP"]), x, y, d / 2)
                     for i, (x, y) in enumerate(pos)))
    _write(os.path.join(case, "DEM", "in.positions"),
           "# %d particles at random without overlap, seed %d (DEM/data.positions, "
           "granularpost.pipecase.packing)\nread_data       DEM/data.positions add\n"
           % (len(pos), int(p.get("seed", 0))))
    gmag = math.sqrt(gx * gx + gy * gy)
    gline = ("fix             grav all gravity %.17g vector %.17g %.17g 0\n"
             % (gmag, gx / gmag, gy / gmag)) if gmag > 0 else ""
    _write(os.path.join(case, "DEM", "in.scene"),
           "# gravity, insertion and wall electrostatics of this run (granularpost.pipecase)\n"
           + gline
           + "variable settleFloor equal %d\n" % (1 if p["insertion"] == "inletBlock" else 0)
           + electrostatics(p))
    _write(os.path.join(case, "0", "U"), u_field(p))
    dpd = os.path.join(case, "system", "decomposeParDict")
    if int(p.get("nProcs", 1)) > 1:
        _write(dpd, decompose_par_dict(p))
    elif os.path.isfile(dpd) and DECOMPOSE_MARK in open(dpd).read():
        os.remove(dpd)
    return p


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "decompose":
        # after the mesh and its cell centres, before decomposePar
        case = argv[1] if len(argv) > 1 else "."
        try:
            counts = cell_decomposition(case)
        except (OSError, ValueError, KeyError) as e:
            sys.stderr.write("%s\n" % e)
            return 2
        print("%s: constant/cellDecomposition: %d ranks, whole columns along the pipe, "
              "%s cells" % (os.path.basename(os.path.abspath(case)), len(counts),
                            "/".join(str(c) for c in counts)))
        return 0
    if argv and argv[0] == "check":
        # before anything runs: may this case run as its nProcs asks?
        case = argv[1] if len(argv) > 1 else "."
        try:
            values, errors = parameters.validate(os.path.join(case, "caseParameters"),
                                                 schema_path())
            errors = errors or check_parallel(case, values)
        except (OSError, ValueError, KeyError) as e:
            errors = [str(e)]
        for e in errors:
            sys.stderr.write("%s\n" % e)
        return 2 if errors else 0
    case = argv[0] if argv else "."
    try:
        p = prepare(case)
        # the run log says which damping runs (the DEM log prints it too)
        print("%s: damping: %s" % (os.path.basename(os.path.abspath(case)), damping(p)[2]))
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write("%s\n" % e)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
