"""Readers and writers for the files the coupled engine writes.

* LIGGGHTS ``dump custom`` text files (``DEM/post/dump.<step>.txt``)
* the case parameter file ``caseParameters`` (OpenFOAM dictionary style)
* OpenFOAM ASCII volScalarField / volVectorField files (``p``, ``U``, ``C``)
* legacy VTK polydata particle files (as ``dump custom/vtk`` writes them)
"""

import glob
import math
import os
import re

import numpy as np

PHI_RANDOM_CLOSE = 0.64  # alpha = solid volume fraction / 0.64 (SPEC section 7)

DEFAULT_PARAMETERS = {
    "nParticles": 1000,
    "Ugas": 14.0,
    "restitution": 0.9,
    "friction": 0.3,
    "endTime": 10.0,
    "writeInterval": 0.01,
    "settleTime": 0.5,
    "pipeAxis": "y",
    "pipeLength": 1.0,
    "pipeWidth": 0.04,
    "d": 2.8e-3,
    "rhoP": 1123.0,
    "rhoF": 1.205,
    "nuF": 1.4938e-05,
}
# what post-processing needs from the case that ran, never from defaults
PHYSICAL_KEYS = ("d", "rhoP", "rhoF", "pipeWidth", "pipeLength")


# --------------------------------------------------------------------------
# caseParameters
# --------------------------------------------------------------------------
_NUM_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def _convert(value):
    if _NUM_RE.match(value):
        f = float(value)
        if re.match(r"^[-+]?\d+$", value):
            return int(value)
        return f
    return value


def strip_foam_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return text


def read_case_parameters(path, defaults=True):
    """Read ``key value;`` lines into a dict (numbers converted).

    ``path`` is the parameter file or a case directory holding
    ``caseParameters``.  Missing keys take DEFAULT_PARAMETERS when
    ``defaults`` is true.  FoamFile headers and sub-dictionaries are skipped.
    """
    if os.path.isdir(path):
        path = os.path.join(path, "caseParameters")
    params = dict(DEFAULT_PARAMETERS) if defaults else {}
    # the defaults the case itself declares (its caseParameters.schema)
    schema = os.path.join(os.path.dirname(os.path.abspath(path)), "caseParameters.schema")
    if os.path.exists(schema):
        from . import parameters
        for k in parameters.read_schema(schema)[0].values():
            if k.default not in ("required", "none"):
                params[k.name] = _convert(k.default)
    if not os.path.exists(path):
        if defaults:
            return params
        raise FileNotFoundError(path)
    with open(path) as fh:
        text = strip_foam_comments(fh.read())
    # drop the FoamFile { ... } header and any other dictionary blocks
    text = re.sub(r"\b\w+\s*\{[^{}]*\}", " ", text)
    for stmt in text.split(";"):
        parts = stmt.split()
        if len(parts) >= 2 and re.match(r"^[A-Za-z_][\w.]*$", parts[0]):
            val = " ".join(parts[1:])
            params[parts[0]] = _convert(val)
    return params


def set_case_parameters(path, updates):
    """Edit ``key value;`` lines of a caseParameters file in place.

    Keys that are not present are appended.  Returns the list of keys that
    had to be appended (so callers can warn about probable typos).
    """
    with open(path) as fh:
        lines = fh.read().split("\n")
    appended = []
    for key, value in updates.items():
        pat = re.compile(r"^(\s*)" + re.escape(key) + r"(\s+)([^;]*);(.*)$")
        found = False
        for i, line in enumerate(lines):
            m = pat.match(line)
            if m:
                lines[i] = "%s%s%s%s;%s" % (m.group(1), key, m.group(2), value, m.group(4))
                found = True
        if not found:
            appended.append(key)
            if lines and lines[-1] == "":
                lines.insert(len(lines) - 1, "%s %s;" % (key, value))
            else:
                lines.append("%s %s;" % (key, value))
    with open(path, "w") as fh:
        fh.write("\n".join(lines))
    return appended


def _need(params, key, what):
    if key not in params:
        raise KeyError("%s: keyword %s (%s) missing: post-processing takes it from the case "
                       "that ran" % (params.get("_source", "caseParameters"), key, what))
    return params[key]


