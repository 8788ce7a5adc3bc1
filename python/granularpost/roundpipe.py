"""The 3-D round pipe of the conveying family (issue 18 item 1).

A round pipe along x (gas inlet at x = 0, periodic solids), its axis at
y = z = 0, diameter ``pipeDiameter``: the template
``tutorials/pneumaticConveying/pipe3D`` with a thin case's
``caseParameters`` (schema: the template's ``caseParameters.schema``).
The fluid mesh is a blockMesh O-grid: an inner square block of half-side
a = OGRID_INNER R and four outer blocks between the square and the circle
(arc edges), nCellsRadial cells radially and nCellsInner tangentially, so
that a diameter along y or z crosses nCellsRadial + nCellsInner +
nCellsRadial = nCellsAcross cells; the mesh's wall is the polygon of the
arcs' points (4 nCellsInner chords, inscribed in the circle). The DEM's
wall is the exact cylinder (``wall/gran ... primitive xcylinder R 0 0``).

``prepare`` writes what the run reads that depends on the parameters, as
``granularpost.pipecase`` does for the slab (gravity, damping, the
parameters for both solvers, the inlet ``0/U``), plus the O-grid's derived
sizes in ``system/parameters`` (read by the template's blockMeshDict) and
the seeded 3-D random insertion ``DEM/data.positions``:

* insertion inletBlock: random sequential addition in a column across the
  pipe from the inlet end (x >= d/2, centres within R - d/2 of the axis)
  at the volume fraction PACK_FRACTION of the centres' region; the settling
  packs it onto the temporary floor at x = 0
* insertion uniform: the same addition over the whole pipe (a dispersed
  start, centres anywhere the sphere fits: at the wall and across the
  O-grid's block interfaces)

The number of particles of the issue's alpha 0.16 (alpha = solid volume
fraction / 0.64, the slab family's convention) is
N = 0.16 x 0.64 x pi R^2 L / (pi d^3 / 6): 11195 for R 20 mm, L 1 m,
d 2.8 mm (``particles_for_alpha``).

    python3 -m granularpost.roundpipe CASE
    python3 -m granularpost.roundpipe check CASE   # may it run on nProcs ranks?
"""

import math
import os
import sys

from . import parameters, pipecase

#: the inner square's half-side over the pipe radius (cells of one size
#: along the y and z axes when nCellsRadial/nCellsInner follow it)
OGRID_INNER = 0.4
#: random sequential addition: the volume fraction of the centres' region
#: aimed at (inletBlock) and what it reaches quickly (3-D jamming: 0.38)
PACK_FRACTION = 0.30
PACK_MAX = 0.33
PACK_GAP = 0.01
PACK_TRIES = 2000
#: random close packing fraction of the alpha convention (alpha = phi / 0.64)
PHI_MAX = 0.64


def schema_path(root=None):
    root = root or os.environ.get("GF_ROOT") or os.path.abspath(
        os.path.join(os.path.dirname(__file__), "..", ".."))
    return os.path.join(root, pipecase.FAMILY, "caseParameters3D.schema")


def radius(p):
    return 0.5 * float(p["pipeDiameter"])


def pipe_volume(p):
    return math.pi * radius(p) ** 2 * float(p["pipeLength"])


def sphere_volume(d):
    return math.pi * d ** 3 / 6.0


def particles_for_alpha(alpha, diameter=0.04, length=1.0, d=2.8e-3):
    """N with solid fraction alpha x PHI_MAX of the round pipe."""
    return int(round(alpha * PHI_MAX * math.pi * (diameter / 2) ** 2 * length
                     / sphere_volume(d)))


def alpha_of(p, n=None):
    n = int(p["nParticles"]) if n is None else n
    return n * sphere_volume(float(p["d"])) / pipe_volume(p) / PHI_MAX


def ogrid(p):
    """The O-grid's sizes: (nCellsInner, nCellsRadial, a, cells per
    section, cells)."""
    n = int(p["nCellsAcross"])
    nr = max(1, int(round(0.5 * (1 - OGRID_INNER) * n)))
    ni = max(1, n - 2 * nr)
    a = OGRID_INNER * radius(p)
    per = ni * ni + 4 * ni * nr
    return ni, nr, a, per, per * int(p["nCellsAxial"])


def centre_radius(p):
    """Largest distance of a centre from the axis in the insertion."""
    d = float(p["d"])
    return radius(p) - 0.5 * d * (1 + PACK_GAP)


def capacity(p):
    """How many particles the 3-D random insertion places in the pipe."""
    d = float(p["d"])
    rc = centre_radius(p)
    if rc <= 0:
        return 0
    return int(PACK_MAX * math.pi * rc * rc * (float(p["pipeLength"]) - d) / sphere_volume(d))


