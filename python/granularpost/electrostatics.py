"""Wall-electrostatic scenes C (inclined 45 degrees) and D (vertical
core-annular) of SPEC 7 (issue 20): the run's self-checks and the scene
measures.

Self-checks of a run with wallLambda > 0 or particleCharge > 0 (called by
checkConveying.py; the DEM writes what they read, granularpost.pipecase):

* every particle kept: each full-precision position dump
  (DEM/post/elec.<step>.txt) holds nParticles, the budget's total mass is
  nParticles m at every window;
* the electrostatic force on the group (fix wall/electrostatic's global
  vector, DEM/post/budget_<step>.dat) equals Lambda M g toward the bottom
  wall (constant mode) at every window, or the twowalls law summed over
  the particle positions dumped at the same step (twowalls), to 1e-10 of
  Lambda M g;
* the particles' momentum budget closes with the electrostatic force
  counted: over each budget window of N DEM steps (velocity Verlet)

      P_b - P_a = dt [N <F> - F_b / 2 + F_a / 2],
      F = F_wall + F_el + F_coulomb + F_fluid + M g,

  <F> the mean over the window's steps, to 1e-10 of dt N M g; the same
  budget without F_el is printed beside it (off by about Lambda); the
  particle-particle contact forces sum to zero (they are internal);
* Q* within the continuity bound 1/(1 - phi) (granularpost.continuity).

Scene measures (unit-tested on synthetic data, tests/post/test_electrostatics.py):

* ``zero_crossing``: the gas velocity at which the steady Q* passes zero
  (flow map, scene C), by linear interpolation between the two bracketing
  points, with the uncertainty propagated from their standard errors;
* ``core_annular``: wall-to-core solids fraction ratio (scene D) with its
  standard error from block averages;
* ``steady_time``: when the block-averaged running Q* enters and stays
  within the final mean's band (final mean +- 3 block scatters + 2 SE);
* ``classify_c``: the scene C regimes (moving dunes, eroding dunes with
  backflow at the bottom wall, reversed flow), rules stated at RULES_C;
* ``pressure_profile``: the pressure along the pipe, time-averaged, with
  its fluctuation.

    python3 -m granularpost.electrostatics check CASE
    python3 -m granularpost.electrostatics post [--if-on] CASE   (results/electrostatics.json;
        --if-on: only when wallLambda > 0 or particleCharge > 0)
    python3 -m granularpost.electrostatics refine C_sweep.csv   (points to add: Lambda U)
"""

import glob
import json
import math
import os
import re
import sys

import numpy as np

from . import caseio, continuity, profiles, regime, stats

#: Coulomb constant 1/(4 pi eps0), SI (as liggghts-plugins/src/gf_laws.h)
K_COULOMB = 8.9875517923e9
#: relative tolerance of the force and budget checks
TOL = 1e-10


# ---------------------------------------------------------------------------
# the laws (the same formulas as liggghts-plugins/src/gf_laws.h)
# ---------------------------------------------------------------------------
def twowalls_force(lam, mass, g, dref, lo, hi, y, radius):
    """Signed force along the wall normal (positive toward hi) of walls at
    lo < hi, each pulling like a line charge: Lambda m g dref (1/d_hi -
    1/d_lo), distances clipped at the particle radius. Arrays welcome."""
    d1 = np.maximum(np.asarray(y, float) - lo, radius)
    d2 = np.maximum(hi - np.asarray(y, float), radius)
    return lam * np.asarray(mass, float) * g * dref * (1.0 / d2 - 1.0 / d1)


def coulomb_force(q, r):
    """Q^2 / (4 pi eps0 r^2) (N), like charges repelling."""
    return K_COULOMB * q * q / (r * r)


def force_scales(p):
    """The wall force against the Coulomb force of one particle (N): Lambda
    m g, Q^2/(4 pi eps0 d^2) at contact and at the cut-off."""
    d, rho = float(p["d"]), float(p["rhoP"])
    m = rho * math.pi * d ** 3 / 6
    g = float(p.get("gravity", 9.81))
    q = float(p.get("particleCharge", 0.0))
    rc = float(p.get("chargeCutoff", 4 * d))
    out = {"weight": m * g, "wall": float(p.get("wallLambda", 0.0)) * m * g,
           "coulomb_contact": coulomb_force(q, d), "coulomb_cutoff": coulomb_force(q, rc),
           "cutoff": rc}
    out["coulomb_over_weight"] = out["coulomb_contact"] / out["weight"]
    return out


