#!/usr/bin/python3
"""Tables and plots of the wall-electrostatic scenes (SPEC 7 C, D; issue 20)
from the sweeps of runElectrostatics.sh:

    collectElectrostatics.py RUNDIR OUTDIR

RUNDIR holds elecC, elecCrefine, elecCsens, elecCcharge, elecD, elecDdref
(each a sweep with sweep_results.csv, its cases post-processed by
``granularpost.electrostatics post``). OUTDIR gets:

* C_points.csv: every scene C point: Lambda, gas velocity, steady Q and
  Q* with standard errors, scene C regime and the rule that gave it, the
  bottom band's backflow share, steady-state times (block rule and MSER),
  CPU s of the point's coupled loop (its solver log);
* flow_map.csv / flow_map.md / flow_map.png: per Lambda the minimum gas
  velocity for net forward solids flow with its SE (or the range it lies
  beyond), qstar_vs_ugas.png: Q* against the gas velocity, one line per Lambda;
* Csens.md, Ccharge.md: friction and particle-charge sensitivity at 3 m/s,
  Lambda 1 (the wall force against the Coulomb force printed);
* D_points.csv / core_annular.md / core_annular.png: the wall-to-core
  solids fraction ratio with its SE against Lambda (13 and 16 m/s), and
  its dref sensitivity at Lambda 5.

* profiles_<scene>_U<gas>.png: the time-averaged profiles across the
  pipe of the solids fraction and of the axial solids velocity over the gas
  velocity, one line per Lambda (scene C: stages C and Crefine; D: stage D).

Missing stages are skipped with a line saying so.
"""
import json
import math
import os
import sys

from granularpost import csvio, electrostatics as E


def rows_of(rundir, stage, log):
    d = os.path.join(rundir, "elec" + stage)
    path = os.path.join(d, "sweep_results.csv")
    if not os.path.exists(path):
        log("collectElectrostatics: stage %s: no %s (not run yet)" % (stage, path))
        return []
    out = []
    for r in csvio.read_rows(path, canonical=False):
        r = dict(r)
        r["stage"] = stage
        j = os.path.join(d, r.get("case", ""), "results", "electrostatics.json")
        if os.path.exists(j):
            with open(j) as fh:
                r["_e"] = json.load(fh)
        out.append(r)
    return out


def f(v, fmt="%.4g"):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return ""
    return fmt % x if math.isfinite(x) else ""


def cpu_of(r):
    """CPU s of the point's coupled loop (its solver log, via
    electrostatics.json), else ''."""
    v = r.get("_e", {}).get("coupled_cpu")
    return "" if v is None else v


