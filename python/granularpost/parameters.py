"""Validation of a case's ``caseParameters`` against the keys the case
declares (its schema), before anything runs.

A schema is a text file, one key a line (``//`` comments, ``#include
"file"`` with ``$GF_ROOT`` expanded):

    key  type  unit  allowed  default  change  meaning...

* type: ``int``, ``real`` or ``word``
* allowed: an interval such as ``(0,1]``, ``[1,inf)``; a set of words
  ``{x,y}``; or ``-`` (any value of the type)
* default: a value, ``required``, or ``none`` (optional, no default)
* change: ``resume`` (may change when an interrupted run is resumed, e.g.
  the end time) or ``fresh`` (the outputs depend on it: a changed value
  needs a fresh run)

A line ``family NAME`` selects the family's own cross-checks (the
conveying pipes: the particles must fit the random insertion, a ramp needs
at least one step, the pressure average must start inside the run).

Every problem is reported on one line naming the file, the key, the value
and what is allowed; ``check`` exits 2 when there is any.
"""

import difflib
import math
import os
import re
import sys

NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
INTEGER = re.compile(r"^[-+]?\d+$")


class Key(object):
    def __init__(self, name, typ, unit, allowed, default, change, meaning, where):
        self.name, self.type, self.unit = name, typ, unit
        self.allowed, self.default, self.change = allowed, default, change
        self.meaning, self.where = meaning, where
        self.lo = self.hi = None
        self.lo_open = self.hi_open = False
        self.words = None
        if allowed.startswith("{"):
            self.words = [w for w in re.split(r"[{},\s]+", allowed) if w]
        elif allowed != "-":
            m = re.match(r"^([\[(])\s*([^,]+)\s*,\s*([^\])]+)\s*([\])])$", allowed)
            if not m:
                raise ValueError("%s: key %s: allowed '%s' is not an interval like (0,1] "
                                 "or a set like {x,y}" % (where, name, allowed))
            self.lo_open, self.hi_open = m.group(1) == "(", m.group(4) == ")"
            self.lo, self.hi = _bound(m.group(2)), _bound(m.group(3))

    def describe(self):
        unit = "" if self.unit == "-" else " %s" % self.unit
        if self.words:
            what = "one of %s" % ", ".join(self.words)
        elif self.lo is None:
            what = "any %s" % ("integer" if self.type == "int" else "number")
        else:
            what = "%s in %s%s" % ("an integer" if self.type == "int" else "a number",
                                   self.allowed, unit)
        return "%s (%s)" % (what, self.meaning) if self.meaning else what

    def check(self, value):
        """None if ``value`` (a string) is allowed, else why not."""
        if self.type in ("int", "real"):
            if not NUMBER.match(value):
                return "not a number"
            if self.type == "int" and not INTEGER.match(value):
                return "not an integer"
            x = float(value)
            if not math.isfinite(x):
                return "not finite"
            if self.lo is not None:
                below = x <= self.lo if self.lo_open else x < self.lo
                above = x >= self.hi if self.hi_open else x > self.hi
                if below or above:
                    return "out of range"
        elif self.words and value not in self.words:
            return "not an allowed word"
        return None


def _bound(s):
    s = s.strip()
    if s in ("inf", "+inf"):
        return math.inf
    if s == "-inf":
        return -math.inf
    return float(s)


def _strip_comments(text):
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def read_schema(path, _seen=None):
    """(keys by name in declaration order, family or None)."""
    _seen = set() if _seen is None else _seen
    path = os.path.abspath(path)
    if path in _seen:
        raise ValueError("%s: #include loop" % path)
    _seen.add(path)
    keys, family = {}, None
    with open(path) as fh:
        lines = _strip_comments(fh.read()).split("\n")
    for n, line in enumerate(lines, 1):
        where = "%s:%d" % (path, n)
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "#include":
            inc = os.path.expandvars(parts[1].strip('"'))
            if not os.path.isabs(inc):
                inc = os.path.join(os.path.dirname(path), inc)
            sub, fam = read_schema(inc, _seen)
            keys.update(sub)
            family = fam or family
            continue
        if parts[0] == "family":
            family = parts[1]
            continue
        if len(parts) < 6:
            raise ValueError("%s: a key line needs: key type unit allowed default change "
                             "meaning" % where)
        name, typ, unit, allowed, default, change = parts[:6]
        if typ not in ("int", "real", "word"):
            raise ValueError("%s: key %s: type %s is not int, real or word" % (where, name, typ))
        if change not in ("resume", "fresh"):
            raise ValueError("%s: key %s: change %s is not resume or fresh" % (where, name, change))
        keys[name] = Key(name, typ, unit, allowed, default, change, " ".join(parts[6:]), where)
    return keys, family


