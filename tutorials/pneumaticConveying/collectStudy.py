"""Collects the conveying study (runStudy.sh) into a results directory:
the sweep tables, both phase diagrams, the hysteresis plot and plateau
table, the friction and restitution sensitivity tables, a per-run table
(wall time, time to steady state, steady flow rate) and the contact sheets
of a few runs. Stages that have not run are reported and skipped; points
already in OUTDIR's tables and missing from RUNDIR are kept, so a study
can be finished over several run directories.

Usage: collectStudy.py RUNDIR OUTDIR"""
import csv
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "tools")
PY = sys.executable
from granularpost import sweeprun


def rows_of(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_rows(path, rows):
    cols = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in cols})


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
             "`runStudy.sh <stage> ... post`. Q: steady solid flow rate through the",
             "cross-section (kg/s) with its standard error; Q*: Q divided by the",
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
        lines += ["## %s" % stage, "",
                  "| case | alpha | U (m/s) | friction | e | regime | Q (kg/s) | SE | nb | tau "
                  "| steady | Q* | t_s (s) | wall (s) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in sorted(rows, key=lambda r: (float(r.get("nParticles", 0) or 0),
                                             float(r.get("Ugas", 0) or 0), r["case"])):
            ok = {"True": "yes", "False": "**no**"}.get(str(r.get("steadyOk", "")), "")
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |"
                         % (r["case"], r.get("alpha", ""), r.get("Ugas", ""),
                            r.get("friction", ""), r.get("restitution", ""),
                            r.get("regime", ""), _f(r.get("flowRate"), "%.4g"),
                            _f(r.get("flowRateSE"), "%.2g"), r.get("seBatches") or "20*",
                            _f(r.get("tauInt"), "%.0f"), ok,
                            _f(r.get("flowRateStar"), "%.3f"), _f(r.get("tSteady"), "%.2f"),
                            _f(r.get("wall_time"), "%.0f")))
        lines.append("")
    for par in ("friction", "restitution"):
        md = os.path.join(out, "sensitivity_%s.md" % par)
        if os.path.exists(md):
            lines += ["## sensitivity to %s (1000 particles, 14 m/s)" % par, "", open(md).read(), ""]
    with open(os.path.join(out, "summary.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")


def rolling_effect(rundir, out, with_rolling):
    """Effect of the rolling resistance (SPEC mu_r = 5e-5 m): the vertical
    sweep without it (runs/vertical_noRolling, the first sweep, before the
    tutorials applied fix rolling/cdt) against the sweep with it, point by
    point: steady flow rate, the difference in units of the combined SE,
    regime."""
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
            q1, s1 = float(r["flowRate"]), float(r["flowRateSE"])
            q0, s0 = float(w["flowRate"]), float(w["flowRateSE"])
        except (KeyError, ValueError):
            continue
        rows.append({"case": r["case"], "alpha": r.get("alpha", ""), "Ugas": r.get("Ugas", ""),
                     "Q_noRolling": "%.5g" % q0, "SE_noRolling": "%.2g" % s0,
                     "Q_rolling": "%.5g" % q1, "SE_rolling": "%.2g" % s1,
                     "change_percent": "%.2f" % (100 * (q1 - q0) / q0),
                     "change_in_SE": "%.1f" % ((q1 - q0) / math.hypot(s0, s1)),
                     "regime_noRolling": w.get("regime", ""), "regime_rolling": r.get("regime", "")})
    if rows:
        write_rows(os.path.join(out, "rolling_friction_effect.csv"), rows)


def main(rundir, out):
    os.makedirs(out, exist_ok=True)
    table = {}
    for stage in ("vertical", "horizontal", "friction", "restitution", "hysteresis", "timestep"):
        src = os.path.join(rundir, stage, "sweep_results.csv")
        if os.path.exists(os.path.join(rundir, stage, sweeprun.STATUS_FILE)):
            # fresh from the status table: a sweep still running has no
            # up-to-date results file of its own
            sweeprun.collect(os.path.join(rundir, stage), log=lambda *a: None)
        # points still pending or running are left out until they finish
        rows = []
        if os.path.exists(src):
            rows = [r for r in rows_of(src) if r.get("status") in ("done", "failed")]
        # points collected earlier (another run directory or machine) stay
        # until this run directory has them too
        kept = os.path.join(out, "%s_sweep.csv" % stage)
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
                 "--title", "%s pipe: regimes (SPEC 7 %s)" % (fam, "A" if fam == "vertical" else "B"))
    # sensitivity: the swept points plus the base point of the vertical
    # sweep (1000 particles, 14 m/s, friction 0.3, restitution 0.9)
    base = [r for r in table.get("vertical", [])
            if r.get("status") == "done" and float(r["nParticles"]) == 1000
            and float(r["Ugas"]) == 14]
    for par in ("friction", "restitution"):
        if par in table:
            path = os.path.join(out, "sensitivity_%s_points.csv" % par)
            write_rows(path, table[par] + base)
            tool("sensitivity_table.py", path, "--param", par,
                 "-o", os.path.join(out, "sensitivity_%s" % par))
    case = os.path.join(rundir, "hysteresis", table["hysteresis"][0]["case"]) \
        if "hysteresis" in table else ""
    if case and os.path.isdir(case):
        tool("hysteresis_plot.py", case, "-o", os.path.join(out, "hysteresis.png"))
    # per-run cost and steady state
    runs = []
    for stage, rows in table.items():
        for r in rows:
            runs.append({"stage": stage, "case": r["case"], "status": r.get("status", ""),
                         "wall_time_s": r.get("wall_time", ""), "tSteady_s": r.get("tSteady", ""),
                         "flowRate_kg_s": r.get("flowRate", ""), "flowRateSE": r.get("flowRateSE", ""),
                         "regime": r.get("regime", "")})
    if runs:
        write_rows(os.path.join(out, "runs.csv"), runs)
    write_summary(out, table)
    rolling_effect(rundir, out, table.get("vertical", []))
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
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
