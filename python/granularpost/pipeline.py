"""Per-case post-processing steps (shared by the command-line scripts).

Each step reads a case directory and writes its outputs into ``outdir``
(default ``<case>/results``) and returns a summary dict."""

import json
import math
import os

import numpy as np

from . import caseio, continuity, metrics, plots, profiles, regime, series, stats


def _json_default(o):
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(repr(o))


def write_json(path, obj):
    def clean(v):
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in v]
        if isinstance(v, (float, np.floating)) and not math.isfinite(float(v)):
            return None
        return v

    with open(path, "w") as fh:
        json.dump(clean(obj), fh, indent=2, default=_json_default)


class Case(object):
    """A case directory with its parameters, geometry and frames (lazy)."""

    def __init__(self, path, dt=None, params_override=None, stride=1):
        self.path = os.path.abspath(path)
        self.params = caseio.case_parameters(self.path)
        if params_override:
            self.params.update(params_override)
        self.dt = caseio.read_dt(self.path, dt)
        self.stride = stride
        self._frames = None
        self.geom = caseio.Geometry(self.params)

    @property
    def frames(self):
        if self._frames is None:
            self._frames = caseio.load_frames(self.path, self.dt, stride=self.stride)
            if not self._frames:
                raise FileNotFoundError("no dumps in %s/DEM/post" % self.path)
            self.geom.set_box(self._frames[0].box)
        return self._frames

    def frames_after(self, t0, max_frames=None):
        fr = [f for f in self.frames if f.time >= t0 - 1e-12]
        if max_frames and len(fr) > max_frames:
            idx = np.unique(np.linspace(0, len(fr) - 1, max_frames).astype(int))
            fr = [fr[i] for i in idx]
        return fr

    def outdir(self, outdir=None):
        d = outdir or os.path.join(self.path, "results")
        os.makedirs(d, exist_ok=True)
        return d


def flow_rate_step(case, outdir=None, ugas=None, method="mser", n_batches=20,
                   t_start=None):
    """Solid flow rate versus time, steady state and its standard error.
    Writes flow_rate.csv, flow_rate.png, steady_state.json."""
    out = case.outdir(outdir)
    if ugas is None:
        ugas = float(case.params.get("Ugas", float("nan")))
    ser = profiles.flow_rate_series(case.frames, case.geom, ugas)
    t0 = float(case.params.get("settleTime", 0.0)) if t_start is None else t_start
    st = stats.steady_state(ser["time"], ser["Q"], t_start=t0, method=method,
                            n_batches=n_batches)
    if st.get("index") is not None:
        qs = ser["Qstar"][st["index"]:]
        if np.all(np.isfinite(qs)):
            m, se, _ = stats.batch_means_se(qs, st.get("n_batches", n_batches))
            st["mean_star"], st["se_star"] = m, se
        else:
            st["mean_star"], st["se_star"] = float("nan"), float("nan")
    st["units"] = "kg/s"
    st["definition"] = "Q = sum_i m_i v_axial,i / L; Q* = Q / (sum_i m_i Ugas / L)"
    plots.write_csv(os.path.join(out, "flow_rate.csv"),
                    ["time", "Q", "Qstar", "Qref", "vmean", "Ugas"],
                    zip(ser["time"], ser["Q"], ser["Qstar"], ser["Qref"], ser["vmean"],
                        ser["Ugas"]),
                    header_comment="solid mass flow rate Q (kg/s) through a cross-section, "
                    "Q* = Q / Qref, Qref = sum m Ugas / L (kg/s), vmean mass-mean axial "
                    "velocity (m/s), Ugas gas inlet velocity (m/s)")
    plots.plot_flow_rate(ser, st, os.path.join(out, "flow_rate.png"),
                         title="%s: solid flow rate" % os.path.basename(case.path))
    write_json(os.path.join(out, "steady_state.json"), st)
    return ser, st


