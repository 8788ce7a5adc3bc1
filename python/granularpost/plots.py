"""Plots and tables (matplotlib, Agg backend) and small CSV helpers."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import csvio, stats  # noqa: E402

REGIME_STYLE = {
    "dispersed": ("o", "tab:blue"),
    "plug": ("s", "tab:red"),
    "transition": ("^", "tab:orange"),
    "homogeneous": ("o", "tab:blue"),
    "stratified": ("v", "tab:green"),
    "moving dunes": ("D", "tab:purple"),
    "slug": ("s", "tab:red"),
    "failed": ("x", "black"),
    "unknown": ("x", "gray"),
}


# --------------------------------------------------------------------------
# CSV helpers (granularpost.csvio: the units line, the one name per quantity)
# --------------------------------------------------------------------------
def write_csv(path, columns, rows, header_comment=None, units=None):
    """columns: list of names; rows: iterable of sequences or dicts; every
    column gets its unit on the '# units:' line (units: {column: unit} for
    columns the suite's table does not know). Floats to 8 digits."""
    return csvio.write_csv(path, columns, rows, header_comment=header_comment, units=units)


def read_csv(path):
    """Rows of a CSV (lines starting with # skipped) as dicts with numbers
    converted where possible, the columns under their one names (tables
    with the old names read too)."""
    return csvio.read_csv(path)


# --------------------------------------------------------------------------
# per-case plots
# --------------------------------------------------------------------------
def plot_concentration(prof, path, title=""):
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.errorbar(prof["xi"], prof["phi"], yerr=prof["phi_se"], fmt="o-", ms=3, capsize=2)
    ax.set_xlabel("position across the pipe  x / W")
    ax.set_ylabel("solid volume fraction")
    ax.set_xlim(0, 1)
    ax.set_ylim(bottom=0)
    ax2 = ax.twinx()
    ax2.plot(prof["xi"], prof["phi_norm"], alpha=0)
    ax2.set_ylabel("normalised by the mean")
    lo, hi = ax.get_ylim()
    m = np.mean(prof["phi"])
    if m > 0:
        ax2.set_ylim(lo / m, hi / m)
    ax.set_title(title or "solid concentration profile (%d frames, t = %.3g-%.3g s)"
                 % (prof["n_frames"], prof["t_first"], prof["t_last"]), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_flow_rate(series, steady, path, title=""):
    fig, ax = plt.subplots(figsize=(6, 4))
    t = series["time"]
    ax.plot(t, series["Q"], lw=1, label="Q(t)")
    if steady and steady.get("index") is not None and np.isfinite(steady["mean"]):
        ts = steady["t_steady"]
        ax.axvline(ts, color="k", ls="--", lw=0.8, label="steady from %.3g s" % ts)
        ax.hlines(steady["mean"], ts, t[-1], color="r",
                  label="steady %.4g +/- %.2g kg/s" % (steady["mean"], steady["se"]))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("solid mass flow rate (kg/s)")
    ax2 = ax.twinx()
    qref = series["Qref"]
    if np.all(np.isfinite(qref)) and np.all(qref > 0):
        ax2.plot(t, series["Qstar"], alpha=0)
        lo, hi = ax.get_ylim()
        # Q* = Q / Qref; with constant Qref, rescale the axis exactly
        if np.ptp(qref) < 1e-12 * np.max(qref):
            ax2.set_ylim(lo / qref[0], hi / qref[0])
        ax2.set_ylabel("dimensionless  Q / Q(all at Ugas)")
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title or "solid flow rate", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_pressure(pr, path, title="", max_lines=8):
    fig, ax = plt.subplots(figsize=(6, 4))
    if pr.get("p_step_mean") is not None:
        # every-step average with its rms band; the snapshots fluctuate by
        # far more than the mean drop and would hide it
        ax.plot(pr["x"], pr["p_step_mean"], "k-", lw=2, label="mean over every fluid step")
        if pr.get("p_step_rms") is not None:
            ax.fill_between(pr["x"], pr["p_step_mean"] - pr["p_step_rms"],
                            pr["p_step_mean"] + pr["p_step_rms"], color="0.8",
                            label="+- rms fluctuation")
        ax.plot(pr["x"], pr["p_mean"], "b--", lw=1, label="mean of the written times")
    else:
        times = pr["times"]
        sel = np.unique(np.linspace(0, len(times) - 1, min(max_lines, len(times))).astype(int))
        cmap = plt.get_cmap("viridis")
        for k, i in enumerate(sel):
            ax.plot(pr["x"], pr["p"][i], lw=0.8, color=cmap(k / max(1, len(sel) - 1)),
                    label="t = %g s" % times[i])
        ax.plot(pr["x"], pr["p_mean"], "k-", lw=2, label="time average")
    ax.set_xlabel("axial position (m)")
    ax.set_ylabel("cross-section mean pressure (Pa)")
    ax.legend(fontsize=7)
    ax.set_title(title or "pressure along the pipe", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# --------------------------------------------------------------------------
# sweep plots
# --------------------------------------------------------------------------
def phase_diagram(rows, path, title="", xkey="alpha", ykey="Ugas", annotate="Q"):
    """alpha x gas velocity with one marker per regime; the annotation
    (steady flow rate) carries a dagger where the flow was not found
    steady (steadyOk false)."""
    fig, ax = plt.subplots(figsize=(7.4, 4.5))
    unsteady = False
    seen = set()
    for r in rows:
        reg = str(r.get("regime", "unknown") or "unknown")
        mk, col = REGIME_STYLE.get(reg, ("x", "gray"))
        ax.scatter([r[xkey]], [r[ykey]], marker=mk, c=col, s=70,
                   label=None if reg in seen else reg, edgecolors="k", linewidths=0.5)
        seen.add(reg)
        if annotate and isinstance(r.get(annotate), float) and math.isfinite(r[annotate]):
            flag = str(r.get("steadyOk", "")).lower() in ("false", "0")
            unsteady |= flag
            ax.annotate("%.3g%s" % (r[annotate], " \u2020" if flag else ""), (r[xkey], r[ykey]),
                        textcoords="offset points", xytext=(6, 4), fontsize=6)
    ax.set_xlabel("solid concentration  alpha" if xkey == "alpha" else xkey)
    ax.set_ylabel("gas velocity (m/s)" if ykey == "Ugas" else ykey)
    ax.margins(x=0.08, y=0.08)
    # outside the axes: inside, it hides markers of a full grid
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    if annotate:
        ax.text(1.02, 0.0, "numbers: %s%s" % (
            "steady Q (kg/s)" if annotate == "Q" else annotate,
            "\n\u2020 not steady\nwithin the run" if unsteady else ""),
            transform=ax.transAxes, fontsize=7, va="bottom")
    ax.grid(alpha=0.3)
    ax.set_title(title or "phase diagram", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return sorted(seen)


def hysteresis_plot(paths, path, title="", plateaus=None):
    """paths: dict name -> (t, Q, U(t) array).  Top: Q versus time for each
    path with the gas velocity on a second axis.  Bottom: plateau means of Q
    versus gas velocity per path (the hysteresis loop), when plateaus
    (t_begin, t_end, U, path) are given."""
    nrow = 2 if plateaus else 1
    fig, axs = plt.subplots(nrow, 1, figsize=(7, 4 * nrow), squeeze=False)
    ax = axs[0, 0]
    ax2 = ax.twinx()
    colors = {"up": "tab:red", "down": "tab:blue"}
    for name, (t, q, u) in paths.items():
        c = colors.get(name, None)
        ax.plot(t, q, lw=1, color=c, label="Q, %s path" % name)
        ax2.step(t, u, where="post", lw=1, ls="--", color=c, alpha=0.7,
                 label="Ugas, %s path" % name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("solid mass flow rate Q (kg/s)")
    ax2.set_ylabel("gas velocity Ugas (m/s)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="best")
    ax.set_title(title or "hysteresis", fontsize=9)
    table = []
    if plateaus:
        bx = axs[1, 0]
        sels = {}
        for name, (t, q, u) in paths.items():
            for a, b, U, pth in plateaus:
                if pth != name:
                    continue
                # skip the first 30 % of each plateau (adjustment)
                a2 = a + 0.3 * (min(b, t[-1]) - a)
                sel = (t >= a2) & (t < b)
                if sel.sum() >= 2:
                    sels.setdefault(name, []).append((U, sel))
        # a plateau of 0.7 s holds a few autocorrelation times only: tau is
        # estimated once from the residuals about every plateau's mean, and
        # each SE is sd sqrt(tau / n) (the naive sd / sqrt(n) was low by
        # sqrt(tau))
        res = [paths[n][1][sel] - np.mean(paths[n][1][sel]) for n in sels for _, sel in sels[n]]
        tau = stats.integrated_autocorr_time(np.concatenate(res)) if res else 1.0
        for name, (t, q, u) in paths.items():
            us, qs, es = [], [], []
            for U, sel in sels.get(name, []):
                us.append(U)
                qs.append(float(np.mean(q[sel])))
                es.append(float(np.std(q[sel], ddof=1) * math.sqrt(tau / sel.sum())))
                table.append((name, U, qs[-1], es[-1], int(sel.sum()), tau))
            if us:
                bx.errorbar(us, qs, yerr=es, fmt="o-", color=colors.get(name), label=name)
        bx.set_xlabel("gas velocity Ugas (m/s)")
        bx.set_ylabel("plateau mean Q (kg/s)")
        bx.legend(fontsize=8)
        bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return table


def sensitivity_table(rows, param, csv_path, md_path, png_path=None,
                      qkey="Q", sekey="Q_se", units=None):
    """Q +- SE, Qstar and the regime versus param (rows with the one names
    of granularpost.csvio); units: {column: unit} for param when the
    suite's table does not know it."""
    rows = sorted([r for r in rows if param in r], key=lambda r: r[param])
    cols = [param, qkey, sekey, "Qstar", "regime", "status", "case"]
    write_csv(csv_path, cols, rows, units=units)
    unit = csvio.unit_of(param, units)
    plabel = param if unit in (None, "-") else "%s (%s)" % (param, unit)
    lines = ["| %s | Q (kg/s) | Qstar | regime |" % plabel,
             "|---:|---:|---:|:---|"]
    for r in rows:
        q, se = r.get(qkey), r.get(sekey)
        qs = r.get("Qstar", "")
        if isinstance(q, float) and math.isfinite(q):
            qtxt = "%.4g ± %.2g" % (q, se if isinstance(se, float) else float("nan"))
        else:
            qtxt = "n/a"
        qstxt = ("%.3g" % qs) if isinstance(qs, float) and math.isfinite(qs) else "n/a"
        lines.append("| %g | %s | %s | %s |" % (r[param], qtxt, qstxt, r.get("regime", "")))
    with open(md_path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    if png_path:
        fig, ax = plt.subplots(figsize=(5, 4))
        x = [r[param] for r in rows if isinstance(r.get(qkey), float)]
        y = [r[qkey] for r in rows if isinstance(r.get(qkey), float)]
        e = [r.get(sekey, 0.0) if isinstance(r.get(sekey), float) else 0.0
             for r in rows if isinstance(r.get(qkey), float)]
        ax.errorbar(x, y, yerr=e, fmt="o-", capsize=3)
        for r in rows:
            if isinstance(r.get(qkey), float):
                ax.annotate(str(r.get("regime", "")), (r[param], r[qkey]), fontsize=7,
                            textcoords="offset points", xytext=(4, 4))
        ax.set_xlabel(plabel)
        ax.set_ylabel("steady solid flow rate Q (kg/s)")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(png_path, dpi=120)
        plt.close(fig)
    return lines