def case_parameters(case):
    """The parameters of the case that ran, without defaults; the keys
    post-processing needs must be there (KeyError naming the file)."""
    if os.path.isdir(case):
        # what the run used: every key resolved (granularpost.pipecase), else
        # the case's file with its schema's defaults
        resolved = os.path.join(case, "system", "parameters")
        path = resolved if os.path.exists(resolved) else os.path.join(case, "caseParameters")
    else:
        path = case
    p = read_case_parameters(path, defaults=False)
    p["_source"] = path
    for k in PHYSICAL_KEYS:
        _need(p, k, "needed by the post-processing")
    return p


class Geometry(object):
    """Pipe geometry derived from the case parameters.

    axis:   index of the pipe axis (0 = x, 1 = y)
    trans:  index of the in-plane transverse direction
    lo:     lower transverse wall coordinate (from the dump box if known)
    """

    def __init__(self, params, box=None):
        self.params = params
        # the pipe case's frame is x along the pipe (inclination sets
        # gravity); runs made before it name their axis
        if "inclination" in params:
            ax = "x"
        else:
            ax = str(params.get("pipeAxis", "y")).strip().lower()
        if ax not in ("x", "y"):
            raise ValueError("pipeAxis must be x or y, got %r" % ax)
        self.axis_name = ax
        self.axis = 0 if ax == "x" else 1
        self.trans = 1 if ax == "x" else 0
        self.L = float(_need(params, "pipeLength", "pipe length"))
        self.W = float(_need(params, "pipeWidth", "pipe width"))
        self.d = float(_need(params, "d", "particle diameter"))
        self.rho_p = float(_need(params, "rhoP", "particle density"))
        if "inclination" in params:
            # the regime classifier's rule set: horizontal up to 45 degrees
            self.horizontal = float(params["inclination"]) <= 45.0
        else:
            self.horizontal = self.axis == 0
        self.axial_lo = 0.0
        self.lo = 0.0
        if box is not None:
            self.set_box(box)

    def set_box(self, box):
        box = np.asarray(box, dtype=float)
        ext_ax = box[self.axis, 1] - box[self.axis, 0]
        ext_tr = box[self.trans, 1] - box[self.trans, 0]
        self.axial_lo = box[self.axis, 0]
        # the transverse box may be larger than the pipe (walls inside the
        # box): centre the pipe in the box in that case
        if ext_tr > self.W * (1 + 1e-6):
            self.lo = 0.5 * (box[self.trans, 0] + box[self.trans, 1]) - 0.5 * self.W
        else:
            self.lo = box[self.trans, 0]
            self.W = ext_tr if ext_tr > 0 else self.W
        if ext_ax > 0 and abs(ext_ax - self.L) > 1e-9 * max(1.0, self.L):
            self.L = ext_ax

    @property
    def slab_volume(self):
        return self.L * self.W * self.d

    def alpha_of(self, n_particles):
        vp = math.pi / 6.0 * self.d ** 3
        return n_particles * vp / self.slab_volume / PHI_RANDOM_CLOSE


# --------------------------------------------------------------------------
# LIGGGHTS dump custom text files
# --------------------------------------------------------------------------
class Frame(object):
    """One dump snapshot: step, time, box (3x2), and per-atom columns."""

    def __init__(self, step, box, columns, data, time=None):
        self.step = step
        self.box = np.asarray(box, dtype=float)
        self.columns = list(columns)
        self.data = np.asarray(data, dtype=float).reshape(-1, len(columns))
        self.time = time

    def __len__(self):
        return self.data.shape[0]

    def col(self, name):
        return self.data[:, self.columns.index(name)]

    def has(self, name):
        return name in self.columns

    @property
    def pos(self):
        return np.column_stack([self.col("x"), self.col("y"), self.col("z")])

    @property
    def vel(self):
        return np.column_stack([self.col("vx"), self.col("vy"), self.col("vz")])

    @property
    def radius(self):
        if self.has("radius"):
            return self.col("radius")
        if self.has("diameter"):
            return 0.5 * self.col("diameter")
        raise KeyError("dump has neither radius nor diameter")

    def mass(self, rho_p=None):
        if self.has("mass"):
            return self.col("mass")
        if rho_p is None:
            raise KeyError("dump has no mass column; give the particle density")
        return rho_p * 4.0 / 3.0 * math.pi * self.radius ** 3