def continuity_step(case, ser, st, outdir=None, t_start=None):
    """The continuity bound (granularpost.continuity): the mean Q* against
    1/(1 - phi), every frame's Q*(t) against 1 + s0(t)/U. Writes
    continuity.csv; returns the check's dict."""
    out = case.outdir(outdir)
    t0 = float(case.params.get("settleTime", 0.0)) if t_start is None else t_start
    cs = continuity.series(case.frames, case.geom, ser["Qstar"], ser["Ugas"])
    c = continuity.check(cs, st.get("mean_star"), st.get("se_star"), index=st.get("index"),
                         t_start=t0)
    c["steady"] = bool(st.get("ok")) and st.get("index") is not None
    plots.write_csv(os.path.join(out, "continuity.csv"),
                    ["time", "Qstar", "phi", "QstarBound", "s0", "QstarBoundLocal",
                     "aboveLocal"],
                    zip(cs["time"], cs["Qstar"], cs["phi"], cs["bound"], cs["s0"],
                        cs["bound_local"], cs["above_local"].astype(int)),
                    header_comment="continuity bound (doc/physics.md): QstarBound = 1/(1 - "
                    "phi), phi the solid volume fraction of the pipe; QstarBoundLocal = 1 + "
                    "s0/Ugas, s0 the solids' superficial axial velocity through the periodic "
                    "plane (slab of %g m); aboveLocal = 1 where Qstar > QstarBoundLocal"
                    % cs["h"])
    return c


def concentration_step(case, outdir=None, t_start=None, n_strips=20, split=True):
    out = case.outdir(outdir)
    frames = case.frames
    t0 = t_start if t_start is not None else float(case.params.get("settleTime", 0.0))
    sel = case.frames_after(t0) or frames[-1:]
    prof = profiles.concentration_profile(sel, case.geom, n_strips, split)
    ugas = float(case.params.get("Ugas", float("nan")))
    plots.write_csv(os.path.join(out, "concentration_profile.csv"),
                    ["x", "xi", "phi", "phi_std", "phi_se", "phi_norm", "alpha", "vaxial",
                     "vaxial_over_Ugas"],
                    zip(prof["centre"], prof["xi"], prof["phi"], prof["phi_std"],
                        prof["phi_se"], prof["phi_norm"], prof["alpha"], prof["vaxial"],
                        prof["vaxial"] / ugas),
                    header_comment="solid volume fraction in %d strips parallel to the axis "
                    "(strip volume L*W/n*d), time-averaged over %d frames, t = %g..%g s; "
                    "x from the wall at the lower %s coordinate; phi_norm = phi/mean(phi); "
                    "alpha = phi/0.64; vaxial mass-weighted axial velocity (m/s), "
                    "vaxial_over_Ugas = vaxial / Ugas"
                    % (n_strips, prof["n_frames"], prof["t_first"], prof["t_last"],
                       "xyz"[case.geom.trans]))
    plots.plot_concentration(prof, os.path.join(out, "concentration_profile.png"))
    return prof


def pressure_step(case, outdir=None, t_start=None, rho=None, kinematic=True, field="p",
                  n_bins=None):
    """rho: the fluid density that scales the kinematic pressure (default:
    the case's rhoF)."""
    out = case.outdir(outdir)
    if rho is None:
        rho = float(case.params["rhoF"])
    try:
        case.frames  # sets the geometry from the dump box if there are dumps
    except FileNotFoundError:
        pass
    pr = profiles.pressure_along_pipe(case.path, case.geom, field=field, rho=rho,
                                      kinematic=kinematic, tmin=t_start, n_bins=n_bins)
    step = pr.get("p_step_mean") is not None
    cols = ["x", "p_mean"] + (["p_step_mean", "p_step_rms"] if step else []) + \
        ["p_t%g" % t for t in pr["times"]]
    rows = []
    for k, (x, pm) in enumerate(zip(pr["x"], pr["p_mean"])):
        extra = [pr["p_step_mean"][k], pr["p_step_rms"][k] if pr["p_step_rms"] is not None
                 else float("nan")] if step else []
        rows.append([x, pm] + extra + list(pr["p"][:, k]))
    plots.write_csv(os.path.join(out, "pressure_along_pipe.csv"), cols, rows,
                    header_comment="cross-section mean pressure (Pa) versus axial position "
                    "(m); p_mean averaged over the written times %s%s" % (", ".join(
                        "%g" % t for t in pr["averaged_times"]),
                        "; p_step_mean/p_step_rms: mean and rms fluctuation over every "
                        "fluid step from pAverageFrom (fieldAverage)" if step else ""))
    plots.plot_pressure(pr, os.path.join(out, "pressure_along_pipe.png"))
    return pr


