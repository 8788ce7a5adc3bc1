"""One machine-readable summary per run: ``results/metrics.json``.

    {"scene": "conveying", "case": "/path", "metrics": {
        "Q": {"value": 0.18, "se": 0.002, "unit": "kg/s",
              "description": "steady solid mass flow rate"}, ...}}

Every figure carries its unit (``-`` for dimensionless) and, where it is a
mean, its standard error. Sweeps and trade studies read runs through
``read`` rather than through scene-specific files.
"""

import json
import math
import os


def _clean(v):
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if hasattr(v, "tolist"):
        return _clean(v.tolist())
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def entry(value, unit, description, se=None):
    e = {"value": value, "unit": unit, "description": description}
    if se is not None:
        e["se"] = se
    return e


def write(outdir, scene, case, metrics):
    """metrics: name -> entry(...). Written atomically."""
    os.makedirs(outdir, exist_ok=True)
    path = os.path.join(outdir, "metrics.json")
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(_clean({"scene": scene, "case": os.path.abspath(case), "metrics": metrics}),
                  fh, indent=2)
    os.replace(tmp, path)
    return path


def path_of(case):
    """results/metrics.json of a case, or of its first run-* directory (the
    validation cases run in run-<point>/)."""
    own = os.path.join(case, "results", "metrics.json")
    if os.path.exists(own):
        return own
    import glob
    runs = sorted(glob.glob(os.path.join(case, "run-*", "results", "metrics.json")))
    if runs:
        return runs[0]
    raise FileNotFoundError("%s: no results/metrics.json (did the run's post-processing run?)"
                            % case)


def read(case):
    """(scene, {name: entry}) of a case's metrics.json."""
    with open(path_of(case)) as fh:
        d = json.load(fh)
    if "metrics" not in d:
        # the flat {name: value} files written before units were recorded
        return None, {k: {"value": v} for k, v in d.items()}
    return d.get("scene"), d["metrics"]


def value(metrics, name, key="value"):
    e = metrics.get(name)
    return None if e is None else e.get(key)