def parse_dump_text(text):
    """Parse one or more LIGGGHTS dump custom frames from a string."""
    lines = text.splitlines()
    frames = []
    i = 0
    n = len(lines)
    while i < n:
        line = lines[i].strip()
        if not line:
            i += 1
            continue
        if not line.startswith("ITEM: TIMESTEP"):
            raise ValueError("unexpected line %d in dump: %r" % (i + 1, line))
        step = int(float(lines[i + 1].split()[0]))
        if not lines[i + 2].startswith("ITEM: NUMBER OF ATOMS"):
            raise ValueError("dump: NUMBER OF ATOMS expected at line %d" % (i + 3))
        natoms = int(lines[i + 3].split()[0])
        if not lines[i + 4].startswith("ITEM: BOX BOUNDS"):
            raise ValueError("dump: BOX BOUNDS expected at line %d" % (i + 5))
        box = [[float(v) for v in lines[i + 5 + k].split()[:2]] for k in range(3)]
        atoms_line = lines[i + 8]
        if not atoms_line.startswith("ITEM: ATOMS"):
            raise ValueError("dump: ATOMS expected at line %d" % (i + 9))
        columns = atoms_line.split()[2:]
        body = lines[i + 9:i + 9 + natoms]
        if len(body) < natoms:
            raise ValueError("dump truncated: %d of %d atoms" % (len(body), natoms))
        if natoms:
            data = np.array([[float(v) for v in l.split()[:len(columns)]] for l in body])
        else:
            data = np.zeros((0, len(columns)))
        frames.append(Frame(step, box, columns, data))
        i += 9 + natoms
    return frames


def read_dump(path):
    with open(path) as fh:
        return parse_dump_text(fh.read())


def write_dump(path, step, box, columns, data, mode="w"):
    """Write one frame in the LIGGGHTS dump custom text format."""
    data = np.asarray(data, dtype=float)
    with open(path, mode) as fh:
        fh.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n" % (step, data.shape[0]))
        fh.write("ITEM: BOX BOUNDS pp ff pp\n")
        for lo, hi in box:
            fh.write("%.9g %.9g\n" % (lo, hi))
        fh.write("ITEM: ATOMS %s\n" % " ".join(columns))
        intcols = {"id", "type"}
        for row in data:
            fh.write(" ".join(("%d" % v) if c in intcols else ("%.9g" % v)
                              for c, v in zip(columns, row)) + "\n")


def dump_files(case, pattern="dump.*.txt"):
    """Dump files of a case sorted by the step number in the name."""
    d = os.path.join(case, "DEM", "post")
    files = glob.glob(os.path.join(d, pattern))

    def step_of(f):
        nums = re.findall(r"\d+", os.path.basename(f))
        return int(nums[-1]) if nums else -1

    return sorted(files, key=step_of)


def read_dt(case, dt=None):
    if dt is not None:
        return float(dt)
    f = os.path.join(case, "DEM", "post", "dt")
    if os.path.exists(f):
        with open(f) as fh:
            return float(fh.read().split()[0])
    raise FileNotFoundError("no %s; pass the DEM time step (--dt)" % f)


def load_frames(case, dt=None, tmin=None, tmax=None, stride=1, pattern="dump.*.txt"):
    """All frames of a case with their time set (time = step * dt)."""
    dt = read_dt(case, dt)
    frames = []
    for f in dump_files(case, pattern)[::max(1, int(stride))]:
        for fr in read_dump(f):
            fr.time = fr.step * dt
            if tmin is not None and fr.time < tmin - 1e-12:
                continue
            if tmax is not None and fr.time > tmax + 1e-12:
                continue
            frames.append(fr)
    frames.sort(key=lambda fr: fr.step)
    return frames


# --------------------------------------------------------------------------
# OpenFOAM ASCII fields
# --------------------------------------------------------------------------
def _foam_entry(text, key):
    m = re.search(r"\b" + key + r"\b", text)
    return m