def read_entries(path):
    """[(line number, key, value string)] of the ``key value;`` entries of a
    caseParameters file, in order; other statements are reported as
    (line, None, text)."""
    with open(path) as fh:
        text = _strip_comments(fh.read())
    out = []
    for n, line in enumerate(text.split("\n"), 1):
        s = line.strip()
        if not s:
            continue
        for stmt in [x.strip() for x in s.split(";")]:
            if not stmt:
                continue
            if stmt.startswith("FoamFile") or stmt.startswith("#"):
                continue
            parts = stmt.split(None, 1)
            if len(parts) == 2 and re.match(r"^[A-Za-z_]\w*$", parts[0]):
                out.append((n, parts[0], parts[1].strip()))
            else:
                out.append((n, None, stmt))
        if not s.rstrip().endswith(";") and not s.startswith("FoamFile") and \
                not s.startswith("#") and not s.endswith("}"):
            out.append((n, None, "missing ';' after '%s'" % s))
    return out


def _convert(v):
    if NUMBER.match(v):
        return int(v) if INTEGER.match(v) else float(v)
    return v


def validate(params_path, schema_path):
    """(values with defaults filled in, list of error lines)."""
    keys, family = read_schema(schema_path)
    errors, values, first = [], {}, {}
    rel = params_path
    for n, key, value in read_entries(params_path):
        if key is None:
            errors.append("%s:%d: cannot read '%s' (expected: key value;)" % (rel, n, value))
            continue
        if key in first:
            errors.append("%s:%d: keyword %s given twice (first on line %d, '%s'; again '%s'): "
                          "keep one" % (rel, n, key, first[key][0], first[key][1], value))
            continue
        first[key] = (n, value)
        if key not in keys:
            close = difflib.get_close_matches(key, list(keys), n=1, cutoff=0.6)
            hint = ("; did you mean %s?" % close[0]) if close else ""
            errors.append("%s:%d: unknown keyword %s%s (known: %s)"
                          % (rel, n, key, hint, " ".join(sorted(keys))))
            continue
        why = keys[key].check(value)
        if why:
            errors.append("%s:%d: keyword %s value %s: %s; allowed: %s"
                          % (rel, n, key, value, why, keys[key].describe()))
            continue
        values[key] = _convert(value)
    for k in keys.values():
        if k.name in values or k.name in first:
            continue
        if k.default == "required":
            errors.append("%s: keyword %s missing; allowed: %s" % (rel, k.name, k.describe()))
        elif k.default != "none":
            values[k.name] = _convert(k.default)
    if not errors and family in FAMILY_CHECKS:
        errors += ["%s: %s" % (rel, e) for e in FAMILY_CHECKS[family](values)]
    return values, errors


# --------------------------------------------------------------------------
# family cross-checks
# --------------------------------------------------------------------------
# the random insertion of the conveying pipes (granularpost.pipecase.packing,
# random sequential addition without overlap) reaches this area fraction
# of the centres' region quickly (its jamming limit is 0.547 in 2D)
PACK_MAX = 0.45


def conveying_capacity(p):
    """How many particles DEM/in.insert's random insertion can place: area
    fraction PACK_MAX of the centres' region, (pipeLength - d) x
    (pipeWidth - d)."""
    d = float(p["d"])
    return int(PACK_MAX * (float(p["pipeLength"]) - d) * (float(p["pipeWidth"]) - d)
               / (math.pi * d * d / 4))