# ---------------------------------------------------------------------------
# reading the run's budget and position dumps
# ---------------------------------------------------------------------------
COLUMNS = ("step", "mass", "Px", "Py", "Ftot_x", "Ftot_y", "Fwall_x", "Fwall_y",
           "Fel_x", "Fel_y", "Fcoul_x", "Fcoul_y", "Fc_x", "Fc_y",
           "aFtot_x", "aFtot_y", "aFwall_x", "aFwall_y", "aFel_x", "aFel_y",
           "aFcoul_x", "aFcoul_y", "aFc_x", "aFc_y")


def read_budget(case):
    """(rows: dict of arrays by COLUMNS, segment start steps). The files of
    the segments of a resumed run are merged: a later segment's lines
    replace the earlier one's from its start step on."""
    files = glob.glob(os.path.join(case, "DEM", "post", "budget_*.dat"))
    segs = sorted((int(re.findall(r"budget_(\d+)\.dat$", f)[0]), f) for f in files)
    if not segs:
        return None, []
    byrow = {}
    for start, f in segs:
        for k in [k for k in byrow if k > start]:
            del byrow[k]
        for line in open(f):
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            if len(v) != len(COLUMNS):
                continue  # a line cut short by a kill
            byrow[int(v[0])] = v
    steps = sorted(byrow)
    a = np.array([byrow[s] for s in steps], float).reshape(-1, len(COLUMNS))
    return {c: a[:, i] for i, c in enumerate(COLUMNS)}, [s for s, _ in segs]


def position_dumps(case):
    """{step: path} of the full-precision position dumps."""
    out = {}
    for f in glob.glob(os.path.join(case, "DEM", "post", "elec.*.txt")):
        out[int(re.findall(r"elec\.(\d+)\.txt$", f)[0])] = f
    return out


def read_positions(path):
    """id, x, y, vx, vy, radius, mass columns of a position dump."""
    fr = caseio.read_dump(path)[-1]
    return {c: fr.col(c) for c in ("id", "x", "y", "vx", "vy", "radius", "mass")}


# ---------------------------------------------------------------------------
# the self-checks
# ---------------------------------------------------------------------------
def budget_windows(b, dt, n_window, g, skip_steps=()):
    """Per window a -> b (consecutive rows N steps apart, a not a segment
    start or the settling's end): relative residuals of the Verlet identity
    with the total force, of the budget of the parts with and without the
    electrostatic force, and the contact forces' sum; each relative to dt N
    M g. Returns a dict of arrays."""
    step = b["step"]
    ok = np.diff(step) == n_window
    ia = np.nonzero(ok)[0]
    skip = set(int(x) for x in skip_steps)
    ia = np.array([i for i in ia if int(step[i]) not in skip], int)
    ib = ia + 1
    M = b["mass"]
    gm = math.hypot(g[0], g[1])
    out = {"step": step[ib]}
    res = {}
    for k, gk in (("x", g[0]), ("y", g[1])):
        def J(names):
            # the impulse of the named forces plus gravity over each window
            now = sum(b["%s_%s" % (n, k)] for n in names) + M * gk
            avg = sum(b["a%s_%s" % (n, k)] for n in names) + M * gk
            return dt * (n_window * avg[ib] - 0.5 * now[ib] + 0.5 * now[ia])
        dP = b["P" + k][ib] - b["P" + k][ia]
        jt = dt * (n_window * b["aFtot_" + k][ib] - 0.5 * b["Ftot_" + k][ib]
                   + 0.5 * b["Ftot_" + k][ia])
        parts = ("Fwall", "Fel", "Fcoul", "Fc")
        jp = J(parts)
        jn = J(("Fwall", "Fcoul", "Fc"))
        scale = dt * n_window * M[ib] * gm
        res["verlet_" + k] = np.abs(dP - jt) / scale
        res["budget_" + k] = np.abs(dP - jp) / scale
        res["no_el_" + k] = np.abs(dP - jn) / scale
        contact = b["Ftot_" + k] - (b["Fwall_" + k] + b["Fel_" + k] + b["Fcoul_" + k]
                                    + b["Fc_" + k] + M * gk)
        res["contacts_" + k] = np.abs(contact[ib]) / (M[ib] * gm)
    out.update(res)
    return out