def regime_step(case, outdir=None, t_start=None, max_frames=100, contact_factor=1.05,
                n_axial=20):
    out = case.outdir(outdir)
    t0 = t_start if t_start is not None else float(case.params.get("settleTime", 0.0))
    sel = case.frames_after(t0, max_frames) or case.frames[-1:]
    res = regime.classify(sel, case.geom, n_axial=n_axial, contact_factor=contact_factor)
    res["t_start"] = t0
    write_json(os.path.join(out, "regime.json"), res)
    return res


def format_regime(res):
    lines = ["regime: %s (%s, %s; %d frames)" % (res["regime"], res["orientation"],
                                                 res["rule"], res["n_frames"])]
    lines.append("  label shares: " + ", ".join("%s %.2f" % kv for kv in
                                                res["label_shares"].items()))
    lines.append("  averaged-metrics label: %s" % res["averaged_metrics_label"])
    for k, v in res["averaged_metrics"].items():
        lines.append("  %-20s %12.5g  (std %.3g)" % (k, v, res["metrics_std"][k]))
    return "\n".join(lines)


def postprocess(case_path, outdir=None, dt=None, render=False, rho=None,
                kinematic=True, n_strips=20, method="mser", max_frames=100, render_frames=48,
                log=print):
    """All per-case outputs; returns the summary written to summary.json."""
    case = Case(case_path, dt=dt)
    out = case.outdir(outdir)
    summary = {"case": case.path, "parameters": case.params}
    ser, st = flow_rate_step(case, out, method=method)
    t_dev = st["t_steady"] if math.isfinite(st.get("t_steady", float("nan"))) else \
        float(case.params.get("settleTime", 0.0))
    summary["steady_state"] = {k: st.get(k) for k in ("t_steady", "mean", "se", "mean_star",
                                                      "se_star", "ok", "warning", "n",
                                                      "n_batches", "tau_int")}
    log("flow rate: steady from t = %.4g s, Q = %.5g +/- %.2g kg/s (Q* = %.4g +/- %.2g) %s"
        % (st["t_steady"], st["mean"], st["se"], st.get("mean_star", float("nan")),
           st.get("se_star", float("nan")), st["warning"]))
    summary["continuity"] = continuity_step(case, ser, st, out)
    for line in continuity.lines(summary["continuity"]):
        log(line.strip())
    prof = concentration_step(case, out, t_start=t_dev, n_strips=n_strips)
    summary["concentration"] = {"n_frames": prof["n_frames"], "t_from": prof["t_first"],
                                "phi_mean": float(np.mean(prof["phi"]))}
    log("concentration profile: %d frames from t = %.4g s" % (prof["n_frames"], prof["t_first"]))
    try:
        pr = pressure_step(case, out, t_start=t_dev, rho=rho, kinematic=kinematic)
        # the every-step average when the case has it: the written
        # snapshots alone fluctuate by far more than the drop
        src = "p_step_mean" if pr.get("p_step_mean") is not None else "p_mean"
        dp = float(pr[src][0] - pr[src][-1])
        summary["pressure"] = {"times": len(pr["times"]), "dp_inlet_outlet": dp,
                               "dp_from": "every fluid step" if src == "p_step_mean"
                               else "written times"}
        log("pressure: %d time directories, mean drop %.4g Pa (%s)"
            % (len(pr["times"]), dp, summary["pressure"]["dp_from"]))
    except (FileNotFoundError, ValueError) as e:
        summary["pressure"] = {"skipped": str(e)}
        log("pressure: skipped (%s)" % e)
    res = regime_step(case, out, t_start=t_dev, max_frames=max_frames)
    summary["regime"] = res["regime"]
    summary["regime_metrics"] = res["averaged_metrics"]
    log(format_regime(res))
    if os.path.isdir(os.path.join(case.path, series.VTK_DIR)):
        # ParaView's particle series on the fluid's clock (the Allrun writes
        # it after each solver segment; again here for a case copied or
        # run by hand)
        try:
            s = series.write(case.path, log=log)
            summary["series"] = {"frames": len(s["main"]), "settling": len(s["settling"])}
        except (OSError, ValueError) as e:
            summary["series"] = {"skipped": str(e)}
            log("series: skipped (%s)" % e)
    if render:
        import subprocess
        # the suite's tools (the package sits in <suite>/python/granularpost)
        tools = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
            os.path.abspath(__file__)))), "tutorials", "tools")
        # 48 evenly spaced frames at most: a 10 s run writes the fluid 100
        # times (and its text dumps 1000), a frame costs 1-2 s of software
        # rendering
        rc = subprocess.call(["bash", os.path.join(tools, "render.sh"), case.path,
                              os.path.join(out, "snapshots"), "--max", str(render_frames)])
        summary["render"] = "ok" if rc == 0 else "failed (rc %d)" % rc
        log("snapshots: %s" % summary["render"])
    write_json(os.path.join(out, "summary.json"), summary)
    write_metrics(out, case, summary, prof)
    return summary