def _conveying(p):
    err = []
    cap = conveying_capacity(p)
    if p["nParticles"] > cap:
        err.append("keyword nParticles value %d: more than fit the pipe; allowed: at most %d "
                   "(the random insertion up to area fraction %g of the pipe for d %g, "
                   "pipeWidth %g, pipeLength %g)" % (p["nParticles"], cap, PACK_MAX, p["d"],
                                                     p["pipeWidth"], p["pipeLength"]))
    if p["d"] >= p["pipeWidth"]:
        err.append("keyword d value %g: not smaller than pipeWidth %g" % (p["d"], p["pipeWidth"]))
    ramp = [k for k in ("rampTop", "rampEnd", "rampStep", "rampInterval") if k in p]
    if "rampStart" in p:
        step = p.get("rampStep", 0.5)
        if "rampTop" in p and "rampEnd" in p:
            err.append("keywords rampTop and rampEnd: give one; allowed: rampTop U (a loop up to "
                       "U and back to Ugas) or rampEnd U (one way from Ugas to U)")
        elif "rampEnd" in p:
            end = p["rampEnd"]
            n = abs(end - p["Ugas"]) / step
            if n < 1 - 1e-9:
                err.append("keyword rampEnd value %g: the path has no step (rampEnd must differ "
                           "from Ugas %g by at least one rampStep %g)" % (end, p["Ugas"], step))
            elif abs(n - round(n)) > 1e-9:
                err.append("keyword rampEnd value %g: must differ from Ugas %g by a whole number "
                           "of rampStep %g" % (end, p["Ugas"], step))
        else:
            top = p.get("rampTop", 18.0)
            n = (top - p["Ugas"]) / step
            if n < 1 - 1e-9:
                err.append("keyword rampTop value %g: the ramp has no step (rampTop must exceed "
                           "Ugas %g by at least one rampStep %g)" % (top, p["Ugas"], step))
            elif abs(n - round(n)) > 1e-9:
                err.append("keyword rampTop value %g: must exceed Ugas %g by a whole number of "
                           "rampStep %g" % (top, p["Ugas"], step))
        if p["rampStart"] <= p["settleTime"]:
            err.append("keyword rampStart value %g: must be later than settleTime %g (rampStart "
                       "counts from the DEM's start, settling included)"
                       % (p["rampStart"], p["settleTime"]))
    else:
        for k in ramp:
            err.append("keyword %s: given without rampStart, so no ramp would run; allowed: "
                       "add rampStart T (s since the start, settling included) or remove %s"
                       % (k, k))
    # the case cuts the pipe into nProcs slabs of whole cell columns along
    # its axis (granularpost.pipecase.decompose_par_dict)
    if p.get("nProcs", 1) > p["nCellsX"]:
        err.append("keyword nProcs value %d: more ranks than cells along the pipe (nCellsX %d; "
                   "the fluid is decomposed along the axis, at least one cell column a rank); "
                   "allowed: 1 to %d" % (p["nProcs"], p["nCellsX"], p["nCellsX"]))
    pav = p.get("pAverageFrom")
    if pav is not None and pav >= p["endTime"]:
        err.append("keyword pAverageFrom value %g: not inside the run (endTime %g s of gas flow); "
                   "allowed: [0, endTime)" % (pav, p["endTime"]))
    return err


def _timesteps(p):
    err = []
    if all(k in p for k in ("nz", "nBelow", "nBed", "nAbove")) and \
            p["nz"] != p["nBelow"] + p["nBed"] + p["nAbove"]:
        err.append("keyword nz value %d: must equal nBelow + nBed + nAbove = %d"
                   % (p["nz"], p["nBelow"] + p["nBed"] + p["nAbove"]))
    if "z0" in p and "height" in p and p["z0"] >= p["height"]:
        err.append("keyword z0 value %g: the release height must lie inside the column "
                   "(height %g)" % (p["z0"], p["height"]))
    if "averageFrom" in p and "endTime" in p and p["averageFrom"] >= p["endTime"]:
        err.append("keyword averageFrom value %g: not inside the run (endTime %g)"
                   % (p["averageFrom"], p["endTime"]))
    return err


def _round_pipe(p):
    """The 3-D round pipe (granularpost.roundpipe): the particles must fit
    its random insertion, the pipe its particles."""
    from . import roundpipe
    err = []
    if p["d"] >= 0.5 * p["pipeDiameter"]:
        err.append("keyword d value %g: not smaller than the pipe radius %g"
                   % (p["d"], 0.5 * p["pipeDiameter"]))
        return err
    cap = roundpipe.capacity(p)
    if p["nParticles"] > cap:
        err.append("keyword nParticles value %d: more than fit the pipe; allowed: at most %d "
                   "(the 3-D random insertion up to volume fraction %g of the centres' "
                   "region for d %g, pipeDiameter %g, pipeLength %g)"
                   % (p["nParticles"], cap, roundpipe.PACK_MAX, p["d"], p["pipeDiameter"],
                      p["pipeLength"]))
    # nProcs slabs of whole cell sections along the axis (roundpipe.prepare)
    if p.get("nProcs", 1) > p["nCellsAxial"]:
        err.append("keyword nProcs value %d: more ranks than cells along the pipe (nCellsAxial "
                   "%d; the fluid is decomposed along the axis, at least one cell section a "
                   "rank); allowed: 1 to %d" % (p["nProcs"], p["nCellsAxial"], p["nCellsAxial"]))
    pav = p.get("pAverageFrom")
    if pav is not None and pav >= p["endTime"]:
        err.append("keyword pAverageFrom value %g: not inside the run (endTime %g s of gas flow); "
                   "allowed: [0, endTime)" % (pav, p["endTime"]))
    return err