def check_case(case, log=print):
    """The electrostatic self-checks of a conveying run (see the module's
    doc). Returns 0 (pass) or 1 and prints a line per check."""
    from . import foamio, pipecase
    par = foamio.read_params(os.path.join(case, "system", "parameters"))
    if not pipecase.electrostatics_on(par):
        return 0
    tag = "checkElectrostatic"
    lam = float(par.get("wallLambda", 0.0))
    mode = par.get("wallLambdaMode", "constant")
    n = int(par["nParticles"])
    d, rho = float(par["d"]), float(par["rhoP"])
    m1 = rho * math.pi * d ** 3 / 6
    gvec = pipecase.gravity(par)
    gmag = float(par.get("gravity", 9.81))
    dt, n_settle, n_win, _ = pipecase.dem_windows(par)
    ok = True
    b, seg_starts = read_budget(case)
    if b is None or len(b["step"]) < 3:
        log("%s: no momentum budget lines (DEM/post/budget_*.dat; a run made before the "
            "electrostatic checks existed: ./Allrun -fresh runs it again with them)" % tag)
        return 1
    gas = b["step"] > n_settle
    # every particle kept: the total mass and each position dump
    M = b["mass"]
    dm = float(np.max(np.abs(M / (n * m1) - 1.0)))
    dumps = position_dumps(case)
    counts = {s: len(read_positions(f)["id"]) for s, f in sorted(dumps.items())}
    lost = {s: c for s, c in counts.items() if c != n}
    kept = dm < 1e-12 and not lost and counts
    log("%s: particles kept: %d position dumps, all holding %d (%s); total mass %s n m to %.1e"
        % (tag, len(counts), n, "yes" if not lost else "NO: %s" % lost,
           "=" if dm < 1e-12 else "!=", dm))
    ok &= bool(kept)
    # the electrostatic force on the group
    if lam > 0:
        scale = lam * M * gmag
        if mode == "constant":
            err = np.maximum(np.abs(b["Fel_x"]), np.abs(b["Fel_y"] + scale)) / scale
            worst = float(np.max(err))
            log("%s: wall force on the group = -Lambda M g along y (constant mode, Lambda %g, "
                "M g %.6g N): worst relative error %.2e over %d windows (target %g)"
                % (tag, lam, float(M[0] * gmag), worst, len(err), TOL))
            ok &= worst < TOL
        else:
            W = float(par["pipeWidth"])
            dref = float(par.get("wallDref", W / 4))
            idx = {int(s): i for i, s in enumerate(b["step"])}
            errs = []
            for s, f in sorted(dumps.items()):
                if s not in idx:
                    continue
                pos = read_positions(f)
                law = float(np.sum(twowalls_force(lam, pos["mass"], gmag, dref, 0.0, W,
                                                  pos["y"], pos["radius"])))
                i = idx[s]
                errs.append(max(abs(b["Fel_y"][i] - law), abs(b["Fel_x"][i])) / scale[i])
            worst = max(errs) if errs else float("nan")
            log("%s: wall force on the group = twowalls law summed over the %d dumped position "
                "sets (Lambda %g, dref %g m): worst relative error %.2e of Lambda M g (target %g)"
                % (tag, len(errs), lam, dref, worst, TOL))
            ok &= bool(errs) and worst < TOL
    fs = force_scales(par)
    if float(par.get("particleCharge", 0.0)) > 0:
        log("%s: one particle: wall force Lambda m g = %.3e N (weight %.3e N); Coulomb "
            "Q^2/(4 pi eps0 r^2) at contact r = d %.3e N (%.3g weights), at the cut-off %.4g m "
            "%.3e N; the Coulomb forces on the group sum to %.2e N (internal)"
            % (tag, fs["wall"], fs["weight"], fs["coulomb_contact"],
               fs["coulomb_over_weight"], fs["cutoff"], fs["coulomb_cutoff"],
               float(np.max(np.hypot(b["Fcoul_x"], b["Fcoul_y"])))))
    # the momentum budget of the particles
    skip = set(seg_starts) | {n_settle}
    w = budget_windows({k: v[gas | (b["step"] == n_settle)] for k, v in b.items()}, dt, n_win,
                       gvec, skip_steps=skip)
    if len(w["step"]) == 0:
        log("%s: no complete budget window in the gas flow" % tag)
        return 1
    worst = {k: float(np.max(w[k + "_x"].tolist() + w[k + "_y"].tolist()))
             for k in ("verlet", "budget", "no_el", "contacts")}
    log("%s: particle momentum budget over %d windows of %d DEM steps (dP = dt sum of wall, "
        "electrostatic, Coulomb, fluid and gravity forces): worst residual %.2e of dt N M g "
        "(target %g); without the electrostatic force %.3g; the total force alone (Verlet) "
        "%.2e; contact forces sum to %.1e M g" % (tag, len(w["step"]), n_win, worst["budget"],
                                                  TOL, worst["no_el"], worst["verlet"],
                                                  worst["contacts"]))
    ok &= worst["budget"] < TOL and worst["verlet"] < TOL
    # Q* within the continuity bound
    frames = caseio.load_frames(case, dt=caseio.read_dt(case))
    geom = caseio.Geometry(caseio.case_parameters(case))
    if frames:
        geom.set_box(frames[0].box)
    ser = profiles.flow_rate_series(frames, geom, float(par["Ugas"]))
    cs = continuity.series(frames, geom, ser["Qstar"], ser["Ugas"])
    c = continuity.check(cs, t_start=float(par["settleTime"]))
    log("%s: Q* = %.4g (mean of %d frames of gas flow) %s the continuity bound 1/(1 - phi) = "
        "%.4g (phi %.4g)" % (tag, c["Qstar"], c["frames"], "above" if c["above"] else "within",
                             c["bound"], c["phi"]))
    ok &= not c["above"] and math.isfinite(c["Qstar"])
    return 0 if ok else 1


