#!/usr/bin/python3
"""Coupling-step error of the conveying scene on replicate means.

One 5 s run's flow rate scatters by more than the 2 % the rule allows, so
single runs compare noise with noise. This pools every run at the studied
coupling steps (both divided share methods and the replicate seeds), takes
the per-step mean flow rate and mean concentration profile, and gives each
step's error against the 1e-5 s mean with its standard error from the
pooled within-step spread.

Inputs: the archived points (results/points/<stage>/<case>.json); replicate
runs not run by a trade stage are archived into results/points/replicates/
from their run directories when those exist (GF_RUNS/trade/...), unless
--from-points (the figures stage: the archive alone).
Writes results/coupling_step_pooled.{csv,md} (per step) and
results/coupling_step_pooled_runs.csv (the runs pooled); units on the CSVs'
'# units:' lines.

Usage: pooledSteps.py [--from-points] [--points DIR] [--out DIR] [RUNS]
       (RUNS default: $GF_RUNS or ../../../runs; DIR defaults results/points
       and results next to this script)
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
from granularpost import csvio, tradestudy as T

POINTS = os.path.join(HERE, "results", "points")
# (coupling step, drag update and pressure solve, shares, seed, archive
# stage/case, run directory under trade/). 'held': the drag held over the
# coupling step (before issue 17); 'demStep': re-evaluated on every DEM
# step; 'demStep cheap p': with the final pressure tolerance 1e-6 and
# Gauss-Seidel smoothing (stages fluidCheap*). The runs of issue 17's
# stages are archived by their stage (trade_study.py --archive)
RUNS = [
    ("1e-5", "held", "sampled", 0, "defaults/demPerFluid2", None),
    ("1e-5", "held", "exact", 0, "exactShares/demPerFluid2", None),
    ("5e-5", "held", "sampled", 0, "defaults/demPerFluid10", None),
    ("5e-5", "held", "sampled", 1, "replicates/sampled_5e-5_seed1", "defaultsSeeds/seed1"),
    ("5e-5", "held", "sampled", 2, "replicates/sampled_5e-5_seed2", "defaultsSeeds/seed2"),
    ("5e-5", "held", "exact", 0, "exactShares/demPerFluid10", None),
    ("5e-5", "held", "exact", 1, "replicates/exact_5e-5_seed1", "exactSeeds/seed1"),
    ("1e-4", "held", "sampled", 0, "voidFraction/voidFractiondivided", None),
    ("1e-4", "held", "exact", 0, "exactShares/demPerFluid20", None),
    ("1e-4", "demStep", "exact", 0, "dragUpdate/demPerFluid20", None),
    ("2e-4", "demStep", "exact", 0, "dragUpdate/demPerFluid40", None),
    ("2e-4", "demStep", "exact", 1, "dragUpdateSeed1/demPerFluid40", None),
    ("3e-4", "demStep", "exact", 0, "dragUpdate/demPerFluid60", None),
    ("3e-4", "demStep", "exact", 1, "dragUpdateSeed1/demPerFluid60", None),
    ("5e-5", "demStep cheap p", "exact", 0, "fluidCheap/demPerFluid10", None),
    ("5e-5", "demStep cheap p", "exact", 1, "fluidCheapSeed1/demPerFluid10", None),
    ("2e-4", "demStep cheap p", "exact", 0, "fluidCheap/demPerFluid40", None),
    ("3e-4", "demStep cheap p", "exact", 0, "fluidCheap/demPerFluid60", None),
]
REF = "1e-5"
COMMENT = "vertical scene, alpha 0.16, 14 m/s, 5 s of gas flow; every run at the coupling " \
    "steps 1e-5 to 3e-4 s (both share methods, replicate seeds; drag held over the coupling " \
    "step or re-evaluated every DEM step)"


def load(points, archive, rundir):
    stage, name = os.path.split(archive)
    adir = os.path.join(points, stage)
    if rundir and os.path.isdir(rundir):
        T.archive_run(adir, name, {"value": name}, T.conveying_metrics(rundir))
    rec = T.archived(adir, name)
    if rec is None:
        raise SystemExit("pooledSteps.py: %s: neither archived nor in %s" % (archive, rundir))
    return rec["metrics"]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="?", default=None)
    ap.add_argument("--from-points", action="store_true",
                    help="the archived points only (no run directory is looked at)")
    ap.add_argument("--points", default=POINTS)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    opt = ap.parse_args(argv[1:])
    runs = opt.runs or os.environ.get("GF_RUNS", os.path.join(HERE, "..", "..", "..", "runs"))
    rows = []
    for step, variant, shares, seed, archive, rd in RUNS:
        path = os.path.join(runs, "trade", rd) if rd and not opt.from_points else None
        m = load(opt.points, archive, path)
        key = step if variant == "held" else "%s %s" % (step, variant)
        rows.append({"step": key, "shares": shares, "seed": seed, "source": archive,
                     "Q": m["Q"], "profile": m["profile"]})
    steps = []
    for r in rows:
        if r["step"] not in steps:
            steps.append(r["step"])
    by = {s: [r for r in rows if r["step"] == s] for s in steps}
    stats = {}
    for s, rs in by.items():
        q = [r["Q"] for r in rs]
        n = len(q)
        mean = sum(q) / n
        ss = sum((x - mean) ** 2 for x in q)
        prof = [sum(r["profile"][i] for r in rs) / n for i in range(len(rs[0]["profile"]))]
        stats[s] = {"n": n, "mean": mean, "ss": ss, "profile": prof}
    dof = sum(v["n"] - 1 for v in stats.values())
    sp = math.sqrt(sum(v["ss"] for v in stats.values()) / dof)
    ref = stats[REF]
    out = []
    for s in steps:
        v = stats[s]
        err = (v["mean"] - ref["mean"]) / ref["mean"]
        se = sp * math.sqrt(1 / v["n"] + 1 / ref["n"]) / ref["mean"] if s != REF else 0.0
        num = sum((a - b) ** 2 for a, b in zip(v["profile"], ref["profile"]))
        den = sum(b * b for b in ref["profile"])
        out.append({"step": s, "n": v["n"], "Q": v["mean"], "QError": err,
                    "QError_se": se, "profileError": math.sqrt(num / den)})
    res = opt.out
    os.makedirs(res, exist_ok=True)
    csvio.write_csv(os.path.join(res, "coupling_step_pooled_runs.csv"),
                    ["step", "shares", "seed", "source", "Q"],
                    [[r["step"], r["shares"], r["seed"], r["source"], "%.6f" % r["Q"]]
                     for r in rows],
                    header_comment="the runs pooled by coupling_step_pooled.csv (" + COMMENT +
                    "); source: results/points/<stage>/<case>.json")
    csvio.write_csv(os.path.join(res, "coupling_step_pooled.csv"),
                    ["step", "n", "Q", "QError", "QError_se", "profileError"],
                    [[o["step"], o["n"], "%.6f" % o["Q"], "%.5f" % o["QError"],
                      "%.5f" % o["QError_se"], "%.5f" % o["profileError"]] for o in out],
                    header_comment="coupling step on per-step means (" + COMMENT + "); Q: the "
                    "step's mean flow rate, QError: its error against the %s s mean (fraction) "
                    "with its standard error QError_se from the pooled within-step sd; "
                    "profileError: the mean profile's relative L2 error; runs: "
                    "coupling_step_pooled_runs.csv" % REF)
    lines = ["# Coupling step on replicate means (vertical scene, alpha 0.16, 14 m/s, 5 s)", "",
             "Steps without a label hold the drag over the coupling step (before issue 17); "
             "'demStep' re-evaluates it on every DEM step; 'cheap p': final pressure "
             "tolerance 1e-6 and Gauss-Seidel smoothing instead of 1e-7 and DIC.", "",
             "Pooled within-step sd of one run's flow rate: %.4f kg/s (%.1f %% of the %s mean), "
             "%d degrees of freedom." % (sp, 100 * sp / ref["mean"], REF, dof), "",
             "| coupling step | runs | mean Q (kg/s) | Q err | its SE | mean-profile err | within 2 % / 5 % |",
             "|---|---|---|---|---|---|---|"]
    for o in out:
        ok = abs(o["QError"]) < 0.02 and o["profileError"] < 0.05
        label = o["step"].replace(" ", " s, ", 1) if " " in o["step"] else o["step"] + " s"
        lines.append("| %s%s | %d | %.4f | %+.2f %% | %.2f %% | %.2f %% | %s |" % (
            label, " (ref)" if o["step"] == REF else "", o["n"], o["Q"],
            100 * o["QError"], 100 * o["QError_se"], 100 * o["profileError"],
            "ref" if o["step"] == REF else ("yes" if ok else "no")))
    lines += ["", "Runs (Q kg/s): " + "; ".join("%s, %s shares, seed %d: %.4f" % (
        r["step"], r["shares"], r["seed"], r["Q"]) for r in rows)]
    with open(os.path.join(res, "coupling_step_pooled.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
