"""The suite's CSV tables: units on every column, one name per quantity.

Layout of every CSV the tools write::

    # free comment lines (what the table is, how it was made)
    # units: time=s Q=kg/s Qstar=- regime=-
    time,Q,Qstar,regime
    0.01,0.1859,1.03,plug

* Lines starting with ``#`` are comments; the readers of the suite skip
  them (``read_rows``, ``read_csv``, ``data_lines``).
* The comment line ``# units: NAME=UNIT ...`` gives the unit of every
  column, in the column order, whitespace-separated ``name=unit`` pairs
  (column names hold neither spaces nor ``=``). ``-`` means dimensionless
  (ratios, relative errors as fractions, counts) or not a quantity (names,
  labels, flags); ``UTC`` marks ISO-8601 time stamps; ``samples`` counts
  samples of a series; ``%`` a percentage.
* Column names are the suite's one name per quantity (``CANONICAL``): the
  solid flow rate is ``Q``, its standard error ``Q_se``, the dimensionless
  rate ``Qstar`` (``Qstar_se``), an error of Q against a reference
  ``QError``, the pressure drop ``dp``. Older tables and archives used
  other names (``flowRate``, ``flowRateSE``, ``Q_mean``, ...): the readers
  map them to these (``ALIASES``), so nothing written earlier is lost.

No plotting here (numpy/matplotlib are not imported): the sweep runner and
the study scripts use it too.
"""

import csv
import io
import os
import re

# the old names of a quantity -> its one name
ALIASES = {
    "flowRate": "Q", "flowRateSE": "Q_se", "flowRateStar": "Qstar",
    "flowRateStarSE": "Qstar_se", "flowRateError": "QError", "flowRateNoise": "QNoise",
    "flowRateErrorSE": "QError_se", "meanFlowRate": "Q", "flowRate_kg_s": "Q",
    "Q_mean": "Q", "Q_noRolling": "Q_noRolling", "SE_noRolling": "Q_se_noRolling",
    "SE_rolling": "Q_se_rolling", "change_percent": "QChange", "change_in_SE": "QChange_in_se",
    "pressureDrop": "dp", "pressureDropError": "dpError",
    "wall_time_s": "wall_time", "tSteady_s": "tSteady",
}

# unit of every column the suite writes ("-": dimensionless or not a quantity)
UNITS = {
    # names, labels, flags, counts
    "case": "-", "status": "-", "regime": "-", "regime_noRolling": "-",
    "regime_rolling": "-", "orientation": "-", "note": "-", "stage": "-", "path": "-",
    "source": "-", "shares": "-", "seed": "-", "returncode": "-", "segments": "-",
    "steadyOk": "-", "seBatches": "-", "n": "-", "pareto": "-", "chosen": "-",
    "speedup": "-", "voidFraction": "-", "voidFractionModel": "-", "ddtScheme": "-",
    "momentumCoupling": "-", "insertion": "-", "wallLambdaMode": "-", "dampingMode": "-",
    "rollingLaw": "-",
    # time stamps and durations
    "start": "UTC", "end": "UTC", "segment_start": "UTC",
    "wall_time": "s", "wall_before": "s", "wall": "s", "cpu": "s",
    "time": "s", "tSteady": "s", "step": "s", "tauInt": "samples", "tau_int": "samples",
    # solid flow rate
    "Q": "kg/s", "Q_se": "kg/s", "Qstar": "-", "Qstar_se": "-", "Qref": "kg/s",
    "QError": "-", "QError_se": "-", "QNoise": "-",
    "Q_noRolling": "kg/s", "Q_se_noRolling": "kg/s", "Q_rolling": "kg/s",
    "Q_se_rolling": "kg/s", "QChange": "%", "QChange_in_se": "-",
    # velocities, profiles, pressure
    "vmean": "m/s", "vaxial": "m/s", "vaxial_over_Ugas": "-",
    "x": "m", "xi": "-", "phi": "-", "phi_std": "-", "phi_se": "-", "phi_norm": "-",
    "alpha": "-", "p_mean": "Pa", "p_step_mean": "Pa", "p_step_rms": "Pa", "dp": "Pa",
    "dpError": "-", "profileError": "-",
    # the other scenes of the trade study
    "terminalVelocity": "m/s", "terminalVelocityError": "-", "historyError": "-",
    "porosity": "-", "porosityError": "-",
    # the other figures of a run's metrics.json
    "steady": "-", "phiMean": "-", "phiProfile": "-",
    # the continuity bound (granularpost.continuity; results/continuity.csv)
    "phiPipe": "-", "QstarBound": "-", "aboveContinuityBound": "-",
    "framesAboveLocalContinuityBound": "-", "aboveLocalContinuityBound": "-",
    "s0": "m/s", "QstarBoundLocal": "-", "aboveLocal": "-",
    # weight fraction attrited W'(t) (granularpost.attrition)
    "W": "-",
    # caseParameters keys a sweep varies (the conveying schema's units)
    "nParticles": "-", "Ugas": "m/s", "restitution": "-", "friction": "-", "frictionWall": "-",
    "rollingFriction": "m", "settleTime": "s", "endTime": "s", "writeInterval": "s",
    "pAverageFrom": "s", "rampStart": "s", "rampTop": "m/s", "rampEnd": "m/s", "rampStep": "m/s",
    "rampInterval": "s", "d": "m", "rhoP": "kg/m3", "kn": "N/m", "rhoF": "kg/m3",
    "nuF": "m2/s", "inclination": "deg", "gravity": "m/s2", "wallLambda": "-",
    "wallDref": "m", "particleCharge": "C", "chargeCutoff": "m",
    "pipeWidth": "m", "pipeLength": "m", "nCellsX": "-", "nCellsY": "-",
    "dtFluid": "s", "nDem": "-", "nProcs": "-", "damping": "N.s/m",
    "dropDdtVoidFraction": "-",
}
# columns named after a value: p_t<time> is the pressure at that time
PATTERNS = [(re.compile(r"^p_t[-+0-9.eE]+$"), "Pa")]
UNKNOWN = "?"