def packing_region(p):
    """(x0, x1, rc, fraction): centres in x0..x1 within rc of the axis,
    fraction the particles' volume fraction of that region."""
    d, L, n = float(p["d"]), float(p["pipeLength"]), int(p["nParticles"])
    rc = centre_radius(p)
    vol = n * sphere_volume(d)
    if p.get("insertion", "inletBlock") == "inletBlock":
        span = min(L - d, vol / (PACK_FRACTION * math.pi * rc * rc))
    else:
        span = L - d
    return d / 2, d / 2 + span, rc, vol / (math.pi * rc * rc * span)


def packing(p):
    """Centres (x, y, z) of nParticles non-overlapping spheres at random in
    packing_region(p), seeded by caseParameters seed. ValueError when they
    do not fit."""
    import random
    x0, x1, rc, _ = packing_region(p)
    n, d = int(p["nParticles"]), float(p["d"])
    dmin2 = ((1 + PACK_GAP) * d) ** 2
    rng = random.Random("roundpipe packing %d" % int(p.get("seed", 0)))
    cell = (1 + PACK_GAP) * d
    grid, out = {}, []
    tries = 0
    near = [(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)]
    while len(out) < n:
        tries += 1
        if tries > PACK_TRIES * n:
            raise ValueError("the random insertion placed only %d of nParticles %d in the "
                             "column x %g..%g, r <= %g m (lower nParticles)"
                             % (len(out), n, x0, x1, rc))
        x = rng.uniform(x0, x1)
        r = rc * math.sqrt(rng.random())
        t = 2 * math.pi * rng.random()
        y, z = r * math.cos(t), r * math.sin(t)
        key = (int(math.floor(x / cell)), int(math.floor(y / cell)), int(math.floor(z / cell)))
        clash = False
        for a, b, c in near:
            for q in grid.get((key[0] + a, key[1] + b, key[2] + c), ()):
                if (x - q[0]) ** 2 + (y - q[1]) ** 2 + (z - q[2]) ** 2 < dmin2:
                    clash = True
                    break
            if clash:
                break
        if clash:
            continue
        grid.setdefault(key, []).append((x, y, z))
        out.append((x, y, z))
    return out


def electrostatics(p):
    """The wall/electrostatic line (mode cylinder: radial, toward the
    nearest wall point), or '' when wallLambda is 0."""
    lam = float(p.get("wallLambda", 0.0))
    if lam <= 0:
        return ""
    dref = float(p.get("wallDref", float(p["pipeDiameter"]) / 4))
    f = pipecase._fmt
    return ("fix             elec all wall/electrostatic lambda %s mode cylinder point 0 0 0 "
            "axis 1 0 0 radius %s dref %s g %s\n"
            % (f(lam), f(radius(p)), f(dref), f(float(p.get("gravity", pipecase.G)))))


def u_field(p):
    """0/U: the uniform inlet, no-slip wall, pressureInletOutletVelocity
    outlet (the slab's, without its empty sides)."""
    u = "(%.10g 0 0)" % float(p["Ugas"])
    return ("FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
            "// written by granularpost.roundpipe from caseParameters (Ugas)\n"
            "dimensions [0 1 -1 0 0 0 0];\n"
            "internalField uniform %s;\n"
            "boundaryField\n{\n"
            "    walls { type noSlip; }\n"
            "    inlet { type fixedValue; value uniform %s; }\n"
            "    outlet { type pressureInletOutletVelocity; value uniform (0 0 0); }\n}\n"
            % (u, u))


