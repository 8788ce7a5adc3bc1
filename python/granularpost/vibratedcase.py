"""The vibrated liquid-fluidized bed's case files from caseParameters
(SPEC 7 F, issue 22 item 1; tutorials/vibratedBed).

    python3 -m granularpost.vibratedcase CASE [--schema SCHEMA]

writes, from CASE/caseParameters with the family's defaults
(CASE/caseParameters.schema, family vibratedBed):

* ``DEM/in.params``: every parameter as a LIGGGHTS variable, and
  ``system/parameters`` as an OpenFOAM dictionary (the fluid's files
  include it);
* ``DEM/in.damping``: restitution converted to damping per contact pair
  (granularpost.restitution, drop-test formula: m_eff = m/2 for two beads,
  m against a wall), as the conveying family does (pipecase.damping);
* ``DEM/data.positions`` and ``DEM/in.positions``: nParticles beads at
  random without overlap in the x-z mid-plane (the conveying family's
  seeded random sequential addition, pipecase.packing, on a region
  across the channel from the base upwards), at rest, settled by the DEM;
* ``DEM/base.stl``: the base, a rectangle at z = zBase0 one bead wider
  than the channel on each side (x) and across its thickness (y).
"""
import argparse
import math
import os
import sys

from . import parameters, pipecase


def resolved(case, schema=None):
    """caseParameters with the schema's defaults; ValueError on a bad file."""
    schema = schema or os.path.join(case, "caseParameters.schema")
    values, errors = parameters.validate(os.path.join(case, "caseParameters"), schema)
    if errors:
        raise ValueError("\n".join(errors))
    return values


def packing_params(p):
    """The conveying packing's keys for the channel: its 'pipe length' is
    the channel width (x), its 'pipe width' the height available above the
    base's highest position up to the lid (z); bottomBed packs from the
    base up."""
    z_lo = float(p["zBase0"]) + float(p["baseAmplitude"])
    return {"d": p["d"], "nParticles": p["nParticles"], "seed": p.get("seed", 0),
            "insertion": "bottomBed", "pipeLength": float(p["width"]),
            "pipeWidth": float(p["height"]) - z_lo}, z_lo


def positions(p):
    """(x, z) centres of the beads (pipecase.packing mapped onto the channel)."""
    q, z_lo = packing_params(p)
    return [(x, z_lo + y) for x, y in pipecase.packing(q)]


def base_stl(p):
    d, w, t, z = float(p["d"]), float(p["width"]), float(p["thickness"]), float(p["zBase0"])
    x0, x1, y0, y1 = -d, w + d, -d, t + d
    tri = [((x0, y0), (x1, y0), (x1, y1)), ((x0, y0), (x1, y1), (x0, y1))]
    out = ["solid base"]
    for a in tri:
        out += ["facet normal 0 0 1", "outer loop"]
        out += ["vertex %.17g %.17g %.17g" % (x, y, z) for x, y in a]
        out += ["endloop", "endfacet"]
    out.append("endsolid base")
    return "\n".join(out) + "\n"


def prepare(case, schema=None):
    p = resolved(case, schema)
    pipecase.write_dem_params(case, p, "vibratedcase")
    foam = ["FoamFile { version 2.0; format ascii; class dictionary; object parameters; }",
            "// every parameter of this run, defaults filled in (written from caseParameters",
            "// and caseParameters.schema by granularpost.vibratedcase)"]
    foam += ["%-16s %s;" % (k, pipecase._fmt(v)) for k, v in sorted(p.items())
             if isinstance(v, (int, float))]
    pipecase._write(os.path.join(case, "system", "parameters"), "\n".join(foam) + "\n")
    how = pipecase.write_damping(case, dict(p, dampingMode="perPair"), "vibratedcase")[2]
    pos = positions(p)
    d, y = float(p["d"]), 0.5 * float(p["thickness"])
    pipecase._write(os.path.join(case, "DEM", "data.positions"),
                    "LIGGGHTS data: %d beads at random without overlap, seed %d, above the "
                    "base (granularpost.vibratedcase)\n\n%d atoms\n\nAtoms\n\n"
                    % (len(pos), int(p.get("seed", 0)), len(pos))
                    + "".join("%d 1 %.10g %.10g %.10g %.10g %.10g\n"
                              % (i + 1, d, float(p["rhoP"]), x, y, z)
                              for i, (x, z) in enumerate(pos)))
    pipecase._write(os.path.join(case, "DEM", "in.positions"),
                    "# %d beads at random without overlap, seed %d (DEM/data.positions)\n"
                    "read_data       DEM/data.positions add\n"
                    "set             group all diameter ${d} density ${rhoP} vy 0\n"
                    "velocity        all set 0 0 0 units box\n" % (len(pos), int(p.get("seed", 0))))
    pipecase._write(os.path.join(case, "DEM", "base.stl"), base_stl(p))
    return p, how


def collision_time(p, pair="particle"):
    """t_c = pi sqrt(m_eff / kn) (SPEC section 1)."""
    m = float(p["rhoP"]) * math.pi * float(p["d"]) ** 3 / 6
    meff = m / 2 if pair == "particle" else m
    return math.pi * math.sqrt(meff / float(p["kn"]))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m granularpost.vibratedcase")
    ap.add_argument("case", nargs="?", default=".")
    ap.add_argument("--schema", default=None)
    a = ap.parse_args(argv)
    try:
        p, how = prepare(a.case, a.schema)
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write("%s\n" % e)
        return 2
    dt = float(p["dtFluid"]) / int(p["nDem"])
    tc, tw = collision_time(p), collision_time(p, "wall")
    print("%s: %s; kn %g N/m: t_c %.3g s (pair), %.3g s (wall); DEM step %.3g s = t_c/%.1f"
          % (os.path.basename(os.path.abspath(a.case)), how, float(p["kn"]), tc, tw, dt, tc / dt))
    return 0


if __name__ == "__main__":
    sys.exit(main())