_UNITS_RE = re.compile(r"^#\s*units:\s*(.*)$")


class UnitError(ValueError):
    pass


def canonical_name(name):
    return ALIASES.get(name, name)


def canonical_row(row):
    """A row (dict) with its columns under their one names; a column that
    is there under both names keeps the new one."""
    out = {}
    for k, v in row.items():
        c = canonical_name(k)
        if c != k and c in row:
            continue
        out[c] = v
    return out


def unit_of(name, units=None):
    """The unit of a column: from units (a dict, e.g. a case schema's),
    the suite's table, or a pattern; None when unknown."""
    if units and name in units:
        return units[name]
    if name in UNITS:
        return UNITS[name]
    for rx, u in PATTERNS:
        if rx.match(name):
            return u
    return None


def schema_units(schema_path):
    """{key: unit} of a caseParameters schema (with its #include files);
    {} when it cannot be read."""
    try:
        from . import parameters
        keys, _ = parameters.read_schema(schema_path)
    except (OSError, ValueError, ImportError):
        return {}
    return {k: v.unit for k, v in keys.items()}


def units_line(columns, units=None, strict=True):
    """'# units: a=s b=-' for the columns; units (dict) overrides the
    suite's table. strict: a column without a known unit is an error
    (otherwise it gets '?')."""
    pairs = []
    missing = []
    for c in columns:
        if not c or re.search(r"[\s=]", c):
            raise UnitError("column name %r: no spaces or '=' allowed" % c)
        u = unit_of(c, units)
        if u is None:
            missing.append(c)
            u = UNKNOWN
        if re.search(r"\s", u):
            raise UnitError("unit %r of %s: no spaces allowed" % (u, c))
        pairs.append("%s=%s" % (c, u))
    if missing and strict:
        raise UnitError("no unit known for the column(s) %s (give units=, or add them to "
                        "granularpost.csvio.UNITS)" % ", ".join(missing))
    return "# units: " + " ".join(pairs)


def parse_units(line):
    """{name: unit} of a '# units:' line, None for any other line."""
    m = _UNITS_RE.match(line.strip())
    if not m:
        return None
    out = {}
    for p in m.group(1).split():
        k, eq, u = p.partition("=")
        if eq:
            out[k] = u
    return out


def data_lines(lines):
    """The lines of a CSV that are not comments."""
    return [l for l in lines if not l.lstrip().startswith("#")]


def read_units(path, canonical=True):
    """{column: unit} from a CSV's '# units:' line ({} when it has none)."""
    with open(path, newline="") as fh:
        for line in fh:
            if not line.lstrip().startswith("#"):
                break
            u = parse_units(line)
            if u is not None:
                return {canonical_name(k) if canonical else k: v for k, v in u.items()}
    return {}


def read_rows(path, canonical=True):
    """Rows of a CSV as dicts of strings, comment lines skipped; with
    canonical the columns carry their one names (old tables read too)."""
    with open(path, newline="") as fh:
        lines = data_lines(fh)
    rows = [{k: v for k, v in r.items() if k is not None}
            for r in csv.DictReader(io.StringIO("".join(lines)))]
    return [canonical_row(r) for r in rows] if canonical else rows


def read_columns(path, canonical=True):
    """The column names of a CSV (its header row after the comments)."""
    with open(path, newline="") as fh:
        lines = data_lines(fh)
    if not lines:
        return []
    cols = next(csv.reader([lines[0]]))
    return [canonical_name(c) for c in cols] if canonical else cols


def to_number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v


def read_csv(path, canonical=True):
    """Rows with numbers converted where possible."""
    return [{k: to_number(v) for k, v in r.items()} for r in read_rows(path, canonical)]