# ---------------------------------------------------------------------------
# scene measures
# ---------------------------------------------------------------------------
def zero_crossing(u, q, se):
    """Minimum gas velocity for net forward solids flow from steady Q*(U).

    The points are sorted by U; the crossing is the last sign change from
    Q* <= 0 to Q* > 0 (every faster point forward), by linear interpolation
    between the bracketing points (u1, q1 <= 0) and (u2, q2 > 0):

        u0 = u1 - q1 (u2 - u1) / (q2 - q1)
        s(u0)^2 = (u2 - u1)^2 (q2^2 s1^2 + q1^2 s2^2) / (q2 - q1)^4

    (first-order propagation of the two standard errors; U exact). Returns
    a dict: u0, se, bracket, status 'crossing', 'forward everywhere'
    (u0 below the lowest U: 'upper' is that U), 'backward everywhere' (above
    the highest: 'lower'); 'other_crossings' lists further sign changes
    (a non-monotonic Q*); 'significant' whether both bracketing points are
    2 SE away from 0."""
    u = np.asarray(u, float)
    q = np.asarray(q, float)
    se = np.asarray(se, float) if se is not None else np.zeros_like(q)
    o = np.argsort(u)
    u, q, se = u[o], q[o], np.nan_to_num(se[o])
    if len(u) == 0:
        return {"status": "no points"}
    fwd = q > 0
    if fwd.all():
        return {"status": "forward everywhere", "u0": None, "se": None, "upper": float(u[0])}
    if not fwd.any():
        return {"status": "backward everywhere", "u0": None, "se": None, "lower": float(u[-1])}
    changes = [i for i in range(len(u) - 1) if fwd[i] != fwd[i + 1]]
    ups = [i for i in changes if not fwd[i] and fwd[i + 1]]
    if not ups or not fwd[ups[-1] + 1:].all():
        # the fastest point is backward: no forward region at the top
        return {"status": "backward at the highest U", "u0": None, "se": None,
                "lower": float(u[-1]),
                "other_crossings": [float(u[i]) for i in changes]}
    i = ups[-1]
    u1, u2, q1, q2, s1, s2 = u[i], u[i + 1], q[i], q[i + 1], se[i], se[i + 1]
    dq = q2 - q1
    u0 = u1 - q1 * (u2 - u1) / dq
    var = (u2 - u1) ** 2 * (q2 ** 2 * s1 ** 2 + q1 ** 2 * s2 ** 2) / dq ** 4
    return {"status": "crossing", "u0": float(u0), "se": float(math.sqrt(var)),
            "bracket": [float(u1), float(u2)], "q_bracket": [float(q1), float(q2)],
            "significant": bool(abs(q1) > 2 * s1 and abs(q2) > 2 * s2),
            "other_crossings": [float(u[k]) for k in changes if k != i]}


def band_fractions(frame, geom, bands):
    """Solid volume fraction in each band (lo, hi) across the pipe (m from
    the lower wall), exact sphere slices, band volume L (hi - lo) d."""
    xt = frame.pos[:, geom.trans] - geom.lo
    r = frame.radius
    out = []
    for lo, hi in bands:
        v = profiles.sphere_slice_volume(xt, r, lo, hi)
        out.append(float(np.sum(v)) / (geom.L * (hi - lo) * geom.d))
    return out


#: scene D bands, as fractions of the pipe width: the two wall bands (each
#: within W/5 of a wall) and the core band (the central fifth)
WALL_BAND = 0.2
CORE_BAND = (0.4, 0.6)


