"""Collects the conveying study (runStudy.sh) into a results directory:
the sweep tables, both phase diagrams, the hysteresis plot and plateau
table, the friction and restitution sensitivity tables, a per-run table
(wall time, time to steady state, steady flow rate) and the contact sheets
of a few runs. Stages that have not run are reported and skipped; points
already in OUTDIR's tables and missing from RUNDIR are kept, so a study
can be finished over several run directories.

With --from-results INDIR (runStudy.sh figures) no run directory is read:
every table and plot that the committed tables hold enough for is rebuilt
from INDIR's tables into OUTDIR (the sweep tables, phase diagrams,
sensitivity tables and plots, runs.csv, summary.md); the tables computed
from data that is not committed (hysteresis_plateaus.csv from the
hysteresis run's series, rolling_friction_effect.csv from the sweep without
rolling resistance) are re-written with the suite's names and units, values
as they are; hysteresis.png and contact_sheets/ need the runs themselves.

Every CSV carries its units on a '# units:' line and the suite's names (Q,
Q_se, Qstar, Qstar_se; tables with the older names are read too).

Usage: collectStudy.py RUNDIR OUTDIR
       collectStudy.py --from-results INDIR OUTDIR"""
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "tools")
PY = sys.executable
from granularpost import csvio, sweeprun

# issue 19's stages; hysteresis is the e = 0.9 study's single loop run
# (results/e0.9-lattice), rebuilt from its tables by --from-results
STAGES = ("vertical", "horizontal", "friction", "frictionParticle", "frictionWall",
          "restitution", "hysteresisUp", "hysteresisDown", "steady15", "diagnostic",
          "hysteresis", "timestep")
# the units of the family's caseParameters keys (swept and recorded columns)
UNITS = csvio.schema_units(os.path.join(HERE, "caseParameters.schema"))
# rebuilt only from the runs: with --from-results, re-written (names, units)
KEPT_TABLES = ("hysteresis_plateaus.csv", "rolling_friction_effect.csv")


def rows_of(path):
    """Rows (strings) under the suite's names, comment lines skipped."""
    return csvio.read_rows(path)


def write_rows(path, rows, header_comment=None):
    """Rows as they are (strings keep their digits), the columns in their
    first appearance's order, a '# units:' line."""
    cols = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    unknown = [c for c in cols if csvio.unit_of(c, UNITS) is None]
    if unknown:
        print("collectStudy: %s: no unit known for %s (written as ?)"
              % (os.path.basename(path), ", ".join(unknown)))
    csvio.write_csv(path, cols, rows, header_comment=header_comment, units=UNITS,
                    strict=False, formatter=lambda v: v)


def tool(name, *args):
    cmd = [PY, os.path.join(TOOLS, name)] + [str(a) for a in args]
    print("+", " ".join(cmd))
    rc = subprocess.call(cmd)
    if rc:
        print("collectStudy: %s failed (exit %d)" % (name, rc))
    return rc


def _f(v, fmt):
    try:
        return fmt % float(v)
    except (TypeError, ValueError):
        return "-"