def plot_profiles(rows, scene, out):
    """profiles_<scene>_U<gas>.png for each gas velocity of rows."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    by = {}
    for r in rows:
        pr = r.get("_e", {}).get("profile")
        if pr:
            by.setdefault(f(r.get("Ugas"), "%g"), []).append((float(r["wallLambda"]), pr))
    for u, items in sorted(by.items(), key=lambda kv: float(kv[0])):
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
        for lam, pr in sorted(items, key=lambda x: x[0]):
            a1.plot(pr["xi"], pr["phi"], marker=".", label="Lambda %g" % lam)
            a2.plot(pr["xi"], [float("nan") if v is None else v for v in pr["vaxial_over_Ugas"]],
                    marker=".", label="Lambda %g" % lam)
        a1.set_xlabel("y / W (0: bottom wall)" if scene == "C" else "y / W")
        a1.set_ylabel("solids fraction")
        a2.set_xlabel(a1.get_xlabel())
        a2.set_ylabel("axial solids velocity / gas velocity")
        a2.axhline(0, color="gray", lw=0.8)
        a1.legend(fontsize=7)
        fig.suptitle("scene %s, gas %s m/s: time-averaged profiles across the pipe" % (scene, u))
        fig.tight_layout()
        fig.savefig(os.path.join(out, "profiles_%s_U%s.png" % (scene, u)), dpi=110)
        plt.close(fig)


def main(argv):
    rundir, out = argv[0], argv[1]
    os.makedirs(out, exist_ok=True)
    log = print
    # scene C
    c_rows = rows_of(rundir, "C", log) + rows_of(rundir, "Crefine", log)
    if c_rows:
        cols = ["wallLambda", "Ugas", "Q", "Q_se", "Qstar", "Qstar_se", "regime",
                "regime_rule", "backflow_share", "tSteady_block", "tSteady_mser", "cpu"]
        table = []
        for r in c_rows:
            e = r.get("_e", {})
            rc = e.get("regime_c", {})
            table.append({"wallLambda": r.get("wallLambda"), "Ugas": r.get("Ugas"),
                          "Q": r.get("Q"), "Q_se": r.get("Q_se"), "Qstar": r.get("Qstar"),
                          "Qstar_se": r.get("Qstar_se"), "regime": rc.get("regime", ""),
                          "regime_rule": rc.get("rule", ""),
                          "backflow_share": f(rc.get("backflow_share")),
                          "tSteady_block": f(e.get("t_steady_band")),
                          "tSteady_mser": f(e.get("t_steady_mser")), "cpu": cpu_of(r)})
        table.sort(key=lambda r: (float(r["wallLambda"]), float(r["Ugas"])))
        csvio.write_csv(os.path.join(out, "C_points.csv"), cols, table, strict=False,
                        units={"backflow_share": "-", "tSteady_block": "s", "tSteady_mser": "s",
                               "cpu": "s", "regime_rule": "-", "regime": "-"})
        fm = E.flow_map(table)
        csvio.write_csv(os.path.join(out, "flow_map.csv"),
                        ["wallLambda", "status", "u0", "u0_se", "bracket_lo", "bracket_hi"],
                        [{"wallLambda": z["wallLambda"], "status": z["status"],
                          "u0": z.get("u0", ""), "u0_se": z.get("se", ""),
                          "bracket_lo": (z.get("bracket") or [z.get("upper", z.get("lower", ""))])[0],
                          "bracket_hi": (z.get("bracket") or ["", ""])[-1]} for z in fm],
                        strict=False, units={"status": "-", "u0": "m/s", "u0_se": "m/s",
                                             "bracket_lo": "m/s", "bracket_hi": "m/s"})
        with open(os.path.join(out, "flow_map.md"), "w") as fh:
            fh.write("\n".join(E.flow_map_lines(fm)) + "\n")
        E.plot_flow_map(fm, table, os.path.join(out, "flow_map.png"),
                        os.path.join(out, "qstar_vs_ugas.png"))
        plot_profiles(c_rows, "C", out)
        log("collectElectrostatics: scene C: %d points, flow map of %d Lambda values"
            % (len(table), len(fm)))
    base = [r for r in c_rows if f(r.get("wallLambda")) == "1" and f(r.get("Ugas")) == "3"]
    for stage, key, title in (("Csens", "friction", "friction"),
                              ("Ccharge", "particleCharge", "particle charge (C)")):
        rows = rows_of(rundir, stage, log) + [dict(r, **{key: "0.3" if key == "friction" else "0"})
                                              for r in base]
        if not rows:
            continue
        lines = ["| %s | Q* | SE | regime | wall force Lambda m g (N) | Coulomb at contact (N) "
                 "| Coulomb / weight | steady from (s) |" % title,
                 "|---|---|---|---|---|---|---|---|"]
        for r in sorted(rows, key=lambda r: float(r.get(key) or 0)):
            e = r.get("_e", {})
            fs = e.get("force_scales", {})
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                r.get(key), f(r.get("Qstar")), f(r.get("Qstar_se"), "%.2g"),
                e.get("regime_c", {}).get("regime", ""), f(fs.get("wall"), "%.3e"),
                f(fs.get("coulomb_contact"), "%.3e"), f(fs.get("coulomb_over_weight"), "%.3g"),
                f(e.get("t_steady_band"))))
        with open(os.path.join(out, stage + ".md"), "w") as fh:
            fh.write("\n".join(lines) + "\n")
        log("collectElectrostatics: %s: %d points" % (stage, len(rows)))
    # scene D
    d_rows = rows_of(rundir, "D", log) + rows_of(rundir, "Ddref", log)
    if d_rows:
        table = []
        for r in d_rows:
            ca = r.get("_e", {}).get("core_annular", {})
            table.append({"stage": r["stage"], "wallLambda": r.get("wallLambda"),
                          "Ugas": r.get("Ugas"), "wallDref": r.get("wallDref") or "0.01",
                          "ratio": f(ca.get("ratio")), "ratio_se": f(ca.get("se")),
                          "phi_wall": f(ca.get("phi_wall")), "phi_core": f(ca.get("phi_core")),
                          "Qstar": r.get("Qstar"), "Qstar_se": r.get("Qstar_se"),
                          "cpu": cpu_of(r)})
        csvio.write_csv(os.path.join(out, "D_points.csv"),
                        ["stage", "wallLambda", "Ugas", "wallDref", "ratio", "ratio_se",
                         "phi_wall", "phi_core", "Qstar", "Qstar_se", "cpu"], table, strict=False,
                        units={"stage": "-", "ratio": "-", "ratio_se": "-", "phi_wall": "-",
                               "phi_core": "-", "cpu": "s"})
        lines = ["| stage | Lambda | gas (m/s) | dref (m) | wall/core ratio | SE |",
                 "|---|---|---|---|---|---|"]
        lines += ["| %s | %s | %s | %s | %s | %s |" % (t["stage"], t["wallLambda"], t["Ugas"],
                                                       t["wallDref"], t["ratio"], t["ratio_se"])
                  for t in table]
        with open(os.path.join(out, "core_annular.md"), "w") as fh:
            fh.write("\n".join(lines) + "\n")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 4))
        for u in sorted({t["Ugas"] for t in table if t["stage"] == "D"}, key=float):
            pts = sorted((float(t["wallLambda"]), float(t["ratio"] or "nan"),
                          float(t["ratio_se"] or "nan")) for t in table
                         if t["stage"] == "D" and t["Ugas"] == u)
            ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts],
                        marker="o", capsize=3, label="%s m/s" % u)
        ax.axhline(1, color="gray", lw=0.8)
        ax.set_xlabel("Lambda")
        ax.set_ylabel("wall-to-core solids fraction ratio")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "core_annular.png"), dpi=120)
        plt.close(fig)
        plot_profiles([r for r in d_rows if r["stage"] == "D"], "D", out)
        log("collectElectrostatics: scene D: %d points" % len(table))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.stderr.write("usage: collectElectrostatics.py RUNDIR OUTDIR\n")
        sys.exit(2)
    sys.exit(main(sys.argv[1:]))
