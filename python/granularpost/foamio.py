"""Minimal readers for OpenFOAM ASCII fields and case parameter files."""
import os
import re


def read_params(path):
    out = {}
    with open(path) as fh:
        lines = fh.read().split("\n")
    for line in lines:
        m = re.match(r"\s*([A-Za-z_]\w*)\s+([^;]+);", line)
        if m:
            try:
                out[m.group(1)] = float(m.group(2))
            except ValueError:
                out[m.group(1)] = m.group(2).strip()
    return out


def latest_time(case):
    times = []
    for name in os.listdir(case):
        try:
            t = float(name)
        except ValueError:
            continue
        if os.path.isdir(os.path.join(case, name)) and t > 0:
            times.append((t, name))
    return max(times)[1] if times else "0"


def read_internal(path, ncells=None):
    """internalField of a volScalarField/volVectorField: list of floats or
    of tuples."""
    txt = open(path).read()
    m = re.search(r"internalField\s+uniform\s+([^;]+);", txt)
    if m:
        v = m.group(1).strip()
        val = tuple(map(float, v.strip("()").split())) if v.startswith("(") else float(v)
        return [val] * (ncells or 1)
    m = re.search(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", txt)
    if not m:
        raise ValueError(f"{path}: no internalField")
    n = int(m.group(2))
    body = txt[m.end():]
    if m.group(1) == "scalar":
        vals = body.split(None, n)[:n]
        return [float(x) for x in vals]
    vecs = re.findall(r"\(([^()]*)\)", body)[:n]
    return [tuple(map(float, v.split())) for v in vecs]


def solid_volume_balance(time_dir, ncells, vcell, v_particles, floor=None):
    """(signed relative gap, cells at the floor) between the solid volume
    the fluid sees in a written time (sum of (1 - eps) V over cells of equal
    volume vcell) and the particles' volume: the gap is positive when the
    fluid sees more solid; cells counted at eps <= floor (0 without a
    floor). None when the time holds no voidfraction."""
    path = os.path.join(time_dir, "voidfraction")
    if not os.path.isfile(path):
        return None
    eps = read_internal(path, ncells)
    gap = (sum(1 - e for e in eps) * vcell - v_particles) / v_particles
    nfloor = 0 if floor is None else sum(1 for e in eps if e <= floor + 1e-9)
    return gap, nfloor


def solid_volume_gap(time_dir, ncells, vcell, v_particles):
    """|relative gap| of solid_volume_balance; None without voidfraction."""
    b = solid_volume_balance(time_dir, ncells, vcell, v_particles)
    return None if b is None else abs(b[0])


def gravity(case):
    """|g| of a case, from its constant/g (OpenFOAM's uniform value)."""
    path = os.path.join(case, "constant", "g")
    with open(path) as fh:
        m = re.search(r"value\s*\(\s*([^)]*)\)", fh.read())
    if not m:
        raise ValueError("%s: no value (gx gy gz) entry" % path)
    return sum(float(x) ** 2 for x in m.group(1).split()) ** 0.5
