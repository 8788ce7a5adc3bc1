"""The continuity bound on the solids' flow rate of a conveying pipe (SPEC 7;
derivation: doc/physics.md, section "Continuity bound on Q*").

Periodic solids, a gas entering through the inlet with the fixed uniform
velocity U (void fraction 1 on the inlet face, so the inlet gas flux is
U A), both phases incompressible, walls impermeable. The total volume flux
through a section, gas plus solids, is the same at every section:
j(t) = U A + S0(t), S0 the solids' volume flux through the inlet plane (the
periodic plane the particles cross). If the gas outruns the particles on
the pipe average, the mass-mean axial particle velocity v obeys

    local (every frame):   Q*(t) = v(t)/U <= 1 + s0(t)/U,   s0 = S0/A
    global (time mean):    Q*    <= 1/(1 - phi)

phi the mean solid volume fraction of the pipe (solid volume over L W d,
the pseudo-3D slab) and Q* = Q over the rate if every particle moved at U
(= v/U for particles of one density). The global bound is the time mean of
the local one (in a statistically steady state the mean of s0 is phi v).
s0(t) is measured in a slab of thickness h (default L/10) centred on the
periodic plane: s0 = sum_i V_i,slab v_i / (h A), V_i,slab the part of
sphere i inside the slab (exact planar slices).

    python3 -m granularpost.continuity CASE   (prints the check of results/)
"""

import math

import numpy as np

from . import profiles

#: slab around the periodic plane, as a fraction of the pipe length
SLAB_FRACTION = 0.1
ABOVE = "ABOVE CONTINUITY BOUND"


def bound(phi):
    """1/(1 - phi): the largest Q* continuity allows at solid fraction phi."""
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        b = np.where(phi < 1.0, 1.0 / (1.0 - phi), np.inf)
    return float(b) if b.ndim == 0 else b


def _volumes(frame):
    return 4.0 / 3.0 * math.pi * frame.radius ** 3


def solid_fraction(frame, geom):
    """Solid volume fraction of the whole pipe (slab L x W x d)."""
    return float(np.sum(_volumes(frame)) / geom.slab_volume)


def plane_flux(frame, geom, h=None):
    """Solids' superficial axial velocity s0 (m/s) through the periodic
    (inlet/outlet) plane, from the solid volume inside the slab of
    thickness h centred on it: sum V_i,slab v_i / (h W d)."""
    h = geom.L * SLAB_FRACTION if h is None else float(h)
    xa = np.mod(frame.pos[:, geom.axis] - geom.axial_lo, geom.L)
    xw = np.where(xa > 0.5 * geom.L, xa - geom.L, xa)  # about the plane
    r = frame.radius
    vol = profiles.sphere_slice_volume(xw, r, -0.5 * h, 0.5 * h)
    return float(np.sum(vol * frame.vel[:, geom.axis]) / (h * geom.W * geom.d))


def series(frames, geom, qstar, ugas, h=None):
    """Per frame: phi(t), the global bound 1/(1 - phi(t)), s0(t), the local
    bound 1 + s0/U and whether Q*(t) lies above it. qstar, ugas: arrays
    over the frames (profiles.flow_rate_series)."""
    qstar = np.asarray(qstar, dtype=float)
    ugas = np.asarray(ugas, dtype=float)
    phi = np.array([solid_fraction(f, geom) for f in frames])
    s0 = np.array([plane_flux(f, geom, h) for f in frames])
    with np.errstate(divide="ignore", invalid="ignore"):
        local = 1.0 + s0 / ugas
    above = np.isfinite(qstar) & np.isfinite(local) & (qstar > local)
    return {"time": np.array([f.time for f in frames], dtype=float), "Qstar": qstar,
            "phi": phi, "bound": bound(phi), "s0": s0, "bound_local": local,
            "above_local": above,
            "h": geom.L * SLAB_FRACTION if h is None else float(h)}