def fmt(v, digits=8):
    """Floats to digits significant figures, numpy scalars to python's."""
    if isinstance(v, bool):
        return str(v)
    if hasattr(v, "dtype") and getattr(v, "shape", None) == ():
        v = v.item()
    if isinstance(v, float):
        return "%.*g" % (digits, v)
    return "" if v is None else v


def write_csv(path, columns, rows, header_comment=None, units=None, strict=True,
              formatter=fmt):
    """columns: names; rows: sequences or dicts (missing keys empty);
    units: {column: unit} for columns outside the suite's table. Writes the
    comment lines, the units line, the header and the rows; strings are
    written as they are (a table re-written keeps its digits)."""
    line = units_line(columns, units, strict)
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as fh:
        if header_comment:
            for c in header_comment.strip().split("\n"):
                fh.write("# %s\n" % c)
        fh.write(line + "\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            if isinstance(r, dict):
                r = [r.get(c, "") for c in columns]
            w.writerow([formatter(v) for v in r])
    os.replace(tmp, path)
    return path


def reheader(src, dst, units=None, header_comment=None):
    """Re-writes a table under the suite's names with its units line; the
    values are kept as written (every digit). The free comment lines are
    kept unless header_comment replaces them."""
    with open(src, newline="") as fh:
        lines = fh.readlines()
    comments = [l.strip()[1:].strip() for l in lines
                if l.lstrip().startswith("#") and parse_units(l) is None]
    data = list(csv.reader(io.StringIO("".join(data_lines(lines)))))
    data = [r for r in data if r]
    cols = [canonical_name(c) for c in data[0]]
    known = dict(read_units(src))
    known.update(units or {})
    if header_comment is None:
        header_comment = "\n".join(comments) or None
    return write_csv(dst, cols, data[1:], header_comment=header_comment, units=known,
                     formatter=lambda v: v)


def _same(a, b):
    if a == b:
        return True
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return False


def compare_csv(a, b):
    """Differences between two tables as text lines ([] when every value is
    the same number or string): the columns under the suite's names, the
    values compared as numbers where both are numbers."""
    ra, rb = read_rows(a), read_rows(b)
    ca, cb = read_columns(a), read_columns(b)
    out = []
    if set(ca) != set(cb):
        out.append("columns only in %s: %s; only in %s: %s" % (
            a, ", ".join(c for c in ca if c not in cb) or "-",
            b, ", ".join(c for c in cb if c not in ca) or "-"))
    if len(ra) != len(rb):
        out.append("%d rows in %s, %d in %s" % (len(ra), a, len(rb), b))
    for k, (x, y) in enumerate(zip(ra, rb)):
        for c in ca:
            if c in cb and not _same(x.get(c, ""), y.get(c, "")):
                out.append("row %d, %s: %r against %r" % (k + 1, c, x.get(c), y.get(c)))
    return out


def md_table_rows(path):
    """The body rows of the markdown tables of a file (header rows and
    separators left out), each a list of its cells."""
    with open(path) as fh:
        lines = [l.rstrip("\n") for l in fh]
    rows = []
    for k, l in enumerate(lines):
        if not l.startswith("|") or re.match(r"^\|[-:| ]+\|$", l):
            continue
        if k + 1 < len(lines) and re.match(r"^\|[-:| ]+\|$", lines[k + 1]):
            continue  # a header row
        rows.append([c.strip() for c in l.strip().strip("|").split("|")])
    return rows


def compare_md(a, b):
    """Differences between the markdown tables' body rows of two files (the
    headers may name the columns differently)."""
    ra, rb = md_table_rows(a), md_table_rows(b)
    out = []
    if len(ra) != len(rb):
        out.append("%d table rows in %s, %d in %s" % (len(ra), a, len(rb), b))
    for k, (x, y) in enumerate(zip(ra, rb)):
        if x != y:
            out.append("table row %d: %s against %s" % (k + 1, " | ".join(x), " | ".join(y)))
    return out


def compare_dirs(new, ref, names=None):
    """(number of tables that differ, report lines): every .csv and .md of
    new (or names) against the file of the same name in ref."""
    import glob
    names = names or sorted(os.path.basename(f) for f in
                            glob.glob(os.path.join(new, "*.csv")) +
                            glob.glob(os.path.join(new, "*.md")))
    bad, lines = 0, []
    for n in names:
        a, b = os.path.join(new, n), os.path.join(ref, n)
        if not os.path.exists(b):
            lines.append("%s: new (not in %s)" % (n, ref))
            continue
        diff = compare_csv(a, b) if n.endswith(".csv") else compare_md(a, b)
        if diff:
            bad += 1
            lines.append("%s: DIFFERS" % n)
            lines += ["    " + d for d in diff]
        else:
            lines.append("%s: same numbers" % n)
    for f in sorted(glob.glob(os.path.join(ref, "*.csv")) + glob.glob(os.path.join(ref, "*.md"))):
        n = os.path.basename(f)
        if n not in names and n != "README.md":
            lines.append("%s: not rebuilt" % n)
    return bad, lines