def read_foam_field(path, ncells=None):
    """Read the internalField of an ASCII OpenFOAM vol field.

    Returns an array of shape (N,) for scalars or (N, 3) for vectors.  A
    ``uniform`` field needs ``ncells`` to be expanded (else 1 row).
    """
    with open(path) as fh:
        text = fh.read()
    text = strip_foam_comments(text)
    if re.search(r"format\s+binary", text):
        raise ValueError("%s is binary; write fields with writeFormat ascii" % path)
    m = re.search(r"internalField\s+(uniform|nonuniform)", text)
    if not m:
        raise ValueError("no internalField in %s" % path)
    rest = text[m.end():]
    if m.group(1) == "uniform":
        val = rest.split(";", 1)[0].strip()
        if val.startswith("("):
            arr = np.array([float(v) for v in val.strip("()").split()])
            return np.tile(arr, (ncells or 1, 1))
        return np.full(ncells or 1, float(val))
    m2 = re.match(r"\s*List<(\w+)>\s*(\d+)\s*\(", rest)
    if not m2:
        # zero-size lists are sometimes written as 'List<scalar> 0()'
        raise ValueError("cannot parse nonuniform list in %s" % path)
    kind, n = m2.group(1), int(m2.group(2))
    body_start = m2.end()
    # find the matching closing parenthesis of the list
    depth = 1
    j = body_start
    if kind == "scalar":
        end = rest.index(")", body_start)
        arr = np.array(rest[body_start:end].split(), dtype=float)
    else:
        while depth > 0:
            c = rest[j]
            if c == "(":
                depth += 1
            elif c == ")":
                depth -= 1
            j += 1
        body = rest[body_start:j - 1].replace("(", " ").replace(")", " ")
        arr = np.array(body.split(), dtype=float)
        width = {"vector": 3, "symmTensor": 6, "tensor": 9}.get(kind, 3)
        arr = arr.reshape(-1, width)
    if arr.shape[0] != n:
        raise ValueError("%s: list says %d entries, read %d" % (path, n, arr.shape[0]))
    return arr


def write_foam_field(path, name, values, kind="scalar"):
    """Write an ASCII internalField (used by the tests to build cases)."""
    values = np.asarray(values, dtype=float)
    cls = {"scalar": "volScalarField", "vector": "volVectorField"}[kind]
    with open(path, "w") as fh:
        fh.write("FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n"
                 "    object %s;\n}\n\n" % (cls, name))
        fh.write("dimensions [0 2 -2 0 0 0 0];\n\n")
        fh.write("internalField nonuniform List<%s>\n%d\n(\n" % (kind, len(values)))
        for v in values:
            if kind == "scalar":
                fh.write("%.10g\n" % v)
            else:
                fh.write("(%.10g %.10g %.10g)\n" % tuple(v))
        fh.write(")\n;\n\nboundaryField\n{\n}\n")


def foam_time_dirs(case):
    """Numeric time directories of an OpenFOAM case, sorted by time."""
    out = []
    for name in os.listdir(case):
        full = os.path.join(case, name)
        if not os.path.isdir(full):
            continue
        try:
            t = float(name)
        except ValueError:
            continue
        out.append((t, full))
    out.sort()
    return out


# --------------------------------------------------------------------------
# legacy VTK particles
# --------------------------------------------------------------------------
def write_vtk_particles(path, frame):
    """Write a frame as legacy ASCII VTK polydata like ``dump custom/vtk``.

    Point data: id, type, v (vector), radius and, if present, mass.
    """
    pos = frame.pos
    n = len(frame)
    with open(path, "w") as fh:
        fh.write("# vtk DataFile Version 2.0\nLIGGGHTS/granularpost particles step %d\n"
                 "ASCII\nDATASET POLYDATA\n" % frame.step)
        fh.write("POINTS %d float\n" % n)
        for p in pos:
            fh.write("%.7g %.7g %.7g\n" % tuple(p))
        fh.write("VERTICES %d %d\n" % (n, 2 * n))
        for i in range(n):
            fh.write("1 %d\n" % i)
        fh.write("POINT_DATA %d\n" % n)
        for name in ("id", "type", "radius", "mass"):
            if frame.has(name):
                fh.write("SCALARS %s float 1\nLOOKUP_TABLE default\n" % name)
                fh.write("\n".join("%.7g" % v for v in frame.col(name)) + "\n")
        if frame.has("vx"):
            fh.write("VECTORS v float\n")
            for v in frame.vel:
                fh.write("%.7g %.7g %.7g\n" % tuple(v))


def dumps_to_vtk(case, outdir=None, dt=None):
    """Convert the text dumps of a case to legacy VTK (for ParaView)."""
    outdir = outdir or os.path.join(case, "DEM", "post")
    os.makedirs(outdir, exist_ok=True)
    written = []
    for f in dump_files(case):
        for fr in read_dump(f):
            out = os.path.join(outdir, "dump.%d.vtk" % fr.step)
            write_vtk_particles(out, fr)
            written.append(out)
    return written