def write_metrics(out, case, summary, prof):
    """results/metrics.json: the run's figures with units."""
    ss = summary["steady_state"]
    steady = bool(ss.get("ok")) and ss.get("t_steady") is not None and \
        math.isfinite(float(ss.get("t_steady") or float("nan")))
    m = {
        "Q": metrics.entry(ss.get("mean"), "kg/s", "solid mass flow rate, mean from tSteady "
                           "(Q = sum m v_axial / L)", se=ss.get("se")),
        "Qstar": metrics.entry(ss.get("mean_star"), "-", "Q over the rate if every particle "
                               "moved at the gas inlet velocity", se=ss.get("se_star")),
        "tSteady": metrics.entry(ss.get("t_steady"), "s", "start of the steady state (time "
                                 "since the DEM start, settling included)"),
        "steady": metrics.entry(steady, "-", "a steady state was reached within the run"),
        "regime": metrics.entry(summary.get("regime"), "-", "flow regime (classifier)"),
        "phiProfile": metrics.entry(list(prof["phi"]), "-", "solid volume fraction in strips "
                                    "parallel to the axis, time-averaged from tSteady"),
        "phiMean": metrics.entry(float(np.mean(prof["phi"])), "-", "mean solid volume fraction"),
    }
    c = summary.get("continuity")
    if c:
        m["phiPipe"] = metrics.entry(c["phi"], "-", "mean solid volume fraction of the pipe "
                                     "(solid volume / L W d) over the frames of Qstar's mean")
        m["QstarBound"] = metrics.entry(c["bound"], "-", "continuity bound on Qstar, 1/(1 - "
                                        "phiPipe) (doc/physics.md)")
        m["aboveContinuityBound"] = metrics.entry(c["above"], "-", "Qstar above QstarBound")
        m["framesAboveLocalContinuityBound"] = metrics.entry(
            c["frames_above_local"], "-", "frames (of %d with gas flow) whose Qstar(t) is above "
            "the local bound 1 + s0(t)/Ugas, s0 the solids' flux through the periodic plane"
            % c["frames"])
        m["aboveLocalContinuityBound"] = metrics.entry(c["above_local"], "-", "any frame above "
                                                       "the local continuity bound")
    pr = summary.get("pressure", {})
    if "dp_inlet_outlet" in pr:
        m["dp"] = metrics.entry(pr["dp_inlet_outlet"], "Pa", "pressure drop inlet - outlet (%s)"
                                % pr.get("dp_from", ""))
    metrics.write(out, "conveying", case.path, m)