def vibrated_capacity(p):
    """How many beads the vibrated bed's random insertion can place: area
    fraction PACK_MAX of the centres' region above the base's highest
    position, (width - d) x (height - zBase0 - baseAmplitude - d)."""
    d = float(p["d"])
    free = float(p["height"]) - float(p["zBase0"]) - float(p["baseAmplitude"]) - d
    return int(PACK_MAX * (float(p["width"]) - d) * max(free, 0.0) / (math.pi * d * d / 4))


def _vibrated(p):
    # tutorials/vibratedBed: the base stays above the fluid inlet (the
    # piston gives the liquid no momentum), the beads fit, one bead thick
    err = []
    if p["baseAmplitude"] >= p["zBase0"]:
        err.append("keyword zBase0 value %g: must exceed baseAmplitude %g (the base's lowest "
                   "position stays above the fluid inlet at z = 0)" % (p["zBase0"],
                                                                       p["baseAmplitude"]))
    cap = vibrated_capacity(p)
    if p["nParticles"] > cap:
        err.append("keyword nParticles value %d: more than the random insertion places above "
                   "the base; allowed: at most %d (raise height)" % (p["nParticles"], cap))
    if abs(p["thickness"] - p["d"]) > 1e-9 * p["d"]:
        err.append("keyword thickness value %g: the channel is one bead thick (d %g)"
                   % (p["thickness"], p["d"]))
    if p["averageFrom"] >= p["endTime"] and p["baseFrequency"] == 0:
        err.append("keyword averageFrom value %g: not inside the run (endTime %g)"
                   % (p["averageFrom"], p["endTime"]))
    return err


FAMILY_CHECKS = {"conveying": _conveying, "validation": _timesteps, "roundPipe": _round_pipe,
                 "vibratedBed": _vibrated}


def fingerprint(params_path, schema_path):
    """The ``key value`` lines whose change needs a fresh run, sorted, with
    defaults filled in: what a run's outputs were made with."""
    keys, _ = read_schema(schema_path)
    values, errors = validate(params_path, schema_path)
    if errors:
        raise ValueError("\n".join(errors))
    return ["%s %s" % (k, values[k]) for k in sorted(values)
            if keys[k].change == "fresh"]


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("check", help="validate; print every problem, exit 2 on any")
    c.add_argument("params")
    c.add_argument("--schema", required=True)
    f = sub.add_parser("fingerprint", help="the entries a fresh run depends on")
    f.add_argument("params")
    f.add_argument("--schema", required=True)
    g = sub.add_parser("get", help="values (defaults filled in) of the given keys, one a line")
    g.add_argument("params")
    g.add_argument("--schema", required=True)
    g.add_argument("keys", nargs="+")
    s = sub.add_parser("show", help="the declared keys as a table")
    s.add_argument("--schema", required=True)
    a = ap.parse_args(argv)
    try:
        if a.cmd == "show":
            keys, _ = read_schema(a.schema)
            print("%-16s %-5s %-8s %-14s %-10s %-7s %s" % ("key", "type", "unit", "allowed",
                                                          "default", "change", "meaning"))
            for k in keys.values():
                print("%-16s %-5s %-8s %-14s %-10s %-7s %s" % (k.name, k.type, k.unit,
                                                              k.allowed, k.default, k.change,
                                                              k.meaning))
            return 0
        if a.cmd == "get":
            values, errors = validate(a.params, a.schema)
            if errors:
                raise ValueError("\n".join(errors))
            for k in a.keys:
                print(values.get(k, ""))
            return 0
        if a.cmd == "fingerprint":
            print("\n".join(fingerprint(a.params, a.schema)))
            return 0
        _, errors = validate(a.params, a.schema)
    except (OSError, ValueError) as e:
        sys.stderr.write("%s\n" % e)
        return 2
    for e in errors:
        sys.stderr.write("%s\n" % e)
    return 2 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