def check(ser, qstar_mean=None, qstar_se=None, index=None, t_start=None):
    """The run's continuity check (a dict, JSON-ready).

    Global: the mean Q* (qstar_mean, e.g. the steady mean; else the mean of
    the frames from ``index``, or from t_start) against 1/(1 - phi), phi the
    mean pipe fraction over the same frames. Local: every frame from
    t_start (the gas start) against 1 + s0(t)/U."""
    t = ser["time"]
    gas = np.ones(len(t), bool) if t_start is None else t >= t_start - 1e-12
    win = gas.copy()
    if index is not None:
        win[:index] = False
    if not win.any():
        win = gas
    phi = float(np.mean(ser["phi"][win])) if win.any() else float("nan")
    b = bound(phi)
    q = qstar_mean
    if q is None or not math.isfinite(float(q)):
        qs = ser["Qstar"][win]
        q = float(np.mean(qs)) if len(qs) and np.all(np.isfinite(qs)) else float("nan")
    q = float(q)
    above = bool(math.isfinite(q) and q > b)
    se = float(qstar_se) if qstar_se is not None and math.isfinite(float(qstar_se)) else None
    loc = ser["above_local"] & gas
    excess = ser["Qstar"][gas] - ser["bound_local"][gas]
    excess = excess[np.isfinite(excess)]
    out = {
        "definition": "global: Q* <= 1/(1 - phi), phi the mean solid volume fraction of the "
                      "pipe; local: Q*(t) <= 1 + s0(t)/U, s0 the solids' superficial axial "
                      "velocity through the periodic inlet plane (slab of %g m)" % ser["h"],
        "phi": phi, "bound": b, "Qstar": q, "Qstar_se": se, "margin": b - q,
        "margin_se": (b - q) / se if se else None, "above": above,
        "frames": int(np.sum(gas)), "frames_above_local": int(np.sum(loc)),
        "above_local": bool(np.any(loc)),
        "times_above_local": [float(x) for x in t[loc][:10]],
        "max_excess_local": float(np.max(excess)) if len(excess) else None,
        "slab": ser["h"],
    }
    return out


def lines(c):
    """The headline's lines for a check() dict: the bound, and an 'ABOVE
    CONTINUITY BOUND' line for each bound exceeded."""
    out = []
    if not c or c.get("bound") is None:
        return out
    se = c.get("Qstar_se")
    sse = " (%.2g SE)" % abs(c["margin_se"]) if c.get("margin_se") is not None else ""
    if c["above"]:
        out.append("  %s: Q* = %.4g%s > 1/(1 - phi) = %.4g (phi = %.4g, mean solid fraction "
                   "of the pipe), by %.3g%s" % (ABOVE, c["Qstar"], " +/- %.2g" % se if se
                                                else "", c["bound"], c["phi"], -c["margin"], sse))
    else:
        out.append("  continuity bound Q* <= 1/(1 - phi) = %.4g (phi = %.4g): Q* = %.4g is "
                   "below it by %.3g%s" % (c["bound"], c["phi"], c["Qstar"], c["margin"], sse))
    if c["above_local"]:
        out.append("  %s (local, Q*(t) <= 1 + s0(t)/U, s0 the solids' flux through the "
                   "periodic plane): %d of %d frames above, first at t = %s s, largest "
                   "excess %.3g" % (ABOVE, c["frames_above_local"], c["frames"],
                                    ", ".join("%g" % x for x in c["times_above_local"][:3]),
                                    c["max_excess_local"]))
    else:
        ex = c.get("max_excess_local")
        out.append("  local continuity bound Q*(t) <= 1 + s0(t)/U: 0 of %d frames above%s"
                   % (c["frames"], " (closest %.3g below)" % -ex if ex is not None else ""))
    return out


def main(argv=None):
    import sys
    from .headline import read_summary
    argv = sys.argv[1:] if argv is None else argv
    summary, path = read_summary(argv[0] if argv else ".", "no continuity check")
    if summary is None:
        return 1
    c = summary.get("continuity")
    print("\n".join(lines(c)) if c else "  no continuity check in %s" % path)
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main())