def write_summary(out, table):
    """summary.md: every finished point with its regime, steady flow rate
    (standard error), dimensionless rate, time to steady state and wall
    time, then the sensitivity tables."""
    lines = ["# Conveying study: results", "",
             "Regenerate: `tutorials/pneumaticConveying/runStudy.sh` (all stages) or",
             "`runStudy.sh <stage> ... post`; from the committed tables alone:",
             "`runStudy.sh figures`. Q: steady solid flow rate through the",
             "cross-section (kg/s) with its standard error Q_se; Qstar: Q divided by the",
             "rate if every particle moved at the gas inlet velocity; t_s: time to",
             "steady state (s, from the start, settling included); wall: the run's",
             "wall time (s, shared with a second run on this 2-core machine).",
             "SE: batch means over batches of at least 5 integrated autocorrelation",
             "times (at least 4 batches; `nb` their number, `tau` the autocorrelation",
             "time in samples of 0.01 s). Rows with `nb` = 20* were collected before",
             "this rule, with 20 fixed batches, from runs whose series are not on this",
             "machine: where tau exceeded the batch size their SE is low.",
             "`steady` no: the MSER truncation reached",
             "mid-run, the flow may still drift (Q is then the mean of the second half).", ""]
    for stage, rows in table.items():
        # issue 19 item 5: the continuity bound beside Q* where the runs
        # computed it (the e = 0.9 tables predate it)
        bound = any(r.get("QstarBound") not in (None, "") for r in rows)
        extra = " Q* bound | above |" if bound else ""
        lines += ["## %s" % stage, "",
                  "| case | alpha | U (m/s) | friction | e | regime | Q (kg/s) | Q_se (kg/s) | nb "
                  "| tau | steady | Qstar | t_s (s) | wall (s) |" + extra,
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|" +
                  ("---|---|" if bound else "")]
        for r in sorted(rows, key=lambda r: (float(r.get("nParticles", 0) or 0),
                                             float(r.get("Ugas", 0) or 0), r["case"])):
            ok = {"True": "yes", "False": "**no**"}.get(str(r.get("steadyOk", "")), "")
            row = ("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |"
                   % (r["case"], r.get("alpha", ""), r.get("Ugas", ""),
                      r.get("friction", ""), r.get("restitution", ""),
                      r.get("regime", ""), _f(r.get("Q"), "%.4g"),
                      _f(r.get("Q_se"), "%.2g"), r.get("seBatches") or "20*",
                      _f(r.get("tauInt"), "%.0f"), ok,
                      _f(r.get("Qstar"), "%.3f"), _f(r.get("tSteady"), "%.2f"),
                      _f(r.get("wall_time"), "%.0f")))
            if bound:
                above = {"True": "**yes**", "False": "no"}.get(
                    str(r.get("aboveContinuityBound", "")), "-")
                row += " %s | %s |" % (_f(r.get("QstarBound"), "%.3f"), above)
            lines.append(row)
        lines.append("")
    for par in ("friction", "restitution"):
        md = os.path.join(out, "sensitivity_%s.md" % par)
        if os.path.exists(md):
            lines += ["## sensitivity to %s (1000 particles, 14 m/s)" % par, "", open(md).read(), ""]
    for name, title in (("friction_split", "friction of each pair alone (1000 particles, 14 m/s)"),
                        ("diagnostic_continuity", "the continuity diagnostic: d(eps)/dt dropped "
                         "(NOT the correct equation) beside the correct form"),
                        ("steady_14_15", "steady runs at 14 and 15 m/s (1000 particles)")):
        md = os.path.join(out, "%s.md" % name)
        if os.path.exists(md):
            lines += ["## %s" % title, "", open(md).read(), ""]
    with open(os.path.join(out, "summary.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")


def _done(rows):
    return [r for r in rows if r.get("status") == "done"]


def _base(table):
    return [r for r in _done(table.get("vertical", []))
            if float(r["nParticles"]) == 1000 and float(r["Ugas"]) == 14]


def _md_table(path, cols, rows):
    lines = ["| " + " | ".join(c for c, _ in cols) + " |",
             "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join(fmt(r) for _, fmt in cols) + " |")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def _q(r, key="Q", sekey="Q_se"):
    return "%s ± %s" % (_f(r.get(key), "%.4g"), _f(r.get(sekey), "%.2g"))


def comparison_tables(out, table):
    """Issue 19's side-by-side tables, each from the points that finished:
    friction_split (each pair alone at 0.8 against both at 0.3 and 0.8),
    diagnostic_continuity (d(eps)/dt dropped against the correct form, per
    friction), steady_14_15 (the 15 m/s point beside the 14 m/s one)."""
    base = _base(table)
    fr = {float(r["friction"]): r for r in _done(table.get("friction", []))}
    rows = []
    for label, r in ([("both 0.3 (base)", b) for b in base] +
                     ([("both 0.8", fr[0.8])] if 0.8 in fr else []) +
                     [("particle-particle 0.8, wall 0.3", r)
                      for r in _done(table.get("frictionParticle", []))] +
                     [("particle-particle 0.3, wall 0.8", r)
                      for r in _done(table.get("frictionWall", []))]):
        rows.append(dict(r, pairs=label))
    if len(rows) > 1:
        cols = [("pairs", lambda r: r["pairs"]), ("Q (kg/s)", _q),
                ("Qstar", lambda r: _f(r.get("Qstar"), "%.3f")),
                ("Q* bound", lambda r: _f(r.get("QstarBound"), "%.3f")),
                ("regime", lambda r: r.get("regime", "")), ("case", lambda r: r["case"])]
        write_rows(os.path.join(out, "friction_split.csv"),
                   [{k: r.get(k, "") for k in ("pairs", "friction", "frictionWall", "Q", "Q_se",
                                               "Qstar", "Qstar_se", "QstarBound", "regime",
                                               "case")} for r in rows])
        _md_table(os.path.join(out, "friction_split.md"), cols, rows)
    correct = {0.3: b for b in base}
    correct.update(fr)
    diag = {float(r["friction"]): r for r in _done(table.get("diagnostic", []))}
    rows = []
    for mu in sorted(diag):
        c, d = correct.get(mu, {}), diag[mu]
        rows.append({"friction": mu, "Q": c.get("Q", ""), "Q_se": c.get("Q_se", ""),
                     "Qstar": c.get("Qstar", ""), "regime": c.get("regime", ""),
                     "Q_diagnostic": d.get("Q", ""), "Q_se_diagnostic": d.get("Q_se", ""),
                     "Qstar_diagnostic": d.get("Qstar", ""),
                     "regime_diagnostic": d.get("regime", ""),
                     "QstarBound_diagnostic": d.get("QstarBound", "")})
    if rows:
        UNITS.update({"Q_diagnostic": "kg/s", "Q_se_diagnostic": "kg/s",
                      "Qstar_diagnostic": "-", "regime_diagnostic": "-",
                      "QstarBound_diagnostic": "-", "pairs": "-"})
        write_rows(os.path.join(out, "diagnostic_continuity.csv"), rows)
        _md_table(os.path.join(out, "diagnostic_continuity.md"),
                  [("friction", lambda r: "%g" % r["friction"]),
                   ("Q correct (kg/s)", _q), ("Qstar", lambda r: _f(r["Qstar"], "%.3f")),
                   ("regime", lambda r: r["regime"] or "-"),
                   ("Q d(eps)/dt dropped (kg/s)",
                    lambda r: _q(r, "Q_diagnostic", "Q_se_diagnostic")),
                   ("Qstar", lambda r: _f(r["Qstar_diagnostic"], "%.3f")),
                   ("Q* bound", lambda r: _f(r["QstarBound_diagnostic"], "%.3f")),
                   ("regime", lambda r: r["regime_diagnostic"] or "-")], rows)
    rows = base + _done(table.get("steady15", []))
    if len(rows) > 1:
        write_rows(os.path.join(out, "steady_14_15.csv"),
                   [{k: r.get(k, "") for k in ("Ugas", "Q", "Q_se", "Qstar", "Qstar_se",
                                               "QstarBound", "regime", "case")} for r in rows])
        _md_table(os.path.join(out, "steady_14_15.md"),
                  [("U (m/s)", lambda r: r["Ugas"]), ("Q (kg/s)", _q),
                   ("Qstar", lambda r: _f(r.get("Qstar"), "%.3f")),
                   ("Q* bound", lambda r: _f(r.get("QstarBound"), "%.3f")),
                   ("regime", lambda r: r.get("regime", "")), ("case", lambda r: r["case"])],
                  rows)


# what every point keeps in results/points/<stage>/<case>/ (issue 19: profiles,
# contact sheets and metrics.json for every point)
POINT_FILES = ("metrics.json", "summary.json", "concentration_profile.csv", "flow_rate.csv",
               "continuity.csv", "snapshots/contact_sheet.png")


def archive_points(rundir, out, table):
    n = 0
    for stage, rows in table.items():
        for r in _done(rows):
            src = os.path.join(rundir, stage, r["case"], "results")
            if not os.path.isdir(src):
                continue
            dst = os.path.join(out, "points", stage, r["case"])
            os.makedirs(dst, exist_ok=True)
            for f in POINT_FILES:
                if os.path.exists(os.path.join(src, f)):
                    shutil.copy(os.path.join(src, f), os.path.join(dst, os.path.basename(f)))
            n += 1
    print("collectStudy: %d points archived in %s" % (n, os.path.join(out, "points")))


def rolling_effect(rundir, out, with_rolling):
    """Effect of the rolling resistance (SPEC mu_r = 5e-5 m): the vertical
    sweep without it (runs/vertical_noRolling, the first sweep, before the
    tutorials applied fix rolling/cdt) against the sweep with it, point by
    point: steady flow rate, its change (QChange, %) and the change in units
    of the combined SE (QChange_in_se), regime."""
    src = os.path.join(rundir, "vertical_noRolling")
    if not os.path.exists(os.path.join(src, sweeprun.STATUS_FILE)):
        return
    sweeprun.collect(src, log=lambda *a: None)
    without = {r["case"]: r for r in rows_of(os.path.join(src, "sweep_results.csv"))
               if r.get("status") == "done"}
    rows = []
    for r in with_rolling:
        w = without.get(r["case"])
        if w is None or r.get("status") != "done":
            continue
        try:
            q1, s1 = float(r["Q"]), float(r["Q_se"])
            q0, s0 = float(w["Q"]), float(w["Q_se"])
        except (KeyError, ValueError):
            continue
        rows.append({"case": r["case"], "alpha": r.get("alpha", ""), "Ugas": r.get("Ugas", ""),
                     "Q_noRolling": "%.5g" % q0, "Q_se_noRolling": "%.2g" % s0,
                     "Q_rolling": "%.5g" % q1, "Q_se_rolling": "%.2g" % s1,
                     "QChange": "%.2f" % (100 * (q1 - q0) / q0),
                     "QChange_in_se": "%.1f" % ((q1 - q0) / math.hypot(s0, s1)),
                     "regime_noRolling": w.get("regime", ""), "regime_rolling": r.get("regime", "")})
    if rows:
        write_rows(os.path.join(out, "rolling_friction_effect.csv"), rows)


def main(rundir, out, indir=None):
    """rundir None: the tables of indir alone (--from-results)."""
    indir = indir or out
    os.makedirs(out, exist_ok=True)
    table = {}
    for stage in STAGES:
        rows = []
        if rundir:
            src = os.path.join(rundir, stage, "sweep_results.csv")
            if os.path.exists(os.path.join(rundir, stage, sweeprun.STATUS_FILE)):
                # fresh from the status table: a sweep still running has no
                # up-to-date results file of its own
                sweeprun.collect(os.path.join(rundir, stage), log=lambda *a: None)
            # points still pending or running are left out until they finish
            if os.path.exists(src):
                rows = [r for r in rows_of(src) if r.get("status") in ("done", "failed")]
        # points collected earlier (another run directory or machine) stay
        # until this run directory has them too
        kept = os.path.join(indir, "%s_sweep.csv" % stage)
        if os.path.exists(kept):
            have = {r["case"] for r in rows}
            rows += [r for r in rows_of(kept)
                     if r.get("status") in ("done", "failed") and r["case"] not in have]
        if not rows:
            print("collectStudy: %s: no finished points yet" % stage)
            continue
        table[stage] = rows
        write_rows(os.path.join(out, "%s_sweep.csv" % stage), rows)
    for fam in ("vertical", "horizontal"):
        if fam in table:
            tool("phase_diagram.py", os.path.join(out, "%s_sweep.csv" % fam),
                 "-o", os.path.join(out, "%s_phase_diagram.png" % fam),
                 "--title", "%s pipe: flow regimes (doc/physics.md section 7 %s)"
                 % (fam, "A" if fam == "vertical" else "B"))
    # sensitivity: the swept points plus the base point of the vertical
    # sweep (1000 particles, 14 m/s, friction 0.3, the base restitution: 0.1 since
    # issue 19, 0.9 in the committed results)
    base = [r for r in table.get("vertical", [])
            if r.get("status") == "done" and float(r["nParticles"]) == 1000
            and float(r["Ugas"]) == 14]
    for par in ("friction", "restitution"):
        if par in table:
            path = os.path.join(out, "sensitivity_%s_points.csv" % par)
            write_rows(path, table[par] + base)
            tool("sensitivity_table.py", path, "--param", par,
                 "-o", os.path.join(out, "sensitivity_%s" % par))
    if rundir or any(k in table for k in ("frictionParticle", "diagnostic", "steady15")):
        comparison_tables(out, table)
    up, down = (_done(table.get(k, [])) for k in ("hysteresisUp", "hysteresisDown"))
    if rundir and up and down:
        # SPEC 7 A: two one-way runs, one up from a steady 14 m/s, one down
        tool("hysteresis_plot.py", os.path.join(rundir, "hysteresisUp", up[0]["case"]),
             "--down-case", os.path.join(rundir, "hysteresisDown", down[0]["case"]),
             "-o", os.path.join(out, "hysteresis.png"))
    case = os.path.join(rundir, "hysteresis", table["hysteresis"][0]["case"]) \
        if rundir and "hysteresis" in table else ""
    if case and os.path.isdir(case):
        tool("hysteresis_plot.py", case, "-o", os.path.join(out, "hysteresis.png"))
    elif "hysteresis" in table:
        print("collectStudy: hysteresis.png and its plateau table need the hysteresis run's "
              "series (%s), not committed: %s" % (
                  table["hysteresis"][0]["case"],
                  "not rebuilt" if rundir else "the plateau table re-written (names, units)"))
    # per-run cost and steady state
    runs = []
    for stage, rows in table.items():
        for r in rows:
            runs.append({"stage": stage, "case": r["case"], "status": r.get("status", ""),
                         "wall_time": r.get("wall_time", ""), "tSteady": r.get("tSteady", ""),
                         "Q": r.get("Q", ""), "Q_se": r.get("Q_se", ""),
                         "regime": r.get("regime", "")})
    if runs:
        write_rows(os.path.join(out, "runs.csv"), runs)
    write_summary(out, table)
    if rundir:
        archive_points(rundir, out, table)
        rolling_effect(rundir, out, table.get("vertical", []))
    else:
        for f in KEPT_TABLES:
            src = os.path.join(indir, f)
            if os.path.exists(src):
                csvio.reheader(src, os.path.join(out, f), units=UNITS)
                print("collectStudy: %s: names and units (values as they are; computed from "
                      "runs not committed)" % f)
        return 0
    # contact sheets of the phase-diagram corners
    sheets = os.path.join(out, "contact_sheets")
    for fam, cases in (("vertical", ("nParticles500_Ugas24", "nParticles2000_Ugas14",
                                     "nParticles1000_Ugas14")),
                       ("horizontal", ("nParticles500_Ugas30", "nParticles2000_Ugas10",
                                       "nParticles1000_Ugas20"))):
        for c in cases:
            src = os.path.join(rundir, fam, c + "_endTime10", "results", "snapshots",
                               "contact_sheet.png")
            if os.path.exists(src):
                os.makedirs(sheets, exist_ok=True)
                shutil.copy(src, os.path.join(sheets, "%s_%s.png" % (fam, c)))
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) == 3 and args[0] == "--from-results":
        sys.exit(main(None, args[2], indir=args[1]))
    if len(args) != 2 or args[0].startswith("-"):
        sys.exit(__doc__)
    sys.exit(main(args[0], args[1]))