def prepare(case, values=None, schema=None):
    """Write the parameter-dependent files of a round-pipe case; returns
    the parameters (defaults filled in)."""
    schema = schema or schema_path()
    if values is None:
        values, errors = parameters.validate(os.path.join(case, "caseParameters"), schema)
        if errors:
            raise ValueError("\n".join(errors))
    p = dict(values)
    f = pipecase._fmt
    R = radius(p)
    ni, nr, a, per, ncells = ogrid(p)
    pav = p.get("pAverageFrom", 0.4 * float(p["endTime"]))
    derived = {
        "pAverageStart": float(pav), "pipeRadius": R, "pipeRadiusNeg": -R,
        "oGridA": a, "oGridANeg": -a, "oGridD": R / math.sqrt(2), "oGridDNeg": -R / math.sqrt(2),
        "nCellsInner": ni, "nCellsRadial": nr, "nCells": ncells,
    }
    res = ["FoamFile { version 2.0; format ascii; class dictionary; object parameters; }",
           "// every parameter of this run, defaults filled in, and the O-grid's derived",
           "// sizes (written from caseParameters by granularpost.roundpipe)"]
    res += ["%-16s %s;" % (k, f(v)) for k, v in sorted(p.items())]
    res += ["%-16s %s;" % (k, f(v)) for k, v in sorted(derived.items())]
    pipecase._write(os.path.join(case, "system", "parameters"), "\n".join(res) + "\n")
    gx, gy, gz = pipecase.gravity(p)
    pipecase._write(os.path.join(case, "constant", "g"),
                    "FoamFile { version 2.0; format ascii; class uniformDimensionedVectorField; "
                    "object g; }\n// inclination %s deg (granularpost.roundpipe)\n"
                    "dimensions [0 1 -2 0 0 0 0];\nvalue (%.17g %.17g %.17g);\n"
                    % (f(p["inclination"]), gx, gy, gz))
    pipecase.write_dem_params(
        case, dict(p, frictionWall=p.get("frictionWall", p["friction"]), pipeRadius=R),
        "roundpipe")
    pipecase.write_damping(case, p, "roundpipe")
    pos = packing(p)
    x0, x1, rc, frac = packing_region(p)
    d, rho = float(p["d"]), float(p["rhoP"])
    pipecase._write(os.path.join(case, "DEM", "data.positions"),
                    "LIGGGHTS data: %d particles at random without overlap, seed %d, in x "
                    "%.6g..%.6g r <= %.6g m (volume fraction %.3f; "
                    "granularpost.roundpipe.packing)\n\n%d atoms\n\nAtoms\n\n"
                    % (len(pos), int(p.get("seed", 0)), x0, x1, rc, frac, len(pos))
                    + "".join("%d 1 %.10g %.10g %.10g %.10g %.10g\n"
                              % (i + 1, d, rho, x, y, z) for i, (x, y, z) in enumerate(pos)))
    pipecase._write(os.path.join(case, "DEM", "in.positions"),
                    "# %d particles at random without overlap, seed %d (DEM/data.positions, "
                    "granularpost.roundpipe.packing)\nread_data       DEM/data.positions add\n"
                    % (len(pos), int(p.get("seed", 0))))
    gmag = math.sqrt(gx * gx + gy * gy)
    gline = ("fix             grav all gravity %.17g vector %.17g %.17g 0\n"
             % (gmag, gx / gmag, gy / gmag)) if gmag > 0 else ""
    pipecase._write(os.path.join(case, "DEM", "in.scene"),
                    "# gravity, insertion and wall electrostatics of this run "
                    "(granularpost.roundpipe)\n" + gline
                    + "variable settleFloor equal %d\n" % (1 if p["insertion"] == "inletBlock"
                                                           else 0)
                    + electrostatics(p))
    pipecase._write(os.path.join(case, "0", "U"), u_field(p))
    # nProcs > 1: the slab family's cut, nProcs slabs of whole sections
    # along x (simple splits the cells by x; every section has the same
    # cells, so the cuts are planes when nProcs divides nCellsAxial), as
    # the DEM's processors nProcs 1 1
    dpd = os.path.join(case, "system", "decomposeParDict")
    if int(p.get("nProcs", 1)) > 1:
        pipecase._write(dpd, pipecase.decompose_par_dict(p))
    elif os.path.isfile(dpd) and pipecase.DECOMPOSE_MARK in open(dpd).read():
        os.remove(dpd)
    return p


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "check":
        # before anything runs: may this case run as its nProcs asks?
        case = argv[1] if len(argv) > 1 else "."
        try:
            values, errors = parameters.validate(os.path.join(case, "caseParameters"),
                                                 schema_path())
            errors = errors or pipecase.check_parallel(case, values)
        except (OSError, ValueError, KeyError) as e:
            errors = [str(e)]
        for e in errors:
            sys.stderr.write("%s\n" % e)
        return 2 if errors else 0
    case = argv[0] if argv else "."
    try:
        p = prepare(case)
        ni, nr, a, per, nc = ogrid(p)
        print("%s: O-grid %d cells (%d a section: inner %dx%d, 4 outer %dx%d; %d along), "
              "%d particles (alpha %.4f = solid fraction %.4f / %g), damping: %s"
              % (os.path.basename(os.path.abspath(case)), nc, per, ni, ni, ni, nr,
                 int(p["nCellsAxial"]), int(p["nParticles"]), alpha_of(p),
                 alpha_of(p) * PHI_MAX, PHI_MAX, pipecase.damping(p)[2]))
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write("%s\n" % e)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