def core_annular(frames, geom, wall_band=WALL_BAND, core_band=CORE_BAND, n_blocks=10):
    """Wall-to-core solids fraction ratio R = phi_wall / phi_core, phi_wall
    the fraction in the two wall bands together (0..wW and (1-w)W..W),
    phi_core in the core band; both averaged over the frames, R their
    ratio. Standard error from block averages: the frames cut into
    n_blocks consecutive blocks, R of each block, SE = std(R_b)/sqrt(nb).
    R > 1: solids at the walls (core-annular); 1 uniform; < 1 solids in
    the core. Returns a dict."""
    W = geom.W
    bands = [(0.0, wall_band * W), ((1 - wall_band) * W, W),
             (core_band[0] * W, core_band[1] * W)]
    ph = np.array([band_fractions(f, geom, bands) for f in frames])
    if len(ph) == 0:
        raise ValueError("no frames")
    wall = 0.5 * (ph[:, 0] + ph[:, 1])
    core = ph[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        R = float(np.mean(wall) / np.mean(core)) if np.mean(core) > 0 else float("inf")
    nb = min(n_blocks, len(ph))
    se = float("nan")
    if nb >= 2:
        m = len(ph) // nb
        rb = []
        for k in range(nb):
            sl = slice(len(ph) - (nb - k) * m, len(ph) - (nb - k - 1) * m)
            c = np.mean(core[sl])
            rb.append(np.mean(wall[sl]) / c if c > 0 else np.inf)
        rb = np.array(rb)
        se = float(np.std(rb, ddof=1) / math.sqrt(nb)) if np.all(np.isfinite(rb)) else float("inf")
    return {"ratio": R, "se": se, "phi_wall": float(np.mean(wall)),
            "phi_core": float(np.mean(core)), "n_frames": len(ph), "n_blocks": nb,
            "definition": "R = phi(wall bands 0..%gW and %g..1W) / phi(core %g..%gW), exact "
                          "sphere slices, time-averaged; SE from %d block ratios"
                          % (wall_band, 1 - wall_band, core_band[0], core_band[1], nb)}


def steady_time(t, y, window=0.5, final_fraction=0.5, z=3.0):
    """Steady-state time (the stated rule): the series is cut into
    consecutive blocks of ``window`` seconds from its first sample; B_j the
    block means. The final mean m and its standard error s are those of the
    blocks in the last final_fraction of the series (s = std(B)/sqrt(n)),
    sigma_B the scatter of those blocks' means (std). t_ss is the start of
    the first block from which every later block mean lies within
    m +- (z sigma_B + 2 s), z = 3: the running (block-averaged) Q* has
    entered the final mean's band and stays in it. The scatter term makes
    the band as wide as the blocks' own noise (a band of 2 SE of the final
    mean alone is left by a noisy block now and then, however steady the
    flow). NaN when the final part drifts: the means of its two halves
    differ by more than 3 of their combined standard errors (then no final
    mean exists to settle to). Returns (t_ss, dict)."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if len(t) < 4:
        return float("nan"), {"reason": "fewer than 4 samples"}
    j = np.floor((t - t[0]) / window + 1e-9).astype(int)
    nb = int(j.max()) + 1
    B = np.array([np.mean(y[j == k]) if np.any(j == k) else np.nan for k in range(nb)])
    keep = np.isfinite(B)
    starts = t[0] + window * np.arange(nb)
    B, starts = B[keep], starts[keep]
    tail = B[int(len(B) * (1 - final_fraction)):]
    if len(tail) < 2:
        return float("nan"), {"reason": "fewer than 2 blocks in the final part"}
    m = float(np.mean(tail))
    sig = float(np.std(tail, ddof=1))
    s = sig / math.sqrt(len(tail))
    half = z * sig + 2 * s
    h1, h2 = tail[:len(tail) // 2], tail[len(tail) // 2:]
    drift = False
    if len(h1) >= 2 and len(h2) >= 2:
        se12 = math.sqrt(np.var(h1, ddof=1) / len(h1) + np.var(h2, ddof=1) / len(h2))
        drift = abs(np.mean(h2) - np.mean(h1)) > 3 * se12
    inside = np.abs(B - m) <= half + 1e-12 * max(1.0, abs(m))
    info = {"mean": m, "se": s, "block_scatter": sig, "band": half, "window": window,
            "n_blocks": int(len(B)),
            "rule": "blocks of %g s: from the first block after which every block mean lies "
                    "within the final mean +- (%g x block scatter + 2 SE)" % (window, z)}
    info["drift"] = bool(drift)
    if drift or not inside[-1]:
        return float("nan"), info
    out = np.nonzero(~inside)[0]
    k = 0 if len(out) == 0 else out[-1] + 1
    return float(starts[k]), info


#: scene C regime rules (RULES_C): thresholds stated, not fitted to a map
RULES_C = {
    "reversed_se": 2.0,          # reversed flow: Q* + 2 SE < 0 (net backward, significant)
    "bottom_band": 0.25,         # the bottom band: y < W/4 (the charged wall's side)
    "backflow_share": 0.2,       # eroding dunes: >= 20 % of the bottom band's mass moves back
    "dune_cv_excess": regime.THRESHOLDS["dune_cv_excess"],  # dunes: axial non-uniformity
}


def frame_backflow(frame, geom, band=RULES_C["bottom_band"]):
    """Mass share of the particles in the bottom band (y < band W) whose
    axial velocity is negative, and that band's mean axial velocity."""
    xt = frame.pos[:, geom.trans] - geom.lo
    va = frame.vel[:, geom.axis]
    m = frame.mass(geom.rho_p)
    sel = xt < band * geom.W
    if not sel.any():
        return 0.0, float("nan")
    mb = m[sel]
    return float(np.sum(mb[va[sel] < 0]) / np.sum(mb)), float(np.sum(mb * va[sel]) / np.sum(mb))


def classify_c(frames, geom, qstar, qstar_se, rules=None):
    """Scene C regime of a run from its developed-flow frames and steady Q*:

    1. reversed flow: Q* + 2 SE < 0 (the net solids flow runs down the
       pipe, significantly);
    2. eroding dunes with backflow at the bottom wall: not reversed, and on
       average >= 20 % of the bottom band's mass (y < W/4) moves backward;
    3. moving dunes: not reversed, less backflow than that, and the solids
       non-uniform along the pipe (the horizontal classifier's dune test,
       axial_cv_excess >= 0.3);
    4. otherwise the horizontal rule set's label (homogeneous, stratified,
       slug; granularpost.regime).

    Returns a dict with the label, the rule that decided and the averaged
    metrics."""
    r = dict(RULES_C, **(rules or {}))
    if not frames:
        raise ValueError("no frames to classify")
    back = np.array([frame_backflow(f, geom, r["bottom_band"]) for f in frames])
    base = regime.classify(frames, geom)
    cv = base["averaged_metrics"]["axial_cv_excess"]
    share = float(np.mean(back[:, 0]))
    vb = float(np.nanmean(back[:, 1])) if np.isfinite(back[:, 1]).any() else float("nan")
    se = qstar_se if qstar_se is not None and math.isfinite(qstar_se) else 0.0
    if qstar + r["reversed_se"] * se < 0:
        label, rule = "reversed flow", "Q* + %g SE < 0" % r["reversed_se"]
    elif share >= r["backflow_share"]:
        label, rule = ("eroding dunes", "bottom-band backflow share %.2f >= %g"
                       % (share, r["backflow_share"]))
    elif cv >= r["dune_cv_excess"]:
        label, rule = "moving dunes", "axial_cv_excess %.2f >= %g" % (cv, r["dune_cv_excess"])
    else:
        label, rule = base["regime"], "horizontal rule set (%s)" % base["rule"]
    return {"regime": label, "rule": rule, "backflow_share": share, "bottom_velocity": vb,
            "axial_cv_excess": cv, "Qstar": qstar, "Qstar_se": qstar_se, "rules": r,
            "horizontal_label": base["regime"], "n_frames": len(frames)}


def pressure_profile(case, geom, t_start, rho):
    """Pressure along the pipe: mean over the writes from t_start and its
    fluctuation (standard deviation over those writes); the fieldAverage
    mean and rms over every fluid step (from pAverageFrom) where the case
    has them. The every-step figures are the ones to quote: single writes
    can catch a pressure pulse (a short run at 3 m/s, Lambda 1 had one of
    -50 kPa at one write, against a 41 Pa every-step mean at the inlet)."""
    pr = profiles.pressure_along_pipe(case, geom, rho=rho, tmin=t_start)
    sel = pr["times"] >= t_start - 1e-12
    P = pr["p"][sel] if sel.any() else pr["p"]
    return {"x": pr["x"], "p_mean": P.mean(axis=0),
            "p_std": P.std(axis=0, ddof=1) if len(P) > 1 else np.zeros(P.shape[1]),
            "n_writes": int(len(P)), "p_step_mean": pr["p_step_mean"],
            "p_step_rms": pr["p_step_rms"]}


def coupled_cpu(case):
    """CPU s of the coupled loop (all ranks) from the solver log's last
    'Coupling timing' report (the latest segment's log: the coupling
    carries the run's totals across restarts), or None."""
    cpu = None
    f = os.path.join(case, "log.voidFractionPimpleFoam")   # the latest segment's
    if os.path.exists(f):
        with open(f, errors="replace") as fh:
            for line in fh:
                m = re.search(r"Coupling timing .*cpu \(all ranks\) ([0-9.eE+-]+) s", line)
                if m:
                    cpu = float(m.group(1))
    return cpu


def post_case(case, outdir=None, log=print):
    """The scene measures of one run into results/electrostatics.json (and
    .csv profiles): Q*(t) and its steady value (results/steady_state.json of
    the suite's post-processing when present), steady-state time by the
    block rule, profiles across the pipe (solids fraction, axial velocity
    over the gas velocity), pressure along the pipe, the scene C regime and
    the scene D core-annular ratio."""
    from . import pipeline
    c = pipeline.Case(case)
    out = c.outdir(outdir)
    p = c.params
    ugas = float(p["Ugas"])
    t0 = float(p.get("settleTime", 0.0))
    ser = profiles.flow_rate_series(c.frames, c.geom, ugas)
    gas = ser["time"] >= t0 - 1e-12
    st = stats.steady_state(ser["time"], ser["Q"], t_start=t0)
    i0 = st.get("index") if st.get("index") is not None else int(np.argmax(gas))
    qs = ser["Qstar"][i0:]
    qm, qse, _ = stats.batch_means_se(qs, st.get("n_batches", 20))
    tss, tinfo = steady_time(ser["time"][gas] - t0, ser["Qstar"][gas])
    dev = c.frames_after(float(ser["time"][i0]))
    prof = profiles.concentration_profile(dev, c.geom)
    res = {"Qstar": qm, "Qstar_se": qse, "steady_ok": bool(st.get("ok")),
           "t_steady_mser": st.get("t_steady", float("nan")) - t0,
           "t_steady_band": tss, "t_steady_band_rule": tinfo,
           "profile": {"xi": prof["xi"], "phi": prof["phi"], "phi_se": prof["phi_se"],
                       "vaxial_over_Ugas": prof["vaxial"] / ugas},
           "force_scales": force_scales(p),
           "wallLambda": float(p.get("wallLambda", 0.0)),
           "wallLambdaMode": p.get("wallLambdaMode", "constant"),
           "Ugas": ugas, "inclination": float(p["inclination"]),
           "coupled_cpu": coupled_cpu(case)}
    if c.geom.horizontal:
        # at most 200 frames, evenly spaced, for the cluster metrics (as the
        # suite's regime step, which takes 100)
        res["regime_c"] = classify_c(c.frames_after(float(ser["time"][i0]), max_frames=200),
                                     c.geom, qm, qse)
    else:
        res["core_annular"] = core_annular(dev, c.geom)
    try:
        # the fluid's clock is the gas time (the DEM's minus settleTime)
        res["pressure"] = pressure_profile(case, c.geom, float(ser["time"][i0]) - t0,
                                           float(p.get("rhoF", 1.205)))
    except (FileNotFoundError, ValueError) as e:
        res["pressure"] = {"error": str(e)}
    pipeline.write_json(os.path.join(out, "electrostatics.json"), res)
    line = "electrostatics: Q* %.4g +/- %.2g, steady from %.3g s of gas (block rule)" % (qm, qse, tss)
    if "regime_c" in res:
        line += ", regime %s (%s)" % (res["regime_c"]["regime"], res["regime_c"]["rule"])
    else:
        ca = res["core_annular"]
        line += ", wall/core solids fraction ratio %.3g +/- %.2g" % (ca["ratio"], ca["se"])
    log(line)
    return res


# ---------------------------------------------------------------------------
# the scene tables: flow map, refinement points, plots
# ---------------------------------------------------------------------------
def _num(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return float("nan")
    return x


def flow_map(rows):
    """Per Lambda (rows: dicts with wallLambda, Ugas, Qstar, Qstar_se, e.g.
    the sweep tables), the minimum gas velocity for net forward solids
    flow (zero_crossing). Returns a list of dicts sorted by Lambda."""
    by = {}
    for r in rows:
        lam, u, q = _num(r.get("wallLambda")), _num(r.get("Ugas")), _num(r.get("Qstar"))
        if math.isfinite(lam) and math.isfinite(u) and math.isfinite(q):
            by.setdefault(lam, []).append((u, q, _num(r.get("Qstar_se"))))
    out = []
    for lam in sorted(by):
        pts = sorted(set(by[lam]))
        z = zero_crossing([p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts])
        z.update(wallLambda=lam, n_points=len(pts))
        out.append(z)
    return out


def refine_points(rows, min_gap=0.5, step=0.1):
    """(Lambda, U) of the points to add where Q* changes sign: the midpoint
    (to step m/s) of each bracket wider than min_gap m/s."""
    out = []
    for z in flow_map(rows):
        if z.get("status") == "crossing":
            u1, u2 = z["bracket"]
            if u2 - u1 > min_gap + 1e-9:
                out.append((z["wallLambda"], round(0.5 * (u1 + u2) / step) * step))
    return out


def flow_map_lines(fm):
    """Markdown table of a flow map."""
    lines = ["| Lambda | points | minimum gas velocity for forward flow (m/s) | SE (m/s) | "
             "bracket (m/s) | note |", "|---|---|---|---|---|---|"]
    for z in fm:
        st = z.get("status")
        if st == "crossing":
            note = "" if z.get("significant") else "a bracketing Q* within 2 SE of 0"
            if z.get("other_crossings"):
                note += "; also sign changes at %s m/s" % ", ".join(
                    "%g" % u for u in z["other_crossings"])
            lines.append("| %g | %d | %.3f | %.3f | %g-%g | %s |" % (
                z["wallLambda"], z["n_points"], z["u0"], z["se"], z["bracket"][0],
                z["bracket"][1], note))
        elif st == "forward everywhere":
            lines.append("| %g | %d | < %g | | | Q* > 0 at every gas velocity run: no sign "
                         "change in the range |" % (z["wallLambda"], z["n_points"], z["upper"]))
        else:
            lines.append("| %g | %d | > %g | | | %s: no sign change to forward flow in the "
                         "range |" % (z["wallLambda"], z["n_points"], z.get("lower", float("nan")),
                                      st))
    return lines


def plot_flow_map(fm, rows, path_map, path_q):
    """The flow map (minimum gas velocity for forward flow against Lambda,
    error bars 1 SE; open triangles the range limits where Q* has no sign
    change) and Q* against the gas velocity, one line per Lambda."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 4))
    for z in fm:
        if z.get("status") == "crossing":
            ax.errorbar([z["wallLambda"]], [z["u0"]], yerr=[z["se"]], fmt="o", color="k",
                        capsize=3)
        elif z.get("status") == "forward everywhere":
            ax.plot([z["wallLambda"]], [z["upper"]], "v", mfc="none", color="k")
        else:
            ax.plot([z["wallLambda"]], [z.get("lower", float("nan"))], "^", mfc="none",
                    color="k")
    ax.set_xlabel("Lambda = f_Ew / (m g)")
    ax.set_ylabel("minimum gas velocity for forward solids flow (m/s)")
    ax.set_title("scene C flow map (open: beyond the range run)")
    fig.tight_layout()
    fig.savefig(path_map, dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    by = {}
    for r in rows:
        lam, u, q = _num(r.get("wallLambda")), _num(r.get("Ugas")), _num(r.get("Qstar"))
        if math.isfinite(lam) and math.isfinite(u) and math.isfinite(q):
            by.setdefault(lam, []).append((u, q, _num(r.get("Qstar_se"))))
    for lam in sorted(by):
        pts = sorted(set(by[lam]))
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                    yerr=[0 if not math.isfinite(p[2]) else p[2] for p in pts], marker="o",
                    capsize=2, label="Lambda %g" % lam)
    ax.axhline(0, color="gray", lw=0.8)
    ax.set_xlabel("gas inlet velocity (m/s)")
    ax.set_ylabel("steady Q* (1 SE bars)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path_q, dpi=120)
    plt.close(fig)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 1 or argv[0] not in ("check", "post", "refine"):
        sys.stderr.write("usage: python3 -m granularpost.electrostatics check|post CASE | "
                         "refine SWEEP.csv\n")
        return 2
    case = argv[1] if len(argv) > 1 else "."
    if argv[0] == "refine":
        from . import csvio
        for lam, u in refine_points(csvio.read_rows(case)):
            print("%g %g" % (lam, u))
        return 0
    if argv[0] == "check":
        return check_case(case)
    if "--if-on" in argv:
        # the conveying Allrun: only runs with wall electrostatics or charges
        from . import foamio, pipecase
        case = [a for a in argv[1:] if a != "--if-on"][0] if len(argv) > 2 else "."
        if not pipecase.electrostatics_on(foamio.read_params(os.path.join(case, "system",
                                                                          "parameters"))):
            return 0
    post_case(case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
